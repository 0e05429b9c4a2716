"""Generating assemblies: placement without overlaps, density, determinism, bad input."""

import numpy as np
import pytest

from openmm_rings import Assembly, ParameterError
from openmm_rings.analysis import asphericity, ring_centers
from openmm_rings.assembly import DEFAULT_PACKING_FRACTION
from openmm_rings.geometry import circumradius, minimum_image
from openmm_rings.reference import pair_terms


def _inter_ring_pairs(assembly):
    xy = assembly.positions[:, :2]
    pairs, _ = pair_terms(xy, assembly.box_length, assembly.constants)
    ring = assembly.ring_index
    return int(np.sum(ring[pairs[:, 0]] != ring[pairs[:, 1]]))


@pytest.mark.parametrize("name", ["M0", "K30", "P30"])
def test_generated_state_is_overlap_free_and_relaxed(name):
    assembly = Assembly.generate(name, n_rings=36, mean_monomers=24, seed=3)
    assert _inter_ring_pairs(assembly) == 0
    result = assembly.evaluate()
    assert abs(result.pressure) < 1e-12
    assert result.fnorm < 1e-9
    assert np.all(assembly.positions[:, 2] == 0.0)
    assert np.all(
        (assembly.positions[:, :2] >= 0) & (assembly.positions[:, :2] < assembly.box_length)
    )
    assert np.max(asphericity(assembly.positions, assembly.ring_index, assembly.box_length)) < 1e-20


def test_default_packing_fraction_sets_the_box():
    assembly = Assembly.generate("P30", n_rings=40, mean_monomers=32, seed=2)
    radius = circumradius(assembly.ring_sizes, assembly.constants.equilibrium_bond_length())
    phi = np.pi * np.sum((radius + 0.5) ** 2) / assembly.box_length**2
    assert phi == pytest.approx(DEFAULT_PACKING_FRACTION, rel=1e-12)


def test_paper_scale_starting_density():
    """SPEC section 2: rho_0 ~ 0.085 for n_m = 100 and ~ 0.23 for n_m = 32 at phi_0 = 0.68."""
    assert Assembly.generate("M0", n_rings=100, seed=1).density == pytest.approx(0.085, abs=0.005)
    assert Assembly.generate("M0", n_rings=100, mean_monomers=32, seed=1).density == pytest.approx(
        0.23, abs=0.01
    )


def test_requested_density_is_exact():
    assembly = Assembly.generate("K30", n_rings=16, mean_monomers=20, density=0.15, seed=9)
    assert assembly.density == pytest.approx(0.15, rel=1e-14)
    assert _inter_ring_pairs(assembly) == 0


def test_same_seed_same_assembly():
    a = Assembly.generate("P30", n_rings=20, mean_monomers=20, seed=4)
    b = Assembly.generate("P30", n_rings=20, mean_monomers=20, seed=4)
    c = Assembly.generate("P30", n_rings=20, mean_monomers=20, seed=5)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.ring_sizes, b.ring_sizes)
    assert a.box_length == b.box_length
    assert not np.array_equal(a.ring_sizes, c.ring_sizes)
    assert (a.seed, a.population.label) == (4, "P30")


def test_rings_are_bonded_polygons_in_order():
    assembly = Assembly.from_arrays([8, 12], [50.0, 80.0], 40.0, seed=1)
    np.testing.assert_array_equal(assembly.ring_index, [0] * 8 + [1] * 12)
    bonds = assembly.topology.bonds
    assert bonds[7].tolist() == [7, 0] and bonds[19].tolist() == [19, 8]
    d = minimum_image(
        assembly.positions[bonds[:, 0], :2] - assembly.positions[bonds[:, 1], :2],
        assembly.box_length,
    )
    np.testing.assert_allclose(
        np.linalg.norm(d, axis=1), assembly.constants.equilibrium_bond_length(), rtol=1e-12
    )
    np.testing.assert_array_equal(assembly.topology.angle_K, [50.0] * 8 + [80.0] * 12)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: Assembly.generate("M0", n_rings=8, mean_monomers=16, density=0.9), "density"),
        (lambda: Assembly.generate("M0", n_rings=8, mean_monomers=16, density=-1), "density"),
        (
            lambda: Assembly.generate("M0", n_rings=8, mean_monomers=16, packing_fraction=1.2),
            "packing_fraction",
        ),
        (lambda: Assembly.generate("M0", n_rings=8, mean_monomers=4), "mean_monomers"),
        (lambda: Assembly.from_arrays([3, 8], [1.0, 1.0], 20.0), "ring_sizes"),
        (lambda: Assembly.from_arrays([8, 8], [1.0, -1.0], 20.0), "ring_K"),
        (lambda: Assembly.from_arrays([8], [1.0], 20.0, positions=np.ones((8, 3))), "positions"),
        (lambda: Assembly.from_arrays([8], [1.0], 20.0, positions=np.zeros((7, 3))), "positions"),
    ],
)
def test_bad_input_names_the_field(call, field):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.field == field


def test_random_placement_is_disordered_and_overlap_free():
    lattice = Assembly.generate("M0", n_rings=25, mean_monomers=24, seed=3)
    random = Assembly.generate("M0", n_rings=25, mean_monomers=24, seed=3, placement="random")
    assert _inter_ring_pairs(random) == 0
    assert random.evaluate().fnorm < 1e-9
    centers = ring_centers(random.positions, random.ring_index, random.box_length)
    spacing = random.box_length / 5
    offsets = np.mod(centers - 0.5 * spacing, spacing)
    assert np.std(offsets) > 0.1 * spacing
    assert not np.array_equal(lattice.positions, random.positions)
    with pytest.raises(ParameterError) as info:
        Assembly.generate("M0", n_rings=4, mean_monomers=12, placement="hex")
    assert info.value.field == "placement"
