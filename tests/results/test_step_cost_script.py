"""docs/reproduction/minimizer/step_cost.py: two runs on the same boxes, step by step."""

import csv
import runpy
from pathlib import Path

import pytest

SCRIPT = (Path(__file__).resolve().parents[2] / "docs" / "reproduction" / "minimizer"
          / "step_cost.py")
HEADER = ["step", "leg", "rho", "P", "E", "Z", "converged", "iterations", "newton_solves",
          "wall_s"]


def write_run(path, steps):
    """A run directory with an observables row per ``(step, leg, rho, E, Z, converged,
    iterations, solves, wall)``; E is per monomer, as ``observables.csv`` records it."""
    path.mkdir()
    with open(path / "observables.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(HEADER)
        for step, leg, rho, energy, z, converged, iterations, solves, wall in steps:
            writer.writerow([step, leg, rho, 1e-9, energy, z, converged, iterations, solves,
                             wall])
    return path


def test_the_steps_both_runs_took_side_by_side(tmp_path, capsys):
    fire = write_run(tmp_path / "fire", [
        (0, 0, 0.08, 5.0, 0.0, True, 0, 0, 0.0),
        (1, 0, 0.081, 5.64, 1.0, True, 2000, 0, 40.0),
        (2, 0, 0.082, 5.0, 2.0, False, 9000, 0, 90.0),
        (3, 0, 0.083, 5.0, 2.0, True, 100, 0, 1.0)])      # the other run stops at step 2
    default = write_run(tmp_path / "default", [
        (0, 0, 0.08, 5.0, 0.0, True, 0, 0, 0.0),
        (1, 0, 0.081, 5.0, 1.0, True, 0, 4, 2.0),
        (2, 0, 0.082, 5.0, 1.5, True, 0, 30, 3.0)])
    out = tmp_path / "cost.csv"
    main = runpy.run_path(str(SCRIPT))["main"]
    main(["--pair", "M0", str(fire), str(default), "--out", str(out),
          "--figure", str(tmp_path / "cost.png")])
    rows = list(csv.DictReader(open(out)))
    assert [int(r["step"]) for r in rows] == [1, 2]
    one, two = rows
    assert int(one["fire_iterations"]) == 2000 and int(one["default_solves"]) == 4
    assert float(one["iterations_per_solve"]) == 500.0 and float(one["wall_ratio"]) == 20.0
    assert float(one["fire_ms_per_iteration"]) == pytest.approx(20.0)
    assert float(one["dE_per_monomer"]) == pytest.approx(0.64)     # not divided again
    assert two["fire_converged"] == "False" and two["default_converged"] == "True"
    assert float(two["fire_Z"]) - float(two["default_Z"]) == 0.5
    printed = capsys.readouterr().out
    assert "M0: steps 1-2, 11000 FIRE iterations (1 unconverged) in 130 s" in printed
    assert "against 34 solves in 5 s (26x); same Z on 1 of 2 steps" in printed
    assert (tmp_path / "cost.png").read_bytes().startswith(b"\x89PNG")


def test_runs_on_other_boxes_are_refused(tmp_path, capsys):
    fire = write_run(tmp_path / "fire", [(1, 0, 0.081, 5.0, 1.0, True, 10, 0, 1.0),
                                         (2, 0, 0.082, 5.0, 1.0, True, 10, 0, 1.0)])
    other = write_run(tmp_path / "other", [(1, 0, 0.0811, 5.0, 1.0, True, 0, 4, 1.0),
                                           (2, 0, 0.082, 5.0, 1.0, True, 0, 4, 1.0)])
    main = runpy.run_path(str(SCRIPT))["main"]
    with pytest.raises(SystemExit) as stop:
        main(["--pair", "K30", str(fire), str(other), "--out", str(tmp_path / "x.csv")])
    assert stop.value.code == 2
    assert "K30: step 1 is at rho 0.081 in one run and 0.0811" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()


# the default step's run through three boxes, beside a FIRE run whose last step is at
# another density: lower (capped at its end density) or higher (not the same box)
THREE_BOXES = [(1, 0, 0.081, 5.0, 1.0, True, 0, 4, 1.0),
               (2, 0, 0.082, 5.0, 1.0, True, 0, 4, 1.0),
               (3, 0, 0.083, 5.0, 1.0, True, 0, 4, 1.0)]


def test_a_last_step_capped_at_the_end_density_is_left_out(tmp_path, capsys):
    fire = write_run(tmp_path / "fire", [
        (1, 0, 0.081, 5.0, 1.0, True, 10, 0, 1.0),
        (2, 0, 0.0815, 5.0, 1.0, True, 10, 0, 1.0)])     # capped at its end density
    default = write_run(tmp_path / "default", THREE_BOXES)
    out = tmp_path / "cost.csv"
    main = runpy.run_path(str(SCRIPT))["main"]
    main(["--pair", "K30", str(fire), str(default), "--out", str(out)])
    assert [int(r["step"]) for r in csv.DictReader(open(out))] == [1]
    assert "K30: step 2 left out, the last of one run" in capsys.readouterr().out


def test_a_last_step_past_the_other_runs_box_is_refused(tmp_path, capsys):
    fire = write_run(tmp_path / "fire", [
        (1, 0, 0.081, 5.0, 1.0, True, 10, 0, 1.0),
        (2, 0, 0.0825, 5.0, 1.0, True, 10, 0, 1.0)])     # denser than the other: no cap
    default = write_run(tmp_path / "default", THREE_BOXES)
    main = runpy.run_path(str(SCRIPT))["main"]
    with pytest.raises(SystemExit) as stop:
        main(["--pair", "P30", str(fire), str(default), "--out", str(tmp_path / "x.csv")])
    assert stop.value.code == 2
    assert "P30: step 2 is at rho 0.0825 in one run and 0.082" in capsys.readouterr().err
