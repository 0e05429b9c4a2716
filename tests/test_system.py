"""The OpenMM System against LAMMPS and the numpy evaluator, on each platform."""

import numpy as np
import openmm
import pytest

from openmm_rings import Assembly, BondBrokenError
from openmm_rings.platform import (
    available_platforms,
    create_context,
    read_evaluation,
    set_configuration,
)
from openmm_rings.system import BOX_HEIGHT, FORCE_GROUPS

RTOL_ENERGY = 1e-9
ATOL_FORCE = 1e-8
DOUBLE_PLATFORMS = [p for p in ("Reference", "OpenCL", "CUDA") if p in available_platforms()]


def _forces_by_type(system):
    return {type(f).__name__: f for f in system.getForces()}


def test_reference_platform_matches_lammps(lammps_case):
    assembly, ref = lammps_case
    result = assembly.evaluate_openmm(ref["positions"], float(ref["box_length"]), "Reference")
    for term in ("energy", "energy_wca", "energy_fene", "energy_bend"):
        assert getattr(result, term) == pytest.approx(float(ref[term]), rel=RTOL_ENERGY), term
    np.testing.assert_allclose(result.forces, ref["forces"], rtol=0, atol=ATOL_FORCE)


@pytest.mark.parametrize("platform", DOUBLE_PLATFORMS)
def test_double_platforms_match_numpy(platform, overlapping_assembly):
    """Double-precision platforms agree with numpy.

    Reference to the LAMMPS tolerances. OpenCL (pocl, measured) and CUDA differ by a
    few 1e-9 of the largest force: fixed-point force accumulation and device maths.
    """
    assembly, positions, length = overlapping_assembly
    expected = assembly.evaluate(positions, length)
    result = assembly.evaluate_openmm(positions, length, platform)
    exact = platform == "Reference"
    assert result.energy == pytest.approx(expected.energy, rel=RTOL_ENERGY if exact else 1e-8)
    atol = ATOL_FORCE if exact else 1e-8 * np.abs(expected.forces).max()
    np.testing.assert_allclose(result.forces, expected.forces, rtol=0, atol=atol)


def test_cpu_platform_agrees_within_single_precision(lammps_case):
    """The CPU platform casts WCA positions to float32 (README, Precision): ~1e-5 relative error.

    The bound 2e-4 of the global force norm is about 3000 float32 epsilons; the
    measured error on the reference set is 1e-5 to 5e-5.
    """
    if "CPU" not in available_platforms():
        pytest.skip("CPU platform not present")
    assembly, ref = lammps_case
    result = assembly.evaluate_openmm(ref["positions"], float(ref["box_length"]), "CPU")
    error = np.linalg.norm(result.forces - ref["forces"]) / np.linalg.norm(ref["forces"])
    assert error < 2e-4
    assert result.energy == pytest.approx(float(ref["energy"]), rel=1e-6)


def test_system_layout():
    assembly = Assembly.generate("K30", n_rings=5, mean_monomers=10, seed=4)
    system = assembly.to_openmm()
    forces = _forces_by_type(system)
    assert system.getNumParticles() == assembly.n_monomers
    wca = forces["CustomNonbondedForce"]
    assert wca.getNonbondedMethod() == openmm.CustomNonbondedForce.CutoffPeriodic
    assert wca.getNumExclusions() == 0
    assert wca.getCutoffDistance().value_in_unit(openmm.unit.nanometer) == pytest.approx(
        2 ** (1 / 6), rel=1e-15
    )
    assert not wca.getUseSwitchingFunction() and not wca.getUseLongRangeCorrection()
    bonds = forces["CustomBondForce"]
    assert bonds.getNumBonds() == assembly.n_monomers
    angles = forces["CustomAngleForce"]
    stiffness = [angles.getAngleParameters(k)[3][0] for k in range(angles.getNumAngles())]
    np.testing.assert_array_equal(stiffness, assembly.ring_K[assembly.ring_index])
    box = system.getDefaultPeriodicBoxVectors()
    assert box[2][2].value_in_unit(openmm.unit.nanometer) == BOX_HEIGHT >= 2 * 2 ** (1 / 6)
    assert {f.getForceGroup() for f in system.getForces()} == set(FORCE_GROUPS.values())


def test_energy_scale_is_divided_back(overlapping_assembly):
    assembly, positions, length = overlapping_assembly
    scale = 1024.0
    context = create_context(assembly.to_openmm(length, energy_scale=scale), platform="Reference")
    set_configuration(context, positions, length)
    scaled = read_evaluation(context, energy_scale=scale)
    plain = assembly.evaluate(positions, length)
    assert scaled.energy == pytest.approx(plain.energy, rel=1e-12)
    np.testing.assert_allclose(scaled.forces, plain.forces, rtol=0, atol=ATOL_FORCE)


@pytest.mark.parametrize("platform", ["Reference", "CPU"])
def test_broken_bond_is_a_clear_error(platform):
    if platform not in available_platforms():
        pytest.skip(f"{platform} not present")
    assembly = Assembly.from_arrays([12, 12], [100.0, 100.0], 30.0, seed=2)
    positions = assembly.positions.copy()
    positions[3, :2] += 2.0
    with pytest.raises(BondBrokenError, match="R_F"):
        assembly.evaluate_openmm(positions, platform_name=platform)


def test_z_forces_vanish_on_reference(overlapping_assembly):
    assembly, positions, length = overlapping_assembly
    assert np.all(assembly.evaluate_openmm(positions, length).forces[:, 2] == 0.0)
