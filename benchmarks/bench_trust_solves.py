"""Cost of the trust-region stage per factorization, on the steps after a run's checkpoint.

Loads ``checkpoint.npz`` of a run directory, compresses it by one affine step of the
run's alpha (``--decompress``: 1 / alpha), and runs
:class:`openmm_rings.minimize.trust.TrustRegionNewton` for a fixed
number of solves, printing the wall time and the |F| reached (the same numbers for two
versions of the code mean the same arithmetic). With ``--steps K`` it instead minimizes
K consecutive steps with the run's own :class:`openmm_rings.minimize.Minimizer` (the
whole pipeline: trust stage, the device phase where it stalls, certificate), one line
per step, on the run's own boxes (``observables.csv``) where it recorded the step, so
that the same code repeats the run's steps exactly. Run it once per code version in the
same session to compare, e.g. with the committed 100-ring checkpoint:

    python benchmarks/bench_trust_solves.py docs/reproduction/live/fig2_cycles_M0_100rings \
        --solves 300
    python benchmarks/bench_trust_solves.py docs/reproduction/live/fig2_cycles_M0_100rings \
        --steps 7
"""

import argparse
import json
import time

import numpy as np

from openmm_rings.io import read_observables
from openmm_rings.minimize import Minimizer
from openmm_rings.minimize.trust import TrustRegionNewton
from openmm_rings.protocol.prepare import build_assembly
from openmm_rings.protocol.step import rescale
from openmm_rings.results import RunDirectory


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="run directory with checkpoint.npz")
    parser.add_argument("--solves", type=int, default=300, help="factorizations to spend")
    parser.add_argument("--steps", type=int, default=0,
                        help="minimize this many steps with the run's whole pipeline instead")
    parser.add_argument("--decompress", action="store_true",
                        help="step the box by 1 / alpha (a decompression leg), not alpha")
    args = parser.parse_args(argv)
    run = RunDirectory(args.run)
    checkpoint = np.load(f"{args.run}/checkpoint.npz")
    cursor = json.loads(str(checkpoint["__metadata__"]))["cursor"]
    assembly = build_assembly(run.protocol)
    step, box = int(cursor["step"]), float(cursor["box_length"])
    alpha = float(run.protocol["step"]["alpha"])
    if args.decompress:
        alpha = 1.0 / alpha
    if args.steps:
        _chain(run, assembly, checkpoint["positions"], step, box, alpha, args.steps)
        return
    new_box = box * alpha
    x = _remapped(run, assembly, checkpoint["positions"], box, new_box)
    start = assembly.evaluate(x, new_box)
    stage = TrustRegionNewton(assembly, max_solves=args.solves)
    t0 = time.perf_counter()
    out = stage.run(x, start, new_box, 1e-7)
    wall = time.perf_counter() - t0
    print(f"{assembly.n_monomers} monomers, step {step + 1} from the checkpoint of step {step}:"
          f" {out.solves} solves in {wall:.2f} s ({1e3 * wall / out.solves:.1f} ms each),"
          f" |F| {start.fnorm:.3e} -> {out.evaluation.fnorm:.16e} ({out.reason})")


def _chain(run, assembly, positions, step, box, alpha, steps):
    """Minimize ``steps`` steps of box factor ``alpha`` from the checkpoint, as the run would."""
    minimizer = Minimizer(assembly, **run.protocol["step"]["minimizer"])
    ftol = float(run.protocol["step"]["ftol"])
    print(f"{assembly.n_monomers} monomers from the checkpoint of step {step}; "
          f"{minimizer.describe()}")
    table = read_observables(run.path / "observables.csv")  # past the checkpoint too
    recorded = dict(zip(table["step"].tolist(), table["L"].tolist(), strict=True))
    for k in range(step + 1, step + 1 + steps):
        new_box = recorded.get(k, box * alpha)  # the run's own box where it has one
        result = minimizer.minimize(_remapped(run, assembly, positions, box, new_box),
                                    new_box, ftol)
        print(f"step {k}: {result.method} solves {result.newton_solves} device iterations "
              f"{result.iterations} wall {result.wall_time:.1f} s |F| {result.fnorm:.3e} "
              f"P {result.evaluation.pressure:.6e} lambda_min {result.lambda_min:.2e} "
              f"{result.stop_reason}", flush=True)
        positions, box = result.positions, new_box


def _remapped(run, assembly, positions, box, new_box):
    """The protocol's own box rescaling (``step.remap``) of ``positions``."""
    return rescale(positions, assembly.ring_index, box, new_box, run.protocol["step"]["remap"])


if __name__ == "__main__":
    main()
