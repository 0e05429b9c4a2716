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
gives from the preparation itself.) About a minute at 10^4 monomers. ``--breakdown`` adds,
on the CPU platform, the time of one force evaluation by force group, of the WCA forces
from a built-in ``NonbondedForce`` (Lennard-Jones cut at 2^(1/6) sigma: the WCA force,
without the energy shift), and the rates of OpenMM's built-in 3-D integrators on the same
System: RESULTS.md, "Where a CPU step goes".
"""

import argparse
import time

import numpy as np
import openmm

from openmm_rings import platform
from openmm_rings.dynamics import initial_velocities, langevin_context
from openmm_rings.protocol.prepare import build_assembly, load_protocol


def rate(assembly, platform_name, temperature, friction, timestep, steps, warmup=20):
    """Steps per second of ``steps`` time steps after ``warmup`` on ``platform_name``
    (k_B T in epsilon, friction in 1 / tau, time step in tau)."""
    context, integrator = langevin_context(
        assembly.to_openmm(assembly.box_length), assembly.positions,
        initial_velocities(assembly, temperature, 1), assembly.box_length, temperature,
        friction, timestep, 7, platform_name)
    per_s = _timed_steps(integrator, steps, warmup)
    del context
    return per_s


def _timed_steps(integrator, steps, warmup=20):
    integrator.step(warmup)
    start = time.perf_counter()
    integrator.step(steps)
    return steps / (time.perf_counter() - start)


def _cpu_context(system, integrator, assembly, velocities=None):
    context = platform.create_context(system, integrator, "CPU")
    platform.set_configuration(context, assembly.positions, assembly.box_length)
    if velocities is not None:
        context.setVelocities(velocities)
    return context


def _force_ms(context, groups, calls=100):
    """Milliseconds of one force evaluation of ``groups``; and the forces (N, 3)."""
    context.getState(getForces=True, groups=groups)
    start = time.perf_counter()
    for _ in range(calls):
        state = context.getState(getForces=True, groups=groups)
    forces = state.getForces(asNumpy=True).value_in_unit(openmm.unit.kilojoule_per_mole
                                                          / openmm.unit.nanometer)
    return 1e3 * (time.perf_counter() - start) / calls, np.asarray(forces)


def _lennard_jones_wca(system, sigma):
    """A System of the same particles and box with only a built-in Lennard-Jones force cut
    at 2^(1/6) sigma (epsilon 1): the WCA force, not its +epsilon energy shift."""
    out = openmm.System()
    for i in range(system.getNumParticles()):
        out.addParticle(system.getParticleMass(i))
    out.setDefaultPeriodicBoxVectors(*system.getDefaultPeriodicBoxVectors())
    pair = openmm.NonbondedForce()
    pair.setNonbondedMethod(openmm.NonbondedForce.CutoffPeriodic)
    pair.setCutoffDistance(2 ** (1 / 6) * sigma)
    pair.setUseDispersionCorrection(False)
    for _ in range(system.getNumParticles()):
        pair.addParticle(0.0, sigma, 1.0)
    out.addForce(pair)
    return out


def breakdown(assembly, temperature, friction, timestep, steps):
    """Print the CPU force times by group and the built-in integrators' rates."""
    system = assembly.to_openmm(assembly.box_length)
    context = _cpu_context(system, openmm.VerletIntegrator(timestep), assembly)
    names = {0: "WCA (CustomNonbondedForce)", 1: "FENE (CustomBondForce)",
             2: "bending (CustomAngleForce)"}
    forces = {}
    for group, name in names.items():
        ms, forces[group] = _force_ms(context, {group})
        print(f"  {name}: {ms:.2f} ms", flush=True)
    print(f"  all three: {_force_ms(context, set(names))[0]:.2f} ms", flush=True)
    wca = forces[0]
    builtin = _cpu_context(_lennard_jones_wca(system, assembly.constants.sigma),
                           openmm.VerletIntegrator(timestep), assembly)
    ms, lj = _force_ms(builtin, {0})
    print(f"  WCA forces from NonbondedForce: {ms:.2f} ms (max |difference| "
          f"{np.abs(lj - wca).max() / np.abs(wca).max():.1e} of the largest force)", flush=True)
    velocities = initial_velocities(assembly, temperature, 1)
    kelvin = temperature / openmm.unit.MOLAR_GAS_CONSTANT_R.value_in_unit(
        openmm.unit.kilojoule_per_mole / openmm.unit.kelvin)
    for name, integrator in (
        ("VerletIntegrator", openmm.VerletIntegrator(timestep)),
        ("LangevinMiddleIntegrator (3-D)",
         openmm.LangevinMiddleIntegrator(kelvin, friction, timestep)),
    ):
        context = _cpu_context(system, integrator, assembly, velocities)
        print(f"  {name}: {_timed_steps(integrator, steps):.1f} steps/s", flush=True)
        del context


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("protocol", help="protocol YAML whose system and placement to use")
    parser.add_argument("--platforms", nargs="+", default=["CPU"])
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--breakdown", action="store_true",
                        help="also the CPU force times and the built-in integrators' rates")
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
    if args.breakdown:
        breakdown(assembly, initial["temperature"], initial["friction"], initial["timestep"],
                  args.steps)


if __name__ == "__main__":
    main()
