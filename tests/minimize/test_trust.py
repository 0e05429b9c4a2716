"""The trust-region stage, its Verlet model and its pattern factorization, against the
independent float64 evaluator, the exact Hessian and dense linear algebra."""

import numpy as np
import pytest
import scipy.sparse as sp

from openmm_rings.geometry import wrap
from openmm_rings.minimize import Minimizer, factor
from openmm_rings.minimize.factor import PatternFactor
from openmm_rings.minimize.newton import CONVERGED
from openmm_rings.minimize.trust import TrustRegionNewton
from openmm_rings.minimize.verlet_model import VerletModel

FTOL = 1e-7


def _full(upper):
    return (upper + sp.triu(upper, k=1, format="csc").T).tocsr()


def _moved(positions, length, scale, seed, rings=None):
    """Every monomer (or, given ``rings``, every ring rigidly) moved by N(0, scale^2)."""
    moved = positions.copy()
    rng = np.random.default_rng(seed)
    if rings is None:
        moved[:, :2] += rng.normal(scale=scale, size=(len(moved), 2))
    else:
        moved[:, :2] += rng.normal(scale=scale, size=(rings.max() + 1, 2))[rings]
    return wrap(moved, length)


def test_model_equals_the_independent_evaluator_across_builds(overlapping):
    """Energy (1e-12 relative), forces (1e-10) and Hessian (1e-10 of its largest entry) on
    the Verlet list equal Assembly.evaluate and Assembly.hessian: at a build, after moves
    inside half the skin (same pattern, no new build) and after rigid ring moves past it
    (a new build and pattern)."""
    assembly, positions, length = overlapping
    model = VerletModel(assembly, skin=0.4)
    x = wrap(positions, length)
    states = [(x, 1), (_moved(x, length, 0.03, 1), 1),
              (_moved(x, length, 0.5, 2, assembly.ring_index), 2)]
    patterns = []
    for state, builds in states:
        mine, theirs = model.evaluate(state, length), assembly.evaluate(state, length)
        assert model.builds == builds
        assert mine.energy == pytest.approx(theirs.energy, rel=1e-12)
        np.testing.assert_allclose(mine.forces, theirs.forces, rtol=0, atol=1e-10)
        assert mine.pressure == pytest.approx(theirs.pressure, rel=1e-10)
        upper = model.upper_hessian(state, length)
        exact = assembly.hessian(state, length)
        assert abs(_full(upper) - exact).max() <= 1e-10 * abs(exact).max()
        np.testing.assert_array_equal(upper.data[model.diagonal_slots()], exact.diagonal())
        patterns.append((model.pattern, upper.indptr.copy(), upper.indices.copy()))
    assert patterns[0][0] is patterns[1][0] and patterns[1][0] is not patterns[2][0]
    np.testing.assert_array_equal(patterns[0][1], patterns[1][1])
    np.testing.assert_array_equal(patterns[0][2], patterns[1][2])


@pytest.mark.parametrize("backend", ["qdldl", "superlu"])
def test_pattern_factor_solves_and_counts_like_dense_algebra(jammed_minimum, backend,
                                                             monkeypatch):
    """Refactorizing on one pattern (explicit zeros included) solves to 1e-10 relative
    and counts the dense eigenvalues below -shift, for two shifts in turn."""
    if backend == "superlu":
        monkeypatch.setattr(factor, "qdldl", None)
    assembly, positions, length = jammed_minimum
    model = VerletModel(assembly, skin=1.0)
    upper = model.upper_hessian(positions, length)
    assert np.sum(upper.data == 0.0) > 0  # candidates past the cutoff
    dense = _full(upper).toarray()
    spectrum = np.linalg.eigvalsh(dense)
    pattern = PatternFactor()
    b = np.random.default_rng(3).standard_normal(len(dense))
    for k in (10, 3):
        shift = -0.5 * (spectrum[k - 1] + spectrum[k])
        pattern.factor(upper, shift, model.diagonal_slots(), model.pattern)
        assert pattern.negative == k and not pattern.singular
        x = pattern.solve(b)
        residual = dense @ x + shift * x - b
        assert np.linalg.norm(residual) <= 1e-10 * np.linalg.norm(b) * abs(dense).max()


def test_converges_from_overlapping_rings_to_a_certified_minimum(overlapping):
    """From overlapping, strained rings (|F| ~ 1e3) the stage alone reaches |F| < 1e-7 by
    Assembly.evaluate, at a state whose dense Hessian has no eigenvalue below -1e-8 s off
    its zero modes (counted from the dense spectrum: the 2 translations, plus 3 per free
    ring, are the only eigenvalues within 1e-8 s of 0)."""
    assembly, positions, length = overlapping
    x = wrap(positions, length)
    start = assembly.evaluate(x, length)
    assert start.fnorm > 10
    outcome = TrustRegionNewton(assembly).run(x, start, length, FTOL)
    check = assembly.evaluate(outcome.positions, length)
    assert outcome.reason == CONVERGED and check.fnorm < FTOL
    assert outcome.evaluation.fnorm == check.fnorm
    assert check.energy < start.energy
    spectrum = np.linalg.eigvalsh(assembly.hessian(outcome.positions, length).toarray())
    assert spectrum[0] >= -1e-8 * spectrum[-1]


def test_budget_returns_the_lowest_energy_state(overlapping):
    """A spent budget (half the solves a full run takes) is reported, and the state
    handed back is below the start."""
    assembly, positions, length = overlapping
    x = wrap(positions, length)
    start = assembly.evaluate(x, length)
    half = TrustRegionNewton(assembly).run(x, start, length, FTOL).solves // 2
    outcome = TrustRegionNewton(assembly, max_solves=half).run(x, start, length, FTOL)
    assert outcome.reason == "budget" and outcome.solves == half
    assert outcome.evaluation.energy < start.energy and outcome.evaluation.fnorm > FTOL


def test_restart_makes_runs_repeat_bit_for_bit(jammed_minimum, step):
    """A Minimizer restarted between two steps gives what a fresh one gives, bit for bit
    (the protocol runner restarts at every checkpoint so that resumed runs repeat)."""
    assembly, positions, length = jammed_minimum
    first, first_length = step(positions, length, 0.999)
    second, second_length = step(positions, length, 0.998)
    reused = Minimizer(assembly, platform="Reference", polish="trust")
    reused.minimize(first, first_length)
    reused.restart()
    again = reused.minimize(second, second_length)
    fresh = Minimizer(assembly, platform="Reference", polish="trust").minimize(second,
                                                                               second_length)
    assert again.converged and again.newton_solves == fresh.newton_solves
    np.testing.assert_array_equal(again.positions, fresh.positions)


def test_vector_dot_is_the_exactly_rounded_product_to_a_few_ulps():
    """The BLAS-free dot of the trust stage (``newton.vector_dot``) against math.fsum of
    the products (exactly rounded), on vectors long enough for OpenBLAS to thread."""
    import math

    from openmm_rings.minimize.newton import vector_dot

    rng = np.random.default_rng(3)
    a, b = rng.normal(size=30000), rng.normal(size=30000)
    exact = math.fsum(a * b)
    scale = math.fsum(np.abs(a * b))
    assert abs(vector_dot(a, b) - exact) < 1e-14 * scale
    assert vector_dot(a, a) == pytest.approx(math.fsum(a * a), rel=1e-14)


def test_verlet_model_change_across_a_rebuild(overlapping):
    """VerletModel.energy_change from the state of its last Hessian to a trial that rebuilt
    the list (the union of both lists), and from a state it never saw (its own pair
    search): the difference of the evaluator's totals."""
    assembly, positions, length = overlapping
    x = wrap(positions, length)
    model = VerletModel(assembly, skin=0.4)
    model.upper_hessian(x, length)
    rng = np.random.default_rng(4)
    y = x.copy()
    y[:, :2] += rng.normal(scale=0.3, size=(assembly.ring_index.max() + 1, 2))[
        assembly.ring_index]
    moved = y[:, :2] - x[:, :2]
    y = wrap(y, length)
    model.evaluate(y, length)
    assert model.builds == 2
    expected = assembly.evaluate(y, length).energy - assembly.evaluate(x, length).energy
    change, _ = model.energy_change(x, moved, length)
    assert change == pytest.approx(expected, rel=1e-10)
    fresh = VerletModel(assembly, skin=0.4)
    fresh.evaluate(y, length)
    assert fresh.energy_change(x, moved, length)[0] == pytest.approx(expected, rel=1e-10)


def test_steps_are_judged_on_the_term_by_term_change_not_on_totals():
    """A trial whose float64 total rose by rounding (1e-11 at U = 1e5) while the
    term-by-term change is the predicted -1e-12 is accepted on the energy (rho = 1); one
    whose totals fell while its change is a rise is rejected."""
    from types import SimpleNamespace

    from openmm_rings.minimize.trust import _accept

    forces = np.zeros((4, 3))
    ev = SimpleNamespace(energy=1e5, forces=forces)
    change = (-1e-12, 1e-20)  # predicted energy change, predicted fall of |g|^2
    noise = 1e-18  # the rounding of the changes
    rose = SimpleNamespace(energy=1e5 + 1e-11, forces=forces)
    accepted, rho = _accept(ev, 0.0, (None, rose, -1e-12, noise), change)
    assert accepted and rho == pytest.approx(1.0)
    fell = SimpleNamespace(energy=1e5 - 1e-11, forces=forces)
    accepted, rho = _accept(ev, 0.0, (None, fell, 5e-13, noise), change)
    assert not accepted and rho == pytest.approx(-0.5)
