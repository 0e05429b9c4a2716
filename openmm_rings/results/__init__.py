"""From a run directory to the paper's tables and figures (SPEC sections 5-7).

- :mod:`.rundir`: :class:`RunDirectory`, a run read through
  :class:`openmm_rings.io.rundir.RunRecord`, frames joined to their observables rows
  (leg, direction, cycle); :mod:`.legs` cuts the rows into legs;
- :mod:`.tables`: one module per table (``FILE``, ``COLUMNS``, ``compute(analysis)``)
  and the registry :data:`~.tables.TABLES` of them;
- :mod:`.structure`: the structure of each frame (shapes, Voronoi), cached, and the
  frames that the frame-level tables compare;
- :mod:`.run_analysis`: :class:`RunAnalysis` and :func:`analyze` (``openmm-rings
  analyze``);
- :mod:`.plots`, :mod:`.panels`, :mod:`.maps`: drawing primitives, curve panels and
  configuration panels; :mod:`.figures`: one module per paper figure (Figs. 1-5) and
  the registry :data:`~.figures.FIGURES` of them;
- :mod:`.snapshots`: frame snapshots and movies (``openmm-rings render``);
- :mod:`.commands`, :mod:`.options`, :mod:`.scripts`: the subcommands and the
  per-figure scripts of ``analysis/``.

The names below are imported on first use, so that importing one submodule (the
sweep summary needs only two tables) does not load matplotlib.
"""

import importlib

_EXPORTS = {
    "BRANCH_COLUMNS": "tables.branches",
    "CYCLE_COLUMNS": "tables.cycles",
    "branch_table": "tables.branches",
    "branches": "legs",
    "compare_branches": "tables.memory",
    "cycle_table": "tables.cycles",
    "MEMORY_COLUMNS": "tables.memory",
    "memory_table": "tables.memory",
    "TABLES": "tables",
    "FIGURES": "figures",
    "Leg": "legs",
    "RunDirectory": "rundir",
    "RunAnalysis": "run_analysis",
    "analyze": "run_analysis",
    "figure_compression": "figures",
    "figure_cycles": "figures",
    "figure_hysteresis": "figures",
    "figure_memory": "figures",
    "figure_stroboscopic": "figures",
    "write_run_figures": "figures",
    "parse_frames": "snapshots",
    "render": "snapshots",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
