"""The minimization pipeline: device phase -> second-order stage -> certification."""

import pytest

from openmm_rings.minimize import Minimizer, engine
from openmm_rings.minimize.newton import STALLED, NewtonPolish, PolishOutcome
from openmm_rings.minimize.trust import TrustRegionNewton

FTOL = 1e-7


def test_default_on_the_cpu_is_trust_region_newton(jammed_minimum, step):
    """A small system off CUDA: the trust-region stage from the affine start, no device
    iteration, certified at the minimum of FIRE alone (energy to 1e-10 relative)."""
    assembly, positions, length = jammed_minimum
    start, new_length = step(positions, length, 0.999)
    minimizer = Minimizer(assembly, platform="Reference")
    assert minimizer.polish.name == "trust" and minimizer.switch == float("inf")
    default = minimizer.minimize(start, new_length)
    alone = Minimizer(assembly, platform="Reference", polish="none").minimize(start, new_length)
    assert default.method == "trust" and default.iterations == 0
    assert default.newton_solves >= 1 and default.converged and default.minimum
    assert default.energy == pytest.approx(alone.energy, rel=1e-10)
    assert default.stage_times["device"] == 0 and default.stage_times["polish"] > 0


def test_auto_takes_the_device_phase_above_the_size_limit(jammed_minimum, monkeypatch):
    """Past :data:`engine.TRUST_UP_TO` monomers (or on CUDA, or with a device method other
    than FIRE) ``auto`` is the device phase, then the Newton polish from 1e-3."""
    assembly = jammed_minimum[0]
    monkeypatch.setattr(engine, "TRUST_UP_TO", assembly.n_monomers - 1)
    minimizer = Minimizer(assembly, platform="Reference")
    assert minimizer.polish.name == "newton" and minimizer.switch == 1e-3
    explicit = Minimizer(assembly, platform="Reference", polish="trust", switch=0.1)
    assert explicit.polish.name == "trust" and explicit.switch == 0.1
    monkeypatch.setattr(engine, "TRUST_UP_TO", assembly.n_monomers)
    assert Minimizer(assembly, platform="Reference").polish.name == "trust"
    for method in ("cg", "local"):  # a device method asked for by name runs
        assert Minimizer(assembly, method=method, platform="Reference").polish.name == "newton"


def test_newton_is_device_then_newton_then_certified(jammed_minimum, step):
    """``polish="newton"``: FIRE to the switch norm, then Newton; the device does fewer
    iterations than FIRE alone on the same step, and both end certified at one minimum
    (energy to 1e-10 relative)."""
    assembly, positions, length = jammed_minimum
    start, new_length = step(positions, length, 0.999)
    default = Minimizer(assembly, platform="Reference", polish="newton").minimize(start,
                                                                                 new_length)
    alone = Minimizer(assembly, platform="Reference", polish="none").minimize(start, new_length)
    assert default.method == "fire+newton" and default.newton_solves >= 1
    assert alone.method == "fire" and alone.newton_solves == 0
    assert default.converged and alone.converged and default.minimum and alone.minimum
    assert default.iterations < alone.iterations
    assert default.energy == pytest.approx(alone.energy, rel=1e-10)
    assert set(default.stage_times) == {"device", "polish", "certify"}
    assert default.stage_times["polish"] > 0 and alone.stage_times["polish"] == 0


def test_a_stalled_polish_hands_back_to_the_device(jammed_minimum, step, monkeypatch):
    """A polish that never converges makes the device phase go on to ftol by itself
    (after the last hand-over), and its solves are counted."""
    assembly, positions, length = jammed_minimum
    start, new_length = step(positions, length, 0.999)

    def stall(self, x, evaluation, box_length, ftol):
        return PolishOutcome(x, evaluation, STALLED, 1, 0)

    monkeypatch.setattr(NewtonPolish, "run", stall)
    monkeypatch.setattr(TrustRegionNewton, "run", stall)
    for polish in ("newton", "trust"):
        result = Minimizer(assembly, platform="Reference", polish=polish).minimize(start,
                                                                                   new_length)
        assert result.converged and result.fnorm < FTOL
        assert result.newton_solves >= 1 and result.iterations > 0
        assert result.method == f"fire+{polish}"
        assert assembly.evaluate(result.positions, new_length).fnorm < FTOL


def test_budget_counts_device_iterations_over_hand_overs(overlapping, monkeypatch):
    """The iteration budget bounds the device iterations of the whole call, whatever the
    number of hand-overs (at most one more per hand-over once it is spent), and a call
    that spends it is reported unconverged."""
    assembly, positions, length = overlapping

    def stall(self, x, evaluation, box_length, ftol):
        return PolishOutcome(x, evaluation, STALLED, 1, 0)

    monkeypatch.setattr(NewtonPolish, "run", stall)
    result = Minimizer(assembly, platform="Reference", max_iterations=300, polish="newton",
                       switch=1.0).minimize(positions, length)
    assert 300 <= result.iterations <= 300 + 12
    assert not result.converged and result.fnorm > FTOL
    assert result.stop_reason == "iteration budget spent"


def test_describe_names_the_stages(jammed_minimum):
    assembly = jammed_minimum[0]
    assert "trust-region Newton" in Minimizer(assembly, platform="Reference").describe()
    newton = Minimizer(assembly, platform="Reference", polish="newton").describe()
    assert newton == "step: fire on Reference, then Newton polish from |F| < 0.001"
    alone = Minimizer(assembly, method="cg", platform="Reference", polish="none").describe()
    assert alone == "step: cg on Reference"
