"""Energy changes summed term by term (reference.energy_change and the terms' own), against
the second-order Taylor expansion with the exact Hessian and differences of totals."""

import numpy as np
import pytest

from openmm_rings import reference
from openmm_rings.geometry import wrap
from openmm_rings.model import ModelConstants
from openmm_rings.potential import fene, wca


def _change(assembly, x, moved, length):
    """reference.energy_change from x along ``moved``, on every pair (brute force)."""
    n = assembly.n_monomers
    every = np.column_stack(np.triu_indices(n, 1))
    terms = reference.terms(assembly.topology, assembly.constants, x, length, every)
    return reference.energy_change(*terms, moved, assembly.constants)


def _step(x, length, scale, seed):
    """(wrapped x + step, the step as stored) for a random step of size ``scale``."""
    rng = np.random.default_rng(seed)
    y = x.copy()
    y[:, :2] += rng.normal(scale=scale, size=(len(x), 2))
    return wrap(y, length), y[:, :2] - x[:, :2]


@pytest.mark.parametrize("scale", [1e-10, 1e-9, 1e-8])
def test_small_changes_follow_the_taylor_expansion(overlapping_assembly, scale):
    """For steps of 1e-10-1e-8 the change equals -F . s + s . H s / 2 (exact Hessian) to
    1e-13 of its scale, where the difference of two float64 totals errs by ~1e-8 of it."""
    assembly, positions, length = overlapping_assembly
    x = wrap(positions, length)
    ev = assembly.evaluate(x, length)
    hessian = assembly.hessian(x, length)
    _, moved = _step(x, length, scale, seed=5)
    change, size = _change(assembly, x, moved, length)
    s = moved.ravel()
    taylor = -np.dot(ev.forces[:, :2].ravel(), s) + 0.5 * s @ (hessian @ s)
    assert size > 0
    assert abs(change - taylor) < 1e-13 * size


@pytest.mark.parametrize("scale", [0.05, 0.1])
def test_large_changes_equal_the_difference_of_totals(overlapping_assembly, scale):
    """Steps that move pairs into and out of the WCA cutoff: the same change as two
    evaluations' energies, to their rounding."""
    assembly, positions, length = overlapping_assembly
    x = wrap(positions, length)
    y, moved = _step(x, length, scale, seed=6)
    before = {tuple(p) for p in reference.pair_terms(x[:, :2], length, assembly.constants)[0]}
    after = {tuple(p) for p in reference.pair_terms(y[:, :2], length, assembly.constants)[0]}
    assert before - after and after - before  # pairs leave and enter the cutoff
    change, _ = _change(assembly, x, moved, length)
    e0, e1 = assembly.evaluate(x, length).energy, assembly.evaluate(y, length).energy
    assert change == pytest.approx(e1 - e0, rel=0, abs=1e-12 * abs(e0))


def test_a_rigid_translation_changes_nothing_exactly(overlapping_assembly):
    assembly, positions, length = overlapping_assembly
    x = wrap(positions, length)
    moved = np.tile([1.0 / 3.0, -0.25], (assembly.n_monomers, 1))
    assert _change(assembly, x, moved, length) == (0.0, 0.0)


def test_wca_change_across_the_cutoff():
    """Inside to inside, inside to outside, outside to inside, outside to outside: the
    difference of phi, and the first-order change for a tiny dq."""
    c = ModelConstants()
    cut2 = c.wca_cutoff**2
    q = np.array([0.9, 1.1, cut2 - 1e-3, cut2 + 1e-3, 1.5])
    dq = np.array([0.05, 0.2, 2e-3, -2e-3, 0.1])
    expected = wca.phi(q + dq, c)[0] - wca.phi(q, c)[0]
    np.testing.assert_allclose(wca.phi_change(q, dq, c), expected, rtol=1e-12, atol=1e-15)
    assert wca.phi_change(q, dq, c)[4] == 0.0
    tiny = np.full(3, 1e-12)
    first = wca.phi(q[:3], c)[1] * tiny
    np.testing.assert_allclose(wca.phi_change(q[:3], tiny, c), first, rtol=1e-9)


def test_fene_change():
    c = ModelConstants()
    q = np.array([0.8, 0.95, 2.0])
    dq = np.array([0.3, -0.1, 0.2])
    expected = fene.phi(q + dq, c)[0] - fene.phi(q, c)[0]
    np.testing.assert_allclose(fene.phi_change(q, dq, c), expected, rtol=1e-12)
    tiny = np.full(3, 1e-12)
    np.testing.assert_allclose(fene.phi_change(q, tiny, c), fene.phi(q, c)[1] * tiny, rtol=1e-9)


def test_bending_change(overlapping_assembly):
    """AngleTerms.energy_change against two evaluations (large changes) and the bending
    forces (first order, tiny changes)."""
    assembly, positions, length = overlapping_assembly
    x = wrap(positions, length)
    for scale, seed in ((0.05, 1), (1e-9, 2)):
        y, moved = _step(x, length, scale, seed)
        a, b, c = assembly.topology.angles.T
        before = reference.terms(assembly.topology, assembly.constants, x, length)[2]
        after = reference.terms(assembly.topology, assembly.constants, y, length)[2]
        du, dv = moved[a] - moved[b], moved[c] - moved[b]
        change = before.energy_change(du, dv)
        if scale > 1e-6:
            np.testing.assert_allclose(change, after.energy() - before.energy(), rtol=1e-10,
                                       atol=1e-13)
        else:
            f_a, f_c = before.forces()
            first = -(np.sum(f_a * du, axis=1) + np.sum(f_c * dv, axis=1))
            np.testing.assert_allclose(change, first, rtol=1e-6, atol=1e-22)
