"""Measure start-state ideas on a chain of compression steps near jamming.

Each variant follows its own chain of ``--steps`` steps L -> alpha L from the jammed
start state, minimized by one warm Minimizer, and reports iterations and wall time:

- ``affine``: every coordinate x -> alpha x (the SPEC default);
- ``centers``: ring centres of mass remapped affinely, rings moved rigidly;
- ``predict-centers``: affine, then each ring translated by its centre-of-mass
  displacement between the last two minima (scaled coordinates), keeping the ring's
  relaxed shape: a predictor of the soft modes only;
- ``predict-all``: every scaled coordinate extrapolated from the last two minima.

Usage::

    python benchmarks/bench_ideas.py --steps 20 --method fire --platform OpenCL
"""

import argparse
import json
import os
import sys
from pathlib import Path

HERE = Path(__file__).parent
VARIANTS = ("affine", "centers", "predict-centers", "predict-all")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-rings", type=int, default=64)
    p.add_argument("--monomers", type=int, default=32)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--alpha", type=float, default=0.9995)
    p.add_argument("--method", default="fire")
    p.add_argument("--platform", default=None)
    p.add_argument("--variants", default=",".join(VARIANTS))
    p.add_argument("--pocl-device", default="basic", choices=["basic", "pthread", "default"])
    args = p.parse_args(argv)
    if args.pocl_device != "default":
        os.environ["POCL_DEVICES"] = args.pocl_device

    import numpy as np

    from openmm_rings import Assembly
    from openmm_rings.geometry import minimum_image, wrap
    from openmm_rings.minimize import Minimizer
    from openmm_rings.minimize.fused import contiguous_rings
    from openmm_rings.protocol.step import rescale

    sys.path.insert(0, str(HERE))
    from make_jammed import state_path

    data = np.load(state_path(args.n_rings, args.monomers, args.seed))
    length0 = float(data["box_length"])
    assembly = Assembly.from_arrays(data["ring_sizes"], data["ring_K"], length0,
                                    data["positions"])
    ring = assembly.ring_index
    counts = np.bincount(ring)[:, None]

    def centers(positions, length):
        whole = contiguous_rings(positions, assembly.topology, length)[:, :2]
        c = np.zeros((assembly.topology.n_rings, 2))
        np.add.at(c, ring, whole)
        return c / counts / length

    def start(variant, history, length):
        (x1, l1), (x0, l0) = history[-1], history[-2] if len(history) > 1 else (None, None)
        if variant == "centers":
            return rescale(x1, ring, l1, length, "centers")
        out = rescale(x1, ring, l1, length, "affine")
        if x0 is None or variant == "affine":
            return out
        if variant == "predict-centers":
            shift = minimum_image(centers(x1, l1) - centers(x0, l0), 1.0) * length
            out[:, :2] = wrap(out[:, :2] + shift[ring], length)
        elif variant == "predict-all":
            step = minimum_image(x1[:, :2] / l1 - x0[:, :2] / l0, 1.0) * length
            out[:, :2] = wrap(out[:, :2] + step, length)
        return out

    minimizer = Minimizer(assembly, args.method, platform=args.platform)
    minimizer.minimize(data["positions"], length0)
    print(f"N = {assembly.n_monomers}, {args.steps} steps x {args.alpha}, {args.method} on"
          f" {minimizer.platform_name}, POCL_DEVICES={os.environ.get('POCL_DEVICES', 'unset')}\n")
    print("| start | iterations (sum) | median per step | start |F| (median) | wall s |"
          " unconverged | final P | pair-list builds |")
    print("|---|---|---|---|---|---|---|---|")
    for variant in args.variants.split(","):
        history = [(np.array(data["positions"]), length0)]
        its, walls, fstart, builds, bad = [], [], [], 0, 0
        for _ in range(args.steps):
            length = history[-1][1] * args.alpha
            x = start(variant, history, length)
            fstart.append(assembly.evaluate(x, length).fnorm)
            result = minimizer.minimize(x, length)
            its.append(result.iterations)
            walls.append(result.wall_time)
            builds += result.pair_list_builds
            bad += not result.converged
            history = [history[-1], (result.positions, length)]
        print(f"| {variant} | {sum(its)} | {int(np.median(its))} | {np.median(fstart):.3g} |"
              f" {sum(walls):.2f} | {bad} | {result.pressure:.9g} | {builds} |", flush=True)
        print(json.dumps({"variant": variant, "iterations": its}), file=sys.stderr)


if __name__ == "__main__":
    main()
