"""Forking: start a run from a step of another run whose schedule it shares.

Memory protocols often share their start: Fig. 4c and 4d train the same P30 assembly
with the same cycles and only then part. :func:`fork` spares the second run that
work. It writes a new run directory holding what an uninterrupted run of the new
protocol would hold after step ``n`` (the source's table rows and trajectory frames up
to ``n``, relabelled with the new schedule's cycle and leg counters, and a checkpoint
at ``n``), then the runner resumes it. On the same platform the result equals an
uninterrupted run bit for bit, because a fork point is required to be

- inside the *shared prefix*: every step up to ``n`` has the same box side in both
  schedules, and ``system``, ``initial``, ``step`` and ``output`` are equal (the name
  may differ), so both runs took the same minimizations;
- a step after which the new run restarts its minimizer (a leg end, or a multiple of
  ``output.checkpoint_every``), so that no minimizer state crosses it;
- a step of which the source kept an exact (float64) frame; its wrapped positions
  rescale exactly as the unwrapped ones would, since rescaling wraps first.

A fork at step 0 (``--at-step 0``) may also differ from its source in ``step`` and
``output``: it adopts the source's prepared, quenched state and takes its own steps
from there, so that two minimizers or two step sizes start from one state, equal to
the last digit (two preparations agree only as far as their platform repeats itself, and
at 100 rings a difference in the seventh digit moves rho_J by ~2 %). Such a fork is no
continuation of an uninterrupted run (its quench was the source's), and
``forked_from.json`` lists the sections it differs in. Its ``step.ftol`` may not be
tighter than the source's, which its quenched state was converged to.

Only what the source's checkpoint counted is read, so a source that is still running
can be forked from. The directory is built under a temporary name and renamed into
place: an interrupted fork leaves nothing a later run would trust. The new directory
records its origin in ``forked_from.json``.
"""

import json
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from openmm_rings import io
from openmm_rings.errors import ParameterError
from openmm_rings.io.layout import CHECKPOINT_FILE, FORK_FILE, PROTOCOL_FILE
from openmm_rings.io.rundir import RunRecord
from openmm_rings.protocol.prepare import adopt_seed, holds_files, load_protocol, protocol_hash
from openmm_rings.protocol.runner import Run
from openmm_rings.protocol.schedule import Cursor

SHARED_SECTIONS = ("system", "initial", "step", "output")
"""Protocol sections that must be equal for two runs to share steps."""

START_SECTIONS = ("system", "initial")
"""Protocol sections that must be equal for two runs to share their prepared state."""


@dataclass
class ForkPoint:
    """A step of the source at which the new run can start.

    Attributes
    ----------
    step : int
    cursor : dict
        The new schedule's cursor after that step (:meth:`Cursor.as_dict`).
    frame : int
        Index of the source frame holding the step's positions.
    """

    step: int
    cursor: dict
    frame: int


def shared_prefix(run, rows, frame_steps):
    """Replay the new schedule along the source's steps; list the fork points.

    Parameters
    ----------
    run : Run
        The new run (not yet written).
    rows : dict of str to ndarray
        The source's observables, cut to the rows its checkpoint counted.
    frame_steps : ndarray of int, shape (n_frames,)
        The step of each source frame that holds exact positions.

    Returns
    -------
    points : list of ForkPoint
        In step order; the first is step 0 (the minimized initial state).
    labels : dict of int to tuple
        ``step -> (cycle, leg, direction)`` under the new schedule, for every step of
        the shared prefix.
    """
    checkpoint_every = run.protocol["output"]["checkpoint_every"]
    frame_of = {int(s): f for f, s in enumerate(frame_steps)}
    cursor = run.schedule.start()
    labels = {0: (0, 0, 0)}
    points = [ForkPoint(0, cursor.as_dict(), frame_of[0])] if 0 in frame_of else []
    for step in run.schedule.steps(cursor, checkpoint_every):
        k = step.number
        if k >= len(rows["step"]) or step.box_length != rows["L"][k]:
            break
        labels[k] = (step.cycle, step.leg, step.direction)
        if step.record(float(rows["P"][k])) and k in frame_of:
            points.append(ForkPoint(k, cursor.as_dict(), frame_of[k]))
    return points, labels


@dataclass
class ForkPlan:
    """What :func:`fork` would do: the new run, the source's data and the chosen point.

    Attributes
    ----------
    run : Run
        The new run, bound to the directory it would be built in.
    source : pathlib.Path
    source_hash : str
        SHA-256 of the source's protocol.
    points : list of ForkPoint
        Every step the new run could start from, in order.
    point : ForkPoint
        The chosen one.
    rows, labels, frames
        The source's observables and frames (cut to its checkpoint) and the new
        schedule's labels of the shared steps (:func:`shared_prefix`).
    differs : list of str
        Sections the protocols differ in (``step``, ``output``; a fork at step 0 only),
        empty for a fork that continues its source.
    """

    run: Run
    source: Path
    source_hash: str
    points: list
    point: ForkPoint
    rows: dict
    labels: dict
    frames: dict
    differs: list


def plan_fork(protocol_path, source, directory=".", at_step=None, platform=None):
    """Check a fork of ``source`` by a protocol and choose its step; write nothing.

    Parameters are those of :func:`fork`.

    Returns
    -------
    ForkPlan

    Raises
    ------
    ParameterError
        As :func:`fork`, except for the ``--out`` check.
    """
    source = Path(source)
    record = RunRecord(source)
    if not (source / CHECKPOINT_FILE).exists() or not (source / PROTOCOL_FILE).exists():
        raise ParameterError("--from", f"{source} holds no run (no protocol.yaml or checkpoint)")
    stored = record.protocol
    protocol = load_protocol(protocol_path)
    adopt_seed(protocol, protocol_path, stored)
    differs = [s for s in SHARED_SECTIONS if protocol[s] != stored[s]]
    start_shared = not any(s in START_SECTIONS for s in differs)
    if differs and (at_step != 0 or not start_shared):
        section = differs[0]
        start = "; they share the prepared state: --at-step 0 starts from it"
        start = start if start_shared else ""
        raise ParameterError(
            "--from",
            f"{protocol_path} and {source} differ in '{section}' "
            f"({_difference(protocol[section], stored[section])}); a fork shares "
            f"{', '.join(SHARED_SECTIONS)} with its source{start}",
        )
    if "step" in differs and protocol["step"]["ftol"] < stored["step"]["ftol"]:
        raise ParameterError(
            "step.ftol",
            f"must be >= {stored['step']['ftol']:g}, the tolerance {source}'s quenched "
            f"state was converged to (got {protocol['step']['ftol']:g})",
        )
    meta = record.checkpoint_record[1]
    if meta["protocol_sha256"] != protocol_hash(stored):
        raise ParameterError("--from", f"{source}: checkpoint and protocol.yaml disagree")
    rows = record.observables
    frames = record.read_frames()
    if "positions" not in frames:
        raise ParameterError("--from", f"{source} kept no exact frames (output.precise_frames)")
    run = Run(protocol, directory, platform)
    points, labels = shared_prefix(run, rows, frames["step"])
    if differs:  # only the prepared state is shared
        points, labels = [p for p in points if p.step == 0], {0: labels[0]}
    point = _choose(points, at_step, source)
    return ForkPlan(
        run, source, meta["protocol_sha256"], points, point, rows, labels, frames, differs
    )


def fork(protocol_path, directory, source, at_step=None, platform=None):
    """Write a run directory that continues ``source`` at a shared step.

    Parameters
    ----------
    protocol_path : str or Path
        The new run's protocol file. Without ``system.seed`` it takes the source's.
    directory : str or Path
        The new run directory; must not exist or be empty.
    source : str or Path
        A run directory (finished or not).
    at_step : int, optional
        The step to fork at; by default the last fork point of the shared prefix. 0
        also allows ``step`` and ``output`` to differ (the module docstring).
    platform : str, optional
        Passed to the returned run.

    Returns
    -------
    Run
        The new run, opened for resuming; ``execute()`` takes the remaining steps.

    Raises
    ------
    ParameterError
        ``--from`` when the source holds no run or the protocols differ in a shared
        section (named; at step 0 ``step`` and ``output`` may differ); ``step.ftol``
        when a fork at step 0 would tighten the tolerance its adopted state was
        converged to; ``--at-step`` when the step is no fork point (the allowed ones
        are listed); ``--out`` when the directory is not empty.
    """
    directory = Path(directory)
    if holds_files(directory):
        raise ParameterError("--out", f"{directory} exists and is not empty")
    partial = directory.with_name(f".{directory.name}.fork-partial")
    plan = plan_fork(protocol_path, source, partial, at_step, platform)
    if partial.exists():
        shutil.rmtree(partial)  # an interrupted fork of ours; never trusted
    _write(plan)
    if directory.exists():
        shutil.rmtree(directory)  # empty, or holding only a lock file
    partial.rename(directory)
    return Run.open(protocol_path, directory, resume=True, platform=platform)


def _choose(points, at_step, source):
    allowed = [p.step for p in points]
    if not allowed:
        raise ParameterError("--from", f"{source} shares no step with the protocol")
    if at_step is None:
        return points[-1]
    if at_step not in allowed:
        raise ParameterError(
            "--at-step",
            f"must be a step of {source} that the schedules share, that ends a leg or "
            f"a checkpoint interval, and that has an exact frame; allowed: "
            f"{', '.join(map(str, allowed))}, got {at_step}",
        )
    return points[allowed.index(at_step)]


def _write(plan):
    run, point, rows, labels, frames = plan.run, plan.point, plan.rows, plan.labels, plan.frames
    n = point.step
    observables, trajectory = run.create()
    columns = list(rows)
    with observables, trajectory:
        for k in range(n + 1):
            row = {name: rows[name][k] for name in columns}
            row["cycle"], row["leg"], row["direction"] = labels[k]
            observables.append(row)
        kept = np.flatnonzero(frames["step"] <= n)
        for f in kept:
            k = int(frames["step"][f])
            row = {"L": frames["box_length"][f], "rho": frames["density"][f], "step": k}
            row.update(cycle=labels[k][0], P=frames["pressure"][f])
            run.write_frame(trajectory, frames["positions"][f], row)
        trajectory.sync()
        n_rows, _ = observables.flush_and_sync()
    cursor = Cursor(**point.cursor)
    unconverged = int(np.count_nonzero(~rows["converged"][: n + 1]))
    run.save_checkpoint(cursor, frames["positions"][point.frame], n_rows, len(kept), unconverged)
    origin = {
        "source": str(plan.source.resolve()),
        "source_protocol_sha256": plan.source_hash,
        "step": n,
        "rows": n_rows,
        "frames": int(len(kept)),
        "differs_in": plan.differs,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    io.atomic_write_text(run.directory / FORK_FILE, json.dumps(origin, indent=2))


def _difference(new, old):
    keys = sorted(set(new) | set(old))
    changed = [k for k in keys if new.get(k) != old.get(k)]
    return ", ".join(f"{k}: {new.get(k)!r} here, {old.get(k)!r} there" for k in changed)
