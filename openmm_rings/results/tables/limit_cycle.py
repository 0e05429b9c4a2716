"""``limit_cycle.csv``: P at probe densities per leg, and its change since the last cycle."""

import numpy as np

from ._table import Table

FILE = "limit_cycle.csv"
LIMIT_CYCLE_COLUMNS = ("probe", "cycle", "direction", "leg", "rho", "P", "dP_previous")
COLUMNS = LIMIT_CYCLE_COLUMNS
AUTO_PROBES = 4
"""Probe densities chosen when neither the caller nor the protocol names any."""


def compute(analysis):
    """:func:`limit_cycle_table` at the analysis' probes (:class:`.Table`)."""
    return Table(*limit_cycle_table(analysis.run, analysis.probes))


def probe_densities(run, requested=None):
    """Densities at which to follow P from cycle to cycle.

    The first non-empty of: ``requested``, the protocol's ``until`` probes, its
    ``output.densities``, and :data:`AUTO_PROBES` densities evenly spread over the
    compression leg of the last complete cycle between its jamming density (or its
    start) and its end.

    Returns
    -------
    list of float
        Increasing.
    """
    for choice in (requested, run.probe_densities(), run.frame_densities()):
        if choice:
            return sorted(float(rho) for rho in choice)
    legs = [up for _, up, _ in run.complete_cycles] or [
        leg for leg in run.legs if leg.direction == 1
    ]
    if not legs:
        return []
    rows = legs[-1].own_rows
    rho, pressure = run.observables["rho"][rows], run.observables["P"][rows]
    jammed = np.flatnonzero(pressure > 1e-6)
    low = rho[jammed[0]] if jammed.size else rho[0]
    targets = np.linspace(low, rho[-1], AUTO_PROBES + 2)[1:-1]
    return sorted({float(rho[np.argmin(np.abs(rho - target))]) for target in targets})


def limit_cycle_table(run, probes):
    """P at each probe density on every leg that reaches it, and its change per cycle.

    ``dP_previous`` is P minus P at the same probe on the previous leg of the same
    direction (the previous cycle in a plain cyclic protocol); NaN on the first.
    """
    rows, notes = [], []
    cycles = {leg.cycle for leg in run.legs if leg.direction == 1}
    if len(cycles) < 2:
        notes.append("limit-cycle convergence: fewer than two cycles, nothing to compare")
    previous = {}
    for leg in run.legs:
        for probe in probes:
            row_index = run.row_at_density(leg, probe)
            if row_index is None:
                continue
            pressure = float(run.observables["P"][row_index])
            before = previous.get((probe, leg.direction))
            rows.append(
                {
                    "probe": probe,
                    "cycle": leg.cycle,
                    "direction": leg.direction,
                    "leg": leg.number,
                    "rho": float(run.observables["rho"][row_index]),
                    "P": pressure,
                    "dP_previous": float("nan") if before is None else pressure - before,
                }
            )
            previous[(probe, leg.direction)] = pressure
    for probe in probes:
        if not any(row["probe"] == probe for row in rows):
            notes.append(f"limit-cycle convergence: no leg reaches the probe rho = {probe:.6g}")
    return rows, notes
