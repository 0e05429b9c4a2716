"""The tables of a run: one module per table, and the registry that lists them.

Every table module has the same shape::

    FILE = "name.csv"           # the file it is written to, in RUN_DIR/analysis/
    COLUMNS = (...)             # its columns, in order
    def compute(analysis): ...  # RunAnalysis -> Table(rows, notes, arrays=None)

``compute`` takes a :class:`~openmm_rings.results.run_analysis.RunAnalysis`, which
holds the run, its options (densities, grid, p_J) and the cached frame structures;
the table's own function (``branch_table``, ``defect_table``, ...) sits beside it for
callers that have only the arrays. :data:`TABLES` is the registry that ``analyze``,
the figure scripts and the report iterate. Adding a table is one file here and one
line in :data:`TABLES`.
"""

from . import (
    branches,
    cycles,
    d2min,
    defects,
    frame_series,
    hysteresis,
    jamming,
    limit_cycle,
    memory,
    monomer_stress,
    stroboscopic,
)
from ._table import Table, write_table

TABLES = {
    "branches": branches,
    "cycles": cycles,
    "memory": memory,
    "limit_cycle": limit_cycle,
    "hysteresis": hysteresis,
    "jamming": jamming,
    "stroboscopic": stroboscopic,
    "defects": defects,
    "frame_series": frame_series,
    "d2min": d2min,
    "monomer_stress": monomer_stress,
}
"""Table name -> module, in the order ``analyze`` writes them."""

# Kept importable from here: tests and scripts call these with arrays or a run.
from .limit_cycle import limit_cycle_table, probe_densities  # noqa: E402

__all__ = ["TABLES", "Table", "limit_cycle_table", "probe_densities", "write_table"]
