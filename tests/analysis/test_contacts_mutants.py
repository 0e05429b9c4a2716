"""Contacts at exactly the cutoff, other cutoffs, bad inputs and rattlers of low id.

Written for the mutants of ``analysis/contacts.py`` that ``test_contacts.py`` let through
(tests/README.md, mutation testing). Monomer pairs are placed at distances that are exact
in binary (10 and 11, 0.5 and 39.5 across a box of 40), so that "closer than the cutoff"
is tested at the cutoff itself.
"""

import numpy as np
import pytest

from openmm_rings.analysis import contact_numbers, load_bearing, ring_contacts

BOX = 40.0


def _two_rings(first, second):
    """Two 3-monomer rings; monomer 0 of ring 0 at ``first``, monomer 0 of ring 1 at
    ``second``, every other monomer far from the other ring."""
    positions = np.array(
        [first, (first[0], first[1] + 6.0), (first[0] - 6.0, first[1]),
         second, (second[0], second[1] - 6.0), (second[0] + 6.0, second[1])]
    )  # fmt: skip
    return np.mod(positions, BOX), np.repeat([0, 1], 3)


@pytest.mark.parametrize(
    ("cutoff", "first", "second", "touching"),
    [
        (1.0, (10.0, 20.0), (11.0, 20.0), False),  # exactly at the cutoff: no contact
        (1.0, (20.0, 10.0), (20.0, 11.0), False),
        (1.0, (0.5, 20.0), (39.5, 20.0), False),  # across the boundary, exactly 1
        (1.0, (0.5, 20.0), (39.75, 20.0), True),  # across the boundary, 0.75
        (2.0, (10.0, 20.0), (12.0, 20.0), False),
        (2.0, (10.0, 20.0), (11.999, 20.0), True),
        (0.5, (10.0, 20.0), (10.5, 20.0), False),
        (0.5, (10.0, 20.0), (10.45, 20.0), True),
        (0.5, (10.0, 20.0), (10.0, 20.375), True),
    ],
)
def test_contact_is_strictly_closer_than_any_cutoff(cutoff, first, second, touching):
    positions, ring_index = _two_rings(first, second)
    pairs = ring_contacts(positions, ring_index, BOX, cutoff=cutoff)
    np.testing.assert_array_equal(pairs, [[0, 1]] if touching else np.zeros((0, 2)))


@pytest.mark.parametrize("cutoff", [0.0, -1.0, 20.0, 25.0])
def test_cutoff_outside_zero_to_half_the_box_is_refused(cutoff):
    positions, ring_index = _two_rings((10.0, 20.0), (11.0, 20.0))
    with pytest.raises(ValueError, match=r"\(0, L/2\) = \(0, 20\.0\)"):
        ring_contacts(positions, ring_index, BOX, cutoff=cutoff)


@pytest.mark.parametrize("pairs", [[(0, 3)], [(0, 5)], [(1, 2), (2, 4)]])
def test_pairs_naming_a_ring_beyond_n_rings_are_refused(pairs):
    with pytest.raises(ValueError, match="n_rings = 3"):
        contact_numbers(pairs, 3)


def test_the_last_ring_counts():
    np.testing.assert_array_equal(contact_numbers([(0, 2), (1, 2)], 3), [1, 1, 2])


def test_a_rattler_of_lower_id_than_the_core_is_removed():
    # Ring 0 hangs on ring 1 of the triangle 1-2-3; ring 4 hangs on ring 3.
    kept, z = load_bearing([(0, 1), (1, 2), (1, 3), (2, 3), (3, 4)], 5)
    np.testing.assert_array_equal(np.flatnonzero(kept), [1, 2, 3])
    assert z == 2.0


def test_load_bearing_z_is_not_rounded():
    """The triangle 0-1-2 and ring 3 on 0 and 1: nobody is a rattler, Z = 2 * 5 / 4."""
    kept, z = load_bearing([(0, 1), (1, 2), (0, 2), (0, 3), (1, 3)], 4)
    assert kept.all() and z == 2.5


def test_load_bearing_keeps_rings_with_two_contacts_by_default():
    """A loop of four rings: two contacts each, so all stay unless three are asked for."""
    loop = [(0, 1), (1, 2), (2, 3), (0, 3)]
    kept, z = load_bearing(loop, 4)
    assert kept.all() and z == 2.0
    kept, z = load_bearing(loop, 4, min_contacts=3)
    assert not kept.any() and np.isnan(z)
