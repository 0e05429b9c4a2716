"""2-D Langevin dynamics: z stays exactly 0 and the kinetic temperature is T."""

import numpy as np
import openmm
import pytest

from openmm_rings import Assembly
from openmm_rings.dynamics import equilibrate, langevin_2d_integrator
from openmm_rings.platform import create_context, set_configuration


def test_equilibrate_keeps_z_zero_and_rings_intact():
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    positions = equilibrate(assembly, assembly.positions, assembly.box_length, 2.0,
                            seed=5, platform_name="Reference")
    assert np.all(positions[:, 2] == 0.0)
    assert not np.array_equal(positions, assembly.positions)
    assert np.all((positions[:, :2] >= 0) & (positions[:, :2] < assembly.box_length))
    assert np.isfinite(assembly.evaluate(positions).energy)


def test_same_seed_same_trajectory():
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    runs = [equilibrate(assembly, assembly.positions, assembly.box_length, 0.5, seed=s,
                        platform_name="Reference") for s in (7, 7, 8)]
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


def test_kinetic_temperature_matches_target():
    """Equipartition in 2-D: <v_x^2> = <v_y^2> = kT / m; v_z stays 0. Tolerance 5 %."""
    temperature = 1.3
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    integrator = langevin_2d_integrator(temperature, friction=5.0, timestep=0.005)
    integrator.setRandomNumberSeed(4)
    context = create_context(assembly.to_openmm(), integrator, "Reference")
    set_configuration(context, assembly.positions, assembly.box_length)
    mask = np.zeros((assembly.n_monomers, 3))
    mask[:, :2] = 1.0
    integrator.setPerDofVariableByName("mask", mask)
    integrator.step(400)
    samples = []
    for _ in range(200):
        integrator.step(10)
        state = context.getState(getVelocities=True, getPositions=True)
        samples.append(state.getVelocities(asNumpy=True).value_in_unit(
            openmm.unit.nanometer / openmm.unit.picosecond))
        assert np.all(state.getPositions(asNumpy=True)._value[:, 2] == 0.0)
    v = np.array(samples)
    assert np.all(v[:, :, 2] == 0.0)
    assert np.mean(v[:, :, :2] ** 2) == pytest.approx(temperature, rel=0.05)
