"""Starting a sweep's runs from the same-named runs of another sweep (``sweep --from``).

A sweep taken past its end (a later target density, more cycles) shares its first steps
with the sweep it extends. :func:`fork_runs` starts each run of the new sweep that has
not started yet as a fork (:func:`openmm_rings.protocol.fork.fork`) of the same-named run
of the old sweep directory, at the last step both share that ends a leg or a checkpoint
interval and has an exact frame; the sweep then resumes the forks. A fork continues its
source bit for bit on the same platform, so the new sweep holds what running it from the
start would hold, without the shared steps' cost. With ``--at-step 0`` each run starts
from its namesake's prepared state instead, and may differ from it in ``step`` and
``output`` (:mod:`openmm_rings.protocol.fork`): another minimizer or step size from the
same starts.
"""

import tempfile
from pathlib import Path

import yaml

from openmm_rings.errors import ParameterError
from openmm_rings.io.layout import CHECKPOINT_FILE, PROTOCOL_FILE
from openmm_rings.protocol.fork import fork
from openmm_rings.protocol.prepare import holds_files


def fork_runs(sweep, directory, source, at_step=None):
    """Fork every run of ``sweep`` not yet in ``directory`` from its namesake in ``source``.

    Parameters
    ----------
    sweep : openmm_rings.sweep.spec.Sweep
    directory : str or Path
        The new sweep directory.
    source : str or Path
        The old sweep directory (its runs finished or not; only what their checkpoints
        counted is read).
    at_step : int, optional
        Fork every run at this step (``sweep --at-step``); 0 starts each from its
        namesake's prepared state even where ``step`` or ``output`` differ (a
        minimizer or step-size comparison from the same starts).

    Returns
    -------
    list of (str, int or None, str)
        Per run: its name, the step it was forked at (None if it was not) and why not
        (empty when forked): started already, no run of that name in ``source``, or the
        fork's own error (the protocols differ in a shared section; step 0 is then still
        shared when only the schedule differs, or, with ``at_step=0``, the step or
        output section).
    """
    directory, source = Path(directory), Path(source)
    directory.mkdir(parents=True, exist_ok=True)
    out = []
    for run in sweep.runs:
        target, origin = directory / run.name, source / run.name
        if holds_files(target):
            out.append((run.name, None, "started already"))
            continue
        if not (origin / CHECKPOINT_FILE).is_file():
            out.append((run.name, None, f"no run {origin}"))
            continue
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / PROTOCOL_FILE
            path.write_text(yaml.safe_dump(run.protocol, sort_keys=False))
            try:
                forked = fork(path, target, origin, at_step)
            except ParameterError as error:
                out.append((run.name, None, str(error)))
                continue
        out.append((run.name, forked.forked_from["step"], ""))
    return out
