"""The numpy evaluator's remaining paths, against LAMMPS and values worked out by hand.

Written for the mutants of ``reference.py`` that ``test_reference.py`` let through
(tests/README.md, mutation testing): the norm of the forces, a candidate pair list (the
Verlet path), a system with no WCA pair and with exactly one, a bond exactly at R_F in
every direction, positions of the wrong length, and the frozen result.
"""

import dataclasses

import numpy as np
import pytest

from openmm_rings import Assembly, BondBrokenError, reference
from openmm_rings.geometry import regular_polygon

WCA_CUTOFF = 2.0 ** (1.0 / 6.0)
FENE_K, R_F = 15.0, 1.5  # the model's FENE constants (SPEC section 1), not read from it
STRETCHED = 1.2
"""Bond length above the WCA cutoff: bonded neighbours then are no WCA pair."""


def _wca(r):
    return 4 * (r**-12 - r**-6) + 1


def _wca_slope(r):
    """-dU/dr of WCA."""
    return 24 * (2 * r**-13 - r**-7)


def _fene(r):
    return -FENE_K * R_F**2 * np.log(1 - (r / R_F) ** 2)


def _fene_virial(r):
    """r . F of one FENE bond, -r dU/dr."""
    return -2 * FENE_K * r**2 / (1 - (r / R_F) ** 2)


def test_fnorm_is_the_norm_of_the_lammps_forces(lammps_case):
    assembly, ref = lammps_case
    result = assembly.evaluate(ref["positions"], float(ref["box_length"]))
    expected = np.sqrt(np.sum(ref["forces"][:, :2] ** 2))
    assert result.fnorm == pytest.approx(expected, rel=1e-9)
    assert result.fnorm > 1.0  # the reference states are far from force-free


def _all_pairs_within(positions, box_length, radius):
    """Every pair i < j closer than ``radius`` (minimum image), by brute force."""
    xy = np.asarray(positions)[:, :2]
    d = xy[:, None, :] - xy[None, :, :]
    d -= box_length * np.round(d / box_length)
    first, second = np.nonzero(np.triu(np.hypot(d[..., 0], d[..., 1]) < radius, k=1))
    return np.column_stack((first, second))


@pytest.mark.parametrize("radius", [WCA_CUTOFF + 0.3, 2.5])
def test_a_candidate_pair_list_gives_the_lammps_values(lammps_case, radius):
    """pairs= (a Verlet list, a superset of the pairs within the cutoff) changes nothing."""
    assembly, ref = lammps_case
    length = float(ref["box_length"])
    # Unwrapped positions: the candidate separations must be taken as minimum images.
    rng = np.random.default_rng(2)
    positions = ref["positions"].copy()
    positions[:, :2] += length * rng.integers(-1, 2, size=(len(positions), 2))
    pairs = _all_pairs_within(ref["positions"], length, radius)
    result = reference.evaluate(assembly.topology, assembly.constants, positions, length, pairs)
    for term in ("energy", "energy_wca", "energy_fene", "energy_bend"):
        assert getattr(result, term) == pytest.approx(float(ref[term]), rel=1e-9), term
    np.testing.assert_allclose(result.forces, ref["forces"], rtol=0, atol=1e-8)
    assert result.pressure == pytest.approx(float(ref["pressure"]), rel=1e-9)


def _two_hexagons(gap):
    """Two regular hexagons of side STRETCHED, tips facing along x ``gap`` apart.

    Bonded neighbours (1.2) and second neighbours (2.08) lie beyond the WCA cutoff, and
    the tips' neighbours are 1.9 or more from the other tip: the tips are the only pair
    closer than the cutoff when gap < 1.12.
    """
    length = 40.0
    positions = np.zeros((12, 3))
    radius = STRETCHED  # a hexagon's circumradius is its side
    positions[:6, :2] = regular_polygon(6, STRETCHED, center=(10.0, 20.0), angle=0.0)
    positions[6:, :2] = regular_polygon(
        6, STRETCHED, center=(10.0 + 2 * radius + gap, 20.0), angle=np.pi
    )
    return Assembly.from_arrays([6, 6], [100.0, 100.0], length, positions=positions), length


def _hexagon_values(length, k_bend=100.0):
    """E_fene, E_bend and the virial of two stretched hexagons without WCA pairs."""
    e_fene = 12 * _fene(STRETCHED)
    e_bend = 12 * k_bend * (1 - np.cos(np.pi / 3))
    virial = 12 * _fene_virial(STRETCHED)
    return e_fene, e_bend, virial


def test_no_wca_pair_at_all():
    assembly, length = _two_hexagons(gap=5.0)
    result = assembly.evaluate()
    e_fene, e_bend, virial = _hexagon_values(length)
    assert result.energy_wca == 0.0
    assert result.energy_fene == pytest.approx(e_fene, rel=1e-12)
    assert result.energy_bend == pytest.approx(e_bend, rel=1e-12)
    assert result.energy == pytest.approx(e_fene + e_bend, rel=1e-12)
    assert result.pressure == pytest.approx(virial / (2 * length**2), rel=1e-10)
    # Bending of a regular polygon is force-free (its energy does not change with the
    # size, and by symmetry the force on each vertex is radial); each vertex feels its two
    # bond tensions f at 120 degrees, a resultant 2 f cos(60 deg) = f towards the centre.
    f_bond = 2 * FENE_K * STRETCHED / (1 - (STRETCHED / R_F) ** 2)
    magnitude = np.hypot(result.forces[:, 0], result.forces[:, 1])
    np.testing.assert_allclose(magnitude, f_bond, rtol=1e-10)


@pytest.mark.parametrize("gap", [0.9, 1.0, 1.1])
def test_exactly_one_wca_pair(gap):
    assembly, length = _two_hexagons(gap)
    result = assembly.evaluate()
    e_fene, e_bend, virial = _hexagon_values(length)
    assert result.energy_wca == pytest.approx(_wca(gap), rel=1e-10)
    assert result.energy_fene == pytest.approx(e_fene, rel=1e-12)
    assert result.pressure == pytest.approx(
        (virial + gap * _wca_slope(gap)) / (2 * length**2), rel=1e-10
    )
    # The pair pushes the tips (monomers 0 and 6) apart along x.
    apart = _two_hexagons(gap=5.0)[0].evaluate()
    push = result.forces - apart.forces
    assert push[6, 0] == pytest.approx(_wca_slope(gap), rel=1e-10)
    assert push[0, 0] == pytest.approx(-_wca_slope(gap), rel=1e-10)
    others = np.delete(np.arange(12), [0, 6])
    np.testing.assert_allclose(push[others], 0.0, atol=1e-9)
    assert result.monomer_virial[[0, 6]] - apart.monomer_virial[[0, 6]] == pytest.approx(
        [gap * _wca_slope(gap) / 2] * 2, rel=1e-10
    )


RING_AT_R_F = np.array([[10.0, 10.0], [11.5, 10.0], [12.0, 11.0], [11.5, 12.0], [10.5, 12.0],
                        [10.0, 11.0]])  # fmt: skip
"""A 6-monomer ring whose bond 0-1 is exactly R_F long; the other bonds are 1 or 1.118
and every non-bonded pair is 1.8 or more apart. Every coordinate and difference is exact
in binary, also after turns by 90 degrees about (11, 11), so |r_1 - r_0| = 1.5 to the
last bit."""


def _ring_at_r_f(quarter_turns):
    """RING_AT_R_F turned so that its bond 0-1 points along +x, +y, -x or -y."""
    corners = RING_AT_R_F - 11.0
    for _ in range(quarter_turns):
        corners = np.column_stack((-corners[:, 1], corners[:, 0]))
    positions = np.zeros((6, 3))
    positions[:, :2] = corners + 11.0
    return positions


def _bond_lengths(positions):
    return np.linalg.norm(positions - np.roll(positions, -1, axis=0), axis=1)


@pytest.mark.parametrize("quarter_turns", [0, 1, 2, 3])
def test_a_bond_exactly_at_r_f_is_broken(quarter_turns):
    positions = _ring_at_r_f(quarter_turns)
    assert _bond_lengths(positions)[0] == 1.5 and _bond_lengths(positions)[1:].max() < 1.2
    assembly = Assembly.from_arrays([6], [10.0], 30.0, positions=positions)
    with pytest.raises(BondBrokenError) as info:
        assembly.evaluate()
    np.testing.assert_array_equal(np.sort(info.value.bonds, axis=1), [[0, 1]])
    np.testing.assert_array_equal(info.value.lengths, [1.5])


@pytest.mark.parametrize("quarter_turns", [0, 1, 2, 3])
def test_a_bond_just_below_r_f_has_the_fene_energy(quarter_turns):
    positions = _ring_at_r_f(quarter_turns)
    positions[1] = positions[0] + (1.49 / 1.5) * (positions[1] - positions[0])
    assembly = Assembly.from_arrays([6], [10.0], 30.0, positions=positions)
    result = assembly.evaluate()
    assert result.energy_fene == pytest.approx(np.sum(_fene(_bond_lengths(positions))), rel=1e-12)
    assert _bond_lengths(positions)[0] == pytest.approx(1.49, rel=1e-15)


@pytest.mark.parametrize("extra", [-1, 1])
def test_positions_of_the_wrong_length_are_refused(extra):
    assembly = Assembly.from_arrays([12, 12], [100.0, 100.0], 30.0, seed=2)
    positions = assembly.positions
    if extra > 0:
        positions = np.vstack((positions, positions[:1]))
    else:
        positions = positions[:-1]
    with pytest.raises(ValueError, match="rows"):
        reference.evaluate(assembly.topology, assembly.constants, positions, 30.0)


def test_an_evaluation_is_frozen_and_hashable():
    result = Assembly.from_arrays([12], [100.0], 30.0, seed=2).evaluate()
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.energy = 0.0
    assert hash(result) == hash(result)  # identity: the arrays are not compared
    assert result == result
