"""Time steps per second of the preparation's 2-D Langevin dynamics on each platform.

From one protocol's placed start (its system and placement) and at its preparation's
temperature, friction and time step, the preparation's Context
(:func:`openmm_rings.dynamics.langevin_context`, in the precision
:func:`openmm_rings.platform.select_platform` gives it: double on OpenCL, mixed on CPU;
velocities seeded 1, noise 7) runs a warm-up and then ``--steps`` timed steps. The CPU
platform takes its threads from ``OPENMM_CPU_THREADS`` (default one). The pocl numbers of
benchmarks/RESULTS.md, "A second core does not speed it up", come from::

    POCL_DEVICES=basic python benchmarks/md_rate.py \
        protocols/100rings/jamming_equilibrated_M0.yaml --platforms OpenCL

(``OPENMM_CPU_THREADS=2 ... --platforms CPU`` checks the two-thread rate, which RESULTS
gives from the preparation itself.) About a minute at 10^4 monomers.
"""

import argparse
import time

from openmm_rings.dynamics import initial_velocities, langevin_context
from openmm_rings.protocol.prepare import build_assembly, load_protocol


def rate(assembly, platform_name, temperature, friction, timestep, steps, warmup=20):
    """Steps per second of ``steps`` time steps after ``warmup`` on ``platform_name``
    (k_B T in epsilon, friction in 1 / tau, time step in tau)."""
    context, integrator = langevin_context(
        assembly.to_openmm(assembly.box_length), assembly.positions,
        initial_velocities(assembly, temperature, 1), assembly.box_length, temperature,
        friction, timestep, 7, platform_name)
    integrator.step(warmup)
    start = time.perf_counter()
    integrator.step(steps)
    return steps / (time.perf_counter() - start)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("protocol", help="protocol YAML whose system and placement to use")
    parser.add_argument("--platforms", nargs="+", default=["CPU"])
    parser.add_argument("--steps", type=int, default=500)
    args = parser.parse_args(argv)
    protocol = load_protocol(args.protocol)
    assembly = build_assembly(protocol)
    initial = protocol["initial"]
    for name in args.platforms:
        steps_per_s = rate(assembly, name, initial["temperature"], initial["friction"],
                           initial["timestep"], args.steps)
        print(f"{name}: {steps_per_s:.1f} steps/s at {assembly.n_monomers} monomers, dt "
              f"{initial['timestep']:g} ({steps_per_s * initial['timestep']:.2f} tau/s)",
              flush=True)


if __name__ == "__main__":
    main()
