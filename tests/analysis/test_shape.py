"""Ring shape descriptors against analytic shapes (circle, ellipse, regular polygon)."""

import numpy as np
import pytest

from openmm_rings.analysis import (
    NotComputedError,
    RingShape,
    asphericity,
    asphericity_susceptibility,
    gyration_tensors,
    packing_fraction,
    principal_directions,
    radius_of_gyration,
    ring_areas,
    ring_centers,
    unwrap_rings,
)

BOX = 50.0


def ellipse(semi_x, semi_y, n_points, center=(0.0, 0.0), angle=0.0):
    """Points (a cos t, b sin t), t uniform in [0, 2 pi), rotated by ``angle``."""
    t = 2.0 * np.pi * np.arange(n_points) / n_points
    local = np.column_stack((semi_x * np.cos(t), semi_y * np.sin(t)))
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    return np.asarray(center) + local @ rotation.T


def one_ring(points):
    return np.column_stack((points, np.zeros(len(points)))), np.zeros(len(points), dtype=int)


def test_circle_is_not_aspherical(build):
    # tolerance: 1e-12 absolute on a, 1e-12 relative on R_g (rounding only)
    points = build.polygon(64, (25.0, 25.0), phase=0.3)
    positions, ring = one_ring(points)
    radius = build.circumradius(64)
    assert asphericity(positions, ring, BOX)[0] == pytest.approx(0.0, abs=1e-12)
    assert radius_of_gyration(positions, ring, BOX)[0] == pytest.approx(radius, rel=1e-12)


@pytest.mark.parametrize("semi_x, semi_y", [(6.0, 3.0), (2.0, 5.0), (4.0, 3.9)])
def test_ellipse_asphericity_and_eigenvalues(semi_x, semi_y):
    # For t uniform the discrete gyration tensor is exactly diag(a^2/2, b^2/2).
    # tolerance: 1e-12 relative (rounding only)
    positions, ring = one_ring(ellipse(semi_x, semi_y, 400, center=(20.0, 30.0)))
    expected = ((semi_x**2 - semi_y**2) / (semi_x**2 + semi_y**2)) ** 2
    assert asphericity(positions, ring, BOX)[0] == pytest.approx(expected, rel=1e-12)
    tensor = gyration_tensors(positions, ring, BOX)[0]
    np.testing.assert_allclose(
        tensor, np.diag([semi_x**2 / 2, semi_y**2 / 2]), rtol=0, atol=1e-12 * semi_x**2
    )
    shape = RingShape().compute(positions, ring, BOX)
    np.testing.assert_allclose(
        shape.eigenvalues[0], sorted([semi_x**2 / 2, semi_y**2 / 2], reverse=True), rtol=1e-12
    )


@pytest.mark.parametrize("angle", [0.0, 0.4, 1.3, -0.9, np.pi / 2])
def test_principal_direction_of_rotated_ellipse(angle):
    # tolerance: |u . e| = 1 to 1e-12; u_x >= 0 by convention
    positions, ring = one_ring(ellipse(5.0, 2.0, 300, center=(25.0, 25.0), angle=angle))
    direction = principal_directions(positions, ring, BOX)[0]
    axis = np.array([np.cos(angle), np.sin(angle)])
    assert abs(direction @ axis) == pytest.approx(1.0, abs=1e-12)
    assert np.linalg.norm(direction) == pytest.approx(1.0, abs=1e-12)
    assert direction[0] >= 0.0


def test_regular_polygon_area_either_orientation(build):
    # tolerance: 1e-12 relative
    n = 24
    radius = build.circumradius(n)
    exact = 0.5 * n * radius**2 * np.sin(2.0 * np.pi / n)
    counter = build.polygon(n, (10.0, 10.0))
    clockwise = counter[::-1] + np.array([20.0, 0.0])
    frame = build.assemble([counter, clockwise], BOX, [(10.0, 10.0), (30.0, 10.0)])
    np.testing.assert_allclose(
        ring_areas(frame.positions, frame.ring_index, BOX), exact, rtol=1e-12
    )
    assert packing_fraction(frame.positions, frame.ring_index, BOX) == pytest.approx(
        2.0 * exact / BOX**2, rel=1e-12
    )


def test_boundary_crossing_rings_match_unwrapped_copies(build):
    # Rings straddling an edge and a corner against the same rings inside the box.
    # tolerance: 1e-10 absolute (coordinates ~ L, differences are rounding)
    inner_centers = np.array([(20.0, 25.0), (30.0, 20.0)])
    crossing_centers = np.array([(0.5, 25.0), (BOX - 1.0, 0.7)])
    shapes = [ellipse(6.0, 3.0, 40, angle=0.7), ellipse(4.0, 2.5, 30, angle=-0.2)]
    inner = build.assemble(
        [s + c for s, c in zip(shapes, inner_centers, strict=True)], BOX, inner_centers
    )
    crossing = build.assemble(
        [s + c for s, c in zip(shapes, crossing_centers, strict=True)], BOX, crossing_centers
    )
    assert np.any(np.abs(np.diff(crossing.positions[:, :2], axis=0)) > BOX / 2)
    ref = RingShape().compute(inner.positions, inner.ring_index, BOX)
    got = RingShape().compute(crossing.positions, crossing.ring_index, BOX)
    for name in (
        "asphericity",
        "radius_of_gyration",
        "area",
        "gyration_tensor",
        "principal_direction",
    ):
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), rtol=0, atol=1e-10)
    np.testing.assert_allclose(got.centers, np.mod(crossing_centers, BOX), rtol=0, atol=1e-10)
    np.testing.assert_allclose(
        ring_centers(crossing.positions, crossing.ring_index, BOX), got.centers, atol=1e-12
    )


def test_unwrap_shifts_monomers_by_whole_boxes(build):
    # tolerance: 1e-10 on the shift, which must be an integer number of boxes
    original = build.polygon(30, (BOX - 0.5, BOX - 0.5))  # overhangs the corner
    wrapped = np.mod(original, BOX)
    unwrapped = unwrap_rings(wrapped, np.zeros(30, dtype=int), BOX)
    shift = (unwrapped - original) / BOX
    np.testing.assert_allclose(shift, np.round(shift), atol=1e-10)
    np.testing.assert_allclose(shift - shift[0], 0.0, atol=1e-10)
    np.testing.assert_array_equal(unwrapped[0], wrapped[0])


def test_planar_and_3d_positions_agree(triangular_lattice):
    lattice = triangular_lattice
    full = asphericity(lattice.positions, lattice.ring_index, lattice.box_length)
    planar = asphericity(lattice.positions[:, :2], lattice.ring_index, lattice.box_length)
    np.testing.assert_array_equal(full, planar)


def test_susceptibility_from_its_definition():
    # <a^2> = (0.01 + 0.09) / 2 = 0.05, <a>^2 = 0.04, chi_a = 0.05 / 0.04 - 1 = 0.25.
    # tolerance: 1e-12 relative
    assert asphericity_susceptibility([0.1, 0.3]) == pytest.approx(0.25, rel=1e-12)
    assert asphericity_susceptibility([0.2, 0.2, 0.2]) == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(asphericity_susceptibility([0.0, 0.0]))


def test_ring_shape_class_matches_functions(disordered_packing):
    # tolerance: 1e-14 absolute (same arithmetic)
    frame = disordered_packing
    args = (frame.positions, frame.ring_index, frame.box_length)
    shape = RingShape().compute(*args)
    a = asphericity(*args)
    np.testing.assert_allclose(shape.asphericity, a, atol=1e-14)
    np.testing.assert_allclose(shape.radius_of_gyration, radius_of_gyration(*args), atol=1e-14)
    np.testing.assert_allclose(shape.area, ring_areas(*args), atol=1e-14)
    assert shape.mean_asphericity == pytest.approx(a.mean(), abs=1e-14)
    assert shape.chi_a == pytest.approx(np.mean(a**2) / a.mean() ** 2 - 1.0, rel=1e-12)
    assert shape.packing_fraction == pytest.approx(packing_fraction(*args), rel=1e-14)


def test_properties_before_compute_raise():
    shape = RingShape()
    for name in ("asphericity", "centers", "area", "chi_a", "principal_direction"):
        with pytest.raises(NotComputedError, match="compute"):
            getattr(shape, name)


def test_rods_are_centred_along_the_principal_axis():
    # tolerance: 1e-12
    positions, ring = one_ring(ellipse(6.0, 2.0, 200, center=(25.0, 25.0), angle=0.5))
    shape = RingShape().compute(positions, ring, BOX)
    rods = shape.rods(scale=2.0, weights=[0.5])
    np.testing.assert_allclose(rods.mean(axis=1), shape.centers, atol=1e-12)
    segment = rods[0, 1] - rods[0, 0]
    assert np.linalg.norm(segment) == pytest.approx(2.0 * 0.5 * 6.0 / np.sqrt(2.0), rel=1e-12)
    assert abs(segment @ shape.principal_direction[0]) == pytest.approx(
        np.linalg.norm(segment), rel=1e-12
    )


def test_rod_plot_draws_one_segment_per_ring(triangular_lattice):
    from matplotlib.figure import Figure

    lattice = triangular_lattice
    shape = RingShape().compute(lattice.positions, lattice.ring_index, lattice.box_length)
    ax = Figure().add_subplot()
    rods = shape.plot(ax, values=np.arange(len(lattice.centers)))
    assert len(rods.get_segments()) == len(lattice.centers)
    assert ax.get_xlim() == (0.0, lattice.box_length)


@pytest.mark.parametrize(
    "ring_index, message",
    [
        ([0, 0, 2, 2], "in order"),
        ([1, 1, 1, 1], "in order"),
        ([0, 1, 0, 1], "in order"),
        ([0, 0, 0], "shape"),
    ],
)
def test_bad_ring_index_is_rejected(ring_index, message):
    positions = np.random.default_rng(0).uniform(0, BOX, (4, 2))
    with pytest.raises(ValueError, match=message):
        asphericity(positions, np.array(ring_index), BOX)


def test_out_of_plane_positions_are_rejected():
    positions = np.ones((3, 3))
    with pytest.raises(ValueError, match="z = 0"):
        asphericity(positions, np.zeros(3, dtype=int), BOX)
