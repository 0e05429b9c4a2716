"""Configurational averages of the 2-D BAOAB preparation at two time steps.

From one protocol's placed start, with the same seed and friction, run the preparation's
integrator (:func:`openmm_rings.dynamics.langevin_2d_integrator`) for a warm-up and then
sample the mean WCA, FENE and bending energies per monomer and the kinetic energy per
monomer (k_B T in 2-D) at each time step. The docs/reproduction.md "Preparation" numbers
(dt 0.01 against 0.005 on the 25-ring M0 start, two pairs of runs) come from::

    python benchmarks/md_timestep_check.py protocols/reduced/fig2_cycles_M0.yaml
    python benchmarks/md_timestep_check.py protocols/reduced/fig2_cycles_M0.yaml \
        --velocity-seed 5

About 3 minutes each on one core of the 2-core test machine.
"""

import argparse

import numpy as np

from openmm_rings.dynamics import initial_velocities, langevin_context
from openmm_rings.protocol.prepare import build_assembly, load_protocol


def sample(assembly, timestep, friction, warmup, duration, every, seed, velocity_seed):
    """Mean energies per monomer over ``duration`` after ``warmup`` (tau); ``seed`` seeds
    the integrator's noise, ``velocity_seed`` the initial velocities.

    Returns
    -------
    dict
        ``E_wca``, ``E_fene``, ``E_bend`` (epsilon per monomer, the potential terms in
        the force-group order of :meth:`openmm_rings.Assembly.to_openmm`), their standard
        errors over the samples (uncorrelated estimate) and ``KE`` per monomer.
    """
    n, box = assembly.n_monomers, assembly.box_length
    system = assembly.to_openmm(box)
    for group, force in enumerate(system.getForces()):
        force.setForceGroup(group)
    context, integrator = langevin_context(
        system, assembly.positions, initial_velocities(assembly, 1.0, velocity_seed), box,
        1.0, friction, timestep, seed, "CPU")
    integrator.step(int(round(warmup / timestep)))
    energies, kinetic = [], []
    for _ in range(int(round(duration / every))):
        integrator.step(int(round(every / timestep)))
        energies.append([context.getState(getEnergy=True, groups={g}).getPotentialEnergy()
                         ._value / n for g in range(3)])
        kinetic.append(context.getState(getEnergy=True).getKineticEnergy()._value / n)
    energies = np.array(energies)
    error = energies.std(axis=0, ddof=1) / np.sqrt(len(energies))
    out = {"KE": float(np.mean(kinetic))}
    for k, name in enumerate(("E_wca", "E_fene", "E_bend")):
        out[name], out[f"{name}_se"] = float(energies[:, k].mean()), float(error[k])
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("protocol", help="protocol YAML whose system and placement to use")
    parser.add_argument("--timesteps", type=float, nargs="+", default=[0.005, 0.01])
    parser.add_argument("--friction", type=float, default=0.1)
    parser.add_argument("--warmup", type=float, default=20.0, help="tau")
    parser.add_argument("--duration", type=float, default=100.0, help="tau of sampling")
    parser.add_argument("--every", type=float, default=0.25, help="tau between samples")
    parser.add_argument("--seed", type=int, default=11, help="integrator noise")
    parser.add_argument("--velocity-seed", type=int, default=None,
                        help="initial velocities (default: --seed)")
    args = parser.parse_args(argv)
    assembly = build_assembly(load_protocol(args.protocol))
    for dt in args.timesteps:
        m = sample(assembly, dt, args.friction, args.warmup, args.duration, args.every,
                   args.seed, args.seed if args.velocity_seed is None else args.velocity_seed)
        print(f"dt {dt:g}: " + ", ".join(
            f"{k} {m[k]:.5f} +- {m[k + '_se']:.5f}" for k in ("E_wca", "E_fene", "E_bend"))
            + f", KE/n {m['KE']:.4f}", flush=True)


if __name__ == "__main__":
    main()
