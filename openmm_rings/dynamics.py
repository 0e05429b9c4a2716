"""Two-dimensional Langevin dynamics, for preparing thermal initial states (SPEC section 2).

OpenMM's Langevin integrators act in 3-D. :func:`langevin_2d_integrator` is the
BAOAB splitting of ``LangevinMiddleIntegrator`` with every velocity update and the
noise multiplied by a per-degree-of-freedom mask (1, 1, 0), so z velocities stay 0
and z coordinates stay exactly 0.

Time is in reduced units tau = sqrt(m sigma^2 / epsilon), which is 1 ps in OpenMM's
units under the mapping sigma -> 1 nm, epsilon -> 1 kJ/mol, m -> 1 amu.
"""

import math

import numpy as np
import openmm

from openmm_rings import platform
from openmm_rings.geometry import wrap


def langevin_2d_integrator(temperature, friction, timestep):
    """BAOAB Langevin integrator with motion and noise in x and y only.

    Parameters
    ----------
    temperature : float
        k_B T in reduced units (epsilon).
    friction : float
        Friction coefficient gamma (1 / tau).
    timestep : float
        Time step (tau).

    Returns
    -------
    openmm.CustomIntegrator
        Its per-DOF variable ``mask`` must be set to (1, 1, 0) for every particle
        once a Context exists (:func:`equilibrate` does this).
    """
    integrator = openmm.CustomIntegrator(timestep)
    integrator.addGlobalVariable("a", math.exp(-friction * timestep))
    integrator.addGlobalVariable("b", math.sqrt(1.0 - math.exp(-2.0 * friction * timestep)))
    integrator.addGlobalVariable("kT", temperature)
    integrator.addPerDofVariable("mask", 0.0)
    integrator.addUpdateContextState()
    integrator.addComputePerDof("v", "mask*(v + dt*f/m)")
    integrator.addComputePerDof("x", "x + 0.5*dt*v")
    integrator.addComputePerDof("v", "mask*(a*v + b*sqrt(kT/m)*gaussian)")
    integrator.addComputePerDof("x", "x + 0.5*dt*v")
    return integrator


def equilibrate(
    assembly,
    positions,
    box_length,
    duration,
    temperature=1.0,
    friction=1.0,
    timestep=0.005,
    seed=0,
    platform_name=None,
):
    """Run 2-D Langevin dynamics at fixed box.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    positions : ndarray, shape (N, 3)
        Starting coordinates, z = 0.
    box_length : float
    duration : float
        Simulated time (tau); ``round(duration / timestep)`` steps.
    temperature, friction, timestep : float
        k_B T (epsilon), gamma (1 / tau) and dt (tau).
    seed : int
        Seeds the initial velocities and the integrator's noise.
    platform_name : str, optional
        OpenMM platform (default: the fastest double-precision one).

    Returns
    -------
    ndarray, shape (N, 3)
        Final coordinates wrapped into [0, L), z exactly 0.
    """
    n_steps = int(round(duration / timestep))
    if n_steps == 0:
        return wrap(np.asarray(positions, dtype=float), box_length)
    n = assembly.n_monomers
    integrator = langevin_2d_integrator(temperature, friction, timestep)
    integrator.setRandomNumberSeed(int(seed % 2**31))
    context = platform.create_context(assembly.to_openmm(box_length), integrator, platform_name)
    platform.set_configuration(context, positions, box_length)
    mask = np.zeros((n, 3))
    mask[:, :2] = 1.0
    integrator.setPerDofVariableByName("mask", mask)
    rng = np.random.default_rng(seed)
    velocities = np.zeros((n, 3))
    velocities[:, :2] = rng.normal(
        scale=math.sqrt(temperature / assembly.constants.mass), size=(n, 2)
    )
    velocities[:, :2] -= velocities[:, :2].mean(axis=0)
    context.setVelocities(velocities)
    integrator.step(n_steps)
    platform.read_evaluation(context)  # raises on a broken bond or a non-finite state
    state = context.getState(getPositions=True)
    final = state.getPositions(asNumpy=True).value_in_unit(openmm.unit.nanometer)
    return wrap(np.asarray(final), box_length)
