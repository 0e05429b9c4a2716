"""Per-iteration FIRE cost on each double-precision platform, by system size.

The numbers behind :func:`openmm_rings.platform.select_platform`'s crossover. Each
(platform, pocl device, N) runs in its own process, because pocl reads
``POCL_DEVICES`` once per process. One measurement: an M0 assembly of rings of 32
monomers at disk packing 0.68, every coordinate nudged by a Gaussian of 0.02 sigma, a
warm :class:`openmm_rings.minimize.Minimizer` (Context built, kernels compiled and the
pair list built by one call before the clock starts), then ``--iterations`` FIRE
iterations from the nudged state again, timed (pair-list rebuilds counted; none
expected) and reported per iteration; then one pair-list rebuild (a
``Context.reinitialize``), timed alone; each best of ``--repeats``. Rows go to
``benchmarks/results/platforms.json`` (appended:
one entry per run).

Usage::

    python benchmarks/bench_platforms.py                      # N = 512, 2048, 10240
    python benchmarks/bench_platforms.py --n-rings 16 64 --iterations 300 --repeats 3
"""

import argparse
import json
import os
import platform as host
import subprocess
import sys
import time
from pathlib import Path

CONFIGS = (("Reference", None), ("OpenCL", "basic"), ("OpenCL", "pthread"))
RESULTS = Path(__file__).parent / "results" / "platforms.json"


def measure(n_rings, monomers, platform_name, iterations, repeats, seed=1):
    """Seconds per FIRE iteration (best of ``repeats``) and the iterations timed."""
    import numpy as np

    from openmm_rings import Assembly
    from openmm_rings.minimize import Minimizer
    from openmm_rings.platform import openmm_quietly

    assembly = Assembly.generate(
        "M0", n_rings=n_rings, mean_monomers=monomers, packing_fraction=0.68, seed=seed
    )
    rng = np.random.default_rng(seed)
    nudged = assembly.positions.copy()
    nudged[:, :2] += rng.normal(0.0, 0.02, size=(assembly.n_monomers, 2))
    with openmm_quietly():
        minimizer = Minimizer(assembly, platform=platform_name, max_iterations=iterations)
        minimizer.minimize(nudged, assembly.box_length)  # setup: context, kernels, list
    best, counted, builds = np.inf, 0, 0
    for _ in range(repeats):
        before = minimizer.pair_list_builds
        start = time.perf_counter()
        result = minimizer.minimize(nudged, assembly.box_length)
        wall = time.perf_counter() - start
        if wall / max(result.iterations, 1) < best:
            best, counted = wall / max(result.iterations, 1), result.iterations
            builds = minimizer.pair_list_builds - before
    rebuild = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        with openmm_quietly():
            minimizer._rebuild(result.positions, assembly.box_length)
        rebuild = min(rebuild, time.perf_counter() - start)
    return {"n_monomers": int(assembly.n_monomers), "s_per_iteration": best,
            "iterations": int(counted), "pair_list_builds": int(builds),
            "s_per_rebuild": rebuild}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n-rings", type=int, nargs="+", default=[16, 64, 320])
    parser.add_argument("--monomers", type=int, default=32)
    parser.add_argument("--iterations", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--one", nargs=3, metavar=("N_RINGS", "PLATFORM", "DEVICE"),
                        help=argparse.SUPPRESS)  # a child process: one measurement
    args = parser.parse_args(argv)
    if args.one:
        n_rings, name, _ = args.one
        row = measure(int(n_rings), args.monomers, name, args.iterations, args.repeats)
        print(json.dumps(row))
        return 0
    rows = []
    for n_rings in args.n_rings:
        for name, device in CONFIGS:
            env = dict(os.environ)
            env.pop("POCL_DEVICES", None)
            if device:
                env["POCL_DEVICES"] = device
            command = [sys.executable, __file__, "--one", str(n_rings), name, str(device),
                       "--monomers", str(args.monomers), "--iterations", str(args.iterations),
                       "--repeats", str(args.repeats)]
            done = subprocess.run(command, env=env, capture_output=True, text=True)
            if done.returncode != 0:
                print(f"{name}/{device} N_rings={n_rings}: failed\n{done.stderr}",
                      file=sys.stderr)
                continue
            row = json.loads(done.stdout.strip().splitlines()[-1])
            row.update(platform=name, pocl_device=device, load_1min=os.getloadavg()[0])
            rows.append(row)
            print(f"N = {row['n_monomers']:>6}  {name:<9} {str(device):<8} "
                  f"{1e3 * row['s_per_iteration']:8.3f} ms/iteration "
                  f"({row['iterations']} iterations, {row['pair_list_builds']} list builds), "
                  f"{1e3 * row['s_per_rebuild']:7.1f} ms/list rebuild "
                  f"(load {row['load_1min']:.2f})", flush=True)
    RESULTS.parent.mkdir(exist_ok=True)
    runs = json.loads(RESULTS.read_text())["runs"] if RESULTS.exists() else []
    runs.append({"date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                 "machine": host.processor() or host.machine(), "cpus": os.cpu_count(),
                 "rows": rows})
    RESULTS.write_text(json.dumps({"runs": runs}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
