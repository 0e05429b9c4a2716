"""Cross-check a run's first compression against LAMMPS: same start, same boxes.

LAMMPS starts from the run's quenched state (frame 0, float64 positions) and follows
the box sides L of the run's first compression leg step by step, on the protocol's
density grid (``openmm_rings.protocol.schedule.DensityGrid``: the same L_j as the run,
the last step clipped onto the leg's target): ``change_box ... remap`` (affine, as the
run's ``remap: affine``), then ``minimize`` to the same force tolerance. Each LAMMPS
state is measured with the same numpy float64 observables as the run (P, E, Z,
|F|_2), so the comparison is between two minimizers, not two evaluators. Before
jamming both must give P ~ 0; past jamming the two minimizers land in different
nearby minima, so P(rho) agrees statistically, not step by step.

``--styles cg,fire`` runs LAMMPS ``cg`` (the paper's minimizer) and, when a step stops
above the tolerance (LAMMPS's line search gives up near jamming), continues that step
with ``fire`` from where ``cg`` stopped.

Usage::

    python benchmarks/lammps_crosscheck.py RUN_DIR --out docs/reproduction/lammps_crosscheck.csv

The CSV also has, per LAMMPS step, the rattlers (rings outside the 2-core of the
contact network, :func:`openmm_rings.analysis.load_bearing`), Z without them, <a> and
chi_a, and the Hessian's negative eigenvalues (``negative_lammps``, the toolkit's
certificate: 0 is a minimum, more a saddle that ``|F| < ftol`` alone does not reveal).

Writes the CSV, a PNG of P(rho) beside it, and prints rho_J and Z_J of both. The run
may still be going: steps it has not reached yet get empty run columns, and
``--merge`` later refills them from the run without running LAMMPS again.

The CSV is rewritten after every LAMMPS step, beside ``OUT.state.npz`` (the LAMMPS
positions and L after that step), so a long cross-check (hours at 100 rings) loses at
most one step when stopped: ``--resume`` continues from the last step written.
"""

import argparse
import csv
import sys
import time
from pathlib import Path

from openmm_rings.io import atomic_write_csv

HERE = Path(__file__).parent
COLUMNS = ("step", "rho", "L", "P_run", "P_lammps", "E_run", "E_lammps", "Z_run",
           "Z_lammps", "rattlers_lammps", "Z_2_lammps", "mean_a_lammps", "chi_a_lammps",
           "fnorm_lammps", "converged_lammps", "negative_lammps", "iterations_lammps",
           "styles_lammps", "wall_s_lammps")


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir", type=Path)
    p.add_argument("--out", type=Path, required=True, help="CSV to write")
    p.add_argument("--styles", default="cg,fire", help="LAMMPS min_styles, tried in turn")
    p.add_argument("--max-steps", type=int, default=None, help="stop after this many steps")
    p.add_argument("--max-iterations", type=int, default=200000)
    p.add_argument("--jamming-pressure", type=float, default=1e-6, help="P_J")
    p.add_argument("--merge", action="store_true",
                   help="reuse the LAMMPS columns of --out; refill the run's columns")
    p.add_argument("--resume", action="store_true",
                   help="continue the LAMMPS chain of --out from its last written step")
    return p.parse_args(argv)


def compression_lengths(run):
    """Box sides of the run's first compression leg on its density grid, (L_1, ... L_n)."""
    from openmm_rings.protocol.schedule import DensityGrid

    grid = DensityGrid(int(run.ring_sizes.sum()), float(run.observables["L"][0]), run.alpha)
    target = grid.length_at_density(run.leg_targets[0])
    lengths, length, done = [], grid.box_length, False
    while not done:
        length, done = grid.next_length(length, target)
        lengths.append(length)
    return lengths


def run_lammps(run, lengths, styles, max_iterations, out_csv, done=()):
    """LAMMPS states along ``lengths``; one dict per step, written as they come.

    ``done`` are the rows of an earlier, interrupted call on the same ``out_csv``: the
    chain continues from its state file instead of the run's frame 0.
    """
    import numpy as np
    from lammps_rings import LammpsRings

    from openmm_rings.analysis import load_bearing, ring_contacts
    from openmm_rings.minimize.certify import Certifier
    from openmm_rings.protocol.observe import state_observables

    ftol = float(run.protocol["step"]["ftol"])
    assembly = run.assembly()
    certifier = Certifier(assembly, spectrum=False)
    state_path = _state_path(out_csv)
    out = list(done)
    if out:
        with np.load(state_path) as saved:
            if int(saved["step"]) != len(out):
                sys.exit(f"{state_path} holds step {int(saved['step'])}, {out_csv} "
                         f"{len(out)} rows: not one chain; run again without --resume")
            positions, box_length = saved["positions"], float(saved["box_length"])
    else:
        frames = run.frames
        start = int(frames["frame"][np.flatnonzero(frames["step"] == 0)[0]])
        positions, box_length = run.positions(start), run.box_length(start)
    lmp = LammpsRings(assembly, positions, box_length)
    for step, length in enumerate(lengths[len(out):], start=len(out) + 1):
        lmp.scale_box(length / lmp.box_length)
        t0 = time.perf_counter()
        used, iterations = [], 0
        for style in styles:
            result = lmp.minimize(style, ftol=ftol, max_iterations=max_iterations)
            used.append(style)
            iterations += result["iterations"]
            positions = lmp.positions
            evaluation = assembly.evaluate(positions, lmp.box_length)
            if evaluation.fnorm < ftol:
                break
        state = state_observables(assembly, positions, lmp.box_length, evaluation)
        pairs = ring_contacts(positions, assembly.ring_index, lmp.box_length)
        kept, z_2 = load_bearing(pairs, len(assembly.ring_sizes), min_contacts=2)
        out.append({
            "step": step, "rho": state["rho"], "L": lmp.box_length,
            "P_lammps": state["P"], "E_lammps": state["E"], "Z_lammps": state["Z"],
            "rattlers_lammps": int(kept.size - kept.sum()), "Z_2_lammps": z_2,
            "mean_a_lammps": state["mean_a"], "chi_a_lammps": state["chi_a"],
            "negative_lammps": certifier.certify(positions, lmp.box_length).negative,
            "fnorm_lammps": evaluation.fnorm, "converged_lammps": evaluation.fnorm < ftol,
            "iterations_lammps": iterations, "styles_lammps": "+".join(used),
            "wall_s_lammps": time.perf_counter() - t0,
        })
        r = out[-1]
        print(f"step {step:4d} rho {r['rho']:.5f}  P lammps {r['P_lammps']:+.3e}"
              f"  |F| {r['fnorm_lammps']:.1e} {r['styles_lammps']} {r['iterations_lammps']}"
              f" iterations {r['wall_s_lammps']:.0f} s", flush=True)
        _write(out_csv, out, run)
        np.savez(state_path.with_suffix(".tmp.npz"), positions=positions,
                 box_length=lmp.box_length, step=step)
        state_path.with_suffix(".tmp.npz").replace(state_path)
    lmp.close()
    return out


def _state_path(out_csv):
    return out_csv.with_suffix(".state.npz")


def _read(out_csv):
    with open(out_csv) as handle:
        return [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(handle)]


def _write(out_csv, rows, run):
    """The CSV of ``rows`` with the run's columns, replaced in one rename."""
    add_run_columns(rows, run)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_csv(out_csv, rows, fieldnames=COLUMNS)


def add_run_columns(rows, run):
    """Fill P_run, E_run, Z_run from the run's observables (NaN where not reached)."""
    obs = run.observables
    by_step = {int(s): k for k, s in enumerate(obs["step"])}
    for r in rows:
        k = by_step.get(int(r["step"]))
        for name in ("P", "E", "Z"):
            r[f"{name}_run"] = float(obs[name][k]) if k is not None else float("nan")


def main(argv=None):
    args = parse(argv)
    from lammps_rings import ensure_library_path

    ensure_library_path()

    from openmm_rings.results import RunDirectory

    run = RunDirectory(args.run_dir)
    if run.protocol["step"].get("remap", "affine") != "affine":
        sys.exit("the cross-check follows affine remapping; this run remaps ring centres")
    if args.merge:
        rows = _read(args.out)
    else:
        lengths = compression_lengths(run)[: args.max_steps]
        done = _read(args.out) if args.resume and args.out.exists() else ()
        rows = run_lammps(run, lengths, args.styles.split(","), args.max_iterations,
                          args.out, done)
    _write(args.out, rows, run)
    summary = {who: _jamming(rows, who, args.jamming_pressure) for who in ("run", "lammps")}
    for who, (rho_j, z_j, floor) in summary.items():
        print(f"{who:7s} rho_J = {rho_j:.5f}  Z_J = {z_j:.3f}  max|P| before rho_J = {floor:.2e}")
    ftol = float(run.protocol["step"]["ftol"])
    unconverged = sum(r["converged_lammps"] in (False, "False") for r in rows)
    print(f"LAMMPS: {len(rows)} steps, {unconverged} above ftol = {ftol:g}")
    _plot(rows, args.out.with_suffix(".png"), run.name, summary, args.jamming_pressure)


def _value(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _jamming(rows, who, p_j):
    """rho_J, Z_J and the largest |P| before rho_J of one column set."""
    from openmm_rings.analysis import jamming_density, z_at_jamming

    known = [r for r in rows if r[f"P_{who}"] == r[f"P_{who}"]]  # drop NaN
    rho, pressure = ([r[key] for r in known] for key in ("rho", f"P_{who}"))
    rho_j = jamming_density(rho, pressure, p_j)
    z_j = z_at_jamming(rho, pressure, [r[f"Z_{who}"] for r in known], p_j)
    before = [abs(p) for r, p in zip(rho, pressure, strict=True) if not r >= rho_j]
    return rho_j, z_j, max(before, default=float("nan"))


def _plot(rows, path, name, summary, p_j):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rho = [r["rho"] for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, transform in zip(axes, (lambda p: p, abs), strict=True):
        ax.plot(rho, [transform(r["P_run"]) for r in rows], "o-", ms=3, lw=2, color="C0",
                label=f"openmm-rings (rho_J = {summary['run'][0]:.4f})")
        ax.plot(rho, [transform(r["P_lammps"]) for r in rows], "s--", ms=3, lw=1.5,
                color="C3", label=f"LAMMPS (rho_J = {summary['lammps'][0]:.4f})")
        ax.set_xlabel(r"$\rho$")
    axes[0].set_ylabel(r"$P$")
    axes[0].legend(fontsize=8, frameon=False)
    axes[1].set_yscale("log")
    axes[1].axhline(p_j, color="grey", lw=0.8, ls=":")
    axes[1].text(rho[0], p_j * 1.5, r"$P_J$", fontsize=8, color="grey")
    axes[1].set_ylabel(r"$|P|$")
    fig.suptitle(f"first compression from the same quenched state: {name}", fontsize=9)
    fig.savefig(path, dpi=150)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
