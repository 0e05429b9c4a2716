"""The analyze command: files written, runs without cycles or frames, bad input."""

import argparse
import csv

import pytest

from openmm_rings.errors import ParameterError
from openmm_rings.results import analyze
from openmm_rings.results.commands import add_analyze_parser, add_render_parser

TABLES = (
    "branches.csv",
    "cycles.csv",
    "memory.csv",
    "limit_cycle.csv",
    "hysteresis.csv",
    "stroboscopic.csv",
    "defects.csv",
    "frame_series.csv",
    "d2min.csv",
    "monomer_stress.csv",
    "monomer_stress.npz",
)
FIGURES = (
    "fig1_compression.png",
    "fig2_cycles.png",
    "fig3_stroboscopic.png",
    "fig4_memory.png",
    "fig5_hysteresis.png",
)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def parser():
    """An argparse parser with the two subcommands, as the CLI wires them."""
    root = argparse.ArgumentParser(prog="openmm-rings")
    commands = root.add_subparsers(dest="command", required=True)
    add_analyze_parser(commands)
    add_render_parser(commands)
    return root


def run_cli(*argv):
    args = parser().parse_args([str(a) for a in argv])
    return args.handler(args)


@pytest.fixture(scope="module")
def analyzed(cyclic_run):
    """The cyclic run analysed through the CLI handler into RUN_DIR/analysis."""
    assert run_cli("analyze", cyclic_run, "--grid", 120) == 0
    return cyclic_run / "analysis"


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_every_table_and_figure_is_written(analyzed):
    for name in TABLES + FIGURES:
        path = analyzed / name
        assert path.is_file() and path.stat().st_size > 0, name
    for name in FIGURES:
        data = (analyzed / name).read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 20_000, name
    assert not (analyzed / "notes.txt").exists()  # no notes: no empty notes.txt


def test_written_tables_read_back(analyzed, synthetic):
    cycles = read_csv(analyzed / "cycles.csv")
    assert [int(row["cycle"]) for row in cycles] == [1, 2, 3, 4]
    s = synthetic
    gap = s.density(s.J_UNJAM) - s.density(s.J_JAM - 1)
    assert float(cycles[-1]["loop_area"]) == pytest.approx(0.5 * gap * s.top_pressure(4), rel=1e-9)
    branches = read_csv(analyzed / "branches.csv")
    assert len(branches) == 8 and float(branches[0]["Z_J"]) == pytest.approx(3.4, abs=1e-12)
    strobe = read_csv(analyzed / "stroboscopic.csv")
    assert len(strobe) == 6 and all(float(row["f_b"]) == 0.0 for row in strobe)


def test_a_run_without_cycles_still_analyses(tmp_path, synthetic):
    directory = synthetic.write_run(tmp_path / "once", n_cycles=1, final_decompression=False)
    out = tmp_path / "out"
    written, notes = analyze(directory, out=out, grid=120)
    names = {path.name for path in written}
    assert {"branches.csv", "limit_cycle.csv", "defects.csv", "fig1_compression.png"} <= names
    assert {"fig4_memory.png", "frame_series.csv"} <= names
    for skipped in ("cycles.csv", "hysteresis.csv", "monomer_stress.csv", "d2min.csv",
                    "stroboscopic.csv", "fig2_cycles.png", "fig3_stroboscopic.png",
                    "fig5_hysteresis.png"):  # fmt: skip
        assert skipped not in names and not (out / skipped).exists()
    text = (out / "notes.txt").read_text()
    assert "no complete cycle" in text
    assert "fewer than two cycles" in text
    assert "visited once" in text
    assert "fig2_cycles.png: skipped" in text
    assert notes == text.splitlines()


def test_a_run_without_frames_analyses_its_observables(tmp_path, synthetic):
    directory = synthetic.write_run(tmp_path / "bare", n_cycles=2, trajectory=False)
    written, notes = analyze(directory, grid=120, figures=False)
    names = {path.name for path in written}
    assert {"branches.csv", "cycles.csv", "hysteresis.csv", "limit_cycle.csv"} <= names
    assert "defects.csv" not in names and "d2min.csv" not in names
    assert any("no trajectory frames" in note for note in notes)
    assert (directory / "analysis" / "cycles.csv").is_file()


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (("--grid", "1"), "--grid"),
        (("--density", "-0.1"), "--density"),
    ],
)
def test_bad_options_name_their_field(cyclic_run, argv, field):
    with pytest.raises(ParameterError) as err:
        run_cli("analyze", cyclic_run, *argv)
    assert err.value.field == field


def test_not_a_run_directory_is_a_parameter_error(tmp_path):
    with pytest.raises(ParameterError) as err:
        run_cli("analyze", tmp_path)
    assert err.value.field == "RUN_DIR"


def test_long_runs_skip_the_frame_series(cyclic_run, tmp_path):
    written, notes = analyze(cyclic_run, out=tmp_path, grid=120, figures=False, max_frames=3)
    assert "frame_series.csv" not in {path.name for path in written}
    assert any("more than --max-frames 3" in note for note in notes)
    with pytest.raises(ParameterError) as err:
        run_cli("analyze", cyclic_run, "--max-frames", "-1")
    assert err.value.field == "--max-frames"
