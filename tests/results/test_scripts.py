"""The per-figure scripts analysis/fig1.py ... fig5.py, run as a user runs them."""

import runpy
import sys
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[2] / "analysis"


def run_script(name, argv, monkeypatch):
    monkeypatch.setattr(sys, "argv", [f"{name}.py", *map(str, argv)])
    with pytest.raises(SystemExit) as done:
        runpy.run_path(str(SCRIPTS / f"{name}.py"), run_name="__main__")
    return done.value.code


@pytest.mark.parametrize(
    ("name", "extra"),
    [
        ("fig1", ()),
        ("fig2", ("--compare", "SAME")),
        ("fig3", ("--last", "3")),
        ("fig4", ()),
        ("fig5", ("--delta-rho", "0.05")),
    ],
)
def test_each_script_draws_its_figure(name, extra, cyclic_run, tmp_path, monkeypatch):
    extra = [cyclic_run if item == "SAME" else item for item in extra]
    runs = [cyclic_run] if name == "fig2" else [cyclic_run, cyclic_run]
    code = run_script(name, [*runs, "--out", tmp_path, "--grid", 120, *extra], monkeypatch)
    assert code == 0
    figure = tmp_path / f"{name}.png"
    assert figure.read_bytes().startswith(b"\x89PNG") and figure.stat().st_size > 20_000


def test_bad_input_exits_2(cyclic_run, tmp_path, monkeypatch, capsys):
    code = run_script("fig2", [cyclic_run, cyclic_run, "--out", tmp_path], monkeypatch)
    assert code == 2
    assert "RUN_DIR" in capsys.readouterr().err
    code = run_script("fig1", [cyclic_run, "--label", "a", "b"], monkeypatch)
    assert code == 2
