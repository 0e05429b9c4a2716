"""Ring shape: rings cut by the boundary right after their first monomers, default rods.

Written for the mutants of ``analysis/shape.py`` (a sample of 150 of 621) that
``test_shape.py`` let through (tests/README.md, mutation testing).
"""

import numpy as np
import pytest
from matplotlib.figure import Figure

from openmm_rings.analysis import RingShape, packing_fraction, ring_areas, ring_centers

BOX = 20.0


def _cut_rings(first_ring_size, cut_after):
    """Ring 0: a regular polygon of ``first_ring_size`` vertices of circumradius 2 whose
    vertices 0 .. cut_after lie left of x = 0 (wrapped to x ~ 20) and the others right of
    it; ring 1: a square of side 2 far from the boundary. Returns positions, ring index,
    the centres and the areas worked out by hand."""
    n = first_ring_size
    t = 2 * np.pi * np.arange(n) / n
    # Clockwise, vertices 0 .. cut_after the leftmost (placed symmetrically about the
    # horizontal through the centre); the boundary x = 0 runs between them and the rest.
    angles = np.pi + cut_after * np.pi / n - t
    xy = 2.0 * np.column_stack((np.cos(angles), np.sin(angles)))
    split = 0.5 * (xy[0, 0] + xy[cut_after + 1, 0])
    center0 = np.array([-split, 10.0])
    ring0 = center0 + xy
    assert np.all(ring0[: cut_after + 1, 0] < 0) and np.all(ring0[cut_after + 1 :, 0] > 0)
    ring1 = np.array([[9.0, 9.0], [11.0, 9.0], [11.0, 11.0], [9.0, 11.0]])
    positions = np.mod(np.concatenate((ring0, ring1)), BOX)
    ring_index = np.repeat([0, 1], [n, 4])
    area0 = 0.5 * n * 4.0 * np.sin(2 * np.pi / n)  # (n / 2) R^2 sin(2 pi / n)
    return positions, ring_index, np.array([np.mod(center0, BOX), [10.0, 10.0]]), [area0, 4.0]


@pytest.mark.parametrize("size", [7, 8])
@pytest.mark.parametrize("cut_after", [0, 1])
def test_a_ring_cut_after_its_first_or_second_monomer(size, cut_after):
    """The next ring starts at an odd (7) or even (8) index; the cut lies between
    monomers 0-1 or 1-2 of ring 0."""
    positions, ring_index, centers, areas = _cut_rings(size, cut_after)
    # tolerance: centres and areas of exact polygons, to round-off
    np.testing.assert_allclose(ring_centers(positions, ring_index, BOX), centers, atol=1e-12)
    np.testing.assert_allclose(ring_areas(positions, ring_index, BOX), areas, rtol=1e-12)
    assert packing_fraction(positions, ring_index, BOX) == pytest.approx(
        sum(areas) / BOX**2, rel=1e-12
    )


def test_default_rods_are_sqrt_l1_long_from_minus_to_plus_u():
    """A rhombus (+-2, 0), (0, +-1) about (10, 10): S = diag(2, 0.5), l1 = 2, u = (1, 0);
    the rod runs from centre - sqrt(2) / 2 u to centre + sqrt(2) / 2 u."""
    positions = np.array([[12.0, 10.0], [10.0, 11.0], [8.0, 10.0], [10.0, 9.0]])
    shape = RingShape().compute(positions, np.zeros(4, dtype=int), BOX)
    half = np.sqrt(2.0) / 2
    np.testing.assert_allclose(
        shape.rods(), [[[10.0 - half, 10.0], [10.0 + half, 10.0]]], rtol=0, atol=1e-12
    )


def test_rod_plot_spans_the_box():
    positions = np.array([[12.0, 10.0], [10.0, 11.0], [8.0, 10.0], [10.0, 9.0]])
    shape = RingShape().compute(positions, np.zeros(4, dtype=int), BOX)
    ax = Figure().add_subplot()
    shape.plot(ax)
    assert ax.get_xlim() == (0.0, BOX) and ax.get_ylim() == (0.0, BOX)
