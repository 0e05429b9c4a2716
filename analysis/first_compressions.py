"""First compressions of one start side by side: rho_J, Z_J, rho_b and P(rho) per run.

For runs that differ in one setting (the step size alpha, the minimizer, the seed), each
analysed first (``openmm-rings analyze RUN``: its ``analysis/branches.csv`` and
``analysis/jamming.csv``): one CSV row per run with rho_J, the jamming step's P, Z_J
with and without rattlers (2-core), the held rho_J (the onset from which P stays above
P_J: a compression can jam, unjam and jam again), Z there and Z at P = 1e-3
(:func:`openmm_rings.analysis.value_at_pressure`), rho_b from the chi_a rule and the B
maximum (each NaN where the compression stops within
:data:`openmm_rings.analysis.PEAK_MARGIN` of it: a maximum at the run's end is where it
stopped, not a buckling density), the number of steps, the minimizer's wall time, its
Newton solves and its first-order (FIRE) iterations; P
interpolated at common densities (``--densities``, linear in ln rho between the steps;
NaN outside the steps run); a figure of P(rho) (``--figure``) and one of Z against P on
the jammed steps (``--z-figure``), where the jamming steps' Z_J sit on each run's Z(P) curve.

An input may also be the CSV of ``benchmarks/lammps_crosscheck.py`` (LAMMPS on the same
start and boxes): its row is computed from the LAMMPS columns by the same functions
(:mod:`openmm_rings.analysis`), with the LAMMPS iterations in place of the solves.

    python analysis/first_compressions.py RUN_A RUN_B ... --labels "0.99" "0.998" \\
        --out docs/reproduction/stepsize/stepsize.csv --figure docs/reproduction/stepsize/P.png
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from openmm_rings.analysis import (
    JAMMING_PRESSURE,
    REFERENCE_PRESSURE,
    buckling_density,
    bulk_modulus,
    held_jamming,
    interior_peak,
    jamming_density,
    z_at_jamming,
)
from openmm_rings.io import atomic_write_csv, read_observables


def row(run, label, densities):
    """The comparison row of one analysed run directory or LAMMPS cross-check CSV."""
    if run.suffix == ".csv":
        return lammps_row(run, label, densities)
    branches = list(csv.DictReader(open(run / "analysis" / "branches.csv")))
    jamming = list(csv.DictReader(open(run / "analysis" / "jamming.csv")))
    obs = read_observables(run / "observables.csv")
    first = obs["leg"] == 0
    rho, pressure = obs["rho"][first], obs["P"][first]
    out = {"run": label, "steps": int(branches[0]["steps"]),
           "rho_J": float(branches[0]["rho_J"]), "P_J": float(jamming[0]["P"]),
           "Z_J": float(branches[0]["Z_J"]), "Z_J_no_rattlers": _float(jamming[0]["Z_2"]),
           "rattlers": _count(_float(jamming[0]["rattlers_2"])),
           **_held(rho, pressure, obs["Z"][first]),
           "rho_b": interior_peak(float(branches[0]["rho_b"]), rho[-1]),
           "rho_B_max": interior_peak(float(branches[0]["rho_B_max"]), rho[-1]),
           "wall_s": float(np.sum(obs["wall_s"][first])),
           "solves": int(np.sum(obs["newton_solves"][first])),
           "iterations": int(np.sum(obs["iterations"][first]))}
    return _with_pressures(out, rho, pressure, obs["Z"][first], densities)


def lammps_row(path, label, densities):
    """The comparison row of a ``benchmarks/lammps_crosscheck.py`` CSV (its LAMMPS columns)."""
    table = list(csv.DictReader(open(path)))
    column = {k: np.array([_float(r[k]) for r in table])
              for k in ("rho", "P_lammps", "Z_lammps", "Z_2_lammps", "rattlers_lammps",
                        "chi_a_lammps", "wall_s_lammps", "iterations_lammps")}
    rho, pressure = column["rho"], column["P_lammps"]
    rho_j = jamming_density(rho, pressure, JAMMING_PRESSURE)
    k = int(np.flatnonzero(rho == rho_j)[0]) if np.isfinite(rho_j) else None
    modulus = bulk_modulus(rho, pressure)
    out = {"run": label, "steps": len(table), "rho_J": rho_j,
           "P_J": float(pressure[k]) if k is not None else float("nan"),
           "Z_J": z_at_jamming(rho, pressure, column["Z_lammps"], JAMMING_PRESSURE),
           "Z_J_no_rattlers": float(column["Z_2_lammps"][k]) if k is not None else float("nan"),
           "rattlers": _count(column["rattlers_lammps"][k]) if k is not None else -1,
           **_held(rho, pressure, column["Z_lammps"]),
           "rho_b": interior_peak(buckling_density(
               rho, column["chi_a_lammps"], rho_j if np.isfinite(rho_j) else None), rho[-1]),
           "rho_B_max": interior_peak(float(rho[np.argmax(modulus)]), rho[-1]),
           "wall_s": float(np.sum(column["wall_s_lammps"])), "solves": 0,
           "iterations": int(np.sum(column["iterations_lammps"]))}
    return _with_pressures(out, rho, pressure, column["Z_lammps"], densities)


def _held(rho, pressure, z):
    """rho_J_held, Z_held and Z_P_ref (:func:`openmm_rings.analysis.held_jamming`)."""
    values = held_jamming(rho, pressure, z, JAMMING_PRESSURE, REFERENCE_PRESSURE)
    return dict(zip(("rho_J_held", "Z_held", "Z_P_ref"), values, strict=True))


def _float(text):
    """A CSV cell as a float; NaN for an empty one (no frame kept at rho_J, or a column
    an older cross-check did not write)."""
    return float(text) if text != "" else float("nan")


def _count(value):
    """A rattler count read as a float; -1 where the cell was empty (NaN)."""
    return int(value) if np.isfinite(value) else -1


def _with_pressures(out, rho, pressure, z, densities):
    for d in densities:
        out[f"P({d:g})"] = float(np.interp(np.log(d), np.log(rho), pressure, np.nan, np.nan))
    return out, (rho, pressure, z)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--labels", nargs="+", help="one per run (default: directory names)")
    p.add_argument("--densities", nargs="+", type=float, default=[0.100, 0.105, 0.110])
    p.add_argument("--out", type=Path, required=True, help="CSV of the rows")
    p.add_argument("--figure", type=Path, help="PNG of P(rho), log P")
    p.add_argument("--z-figure", type=Path, help="PNG of Z against P on the jammed steps")
    args = p.parse_args(argv)
    labels = args.labels or [run.name for run in args.runs]
    if len(labels) != len(args.runs):
        print("error: --labels: give one label per run", file=sys.stderr)
        return 2
    rows, curves = zip(*(row(r, lab, args.densities) for r, lab in zip(args.runs, labels,
                                                                       strict=True)),
                       strict=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(args.out, rows)
    for r in rows:
        print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                        for k, v in r.items()))
    if args.figure:
        _plot_pressure(args.figure, labels, curves)
    if args.z_figure:
        _plot_contacts(args.z_figure, labels, curves, rows)
    return 0


def _axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(5, 3.6))


def _plot_pressure(path, labels, curves):
    fig, ax = _axes()
    for label, (rho, pressure, _) in zip(labels, curves, strict=True):
        ax.semilogy(rho, np.maximum(pressure, 1e-12), ".-", ms=3, lw=0.8, label=label)
    ax.set_xlabel(r"$\rho$")
    ax.set_ylabel("P")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)


def _plot_contacts(path, labels, curves, rows):
    """Z(P) over the steps with P > P_J, in step order; open circles: each run's first
    jamming (Z_J), filled: the onset it stays jammed from."""
    fig, ax = _axes()
    for label, (rho, pressure, z), row in zip(labels, curves, rows, strict=True):
        jammed = pressure > JAMMING_PRESSURE  # NaN elsewhere: the line breaks where it unjams
        (line,) = ax.semilogx(np.where(jammed, pressure, np.nan), np.where(jammed, z, np.nan),
                              ".-", ms=3, lw=0.8, label=label)
        if np.isfinite(row["rho_J"]):
            ax.plot(row["P_J"], row["Z_J"], "o", mfc="none", color=line.get_color())
        if np.isfinite(row["rho_J_held"]):
            k = int(np.flatnonzero(rho == row["rho_J_held"])[0])
            ax.plot(pressure[k], z[k], "o", color=line.get_color())
    ax.axvline(REFERENCE_PRESSURE, color="0.6", lw=0.6, ls=":")
    ax.set_xlabel("P")
    ax.set_ylabel("Z (all rings)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)


if __name__ == "__main__":
    sys.exit(main())
