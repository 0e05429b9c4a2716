"""Forking a run: equal to an uninterrupted run, and strict about what it shares."""

import json

import numpy as np
import pytest

from openmm_rings.cli import main
from openmm_rings.io import read_frames, read_observables
from openmm_rings.protocol import Run, fork, load_protocol
from openmm_rings.protocol.observe import COLUMNS

from .conftest import TINY

COMPARED = [c for c in COLUMNS if c != "wall_s"]

# Same start and first cycle as TINY (to 0.60, then 0.5 <-> 0.6), then a different
# ending: compression to 0.65 where TINY decompresses again. Steps 0-39 are shared.
BRANCH = TINY.replace(
    "  - repeat: 2\n    legs: [{to: 0.5}, {to: 0.6}]\n",
    "  - repeat: 1\n    legs: [{to: 0.5}, {to: 0.6}]\n  - to: 0.65\n",
)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The TINY source run, BRANCH run uninterrupted, and BRANCH forked from the source."""
    root = tmp_path_factory.mktemp("fork")
    (root / "tiny.yaml").write_text(TINY)
    (root / "branch.yaml").write_text(BRANCH)
    assert main(["run", str(root / "tiny.yaml"), "--out", str(root / "source")]) == 0
    assert main(["run", str(root / "branch.yaml"), "--out", str(root / "whole")]) == 0
    assert (
        main(["run", str(root / "branch.yaml"), "--out", str(root / "fork"), "--from",
              str(root / "source")])
        == 0
    )
    return root


def _last_shared_step(root):
    """Last step at which TINY and BRANCH have the same box side (independent of fork)."""
    a = read_observables(root / "source" / "observables.csv")["L"]
    b = read_observables(root / "whole" / "observables.csv")["L"]
    n = min(len(a), len(b))
    return int(np.flatnonzero(a[:n] != b[:n])[0]) - 1


def test_fork_equals_an_uninterrupted_run(runs):
    forked = read_observables(runs / "fork" / "observables.csv")
    whole = read_observables(runs / "whole" / "observables.csv")
    for column in COMPARED:
        np.testing.assert_array_equal(forked[column], whole[column], err_msg=column)
    a = read_frames(runs / "fork" / "trajectory.nc")
    b = read_frames(runs / "whole" / "trajectory.nc")
    assert set(a) == set(b)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    status = json.loads((runs / "fork" / "status.json").read_text())
    assert status["status"] == "done" and status["steps"] == len(whole["step"]) - 1


def test_fork_starts_at_the_last_shared_leg_end_and_records_it(runs):
    origin = json.loads((runs / "fork" / "forked_from.json").read_text())
    shared = _last_shared_step(runs)
    assert origin["step"] == shared  # the end of the shared cycle is a leg end
    assert origin["source"] == str((runs / "source").resolve())
    assert origin["rows"] == shared + 1
    obs = read_observables(runs / "fork" / "observables.csv")
    assert obs["leg"][shared] != obs["leg"][shared + 1]
    assert not (runs / ".fork.fork-partial").exists()
    assert Run.open(runs / "branch.yaml", runs / "fork", resume=True).forked_from == origin


def test_fork_reads_only_what_the_source_checkpoint_counted(runs, tmp_path):
    table = runs / "source" / "observables.csv"
    text = table.read_text()
    bogus = text.splitlines()[-1].replace("True", "False")
    try:
        table.write_text(text + bogus + "\n" + "0.1,0.2")  # a later row and a torn line
        run = fork(runs / "branch.yaml", tmp_path / "again", runs / "source", at_step=20)
    finally:
        table.write_text(text)
    assert run.forked_from["step"] == 20
    copied = read_observables(tmp_path / "again" / "observables.csv")
    assert len(copied["step"]) == 21 and copied["converged"].all()


def test_at_step_must_be_a_fork_point(runs, tmp_path, capsys):
    out = tmp_path / "f"
    argv = ["run", str(runs / "branch.yaml"), "--out", str(out), "--from", str(runs / "source")]
    assert main(argv + ["--at-step", "3"]) == 2  # no frame, no checkpoint at step 3
    err = capsys.readouterr().err
    # Fork points: shared steps that end a leg or a checkpoint interval (4) and were kept
    # as frames (every 5, the 0.55 density, turning points).
    shared = _last_shared_step(runs)
    legs = read_observables(runs / "source" / "observables.csv")["leg"]
    ends = set(np.flatnonzero(np.diff(legs) != 0)) | {0}
    kept = set(read_frames(runs / "source" / "trajectory.nc")["step"].tolist())
    points = [k for k in range(shared + 1) if k in kept and (k in ends or k % 4 == 0)]
    assert "--at-step" in err and f"allowed: {', '.join(map(str, points))}, got 3" in err
    assert main(argv + ["--at-step", str(shared + 1)]) == 2  # past the shared prefix
    assert not out.exists() and not (tmp_path / ".f.fork-partial").exists()
    assert main(["run", str(runs / "branch.yaml"), "--out", str(out), "--at-step", "0"]) == 2
    assert "needs --from" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("old", "new", "section"),
    [
        ("n_rings: 4", "n_rings: 5", "system"),
        ("alpha: 0.99", "alpha: 0.98", "step"),
        ("every: 5", "every: 4", "output"),
    ],
)
def test_fork_refuses_a_protocol_that_differs_in_a_shared_section(
    runs, tmp_path, capsys, old, new, section
):
    other = tmp_path / "other.yaml"
    other.write_text(BRANCH.replace(old, new))
    argv = ["run", str(other), "--out", str(tmp_path / "f"), "--from", str(runs / "source")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "--from" in err and f"differ in '{section}'" in err
    # only the prepared state can be shared, and only where system and initial agree
    assert ("--at-step 0 starts from it" in err) == (section != "system")
    assert main(argv + ["--at-step", "0"]) == (2 if section == "system" else 0)
    assert not (tmp_path / ".f.fork-partial").exists()


def test_a_fork_at_step_0_takes_its_own_steps_from_the_source_start(runs, tmp_path, capsys):
    """Another step size from the source's prepared state: the fork holds what the new
    protocol run from the start holds (its quench is the same minimization), bit for
    bit, and names the section it differs in."""
    other = tmp_path / "other.yaml"
    other.write_text(BRANCH.replace("alpha: 0.99", "alpha: 0.98"))
    assert main(["run", str(other), "--out", str(tmp_path / "whole")]) == 0
    capsys.readouterr()
    argv = ["run", str(other), "--out", str(tmp_path / "fork"), "--from", str(runs / "source"),
            "--at-step", "0"]
    assert main(argv) == 0
    assert "at step 0 (its prepared state; this protocol differs in step)" in (
        capsys.readouterr().out)
    assert main(["validate", str(other), "--from", str(runs / "source"), "--at-step", "0"]) == 0
    assert ("possible starts: 0. A fork starts at step 0 (its prepared state; this protocol "
            "differs in step)") in capsys.readouterr().out
    origin = json.loads((tmp_path / "fork" / "forked_from.json").read_text())
    assert origin["step"] == 0 and origin["differs_in"] == ["step"]
    forked = read_observables(tmp_path / "fork" / "observables.csv")
    whole = read_observables(tmp_path / "whole" / "observables.csv")
    source = read_observables(runs / "source" / "observables.csv")
    assert forked["rho"][1] != source["rho"][1]  # its own steps: 2 %, not 1 %
    for column in COMPARED:
        np.testing.assert_array_equal(forked[column], whole[column], err_msg=column)
    a, b = read_frames(tmp_path / "fork" / "trajectory.nc"), read_frames(runs / "source" /
                                                                           "trajectory.nc")
    np.testing.assert_array_equal(a["positions"][0], b["positions"][0])
    exact = json.loads((runs / "fork" / "forked_from.json").read_text())
    assert exact["differs_in"] == []


def test_status_tells_a_fork_not_run_yet_from_a_stopped_run(runs, tmp_path, capsys):
    """A fork writes its directory and leaves it to the caller (a sweep runs its forks
    one after another): until it takes a step past the fork it is "forked", not
    "stopped"; one step later, killed, it is stopped."""
    from openmm_rings.io.rundir import run_status

    out = tmp_path / "f"
    fork(runs / "branch.yaml", out, runs / "source", at_step=20)
    assert run_status(out) == "forked"
    assert main(["status", str(out)]) == 0
    line = capsys.readouterr().out
    assert f"{out}: forked, step 20/" in line
    assert f"forked from {(runs / 'source').resolve()} at step 20, not run since" in line
    assert f"--out {out} --resume" in line
    status = json.loads((out / "status.json").read_text())
    (out / "status.json").write_text(json.dumps({**status, "steps": 24}))
    assert run_status(out) == "stopped"


def test_a_fork_at_step_0_may_not_tighten_the_tolerance(runs, tmp_path, capsys):
    other = tmp_path / "other.yaml"
    other.write_text(BRANCH.replace("alpha: 0.99", "alpha: 0.99, ftol: 1.0e-9"))
    argv = ["run", str(other), "--out", str(tmp_path / "f"), "--from", str(runs / "source"),
            "--at-step", "0"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "step.ftol" in err and "must be >= 1e-07" in err and "got 1e-09" in err
    assert not (tmp_path / "f").exists()


def test_fork_needs_a_run_directory(runs, tmp_path, capsys):
    argv = ["run", str(runs / "branch.yaml"), "--out", str(tmp_path / "f"), "--from", str(tmp_path)]
    assert main(argv) == 2
    assert "holds no run" in capsys.readouterr().err


def test_fork_of_the_source_protocol_itself_copies_a_finished_run(runs, tmp_path):
    run = fork(runs / "tiny.yaml", tmp_path / "copy", runs / "source")
    last = read_observables(runs / "source" / "observables.csv")["step"][-1]
    assert run.forked_from["step"] == last
    assert run.execute()["status"] == "done"
    assert load_protocol(runs / "tiny.yaml") == load_protocol(tmp_path / "copy" / "protocol.yaml")


def test_validate_from_lists_the_fork_points_and_writes_nothing(runs, tmp_path, capsys,
                                                                monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["validate", str(runs / "branch.yaml"), "--from", str(runs / "source")]
    assert main(argv) == 0
    out = capsys.readouterr().out
    shared = _last_shared_step(runs)
    total = len(read_observables(runs / "source" / "observables.csv")["step"]) - 1
    assert f"shares {shared} of the {total} steps" in out
    assert f"A fork starts at step {shared}," in out
    assert main(argv + ["--at-step", "3"]) == 2
    assert list(tmp_path.iterdir()) == [] and list(runs.glob(".*fork-partial")) == []


def test_a_fork_into_a_looser_limit_cycle_rule_ends_where_that_rule_stops(tmp_path, capsys):
    """Cycled to max_cycles under a tolerance nothing meets, then forked into one every
    cycle meets: the fork replays the rule on the recorded probes, ends after the block's
    second cycle (the first comparison) and is a finished run whose status records it."""
    strict = TINY.replace(
        "  - repeat: 2\n",
        "  - until: {probes: [0.55], tolerance: 1.0e-300, max_cycles: 3}\n",
    )
    loose = strict.replace("tolerance: 1.0e-300", "tolerance: 10.0")
    (tmp_path / "strict.yaml").write_text(strict)
    (tmp_path / "loose.yaml").write_text(loose)
    assert main(["run", str(tmp_path / "strict.yaml"), "--out", str(tmp_path / "source")]) == 0
    assert main(["run", str(tmp_path / "loose.yaml"), "--out", str(tmp_path / "whole")]) == 0
    capsys.readouterr()
    argv = ["run", str(tmp_path / "loose.yaml"), "--out", str(tmp_path / "fork"),
            "--from", str(tmp_path / "source")]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "the schedule ends there (limit cycle reached after 2 cycles of schedule[1])" in out
    source = json.loads((tmp_path / "source" / "status.json").read_text())
    status = json.loads((tmp_path / "fork" / "status.json").read_text())
    assert source["limit_cycles"] == {"1": -1}
    assert status["status"] == "done" and status["limit_cycles"] == {"1": 2}
    assert status["steps"] < source["steps"]
    forked = read_observables(tmp_path / "fork" / "observables.csv")
    whole = read_observables(tmp_path / "whole" / "observables.csv")
    for column in COMPARED:
        np.testing.assert_array_equal(forked[column], whole[column], err_msg=column)
