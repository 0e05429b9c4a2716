"""Per-step curves: branches, B, rho_J, rho_b, hysteresis and loop area on synthetic data."""

import numpy as np
import pytest

from openmm_rings.analysis import (
    PEAK_MARGIN,
    branch_difference,
    buckling_density,
    bulk_modulus,
    hysteresis,
    interior_peak,
    jamming_density,
    loop_area,
    unjamming_density,
    z_at_jamming,
)

ALPHA = 0.9995  # compression factor of L per step (SPEC section 3)
N_MONOMERS = 100_000


def compression_densities(box_length, n_steps):
    """Densities of a quasistatic compression L -> ALPHA L, as the runner produces them."""
    lengths = [box_length]
    for _ in range(n_steps - 1):
        lengths.append(lengths[-1] * ALPHA)
    return N_MONOMERS / np.asarray(lengths) ** 2


def decompression_densities(box_length, n_steps):
    """Densities of a decompression L -> L / ALPHA (alpha_2 = 1 / alpha_1 exactly)."""
    alpha_2 = 1.0 / ALPHA
    lengths = [box_length]
    for _ in range(n_steps - 1):
        lengths.append(lengths[-1] * alpha_2)
    return N_MONOMERS / np.asarray(lengths) ** 2


@pytest.fixture
def compression():
    """300 compression steps from L = 1000 (rho 0.1 -> 0.135)."""
    return compression_densities(1000.0, 300)


def test_bulk_modulus_of_piecewise_linear_pressure(compression):
    # P = 0 below rho_1, slope k1 up to rho_2, slope k2 above: B = rho k on samples
    # whose difference stencil lies in one piece. tolerance: 1e-9 relative
    rho = compression
    rho_1, rho_2 = rho[80] + 1e-7, rho[200] + 1e-7
    k1, k2 = 5.0, 1.5
    pressure = np.where(
        rho < rho_1,
        0.0,
        np.where(rho < rho_2, k1 * (rho - rho_1), k1 * (rho_2 - rho_1) + k2 * (rho - rho_2)),
    )
    modulus = bulk_modulus(rho, pressure)
    np.testing.assert_allclose(modulus[:80], 0.0, atol=1e-12)
    np.testing.assert_allclose(modulus[83:199], k1 * rho[83:199], rtol=1e-9)
    np.testing.assert_allclose(modulus[203:], k2 * rho[203:], rtol=1e-9)


def test_bulk_modulus_is_exact_for_quadratic_pressure(compression):
    # P = c rho^2: B = 2 c rho^2 at every sample, ends included. tolerance: 1e-9 relative
    rho = compression
    np.testing.assert_allclose(bulk_modulus(rho, 3.0 * rho**2), 6.0 * rho**2, rtol=1e-9)
    reversed_rho = rho[::-1]
    np.testing.assert_allclose(
        bulk_modulus(reversed_rho, 3.0 * reversed_rho**2), 6.0 * reversed_rho**2, rtol=1e-9
    )


def test_bulk_modulus_needs_one_monotonic_branch():
    with pytest.raises(ValueError, match="branch"):
        bulk_modulus([1.0, 2.0, 1.5], [0.0, 1.0, 2.0])


def test_jamming_and_unjamming_densities(compression):
    rho = compression
    rho_star = 0.5 * (rho[120] + rho[121])
    pressure = np.where(rho > rho_star, 2.0 * (rho - rho_star), 0.0)
    contact_number = np.linspace(2.0, 5.0, rho.size)
    assert pressure[121] > 1e-6
    assert jamming_density(rho, pressure) == rho[121]
    assert z_at_jamming(rho, pressure, contact_number) == contact_number[121]
    # Decompressing along the same curve: the first state with P <= P_J is rho[120].
    assert unjamming_density(rho[::-1], pressure[::-1]) == rho[120]


def test_no_jamming_gives_nan(compression):
    rho = compression
    quiet = np.full(rho.size, 1e-9)
    assert np.isnan(jamming_density(rho, quiet))
    assert np.isnan(z_at_jamming(rho, quiet, np.zeros(rho.size)))
    assert np.isnan(unjamming_density(rho[::-1], np.ones(rho.size)))
    with pytest.raises(ValueError, match="compression"):
        jamming_density(rho[::-1], quiet)


def test_buckling_density_is_the_jammed_chi_a_peak(compression):
    rho = compression
    rho_b = rho[210]
    chi_a = np.exp(-0.5 * ((rho - rho_b) / 0.004) ** 2)
    chi_a[:60] = np.nan  # <a> = 0 while unjammed
    chi_a[70] = 5.0  # a noisy spike below jamming
    rho_j = rho[100]
    assert buckling_density(rho, chi_a, rho_j=rho_j) == rho_b
    assert buckling_density(rho, chi_a) == rho[70]
    assert np.isnan(buckling_density(rho, chi_a, rho_j=float("nan")))


def test_a_peak_counts_only_where_the_branch_goes_on_past_it(compression):
    # A chi_a or B maximum at the branch's last density is where the run stopped.
    rho = compression
    end = rho[-1]
    assert np.isnan(interior_peak(end, end))
    assert np.isnan(interior_peak(end * np.exp(-0.9 * PEAK_MARGIN), end))
    inside = end * np.exp(-1.1 * PEAK_MARGIN)
    assert interior_peak(inside, end) == inside
    assert np.isnan(interior_peak(float("nan"), end))
    assert np.isnan(interior_peak(inside, end, margin=0.2))
    # the peak of a B that still rises at the end of the branch is dropped
    modulus = bulk_modulus(rho, (rho - rho[0]) ** 3)
    assert np.isnan(interior_peak(rho[np.argmax(modulus)], end))


def test_hysteresis_on_revisited_densities():
    # Compress 200 steps, then decompress 150 steps from the end point: decompression
    # revisits compression densities up to rounding. tolerance: 1e-12 absolute on dP
    rho_c = compression_densities(1000.0, 200)
    rho_d = decompression_densities(np.sqrt(N_MONOMERS / rho_c[-1]), 150)
    assert not np.array_equal(np.sort(rho_d), rho_c[-150:])  # not bitwise equal
    pressure_c = 4.0 * (rho_c - 0.1)
    pressure_d = 3.0 * (rho_d - 0.1) - 0.01
    density, delta = hysteresis(rho_c, pressure_c, rho_d, pressure_d)
    np.testing.assert_array_equal(density, rho_c[-150:])
    np.testing.assert_allclose(delta, -(density - 0.1) - 0.01, rtol=0, atol=1e-12)


def test_hysteresis_interpolates_when_no_density_matches(compression):
    # Decompression sampled half-way between compression densities, P_d linear in rho:
    # interpolation is exact. tolerance: 1e-12 absolute
    rho_c = compression
    rho_d = (0.5 * (rho_c[1:] + rho_c[:-1]))[40:250][::-1]
    density, delta = hysteresis(rho_c, 2.0 * rho_c, rho_d, 1.5 * rho_d)
    inside = (rho_c >= rho_d.min()) & (rho_c <= rho_d.max())
    np.testing.assert_array_equal(density, rho_c[inside])
    np.testing.assert_allclose(delta, -0.5 * density, rtol=0, atol=1e-12)


def test_branch_difference_matches_the_shared_densities(compression):
    # A later compression over part of the grid, and a decompression over another part:
    # both compared on exactly the densities they share. tolerance: 1e-12 absolute
    rho_a = compression[:200]
    rho_b = compression[50:260]
    density, delta = branch_difference(rho_a, 4.0 * rho_a, rho_b, 4.5 * rho_b)
    np.testing.assert_array_equal(density, compression[50:200])
    np.testing.assert_allclose(delta, 0.5 * density, rtol=0, atol=1e-12)
    rho_d = decompression_densities(np.sqrt(N_MONOMERS / compression[120]), 100)
    density, delta = branch_difference(rho_a, 4.0 * rho_a, rho_d, 3.0 * rho_d)
    np.testing.assert_array_equal(density, rho_a[21:121])
    np.testing.assert_allclose(delta, -density, rtol=0, atol=1e-12)


def test_branch_difference_of_disjoint_branches_is_empty(compression):
    density, delta = branch_difference(compression[:50], compression[:50],
                                       compression[60:], compression[60:])
    assert density.shape == (0,) and delta.shape == (0,)


def test_loop_area_of_an_ellipse():
    # n samples around a clockwise ellipse in the (rho, P) plane. The trapezoid rule
    # on the closed loop is the shoelace area of the inscribed polygon, exactly
    # (n / 2) a b sin(2 pi / n) (-> pi a b as n grows). tolerance: 1e-12 relative
    n = 400
    t = 2.0 * np.pi * np.arange(n) / n
    semi_rho, semi_p = 0.01, 0.2
    rho = 0.12 + semi_rho * np.cos(t)
    pressure = 0.5 - semi_p * np.sin(t)
    inscribed = 0.5 * n * semi_rho * semi_p * np.sin(2.0 * np.pi / n)
    assert loop_area(rho, pressure) == pytest.approx(inscribed, rel=1e-12)
    assert loop_area(rho[::-1], pressure[::-1]) == pytest.approx(-inscribed, rel=1e-12)


def test_loop_area_of_a_compression_decompression_cycle():
    # P_c = 2 rho up from 1 to 2, P_d = rho back down: integral of (P_c - P_d) = 1.5,
    # exact for the trapezoid rule (linear pieces; the closing step has drho = 0).
    # tolerance: 1e-12 relative
    up = np.linspace(1.0, 2.0, 11)
    down = up[::-1]
    rho = np.concatenate((up, down))
    pressure = np.concatenate((2.0 * up, down))
    assert loop_area(rho, pressure) == pytest.approx(1.5, rel=1e-12)
