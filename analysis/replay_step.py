"""Replay one quasistatic step of a run from the frame of the step before it.

For a step flagged ``converged = False`` (or any other): the run's assembly, box sides,
remap and minimizer settings, started from the float64 positions of step K - 1, with
the minimizer options given here replacing the run's. Prints the outcome and, with
--out, saves the final positions (.npy, (N, 3), reduced units). Another --method drops
the run's options of its own method (FIRE's time steps, ...).

    python analysis/replay_step.py RUN 84 --fallback cg
    python analysis/replay_step.py RUN 84 --method cg

The frame of step K - 1 must be in the trajectory (``output.every: 1`` keeps every step).
"""

import argparse
import inspect
import sys
import time
from pathlib import Path

import numpy as np

from openmm_rings.errors import ParameterError
from openmm_rings.minimize import Minimizer
from openmm_rings.protocol.observe import state_observables
from openmm_rings.protocol.prepare import build_assembly
from openmm_rings.protocol.step import quasistatic_step
from openmm_rings.results import RunDirectory


def replay(path, step, **overrides):
    """Minimize step ``step`` of a run again, from its previous step's frame.

    Parameters
    ----------
    path : path-like
        Run directory.
    step : int
        Step to replay, >= 1.
    **overrides
        Minimizer options (``method``, ``fallback``, ``max_iterations``, ...) replacing
        the run's ``step.minimizer``; ``platform`` replaces ``step.platform``.

    Returns
    -------
    result : openmm_rings.minimize.MinimizationResult
    observables : dict
        :func:`~openmm_rings.protocol.observe.state_observables` of the final state.
    """
    run = RunDirectory(path)
    steps = np.asarray(run.observables["step"])
    if not 1 <= step <= int(steps[-1]):
        raise ParameterError("step", f"must be in 1 .. {int(steps[-1])}, got {step}")
    before = run.frames["frame"][run.frames["step"] == step - 1]
    if not before.size or not run.has_precise_positions:
        raise ParameterError("step", f"the trajectory holds no float64 frame of step {step - 1}")
    protocol = run.protocol
    assembly = build_assembly(protocol)
    options = dict(protocol["step"]["minimizer"])
    platform = overrides.pop("platform", None) or protocol["step"]["platform"]
    if overrides.get("method", options["method"]) != options["method"]:
        # another method: keep the engine's options, drop the run's method's own
        engine = set(inspect.signature(Minimizer).parameters) - {"assembly", "method_options"}
        options = {k: v for k, v in options.items() if k in engine}
    options.update(overrides)
    minimizer = Minimizer(assembly, platform=platform, **options)
    lengths = np.asarray(run.observables["L"])
    result = quasistatic_step(
        minimizer, run.positions(int(before[-1])), assembly.ring_index,
        float(lengths[steps == step - 1][0]), float(lengths[steps == step][0]),
        remap=protocol["step"]["remap"], ftol=protocol["step"]["ftol"])
    observables = state_observables(assembly, result.positions, result.box_length,
                                    result.evaluation)
    return result, observables


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path)
    p.add_argument("step", type=int)
    p.add_argument("--method", help="fire, cg or local (default: the run's)")
    p.add_argument("--fallback", help="cg, fire or none (default: the run's)")
    p.add_argument("--max-iterations", type=int, help="budget per stage (default: the run's)")
    p.add_argument("--platform", help="CUDA, OpenCL, Reference or CPU (default: the run's)")
    p.add_argument("--out", type=Path, help="save the final positions here (.npy)")
    args = p.parse_args(argv)
    overrides = {k: v for k, v in (("method", args.method), ("max_iterations",
                 args.max_iterations), ("platform", args.platform)) if v is not None}
    if args.fallback is not None:
        overrides["fallback"] = None if args.fallback == "none" else args.fallback
    start = time.perf_counter()
    try:
        result, obs = replay(args.run, args.step, **overrides)
    except ParameterError as err:
        print(f"replay_step.py: error: {err}", file=sys.stderr)
        return 2
    print(f"{args.run} step {args.step}: {result.method} converged {result.converged}, "
          f"|F| = {result.fnorm:.3e}, "
          f"{result.iterations} iterations, {time.perf_counter() - start:.0f} s; "
          f"rho = {obs['rho']:.6g}, P = {obs['P']:.4e}, Z = {obs['Z']:.3g}, "
          f"E = {obs['E']:.9f}")
    if args.out is not None:
        np.save(args.out, result.positions)
    return 0


if __name__ == "__main__":
    sys.exit(main())
