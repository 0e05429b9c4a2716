"""``hysteresis.csv``: dP(rho) of the last complete cycle, with both legs' pressures."""

import numpy as np

from openmm_rings.analysis import hysteresis

from ._table import Table

FILE = "hysteresis.csv"
HYSTERESIS_COLUMNS = ("cycle", "rho", "P_compression", "P_decompression", "dP")
COLUMNS = HYSTERESIS_COLUMNS


def compute(analysis):
    """:func:`hysteresis_table` of the run (:class:`.Table`)."""
    return Table(*hysteresis_table(analysis.run))


def cycle_hysteresis(run, cycle_entry):
    """dP(rho) = P_decompression - P_compression of one complete cycle.

    Parameters
    ----------
    run : RunDirectory
    cycle_entry : tuple
        An entry of :attr:`RunDirectory.complete_cycles`.

    Returns
    -------
    rho, delta_pressure : ndarray
        On the densities both legs visit, increasing.
    """
    _, up, down = cycle_entry
    rho, pressure = run.observables["rho"], run.observables["P"]
    return hysteresis(rho[up.rows], pressure[up.rows], rho[down.rows], pressure[down.rows])


def hysteresis_table(run):
    """dP(rho) of the last complete cycle, with both branches' pressures."""
    if not run.complete_cycles:
        return [], ["hysteresis: no complete cycle (a compression followed by a decompression)"]
    entry = run.complete_cycles[-1]
    cycle, up, down = entry
    shared, delta = cycle_hysteresis(run, entry)
    rho, pressure = run.observables["rho"], run.observables["P"]
    p_up = np.interp(shared, rho[up.rows], pressure[up.rows])
    rows = [
        {
            "cycle": cycle,
            "rho": float(r),
            "P_compression": float(p),
            "P_decompression": float(p + d),
            "dP": float(d),
        }
        for r, p, d in zip(shared, p_up, delta, strict=True)
    ]
    return rows, []
