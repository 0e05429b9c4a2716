"""analysis/reproduction.py on the synthetic cyclic run: the paper's rows get our numbers."""

import csv
import json
import runpy
import shutil
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "analysis" / "reproduction.py"


def run_script(monkeypatch, *argv):
    monkeypatch.setattr(sys, "argv", ["reproduction.py", *map(str, argv)])
    runpy.run_path(str(SCRIPT), run_name="__main__")


def runs_folder(path, cyclic_run, *names):
    path.mkdir()
    for name in names:
        (path / name).symlink_to(cyclic_run, target_is_directory=True)
    return path


@pytest.fixture(scope="module")
def report(cyclic_run, tmp_path_factory):
    """The report of one M0 cycle run (the synthetic run standing in for it)."""
    tmp = tmp_path_factory.mktemp("reproduction")
    runs = runs_folder(tmp / "runs", cyclic_run, "fig2_cycles_M0")
    with pytest.MonkeyPatch.context() as monkeypatch:
        run_script(monkeypatch, runs, "--out", tmp / "report")
    return tmp / "report"


def test_numbers_table_holds_the_runs_known_answers(report, synthetic):
    s, out = synthetic, report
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


def test_keep_adds_runs_without_losing_the_earlier_ones(report, cyclic_run, tmp_path,
                                                         monkeypatch, capsys):
    out = tmp_path / "report"
    shutil.copytree(report, out)
    before = (out / "fig2.png").read_bytes()
    runs = runs_folder(tmp_path / "runs", cyclic_run, "fig4b_overdrive_K30")
    run_script(monkeypatch, runs, "--out", out, "--keep")
    with open(out / "numbers.csv") as handle:
        rows = {(r["quantity"], r["system"]): r for r in csv.DictReader(handle)}
    assert rows[("Z_J, first compression", "M0")]["run"] == "fig2_cycles_M0"
    facts = json.loads((out / "facts.json").read_text())
    assert sorted(facts) == ["fig2_cycles_M0", "fig4b_overdrive_K30"]
    # Figures of the kept run are left alone and keep their commands; Fig. 4 is new.
    assert (out / "fig2.png").read_bytes() == before
    assert "fig2: left as it was; no run directory for fig2_cycles_M0" in capsys.readouterr().out
    commands = (out / "commands.txt").read_text().splitlines()
    assert [line.split()[1] for line in commands] == [
        "analysis/fig1.py", "analysis/fig2.py", "analysis/fig4.py", "analysis/fig5.py"]
    assert "fig4b_overdrive_K30" in commands[2]
    assert (out / "fig4.png").read_bytes().startswith(b"\x89PNG")
    # The memory section: each leg after the first of its direction against the one
    # before it; the first compression starts elsewhere (rho_0) but ends at rho_t too.
    memory = (out / "numbers.md").read_text().split("Memory tests")[1]
    legs = [line.split(" | ")[1:3] for line in memory.splitlines()
            if line.startswith("| fig4b_overdrive_K30 |")]
    assert [(a.split(":")[0], b.split(":")[0]) for a, b in legs] == [
        ("0", "2"), ("1", "3"), ("2", "4"), ("3", "5"), ("4", "6"), ("5", "7")]



def test_the_limit_cycle_run_takes_over_from_the_two_cycle_run(report, cyclic_run, tmp_path,
                                                                 monkeypatch, capsys):
    # fig2_cycles_M0 is kept from the earlier report; its fork toward the limit cycle is
    # present, so Figs. 2 and 5 are redrawn from it and M0's cycle rows come from it.
    out = tmp_path / "report"
    shutil.copytree(report, out)
    (out / "fig2.png").unlink()
    runs = runs_folder(tmp_path / "runs", cyclic_run, "fig2_cycles_M0_limit")
    run_script(monkeypatch, runs, "--out", out, "--keep")
    assert "fig2: left as it was" not in capsys.readouterr().out
    assert (out / "fig2.png").read_bytes().startswith(b"\x89PNG")
    with open(out / "numbers.csv") as handle:
        rows = {(r["quantity"], r["system"]): r for r in csv.DictReader(handle)}
    assert rows[("rho_J, last cycle", "M0")]["run"] == "fig2_cycles_M0_limit"
    commands = dict(line.split(" ", 2)[1:] for line in
                    (out / "commands.txt").read_text().splitlines())
    assert "fig2_cycles_M0_limit" in commands["analysis/fig2.py"]
    assert "fig2_cycles_M0_limit" in commands["analysis/fig5.py"]


def test_a_stopped_runs_copy_ends_at_its_checkpoint(cyclic_run, tmp_path):
    # A killed run may have written rows past its last checkpoint; the copy beside the
    # analysis holds the rows the analysis used.
    from openmm_rings import io

    run = tmp_path / "stopped"
    shutil.copytree(cyclic_run, run)
    table = (run / "observables.csv").read_text()
    arrays, meta = io.load_checkpoint(run / "checkpoint.npz")
    io.save_checkpoint(run / "checkpoint.npz", arrays, {**meta, "rows": table.count("\n") - 1})
    last = table.splitlines()[-1].split(",")
    last[0] = str(int(last[0]) + 1)
    (run / "observables.csv").write_text(table + ",".join(last) + "\n")
    script = runpy.run_path(str(SCRIPT))
    facts = script["analyze_run"](run, tmp_path / "copy")
    assert (tmp_path / "copy" / "observables.csv").read_text() == table
    assert facts["steps"] == int(table.splitlines()[-1].split(",")[0])


@pytest.mark.parametrize(("status", "expected"), [
    ({"status": "done", "limit_cycles": {"0": 12}}, 12),
    ({"status": "done", "limit_cycles": {"0": -1}}, "> 7 (cap)"),
    ({"status": "running", "limit_cycles": {}}, "> 7 (not finished)"),
    ({"status": "failed"}, "> 7 (not finished)"),
])
def test_cycles_to_the_limit_cycle_says_why_there_is_no_count(status, expected):
    assert runpy.run_path(str(SCRIPT))["_cycles_to_limit"](status, 7) == expected


def test_a_kept_fig1_run_is_not_replaced_by_a_cycle_runs_first_leg(
        cyclic_run, tmp_path, monkeypatch, capsys):
    # fig1_compression_K30 was analyzed before and is kept; the cycle run that could
    # stand in for it (its first leg) is present, but Fig. 1 stays as the kept run drew it.
    out = tmp_path / "report"
    run_script(monkeypatch, runs_folder(tmp_path / "first", cyclic_run, "fig1_compression_K30"),
               "--out", out)
    before = (out / "fig1.png").read_bytes()
    run_script(monkeypatch, runs_folder(tmp_path / "later", cyclic_run, "fig3_cycles_K30"),
               "--out", out, "--keep")
    assert "fig1: left as it was; no run directory for fig1_compression_K30" in (
        capsys.readouterr().out)
    assert (out / "fig1.png").read_bytes() == before
    commands = (out / "commands.txt").read_text()
    assert "first/fig1_compression_K30" in commands and "fig3.py" in commands


def test_only_reanalyzes_the_named_runs_and_keeps_the_others(report, cyclic_run, tmp_path,
                                                             monkeypatch, capsys):
    out = tmp_path / "report"
    shutil.copytree(report, out)
    before = {name: (out / name).read_bytes()
              for name in ("fig2.png", "fig2_cycles_M0/branches.csv")}
    (out / "fig2_cycles_M0" / "branches.csv").write_text("stale\n")  # not to be rewritten
    runs = runs_folder(tmp_path / "runs", cyclic_run, "fig2_cycles_M0", "fig4b_overdrive_K30")
    run_script(monkeypatch, runs, "--out", out, "--only", "fig4b_overdrive_K30")
    printed = capsys.readouterr().out
    assert "analyzing" in printed and f"analyzing {runs / 'fig2_cycles_M0'}" not in printed
    assert "fig2: left as it was; no run directory for fig2_cycles_M0" in printed
    assert (out / "fig2.png").read_bytes() == before["fig2.png"]
    assert (out / "fig2_cycles_M0" / "branches.csv").read_text() == "stale\n"
    assert sorted(json.loads((out / "facts.json").read_text())) == [
        "fig2_cycles_M0", "fig4b_overdrive_K30"]
    assert (out / "fig4.png").read_bytes().startswith(b"\x89PNG")


def test_only_names_a_run_that_is_not_there(report, cyclic_run, tmp_path, monkeypatch,
                                            capsys):
    runs = runs_folder(tmp_path / "runs", cyclic_run, "fig2_cycles_M0")
    with pytest.raises(SystemExit) as stop:
        run_script(monkeypatch, runs, "--out", tmp_path / "out", "--only", "fig4c_nested")
    assert stop.value.code == 2
    error = capsys.readouterr().err
    assert "--only: no run directory fig4c_nested" in error and "allowed: fig2_cycles_M0" in error


def test_only_leaves_a_figure_of_an_unnamed_run_without_a_copy(report, cyclic_run, tmp_path,
                                                               monkeypatch, capsys):
    # fig3_cycles_K30 is under RUNS but neither named in --only nor analyzed before: its
    # tables are empty, so Fig. 3 is not drawn from its directory either.
    out = tmp_path / "report"
    shutil.copytree(report, out)
    runs = runs_folder(tmp_path / "runs", cyclic_run, "fig2_cycles_M0", "fig3_cycles_K30")
    run_script(monkeypatch, runs, "--out", out, "--only", "fig2_cycles_M0")
    printed = capsys.readouterr().out
    assert ("fig3: left as it was; fig3_cycles_K30 not analyzed now and without an earlier "
            "copy (name it in --only)") in printed
    assert not (out / "fig3.png").exists()
    assert "fig3_cycles_K30" not in json.loads((out / "facts.json").read_text())
    assert (out / "fig2.png").read_bytes().startswith(b"\x89PNG")


def test_seeds_add_one_z_j_row_per_run_with_its_size_and_seed(report, cyclic_run, synthetic,
                                                              tmp_path, monkeypatch):
    """--seeds SWEEP: each run of the sweep is analyzed into --out/SWEEP/RUN and adds its
    first compression's rho_J, Z_J, held rho_J, Z at P = 1e-3 and rho_b as rows of their own;
    a second call reads the copies as they are (no run directories needed) and gives
    the same rows."""
    out = tmp_path / "report"
    shutil.copytree(report, out)
    sweep = runs_folder(tmp_path / "sweep", cyclic_run, "seed-1_system-M0", "seed-2_system-M0")
    (tmp_path / "none").mkdir()
    run_script(monkeypatch, tmp_path / "none", "--out", out, "--keep", "--seeds", sweep)

    def seed_rows():
        with open(out / "numbers.csv") as handle:
            return [r for r in csv.DictReader(handle) if r["run"].startswith("sweep/")]

    rows = seed_rows()
    runs = ["sweep/seed-1_system-M0", "sweep/seed-2_system-M0"]
    assert [r["run"] for r in rows] == [run for run in runs for _ in range(5)]
    assert [r["quantity"] for r in rows[:5]] == [
        "rho_J, first compression", "Z_J, first compression",
        "rho_J held, first compression", "Z at P = 1e-3, first compression",
        "rho_b, first compression"]
    for rho_j, z_j, held, z_ref, rho_b in zip(*(rows[k::5] for k in range(5)), strict=True):
        assert float(rho_j["ours"]) == pytest.approx(synthetic.density(synthetic.J_JAM), rel=1e-9)
        assert float(z_j["ours"]) == pytest.approx(3.4, abs=1e-12)
        assert float(z_j["paper"]) == 3.334 and rho_j["paper"] == ""
        # the synthetic compression jams once and holds; its P starts far above 1e-3
        assert held["ours"] == rho_j["ours"] and z_ref["ours"] == "nan"
        # chi_a peaks before the compression's end; B (= k rho) is largest at the end,
        # where the run stopped, so it gives no row
        assert float(rho_b["ours"]) == pytest.approx(synthetic.density(synthetic.J_BUCKLE),
                                                     rel=1e-9)
    for r in rows:
        assert r["system"] == "M0" and r["seed"] == "1"
        n = synthetic.N_RINGS
        assert r["size"] == f"{n} rings, {synthetic.N_MONOMERS} monomers"
    facts = json.loads((out / "facts.json").read_text())
    assert facts["sweep/seed-2_system-M0"]["n_rings"] == synthetic.N_RINGS
    assert "fig2_cycles_M0" in facts  # the kept run is still there
    copies = tmp_path / "copies" / "sweep"
    shutil.copytree(out / "sweep", copies)
    run_script(monkeypatch, tmp_path / "none", "--out", out, "--keep", "--skip-analysis",
               "--seeds", copies)
    assert seed_rows() == rows
    # a second folder with the same systems, seeds and sizes adds facts, not rows
    shutil.copytree(out / "sweep", out / "sweep2")
    run_script(monkeypatch, tmp_path / "none", "--out", out, "--keep", "--skip-analysis",
               "--seeds", copies, out / "sweep2")
    with open(out / "numbers.csv") as handle:
        assert not [r for r in csv.DictReader(handle) if r["run"].startswith("sweep2/")]
    assert seed_rows() == rows
    assert "sweep2/seed-1_system-M0" in json.loads((out / "facts.json").read_text())
    # a run still going gives no rows (its held onset and B maximum are not final)
    (out / "sweep" / "seed-2_system-M0" / "status.json").write_text('{"status": "running"}')
    run_script(monkeypatch, tmp_path / "none", "--out", out, "--keep", "--skip-analysis",
               "--seeds", copies)
    assert seed_rows() == [r for r in rows if r["run"] == "sweep/seed-1_system-M0"]


def test_size_rows_give_each_ring_count_its_seed_mean_and_scatter():
    size_rows = runpy.run_path(str(SCRIPT))["size_rows"]

    def row(quantity, system, value, size, seed, run="r"):
        return {"quantity": quantity, "system": system, "paper": "", "ours": value,
                "run": run, "size": size, "seed": seed}

    z, rho = "Z_J, first compression", "rho_J, first compression"
    rows = [row(z, "P30", 3.0, "25 rings, 2590 monomers", 1, "main"),
            row(z, "P30", 3.5, "25 rings, 2406 monomers", 2),
            row(z, "P30", 2.9, "25 rings, 2590 monomers", 1, "sweep"),  # seed 1 again
            row(z, "M0", 3.1, "100 rings, 10000 monomers", 1),
            row(rho, "M0", 0.1, "100 rings, 10000 monomers", 1),
            row(z, "K30", "", "", ""),  # not run
            row("min dP, last cycle", "M0", -0.01, "25 rings, 2500 monomers", 1)]
    out = size_rows(rows)
    assert [(r["quantity"], r["system"], r["rings"], r["seeds"]) for r in out] == [
        (rho, "M0", 100, 1), (z, "M0", 100, 1), (z, "P30", 25, 2)]
    p30 = out[2]
    assert p30["mean"] == pytest.approx(3.25) and p30["sd"] == pytest.approx(0.5 ** 0.5 / 2)
    assert p30["values"] == "1:3;2:3.5" and p30["paper"] == 3.425
    assert out[1]["sd"] != out[1]["sd"]  # one seed: NaN


def test_the_size_table_has_a_column_per_ring_count():
    script = runpy.run_path(str(SCRIPT))
    nan = float("nan")

    def row(quantity, system, rings, seeds, mean, sd, paper=""):
        return {"quantity": quantity, "system": system, "rings": rings, "seeds": seeds,
                "mean": mean, "sd": sd, "paper": paper}

    z, rho = "Z_J, first compression", "rho_J, first compression"
    lines = script["size_table"]([row(rho, "M0", 25, 3, 0.09657, 0.00113),
                                  row(rho, "M0", 100, 1, 0.101815, nan),
                                  row(z, "K30", 100, 5, 3.4567, 0.1234, 3.435)])
    assert lines == [
        "| first compression | system | 25 rings | 100 rings | paper (1000 rings) |",
        "|---|---|---|---|---|",
        "| rho_J (first P > P_J) | M0 | 0.0966 +- 0.0011 (3) | 0.1018 (1) |  |",
        "| Z_J, all rings | K30 |  | 3.46 +- 0.12 (5) | 3.435 |",
    ]
    assert set(script["SIZE_LABELS"]) == set(script["SIZE_QUANTITIES"])


def test_the_seed_table_gives_each_seed_a_row_and_each_quantity_a_column():
    script = runpy.run_path(str(SCRIPT))

    def row(quantity, system, rings, seed, value):
        return {"quantity": quantity, "system": system, "paper": "", "ours": value,
                "run": "s", "size": f"{rings} rings, {rings * 100} monomers", "seed": seed}

    z, rho = "Z_J, first compression", "rho_J, first compression"
    rows = [row(rho, "K30", 100, 2, 0.101815), row(z, "K30", 100, 2, 3.456),
            row(z, "K30", 100, 2, 9.0),  # a later row of the same seed does not count
            row(rho, "M0", 100, 1, 0.1), row(rho, "M0", 25, 3, 0.09),
            row(z, "M0", 100, 1, float("nan")), row("rattlers at rho_J, first compression",
                                                     "M0", 100, 1, 5)]
    lines = script["seed_table"](rows, 100)
    labels = [script["SIZE_LABELS"][q] for q in script["SIZE_QUANTITIES"]]
    assert lines[0] == "| system | seed | " + " | ".join(labels) + " |"
    empty = len(labels) - 2
    assert lines[2:] == ["| M0 | 1 | 0.1000 | " + " | " * empty + " |",
                         "| K30 | 2 | 0.1018 | 3.46 | " + " | " * (empty - 1) + " |"]


def test_the_report_quotes_the_committed_size_table():
    """docs/reproduction.md's size table is size_table() of docs/reproduction/sizes.csv,
    and its seed table seed_table() of numbers.csv at the largest size, line for line: a
    hand-copied number that drifts from its table fails here."""
    docs = SCRIPT.parents[1] / "docs"
    with open(docs / "reproduction" / "sizes.csv") as handle:
        rows = [{**r, "rings": int(r["rings"]), "seeds": int(r["seeds"]),
                 "mean": float(r["mean"]), "sd": float(r["sd"])} for r in csv.DictReader(handle)]
    report = (docs / "reproduction.md").read_text().splitlines()
    script = runpy.run_path(str(SCRIPT))
    missing = [line for line in script["size_table"](rows) if line not in report]
    assert missing == []
    with open(docs / "reproduction" / "numbers.csv") as handle:
        numbers = list(csv.DictReader(handle))
    largest = max(r["rings"] for r in rows)
    missing = [line for line in script["seed_table"](numbers, largest) if line not in report]
    assert missing == []


def test_a_seed_run_with_a_jamming_frame_gives_its_rattler_fraction(tmp_path):
    """A committed 100-ring copy (K30 seed 1) whose first jamming has a frame: its rows
    include Z_J without rattlers and the 2-core rattlers over the rings, at least the
    rings with no contact, and all-ring Z_J is the non-rattler Z_J diluted by them (its
    rattlers carry no contact)."""
    script = runpy.run_path(str(SCRIPT))
    name = "seed-1_system-K30"
    shutil.copytree(SCRIPT.parents[1] / "docs" / "reproduction" / "seeds_100" / name,
                    tmp_path / "seeds_100" / name)
    facts, rows = script["seed_runs"]([tmp_path / "seeds_100"], tmp_path, analyze_runs=False)
    ours = {r["quantity"]: r["ours"] for r in rows}
    with open(tmp_path / "seeds_100" / name / "jamming.csv") as handle:
        first = next(csv.DictReader(handle))
    n_rings = facts[f"seeds_100/{name}"]["n_rings"]
    fraction = ours["rattler fraction at rho_J, first compression"]
    assert n_rings == 100 and fraction == int(first["rattlers_2"]) / n_rings
    assert fraction >= int(first["contacts_histogram"].split(";")[0]) / n_rings > 0
    assert ours["Z_J, first compression"] == pytest.approx(
        ours["Z_J without rattlers, first compression"] * (1 - fraction), rel=1e-12)


def test_facts_index_runs_without_tables_or_rows(report, cyclic_run, synthetic, tmp_path,
                                                  monkeypatch, capsys):
    """--facts RUN: a run directory and a folder of them join facts.json (with a prepared
    start's equilibration record) and change neither numbers.csv nor the copies."""
    out = tmp_path / "report"
    shutil.copytree(report, out)
    numbers = (out / "numbers.csv").read_text()
    prepared = tmp_path / "live" / "equilibrated_M0"
    shutil.copytree(cyclic_run, prepared)
    record = {"center_travel": 1.0, "center_rms": 31.2, "reached": True, "wall_s": 12.0}
    (prepared / "equilibration.json").write_text(json.dumps(record))
    sweep = runs_folder(tmp_path / "sweep", cyclic_run, "seed-2", "seed-3")
    (tmp_path / "none").mkdir()
    run_script(monkeypatch, tmp_path / "none", "--out", out, "--keep", "--skip-analysis",
               "--facts", prepared, sweep)
    facts = json.loads((out / "facts.json").read_text())
    assert sorted(facts) == ["fig2_cycles_M0", "live/equilibrated_M0", "sweep/seed-2",
                             "sweep/seed-3"]
    assert facts["live/equilibrated_M0"]["equilibration"] == record
    assert "equilibration" not in facts["sweep/seed-2"]
    assert facts["sweep/seed-3"]["n_rings"] == synthetic.N_RINGS
    assert facts["sweep/seed-3"]["monomers"] == synthetic.N_MONOMERS
    assert (out / "numbers.csv").read_text() == numbers
    assert not (out / "sweep").exists() and not (out / "live").exists()
    # a path that holds no run is named in the error, before anything is written
    (out / "facts.json").unlink()
    with pytest.raises(SystemExit) as stop:
        run_script(monkeypatch, tmp_path / "none", "--out", out, "--keep", "--skip-analysis",
                   "--facts", tmp_path / "none")
    assert stop.value.code == 2
    assert f"--facts: {tmp_path / 'none'} is neither a run directory" in capsys.readouterr().err
    assert not (out / "facts.json").exists()
