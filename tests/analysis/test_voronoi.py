"""Monomer Voronoi tessellations: lattice topology, defects, grid vs exact, invariants."""

import numpy as np
import pytest

from openmm_rings.analysis import DEFECT_COLORS, GridVoronoi, MonomerVoronoi, NotComputedError

# The lattice box is 84 sigma: G = 840 gives a grid spacing of 0.1 sigma, a tenth of
# the monomer spacing; G = 420 gives 0.2 sigma.
FINE_GRID = 840
GRID = 420


def compute(kind, frame):
    voronoi = GridVoronoi(grid=GRID) if kind == "grid" else MonomerVoronoi()
    return voronoi.compute(frame.positions, frame.ring_index, frame.box_length)


def pair_set(pairs):
    return {tuple(pair) for pair in pairs.tolist()}


@pytest.mark.parametrize("kind", ["grid", "exact"])
def test_triangular_lattice_is_six_fold_and_defect_free(kind, triangular_lattice):
    voronoi = compute(kind, triangular_lattice)
    n_rings = len(triangular_lattice.centers)
    np.testing.assert_array_equal(voronoi.coordination, np.full(n_rings, 6))
    np.testing.assert_array_equal(voronoi.charge, np.zeros(n_rings))
    assert not voronoi.defects.any()
    assert voronoi.defect_content == 0.0
    assert voronoi.neighbors.shape == (3 * n_rings, 2)


@pytest.mark.parametrize("kind", ["grid", "exact"])
def test_dislocation_dipole_has_two_five_seven_pairs(kind, dislocation_dipole):
    frame, ids = dislocation_dipole
    voronoi = compute(kind, frame)
    expected = np.full(len(frame.centers), 6)
    expected[[ids["A"], ids["B"]]] = 5
    expected[[ids["C"], ids["D"]]] = 7
    np.testing.assert_array_equal(voronoi.coordination, expected)
    assert voronoi.defect_content == 2.0
    assert (ids["A"], ids["B"]) not in pair_set(voronoi.neighbors)
    assert tuple(sorted((ids["C"], ids["D"]))) in pair_set(voronoi.neighbors)
    np.testing.assert_array_equal(np.flatnonzero(voronoi.defects), sorted(ids.values()))


def test_grid_and_exact_agree_on_a_disordered_packing(disordered_packing):
    frame = disordered_packing
    grid = GridVoronoi(grid=FINE_GRID).compute(frame.positions, frame.ring_index, frame.box_length)
    exact = MonomerVoronoi().compute(frame.positions, frame.ring_index, frame.box_length)
    assert exact.defect_content > 0  # the comparison covers defects
    np.testing.assert_array_equal(grid.neighbors, exact.neighbors)
    # Cell areas: each boundary pixel is misassigned by at most h / 2, so the worst case
    # is perimeter * h / 2 ~ 40 * 0.05 = 2; errors largely cancel (about 0.15 seen).
    # tolerance: 5 h = 0.5 sigma^2 absolute, cells are ~126 sigma^2
    spacing = frame.box_length / FINE_GRID
    np.testing.assert_allclose(grid.cell_areas, exact.cell_areas, rtol=0, atol=5 * spacing)


@pytest.mark.parametrize("kind", ["grid", "exact"])
def test_cell_areas_tile_the_box(kind, disordered_packing):
    # tolerance: 1e-12 relative (grid: exact count of pixels; exact: polygon sums)
    voronoi = compute(kind, disordered_packing)
    assert voronoi.cell_areas.sum() == pytest.approx(disordered_packing.box_length**2, rel=1e-12)
    assert np.all(voronoi.cell_areas > 0)


@pytest.mark.parametrize("kind", ["grid", "exact"])
def test_periodic_translation_leaves_the_topology_unchanged(kind, disordered_packing):
    frame = disordered_packing
    shift = np.array([31.37, -52.81, 0.0])
    moved = frame._replace(positions=np.mod(frame.positions + shift, frame.box_length))
    np.testing.assert_array_equal(compute(kind, moved).neighbors, compute(kind, frame).neighbors)


def test_neighbor_list_is_sorted_unique_and_ordered(disordered_packing):
    pairs = compute("grid", disordered_packing).neighbors
    assert np.all(pairs[:, 0] < pairs[:, 1])
    assert len(pair_set(pairs)) == len(pairs)
    np.testing.assert_array_equal(pairs, np.unique(pairs, axis=0))


def test_grid_labels_are_the_nearest_monomers_ring(disordered_packing):
    # Brute force at 300 random grid points: the minimum-image nearest monomer.
    frame = disordered_packing
    voronoi = GridVoronoi(grid=GRID).compute(frame.positions, frame.ring_index, frame.box_length)
    assert voronoi.labels.shape == (GRID, GRID)
    rng = np.random.default_rng(3)
    cells = rng.integers(0, GRID, (300, 2))
    points = (cells + 0.5) * frame.box_length / GRID
    separation = points[:, None, :] - frame.positions[None, :, :2]
    separation -= frame.box_length * np.round(separation / frame.box_length)
    nearest = np.argmin(np.einsum("ijk,ijk->ij", separation, separation), axis=1)
    np.testing.assert_array_equal(
        voronoi.labels[cells[:, 0], cells[:, 1]], frame.ring_index[nearest]
    )


def test_exact_voronoi_grows_a_too_narrow_image_band(disordered_packing):
    frame = disordered_packing
    narrow = MonomerVoronoi(margin=0.5).compute(frame.positions, frame.ring_index, frame.box_length)
    default = compute("exact", frame)
    np.testing.assert_array_equal(narrow.neighbors, default.neighbors)
    np.testing.assert_allclose(narrow.cell_areas, default.cell_areas, rtol=1e-12)


def test_sparse_system_needs_the_full_image_tiling(build):
    # Three rings in a large box: cells reach far beyond any narrow band.
    centers = [(10.0, 10.0), (30.0, 12.0), (20.0, 35.0)]
    frame = build.assemble([build.polygon(12, c) for c in centers], 60.0, centers)
    exact = MonomerVoronoi().compute(frame.positions, frame.ring_index, frame.box_length)
    grid = GridVoronoi(grid=600).compute(frame.positions, frame.ring_index, frame.box_length)
    np.testing.assert_array_equal(exact.neighbors, [[0, 1], [0, 2], [1, 2]])
    np.testing.assert_array_equal(grid.neighbors, exact.neighbors)
    assert exact.cell_areas.sum() == pytest.approx(60.0**2, rel=1e-12)


def test_near_cocircular_monomers_do_not_make_spurious_neighbours():
    # Single-monomer "rings" on a square lattice, jittered by 1e-12: every Voronoi
    # vertex is nearly four-fold and Qhull leaves edges ~1e-12 long between diagonal
    # sites. The default min_ridge_length drops them: z = 4 for all.
    side = 10
    sites = np.array([(i + 0.5, j + 0.5) for i in range(side) for j in range(side)])
    sites += np.random.default_rng(1).uniform(-1e-12, 1e-12, sites.shape)
    ring_index = np.arange(side * side)
    default = MonomerVoronoi().compute(sites, ring_index, float(side))
    np.testing.assert_array_equal(default.coordination, np.full(side * side, 4))
    every_edge = MonomerVoronoi(min_ridge_length=0.0).compute(sites, ring_index, float(side))
    assert every_edge.neighbors.shape[0] > default.neighbors.shape[0]


def test_defect_map_colours_rings_by_coordination(dislocation_dipole):
    from matplotlib.colors import to_rgba
    from matplotlib.figure import Figure

    frame, ids = dislocation_dipole
    voronoi = compute("grid", frame)
    ax = Figure().add_subplot()
    drawn = voronoi.plot(ax)
    colors = drawn.get_colors()
    assert len(drawn.get_segments()) == len(frame.centers)
    np.testing.assert_array_equal(colors[ids["A"]], to_rgba(DEFECT_COLORS[5]))
    np.testing.assert_array_equal(colors[ids["C"]], to_rgba(DEFECT_COLORS[7]))
    np.testing.assert_array_equal(colors[0], to_rgba(DEFECT_COLORS[6]))
    # each outline is closed and lies around its ring's centre inside the box
    outline = drawn.get_segments()[0]
    np.testing.assert_array_equal(outline[0], outline[-1])
    assert np.all((outline.mean(axis=0) > 0) & (outline.mean(axis=0) < frame.box_length))


@pytest.mark.parametrize("voronoi", [GridVoronoi(grid=10), MonomerVoronoi()])
def test_results_before_compute_raise(voronoi):
    for name in ("neighbors", "coordination", "defect_content", "cell_areas"):
        with pytest.raises(NotComputedError, match="compute"):
            getattr(voronoi, name)


def test_grid_size_is_validated():
    with pytest.raises(ValueError, match="grid"):
        GridVoronoi(grid=1.5)


def test_grid_labels_do_not_depend_on_the_number_of_threads(disordered_packing):
    frame = disordered_packing
    args = (frame.positions, frame.ring_index, frame.box_length)
    serial = GridVoronoi(grid=GRID, workers=1).compute(*args)
    threaded = GridVoronoi(grid=GRID, workers=-1).compute(*args)
    np.testing.assert_array_equal(threaded.labels, serial.labels)
    np.testing.assert_array_equal(threaded.neighbors, serial.neighbors)
