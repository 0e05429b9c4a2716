"""Ring contact network and Z on constructed cases and against a brute-force search."""

import numpy as np
import pytest

from openmm_rings.analysis import (
    WCA_CUTOFF,
    contact_numbers,
    load_bearing,
    mean_contact_number,
    ring_contacts,
)

N_MONOMERS = 24  # divisible by 4: vertices at angles 0, pi/2, pi, 3 pi/2


def row_of_rings(build, gaps, box_length=40.0):
    """len(gaps) + 1 rings in a row along x at y = L/2, facing vertices ``gaps`` apart.

    The first ring's leftmost vertex is at x = 0.2; the row closes across the periodic
    boundary with the gap left over.
    """
    radius = build.circumradius(N_MONOMERS)
    x = 0.2 + radius
    centers = [(x, box_length / 2)]
    for gap in gaps:
        x += 2.0 * radius + gap
        centers.append((x, box_length / 2))
    rings = [build.polygon(N_MONOMERS, center) for center in centers]
    return build.assemble(rings, box_length, centers)


def test_known_contacts_including_across_the_boundary(build):
    # Gaps between facing vertices: 0-1: 1.0 (contact), 1-2: 1.2 (none), 2-3: 1.12
    # (contact, just below 2^(1/6) = 1.1225); 3-0 across the boundary: 0.9 + 0.2 (contact).
    radius = build.circumradius(N_MONOMERS)
    box_length = 0.2 + 4 * 2 * radius + 1.0 + 1.2 + 1.12 + 0.9
    frame = row_of_rings(build, [1.0, 1.2, 1.12], box_length)
    pairs = ring_contacts(frame.positions, frame.ring_index, frame.box_length)
    np.testing.assert_array_equal(pairs, [[0, 1], [0, 3], [2, 3]])
    np.testing.assert_array_equal(contact_numbers(pairs, 4), [2, 1, 1, 2])
    assert mean_contact_number(pairs, 4) == pytest.approx(6 / 4, abs=1e-15)


@pytest.mark.parametrize("factor, touching", [(1 - 1e-9, True), (1 + 1e-9, False)])
def test_contact_threshold_is_strict(build, factor, touching):
    frame = row_of_rings(build, [WCA_CUTOFF * factor])
    pairs = ring_contacts(frame.positions, frame.ring_index, frame.box_length)
    assert (pairs.shape[0] == 1) is touching


def test_bonded_monomers_of_one_ring_are_not_contacts(build):
    frame = row_of_rings(build, [])
    assert ring_contacts(frame.positions, frame.ring_index, frame.box_length).shape == (0, 2)
    assert mean_contact_number(np.empty((0, 2), dtype=int), 1) == 0.0


def test_matches_brute_force_minimum_image_search(disordered_packing, build):
    # Shrink the disordered packing's box so that many rings touch, then compare with
    # an all-pairs minimum-image search (exact integer comparison of pair sets).
    frame = disordered_packing
    scale = 0.8
    positions = frame.positions[:, :2] * scale
    box_length = frame.box_length * scale
    pairs = ring_contacts(positions, frame.ring_index, box_length)
    separation = positions[:, None, :] - positions[None, :, :]
    separation -= box_length * np.round(separation / box_length)
    close = np.einsum("ijk,ijk->ij", separation, separation) < WCA_CUTOFF**2
    rings = frame.ring_index
    first, second = np.nonzero(close & (rings[:, None] < rings[None, :]))
    expected = np.unique(np.column_stack((rings[first], rings[second])), axis=0)
    assert len(expected) > 20
    np.testing.assert_array_equal(pairs, expected)


def test_cutoff_must_be_below_half_the_box(build):
    frame = row_of_rings(build, [1.0])
    with pytest.raises(ValueError, match="cutoff"):
        ring_contacts(frame.positions, frame.ring_index, frame.box_length, cutoff=30.0)


# Contact graphs: a triangle 0-1-2 with a pendant ring 3 on ring 0, a chain 4-5-6 hanging
# from ring 2, and ring 7 alone.
GRAPH = [(0, 1), (1, 2), (0, 2), (0, 3), (2, 4), (4, 5), (5, 6)]


def test_rattlers_are_removed_recursively():
    kept, z = load_bearing(GRAPH, 8, min_contacts=2)
    # 3 and 6 have one contact; once 6 goes, 5 has one, then 4: only the triangle stays.
    np.testing.assert_array_equal(np.flatnonzero(kept), [0, 1, 2])
    assert z == 2.0
    assert mean_contact_number(GRAPH, 8) == pytest.approx(14 / 8)


def test_load_bearing_with_three_contacts_and_without_any_core():
    k4 = [(i, j) for i in range(4) for j in range(i + 1, 4)] + [(3, 4), (4, 5)]
    kept, z = load_bearing(k4, 6, min_contacts=3)
    np.testing.assert_array_equal(np.flatnonzero(kept), [0, 1, 2, 3])
    assert z == 3.0
    kept, z = load_bearing([(0, 1), (1, 2), (2, 3)], 4, min_contacts=2)  # a chain
    assert not kept.any() and np.isnan(z)
    kept, z = load_bearing(np.zeros((0, 2), dtype=int), 3)
    assert not kept.any() and np.isnan(z)
