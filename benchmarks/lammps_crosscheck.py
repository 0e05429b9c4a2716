"""Cross-check a run's first compression against LAMMPS: same start, same boxes.

LAMMPS starts from the run's quenched state (frame 0, float64 positions) and follows
the box sides L of the run's first compression leg step by step: ``change_box ... remap``
(affine, as the run's ``remap: affine``), then ``minimize`` to the same force
tolerance. Each LAMMPS state is measured with the same numpy float64 observables as
the run (P, E, Z, |F|_2), so the comparison is between two minimizers, not two
evaluators. Before jamming both must give P ~ 0; past jamming the two minimizers land
in different nearby minima, so P(rho) agrees statistically, not step by step.

``--styles cg,fire`` runs LAMMPS ``cg`` (the paper's minimizer) and, when a step stops
above the tolerance (LAMMPS's line search gives up near jamming), continues that step
with ``fire`` from where ``cg`` stopped.

Usage::

    python benchmarks/lammps_crosscheck.py RUN_DIR --out docs/reproduction/lammps_crosscheck.csv

Writes the CSV, a PNG of P(rho) beside it, and prints rho_J and Z_J of both.
"""

import argparse
import csv
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).parent
COLUMNS = ("step", "rho", "L", "P_run", "P_lammps", "E_run", "E_lammps", "Z_run",
           "Z_lammps", "fnorm_lammps", "converged_lammps", "iterations_lammps",
           "styles_lammps", "wall_s_lammps")


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir", type=Path)
    p.add_argument("--out", type=Path, required=True, help="CSV to write")
    p.add_argument("--styles", default="cg,fire", help="LAMMPS min_styles, tried in turn")
    p.add_argument("--max-steps", type=int, default=None, help="stop after this many steps")
    p.add_argument("--max-iterations", type=int, default=200000)
    p.add_argument("--jamming-pressure", type=float, default=1e-6, help="P_J")
    return p.parse_args(argv)


def _lammps_environment():
    """Re-run with the venv's lib on LD_LIBRARY_PATH (LAMMPS's MPI library lives there)."""
    lib = str(Path(sys.prefix) / "lib")
    if lib in os.environ.get("LD_LIBRARY_PATH", "").split(":"):
        return
    env = dict(os.environ, LD_LIBRARY_PATH=":".join(
        p for p in (lib, os.environ.get("LD_LIBRARY_PATH")) if p))
    os.execve(sys.executable, [sys.executable, *sys.argv], env)


def first_above(rho, pressure, threshold):
    """First density whose pressure exceeds ``threshold`` (NaN if none), and its index."""
    for k, (r, p) in enumerate(zip(rho, pressure, strict=True)):
        if p > threshold:
            return r, k
    return float("nan"), None


def main(argv=None):
    args = parse(argv)
    _lammps_environment()

    import numpy as np
    from lammps_rings import LammpsRings

    from openmm_rings.protocol.observe import state_observables
    from openmm_rings.results import RunDirectory

    run = RunDirectory(args.run_dir)
    ftol = float(run.protocol["step"]["ftol"])
    if run.protocol["step"].get("remap", "affine") != "affine":
        sys.exit("the cross-check follows affine remapping; this run remaps ring centres")
    leg = run.first_compression
    frames = run.frames
    start = int(frames["frame"][np.flatnonzero(frames["step"] == 0)[0]])
    assembly = run.assembly()
    obs = run.observables
    rows = leg.own_rows[: args.max_steps]
    styles = args.styles.split(",")

    lmp = LammpsRings(assembly, run.positions(start), run.box_length(start))
    out = []
    t_total = time.perf_counter()
    for row in rows:
        lmp.scale_box(float(obs["L"][row]) / lmp.box_length)
        t0 = time.perf_counter()
        used, iterations = [], 0
        for style in styles:
            result = lmp.minimize(style, ftol=ftol, max_iterations=args.max_iterations)
            used.append(style)
            iterations += result["iterations"]
            positions = lmp.positions
            evaluation = assembly.evaluate(positions, lmp.box_length)
            if evaluation.fnorm < ftol:
                break
        wall = time.perf_counter() - t0
        state = state_observables(assembly, positions, lmp.box_length, evaluation)
        out.append({
            "step": int(obs["step"][row]), "rho": state["rho"], "L": lmp.box_length,
            "P_run": float(obs["P"][row]), "P_lammps": state["P"],
            "E_run": float(obs["E"][row]), "E_lammps": state["E"],
            "Z_run": float(obs["Z"][row]), "Z_lammps": state["Z"],
            "fnorm_lammps": evaluation.fnorm, "converged_lammps": evaluation.fnorm < ftol,
            "iterations_lammps": iterations, "styles_lammps": "+".join(used),
            "wall_s_lammps": wall,
        })
        r = out[-1]
        print(f"step {r['step']:5d} rho {r['rho']:.5f}  P run {r['P_run']:+.3e}"
              f"  lammps {r['P_lammps']:+.3e}  |F| {r['fnorm_lammps']:.1e} {r['styles_lammps']}",
              flush=True)
    lmp.close()

    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(out)

    rho = [r["rho"] for r in out]
    summary = {}
    for who in ("run", "lammps"):
        pressure = [r[f"P_{who}"] for r in out]
        rho_j, k = first_above(rho, pressure, args.jamming_pressure)
        z_j = out[k][f"Z_{who}"] if k is not None else float("nan")
        below = [abs(p) for p in pressure[:k]] if k is not None else [abs(p) for p in pressure]
        summary[who] = (rho_j, z_j, max(below, default=float("nan")))
        print(f"{who:7s} rho_J = {rho_j:.5f}  Z_J = {z_j:.3f}  max|P| before rho_J = "
              f"{summary[who][2]:.2e}")
    unconverged = sum(not r["converged_lammps"] for r in out)
    print(f"LAMMPS: {len(out)} steps, {unconverged} above ftol = {ftol:g}, "
          f"{time.perf_counter() - t_total:.0f} s")
    _plot(out, args.out.with_suffix(".png"), run.name, summary)


def _plot(rows, path, name, summary):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rho = [r["rho"] for r in rows]
    fig, ax = plt.subplots(figsize=(5, 3.6), constrained_layout=True)
    ax.plot(rho, [r["P_run"] for r in rows], "-", lw=2, color="C0",
            label=f"openmm-rings (rho_J = {summary['run'][0]:.4f})")
    ax.plot(rho, [r["P_lammps"] for r in rows], "--", lw=1.5, color="C3",
            label=f"LAMMPS (rho_J = {summary['lammps'][0]:.4f})")
    ax.set_xlabel(r"$\rho$")
    ax.set_ylabel(r"$P$")
    ax.set_title(f"first compression, {name}", fontsize=9)
    ax.legend(fontsize=8, frameon=False)
    fig.savefig(path, dpi=150)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
