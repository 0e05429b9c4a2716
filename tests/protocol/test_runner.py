"""The protocol runner end to end: outputs, resume after SIGKILL, bad input."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import mdtraj
import numpy as np
import pytest
import yaml

from openmm_rings.cli import main
from openmm_rings.io import is_locked, read_frames, read_gsd_frames, read_observables, run_lock
from openmm_rings.protocol import Run, load_protocol
from openmm_rings.protocol.observe import COLUMNS

COMPARED = [c for c in COLUMNS if c != "wall_s"]


@pytest.fixture
def finished_run(tiny_protocol, tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(tiny_protocol), "--out", str(out)]) == 0
    return out


def test_run_directory_contents(finished_run, tiny_protocol):
    obs = read_observables(finished_run / "observables.csv")
    status = json.loads((finished_run / "status.json").read_text())
    assert status["status"] == "done" and status["unconverged_steps"] == 0
    assert list(obs) == list(COLUMNS)
    assert np.array_equal(obs["step"], np.arange(status["steps"] + 1))
    assert obs["converged"].all() and (obs["fnorm"] < 1e-7).all()
    stored = yaml.safe_load((finished_run / "protocol.yaml").read_text())
    assert stored == load_protocol(tiny_protocol)
    assert stored["step"]["minimizer"]["method"] == "fire"
    # Legs end exactly on their targets; cycles count compressions.
    turning = obs["rho"][np.flatnonzero(np.diff(obs["leg"]) != 0)]
    np.testing.assert_allclose(turning, [0.6, 0.5, 0.6, 0.5], rtol=1e-12)
    assert obs["rho"][-1] == pytest.approx(0.6, rel=1e-12)
    assert obs["cycle"].max() == 3
    prepared = json.loads((finished_run / "equilibration.json").read_text())
    assert prepared["duration"] == pytest.approx(1.0) and prepared["steps"] == 200
    assert prepared["reached"] and prepared["platform"] == "Reference"  # step.platform
    assert prepared["center_rms"] > 0 and prepared["ring_diameter"] > 0


def test_preparation_runs_until_the_rings_have_travelled(tiny_protocol, tmp_path, capsys):
    """initial.center_travel: the dynamics go on an interval at a time until the ring
    centres have moved that far (rms, in ring diameters), and the record says so."""
    text = tiny_protocol.read_text().replace(
        "initial: {equilibration_time: 1.0,",
        "initial: {equilibration_time: 1.0, center_travel: 0.05, friction: 0.2,")
    text = text.replace("  - repeat: 2\n    legs: [{to: 0.5}, {to: 0.6}]\n", "")
    assert "repeat" not in text
    out = tmp_path / "travel"
    assert main(["run", str(_bad(tmp_path, text)), "--out", str(out)]) == 0
    prepared = json.loads((out / "equilibration.json").read_text())
    assert prepared["reached"] and prepared["center_travel"] == 0.05
    assert prepared["center_rms"] >= 0.05 * prepared["ring_diameter"]
    assert prepared["steps"] % 200 == 0
    assert "equilibration:" in capsys.readouterr().err


def test_an_equilibration_stopped_mid_way_resumes_from_its_last_segment(
    tiny_protocol, tmp_path, monkeypatch, capsys, stop_equilibration_at
):
    """A long preparation (hours at 100 rings on a CPU) stores its Langevin state at
    each segment's end; --resume goes on from there, and the run it makes is the
    uninterrupted one's, bit for bit; the stored state goes once step 0 is checkpointed."""
    from openmm_rings import dynamics, io
    from openmm_rings.cli import _run_line
    from openmm_rings.protocol.run_files import RunFiles

    monkeypatch.setattr(dynamics, "SEGMENT_STEPS", 400)  # two intervals of 200 steps
    text = tiny_protocol.read_text().replace(
        "initial: {equilibration_time: 1.0,",
        "initial: {equilibration_time: 1.0, center_travel: 100.0, max_equilibration_time:"
        " 5.0,")
    text = text.replace("  - repeat: 2\n    legs: [{to: 0.5}, {to: 0.6}]\n", "")
    protocol = _bad(tmp_path, text)
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    assert main(["run", str(protocol), "--out", str(whole)]) == 0
    with stop_equilibration_at(3.0) as moved:
        assert main(["run", str(protocol), "--out", str(cut)]) == 130
    assert (cut / "equilibration_checkpoint.npz").exists()
    assert not (cut / "checkpoint.npz").exists()
    capsys.readouterr()
    assert main(["status", str(cut)]) == 0
    assert capsys.readouterr().out.endswith(
        f"equilibration checkpoint at 2 tau (400 steps), ring centres moved {moved[2]:.2f} "
        f"ring diameters (of the 100 asked); resume: openmm-rings run {cut / 'protocol.yaml'} "
        f"--out {cut} --resume\n")
    # as the first version of this file stored it: no segment length, diameter, travel or
    # platform history (the steps before it are credited to the platform it names)
    arrays, meta = io.load_checkpoint(cut / "equilibration_checkpoint.npz")
    assert meta["platform_steps"] == {meta["dynamics_platform"]: 400}
    io.save_checkpoint(cut / "equilibration_checkpoint.npz", arrays,
                       {k: v for k, v in meta.items() if k not in (
                           "segment_steps", "ring_diameter", "travel", "platform_steps")})
    assert main(["status", str(cut)]) == 0
    assert ("failed before step 0 (interrupted by SIGTERM), equilibration checkpoint at 2 tau "
            "(400 steps); resume") in capsys.readouterr().out
    seen = []

    def watching(duration, travel):
        seen.append(json.loads((cut / "status.json").read_text())["status"])
        seen.append(_run_line(cut)[1])

    with monkeypatch.context() as patch:
        patch.setattr(RunFiles, "_equilibration_progress", staticmethod(watching))
        assert main(["run", str(protocol), "--out", str(cut), "--resume"]) == 0
    # 3, 4 and 5 tau: running, not the failure it resumes
    assert seen[::2] == ["running"] * 3
    assert seen[1] == f"{cut}: running, preparing the initial state, equilibration checkpoint at "\
        "2 tau (400 steps)"
    assert "the equilibration resumes from 2 tau (400 steps)" in capsys.readouterr().out
    assert not (cut / "equilibration_checkpoint.npz").exists()
    prepared = [json.loads((d / "equilibration.json").read_text()) for d in (whole, cut)]
    assert prepared[0]["steps"] == prepared[1]["steps"] == 1000
    assert prepared[0]["center_rms"] == prepared[1]["center_rms"]
    assert prepared[1]["platform_steps"] == {prepared[1]["platform"]: 1000}
    frames = [read_frames(d / "trajectory.nc") for d in (whole, cut)]
    assert np.array_equal(frames[0]["positions"], frames[1]["positions"])


def _stopped_equilibrating(protocol, out, at_tau, monkeypatch):
    """Run ``protocol`` into ``out`` and stop it (SIGTERM) when the dynamics reach
    ``at_tau``."""
    from openmm_rings.protocol.run_files import RunFiles

    def stop(duration, travel):
        if duration == pytest.approx(at_tau):
            raise KeyboardInterrupt("SIGTERM")

    with monkeypatch.context() as patch:
        patch.setattr(RunFiles, "_equilibration_progress", staticmethod(stop))
        argv = ["run", str(protocol), "--out", str(out)]
        assert main(argv + (["--resume"] if (out / "protocol.yaml").exists() else [])) == 130


def test_an_upgraded_resume_of_an_equilibration_can_stop_and_resume_again(
    tiny_protocol, tmp_path, monkeypatch
):
    """A resume that adds a field at its default rewrites protocol.yaml; the stored
    equilibration state is re-stamped first, so a second stop and resume go on from it,
    to the uninterrupted run's state. A state of another protocol is refused, naming it."""
    from openmm_rings import dynamics, io
    from openmm_rings.protocol.prepare import protocol_hash

    monkeypatch.setattr(dynamics, "SEGMENT_STEPS", 400)
    text = tiny_protocol.read_text().replace(
        "initial: {equilibration_time: 1.0,",
        "initial: {equilibration_time: 1.0, center_travel: 100.0, max_equilibration_time:"
        " 7.0,")
    protocol = _bad(tmp_path, text.replace("  - repeat: 2\n    legs: [{to: 0.5}, {to: 0.6}]\n",
                                           ""))
    whole, out = tmp_path / "whole", tmp_path / "out"
    assert main(["run", str(protocol), "--out", str(whole)]) == 0
    _stopped_equilibrating(protocol, out, 3.0, monkeypatch)  # stored at 2 tau
    stored = yaml.safe_load((out / "protocol.yaml").read_text())
    stored["step"]["minimizer"].pop("max_solves")  # as a version without the field wrote it
    (out / "protocol.yaml").write_text(yaml.safe_dump(stored, sort_keys=False))
    state = out / "equilibration_checkpoint.npz"
    arrays, meta = io.load_checkpoint(state)
    io.save_checkpoint(state, arrays, dict(meta, protocol_sha256=protocol_hash(stored)))
    _stopped_equilibrating(protocol, out, 3.0, monkeypatch)  # the upgrade, stopped again
    assert io.load_checkpoint(state)[1]["protocol_sha256"] != protocol_hash(stored)
    assert main(["run", str(protocol), "--out", str(out), "--resume"]) == 0
    frames = [read_frames(d / "trajectory.nc") for d in (whole, out)]
    assert np.array_equal(frames[0]["positions"], frames[1]["positions"])
    assert not state.exists()

    other = tmp_path / "other"
    _stopped_equilibrating(protocol, other, 3.0, monkeypatch)
    arrays, meta = io.load_checkpoint(other / "equilibration_checkpoint.npz")
    io.save_checkpoint(other / "equilibration_checkpoint.npz", arrays,
                       dict(meta, protocol_sha256="0" * 64))
    assert main(["run", str(protocol), "--out", str(other), "--resume"]) == 2


def test_an_equilibration_state_left_behind_after_step_0_is_removed(finished_run,
                                                                   tiny_protocol):
    """Stopped between the step-0 checkpoint and the removal of the equilibration state:
    the next resume (which restores the checkpoint) removes it."""
    from openmm_rings import io

    leftover = finished_run / "equilibration_checkpoint.npz"
    io.save_checkpoint(leftover, {"positions": np.zeros((1, 3))}, {"steps": 0})
    status = json.loads((finished_run / "status.json").read_text())
    (finished_run / "status.json").write_text(json.dumps(dict(status, status="failed")))
    assert main(["run", str(tiny_protocol), "--out", str(finished_run), "--resume"]) == 0
    assert not leftover.exists()


def test_trajectory_opens_with_mdtraj_and_matches_observables(finished_run):
    traj = mdtraj.load(str(finished_run / "trajectory.nc"), top=str(finished_run / "topology.psf"))
    frames = read_frames(finished_run / "trajectory.nc")
    obs = read_observables(finished_run / "observables.csv")
    assert traj.n_atoms == 48 and traj.topology.n_bonds == 48 and traj.topology.n_residues == 4
    assert traj.n_frames == len(frames["step"])
    steps = frames["step"]
    assert steps[0] == 0 and steps[-1] == obs["step"][-1]
    ends = obs["step"][np.flatnonzero(np.diff(obs["leg"]) != 0)]
    assert set(ends) <= set(steps)
    assert {s for s in obs["step"] if s % 5 == 0} <= set(steps)
    np.testing.assert_allclose(frames["density"], obs["rho"][steps], rtol=1e-15)
    np.testing.assert_allclose(traj.unitcell_lengths[:, 0], obs["L"][steps], rtol=1e-6)
    np.testing.assert_allclose(traj.xyz, frames["positions"], atol=1e-5 * obs["L"].max())
    assert np.all(frames["positions"][:, :, 2] == 0.0)


def test_viewer_trajectory_holds_the_netcdf_frames_with_bonds(finished_run):
    """trajectory.gsd: the frames of trajectory.nc, in reduced units, with every bond."""
    gsd = read_gsd_frames(finished_run / "trajectory.gsd")
    frames = read_frames(finished_run / "trajectory.nc")
    np.testing.assert_array_equal(gsd["timestep"], frames["step"])
    np.testing.assert_array_equal(gsd["box_length"], frames["box_length"])
    np.testing.assert_array_equal(gsd["density"], frames["density"])
    L = frames["box_length"][:, None, None]
    d = gsd["positions"][:, :, :2] + L / 2 - frames["positions"][:, :, :2]
    d -= L * np.round(d / L)
    assert np.abs(d).max() < 1e-5 * L.max()
    assert np.all(gsd["positions"][:, :, 2] == 0.0)
    ovito_io = pytest.importorskip("ovito.io")
    pipeline = ovito_io.import_file(str(finished_run / "trajectory.gsd"))
    assert pipeline.num_frames == len(frames["step"])
    last = pipeline.compute(pipeline.num_frames - 1)
    assert last.particles.bonds.count == 48
    assert last.cell[0, 0] == pytest.approx(frames["box_length"][-1], rel=1e-6)


def test_pressure_is_tiny_before_jamming_and_rises_after(finished_run):
    """Before jamming P is the residue of |F| < 1e-7 (~ ftol b / L^2 here), then it rises."""
    obs = read_observables(finished_run / "observables.csv")
    first = obs["leg"] == 0
    jammed = obs["P"] > 1e-6
    assert jammed[first].any() and not jammed[first][0]
    onset = np.argmax(jammed & first)
    assert np.all(np.abs(obs["P"][:onset]) < 1e-7)
    assert np.all(np.diff(obs["P"][onset : np.flatnonzero(first)[-1] + 1]) > 0)


@pytest.mark.parametrize(
    "signum", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT], ids=["SIGKILL", "SIGTERM", "SIGINT"]
)
def test_killed_run_resumes_to_identical_outputs(tiny_protocol, tmp_path, finished_run, signum):
    for attempt in range(5):  # on a loaded machine the run may end before the signal lands
        out = tmp_path / f"killed{attempt}"
        command = [
            sys.executable,
            "-m",
            "openmm_rings.cli",
            "run",
            str(tiny_protocol),
            "--out",
            str(out),
        ]
        process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
        table = out / "observables.csv"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            # Past the first checkpoint (step 4), with most of the 53 steps still to go: a
            # tiny step takes milliseconds, so waiting for many rows races the run's end.
            if table.exists() and table.read_text().count("\n") > 6:
                break
            time.sleep(0.005)
        os.kill(process.pid, signum)
        _, stderr = process.communicate()
        killed_rows = table.read_text().count("\n") - 1
        if killed_rows < 54:
            break
    assert 0 < killed_rows < 54, "every run of five ended before its signal"
    status = json.loads((out / "status.json").read_text())
    if signum != signal.SIGKILL:
        # A batch scheduler's SIGTERM, or Ctrl-C: exit 130, the status says why and at
        # which step, the message says how to go on.
        name = signal.Signals(signum).name
        assert process.returncode == 130
        assert status["status"] == "failed" and status["error"] == f"interrupted by {name}"
        assert killed_rows - 1 <= status["steps"] <= killed_rows + 1
        assert f"interrupted by {name}" in stderr and "--resume" in stderr
    else:
        assert process.returncode == -signal.SIGKILL and status["status"] == "running"
    assert subprocess.run(command + ["--resume"], stderr=subprocess.DEVNULL).returncode == 0
    resumed = read_observables(table)
    reference = read_observables(finished_run / "observables.csv")
    for column in COMPARED:
        np.testing.assert_array_equal(resumed[column], reference[column], err_msg=column)
    a, b = read_frames(out / "trajectory.nc"), read_frames(finished_run / "trajectory.nc")
    assert set(a) == set(b)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    a, b = (read_gsd_frames(d / "trajectory.gsd") for d in (out, finished_run))
    assert set(a) == set(b)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=f"trajectory.gsd {key}")


def test_resume_of_a_finished_run_does_nothing(finished_run, tiny_protocol, capsys):
    before = (finished_run / "observables.csv").read_bytes()
    assert main(["run", str(tiny_protocol), "--out", str(finished_run), "--resume"]) == 0
    assert "already complete" in capsys.readouterr().out
    assert (finished_run / "observables.csv").read_bytes() == before


def _bad(tmp_path, text):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda t: t.replace("alpha: 0.99", "alpha: 1.5"), "step.alpha"),
        (lambda t: t.replace("alpha: 0.99", "alpha: fast"), "step.alpha"),
        (lambda t: t.replace("name: tiny", "name: tiny\ncolour: red"), "colour"),
        (lambda t: t.replace("- to: 0.60", "- to: 0.60\n  - to: 0.60"), "schedule[1]"),
        (lambda t: t.replace("mean_monomers: 12", "mean_monomers: 4"), "system.mean_monomers"),
        (lambda t: t.replace("n_rings: 4", "n_rings: four"), "system.n_rings"),
        (
            lambda t: t.replace(
                "platform: Reference", "platform: Reference, minimizer: {method: bfgs}"
            ),
            "step.minimizer.method",
        ),
        (
            lambda t: t.replace(
                "platform: Reference", "platform: Reference, minimizer: {dt_mx: 1.0}"
            ),
            "step.minimizer.dt_mx",
        ),
        (
            lambda t: t.replace(
                "platform: Reference", "platform: Reference, minimizer: {polish: lbfgs}"
            ),
            "step.minimizer.polish",
        ),
        (
            lambda t: t.replace(
                "platform: Reference", "platform: Reference, minimizer: {switch: soon}"
            ),
            "step.minimizer.switch",
        ),
        (lambda t: t.replace("initial: {", "initial: {density: 5.0, "), "initial.density"),
        (lambda t: t.replace("initial: {", "initial: {center_travel: -1, "),
         "initial.center_travel"),
        (lambda t: t.replace("equilibration_time: 1.0", "equilibration_time: 0.0, "
                             "center_travel: 1.0"), "initial.equilibration_time"),
    ],
)
def test_bad_input_exits_2_naming_the_field_and_writes_nothing(
    tiny_protocol, tmp_path, capsys, edit, field
):
    bad = _bad(tmp_path, edit(tiny_protocol.read_text()))
    out = tmp_path / "never"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    assert field in capsys.readouterr().err
    assert not out.exists()
    assert main(["validate", str(bad)]) == 2


def test_existing_directory_needs_resume(finished_run, tiny_protocol, capsys):
    assert main(["run", str(tiny_protocol), "--out", str(finished_run)]) == 2
    assert "--resume" in capsys.readouterr().err


def test_resume_with_another_protocol_is_refused(finished_run, tiny_protocol, tmp_path, capsys):
    other = _bad(tmp_path, tiny_protocol.read_text().replace("to: 0.5}", "to: 0.52}"))
    assert main(["run", str(other), "--out", str(finished_run), "--resume"]) == 2
    assert "differs" in capsys.readouterr().err


def test_validate_reports_steps(tiny_protocol, capsys):
    assert main(["validate", str(tiny_protocol)]) == 0
    assert "at most 53 steps" in capsys.readouterr().out


def test_run_object_counts_steps(tiny_protocol, tmp_path):
    run = Run(load_protocol(tiny_protocol), tmp_path / "x")
    assert run.total_steps == 53 and not (tmp_path / "x").exists()


def test_a_second_process_cannot_run_in_a_locked_directory(tiny_protocol, tmp_path, capsys):
    out = tmp_path / "locked"
    with run_lock(out):  # another open of the lock file: as good as another process
        assert is_locked(out)
        assert main(["run", str(tiny_protocol), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "being run by another process" in err
    assert [p.name for p in out.iterdir()] == [".lock"]  # nothing else was written
    assert not is_locked(out)


def test_status_tells_running_stopped_and_done_apart(finished_run, tmp_path, capsys):
    assert main(["status", str(finished_run)]) == 0
    assert f"{finished_run}: done, step 53/53, cycle 3" in capsys.readouterr().out
    # status.json says running but nobody holds the lock: a killed run.
    stopped = tmp_path / "stopped"
    shutil.copytree(finished_run, stopped)
    status = json.loads((stopped / "status.json").read_text())
    (stopped / "status.json").write_text(json.dumps({**status, "status": "running"}))
    assert main(["status", str(stopped)]) == 0
    out = capsys.readouterr().out
    resume = f"openmm-rings run {stopped}/protocol.yaml --out {stopped} --resume"
    assert f"{stopped}: stopped" in out and resume in out
    with run_lock(stopped):
        assert main(["status", str(stopped)]) == 0
        assert f"{stopped}: running" in capsys.readouterr().out
    # The printed command resumes it (the stored protocol is its own protocol file).
    assert main(resume.split()[1:]) == 0
    assert main(["status", str(stopped), str(tmp_path)]) == 2
    captured = capsys.readouterr()
    assert f"{stopped}: done" in captured.out and "not a run or sweep directory" in captured.err


def test_status_of_a_sweep_directory_lists_every_run(finished_run, tmp_path, capsys):
    sweep = tmp_path / "sweep"
    sweep.mkdir()
    names = ["seed-1", "seed-2", "seed-3"]
    (sweep / "sweep.yaml").write_text(yaml.safe_dump(
        {"name": "s", "axes": ["seed"],
         "runs": [{"name": n, "parameters": {"seed": i}} for i, n in enumerate(names, 1)]}))
    shutil.copytree(finished_run, sweep / "seed-1")
    shutil.copytree(finished_run, sweep / "seed-2")
    status = json.loads((sweep / "seed-2" / "status.json").read_text())
    (sweep / "seed-2" / "status.json").write_text(json.dumps({**status, "status": "running"}))
    assert main(["status", str(sweep)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"{sweep / 'seed-1'}: done, step 53/53")
    assert lines[1].startswith(f"{sweep / 'seed-2'}: stopped")
    assert f"--out {sweep / 'seed-2'} --resume" in lines[1]
    assert lines[2] == f"{sweep / 'seed-3'}: not started"
    assert lines[3] == f"{sweep}: sweep of 3 runs: 1 done, 1 stopped, 1 not started"


def test_status_tells_how_far_an_until_block_is_from_its_limit_cycle(
    tiny_protocol, tmp_path, capsys, monkeypatch
):
    """Stopped inside an until block, status gives the probe changes of the completed
    cycles, how many in a row are quiet and how many the rule needs; once the run is done
    it gives the cycle at which the limit cycle was reached."""
    import openmm_rings.protocol.runner as runner

    protocol = yaml.safe_load(tiny_protocol.read_text())
    protocol["schedule"] = [{
        "until": {"probes": [0.55], "tolerance": 1.0, "consecutive": 2, "max_cycles": 5},
        "legs": [{"to": 0.6}, {"to": 0.5}],
    }]
    path = tmp_path / "until.yaml"
    path.write_text(yaml.safe_dump(protocol))
    step, calls = runner.quasistatic_step, []

    def failing(*args, **kwargs):
        calls.append(1)
        if len(calls) == 50:  # in cycle 3's compression (cycles 1-2 are steps 1-43)
            raise RuntimeError("stopped")
        return step(*args, **kwargs)

    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        patch.setattr(runner, "quasistatic_step", failing)
        with pytest.raises(RuntimeError):
            main(["run", str(path), "--out", str(out)])
    capsys.readouterr()
    assert main(["status", str(out)]) == 0
    line = capsys.readouterr().out
    assert "block 1: largest probe change into its cycles 2 " in line
    assert "; 1 in a row below 1.0e+00 (2 needed)" in line
    assert main(["run", str(path), "--out", str(out), "--resume"]) == 0
    capsys.readouterr()
    assert main(["status", str(out)]) == 0
    line = capsys.readouterr().out
    assert "block 1: limit cycle reached on its cycle 3" in line and "probe change" not in line


def test_a_run_stopped_during_equilibration_starts_afresh_on_resume(
    tiny_protocol, tmp_path, finished_run, monkeypatch
):
    import openmm_rings.protocol.runner as runner

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt("SIGTERM")

    out = tmp_path / "early"
    with monkeypatch.context() as patch:
        patch.setattr(runner, "equilibrate", interrupted)
        assert main(["run", str(tiny_protocol), "--out", str(out)]) == 130
    assert not (out / "observables.csv").exists() and not (out / "checkpoint.npz").exists()
    assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 0
    resumed = read_observables(out / "observables.csv")
    reference = read_observables(finished_run / "observables.csv")
    for column in COMPARED:
        np.testing.assert_array_equal(resumed[column], reference[column], err_msg=column)


def test_jamming_frames_keep_the_frame_of_each_crossing_compression_step(tmp_path):
    """``output.jamming_frames``: with no other frames asked for, the trajectory holds the
    start, each leg's end and exactly the compression steps whose P crosses 1e-6 from at
    or below it (read from observables.csv independently)."""
    from .conftest import TINY

    path = tmp_path / "jam.yaml"
    path.write_text(TINY.replace("{every: 5, densities: [0.55], checkpoint_every: 4}",
                                 "{every: 0, turning_points: false, jamming_frames: true,"
                                 " checkpoint_every: 4}"))
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out)]) == 0
    table = read_observables(out / "observables.csv")
    p, direction = np.asarray(table["P"]), np.asarray(table["direction"])
    crossing = [int(s) for s, a, b, d in zip(table["step"][1:], p[:-1], p[1:], direction[1:],
                                              strict=True) if d == 1 and a <= 1e-6 < b]
    assert len(crossing) >= 2  # the first compression and a later one
    frames = read_frames(out / "trajectory.nc")
    assert sorted(int(s) for s in frames["step"]) == [0] + crossing
