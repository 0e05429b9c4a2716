"""docs/reproduction/preparation/order_history.py: one row per stored version of an
equilibration state in the git history, with its travel and Voronoi defects."""

import csv
import runpy
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

from openmm_rings import io
from openmm_rings.dynamics import ring_diameter
from openmm_rings.protocol.prepare import build_assembly, load_protocol
from openmm_rings.results.structure import default_grid

SCRIPT = (Path(__file__).resolve().parents[2] / "docs" / "reproduction" / "preparation"
          / "order_history.py")

PROTOCOL = """\
name: order
system: {parameter_set: M0, n_rings: 9, mean_monomers: 16, seed: 3}
initial: {equilibration_time: 1.0, center_travel: 1.0, timestep: 0.01}
step: {alpha: 0.99, platform: Reference}
schedule:
  - to: 0.3
output: {every: 0}
"""


def _git(repo, *args):
    subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True)


def test_rows_follow_the_stored_states_and_their_travel(tmp_path, monkeypatch):
    (tmp_path / "p.yaml").write_text(PROTOCOL)
    protocol = load_protocol(tmp_path / "p.yaml")
    assembly = build_assembly(protocol)
    run = tmp_path / "docs" / "reproduction" / "live" / "eq"
    run.mkdir(parents=True)
    (run / "protocol.yaml").write_text(yaml.safe_dump(protocol))
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "config", "user.email", "t@t")
    _git(tmp_path, "config", "user.name", "t")
    origin = assembly.positions.copy()
    # Two stored states: all rings shifted rigidly by one box length plus three grid cells
    # (no travel: the drift is removed; the grid Voronoi cells are the placed ones, moved
    # by three cells), then ring 0
    # moved by (2, 0) from the placed start (travel: sqrt(<|d - <d>|^2>) over 9 rings).
    cell = assembly.box_length / default_grid(assembly.box_length)
    shifted = origin + [assembly.box_length + 3 * cell, 0.0, 0.0]
    moved = origin.copy()
    moved[assembly.ring_index == 0, 0] += 2.0
    for steps, positions in ((100, shifted), (300, moved)):
        io.save_checkpoint(run / "equilibration_checkpoint.npz",
                           {"positions": positions, "velocities": 0 * positions,
                            "origin": origin}, {"steps": steps})
        _git(tmp_path, "add", "-A")
        _git(tmp_path, "commit", "-q", "-m", f"state at {steps}")
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(SCRIPT))["main"](["eq", "--out", str(tmp_path / "o.csv")])
    rows = list(csv.DictReader(open(tmp_path / "o.csv")))
    assert [float(r["tau"]) for r in rows] == [0.0, 1.0, 3.0]  # placed, then oldest first
    d = np.zeros((9, 2))
    d[0, 0] = 2.0
    expected = np.sqrt(np.mean(np.sum((d - d.mean(axis=0)) ** 2, axis=1)))
    diameter = ring_diameter(assembly, origin, assembly.box_length)
    assert float(rows[1]["travel"]) == pytest.approx(0.0, abs=1e-12)
    assert float(rows[2]["travel"]) == pytest.approx(expected / diameter, rel=1e-9)
    # A rigid shift leaves the tessellation's topology as it was: the same defects.
    assert rows[1]["defects"] == rows[0]["defects"]
    assert 0 <= int(rows[2]["defects"]) <= 9
