"""docs/reproduction/preparation/paired_shifts.py: paired shifts of first-compression
numbers between two preparations of the same seeds, with their t and sign-flip p."""

import csv
import itertools
import runpy
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import t as student

SCRIPT = (Path(__file__).resolve().parents[2] / "docs" / "reproduction" / "preparation"
          / "paired_shifts.py")
BEFORE = {"rho_J": [0.1018, 0.1039, 0.1022, 0.1010, 0.1040], "Z_J": [3.48, 3.22, 3.18, 3.0, 3.2]}
AFTER = {"rho_J": [0.1039, 0.1031, 0.1039, 0.1030, 0.1047], "Z_J": [3.32, 3.14, 3.26, 3.1, 3.0]}


@pytest.fixture
def table(tmp_path):
    path = tmp_path / "first.csv"
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=["run", "steps", "rho_J", "Z_J"])
        writer.writeheader()
        for k in range(5):
            writer.writerow({"run": f"seed {k + 1} (20 tau)", "steps": 92,
                             "rho_J": BEFORE["rho_J"][k], "Z_J": BEFORE["Z_J"][k]})
            writer.writerow({"run": f"seed {k + 1}, 1 diameter", "steps": 92,
                             "rho_J": AFTER["rho_J"][k], "Z_J": AFTER["Z_J"][k]})
    return path


def pairs(n=5):
    return [f"seed {k + 1} (20 tau)=seed {k + 1}, 1 diameter" for k in range(n)]


def test_sign_flip_p_counts_the_sign_assignments_at_least_as_extreme():
    sign_flip_p = runpy.run_path(str(SCRIPT))["sign_flip_p"]
    assert sign_flip_p([1.0, 2.0, 0.5, 3.0]) == pytest.approx(2 / 16)  # all one way
    assert sign_flip_p([1.0, -1.0]) == 1.0
    shifts = np.array([0.3, -0.1, 0.7, 0.2, -0.05, 0.4])
    count = sum(abs(np.dot(s, shifts)) >= abs(shifts.sum()) - 1e-12
                for s in itertools.product((1, -1), repeat=6))
    assert sign_flip_p(shifts) == pytest.approx(count / 64)


def test_each_column_gets_its_shifts_mean_sd_and_p_values(table, tmp_path):
    out = tmp_path / "shifts.csv"
    runpy.run_path(str(SCRIPT))["main"]([str(table), "--pair", *pairs(),
                                         "--columns", "rho_J", "Z_J", "--out", str(out)])
    rows = {r["column"]: r for r in csv.DictReader(open(out))}
    assert list(rows) == ["rho_J", "Z_J"]
    for column, row in rows.items():
        shifts = np.subtract(AFTER[column], BEFORE[column])
        mean, sd = shifts.mean(), shifts.std(ddof=1)
        assert int(row["n"]) == 5
        assert [float(s) for s in row["shifts"].split(";")] == pytest.approx(shifts, rel=1e-5)
        assert float(row["mean_shift"]) == pytest.approx(mean)
        assert float(row["sd_shift"]) == pytest.approx(sd)
        assert float(row["se_shift"]) == pytest.approx(sd / np.sqrt(5))
        t = mean / (sd / np.sqrt(5))
        assert float(row["t_p"]) == pytest.approx(2 * student.sf(abs(t), 4))
        assert float(row["shift_in_sd_before"]) == pytest.approx(
            mean / np.std(BEFORE[column], ddof=1))
    # rho_J rises on 4 of 5 seeds: the sign flips reaching its |mean| are few, not 2 / 32.
    assert 2 / 32 < float(rows["rho_J"]["sign_flip_p"]) < 0.5


def test_a_pair_without_the_number_is_left_out_of_that_column(tmp_path):
    # seed 1 has no B maximum before its run's end (NaN): four pairs remain for rho_B_max
    path = tmp_path / "first.csv"
    before = [np.nan, 0.1125, 0.1121, 0.1094, 0.1162]
    after = [0.1144, 0.1148, 0.1134, 0.1176, 0.1150]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=["run", "rho_B_max"])
        writer.writeheader()
        for k in range(5):
            writer.writerow({"run": f"seed {k + 1} (20 tau)", "rho_B_max": before[k]})
            writer.writerow({"run": f"seed {k + 1}, 1 diameter", "rho_B_max": after[k]})
    out = tmp_path / "shifts.csv"
    runpy.run_path(str(SCRIPT))["main"]([str(path), "--pair", *pairs(), "--columns",
                                         "rho_B_max", "--out", str(out)])
    (row,) = csv.DictReader(open(out))
    shifts = np.subtract(after, before)[1:]
    assert int(row["n"]) == 4
    assert row["shifts"].split(";")[0] == "nan"
    assert float(row["mean_shift"]) == pytest.approx(shifts.mean())
    assert float(row["sd_before"]) == pytest.approx(np.std(before[1:], ddof=1))
    assert float(row["t_p"]) == pytest.approx(
        2 * student.sf(abs(shifts.mean() / (shifts.std(ddof=1) / 2)), 3))
    assert float(row["sign_flip_p"]) == pytest.approx(
        runpy.run_path(str(SCRIPT))["sign_flip_p"](shifts))


@pytest.mark.parametrize("option, value, message", [
    ("--pair", ["seed 1 (20 tau)=seed 9, 1 diameter"], "no run 'seed 9, 1 diameter'"),
    ("--pair", ["seed 1 (20 tau)"], "BEFORE=AFTER"),
    ("--columns", ["rho_b"], "no column 'rho_b'"),
])
def test_a_bad_label_or_column_is_named(table, tmp_path, capsys, option, value, message):
    args = {"--pair": pairs(2), "--columns": ["rho_J"]}
    args[option] = value
    out = tmp_path / "shifts.csv"
    with pytest.raises(SystemExit) as stop:
        runpy.run_path(str(SCRIPT))["main"]([str(table), "--pair", *args["--pair"],
                                             "--columns", *args["--columns"],
                                             "--out", str(out)])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert option in err and message in err and not out.exists()
