"""Monomer pressure: its mean is the global virial pressure P = W / (2 A); region
pressures average to it too."""

from pathlib import Path

import numpy as np
import pytest

from openmm_rings.analysis import (
    grid_regions,
    monomer_pressure,
    monomer_pressure_difference,
    region_pressure,
)


@pytest.fixture
def virial():
    """Per-monomer virial shares of mixed sign, as a jammed packing has."""
    return np.random.default_rng(2).normal(0.3, 1.0, 5000)


def test_mean_monomer_pressure_is_the_global_pressure(virial):
    # sum_m W_m = W, so mean_m P_m = (W / N) * N / (2 A) = W / (2 A).
    # tolerance: 1e-12 relative
    box_length = 223.6
    pressure = monomer_pressure(virial, box_length)
    global_pressure = virial.sum() / (2.0 * box_length**2)
    assert pressure.mean() == pytest.approx(global_pressure, rel=1e-12)
    # each monomer is given the area per monomer A / N
    np.testing.assert_allclose(pressure * (2.0 * box_length**2 / virial.size), virial, rtol=1e-12)


def test_monomer_pressure_scales_with_the_inverse_area(virial):
    # tolerance: 1e-12 relative
    np.testing.assert_allclose(
        monomer_pressure(virial, 20.0), monomer_pressure(virial, 10.0) / 4.0, rtol=1e-12
    )


def test_pressure_difference_is_b_minus_a(virial):
    first = monomer_pressure(virial, 100.0)
    second = monomer_pressure(virial[::-1], 100.0)
    np.testing.assert_array_equal(monomer_pressure_difference(first, second), second - first)
    with pytest.raises(ValueError, match="shape"):
        monomer_pressure_difference(first, second[:-1])


def test_bad_inputs_are_rejected(virial):
    with pytest.raises(ValueError, match="box_length"):
        monomer_pressure(virial, -1.0)
    with pytest.raises(ValueError, match="shape"):
        monomer_pressure(virial.reshape(50, 100), 10.0)


@pytest.mark.parametrize("case", ["m0_small", "k30_small", "p30_small"])
def test_lammps_per_atom_virial_gives_the_lammps_pressure(case):
    # LAMMPS reference configurations (tests/data/lammps): the per-atom virial from
    # compute stress/atom and the global virial pressure, computed independently.
    # tolerance: 1e-12 relative
    data = np.load(Path(__file__).parents[1] / "data" / "lammps" / f"{case}.npz")
    pressure = monomer_pressure(data["monomer_virial"], float(data["box_length"]))
    assert pressure.mean() == pytest.approx(float(data["pressure"]), rel=1e-12)


def test_region_pressures_weighted_by_monomers_average_to_the_global_pressure(virial):
    # tolerance: 1e-12 relative
    box_length = 223.6
    pressure = monomer_pressure(virial, box_length)
    labels = np.random.default_rng(3).integers(0, 7, virial.size)
    regions, counts = region_pressure(pressure, labels, 9)
    assert counts.sum() == virial.size and np.all(counts[7:] == 0)
    assert np.all(np.isnan(regions[7:]))
    assert np.sum(regions[:7] * counts[:7]) / virial.size == pytest.approx(pressure.mean(),
                                                                           rel=1e-12)
    # a region's pressure is its virial over twice its share of the area, A N_r / N
    area = box_length**2 * counts[2] / virial.size
    assert regions[2] == pytest.approx(virial[labels == 2].sum() / (2.0 * area), rel=1e-12)
    whole, _ = region_pressure(pressure, np.zeros(virial.size, dtype=int), 1)
    assert whole[0] == pytest.approx(pressure.mean(), rel=1e-12)


def test_grid_regions_label_cells_in_fractional_coordinates():
    box_length = 10.0
    centers = np.array([[0.5, 0.5], [9.9, 0.1], [0.1, 9.9], [5.0, 5.0], [-0.5, 10.5], [4.99, 0.0]])
    np.testing.assert_array_equal(grid_regions(centers, box_length, 2), [0, 1, 2, 3, 1, 0])
    np.testing.assert_array_equal(grid_regions(centers, box_length, 1), np.zeros(6))
    # the same fractional positions in a compressed box keep their cells
    np.testing.assert_array_equal(grid_regions(centers * 0.9, box_length * 0.9, 3),
                                  grid_regions(centers, box_length, 3))
    with pytest.raises(ValueError, match="cells"):
        grid_regions(centers, box_length, 0)
