"""The defect map's outlines and an integral float grid size.

Written for the mutants of ``analysis/voronoi.py`` (a sample of 70 of 600) that
``test_voronoi.py`` let through (tests/README.md, mutation testing).
"""

import numpy as np
from matplotlib.figure import Figure

from openmm_rings.analysis import GridVoronoi

BOX = 30.0


def _polygon(n, center, radius=2.0):
    t = 2 * np.pi * np.arange(n) / n
    return np.asarray(center) + radius * np.column_stack((np.cos(t), np.sin(t)))


def test_outlines_are_the_rings_around_their_wrapped_centres():
    """Ring 0 inside the box; ring 1 centred 1 from the corner (0, 0), so that its
    monomers are wrapped to all four corners; ring 2 of another size. Each outline is the
    ring whole around its centre in [0, L), closed by its first monomer."""
    rings = [_polygon(8, (15.0, 15.0)), _polygon(10, (1.0, 1.0)), _polygon(7, (8.0, 24.0))]
    positions = np.mod(np.concatenate(rings), BOX)
    ring_index = np.repeat([0, 1, 2], [8, 10, 7])
    voronoi = GridVoronoi(grid=60).compute(positions, ring_index, BOX)
    outlines = voronoi.plot(Figure().add_subplot()).get_segments()
    assert len(outlines) == 3
    for outline, ring in zip(outlines, rings, strict=True):
        expected = np.concatenate((ring, ring[:1]))
        np.testing.assert_allclose(outline, expected, rtol=0, atol=1e-12)


def test_an_integral_float_grid_is_accepted():
    assert GridVoronoi(grid=16.0).grid == 16
    assert GridVoronoi(grid=1000.0).grid == 1000


def test_cell_check_rejects_an_empty_circle_past_either_edge_of_the_band():
    """``_cells_verified`` on one hand-placed ridge (box 10, band margin 0.5): the empty
    circle of a Voronoi vertex at x = 0.1 with radius 1 reaches x = -0.9, past the lower
    edge -0.5, so the cell may be cut by a missing image; mirrored, past L + 0.5; and
    well inside, verified."""
    from openmm_rings.analysis.voronoi import _cells_verified

    ridge_points, ridge_vertices = np.array([[0, 1]]), np.array([[0, 1]])
    length, margin = 10.0, 0.5

    def verified(site, corners):
        points = np.array([site, [site[0] + 3.0, site[1]]])
        return _cells_verified(points, np.array(corners), ridge_points, ridge_vertices,
                               length, margin)

    assert not verified([1.1, 5.0], [[0.1, 5.0], [0.1, 5.5]])   # left: 0.1 - 1.0 < -0.5
    assert not verified([5.0, 1.1], [[5.0, 0.1], [5.5, 0.1]])   # bottom
    assert not verified([8.9, 5.0], [[9.9, 5.0], [9.9, 5.5]])   # right: 9.9 + 1.0 > 10.5
    assert not verified([5.0, 8.9], [[5.0, 9.9], [5.5, 9.9]])   # top
    assert verified([5.0, 5.0], [[6.0, 5.0], [6.0, 5.5]])       # inside: radius ~1.1
    assert not _cells_verified(np.zeros((2, 2)), np.zeros((2, 2)), ridge_points,
                               np.array([[0, -1]]), length, margin)  # an unbounded ridge
