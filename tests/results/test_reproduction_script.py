"""analysis/reproduction.py on the synthetic cyclic run: the paper's rows get our numbers."""

import csv
import runpy
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "analysis" / "reproduction.py"


def test_numbers_table_holds_the_runs_known_answers(cyclic_run, synthetic, tmp_path, monkeypatch):
    s = synthetic
    runs = tmp_path / "runs"
    runs.mkdir()
    (runs / "fig2_cycles_M0").symlink_to(cyclic_run, target_is_directory=True)
    out = tmp_path / "report"
    monkeypatch.setattr(sys, "argv", ["reproduction.py", str(runs), "--out", str(out)])
    runpy.run_path(str(SCRIPT), run_name="__main__")
    with open(out / "numbers.csv") as handle:
        rows = {(r["quantity"], r["system"]): r for r in csv.DictReader(handle)}
    # M0 has no Fig. 1 run: its first compression comes from the cycle run's first leg.
    first = rows[("Z_J, first compression", "M0")]
    assert first["run"] == "fig2_cycles_M0" and float(first["paper"]) == 3.334
    assert float(first["ours"]) == pytest.approx(3.4, abs=1e-12)
    assert float(rows[("rho_J, last cycle", "M0")]["ours"]) == pytest.approx(
        s.density(s.J_JAM), rel=1e-12)
    assert float(rows[("rho_b, last cycle", "M0")]["ours"]) == pytest.approx(
        s.density(s.J_BUCKLE), rel=1e-12)
    gap = s.density(s.J_UNJAM) - s.density(s.J_JAM - 1)
    assert float(rows[("min dP, last cycle", "M0")]["ours"]) == pytest.approx(
        -s.slope(4) * gap, rel=1e-9)
    # Systems without runs keep the paper's value and an empty cell of ours.
    assert rows[("Z_J, first compression", "K30")]["ours"] == ""
    assert (out / "fig2_cycles_M0" / "protocol.yaml").is_file()
    assert (out / "fig2.png").read_bytes().startswith(b"\x89PNG")
    assert "fig5.py" in (out / "commands.txt").read_text()
