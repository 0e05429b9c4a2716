"""Minimizers reach |F|_2 < ftol as measured by the numpy double-precision evaluator."""

import numpy as np
import pytest

from openmm_rings.minimize import METHODS, Minimizer, minimize

FTOL = 1e-7


@pytest.mark.parametrize("method", ["fire", "cg"])
def test_reaches_tolerance(overlapping, platform_name, method):
    """Converged means the independent float64 |F|_2 of the returned positions < ftol.

    The reported fnorm must equal a fresh evaluation of the returned positions
    (relative tolerance 1e-12: the same numpy code on the same array).
    """
    assembly, positions, length = overlapping
    result = minimize(assembly, positions, length, ftol=FTOL, method=method,
                      platform=platform_name, polish="newton")
    check = assembly.evaluate(result.positions, length)
    assert result.converged and result.stop_reason == "converged"
    assert check.fnorm < FTOL
    assert result.fnorm == pytest.approx(check.fnorm, rel=1e-12)
    assert result.pressure == pytest.approx(check.pressure, rel=1e-12)
    assert result.iterations > 0 and result.force_evaluations >= result.iterations
    assert result.platform == platform_name and result.method.split("+")[0] == method
    assert result.minimum is True and result.lambda_min > 0


@pytest.mark.parametrize("method", ["fire", "cg"])
def test_jammed_quench(jammed, platform_name, method):
    """A nudged packing at P ~ 0.8 converges; z stays exactly 0; positions in [0, L)."""
    assembly, positions, length = jammed
    result = minimize(assembly, positions, length, ftol=FTOL, method=method,
                      platform=platform_name, skin=1.5, polish="newton")
    assert result.converged and assembly.evaluate(result.positions, length).fnorm < FTOL
    assert result.pressure > 0.1
    assert np.all(result.positions[:, 2] == 0.0)
    assert np.all(result.positions[:, :2] >= 0.0) and np.all(result.positions[:, :2] < length)
    assert result.pair_list_builds >= 1


@pytest.mark.parametrize("method", ["fire", "cg"])
def test_quasistatic_step(jammed_minimum, step, platform_name, method):
    """One step L -> 0.999 L from a jammed minimum: every method, with the trust-region
    stage, the Newton polish or neither, reaches the minimum Reference FIRE alone reaches.

    Tolerance: energy 1e-10 relative and pressure 1e-6 relative to FIRE alone (|F| < 1e-7
    against stiffnesses ~1e3 pins the positions far more tightly than that).
    """
    assembly, positions, length = jammed_minimum
    start, new_length = step(positions, length, 0.999)
    reference = minimize(assembly, start, new_length, platform="Reference", polish="none")
    assert reference.converged and reference.newton_solves == 0
    for polish in ("trust", "newton", "none"):
        result = minimize(assembly, start, new_length, method=method, platform=platform_name,
                          polish=polish)
        assert result.converged and result.minimum
        assert (result.newton_solves > 0) == (polish != "none")
        assert result.energy == pytest.approx(reference.energy, rel=1e-10)
        assert result.pressure == pytest.approx(reference.pressure, rel=1e-6)
    assert np.all(result.positions[:, 2] == 0.0)


@pytest.mark.parametrize("method", ["fire", "cg"])
def test_budget_reported_not_converged(overlapping, platform_name, method):
    """A tiny iteration budget gives converged=False, never a silent pass."""
    assembly, positions, length = overlapping
    result = minimize(assembly, positions, length, method=method, platform=platform_name,
                      max_iterations=5, polish="newton")
    assert not result.converged
    assert result.iterations == 5
    assert result.stop_reason == "iteration budget spent"
    assert result.fnorm == pytest.approx(assembly.evaluate(result.positions, length).fnorm,
                                         rel=1e-12)
    assert result.fnorm > FTOL


def test_fallback_continues(overlapping):
    """An exhausted budget hands the state to the fallback method, which converges."""
    assembly, positions, length = overlapping
    result = minimize(assembly, positions, length, method="fire", fallback="cg",
                      platform="Reference", max_iterations=150, polish="none")
    assert result.method == "fire+cg" and result.converged
    assert 150 < result.iterations <= 300


def test_unconfirmed_device_convergence_is_flagged(overlapping):
    """If the device target is looser than ftol, the float64 check catches it.

    The method is made to ignore tightened targets, so the engine refines the bounded
    number of times and then reports converged=False.
    """
    assembly, positions, length = overlapping
    minimizer = Minimizer(assembly, platform="Reference", refinements=2, polish="none")
    loose = minimizer.device.method.set_target
    minimizer.device.method.set_target = lambda ftol: loose(1e3 * FTOL)
    result = minimizer.minimize(positions, length, ftol=FTOL)
    assert not result.converged
    assert result.refinements == 2
    assert result.stop_reason == "platform converged, double precision did not confirm"
    assert result.fnorm > FTOL


def test_context_reuse_across_box_changes(jammed_minimum, step, platform_name):
    """One Minimizer over three boxes gives what a fresh Minimizer gives at the last.

    Tolerance: positions 1e-6 absolute and pressure 1e-6 relative (different pair
    lists sum forces in different orders, so trajectories differ at rounding level and
    the minima agree to what |F| < 1e-7 pins down).
    """
    assembly, state, length = jammed_minimum
    reused = Minimizer(assembly, platform=platform_name)
    for _ in range(3):
        start, length = step(state, length, 0.999)
        result = reused.minimize(start, length)
        state = result.positions
    fresh = Minimizer(assembly, platform=platform_name).minimize(start, length)
    assert result.converged and fresh.converged
    assert result.pressure == pytest.approx(fresh.pressure, rel=1e-6)
    np.testing.assert_allclose(result.positions, fresh.positions, rtol=0, atol=1e-6)


def test_local_is_verified(overlapping):
    """The LocalEnergyMinimizer result is re-measured like any other."""
    assembly, positions, length = overlapping
    result = minimize(assembly, positions, length, method="local", platform="Reference",
                      polish="none")
    fnorm = assembly.evaluate(result.positions, length).fnorm
    assert result.fnorm == pytest.approx(fnorm, rel=1e-12)
    assert result.converged == (fnorm < FTOL and result.minimum)
    assert result.iterations > 0


def test_rejects_bad_input(overlapping):
    assembly, positions, length = overlapping
    with pytest.raises(ValueError):
        Minimizer(assembly, method="bfgs")
    with pytest.raises(ValueError, match="polish"):
        Minimizer(assembly, polish="bfgs")
    with pytest.raises(ValueError, match="switch"):
        Minimizer(assembly, switch=0.0)
    lifted = positions.copy()
    lifted[0, 2] = 1e-3
    with pytest.raises(ValueError):
        minimize(assembly, lifted, length, platform="Reference")
    assert set(METHODS) == {"fire", "cg", "local"}


def test_system_forces_without_pair_list(overlapping):
    """``pair_list=False`` keeps the System's CustomNonbondedForce and still converges."""
    assembly, positions, length = overlapping
    minimizer = Minimizer(assembly, platform="Reference", pair_list=False)
    result = minimizer.minimize(positions, length)
    assert minimizer.device.pairs is None and result.pair_list_builds == 0
    assert result.converged and assembly.evaluate(result.positions, length).fnorm < FTOL
