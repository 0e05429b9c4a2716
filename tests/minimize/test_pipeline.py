"""The minimization pipeline: device phase -> Newton polish -> certification, handing over."""

import pytest

from openmm_rings.minimize import Minimizer
from openmm_rings.minimize.newton import STALLED, NewtonPolish, PolishOutcome

FTOL = 1e-7


def test_default_is_device_then_newton_then_certified(jammed_minimum, step):
    """The default step: FIRE to the switch norm, then Newton; the device does fewer
    iterations than FIRE alone on the same step, and both end certified at one minimum
    (energy to 1e-10 relative)."""
    assembly, positions, length = jammed_minimum
    start, new_length = step(positions, length, 0.999)
    default = Minimizer(assembly, platform="Reference").minimize(start, new_length)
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
    result = Minimizer(assembly, platform="Reference").minimize(start, new_length)
    assert result.converged and result.fnorm < FTOL
    assert result.newton_solves >= 1
    assert assembly.evaluate(result.positions, new_length).fnorm < FTOL


def test_budget_counts_device_iterations_over_hand_overs(overlapping, monkeypatch):
    """The iteration budget bounds the device iterations of the whole call, whatever the
    number of hand-overs (at most one more per hand-over once it is spent), and a call
    that spends it is reported unconverged."""
    assembly, positions, length = overlapping

    def stall(self, x, evaluation, box_length, ftol):
        return PolishOutcome(x, evaluation, STALLED, 1, 0)

    monkeypatch.setattr(NewtonPolish, "run", stall)
    result = Minimizer(assembly, platform="Reference", max_iterations=300,
                       switch=1.0).minimize(positions, length)
    assert 300 <= result.iterations <= 300 + 12
    assert not result.converged and result.fnorm > FTOL
    assert result.stop_reason == "iteration budget spent"
