"""Edge cases of the frame comparisons that mutation testing found unguarded.

Each test pins a behaviour a plausible slip would change (cosmic-ray on
``analysis/strobe.py``, see tests/README.md): mismatched ring counts in either order,
neighbour pairs beyond the rings given, a single shared bond, and direction vectors
that are not unit length.
"""

import numpy as np
import pytest

from openmm_rings.analysis import (
    asphericity_change,
    bond_length_fluctuation,
    mean_squared_displacement,
    orientation_change,
)

TWO = np.array([[0.0, 0.0], [1.0, 0.0]])
THREE = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])


@pytest.mark.parametrize(("a", "b"), [(TWO, THREE), (THREE, TWO)], ids=["2-3", "3-2"])
def test_ring_counts_must_match_in_either_order(a, b):
    with pytest.raises(ValueError, match="ring count"):
        mean_squared_displacement(a, b, 10.0)
    with pytest.raises(ValueError, match="ring count"):
        orientation_change(a + [1.0, 1.0], b + [1.0, 1.0])
    with pytest.raises(ValueError, match="ring count"):
        asphericity_change(a[:, 0], b[:, 0])
    with pytest.raises(ValueError, match="ring count"):
        bond_length_fluctuation(a, b, [[0, 1]], [[0, 1]], 10.0, 10.0)


@pytest.mark.parametrize("ring", [3, 4])
def test_bonds_naming_a_ring_not_given_are_refused(ring):
    with pytest.raises(ValueError, match="beyond"):
        bond_length_fluctuation(THREE, THREE, [[0, ring]], [[0, 1]], 10.0, 10.0)
    with pytest.raises(ValueError, match="beyond"):
        bond_length_fluctuation(THREE, THREE, [[0, 1]], [[ring, 1]], 10.0, 10.0)


def test_one_shared_bond_gives_its_relative_change():
    # Bond 0-1 stretched from 1 to 1.5 (dL / L = 0.5); bond 0-2 only in A.
    moved = THREE + [[0.0, 0.0], [0.5, 0.0], [0.0, 0.0]]
    value = bond_length_fluctuation(THREE, moved, [[0, 1], [0, 2]], [[1, 0]], 10.0, 10.0)
    assert value == pytest.approx(0.25, rel=1e-12)


def test_no_shared_bond_gives_nan():
    assert np.isnan(bond_length_fluctuation(THREE, THREE, [[0, 1]], [[0, 2]], 10.0, 10.0))


def test_orientation_change_normalises_its_inputs():
    # Axes of length 2 and 3 at 45 degrees: |cos| = 1 / sqrt 2 whatever their lengths.
    cos = orientation_change([[2.0, 0.0], [0.0, 0.5]], [[3.0, 3.0], [0.0, -4.0]])
    np.testing.assert_allclose(cos, [np.sqrt(0.5), 1.0], rtol=1e-12)
