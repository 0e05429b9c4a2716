"""benchmarks/gpu_prepare.py: runs and a sweep's runs, stopped at step 0 or at the budget,
packed so that the CPU side resumes them (the sweep's runs as the sweep's own)."""

import runpy
import tarfile
from pathlib import Path

from openmm_rings.io.rundir import read_status
from openmm_rings.sweep import load_sweep, run_task

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "gpu_prepare.py"

def _commands(out):
    """The command lines prepare.log records, one per child run."""
    return [line for line in (out / "prepare.log").read_text().splitlines()
            if line.startswith("$ ")]


def test_prepare_only_stops_each_run_at_step_0_and_the_sweep_resumes_them(
    tmp_path, tiny_sweep_base
):
    base = tiny_sweep_base.replace("repeat: 2", "repeat: 3")  # outlasts the 0.5 s poll
    (tmp_path / "base.yaml").write_text(base)
    (tmp_path / "sweep.yaml").write_text("base: base.yaml\naxes: {seed: [1, 2]}\n")
    (tmp_path / "one.yaml").write_text(base.replace("n_rings: 4,", "n_rings: 4, seed: 7,"))
    script = runpy.run_path(str(SCRIPT))
    runs, out = tmp_path / "runs", tmp_path / "out"
    entries = [f"{tmp_path / 'one.yaml'}={runs / 'one'}",
               f"{tmp_path / 'sweep.yaml'}={runs / 'sweep'}"]
    script["main"](entries + ["--seconds", "600", "--prepare-only", "--out", str(out)])
    sweep = load_sweep(tmp_path / "sweep.yaml")
    directories = [runs / "one"] + [runs / "sweep" / r.name for r in sweep.runs]
    for directory in directories:
        status = read_status(directory)
        assert (directory / "checkpoint.npz").exists() and (directory / ".lock").exists()
        assert status["status"] == "failed" and "SIGTERM" in status["error"]
        assert status["steps"] < status["expected_steps"]  # stopped, soon after step 0
    with tarfile.open(out / "prepared.tar.gz") as archive:
        names = archive.getnames()
    assert {str(d).lstrip("/") for d in directories} <= set(names)
    assert not [n for n in names if n.endswith(".lock")]
    commands = _commands(out)
    assert len(commands) == 3 and not [c for c in commands if "--resume" in c]  # afresh
    # A second call skips them all (their step 0 is there); the sweep's own runner then
    # takes each run directory as its own and finishes it.
    script["main"](entries + ["--seconds", "600", "--prepare-only", "--out", str(out)])
    assert _commands(out) == []
    for run in sweep.runs:
        assert run_task(run.protocol, str(runs / "sweep" / run.name))["status"] == "done"
    # Without --prepare-only a run goes on, resumed, to its end.
    script["main"](entries[:1] + ["--seconds", "600", "--out", str(out)])
    assert read_status(runs / "one")["status"] == "done"
    assert [c.endswith("--resume") for c in _commands(out)] == [True]
