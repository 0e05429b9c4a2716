"""analysis/replay_step.py: a step replayed from the previous frame lands where the run did."""

import runpy
from pathlib import Path

import numpy as np
import pytest

from openmm_rings.errors import ParameterError
from openmm_rings.io import read_observables

SCRIPT = Path(__file__).resolve().parents[2] / "analysis" / "replay_step.py"
@pytest.fixture(scope="module")
def script():
    return runpy.run_path(str(SCRIPT))


def test_replay_reproduces_a_converged_step(script, every_step_run):
    # Same start, settings and platform: the same minimum up to the minimizer's path
    # (Verlet-list history). tolerance: 1e-9 relative on P and E
    obs = read_observables(every_step_run / "observables.csv")
    k = len(obs["step"]) // 2
    result, replayed = script["replay"](every_step_run, k)
    assert result.converged and result.fnorm < 1e-7
    assert replayed["rho"] == pytest.approx(obs["rho"][k], rel=1e-14)
    assert replayed["P"] == pytest.approx(obs["P"][k], rel=1e-9)
    assert replayed["E"] == pytest.approx(obs["E"][k], rel=1e-9)


def test_overrides_replace_the_runs_minimizer(script, every_step_run):
    result, _ = script["replay"](every_step_run, 3, method="cg", fallback=None)
    assert result.method.split("+")[0] == "cg" and result.converged
    alone, _ = script["replay"](every_step_run, 3, method="cg", fallback=None, polish="none")
    assert alone.method == "cg" and alone.newton_solves == 0 and alone.converged


def test_main_prints_and_saves(script, every_step_run, tmp_path, capsys):
    out = tmp_path / "x.npy"
    assert script["main"]([str(every_step_run), "2", "--out", str(out)]) == 0
    assert "converged True" in capsys.readouterr().out
    assert np.load(out).shape[1] == 3


@pytest.mark.parametrize("step", [0, 10_000])
def test_steps_outside_the_run_name_the_field(script, every_step_run, step, capsys):
    with pytest.raises(ParameterError, match="step"):
        script["replay"](every_step_run, step)
    assert script["main"]([str(every_step_run), str(step)]) == 2
    assert "step" in capsys.readouterr().err
