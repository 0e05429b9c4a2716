"""The second-order step against FIRE alone and LAMMPS, on held-back steps of a run.

For each pair of consecutive frames (k - 1, k) of a run directory (a compression leg,
one frame per step, float64 positions), the start state is frame k - 1 remapped
affinely into frame k's box (the protocol's own step), and every engine minimizes it
to |F|_2 < ftol (``--alpha A`` instead chains steps of A from one frame, each
engine starting every step from the default engine's previous result):

- ``default``: the toolkit's default pipeline (FIRE on the platform to the switch norm,
  Newton polish with the exact Hessian, certification), a warm :class:`Minimizer`;
- ``fire``: the same device phase alone (``polish="none"``), with ``--fire-only``;
- any other second-order stage by name (``--also newton``: the device phase to 1e-3,
  then the Newton polish);
- LAMMPS ``cg`` (``min_modify line quadratic``) and ``fire`` (timestep 0.002), serial,
  from the same start (``--lammps``).

Every result is re-measured with the numpy float64 evaluator and checked to be a true
minimum by an independent route: the dense spectrum of the exact Hessian off its zero
modes (``numpy.linalg.eigvalsh``; none of the factorization, inertia count or Lanczos
code the engine uses), unless ``--no-dense-check``: for the default engine's result, and
for any other engine's that differs from it in energy by more than 1e-10 relative
(results that agree to 1e-10 are the same minimum). Wall times: the minimization call only (LAMMPS:
its ``minimize`` command); the toolkit's per-stage split (device, polish, certify)
is printed beside it.

The committed chain (benchmarks/data/chain_M0_25x100_seed1.npz, 14 frames from the
quench to rho = 0.112) is a run of benchmarks/chain_M0_25x100.yaml; any run directory
with a frame per step serves too. Usage::

    python benchmarks/bench_second_order.py --steps 5:13 --fire-only \
        --out benchmarks/results/second_order_M0_25x100_a0.99.json
    python benchmarks/bench_second_order.py --steps 6:13 --alpha 0.998 --fire-only
    openmm-rings run benchmarks/chain_M0_25x100.yaml --out RUN     # the chain anew
    python benchmarks/bench_second_order.py --run RUN
    python benchmarks/bench_second_order.py --markdown REPORT.json   # the RESULTS.md table
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from bench_step import machine  # noqa: E402

CHAIN = Path(__file__).parent / "data" / "chain_M0_25x100_seed1.npz"
"""The frames of a run of benchmarks/chain_M0_25x100.yaml (float64 x, y per step)."""


def load_chain(path):
    """(assembly, positions (n, N, 3), box lengths (n,), alpha) of a run dir or chain .npz."""
    from openmm_rings import Assembly

    if path.suffix == ".npz":
        data = np.load(path)
        xy = data["positions"]
        positions = np.concatenate([xy, np.zeros(xy.shape[:2] + (1,))], axis=2)
        lengths = data["box_length"]
        assembly = Assembly.from_arrays(data["ring_sizes"], data["ring_K"], float(lengths[0]),
                                        positions[0])
        return assembly, positions, lengths, float(data["alpha"])
    from openmm_rings.io.layout import TRAJECTORY_FILE
    from openmm_rings.io.trajectory_reader import read_frames
    from openmm_rings.protocol.prepare import build_assembly, load_protocol

    protocol = load_protocol(path / "protocol.yaml")
    frames = read_frames(path / TRAJECTORY_FILE)
    return (build_assembly(protocol), frames["positions"], frames["box_length"],
            protocol["step"]["alpha"])


def tiled(assembly, positions, lengths, k):
    """The chain copied k x k: (assembly, positions (n, k^2 N, 3), lengths (n,))."""
    from openmm_rings import Assembly
    from openmm_rings.minimize.fused import contiguous_rings

    rings = assembly.topology
    whole = np.array([contiguous_rings(x, rings, length)
                      for x, length in zip(positions, lengths, strict=True)])
    shifts = np.array([(i, j, 0) for i in range(k) for j in range(k)], dtype=float)
    big = np.concatenate([whole + lengths[:, None, None] * s for s in shifts], axis=1)
    big[:, :, :2] %= k * lengths[:, None, None]
    sizes = np.tile(rings.ring_sizes, k * k)
    stiffness = np.tile(assembly.ring_K, k * k)
    return (Assembly.from_arrays(sizes, stiffness, k * float(lengths[0]), big[0]), big,
            k * lengths)


def parse(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--run", type=Path, default=CHAIN,
                        help="run directory, or a chain .npz (default: the committed chain)")
    parser.add_argument("--steps", default=None, help="first:last step (frame indices)")
    parser.add_argument("--alpha", type=float, default=None,
                        help="instead of replaying frames: from frame FIRST - 1, LAST - FIRST"
                        " + 1 steps of this alpha, each started from the default engine's"
                        " previous result")
    parser.add_argument("--platform", default=None)
    parser.add_argument("--switch", type=float, default=None, help="switch norm (default: "
                        "the engine's)")
    parser.add_argument("--fire-only", action="store_true", help="also FIRE alone")
    parser.add_argument("--tile", type=int, default=1, help="copy every frame k x k "
                        "(periodic images: k^2 times the rings, the same physics)")
    parser.add_argument("--also", default="", help="also these second-order stages, e.g. "
                        "'newton' (device phase, then the Newton polish)")
    parser.add_argument("--lammps", default="cg,fire", help="LAMMPS styles, or none")
    parser.add_argument("--max-iterations", type=int, default=400000)
    parser.add_argument("--no-dense-check", action="store_true")
    parser.add_argument("--out", type=Path, default=None, help="JSON of every row")
    return parser.parse_args(argv)


def dense_lowest(assembly, positions, box_length):
    """Lowest eigenvalue of the dense exact Hessian off the zero modes, and the tolerance."""
    from openmm_rings.hessian import hessian, zero_modes

    matrix = hessian(assembly.topology, assembly.constants, positions, box_length)
    modes = zero_modes(assembly.topology, assembly.constants, positions, box_length).toarray()
    dense = matrix.toarray()
    dense += 1e3 * np.abs(dense).max() * (modes @ modes.T)  # lift the zero modes away
    return float(np.linalg.eigvalsh(dense)[0]), 1e-8 * float(matrix.diagonal().max())


def markdown(report):
    """RESULTS.md rows of a saved report: one line per step and engine, and the sums."""
    lines = ["| step | rho | engine | iterations | Newton solves | wall s | P | dE / E | "
             "lowest eigenvalue (dense) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in report["rows"]:
        dense = f"{r['dense_lowest']:+.2e}" if "dense_lowest" in r else "same minimum"
        lines.append(f"| {r['step']} | {r['rho']:.5f} | {r['engine']} | {r['iterations']} | "
                     f"{r['solves']} | {r['wall']:.1f} | {r['P']:.6e} | {r['dE_rel']:+.1e} | "
                     f"{dense} |")
    return "\n".join(lines + ["", _summary(report["rows"])])


def main(argv=None):
    if argv is None and len(sys.argv) == 3 and sys.argv[1] == "--markdown":
        print(markdown(json.loads(Path(sys.argv[2]).read_text())))
        return
    args = parse(argv)
    if args.lammps != "none":
        from lammps_rings import ensure_library_path

        ensure_library_path()
    from openmm_rings.minimize import Minimizer
    from openmm_rings.protocol.step import rescale

    assembly, positions, lengths, chain_alpha = load_chain(args.run)
    if args.tile > 1:
        assembly, positions, lengths = tiled(assembly, positions, lengths, args.tile)
    first, last = 1, len(lengths) - 1
    if args.steps:
        first, last = (int(v) for v in args.steps.split(":"))
    options = {"max_iterations": args.max_iterations, "platform": args.platform}
    if args.switch:
        options["switch"] = args.switch
    engines = {"default": Minimizer(assembly, **options)}
    for polish in [p for p in args.also.split(",") if p]:
        engines[polish] = Minimizer(assembly, polish=polish, **options)
    if args.fire_only:
        engines["fire"] = Minimizer(assembly, polish="none", **options)
    t0 = time.perf_counter()
    for minimizer in engines.values():  # setup: Context, kernels, pair list
        minimizer.minimize(positions[0], lengths[0])
    setup = time.perf_counter() - t0
    rows = []
    previous, old = positions[first - 1], float(lengths[first - 1])
    for k in range(first, last + 1):
        if args.alpha is None:
            previous, old, new = positions[k - 1], float(lengths[k - 1]), float(lengths[k])
        else:
            new = old * args.alpha
        start = rescale(previous, assembly.ring_index, old, new, "affine")
        results = {}
        for name, minimizer in engines.items():
            minimizer.restart()
            r = minimizer.minimize(start, new)
            results[name] = {"x": r.positions, "iterations": r.iterations,
                             "solves": r.newton_solves, "escapes": r.escapes,
                             "wall": r.wall_time, "stages": r.stage_times,
                             "lambda_min": r.lambda_min, "converged": r.converged}
        for style in [s for s in args.lammps.split(",") if s != "none"]:
            from lammps_rings import LammpsRings

            lmp = LammpsRings(assembly, start, new)
            stats = lmp.minimize(style, 1e-7, max_iterations=args.max_iterations)
            results[f"lammps_{style}"] = {"x": lmp.positions, "iterations": stats["iterations"],
                                          "solves": 0, "escapes": 0,
                                          "wall": stats["wall_time"], "stages": None,
                                          "lambda_min": float("nan"), "converged": None}
            lmp.close()
        base = assembly.evaluate(results["default"]["x"], new).energy
        previous, old = results["default"]["x"], new
        for name, res in results.items():
            x = res.pop("x")
            ev = assembly.evaluate(x, new)
            row = {"step": k, "rho": assembly.n_monomers / new**2, "engine": name,
                   "fnorm": ev.fnorm, "P": ev.pressure, "E": ev.energy,
                   "dE_rel": (ev.energy - base) / abs(base), **res}
            same = name != "default" and abs(row["dE_rel"]) < 1e-10
            if not args.no_dense_check and ev.fnorm < 1e-7 and not same:
                row["dense_lowest"], row["tolerance"] = dense_lowest(assembly, x, new)
                row["minimum"] = row["dense_lowest"] >= -row["tolerance"]
            rows.append(row)
            print(_line(row), flush=True)
    report = {"machine": machine(), "run": str(args.run), "setup_s": setup,
              "n_monomers": assembly.n_monomers,
              "alpha": args.alpha or chain_alpha, "replayed": args.alpha is None,
              "switch": engines["default"].switch,
              "polish": getattr(engines["default"].polish, "name", "none"), "rows": rows}
    print(_summary(rows))
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(report, indent=1, default=float))


def _line(row):
    stages = row["stages"] or {}
    split = " ".join(f"{k}={v:.2f}" for k, v in stages.items())
    check = (f"dense={row['dense_lowest']:+.2e} min={row['minimum']}" if "minimum" in row
             else "")
    return (f"step {row['step']:3d} rho {row['rho']:.5f} {row['engine']:12s} "
            f"it {row['iterations']:7d} solves {row['solves']:3d} wall {row['wall']:8.2f} s "
            f"|F| {row['fnorm']:.2e} P {row['P']:.6e} dE {row['dE_rel']:+.1e} "
            f"lam {row['lambda_min']:.2e} {check} {split}")


def _summary(rows):
    engines = sorted({r["engine"] for r in rows})
    walls = {e: sum(r["wall"] for r in rows if r["engine"] == e) for e in engines}
    out = ["summed wall (s): " + ", ".join(f"{e} {w:.1f}" for e, w in walls.items())]
    lammps = [e for e in engines if e.startswith("lammps")]
    if lammps:
        best = min(walls[e] for e in lammps)
        out.append("ratio to the best LAMMPS style: " + ", ".join(
            f"{e} {w / best:.2f}" for e, w in walls.items()))
        steps = sorted({r["step"] for r in rows})
        per_step = sum(min(r["wall"] for r in rows if r["step"] == k and r["engine"] in lammps)
                       for k in steps)
        out.append(f"ratio to LAMMPS's best style on each step ({per_step:.1f} s): "
                   + ", ".join(f"{e} {w / per_step:.2f}" for e, w in walls.items()))
    return "\n".join(out)


if __name__ == "__main__":
    main()
