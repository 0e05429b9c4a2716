"""From a run directory to the paper's tables and figures (SPEC sections 5-7).

- :mod:`.rundir`: :class:`RunDirectory`, read-only access to a run, frames joined to
  their observables rows (leg, direction, cycle);
- :mod:`.branches`: per-leg, per-cycle and leg-against-leg (memory) tables from the
  observables;
- :mod:`.tables`: limit-cycle convergence and hysteresis from the observables;
- :mod:`.structure`: frame-level tables (stroboscopic series, defects, frame series,
  monomer stress, D2min);
- :mod:`.run_analysis`: :class:`RunAnalysis` and :func:`analyze` (``openmm-rings
  analyze``);
- :mod:`.plots`, :mod:`.panels`, :mod:`.maps`, :mod:`.figures`: drawing primitives,
  curve panels, configuration panels and the paper's Figs. 1-5;
- :mod:`.snapshots`: frame snapshots and movies (``openmm-rings render``);
- :mod:`.commands`, :mod:`.options`, :mod:`.scripts`: the subcommands and the
  per-figure scripts of ``analysis/``.

The names below are imported on first use, so that importing one submodule (the
sweep summary needs only :mod:`.branches`) does not load matplotlib.
"""

import importlib

_EXPORTS = {
    "BRANCH_COLUMNS": "branches",
    "CYCLE_COLUMNS": "branches",
    "branch_table": "branches",
    "branches": "branches",
    "compare_branches": "branches",
    "cycle_table": "branches",
    "MEMORY_COLUMNS": "branches",
    "memory_table": "branches",
    "Leg": "rundir",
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
