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


def _separations(assembly, x, length, pairs):
    """Minimum-image distances of ``pairs`` at ``x``, computed here with numpy alone."""
    d = x[pairs[:, 0], :2] - x[pairs[:, 1], :2]
    d -= length * np.round(d / length)
    return d, np.sqrt(np.sum(d * d, axis=1))


def test_entering_and_outside_pairs_match_direct_distances(jammed_minimum):
    """For a random step, the pairs flagged as entering are exactly the candidates at or
    past the cutoff before and inside it after (distances by numpy here); before the
    state has a Hessian on the list, and after a rebuild, there is no answer (None)."""
    assembly, positions, length = jammed_minimum
    model = VerletModel(assembly, skin=0.5)
    x = wrap(positions, length)
    assert model.entering(x, np.zeros((len(x), 2))) is None
    model.upper_hessian(x, length)
    pairs = model._pairs
    cut = assembly.constants.wca_cutoff
    _, r0 = _separations(assembly, x, length, pairs)
    np.testing.assert_array_equal(model.outside(x), r0 >= cut)
    step = np.random.default_rng(4).normal(scale=0.05, size=(len(x), 2))
    moved = x.copy()
    moved[:, :2] += step
    _, r1 = _separations(assembly, moved, length, pairs)
    entering = model.entering(x, step)
    assert entering.sum() > 0
    np.testing.assert_array_equal(entering, (r0 >= cut) & (r1 < cut))
    model.evaluate(_moved(x, length, 0.5, 2, assembly.ring_index), length)  # a new list
    assert model.entering(x, step) is None and model.outside(x) is None


def test_normal_stiffness_is_the_hessian_of_springs_across_pairs(jammed_minimum):
    """normal_stiffness on the pattern equals the dense Hessian of sum_p k_p / 2
    (n_p . (u_i - u_j))^2, built here entry by entry, and adds to the pattern's data
    without changing it."""
    assembly, positions, length = jammed_minimum
    model = VerletModel(assembly, skin=0.5)
    x = wrap(positions, length)
    upper = model.upper_hessian(x, length)
    pairs = model._pairs
    k = np.zeros(len(pairs))
    chosen = np.random.default_rng(5).choice(len(pairs), size=40, replace=False)
    k[chosen] = np.linspace(1.0, 200.0, 40)
    extra = upper.copy()
    extra.data = model.normal_stiffness(x, k)
    d, r = _separations(assembly, x, length, pairs)
    dense = np.zeros((2 * len(x), 2 * len(x)))
    for p in chosen:
        n = d[p] / r[p]
        i, j = pairs[p]
        coupling = np.zeros(2 * len(x))  # d(n . (u_i - u_j)) / du
        coupling[2 * i:2 * i + 2] += n
        coupling[2 * j:2 * j + 2] -= n
        dense += k[p] * np.outer(coupling, coupling)
    np.testing.assert_allclose(_full(extra).toarray(), dense, rtol=0, atol=1e-12 * k.max())
    with pytest.raises(ValueError, match="last Hessian"):
        model.normal_stiffness(_moved(x, length, 0.01, 6), k)


def test_contact_damping_reaches_the_same_tolerance_as_global_damping(jammed_minimum, step,
                                                                    monkeypatch):
    """With contact damping (the default) and without it (stiffness 0: mu alone) the stage
    converges from the same compressed start to |F| < 1e-7 at a minimum (dense
    spectrum), and contact damping damps pairs on the way (the step counter of the
    damped branch moves)."""
    assembly, positions, length = jammed_minimum
    x, new_length = step(positions, length, 0.99)
    start = assembly.evaluate(x, new_length)
    calls = []
    original = VerletModel.normal_stiffness

    def counted(self, *args):
        calls.append(1)
        return original(self, *args)

    monkeypatch.setattr(VerletModel, "normal_stiffness", counted)
    outcomes = {}
    for stiffness in (TrustRegionNewton.contact_stiffness, 0.0):
        stage = TrustRegionNewton(assembly)
        stage.contact_stiffness = stiffness
        outcomes[stiffness] = stage.run(x, start, new_length, FTOL)
        if stiffness:
            assert calls, "no pair was damped"
            used = len(calls)
    assert len(calls) == used  # stiffness 0: nothing damped
    for outcome in outcomes.values():
        check = assembly.evaluate(outcome.positions, new_length)
        assert outcome.reason == CONVERGED and check.fnorm < FTOL
        spectrum = np.linalg.eigvalsh(assembly.hessian(outcome.positions, new_length).toarray())
        assert spectrum[0] >= -1e-8 * spectrum[-1]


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


def test_default_budget_grows_with_the_system(overlapping):
    """The default budget is solves_per_monomer per monomer, never below least_solves,
    and the Minimizer's stage takes it when max_solves is not given."""
    assembly, _, _ = overlapping
    small = TrustRegionNewton(assembly)
    assert small.max_solves == max(small.least_solves, small.solves_per_monomer
                                   * assembly.n_monomers)

    class _Large:
        n_monomers = 10 * TrustRegionNewton.least_solves

    large = TrustRegionNewton(_Large())
    assert large.max_solves == 10 * TrustRegionNewton.least_solves * large.solves_per_monomer
    assert TrustRegionNewton(assembly, max_solves=7).max_solves == 7
    minimizer = Minimizer(assembly, platform="Reference", polish="trust")
    assert minimizer.polish.max_solves == small.max_solves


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
