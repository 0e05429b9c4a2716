"""Tables of a run from its observables alone: limit-cycle convergence, hysteresis.

Like :mod:`.structure`, table functions return ``(rows, notes)``; :func:`write_table`
writes rows to CSV.
"""

import csv

import numpy as np

from openmm_rings.analysis import hysteresis

LIMIT_CYCLE_COLUMNS = ("probe", "cycle", "direction", "leg", "rho", "P", "dP_previous")
HYSTERESIS_COLUMNS = ("cycle", "rho", "P_compression", "P_decompression", "dP")
AUTO_PROBES = 4
"""Probe densities chosen when neither the caller nor the protocol names any."""


def write_table(path, rows, columns):
    """Write rows (dicts) to a CSV file with the given columns, floats with ``repr``."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_text(row.get(name, "")) for name in columns])


def _text(value):
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, float | np.floating):
        return repr(float(value))
    return str(value)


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
