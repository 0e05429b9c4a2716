"""The exact sparse Hessian against finite differences of the float64 forces, and its zero modes."""

import numpy as np
import pytest

from openmm_rings import Assembly
from openmm_rings.hessian import free_rings, hessian, ring_clusters, zero_modes
from openmm_rings.potential import bending, fene, wca


@pytest.fixture(scope="module")
def strained():
    """Six K30 rings squeezed to 0.93 L and nudged by 0.03: every term strained, rings in
    contact, some across the periodic boundary."""
    assembly = Assembly.generate("K30", n_rings=6, mean_monomers=16, packing_fraction=0.7,
                                 seed=3)
    rng = np.random.default_rng(0)
    positions = assembly.positions * [0.93, 0.93, 0.0]
    positions[:, :2] += rng.normal(scale=0.03, size=(assembly.n_monomers, 2))
    positions[:, 0] += 0.5 * assembly.box_length  # half the rings across the edge
    return assembly, positions, 0.93 * assembly.box_length


def _finite_difference_hessian(assembly, positions, box_length, h=1e-6):
    """-dF/dx by central differences of the float64 forces, dense (2N, 2N)."""
    n = assembly.n_monomers
    out = np.zeros((2 * n, 2 * n))
    for k in range(2 * n):
        x = positions.copy()
        x[k // 2, k % 2] += h
        plus = assembly.evaluate(x, box_length).forces[:, :2].ravel()
        x[k // 2, k % 2] -= 2 * h
        minus = assembly.evaluate(x, box_length).forces[:, :2].ravel()
        out[:, k] = -(plus - minus) / (2 * h)
    return out


def test_matches_finite_differences(strained):
    """Every entry within 1e-6 of the largest (central differences, h = 1e-6: error ~h^2
    times third derivatives ~1e6, plus rounding 1e-16 |F| / h)."""
    assembly, positions, length = strained
    exact = hessian(assembly.topology, assembly.constants, positions, length).toarray()
    numeric = _finite_difference_hessian(assembly, positions, length)
    scale = np.abs(exact).max()
    np.testing.assert_allclose(exact, numeric, rtol=0, atol=1e-6 * scale)


def test_symmetric_and_sparse(strained):
    """Symmetric to rounding (1e-13 of the largest entry); one 2 x 2 block per interacting
    pair of monomers, so far fewer non-zeros than (2N)^2."""
    assembly, positions, length = strained
    matrix = hessian(assembly.topology, assembly.constants, positions, length)
    scale = abs(matrix).max()
    assert abs(matrix - matrix.T).max() <= 1e-13 * scale
    assert matrix.shape == (2 * assembly.n_monomers,) * 2
    assert matrix.nnz < 0.2 * matrix.shape[0] ** 2


@pytest.mark.parametrize("term", [wca, fene])
def test_central_blocks_are_second_derivatives(term):
    """phi'(q), phi''(q) of each pair term against differences of its own phi (1e-6)."""
    constants = Assembly.generate("M0", n_rings=1, mean_monomers=8, packing_fraction=0.1,
                                  seed=1).constants
    q = np.linspace(0.85, 1.2, 9)
    h = 1e-6
    _, d1, d2 = term.phi(q, constants)
    plus, minus = term.phi(q + h, constants)[0], term.phi(q - h, constants)[0]
    np.testing.assert_allclose(d1, (plus - minus) / (2 * h), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(d2, (term.phi(q + h, constants)[1]
                                    - term.phi(q - h, constants)[1]) / (2 * h),
                               rtol=1e-6, atol=1e-6)


def test_angle_block_against_energy_differences():
    """The 6 x 6 bending block against second differences of K (1 + cos theta), K = 37
    (relative 1e-5 of the largest entry: h = 1e-4 on unit-length bonds)."""
    rng = np.random.default_rng(4)
    xyz = rng.normal(size=(3, 2)) + [[1.0, 0.0], [0.0, 0.0], [-0.5, 0.8]]

    def energy(p):
        term = bending.AngleTerms(np.array([[0, 1, 2]]), (p[0] - p[1])[None],
                                  (p[2] - p[1])[None], np.array([37.0]))
        return term.energy()[0]

    term = bending.AngleTerms(np.array([[0, 1, 2]]), (xyz[0] - xyz[1])[None],
                              (xyz[2] - xyz[1])[None], np.array([37.0]))
    exact = term.hessian_blocks()[0]
    h, numeric = 1e-4, np.zeros((6, 6))
    for a in range(6):
        for b in range(6):
            total = 0.0
            for sa, sb in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                p = xyz.copy().ravel()
                p[a] += sa * h
                p[b] += sb * h
                total += sa * sb * energy(p.reshape(3, 2))
            numeric[a, b] = total / (4 * h * h)
    np.testing.assert_allclose(exact, numeric, rtol=0, atol=1e-5 * np.abs(exact).max())


def test_zero_modes_of_a_jammed_packing(strained):
    """In contact, only the two global translations are exact zero modes: H t = 0 (to 1e-12
    of the largest entry), and the basis is orthonormal."""
    assembly, positions, length = strained
    assert len(free_rings(assembly.topology, assembly.constants, positions, length)) == 0
    matrix = hessian(assembly.topology, assembly.constants, positions, length)
    modes = zero_modes(assembly.topology, assembly.constants, positions, length).toarray()
    assert modes.shape[1] == 2
    np.testing.assert_allclose(modes.T @ modes, np.eye(2), atol=1e-14)
    assert np.abs(matrix @ modes).max() <= 1e-12 * abs(matrix).max()


def test_free_rings_carry_three_rigid_modes_each():
    """Four rings far apart: 12 zero modes (translations and rotation of each ring), and
    the dense spectrum has exactly 12 eigenvalues within 1e-9 of 0 (the next is ~15)."""
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=16, packing_fraction=0.3,
                                 seed=3)
    args = (assembly.topology, assembly.constants, assembly.positions, assembly.box_length)
    assert list(free_rings(*args)) == [0, 1, 2, 3]
    matrix = hessian(*args)
    modes = zero_modes(*args).toarray()
    assert modes.shape[1] == 12
    np.testing.assert_allclose(modes.T @ modes, np.eye(12), atol=1e-14)
    assert np.abs(matrix @ modes).max() <= 1e-12 * abs(matrix).max()
    spectrum = np.linalg.eigvalsh(matrix.toarray())
    assert np.sum(np.abs(spectrum) < 1e-9) == 12 and spectrum[12] > 1.0


def test_a_cluster_of_touching_rings_moves_rigidly():
    """Two 16-gons whose nearest monomers sit 1e-9 inside the WCA cutoff, and a third ring
    far away: two clusters, each with two translations and a rotation (6 zero modes,
    |H z| below 1e-8 of the largest entry: the contact force is ~6e-8)."""
    n = 16
    probe = Assembly.generate("M0", n_rings=1, mean_monomers=n, packing_fraction=0.1, seed=1)
    radius = probe.constants.equilibrium_bond_length() / (2 * np.sin(np.pi / n))
    angle = 2 * np.pi * np.arange(n) / n
    ring = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
    gap = 2 * radius + probe.constants.wca_cutoff - 1e-9
    positions = np.zeros((3 * n, 3))
    positions[:n, :2] = ring + [10.0, 10.0]
    positions[n:2 * n, :2] = ring + [10.0 + gap, 10.0]
    positions[2 * n:, :2] = ring + [30.0, 30.0]
    assembly = Assembly.from_arrays([n] * 3, [100.0] * 3, 45.0, positions)
    args = (assembly.topology, assembly.constants, positions, 45.0)
    labels = ring_clusters(*args)
    assert labels[0] == labels[1] != labels[2]
    matrix = hessian(*args)
    modes = zero_modes(*args).toarray()
    assert modes.shape[1] == 6
    np.testing.assert_allclose(modes.T @ modes, np.eye(6), atol=1e-14)
    assert np.abs(matrix @ modes).max() <= 1e-8 * abs(matrix).max()
