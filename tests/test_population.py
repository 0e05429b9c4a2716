"""Seeded sampling of ring sizes and stiffnesses (SPEC section 1)."""

import numpy as np
import pytest

from openmm_rings import ParameterError, RingPopulation
from openmm_rings.population import size_half_width


def test_paper_size_law_is_48_to_152():
    assert size_half_width(100, 0.3) == 52
    assert RingPopulation.named("P30").size_range() == (48, 152)


@pytest.mark.parametrize("mean", [16, 32, 100])
def test_size_polydispersity_mean_and_std(mean):
    n = 20000
    population = RingPopulation(n_rings=n, mean_monomers=mean, size_polydispersity=0.3)
    sizes, stiffness = population.sample(np.random.default_rng(0))
    h = size_half_width(mean, 0.3)
    std = np.sqrt(h * (h + 1) / 3)
    assert abs(std / mean - 0.3) < 0.5 / mean + 0.02
    assert sizes.min() >= mean - h and sizes.max() <= mean + h
    assert abs(sizes.mean() - mean) < 5 * std / np.sqrt(n)
    assert abs(sizes.std() - std) < 5 * std / np.sqrt(2 * n)
    assert np.all(stiffness == 100.0)


def test_stiffness_polydispersity_mean_and_std():
    n = 20000
    population = RingPopulation.named("K30", n_rings=n)
    sizes, stiffness = population.sample(np.random.default_rng(1))
    assert np.all(sizes == 100)
    std = 30.0
    assert abs(stiffness.mean() - 100.0) < 5 * std / np.sqrt(n)
    # Std of a sample standard deviation of a uniform law: sqrt((mu4 - s^4) / (4 n s^2)).
    assert abs(stiffness.std() - std) < 5 * std * np.sqrt(0.8 / (4 * n))
    half = 30.0 * np.sqrt(3)
    assert stiffness.min() >= 100 - half and stiffness.max() <= 100 + half


def test_same_seed_same_population_other_seed_differs():
    population = RingPopulation.named("P30", n_rings=50)
    a = population.sample(np.random.default_rng(5))
    b = population.sample(np.random.default_rng(5))
    c = population.sample(np.random.default_rng(6))
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.array_equal(a[0], c[0])


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"n_rings": 0, "mean_monomers": 32}, "n_rings"),
        ({"n_rings": 2.5, "mean_monomers": 32}, "n_rings"),
        ({"n_rings": 4, "mean_monomers": 5}, "mean_monomers"),
        ({"n_rings": 4, "mean_monomers": 32, "mean_stiffness": -1.0}, "mean_stiffness"),
        (
            {"n_rings": 4, "mean_monomers": 32, "stiffness_polydispersity": 0.6},
            "stiffness_polydispersity",
        ),
        ({"n_rings": 4, "mean_monomers": 10, "size_polydispersity": 0.3}, "size_polydispersity"),
    ],
)
def test_bad_recipe_names_the_field(kwargs, field):
    with pytest.raises(ParameterError) as info:
        RingPopulation(**kwargs)
    assert info.value.field == field
    assert str(info.value).startswith(field)


def test_named_set_rejects_unknown_names():
    with pytest.raises(ParameterError, match="available: K30, M0, P30"):
        RingPopulation.named("Q7")
    with pytest.raises(ParameterError, match="n_ring"):
        RingPopulation.named("M0", n_ring=4)
