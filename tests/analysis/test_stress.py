"""Monomer pressure: its mean is the global virial pressure P = W / (2 A)."""

from pathlib import Path

import numpy as np
import pytest

from openmm_rings.analysis import monomer_pressure, monomer_pressure_difference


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
