"""The protocol runner: from a resolved protocol to a complete run directory.

A run directory holds::

    protocol.yaml     the resolved protocol (defaults filled in, seed fixed)
    topology.psf      rings as residues, with every bond (mdtraj, VMD)
    trajectory.nc     AMBER NetCDF frames with density, step, cycle, pressure per frame
    trajectory.gsd    the same frames with bonds, in reduced units, for OVITO (io.gsd)
    observables.csv   one row per quasistatic step (columns in observe.COLUMNS)
    checkpoint.npz    double-precision state and schedule cursor, written atomically
    status.json       running / done / failed, with counts of steps and unconverged steps
    forked_from.json  only in a run started with ``--from``: the source and step (.fork)

Every step is rescale -> minimize -> verify (float64 force norm) -> observe -> write.
Checkpoints are written every ``output.checkpoint_every`` steps and at every turning
point, after the table and trajectory are flushed to disk; a resumed run truncates
both to the checkpoint and continues, so its outputs equal an uninterrupted run's.
"""

from pathlib import Path

import numpy as np

from openmm_rings import io
from openmm_rings.analysis.curves import COMPRESSION, JAMMING_PRESSURE
from openmm_rings.dynamics import equilibrate
from openmm_rings.errors import ParameterError, interruption
from openmm_rings.io.layout import (
    CHECKPOINT_FILE,
    EQUILIBRATION_CHECKPOINT_FILE,
    LOCK_FILE,
    OBSERVABLES_FILE,
    PROTOCOL_FILE,
)
from openmm_rings.io.rundir import is_done, read_fork_origin, read_protocol
from openmm_rings.minimize import Minimizer
from openmm_rings.protocol.observe import COLUMNS, state_observables
from openmm_rings.protocol.prepare import (
    added_fields,
    adopt_seed,
    build_assembly,
    holds_files,
    load_protocol,
    sets_field,
)
from openmm_rings.protocol.progress import Progress
from openmm_rings.protocol.run_files import STATUS_LOCK, RunFiles
from openmm_rings.protocol.schedule import Cursor, DensityGrid, Schedule
from openmm_rings.protocol.step import quasistatic_step


class Run(RunFiles):
    """A protocol bound to a run directory.

    Construction validates everything (the protocol, the system, every leg) and
    writes nothing; :meth:`execute` does the work.

    Parameters
    ----------
    protocol : dict
        A resolved protocol (:func:`load_protocol`).
    directory : str or Path
        The run directory.
    platform : str, optional
        OpenMM platform, overriding ``step.platform`` (it does not change the physics,
        so it is not part of the protocol).
    """

    def __init__(self, protocol, directory, platform=None):
        self.protocol = protocol
        self.directory = Path(directory)
        self.upgraded_from = None
        """On a resume whose stored protocol lacks fields the code has since gained
        (:func:`added_fields`): the stored protocol, until the next checkpoint."""
        self.added_fields = []
        self.platform = platform or protocol["step"]["platform"]
        self.requested_platform = self.platform
        self.assembly = build_assembly(protocol)
        self.grid = DensityGrid(
            self.assembly.n_monomers, self.assembly.box_length, protocol["step"]["alpha"]
        )
        self.schedule = Schedule(protocol["schedule"], self.grid, self.assembly.topology.n_rings)
        try:
            self.total_steps = self.schedule.count_steps(self.assembly.box_length)
        except ValueError as err:
            raise ParameterError(*err.args) from None
        output = protocol["output"]
        self._frame_points = {self.grid.nearest_index(rho) for rho in output["densities"]}

    @classmethod
    def open(cls, protocol_path, directory, resume=False, platform=None):
        """Validate a protocol file against a run directory.

        Parameters
        ----------
        protocol_path : str or Path
        directory : str or Path
        resume : bool
            Continue the run in ``directory``; its stored protocol must match.
        platform : str, optional

        Raises
        ------
        ParameterError
            For any invalid field, an existing directory without ``resume``, or a
            protocol that differs from the stored one on ``resume``.
        """
        protocol = load_protocol(protocol_path)
        directory = Path(directory)
        stored_path = directory / PROTOCOL_FILE
        if resume:
            if not stored_path.exists():
                raise ParameterError("--resume", f"{directory} holds no run to resume")
            stored = read_protocol(directory)
            adopt_seed(protocol, protocol_path, stored)
            if protocol != stored:
                added = added_fields(stored, protocol, stored_path)
                for field, _ in added:
                    if sets_field(protocol_path, field):
                        raise ParameterError("--resume", (
                            f"{protocol_path} sets {field}, which the run in {directory} "
                            "began without: leave it out to resume (its default is the "
                            "behaviour the run had), or start a new run"))
                run = cls(protocol, directory, platform)
                run.added_fields, run.upgraded_from = added, stored
                return run
        elif holds_files(directory):
            raise ParameterError(
                "--out",
                f"{directory} exists and is not empty; pass --resume "
                "to continue the run in it, or choose another directory",
            )
        return cls(protocol, directory, platform)

    @property
    def forked_from(self):
        """The origin of a forked run (``forked_from.json``: source, step), else None."""
        return read_fork_origin(self.directory)

    @property
    def complete(self):
        """Whether the run directory holds a finished run."""
        return is_done(self.directory)

    def execute(self, progress=None, lock=True):
        """Run (or continue) the protocol to its end.

        Parameters
        ----------
        progress : Progress, optional
            Defaults to a :class:`Progress` on stderr.
        lock : bool
            Hold the run directory's lock (:func:`openmm_rings.io.run_lock`) while
            running; False only for a caller that holds it already.

        Returns
        -------
        dict
            The final status (also in ``status.json``).

        Raises
        ------
        ParameterError
            ``--out``, when another process is running in the directory.
        """
        if not lock:
            return self._execute(progress)
        try:
            with io.run_lock(self.directory, wait=False):
                return self._execute(progress)
        except io.RunLocked:
            raise ParameterError(
                "--out",
                f"{self.directory} is being run by another process (it holds "
                f"{self.directory / LOCK_FILE}); wait for it to end or stop it first",
            ) from None

    def _execute(self, progress):
        # Whatever ends the process early (an exception, or the KeyboardInterrupt that
        # Ctrl-C and the CLI's SIGTERM handler raise), at whatever stage (building the
        # minimizer, equilibration, restoring, a step), leaves status.json saying
        # "failed" and why; a resumed run says "running" from its first moment.
        bounded = any("until" in item for item in self.protocol["schedule"])
        progress = progress if progress is not None else Progress(self.total_steps,
                                                                  upper_bound=bounded)
        state = None
        self._running = True
        try:
            minimizer = Minimizer(
                self.assembly, platform=self.platform, **self.protocol["step"]["minimizer"]
            )
            self.platform = minimizer.platform_name
            print(minimizer.describe(), flush=True)
            if (self.directory / CHECKPOINT_FILE).exists():
                state = self._state = self._restore()
                self._write_status(state["cursor"], state["unconverged"], "running")
                # left behind by a stop between the step-0 checkpoint and its removal
                (self.directory / EQUILIBRATION_CHECKPOINT_FILE).unlink(missing_ok=True)
            else:
                state = self._state = self._begin(minimizer)
            self._walk(state, minimizer, progress)
        except BaseException as err:
            interrupt = interruption(err)
            if interrupt is None:
                error = f"{type(err).__name__}: {err}" if str(err) else type(err).__name__
            else:
                error = (f"interrupted by {interrupt}" if str(interrupt)
                         else "interrupted (KeyboardInterrupt)")
            self._write_failure(state, error)
            if interrupt is not None and interrupt is not err:
                # A signal handler's KeyboardInterrupt raised inside an OpenMM (SWIG)
                # call comes back wrapped, as a SystemError caused by it: it is still
                # the stop the user asked for, so the CLI must see it as one (exit 130).
                raise KeyboardInterrupt(*interrupt.args) from err
            raise
        finally:
            with STATUS_LOCK:
                self._running = False
            self._state = None
            if state is not None:
                state["observables"].close()
                state["trajectory"].close()
            progress.close()
        return self._write_status(state["cursor"], state["unconverged"], "done")

    _running = False
    _state = None

    def record_stop(self, reason):
        """Write ``status.json`` = failed with ``reason`` now, from any thread.

        For a signal that arrives while the main thread is inside one long OpenMM call
        (a whole FIRE minimization is one ``step``, minutes on a large jammed system):
        Python runs the signal's handler only when that call returns, and a batch
        scheduler's SIGKILL may come first. The CLI calls this from a thread woken by
        the signal itself (:func:`signal.set_wakeup_fd`); when the main thread gets to
        the handler, :meth:`execute` writes the status again at the step it stopped at.
        """
        with STATUS_LOCK:
            if self._running:
                self._write_failure(self._state, reason)

    def _write_failure(self, state, error):
        """``status.json`` = failed, with the reason, at the last step taken (or stored)."""
        if state is not None:
            cursor, unconverged = state["cursor"], state["unconverged"]
        else:
            cursor, unconverged = self.schedule.start(), 0
            try:
                meta = io.load_checkpoint(self.directory / CHECKPOINT_FILE)[1]
                cursor, unconverged = Cursor(**meta["cursor"]), meta["unconverged"]
            except Exception:  # no checkpoint yet (or an unreadable one): step 0
                pass
        if (self.directory / PROTOCOL_FILE).exists():  # else nothing of the run exists yet
            self._write_status(cursor, unconverged, "failed", error=error)

    def _walk(self, state, minimizer, progress):
        step = self.protocol["step"]
        cursor = state["cursor"]
        ring_index = self.assembly.ring_index
        checkpoint_every = self.protocol["output"]["checkpoint_every"]
        for planned in self.schedule.steps(cursor, checkpoint_every):
            result = quasistatic_step(
                minimizer,
                state["positions"],
                ring_index,
                cursor.box_length,
                planned.box_length,
                step["remap"],
                step["ftol"],
            )
            planned.record(result.evaluation.pressure)
            state["positions"] = result.positions
            state["unconverged"] += int(not result.converged)
            row = self._row(cursor, planned.leg, planned.direction, result)
            state["observables"].append(row)
            jams = planned.direction == COMPRESSION and state["pressure"] <= JAMMING_PRESSURE \
                < row["P"]
            state["pressure"] = row["P"]
            if self._keeps_frame(cursor, planned.ends_leg, jams):
                self.write_frame(state["trajectory"], state["positions"], row)
            progress.update(row)
            if planned.ends_leg:
                progress.leg_done(row)
            if planned.restarts:
                self._checkpoint(state)
                minimizer.restart()

    def _begin(self, minimizer):
        # The tables are created only once the initial state exists; a run stopped
        # during equilibration resumes from equilibration_checkpoint.npz, re-stamped with
        # the protocol's hash before protocol.yaml is rewritten (a resume that adds fields
        # at their defaults), so that a second stop and resume still accept it.
        resume = self._equilibration_state()
        if resume is not None and self.upgraded_from is not None:
            self._save_equilibration_state(resume)
        self._write_description()
        self._write_status(self.schedule.start(), 0, "running")  # also over a failed try's
        initial = self.protocol["initial"]
        assembly = self.assembly
        prepared = equilibrate(
            assembly,
            assembly.positions,
            assembly.box_length,
            initial["equilibration_time"],
            initial["temperature"],
            initial["friction"],
            initial["timestep"],
            seed=self.protocol["system"]["seed"],
            platform_name=initial["platform"] or self.requested_platform,
            center_travel=initial["center_travel"],
            max_duration=initial["max_equilibration_time"],
            progress=self._equilibration_progress if initial["center_travel"] > 0 else None,
            resume=resume,
            checkpoint=self._save_equilibration_state,
        )
        self._write_equilibration(prepared)
        positions = prepared.positions
        result = minimizer.minimize(
            positions, assembly.box_length, ftol=self.protocol["step"]["ftol"]
        )
        cursor = self.schedule.start()
        observables, trajectory = self._open_tables()
        state = {
            "cursor": cursor,
            "positions": result.positions,
            "unconverged": int(not result.converged),
            "observables": observables,
            "trajectory": trajectory,
        }
        row = self._row(cursor, 0, 0, result)
        state["pressure"] = row["P"]
        state["observables"].append(row)
        self.write_frame(state["trajectory"], state["positions"], row)
        self._checkpoint(state)
        (self.directory / EQUILIBRATION_CHECKPOINT_FILE).unlink(missing_ok=True)
        minimizer.restart()
        return state

    def _restore(self):
        arrays, meta = io.load_checkpoint(self.directory / CHECKPOINT_FILE)
        if meta["protocol_sha256"] not in self.protocol_hashes():
            raise ParameterError("--resume", "the checkpoint belongs to another protocol")
        if not np.array_equal(arrays["ring_sizes"], self.assembly.ring_sizes):
            raise RuntimeError("checkpoint rings differ from the regenerated assembly")
        table = self.directory / OBSERVABLES_FILE
        observables = io.ObservablesWriter.resume(table, COLUMNS, meta["rows"])
        return {
            "cursor": Cursor(**meta["cursor"]),
            "positions": arrays["positions"],
            "pressure": float(io.read_observables(table)["P"][-1]),  # of the checkpoint's step
            "unconverged": meta["unconverged"],
            "observables": observables,
            "trajectory": self._resume_frames(meta["frames"]),
        }

    def _row(self, cursor, leg, direction, result):
        row = {"step": cursor.step, "cycle": cursor.cycle, "leg": leg, "direction": direction}
        row.update(
            state_observables(self.assembly, result.positions, cursor.box_length, result.evaluation)
        )
        row.update(
            fnorm=result.fnorm,
            converged=bool(result.converged),
            iterations=result.iterations,
            force_evaluations=result.force_evaluations,
            wall_s=result.wall_time,
            newton_solves=result.newton_solves,
            lambda_min=result.lambda_min,
        )
        return row

    def _keeps_frame(self, cursor, ends_leg, jams):
        output = self.protocol["output"]
        if (ends_leg and output["turning_points"]) or (jams and output["jamming_frames"]):
            return True
        if output["every"] and cursor.step % output["every"] == 0:
            return True
        return self.grid.grid_index(cursor.box_length) in self._frame_points

    def _checkpoint(self, state):
        rows, _ = state["observables"].flush_and_sync()
        state["trajectory"].sync()
        self.save_checkpoint(
            state["cursor"],
            state["positions"],
            rows,
            state["trajectory"].n_frames,
            state["unconverged"],
        )
