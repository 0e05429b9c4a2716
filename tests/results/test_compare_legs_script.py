"""analysis/compare_legs.py: one leg of a run against one leg of another."""

import runpy
from pathlib import Path

import pytest

from openmm_rings.results import RunAnalysis

SCRIPT = Path(__file__).resolve().parents[2] / "analysis" / "compare_legs.py"


@pytest.fixture(scope="module")
def script():
    return runpy.run_path(str(SCRIPT))


def test_prints_the_memory_row_of_the_pair(script, cyclic_run, capsys):
    row = next(r for r in RunAnalysis(cyclic_run).memory_rows
               if (r["branch_a"], r["branch_b"]) == (0, 2))
    assert script["main"]([str(cyclic_run), "0", str(cyclic_run), "2"]) == 0
    printed = dict(line.split() for line in capsys.readouterr().out.splitlines())
    assert int(printed["n_shared"]) == row["n_shared"]
    assert float(printed["relative_rms"]) == pytest.approx(row["relative_rms"], rel=1e-3)


def test_bad_leg_or_run_exits_2(script, cyclic_run, tmp_path, capsys):
    assert script["main"]([str(cyclic_run), "0", str(cyclic_run), "99"]) == 2
    assert "branch_b: must be in 0 .." in capsys.readouterr().err
    assert script["main"]([str(tmp_path), "0", str(cyclic_run), "1"]) == 2
    assert "RUN_DIR" in capsys.readouterr().err
