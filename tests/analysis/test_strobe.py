"""Frame-to-frame comparisons and the stroboscopic accumulator."""

import numpy as np
import pytest

from openmm_rings.analysis import (
    GridVoronoi,
    NotComputedError,
    RingShape,
    StroboscopicSeries,
    asphericity_change,
    bond_length_fluctuation,
    broken_bond_fraction,
    mean_squared_displacement,
    orientation_change,
)

BONDS = np.array([[0, 1], [1, 2], [2, 3], [0, 3]])


def test_no_bond_breaks_between_a_frame_and_itself():
    assert broken_bond_fraction(BONDS, BONDS) == 0.0


def test_broken_bond_fraction_counts_bonds_of_a_missing_in_b():
    # B keeps 3 of A's 4 bonds (written reversed) and gains two: f_b = 1/4 exactly.
    frame_b = np.array([[1, 0], [2, 1], [3, 0], [1, 3], [0, 2]])
    assert broken_bond_fraction(BONDS, frame_b) == 0.25
    assert broken_bond_fraction(BONDS, np.empty((0, 2), dtype=int)) == 1.0
    assert np.isnan(broken_bond_fraction(np.empty((0, 2), dtype=int), BONDS))


def test_mean_squared_displacement_uses_the_minimum_image():
    # Ring 0 crosses the boundary (0.5 -> 9.7 in a box of 10: displacement -0.8);
    # ring 1 moves (0.3, 0.4). <dr^2> = (0.64 + 0.25) / 2. tolerance: 1e-12
    centers_a = np.array([[0.5, 5.0], [4.0, 4.0]])
    centers_b = np.array([[9.7, 5.0], [4.3, 4.4]])
    expected = (0.8**2 + 0.5**2) / 2
    assert mean_squared_displacement(centers_a, centers_b, 10.0) == pytest.approx(
        expected, rel=1e-12
    )
    assert mean_squared_displacement(centers_a, centers_b, 10.0, mean_rg_squared=4.0) == (
        pytest.approx(expected / 4.0, rel=1e-12)
    )


def test_bond_length_fluctuation_of_a_uniform_dilation(triangular_lattice):
    # Every centre distance grows by (1 + e) with the box: dL^2 = e^2 on every shared
    # bond, across the periodic boundary too. tolerance: 1e-10 relative
    lattice = triangular_lattice
    bonds = (
        GridVoronoi(grid=420)
        .compute(lattice.positions, lattice.ring_index, lattice.box_length)
        .neighbors
    )
    strain = 0.03
    centers_b = lattice.centers * (1 + strain)
    value = bond_length_fluctuation(
        lattice.centers,
        centers_b,
        bonds,
        bonds,
        lattice.box_length,
        lattice.box_length * (1 + strain),
    )
    assert value == pytest.approx(strain**2, rel=1e-10)


def test_bond_length_fluctuation_only_counts_shared_bonds():
    # Bond 0-1 stretches 10 %, bond 1-2 is unchanged; 0-2 exists only in A and
    # 2-3 only in B. dL^2 = (0.1^2 + 0) / 2. tolerance: 1e-12
    centers_a = np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [5.0, 5.0]])
    centers_b = centers_a.copy()
    centers_b[0, 0] = 0.9
    bonds_a = [[0, 1], [1, 2], [0, 2]]
    bonds_b = [[1, 0], [2, 1], [2, 3]]
    value = bond_length_fluctuation(centers_a, centers_b, bonds_a, bonds_b, 10.0, 10.0)
    assert value == pytest.approx(0.1**2 / 2, rel=1e-12)
    assert np.isnan(bond_length_fluctuation(centers_a, centers_b, [[0, 3]], [[1, 3]], 10.0, 10.0))


def test_orientation_change_is_the_cosine_of_the_rotation():
    # tolerance: 1e-12
    angles = np.array([0.0, 0.3, 1.2, np.pi / 2])
    directions = np.column_stack((np.cos(angles), np.sin(angles)))
    turn = 0.4
    rotated = np.column_stack((np.cos(angles + turn), np.sin(angles + turn)))
    np.testing.assert_allclose(orientation_change(directions, rotated), np.cos(turn), atol=1e-12)
    np.testing.assert_allclose(orientation_change(directions, -3.0 * directions), 1.0, atol=1e-12)


def test_asphericity_change_is_b_minus_a():
    np.testing.assert_array_equal(
        asphericity_change([0.1, 0.5], [0.3, 0.2]), np.array([0.3, 0.2]) - np.array([0.1, 0.5])
    )


def stretched(frame, ring, factor):
    """Stretch one ring along x about its centre by ``factor``."""
    positions = frame.positions.copy()
    rows = frame.ring_index == ring
    positions[rows, 0] = frame.centers[ring, 0] + factor * (
        frame.positions[rows, 0] - frame.centers[ring, 0]
    )
    return positions


def test_stroboscopic_series_accumulates_consecutive_comparisons(build):
    # Rings inside the box (no wrapping) so that the frames can be edited freely, all
    # elongated 10 % along x so that their principal axes are defined.
    centers, box_length = build.lattice_centers(offset=(6.0, 6.0))
    centers = centers[centers.max(axis=1) < box_length - 6.0]
    rings = [c + (build.polygon(24, c) - c) * (1.1, 1.0) for c in centers]
    frame = build.assemble(rings, box_length, centers)
    move = np.array([0.4, -0.3, 0.0])
    elongated = stretched(frame, 5, 1.3)
    frames = [frame.positions, frame.positions + move, frame.positions + move, elongated + move]
    series = StroboscopicSeries(voronoi=GridVoronoi(grid=420))
    for positions in frames:
        series.compute(positions, frame.ring_index, box_length)
    assert series.n_comparisons == 3
    rg_squared = np.mean(
        RingShape().compute(frame.positions, frame.ring_index, box_length).radius_of_gyration ** 2
    )
    a_before = RingShape().compute(frame.positions, frame.ring_index, box_length).asphericity
    a_after = RingShape().compute(elongated, frame.ring_index, box_length).asphericity
    # tolerances: 1e-12 absolute on displacements and bond lengths (rounding of ~30 L)
    np.testing.assert_allclose(series.mean_squared_displacement, [0.25, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(series.normalized_msd, [0.25 / rg_squared, 0.0, 0.0], atol=1e-12)
    np.testing.assert_array_equal(series.broken_bond_fraction, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(series.bond_length_fluctuation, 0.0, atol=1e-12)
    np.testing.assert_allclose(series.mean_cos_dtheta, 1.0, atol=1e-12)
    np.testing.assert_allclose(
        series.mean_abs_da, [0.0, 0.0, (a_after[5] - a_before[5]) / len(centers)], atol=1e-12
    )
    assert a_after[5] - a_before[5] > 0.01


def test_reset_starts_a_new_series(triangular_lattice):
    lattice = triangular_lattice
    series = StroboscopicSeries(voronoi=GridVoronoi(grid=200))
    args = (lattice.positions, lattice.ring_index, lattice.box_length)
    series.compute(*args).compute(*args)
    assert series.n_comparisons == 1
    series.compute(*args, reset=True)
    assert series.n_comparisons == 0
    assert series.broken_bond_fraction.shape == (0,)


def test_series_before_compute_raises():
    with pytest.raises(NotComputedError, match="compute"):
        _ = StroboscopicSeries().broken_bond_fraction
