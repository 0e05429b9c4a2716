"""``sweep --from``: a sweep taken further starts its runs as forks of the old sweep's.

Forked runs, resumed, must hold what the new sweep run from the start holds, bit for bit
on the Reference platform; runs started already or missing from the old sweep are left.
"""

import textwrap

import numpy as np
import pytest

from openmm_rings import io
from openmm_rings.io import read_observables
from openmm_rings.sweep import load_sweep, run_task
from openmm_rings.sweep.extend import fork_runs

BASE = textwrap.dedent("""\
    name: tiny
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12}
    initial: {equilibration_time: 0.5}
    step: {alpha: 0.99, platform: Reference}
    schedule:
      - to: TARGET
    output: {every: 1, checkpoint_every: 2}
    """)


def _sweep(path, target, seeds):
    path.mkdir()
    (path / "base.yaml").write_text(BASE.replace("TARGET", str(target)))
    (path / "sweep.yaml").write_text(f"base: base.yaml\naxes: {{seed: {seeds}}}\n")
    return load_sweep(path / "sweep.yaml")


def _run_all(sweep, directory):
    for run in sweep.runs:
        run_task(run.protocol, str(directory / run.name))


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    """The old sweep (rho 0.47 -> 0.55, seeds 1-2) and the new one (to 0.6, seeds 1-3),
    each run from the start (``old``, ``fresh``)."""
    tmp = tmp_path_factory.mktemp("extend")
    old = _sweep(tmp / "old_spec", 0.55, [1, 2])
    _run_all(old, tmp / "old")
    new = _sweep(tmp / "new_spec", 0.6, [1, 2, 3])
    _run_all(new, tmp / "fresh")
    return tmp, new


def test_forked_runs_continue_as_the_new_sweep_from_the_start(sweeps):
    tmp, new = sweeps
    forked = fork_runs(new, tmp / "forked", tmp / "old")
    steps = {name: step for name, step, _ in forked}
    assert steps["seed-1"] > 0 and steps["seed-2"] > 0
    assert steps["seed-3"] is None and "no run" in dict((n, w) for n, _, w in forked)["seed-3"]
    _run_all(new, tmp / "forked")
    for run in new.runs:
        a = read_observables(tmp / "forked" / run.name / "observables.csv")
        b = read_observables(tmp / "fresh" / run.name / "observables.csv")
        for column in ("step", "rho", "P", "E", "Z", "fnorm"):
            np.testing.assert_array_equal(a[column], b[column], err_msg=f"{run.name} {column}")
        positions = [io.load_checkpoint(tmp / d / run.name / "checkpoint.npz")[0]["positions"]
                     for d in ("forked", "fresh")]
        np.testing.assert_array_equal(*positions)
    # a second call leaves the runs it (or the sweep) started
    again = fork_runs(new, tmp / "forked", tmp / "old")
    assert all(step is None and why == "started already" for _, step, why in again)


def test_a_run_of_another_system_is_not_forked(sweeps, tmp_path):
    tmp, _ = sweeps
    _sweep(tmp_path / "spec", 0.6, [1])
    base = (tmp_path / "spec" / "base.yaml").read_text().replace("M0", "K30")
    (tmp_path / "spec" / "base.yaml").write_text(base)
    other = load_sweep(tmp_path / "spec" / "sweep.yaml")
    [(name, step, why)] = fork_runs(other, tmp_path / "runs", tmp / "old")
    assert step is None and "system" in why
    assert not (tmp_path / "runs" / name).exists()


def test_the_cli_forks_then_runs_the_sweep(sweeps, capsys):
    from openmm_rings.cli import main

    tmp, _ = sweeps
    out = tmp / "cli"
    code = main(["sweep", str(tmp / "new_spec" / "sweep.yaml"), "--out", str(out),
                 "--from", str(tmp / "old"), "--workers", "1"])
    text = capsys.readouterr().out
    assert code == 0
    assert "seed-1: forked from" in text and "seed-3: not forked (no run" in text
    fresh = read_observables(tmp / "fresh" / "seed-2" / "observables.csv")
    np.testing.assert_array_equal(read_observables(out / "seed-2" / "observables.csv")["E"],
                                  fresh["E"])


def test_sweep_at_step_needs_from(sweeps, capsys):
    from openmm_rings.cli import main

    tmp, _ = sweeps
    code = main(["sweep", str(tmp / "new_spec" / "sweep.yaml"), "--out", str(tmp / "x"),
                 "--at-step", "0"])
    assert code == 2 and "--at-step" in capsys.readouterr().err
    assert not (tmp / "x").exists()


def test_sweep_at_step_0_starts_each_run_from_its_namesakes_prepared_state(sweeps, tmp_path):
    """Another minimizer for every run (FIRE without the second-order stage), from the
    old sweep's starts: refused without ``at_step``, then forked at step 0 and run."""
    tmp, _ = sweeps
    spec = tmp_path / "spec"
    _sweep(spec, 0.6, [1, 2])
    base = (spec / "base.yaml").read_text().replace(
        "platform: Reference}", "platform: Reference, minimizer: {polish: none}}")
    (spec / "base.yaml").write_text(base)
    other = load_sweep(spec / "sweep.yaml")
    refused = fork_runs(other, tmp_path / "runs", tmp / "old")
    assert all(step is None and "differ in 'step'" in why for _, step, why in refused)
    forked = fork_runs(other, tmp_path / "runs", tmp / "old", at_step=0)
    assert [(step, why) for _, step, why in forked] == [(0, ""), (0, "")]
    _run_all(other, tmp_path / "runs")
    for run in other.runs:
        new, old = (io.read_frames(d / run.name / "trajectory.nc")
                    for d in (tmp_path / "runs", tmp / "old"))
        np.testing.assert_array_equal(new["positions"][0], old["positions"][0])
        rows = read_observables(tmp_path / "runs" / run.name / "observables.csv")
        assert rows["rho"][-1] == pytest.approx(0.6) and rows["converged"].all()
