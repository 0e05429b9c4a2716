"""RunDirectory: legs, cycles, frames joined to their rows, density look-ups."""

import shutil

import numpy as np
import pytest
import yaml

from openmm_rings import io
from openmm_rings.errors import ParameterError
from openmm_rings.results import RunAnalysis, RunDirectory


@pytest.fixture(scope="module")
def run(cyclic_run):
    return RunDirectory(cyclic_run)


def test_legs_alternate_and_cycles_are_complete(run, synthetic):
    directions = [leg.direction for leg in run.legs]
    assert directions == [1, -1] * 4
    assert [leg.cycle for leg in run.legs] == [1, 1, 2, 2, 3, 3, 4, 4]
    assert [entry[0] for entry in run.complete_cycles] == [1, 2, 3, 4]
    # Every leg starts from the previous leg's last row.
    for before, after in zip(run.legs[:-1], run.legs[1:], strict=True):
        assert after.rows[0] == before.turning_row
    rho = run.observables["rho"]
    for leg in run.legs:
        target = synthetic.J_T if leg.direction == 1 else synthetic.J_M
        assert rho[leg.turning_row] == pytest.approx(synthetic.density(target), rel=1e-14)


def test_alpha_comes_from_the_protocol(run):
    assert run.alpha == 0.99
    assert run.density_tolerance == pytest.approx(-np.log(0.99), rel=1e-14)


def test_rings_come_from_the_checkpoint(run, synthetic):
    assert run.n_rings == synthetic.N_RINGS
    assert run.ring_index.shape == (synthetic.N_MONOMERS,)
    assert np.all(run.ring_K == 30.0)


def test_frames_join_their_observables_rows(run):
    frames = run.frames
    assert run.n_frames > 0
    obs = run.observables
    # The join is by step; each frame's density and cycle are its row's.
    assert np.array_equal(obs["step"][frames["row"]], frames["step"])
    np.testing.assert_array_equal(frames["rho"], obs["rho"][frames["row"]])
    np.testing.assert_allclose(frames["box_length"], obs["L"][frames["row"]], rtol=1e-15)
    assert frames["direction"][0] == 0 and frames["step"][0] == 0


def test_turning_frames_are_the_last_step_of_every_leg(run):
    turning = run.turning_frames()
    assert len(turning) == len(run.legs)
    rows = run.frames["row"][np.searchsorted(run.frames["frame"], turning)]
    assert list(rows) == [leg.turning_row for leg in run.legs]
    assert len(run.turning_frames(1)) == 4 and len(run.turning_frames(-1)) == 4
    assert run.turning_densities(1) == pytest.approx([run.observables["rho"][rows[0]]], rel=1e-14)
    tops = run.turning_points(1, rho=run.turning_densities(1)[0])
    assert [(frame, leg.cycle) for frame, leg in tops] == list(
        zip(run.turning_frames(1), [1, 2, 3, 4], strict=True)
    )
    assert run.turning_points(-1, rho=run.turning_densities(1)[0]) == []


def test_frames_at_density_one_per_leg(run, synthetic):
    rho = synthetic.density(synthetic.J_T - 2)
    hits = run.frames_at_density(rho)
    assert [leg.number for _, leg in hits] == [leg.number for leg in run.legs]
    for frame, _ in hits:
        assert run.frame_info(frame)["rho"] == pytest.approx(rho, rel=1e-14)
    assert [leg.direction for _, leg in run.frames_at_density(rho, direction=-1)] == [-1] * 4
    # Half a grid step away still matches; a full step does not.
    assert len(run.frames_at_density(rho * 0.99**-0.9)) == 8
    assert run.frames_at_density(synthetic.density(synthetic.J_T - 4)) == []


def test_positions_are_exact_float64(run, synthetic):
    frame = run.turning_frames(1)[-1]
    expected = synthetic.configuration(synthetic.length(synthetic.J_T), synthetic.ASPECT_UP)
    np.testing.assert_array_equal(run.positions(frame), expected)
    assert run.has_precise_positions


def test_not_a_run_directory(tmp_path):
    with pytest.raises(ParameterError) as err:
        RunDirectory(tmp_path)
    assert err.value.field == "RUN_DIR"
    with pytest.raises(ParameterError):
        RunDirectory(tmp_path / "missing")


def test_the_last_leg_of_a_running_run_has_not_ended(tmp_path, synthetic):
    directory = synthetic.write_run(tmp_path / "running", n_cycles=2)
    (directory / "status.json").write_text('{"status": "running"}')
    table = directory / "observables.csv"
    lines = table.read_text().splitlines(keepends=True)
    table.write_text("".join(lines[:-3]))  # three steps short of the last target
    run = RunDirectory(directory)
    assert [leg.complete for leg in run.legs] == [True, True, True, False]
    assert [entry[0] for entry in run.complete_cycles] == [1]
    assert len(run.turning_frames()) == 3
    assert run.turning_frame(run.legs[-1]) is None
    # The trajectory's last frame (the final turning point) has no row yet: dropped.
    assert run.frames["step"].max() == run.observables["step"].max() - 1
    analysis = RunAnalysis(run, grid=120)
    assert [row["cycle"] for row in analysis.cycle_rows] == [1]
    assert any("has not ended" in note for note in analysis.notes)


def test_leg_targets_follow_the_schedule(run, synthetic):
    expected = [synthetic.density(synthetic.J_T), synthetic.density(synthetic.J_M)] * 4
    assert run.leg_targets == pytest.approx(expected, rel=1e-14)


def test_leg_targets_read_repeat_blocks_once(tmp_path, cyclic_run):
    copy = tmp_path / "run"
    shutil.copytree(cyclic_run, copy)
    protocol = yaml.safe_load((copy / "protocol.yaml").read_text())
    protocol["schedule"] = [
        {"until": {"probes": [0.1], "max_cycles": 3}, "legs": [{"to": 0.125}, {"to": 0.09}]},
        {"to": 0.15},
        {"repeat": 2, "legs": [{"to": 0.11}, {"to": 0.09}]},
    ]
    (copy / "protocol.yaml").write_text(yaml.safe_dump(protocol))
    assert RunDirectory(copy).leg_targets == [0.125, 0.09, 0.15, 0.11, 0.09]


def test_a_running_run_is_read_as_of_its_checkpoint(cyclic_run, tmp_path):
    # A run still going has rows and frames past its last checkpoint; they are not read.
    copy = tmp_path / "running"
    shutil.copytree(cyclic_run, copy)
    whole = RunDirectory(cyclic_run)
    arrays, meta = io.load_checkpoint(copy / "checkpoint.npz")
    rows = whole.n_rows // 2
    frames = int(np.searchsorted(whole.frames["step"], rows))  # frames of steps < rows
    io.save_checkpoint(copy / "checkpoint.npz", arrays, {**meta, "rows": rows, "frames": frames})
    with open(copy / "observables.csv", "a") as handle:
        handle.write("1,2,3")  # a torn line past the checkpoint too
    running = RunDirectory(copy)
    assert running.n_rows == rows
    np.testing.assert_array_equal(running.observables["P"], whole.observables["P"][:rows])
    assert running.n_frames == frames and running.frames["step"].max() < rows
    np.testing.assert_array_equal(running.positions(frames - 1), whole.positions(frames - 1))
