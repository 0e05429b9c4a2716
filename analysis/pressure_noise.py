"""How the cycle-to-cycle change of the pressure scales with the number of rings.

The limit-cycle rule (SPEC section 4) stops a cyclic protocol when P at the probe
densities changes by less than a tolerance from one cycle to the next, and the tolerance
must scale with system size as that change does. This script measures the scaling
inside one run: at every density where consecutive cycles both keep a frame (the same
leg direction), the box is cut into k x k cells (k = 1 is the whole box), each ring is
given the cell of its centre in the earlier frame, and the pressure of each cell (the
mean monomer pressure P_m over the cell's monomers, :func:`openmm_rings.analysis.region_pressure`)
is compared between the two frames. If the change is a sum of independent local
rearrangements at a fixed rate per ring, its rms over cells falls as m^(-1/2) with the
number m of rings in a cell, and a whole system of n rings changes by the same law; one
system-spanning event would give an rms independent of m.

One CSV row per k: cells, mean rings per cell, rms and median |dP| over all cells and
frame pairs, and the number of samples; the fitted exponent of rms against m (log-log,
least squares) and its prediction at m = 100 and 1000 rings are printed and written to
``--summary``. The run needs exact frames (``positions``) at repeated densities, as
``output.densities`` and turning points give.

    python analysis/pressure_noise.py RUN --cycles 9 15 --cells 1 2 3 4 5 \\
        --out docs/reproduction/limit_cycle_rule/pressure_noise.csv \\
        --figure docs/reproduction/limit_cycle_rule/pressure_noise.png
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from openmm_rings.analysis import (
    JAMMING_PRESSURE,
    grid_regions,
    monomer_pressure,
    region_pressure,
    ring_centers,
)
from openmm_rings.io import atomic_write_csv
from openmm_rings.results.rundir import RunDirectory

COLUMNS = ("cells", "regions", "rings_per_region", "rms_dP", "median_abs_dP", "samples")


def frame_pairs(run, first_cycle, last_cycle, min_pressure=JAMMING_PRESSURE):
    """Frames at one density and leg direction on consecutive cycles, both jammed.

    Returns
    -------
    list of (int, int, float)
        ``(earlier frame, later frame, rho)``; the later frame's cycle runs from
        ``first_cycle + 1`` to ``last_cycle``; both frames have P > ``min_pressure``
        (an unjammed pair has dP = 0 in every cell, which says nothing of the noise).
    """
    pairs = []
    pressure = dict(zip(run.frames["frame"], run.frames["P"], strict=True))
    for rho in sorted(set(np.round(run.frames["rho"], 5))):
        for direction in (1, -1):
            by_cycle = {leg.cycle: frame for frame, leg in run.frames_at_density(rho, direction)
                        if first_cycle <= leg.cycle <= last_cycle
                        and pressure[frame] > min_pressure}
            pairs += [(by_cycle[c - 1], by_cycle[c], float(rho))
                      for c in sorted(by_cycle) if c - 1 in by_cycle]
    return pairs


def cell_changes(run, pairs, cells):
    """dP of every cell over every frame pair, for each grid of ``cells``.

    Returns
    -------
    dict of int to (ndarray, float)
        ``k -> (changes, mean rings per cell)``; changes over cells that hold a ring in
        both frames.
    """
    ring_index, assembly = run.ring_index, run.assembly()
    out = {k: [] for k in cells}
    pressures = {}

    def pressure_of(frame):
        if frame not in pressures:
            length = run.box_length(frame)
            evaluation = assembly.evaluate(run.positions(frame), length)
            pressures[frame] = monomer_pressure(evaluation.monomer_virial, length)
        return pressures[frame]

    for before, after, _ in pairs:
        centers = ring_centers(run.positions(before), ring_index, run.box_length(before))
        for k in cells:
            labels = grid_regions(centers, run.box_length(before), k)[ring_index]
            p_before, counts = region_pressure(pressure_of(before), labels, k * k)
            p_after, _ = region_pressure(pressure_of(after), labels, k * k)
            held = counts > 0
            out[k].append(p_after[held] - p_before[held])
    return {k: (np.concatenate(changes), run.n_rings / (k * k)) for k, changes in out.items()}


def scaling(rows):
    """Exponent and prefactor of rms_dP = a m^b (least squares in log-log)."""
    m = np.array([r["rings_per_region"] for r in rows])
    rms = np.array([r["rms_dP"] for r in rows])
    slope, intercept = np.polyfit(np.log(m), np.log(rms), 1)
    return float(slope), float(np.exp(intercept))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path, help="run directory with exact frames")
    p.add_argument("--cycles", nargs=2, type=int, required=True, metavar=("FIRST", "LAST"),
                   help="cycles compared: pairs (c - 1, c) for c in FIRST+1 .. LAST")
    p.add_argument("--cells", nargs="+", type=int, default=[1, 2, 3, 4, 5],
                   help="cells per side of each grid (default 1 2 3 4 5)")
    p.add_argument("--out", type=Path, required=True, help="CSV, one row per grid")
    p.add_argument("--summary", type=Path, help="JSON: exponent, prefactor, predictions")
    p.add_argument("--figure", type=Path, help="PNG of rms dP against rings per cell")
    args = p.parse_args(argv)
    run = RunDirectory(args.run)
    if not run.has_precise_positions:
        p.error(f"{args.run}: the trajectory holds no exact positions; P_m needs them")
    pairs = frame_pairs(run, *args.cycles)
    if not pairs:
        p.error(f"{args.run}: no density has frames on consecutive cycles in {args.cycles}")
    changes = cell_changes(run, pairs, args.cells)
    rows = [{"cells": k, "regions": k * k, "rings_per_region": m,
             "rms_dP": float(np.sqrt(np.mean(d**2))), "median_abs_dP": float(np.median(np.abs(d))),
             "samples": int(d.size)} for k, (d, m) in sorted(changes.items())]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(args.out, rows, fieldnames=COLUMNS)
    exponent, prefactor = scaling(rows)
    summary = {"run": str(args.run), "cycles": args.cycles, "frame_pairs": len(pairs),
               "densities": sorted({rho for _, _, rho in pairs}),
               "exponent": exponent, "prefactor": prefactor,
               "rms_dP_at_100_rings": prefactor * 100**exponent,
               "rms_dP_at_1000_rings": prefactor * 1000**exponent}
    print(json.dumps(summary, indent=1))
    if args.summary:
        args.summary.write_text(json.dumps(summary, indent=1) + "\n")
    if args.figure:
        _figure(rows, exponent, prefactor, args.figure)
    return 0


def _figure(rows, exponent, prefactor, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = np.array([r["rings_per_region"] for r in rows])
    fig, ax = plt.subplots(figsize=(4.5, 3.5))
    ax.loglog(m, [r["rms_dP"] for r in rows], "o", label="rms dP over cells")
    ax.loglog(m, [r["median_abs_dP"] for r in rows], "s", mfc="none", label="median |dP|")
    grid = np.geomspace(m.min(), m.max(), 50)
    ax.loglog(grid, prefactor * grid**exponent, "-", label=f"fit: m^{exponent:.2f}")
    ax.loglog(grid, prefactor * m.max() ** (exponent + 0.5) * grid**-0.5, ":", color="gray",
              label="m^-1/2")
    ax.set_xlabel("rings per cell, m")
    ax.set_ylabel("cycle-to-cycle change of P")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)


if __name__ == "__main__":
    sys.exit(main())
