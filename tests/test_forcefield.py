"""The shipped parameter files and the constants derived from them."""

import numpy as np
import pytest

from openmm_rings import ModelConstants, RingPopulation, forcefield


def test_shipped_sets_are_the_papers():
    assert forcefield.available_parameter_sets() == ["K30", "M0", "P30"]
    m0, k30, p30 = (RingPopulation.named(n) for n in ("M0", "K30", "P30"))
    for population in (m0, k30, p30):
        assert (population.n_rings, population.mean_monomers) == (1000, 100)
        assert population.mean_stiffness == 100.0
    assert (m0.size_polydispersity, m0.stiffness_polydispersity) == (0.0, 0.0)
    assert (k30.size_polydispersity, k30.stiffness_polydispersity) == (0.0, 0.3)
    assert (p30.size_polydispersity, p30.stiffness_polydispersity) == (0.3, 0.0)


def test_model_constants():
    c = ModelConstants.default()
    assert (c.epsilon, c.sigma, c.fene_k, c.fene_r_max, c.mass) == (1.0, 1.0, 15.0, 1.5, 1.0)
    assert c.wca_cutoff == pytest.approx(1.122462048309373, rel=1e-15)


def test_equilibrium_bond_length_balances_fene_and_wca():
    c = ModelConstants.default()
    b = c.equilibrium_bond_length()
    assert 0.95 < b < 0.97
    assert abs(float(c.bond_force(b))) < 1e-9
    h = 1e-5
    curvature = (c.bond_energy(b + h) - 2 * c.bond_energy(b) + c.bond_energy(b - h)) / h**2
    assert curvature > 0
    r = np.linspace(0.9, 1.4, 11)
    numeric = -(c.bond_energy(r + h) - c.bond_energy(r - h)) / (2 * h)
    np.testing.assert_allclose(c.bond_force(r), numeric, rtol=1e-6, atol=1e-6)
