"""Time quasistatic steps near jamming: openmm_rings minimizers side by side with LAMMPS.

Start state: benchmarks/data/jammed_M0_<rings>x<monomers>_seed<seed>.npz (made by
make_jammed.py). One step is L -> alpha L with every coordinate remapped affinely,
then minimization to |F|_2 < ftol. With ``--steps 1`` that step is timed
``--repeats`` times from the same start; with more steps each engine follows its own
chain of consecutive steps. Every result's |F|_2 is re-measured with the numpy
double-precision evaluator (LAMMPS's too). OpenMM minimizers are timed on a warm
Minimizer (its Context built and its kernels compiled by one minimization of the
start state, reported as ``setup``), as a protocol uses them.

Usage::

    python benchmarks/bench_step.py --n-rings 64 --monomers 32 --steps 1
    python benchmarks/bench_step.py --steps 50 --methods fire,cg --platforms OpenCL

pocl (OpenCL on the CPU) reads ``POCL_DEVICES`` when OpenCL starts; ``--pocl-device``
sets it (``basic``: one thread, lowest latency, fastest at N ~ 2e3 on 2 cores;
``pthread``: all cores; ``default``: leave the environment alone).
"""

import argparse
import json
import os
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).parent


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n-rings", type=int, default=64)
    p.add_argument("--monomers", type=int, default=32)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--steps", type=int, default=1)
    p.add_argument("--alpha", type=float, default=0.9995)
    p.add_argument("--repeats", type=int, default=3, help="timings of the single step")
    p.add_argument("--methods", default="fire,cg", help="openmm_rings methods, or 'none'")
    p.add_argument("--platforms", default="auto", help="comma list; auto = double ones present")
    p.add_argument("--lammps", default="cg,fire", help="LAMMPS min_styles, or 'none'")
    p.add_argument("--lammps-threads", default="1", help="comma list of OpenMP thread counts")
    p.add_argument("--pocl-device", default="basic", choices=["basic", "pthread", "default"])
    p.add_argument("--ftol", type=float, default=1e-7)
    p.add_argument("--max-iterations", type=int, default=100000)
    p.add_argument("--option", action="append", default=[],
                   help="Minimizer option NAME=VALUE (repeatable), e.g. dt_max=0.015")
    p.add_argument("--json", type=Path, help="write the rows here")
    return p.parse_args(argv)


def _lammps_environment(args):
    """Make LAMMPS's MPI library loadable, unless LAMMPS is not wanted."""
    if args.lammps != "none":
        from lammps_rings import ensure_library_path

        ensure_library_path()


def machine():
    """CPU model, cores, load and date, for RESULTS.md."""
    model = next((line.split(":", 1)[1].strip() for line in
                  subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
                  if line.startswith("Model name")), "unknown")
    return {"cpu": model, "cores": os.cpu_count(), "load": os.getloadavg()[0],
            "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")}


def _value(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return {"true": True, "false": False, "none": None}.get(text.lower(), text)


def main(argv=None):
    args = parse(argv)
    _lammps_environment(args)
    if args.pocl_device != "default":
        os.environ["POCL_DEVICES"] = args.pocl_device

    import numpy as np

    from openmm_rings import Assembly
    from openmm_rings.geometry import wrap
    from openmm_rings.minimize import Minimizer
    from openmm_rings.platform import DOUBLE_PRECISION_ORDER, available_platforms

    sys.path.insert(0, str(HERE))
    from make_jammed import state_path

    path = state_path(args.n_rings, args.monomers, args.seed)
    if not path.exists():
        sys.exit(f"{path} is missing: run benchmarks/make_jammed.py --n-rings {args.n_rings}"
                 f" --monomers {args.monomers} --seed {args.seed}")
    data = np.load(path)
    length0 = float(data["box_length"])
    start = np.array(data["positions"])
    assembly = Assembly.from_arrays(data["ring_sizes"], data["ring_K"], length0, start)
    lengths = [length0 * args.alpha ** (k + 1) for k in range(args.steps)]

    def affine(positions, old, new):
        out = np.zeros_like(positions)
        out[:, :2] = wrap(positions[:, :2] * (new / old), new)
        return out

    def verified(positions, length):
        ev = assembly.evaluate(positions, length)
        return ev.fnorm, ev.pressure

    rows = []

    def record(engine, platform, steps):
        walls = [s["wall"] for s in steps]
        row = {
            "engine": engine, "platform": platform,
            "iterations": int(np.sum([s["iterations"] for s in steps])),
            "force_evaluations": int(np.sum([s["evaluations"] for s in steps])),
            "wall": float(np.sum(walls)) if args.steps > 1 else float(np.min(walls)),
            "wall_median": float(np.median(walls)),
            "fnorm_max": float(np.max([s["fnorm"] for s in steps])),
            "unconverged": int(np.sum([not s["fnorm"] < args.ftol for s in steps])),
            "pressure": steps[-1]["pressure"],
            "setup": steps[0].get("setup", 0.0),
            "stops": sorted({s["stop"] for s in steps if "stop" in s}),
            "pair_list_builds": int(np.sum([s.get("builds", 0) for s in steps])),
            "refinements": int(np.sum([s.get("refinements", 0) for s in steps])),
            "device_fnorm_relative_gap": float(np.max([s.get("gap", 0.0) for s in steps])),
        }
        if args.steps == 1:
            row["iterations"] = steps[0]["iterations"]
            row["force_evaluations"] = steps[0]["evaluations"]
        rows.append(row)
        print(json.dumps(row), flush=True)

    if args.lammps != "none":
        from lammps_rings import LammpsRings

        for threads in map(int, args.lammps_threads.split(",")):
            for style in args.lammps.split(","):
                steps = []
                runs = args.repeats if args.steps == 1 else 1
                for _ in range(runs):
                    lmp = LammpsRings(assembly, start, length0, threads=threads)
                    for length in lengths:
                        lmp.scale_box(length / lmp.box_length)
                        stats = lmp.minimize(style, args.ftol, max_iterations=args.max_iterations)
                        fnorm, pressure = verified(lmp.positions, lmp.box_length)
                        steps.append({"wall": stats["wall_time"], "iterations": stats["iterations"],
                                      "evaluations": stats["force_evaluations"],
                                      "fnorm": fnorm, "pressure": pressure,
                                      "stop": stats["stop"]})
                    lmp.close()
                record(f"LAMMPS {style}", f"{threads} thread" + "s" * (threads > 1), steps)

    platforms = ([p for p in DOUBLE_PRECISION_ORDER if p in available_platforms()]
                 if args.platforms == "auto" else args.platforms.split(","))
    options = dict(item.split("=", 1) for item in args.option)
    options = {k: _value(v) for k, v in options.items()}
    for platform in platforms:
        for method in ([] if args.methods == "none" else args.methods.split(",")):
            t0 = time.perf_counter()
            minimizer = Minimizer(assembly, method, platform=platform,
                                  max_iterations=args.max_iterations, **options)
            minimizer.minimize(start, length0, args.ftol)
            setup = time.perf_counter() - t0
            steps = []
            runs = args.repeats if args.steps == 1 else 1
            for _ in range(runs):
                positions, old = start, length0
                for length in lengths:
                    result = minimizer.minimize(affine(positions, old, length), length, args.ftol)
                    steps.append({"wall": result.wall_time, "iterations": result.iterations,
                                  "evaluations": result.force_evaluations,
                                  "fnorm": result.fnorm, "pressure": result.pressure,
                                  "builds": result.pair_list_builds, "setup": setup,
                                  "refinements": result.refinements,
                                  "gap": abs(result.device_fnorm / result.fnorm - 1.0)})
                    positions, old = result.positions, length
            label = method if platform != "OpenCL" else f"{method}"
            record(label, platform, steps)

    report(args, rows, machine(), assembly.n_monomers)


def report(args, rows, host, n):
    """Print a Markdown table; write JSON if asked."""
    lammps = [r["wall"] for r in rows if r["engine"].startswith("LAMMPS") and not r["unconverged"]]
    best = min(lammps) if lammps else None
    kind = "one step" if args.steps == 1 else f"{args.steps} steps"
    timing = (f"best of {args.repeats}" if args.steps == 1 else "total")
    print(f"\n{host['date']}, {host['cpu']}, {host['cores']} cores, load {host['load']:.2f};"
          f" N = {n}, {kind} L -> {args.alpha} L (affine), ftol {args.ftol},"
          f" POCL_DEVICES={os.environ.get('POCL_DEVICES', 'unset')};"
          " ratios to the fastest LAMMPS run that converged\n")
    print(f"| engine | platform | iterations | force evals | wall ({timing}) s | median s |"
          " max |F| (numpy) | unconverged | P | setup s | list builds | / best LAMMPS |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ratio = f"{r['wall'] / best:.2f}" if best else "-"
        setup = f"{r['setup']:.2f}" if r["setup"] else "-"
        print(f"| {r['engine']} | {r['platform']} | {r['iterations']} | {r['force_evaluations']} |"
              f" {r['wall']:.3f} | {r['wall_median']:.3f} | {r['fnorm_max']:.2e} |"
              f" {r['unconverged']} | {r['pressure']:.9g} | {setup} |"
              f" {r['pair_list_builds'] if setup != '-' else '-'} | {ratio} |")
    for r in rows:
        if r["stops"]:
            print(f"{r['engine']} ({r['platform']}) stopped on: {'; '.join(r['stops'])}")
    if args.json:
        args.json.write_text(json.dumps({"machine": host, "args": vars(args) | {"json": None},
                                         "rows": rows}, indent=1, default=str))


if __name__ == "__main__":
    main()
