"""D2min: zero under affine maps, positive around a non-affine move, and a naive reference."""

import numpy as np
import pytest
from scipy.spatial import Delaunay

from openmm_rings.analysis import GridVoronoi, d2min

BOX = 400.0


@pytest.fixture
def cluster():
    """A disordered 8 x 8 cluster of centres in the middle of a large box.

    Neighbours are its Delaunay edges; no pair is near the periodic boundary.
    """
    rng = np.random.default_rng(11)
    grid = np.array([(i, j) for i in range(8) for j in range(8)], dtype=float) * 10.0
    centers = 0.5 * BOX - 35.0 + grid + rng.uniform(-2.0, 2.0, grid.shape)
    simplices = Delaunay(centers).simplices
    edges = np.concatenate([simplices[:, [0, 1]], simplices[:, [1, 2]], simplices[:, [0, 2]]])
    return centers, np.unique(np.sort(edges, axis=1), axis=0)


def neighbour_sets(pairs, n_rings):
    sets = [set() for _ in range(n_rings)]
    for i, j in pairs:
        sets[i].add(j)
        sets[j].add(i)
    return sets


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_affine_maps_give_zero(cluster, seed):
    # Random J with shear, rotation and dilation, plus a translation.
    # tolerance: 1e-10 absolute (separations ~10, so ~1e-12 relative)
    centers, pairs = cluster
    rng = np.random.default_rng(seed)
    strain = np.eye(2) + rng.uniform(-0.3, 0.3, (2, 2))
    middle = centers.mean(axis=0)
    moved = middle + (centers - middle) @ strain.T + rng.uniform(-5, 5, 2)
    np.testing.assert_allclose(d2min(centers, moved, pairs, BOX, BOX), 0.0, atol=1e-10)


def test_dilation_with_the_box_across_the_boundary(triangular_lattice):
    # Box and centres scaled together: affine in the periodic sense, many bonds wrap.
    # tolerance: 1e-10 absolute
    lattice = triangular_lattice
    pairs = (
        GridVoronoi(grid=420)
        .compute(lattice.positions, lattice.ring_index, lattice.box_length)
        .neighbors
    )
    scale = 0.97
    result = d2min(
        lattice.centers,
        scale * lattice.centers,
        pairs,
        lattice.box_length,
        scale * lattice.box_length,
    )
    assert np.all(np.isfinite(result))
    np.testing.assert_allclose(result, 0.0, atol=1e-10)


def test_a_displaced_ring_is_non_affine_only_locally(cluster):
    centers, pairs = cluster
    moved = centers.copy()
    ring = 27
    moved[ring] += (0.8, 0.3)
    result = d2min(centers, moved, pairs, BOX, BOX)
    neighbours = neighbour_sets(pairs, len(centers))
    touched = {ring} | neighbours[ring]
    assert result[ring] > 0.01
    assert all(result[j] > 1e-4 for j in neighbours[ring])
    untouched = [i for i in range(len(centers)) if i not in touched]
    # tolerance: 1e-10 absolute for rings whose neighbourhood excludes the moved ring
    np.testing.assert_allclose(result[untouched], 0.0, atol=1e-10)


def test_matches_a_per_ring_least_squares_reference(cluster):
    # Naive reference: for each ring solve min_J sum |dB - J dA|^2 with lstsq.
    # tolerance: 1e-9 relative
    centers, pairs = cluster
    rng = np.random.default_rng(5)
    moved = centers + rng.normal(0.0, 0.5, centers.shape)
    result = d2min(centers, moved, pairs, BOX, BOX)
    for i, others in enumerate(neighbour_sets(pairs, len(centers))):
        others = sorted(others)
        sep_a = centers[others] - centers[i]
        sep_b = moved[others] - moved[i]
        solution, *_ = np.linalg.lstsq(sep_a, sep_b, rcond=None)  # sep_b ~ sep_a @ J^T
        residual = sep_b - sep_a @ solution
        assert result[i] == pytest.approx(np.sum(residual**2) / len(others), rel=1e-9)


def test_undetermined_rings_are_nan():
    # Ring 0 has one neighbour; ring 2 has neighbours 1 and 3 on one line through it.
    centers = np.array([[0.0, 5.0], [1.0, 1.0], [2.0, 1.0], [3.0, 1.0], [2.0, 3.0]])
    pairs = [[0, 4], [1, 2], [2, 3], [1, 4], [3, 4]]
    result = d2min(centers, centers * 1.01, pairs, 50.0, 50.0)
    assert np.isnan(result[0])
    assert np.isnan(result[2])
    assert np.all(np.isfinite(result[[1, 3, 4]]))


def test_neighbour_ids_are_checked(cluster):
    centers, _ = cluster
    with pytest.raises(ValueError, match="ring"):
        d2min(centers, centers, np.array([[0, len(centers)]]), BOX, BOX)
