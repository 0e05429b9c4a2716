"""analysis/first_compressions.py: the rows are the run's own tables, P interpolated."""

import csv
import runpy
import shutil
from pathlib import Path

import numpy as np
import pytest

from openmm_rings.cli import main as cli
from openmm_rings.io import atomic_write_csv, read_observables

SCRIPT = Path(__file__).resolve().parents[2] / "analysis" / "first_compressions.py"


@pytest.fixture(scope="module")
def analysed(every_step_run):
    assert cli(["analyze", str(every_step_run), "--no-figures"]) == 0
    return every_step_run


def test_rows_repeat_the_runs_tables(analysed, tmp_path):
    obs = read_observables(analysed / "observables.csv")
    branch = next(csv.DictReader(open(analysed / "analysis" / "branches.csv")))
    k = len(obs["rho"]) // 2  # P at a step's own density is that step's P
    out = tmp_path / "rows.csv"
    script = runpy.run_path(str(SCRIPT))
    assert script["main"]([str(analysed), str(analysed), "--labels", "a", "b", "--out",
                           str(out), "--densities", str(obs["rho"][k]),
                           "--figure", str(tmp_path / "p.png"),
                           "--z-figure", str(tmp_path / "z.png")]) == 0
    rows = list(csv.DictReader(open(out)))
    assert [r["run"] for r in rows] == ["a", "b"]
    assert float(rows[0]["rho_J"]) == pytest.approx(float(branch["rho_J"]), rel=1e-12)
    assert int(rows[0]["steps"]) == int(branch["steps"])
    assert float(rows[0][f"P({obs['rho'][k]:g})"]) == pytest.approx(obs["P"][k], rel=1e-4)
    assert float(rows[0]["wall_s"]) == pytest.approx(np.sum(obs["wall_s"][obs["leg"] == 0]))
    assert (tmp_path / "p.png").read_bytes().startswith(b"\x89PNG")
    assert (tmp_path / "z.png").read_bytes().startswith(b"\x89PNG")
    # The held onset, computed from the observables, is jamming.csv's held row.
    held = [r for r in csv.DictReader(open(analysed / "analysis" / "jamming.csv"))
            if r["leg"] == "0" and r["held"] == "True"]
    assert len(held) == 1
    assert float(rows[0]["rho_J_held"]) == pytest.approx(float(held[0]["rho_J"]), rel=1e-12)
    assert float(rows[0]["Z_held"]) == pytest.approx(float(held[0]["Z"]), rel=1e-12)
    assert float(rows[0]["Z_P_ref"]) == pytest.approx(float(held[0]["Z_P_ref"]), nan_ok=True)


def test_labels_must_match_the_runs(analysed, tmp_path, capsys):
    script = runpy.run_path(str(SCRIPT))
    assert script["main"]([str(analysed), "--labels", "a", "b", "--out",
                           str(tmp_path / "x.csv")]) == 2
    assert "--labels" in capsys.readouterr().err


def test_a_lammps_crosscheck_csv_gives_the_rows_of_the_same_states(analysed, tmp_path):
    # The same states written as a cross-check's LAMMPS columns: the same rho_J, Z_J,
    # rho_b and B maximum as the run's own branches.csv, computed from the CSV alone.
    obs = read_observables(analysed / "observables.csv")
    branch = next(csv.DictReader(open(analysed / "analysis" / "branches.csv")))
    jam = next(csv.DictReader(open(analysed / "analysis" / "jamming.csv")))
    leg = np.flatnonzero(obs["leg"] == 0)
    columns = ("rho", "P_lammps", "Z_lammps", "Z_2_lammps", "rattlers_lammps",
               "chi_a_lammps", "wall_s_lammps", "iterations_lammps")
    table = tmp_path / "lammps.csv"
    with open(table, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        for r in leg:
            jammed = int(obs["step"][r]) == int(jam["step"])
            writer.writerow({"rho": repr(float(obs["rho"][r])),
                             "P_lammps": repr(float(obs["P"][r])), "Z_lammps": obs["Z"][r],
                             "chi_a_lammps": repr(float(obs["chi_a"][r])),
                             "Z_2_lammps": jam["Z_2"] if jammed else "",
                             "rattlers_lammps": jam["rattlers_2"] if jammed else "",
                             "wall_s_lammps": 1.0, "iterations_lammps": 7})
    out = tmp_path / "rows.csv"
    script = runpy.run_path(str(SCRIPT))
    assert script["main"]([str(analysed), str(table), "--out", str(out)]) == 0
    run, lammps = csv.DictReader(open(out))
    assert np.isfinite(float(branch["rho_J"]))
    for key in ("rho_J", "Z_J", "rho_b", "rho_B_max", "Z_J_no_rattlers", "rattlers", "P_J",
                "rho_J_held", "Z_held", "Z_P_ref"):
        assert float(lammps[key]) == pytest.approx(float(run[key]), rel=1e-9, nan_ok=True), key
    assert float(lammps["rho_J"]) == pytest.approx(float(branch["rho_J"]), rel=1e-12)
    assert float(lammps["wall_s"]) == len(leg) and int(lammps["iterations"]) == 7 * len(leg)


def test_a_maximum_at_the_end_of_the_compression_is_no_buckling_density(tmp_path):
    # P = x + 100 x^3, x = rho - rho_0 past jamming: B rises to the last step, so no B
    # maximum; chi_a peaks inside.
    rho = 0.1 * 1.002 ** np.arange(60)
    excess = np.maximum(rho - rho[10], 0.0)
    pressure = excess + 100 * excess**3
    chi_a = np.exp(-0.5 * ((rho - rho[25]) / 0.001) ** 2)
    table = tmp_path / "lammps.csv"
    with open(table, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["rho", "P_lammps", "Z_lammps", "Z_2_lammps", "rattlers_lammps",
                         "chi_a_lammps", "wall_s_lammps", "iterations_lammps"])
        for k in range(len(rho)):
            writer.writerow([repr(float(rho[k])), repr(float(pressure[k])), 3.0, 3.2, 2,
                             repr(float(chi_a[k])), 1.0, 1])
    out = tmp_path / "rows.csv"
    assert runpy.run_path(str(SCRIPT))["main"]([str(table), "--out", str(out)]) == 0
    (row,) = csv.DictReader(open(out))
    assert np.isnan(float(row["rho_B_max"]))
    assert float(row["rho_b"]) == pytest.approx(rho[25], rel=1e-12)


def test_a_run_row_counts_its_solves_and_its_fire_iterations(analysed, tmp_path):
    # the same run as if FIRE had taken 3 iterations a step (its own run took none)
    run = tmp_path / "fire"
    shutil.copytree(analysed, run)
    with open(analysed / "observables.csv") as handle:
        rows = list(csv.DictReader(handle))
    for r in rows:
        r["iterations"] = 3
    atomic_write_csv(run / "observables.csv", rows)
    out = tmp_path / "rows.csv"
    script = runpy.run_path(str(SCRIPT))
    assert script["main"]([str(analysed), str(run), "--out", str(out)]) == 0
    own, fire = csv.DictReader(open(out))
    leg = [r for r in rows if r["leg"] == "0"]
    assert int(own["iterations"]) == 0 and int(fire["iterations"]) == 3 * len(leg)
    assert int(fire["solves"]) == sum(int(r["newton_solves"]) for r in leg) > 0
