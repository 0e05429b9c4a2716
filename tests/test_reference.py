"""The numpy double-precision evaluator against LAMMPS, analytic values and its own gradient."""

import numpy as np
import pytest

from openmm_rings import Assembly, BondBrokenError
from openmm_rings.geometry import regular_polygon

RTOL_ENERGY = 1e-9
ATOL_FORCE = 1e-8
RTOL_PRESSURE = 1e-9


def test_matches_lammps(lammps_case):
    assembly, ref = lammps_case
    result = assembly.evaluate(ref["positions"], float(ref["box_length"]))
    for term in ("energy", "energy_wca", "energy_fene", "energy_bend"):
        assert getattr(result, term) == pytest.approx(float(ref[term]), rel=RTOL_ENERGY), term
    np.testing.assert_allclose(result.forces, ref["forces"], rtol=0, atol=ATOL_FORCE)
    assert result.pressure == pytest.approx(float(ref["pressure"]), rel=RTOL_PRESSURE)
    scale = np.abs(ref["monomer_virial"]).max()
    np.testing.assert_allclose(
        result.monomer_virial, ref["monomer_virial"], rtol=0, atol=RTOL_PRESSURE * scale
    )


def test_monomer_virial_sums_to_virial(lammps_case):
    assembly, ref = lammps_case
    result = assembly.evaluate(ref["positions"], float(ref["box_length"]))
    assert result.monomer_virial.sum() == pytest.approx(result.virial, rel=1e-12)
    assert result.pressure == pytest.approx(
        result.virial / (2 * float(ref["box_length"]) ** 2), rel=1e-15
    )


def test_independent_of_periodic_image(lammps_case):
    """Shifting monomers by whole box vectors changes nothing (to rounding)."""
    assembly, ref = lammps_case
    length = float(ref["box_length"])
    rng = np.random.default_rng(3)
    shifted = ref["positions"].copy()
    shifted[:, :2] += length * rng.integers(-2, 3, size=(len(shifted), 2))
    a = assembly.evaluate(ref["positions"], length)
    b = assembly.evaluate(shifted, length)
    assert b.energy == pytest.approx(a.energy, rel=1e-12)
    np.testing.assert_allclose(b.forces, a.forces, rtol=0, atol=1e-9)


def test_forces_are_minus_gradient(overlapping_assembly):
    assembly, positions, length = overlapping_assembly
    forces = assembly.evaluate(positions, length).forces
    rng = np.random.default_rng(5)
    h = 1e-6
    for i in rng.choice(assembly.n_monomers, size=12, replace=False):
        for axis in range(2):
            plus, minus = positions.copy(), positions.copy()
            plus[i, axis] += h
            minus[i, axis] -= h
            grad = (
                assembly.evaluate(plus, length).energy - assembly.evaluate(minus, length).energy
            ) / (2 * h)
            assert -grad == pytest.approx(forces[i, axis], rel=1e-5, abs=1e-4)


def test_pressure_is_minus_energy_derivative_under_affine_strain(overlapping_assembly):
    """P = -dU/dA for x -> lambda x, L -> lambda L (SPEC section 5)."""
    assembly, positions, length = overlapping_assembly
    h = 1e-6

    def energy(lam):
        return assembly.evaluate(positions * lam, length * lam).energy

    d_energy = (energy(1 + h) - energy(1 - h)) / (2 * h)
    d_area = 2 * length**2
    assert assembly.evaluate(positions, length).pressure == pytest.approx(
        -d_energy / d_area, rel=1e-6
    )


def test_z_forces_are_exactly_zero(overlapping_assembly):
    assembly, positions, length = overlapping_assembly
    assert np.all(assembly.evaluate(positions, length).forces[:, 2] == 0.0)


@pytest.mark.parametrize("n", [6, 12, 40])
@pytest.mark.parametrize("K", [10.0, 100.0])
def test_regular_polygon_energies(n, K):
    """A regular n-gon of side b: n FENE(b), n WCA(b), bending n K (1 - cos(2 pi / n))."""
    b = 0.95
    length = 4 * n
    positions = np.zeros((n, 3))
    positions[:, :2] = regular_polygon(n, b, center=(length / 2, length / 2), angle=0.3)
    assembly = Assembly.from_arrays([n], [K], length, positions=positions)
    c = assembly.constants
    result = assembly.evaluate()
    fene = _fene(c, b)
    wca = 4 * (b**-12 - b**-6) + 1
    assert result.energy_bend == pytest.approx(n * K * (1 - np.cos(2 * np.pi / n)), rel=1e-12)
    assert result.energy_fene == pytest.approx(n * fene, rel=1e-12)
    assert result.energy_wca == pytest.approx(n * wca, rel=1e-12)


def test_polygon_at_equilibrium_bond_length_is_force_free():
    assembly = Assembly.from_arrays([30], [100.0], 60.0, seed=1)
    assert assembly.evaluate().fnorm < 1e-10


def test_two_monomers_at_known_distance():
    """One inter-ring pair at r: E_wca rises by the analytic WCA(r), the force is its slope."""
    b = 0.96
    far = np.zeros((12, 3))
    far[:6, :2] = regular_polygon(6, b, center=(10.0, 10.0))
    far[6:, :2] = regular_polygon(6, b, center=(20.0, 10.0), angle=np.pi)
    assembly = Assembly.from_arrays([6, 6], [100.0, 100.0], 40.0, positions=far)
    base = assembly.evaluate()
    for r in (0.9, 1.0, 1.1):
        near = far.copy()
        gap = near[6, 0] - near[0, 0]
        near[6:, 0] -= gap - r
        result = assembly.evaluate(near)
        wca = 4 * (r**-12 - r**-6) + 1
        assert result.energy_wca - base.energy_wca == pytest.approx(wca, rel=1e-10)
        slope = 24 * (2 * r**-13 - r**-7)
        assert result.forces[6, 0] - base.forces[6, 0] == pytest.approx(slope, rel=1e-10)
        assert result.pressure == pytest.approx(
            (base.virial + r * slope) / (2 * 40.0**2), rel=1e-10
        )


def test_fene_at_known_distance():
    """Bond 0-1 of a hexagon stretched to r: FENE energy and radial force are analytic."""
    b = 0.96
    positions = np.zeros((6, 3))
    positions[:, :2] = regular_polygon(6, b, center=(10.0, 10.0))
    assembly = Assembly.from_arrays([6], [100.0], 30.0, positions=positions)
    c = assembly.constants
    for r in (1.0, 1.2, 1.45):
        moved = positions.copy()
        direction = (positions[1] - positions[0]) / b
        moved[1] = positions[0] + r * direction
        result = assembly.evaluate(moved)
        d_next = np.linalg.norm(moved[2] - moved[1])
        expected = 4 * _fene(c, b) + _fene(c, r) + _fene(c, d_next)
        assert result.energy_fene == pytest.approx(expected, rel=1e-12)


def test_bond_past_fene_limit_raises():
    assembly = Assembly.from_arrays([12, 12], [100.0, 100.0], 30.0, seed=2)
    positions = assembly.positions.copy()
    positions[3, :2] += 2.0
    with pytest.raises(BondBrokenError, match="R_F = 1.5") as info:
        assembly.evaluate(positions)
    assert {2, 3, 4} >= set(info.value.bonds.ravel())
    assert np.all(info.value.lengths >= 1.5)


def _fene(constants, r):
    return -constants.fene_k * constants.fene_r_max**2 * np.log(1 - (r / constants.fene_r_max) ** 2)
