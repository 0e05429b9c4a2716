"""Box rescaling: affine and centre-of-mass remaps."""

import numpy as np
import pytest

from openmm_rings import Assembly
from openmm_rings.analysis import ring_centers
from openmm_rings.geometry import minimum_image
from openmm_rings.protocol.step import rescale


@pytest.fixture
def assembly():
    return Assembly.generate("P30", n_rings=9, mean_monomers=20, seed=3)


def test_affine_remap_scales_every_coordinate(assembly):
    length = assembly.box_length
    new = rescale(assembly.positions, assembly.ring_index, length, 0.99 * length, "affine")
    np.testing.assert_allclose(new[:, :2], 0.99 * assembly.positions[:, :2], rtol=1e-15)
    assert np.all(new[:, 2] == 0.0)


def test_center_remap_moves_centres_affinely_and_keeps_shapes(assembly):
    length, alpha = assembly.box_length, 0.95
    ring = assembly.ring_index
    new = rescale(assembly.positions, ring, length, alpha * length, "centers")
    before = ring_centers(assembly.positions, ring, length)
    after = ring_centers(new, ring, alpha * length)
    shift = minimum_image(after - alpha * before, alpha * length)
    np.testing.assert_allclose(shift, 0.0, atol=1e-10)
    bonds = assembly.topology.bonds
    d_old = minimum_image(assembly.positions[bonds[:, 0]] - assembly.positions[bonds[:, 1]], length)
    d_new = minimum_image(new[bonds[:, 0]] - new[bonds[:, 1]], alpha * length)
    np.testing.assert_allclose(d_new, d_old, atol=1e-10)


def test_center_remap_of_unjammed_assembly_stays_force_free(assembly):
    """Rings not in contact stay at their minimum; an affine remap strains every bond."""
    length, alpha = assembly.box_length, 0.999
    new = rescale(assembly.positions, assembly.ring_index, length, alpha * length, "centers")
    assert assembly.evaluate(new, alpha * length).fnorm < 1e-9
    affine = rescale(assembly.positions, assembly.ring_index, length, alpha * length, "affine")
    assert assembly.evaluate(affine, alpha * length).fnorm > 1.0


def test_unknown_remap_is_rejected(assembly):
    with pytest.raises(ValueError, match="remap"):
        rescale(assembly.positions, assembly.ring_index, 10.0, 9.0, "shear")
