"""Voronoi order of first compressions at their start, at jamming and at their end.

Issue 18, item 1: at 100 rings, rho_J and Z_J of a first compression scatter over starts
by more than a long preparation moves them. Does the order of the packing account for
it? For each run (its directory with ``trajectory.nc``, and its ``openmm-rings analyze``
tables), this gives the Voronoi defect content N_def = sum |6 - z| / 2 over the rings'
grid-Voronoi cells (as ``defects.csv``; SPEC section 6) at the quenched start (frame 0),
at the jamming step (the frame
``jamming.csv`` names for the first leg: ``output.jamming_frames``) and at the last
frame of the first compression, next to rho_J, Z_J with and without rattlers and rho_b;
then, per group of runs (``--groups``, e.g. the system), Spearman's rank correlation of
rho_J and Z_J with N_def at the start and at jamming::

    L=docs/reproduction/live; A=docs/reproduction
    python $A/preparation/order_at_jamming.py \\
        $L/seeds_100/seed-1_system-M0=$A/seeds_100/seed-1_system-M0 \\
        $L/equilibrated_M0=$A/preparation/equilibrated_M0 \\
        --labels "seed 1 (20 tau)" "seed 1 (1.01 diameters)" --groups M0 M0 \\
        --out $A/preparation/order_at_jamming.csv

An entry is ``RUN`` (tables in ``RUN/analysis``) or ``RUN=TABLES``.
"""

import argparse
import csv
from pathlib import Path

from scipy.stats import spearmanr

from openmm_rings.results.rundir import RunDirectory
from openmm_rings.results.structure import FrameStructures


def row(entry, label, group):
    """The order row of one ``RUN`` or ``RUN=TABLES`` entry."""
    path, _, tables = entry.partition("=")
    path = Path(path)
    tables = Path(tables) if tables else path / "analysis"
    jamming = next(r for r in csv.DictReader(open(tables / "jamming.csv")) if r["leg"] == "0")
    branch = next(csv.DictReader(open(tables / "branches.csv")))  # the first compression
    run = RunDirectory(path)
    structures = FrameStructures(run)
    return {"run": label, "group": group, "rho_J": float(jamming["rho_J"]),
            "Z_J": float(jamming["Z"]), "Z_J_no_rattlers": float(jamming["Z_2"]),
            "rho_b": float(branch["rho_b"]),
            "N_def_start": structures(0).defect_content,
            "N_def_J": structures(int(jamming["frame"])).defect_content,
            "N_def_end": structures(run.frames_of_leg(run.first_compression)[-1]).defect_content,
            "rings": run.n_rings}


def correlations(rows):
    """Spearman's rho of rho_J and Z_J with N_def, per group of three or more runs.

    Returns
    -------
    dict
        ``{group: {(order, value): rho}}`` for order ``N_def_start`` and ``N_def_J``
        and value ``rho_J``, ``Z_J`` and ``Z_J_no_rattlers``.
    """
    out = {}
    for group in dict.fromkeys(r["group"] for r in rows):
        mine = [r for r in rows if r["group"] == group]
        if len(mine) < 3:
            continue
        out[group] = {
            (order, key): float(spearmanr([r[order] for r in mine],
                                          [r[key] for r in mine]).statistic)
            for order in ("N_def_start", "N_def_J")
            for key in ("rho_J", "Z_J", "Z_J_no_rattlers")}
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="RUN[=TABLES]")
    parser.add_argument("--labels", nargs="+", required=True)
    parser.add_argument("--groups", nargs="+", required=True)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    if not len(args.runs) == len(args.labels) == len(args.groups):
        parser.error("give one label and one group per run")
    rows = [row(*entry) for entry in zip(args.runs, args.labels, args.groups, strict=True)]
    with open(args.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    for r in rows:
        print(f"{r['group']} {r['run']}: rho_J {r['rho_J']:.4f} Z_J {r['Z_J']:.2f} "
              f"({r['Z_J_no_rattlers']:.2f}) N_def {r['N_def_start']:g} / "
              f"{r['N_def_J']:g} / {r['N_def_end']:g}")
    for group, values in correlations(rows).items():
        print(f"{group}: Spearman " + ", ".join(f"{key} ~ {order} {value:+.2f}"
                                                for (order, key), value in values.items()))


if __name__ == "__main__":
    main()
