"""Certified minima: a constructed saddle is rejected and escaped; lambda_min is the spectrum's."""

import numpy as np
import pytest

from openmm_rings import Assembly
from openmm_rings.hessian import hessian, zero_modes
from openmm_rings.minimize import minimize
from openmm_rings.minimize.certify import Certifier
from openmm_rings.minimize.factor import SymmetricFactor


@pytest.fixture(scope="module")
def squeezed_pair():
    """Two 16-gons side by side in a box too short for them (L = 11, P ~ 300), mirror
    symmetric about y = L/2: the minimizers keep the symmetry and stop at a stationary
    point where the squeezed rings would rather buckle, a saddle."""
    n, length = 16, 11.0
    probe = Assembly.generate("M0", n_rings=1, mean_monomers=n, packing_fraction=0.1, seed=1)
    radius = probe.constants.equilibrium_bond_length() / (2 * np.sin(np.pi / n))
    angle = 2 * np.pi * np.arange(n) / n
    ring = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    positions = np.zeros((2 * n, 3))
    positions[:n, :2] = ring + [length / 4, length / 2]
    positions[n:, :2] = ring + [3 * length / 4, length / 2]
    return Assembly.from_arrays([n, n], [100.0, 100.0], length, positions), positions, length


def _dense_spectrum_off_zero_modes(assembly, positions, length):
    """Eigenvalues of the dense Hessian restricted to the complement of the zero modes."""
    matrix = hessian(assembly.topology, assembly.constants, positions, length).toarray()
    modes = zero_modes(assembly.topology, assembly.constants, positions, length).toarray()
    basis = np.linalg.svd(np.eye(len(matrix)) - modes @ modes.T)[0][:, : len(matrix)
                                                                    - modes.shape[1]]
    return np.linalg.eigvalsh(basis.T @ matrix @ basis)


def test_saddle_is_rejected(squeezed_pair):
    """With no escapes allowed the stationary point has |F| < ftol but is reported
    converged=False, and the dense spectrum agrees that it has negative curvature."""
    assembly, positions, length = squeezed_pair
    result = minimize(assembly, positions, length, platform="Reference", escapes=0)
    assert result.fnorm < 1e-7
    assert not result.converged and result.minimum is False
    assert result.stop_reason.startswith("saddle")
    spectrum = _dense_spectrum_off_zero_modes(assembly, result.positions, length)
    certificate = Certifier(assembly).certify(result.positions, length)
    assert certificate.negative == np.sum(spectrum < -certificate.tolerance) > 0


def test_saddle_is_escaped_to_a_lower_minimum(squeezed_pair):
    """By default the saddle is left along its lowest eigenvector: the result is a certified
    minimum below the saddle's energy, and the dense spectrum has no negative eigenvalue."""
    assembly, positions, length = squeezed_pair
    saddle = minimize(assembly, positions, length, platform="Reference", escapes=0)
    result = minimize(assembly, positions, length, platform="Reference")
    assert result.converged and result.minimum and result.escapes >= 1
    assert assembly.evaluate(result.positions, length).fnorm < 1e-7
    assert result.energy < saddle.energy - 1.0
    spectrum = _dense_spectrum_off_zero_modes(assembly, result.positions, length)
    assert spectrum[0] > 0
    assert result.lambda_min == pytest.approx(spectrum[0], rel=1e-6)


def test_lambda_min_of_a_jammed_minimum(jammed_minimum):
    """lambda_min (shift-invert Lanczos on the factorization) equals the dense spectrum's
    lowest eigenvalue off the zero modes (relative 1e-6)."""
    assembly, positions, length = jammed_minimum
    certificate = Certifier(assembly).certify(positions, length)
    spectrum = _dense_spectrum_off_zero_modes(assembly, positions, length)
    assert certificate.minimum and certificate.negative == 0
    assert certificate.lambda_min == pytest.approx(spectrum[0], rel=1e-6)


def test_inertia_counts_eigenvalues_below_the_shift(jammed_minimum):
    """Negative pivots of H - s I equal the number of dense eigenvalues below s."""
    assembly, positions, length = jammed_minimum
    matrix = hessian(assembly.topology, assembly.constants, positions, length)
    spectrum = np.linalg.eigvalsh(matrix.toarray())
    for s in (0.5 * (spectrum[5] + spectrum[6]), 0.5 * (spectrum[40] + spectrum[41])):
        assert SymmetricFactor(matrix, -s).negative == np.sum(spectrum < s)


@pytest.mark.parametrize("backend", ["qdldl", "superlu"])
def test_both_backends_solve_and_count(jammed_minimum, backend):
    """Each factorization backend solves (H + s I) x = b to 1e-10 relative and counts the
    dense eigenvalues below -s, for s = -(midpoint of eigenvalues 10 and 11)."""
    assembly, positions, length = jammed_minimum
    matrix = hessian(assembly.topology, assembly.constants, positions, length)
    spectrum = np.linalg.eigvalsh(matrix.toarray())
    s = -0.5 * (spectrum[10] + spectrum[11])
    factor = SymmetricFactor(matrix, s, backend=backend)
    assert factor.backend == backend and factor.negative == 11
    b = np.random.default_rng(1).standard_normal(matrix.shape[0])
    x = factor.solve(b)
    residual = matrix @ x + s * x - b
    assert np.linalg.norm(residual) <= 1e-10 * np.linalg.norm(b) * abs(matrix).max()
