"""analysis/rattler_sizes.py: the 2-core rattlers at jamming and their sizes' ranks."""

import csv
import runpy
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import mannwhitneyu

from openmm_rings.results.rundir import RunDirectory

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "analysis" / "rattler_sizes.py"
RUN = ROOT / "docs" / "reproduction" / "live" / "seeds_100" / "seed-1_system-P30"
TABLES = ROOT / "docs" / "reproduction" / "seeds_100" / "seed-1_system-P30"


def test_rattlers_are_the_rings_outside_the_2_core_ranked_by_size():
    rattler_ranks = runpy.run_path(str(SCRIPT))["rattler_ranks"]
    # a square 0-1-2-3 (2-core) with a dangling ring 4 on ring 0 and a free ring 5
    pairs = [(0, 1), (1, 2), (2, 3), (3, 0), (0, 4)]
    sizes = [100, 90, 110, 100, 50, 60]
    rattler, rank = rattler_ranks(pairs, sizes)
    assert rattler.tolist() == [False, False, False, False, True, True]
    # ranks 0..1 with ties sharing their mean: 50 < 60 < 90 < 100 = 100 < 110
    assert rank.tolist() == pytest.approx([0.7, 0.4, 1.0, 0.7, 0.0, 0.2])
    rattler, rank = rattler_ranks(pairs, [100] * 6)
    assert rank.tolist() == [0.5] * 6


def test_a_100_ring_p30_start_gives_its_rattlers_sizes(tmp_path, capsys):
    out = tmp_path / "rattlers.csv"
    main = runpy.run_path(str(SCRIPT))["main"]
    main([str(RUN), str(RUN), "--tables", str(TABLES), str(TABLES), "--groups", "P30", "P30",
          "--labels", "a", "b", "--out", str(out)])
    rows = list(csv.DictReader(open(out)))
    assert [r["run"] for r in rows] == ["a", "b", "P30 (pooled over 2 runs)"]
    first = next(csv.DictReader(open(TABLES / "jamming.csv")))
    sizes = RunDirectory(RUN).ring_sizes
    row = rows[0]
    n = int(first["rattlers_2"])
    assert int(row["rattlers"]) == n > 0 and int(row["rings"]) == sizes.size == 100
    listed = np.array(row["rattler_values"].split(";"), dtype=float)
    assert listed.size == n and np.all(np.diff(listed) >= 0)
    assert np.isin(listed, sizes).all()
    # the load-bearing rings are the others: their median from the sizes left over
    rest = np.array(sorted(sizes))
    for value in listed:
        rest = np.delete(rest, np.flatnonzero(rest == value)[0])
    assert float(row["median_load_bearing"]) == pytest.approx(np.median(rest))
    assert float(row["median_rattlers"]) == pytest.approx(np.median(listed))
    assert float(row["p_smaller"]) == pytest.approx(
        mannwhitneyu(listed, rest, alternative="less").pvalue)
    # the same run twice: its pooled row has twice the rattlers at the same mean rank
    assert int(rows[2]["rattlers"]) == 2 * n
    assert float(rows[2]["rattler_mean_rank"]) == pytest.approx(float(row["rattler_mean_rank"]))
    assert "a: " in capsys.readouterr().out


def test_a_run_without_a_jamming_frame_is_named(tmp_path):
    main = runpy.run_path(str(SCRIPT))["main"]
    tables = tmp_path / "tables"
    shutil.copytree(TABLES, tables)
    text = (tables / "jamming.csv").read_text().splitlines()
    header = text[0].split(",")
    cells = text[1].split(",")
    cells[header.index("frame")] = "-1"
    (tables / "jamming.csv").write_text("\n".join([text[0], ",".join(cells), *text[2:]]) + "\n")
    with pytest.raises(SystemExit, match="its first jamming has no frame"):
        main([str(RUN), "--tables", str(tables), "--out", str(tmp_path / "x.csv")])
    assert not (tmp_path / "x.csv").exists()
    with pytest.raises(SystemExit) as stop:
        main([str(RUN), "--groups", "P30", "P30", "--out", str(tmp_path / "x.csv")])
    assert stop.value.code == 2


def test_the_committed_25_ring_table_regenerates_from_its_runs(tmp_path):
    runs = ROOT / "docs" / "reproduction" / "rattlers_25"
    committed = runs / "rattlers_P30_size.csv"
    out = tmp_path / "rattlers.csv"
    runpy.run_path(str(SCRIPT))["main"]([
        str(runs / "step-minimizer-polish-auto"), str(runs / "step-minimizer-polish-none"),
        "--labels", "default", "FIRE", "--out", str(out)])
    assert out.read_text() == committed.read_text()
    rows = {r["run"]: r for r in csv.DictReader(open(committed))}
    # the report's list: five small rings under the default step, and one more under FIRE
    assert rows["default"]["rattler_values"] == "51;57;63;76;97"
    assert set(rows["default"]["rattler_values"].split(";")) < set(
        rows["FIRE"]["rattler_values"].split(";"))
