"""Cost of the trust-region stage per factorization, on the step after a run's checkpoint.

Loads ``checkpoint.npz`` of a run directory, compresses it by one affine step of the
run's alpha, and runs :class:`openmm_rings.minimize.trust.TrustRegionNewton` for a fixed
number of solves, printing the wall time and the |F| reached (the same numbers for two
versions of the code mean the same arithmetic). Run it once per code version in the same
session to compare, e.g. with the committed 100-ring checkpoint:

    python benchmarks/bench_trust_solves.py docs/reproduction/live/fig2_cycles_M0_100rings \
        --solves 300
"""

import argparse
import json
import time

import numpy as np

from openmm_rings.minimize.trust import TrustRegionNewton
from openmm_rings.protocol.prepare import build_assembly
from openmm_rings.protocol.step import rescale
from openmm_rings.results import RunDirectory


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="run directory with checkpoint.npz")
    parser.add_argument("--solves", type=int, default=300, help="factorizations to spend")
    args = parser.parse_args(argv)
    run = RunDirectory(args.run)
    checkpoint = np.load(f"{args.run}/checkpoint.npz")
    cursor = json.loads(str(checkpoint["__metadata__"]))["cursor"]
    assembly = build_assembly(run.protocol)
    step, box = int(cursor["step"]), float(cursor["box_length"])
    new_box = box * float(run.protocol["step"]["alpha"])
    x = rescale(checkpoint["positions"], None, box, new_box)
    start = assembly.evaluate(x, new_box)
    stage = TrustRegionNewton(assembly, max_solves=args.solves)
    t0 = time.perf_counter()
    out = stage.run(x, start, new_box, 1e-7)
    wall = time.perf_counter() - t0
    print(f"{assembly.n_monomers} monomers, step {step + 1} from the checkpoint of step {step}:"
          f" {out.solves} solves in {wall:.2f} s ({1e3 * wall / out.solves:.1f} ms each),"
          f" |F| {start.fnorm:.3e} -> {out.evaluation.fnorm:.16e} ({out.reason})")


if __name__ == "__main__":
    main()
