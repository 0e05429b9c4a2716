"""analysis/curves.py on short branches whose answers are worked out by hand.

Written for the mutants of ``curves.py`` that ``test_branches.py`` let through
(tests/README.md, mutation testing): two- and three-sample branches, the thresholds
exactly at P_J and rho_J, densities matched to rtol from below as well as from above and
at densities far from 1, and the messages and constants of the branch directions.
"""

import numpy as np
import pytest

from openmm_rings.analysis import (
    branch_difference,
    buckling_density,
    bulk_modulus,
    curves,
    hysteresis,
    jamming_density,
    unjamming_density,
    z_at_jamming,
)


def test_two_sample_branch_has_the_secant_modulus():
    """B = rho dP/drho with the one difference there is: 3 rho."""
    np.testing.assert_allclose(bulk_modulus([1.0, 2.0], [0.0, 3.0]), [3.0, 6.0], rtol=1e-15)
    np.testing.assert_allclose(bulk_modulus([2.0, 1.0], [3.0, 0.0]), [6.0, 3.0], rtol=1e-15)


def test_three_sample_branch_is_second_order_at_the_ends():
    """P = rho^2 on rho = 1, 2, 4: second-order one-sided ends are exact, B = 2 rho^2
    (first-order ends would give rho (P_1 - P_0) / (rho_1 - rho_0) = 3 at rho = 1)."""
    rho = np.array([1.0, 2.0, 4.0])
    np.testing.assert_allclose(bulk_modulus(rho, rho**2), [2.0, 8.0, 32.0], rtol=1e-12)


@pytest.mark.parametrize(
    "rho", [[1.0], [], [1.0, 1.0], [1.0, 2.0, 2.0], [3.0, 2.0, 2.0], [1.0, 1.5, 1.2]]
)
def test_fewer_than_two_distinct_densities_are_no_branch(rho):
    with pytest.raises(ValueError, match="branch"):
        bulk_modulus(rho, np.zeros(len(rho)))


def test_wrong_direction_names_the_expected_one():
    up, down = [1.0, 2.0, 3.0], [3.0, 2.0, 1.0]
    with pytest.raises(ValueError, match="must be a decompression branch"):
        unjamming_density(up, [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="must be a compression branch"):
        jamming_density(down, [0.0, 0.0, 1.0])


def test_directions_are_those_of_the_observables():
    """direction = +1 / -1 in observables.csv (SPEC section 3); the branch constants
    are compared with that column by the results package."""
    assert curves.COMPRESSION == 1 and curves.DECOMPRESSION == -1


def test_pressure_exactly_at_p_j_is_unjammed():
    """Jammed means P > P_J: a sample at P_J itself is the unjamming density, and is not
    the jamming density."""
    p_j = 1e-6
    down = np.array([5.0, 4.0, 3.0, 2.0])
    assert unjamming_density(down, [3e-6, 2e-6, p_j, 0.0]) == 3.0
    assert unjamming_density(down, [3e-6, 2e-6, p_j, 0.0], p_j=2e-6) == 4.0
    up = down[::-1]
    assert jamming_density(up, [0.0, p_j, 2e-6, 3e-6]) == 4.0
    assert z_at_jamming(up, [0.0, p_j, 2e-6, 3e-6], [1.0, 2.0, 3.0, 4.0]) == 3.0


@pytest.mark.parametrize("size", [2, 4])
def test_series_of_another_length_than_rho_are_refused(size):
    rho = [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match=f"pressure has {size} samples, rho has 3"):
        bulk_modulus(rho, np.ones(size))
    with pytest.raises(ValueError, match=f"chi_a has {size} samples"):
        buckling_density(rho, np.ones(size))
    with pytest.raises(ValueError, match=f"contact_number has {size} samples"):
        z_at_jamming(rho, [0.0, 1.0, 1.0], np.ones(size))
    with pytest.raises(ValueError, match=f"pressure_d has {size} samples"):
        hysteresis(rho, np.ones(3), rho[::-1], np.ones(size))


@pytest.mark.parametrize("rho", [2.0, [[1.0, 2.0], [3.0, 4.0]]])
def test_rho_must_be_one_dimensional(rho):
    with pytest.raises(ValueError, match="one-dimensional"):
        bulk_modulus(rho, np.ones(np.size(rho)))


def test_buckling_above_rho_j_excludes_rho_j_itself():
    rho = np.array([1.0, 2.0, 3.0, 4.0])
    chi_a = np.array([0.1, 9.0, 2.0, 1.0])
    assert buckling_density(rho, chi_a, rho_j=2.0) == 3.0
    assert buckling_density(rho, chi_a, rho_j=1.5) == 2.0


def test_densities_match_from_below_and_above():
    """Each density of branch b sits 3e-10 (relative) below or above one of branch a,
    around rho = 10 (3e-9 absolute: within rtol |rho| = 1e-8, not within rtol = 1e-9);
    the other neighbours are a whole step away."""
    rho_a = 10.0 + np.arange(6.0)
    offsets = 3e-10 * np.array([-1, 1, -1, -1, 1, 1])
    rho_b = rho_a * (1 + offsets)
    p_a, p_b = 2.0 * rho_a, np.arange(6.0)
    density, delta = branch_difference(rho_a, p_a, rho_b, p_b)
    np.testing.assert_array_equal(density, rho_a)
    np.testing.assert_allclose(delta, np.arange(6.0) - 2.0 * rho_a, rtol=0, atol=1e-12)
    # A decompression revisiting them (in decreasing order) for the hysteresis.
    density, delta = hysteresis(rho_a, p_a, rho_b[::-1], p_b[::-1])
    np.testing.assert_array_equal(density, rho_a)
    np.testing.assert_allclose(delta, np.arange(6.0) - 2.0 * rho_a, rtol=0, atol=1e-12)


def test_the_nearest_sample_is_matched_even_past_twice_the_density():
    """rho = 1 lies 1e-11 above b's 0.99999999999 and 1 below b's 2; rho = 3 is b's 3."""
    density, delta = branch_difference([1.0, 3.0], [5.0, 7.0], [0.99999999999, 2.0, 3.0],
                                       [1.0, 2.0, 3.0])  # fmt: skip
    np.testing.assert_array_equal(density, [1.0, 3.0])
    np.testing.assert_array_equal(delta, [-4.0, -4.0])


def test_densities_outside_rtol_do_not_match():
    rho_a = np.array([10.0, 11.0, 12.0])
    density, _ = branch_difference(rho_a, rho_a, rho_a * (1 + 2e-9), rho_a)
    assert density.size == 0
    density, _ = branch_difference(rho_a, rho_a, rho_a * (1 + 2e-9), rho_a, rtol=3e-9)
    np.testing.assert_array_equal(density, rho_a)
