"""analysis/limit_cycle_rule.py and analysis/pressure_noise.py: the limit-cycle rule
replayed on a run's probe table, and the cycle-to-cycle change of cell pressures."""

import csv
import runpy
import textwrap
from pathlib import Path

import numpy as np
import pytest

from openmm_rings.cli import main as cli
from openmm_rings.results.rundir import RunDirectory

SCRIPTS = Path(__file__).resolve().parents[2] / "analysis"

# 4 rings cycled three times between 0.5 and 0.6 (jammed throughout), a frame at 0.55 on
# every leg (jammed there: the 4 rings jam at 0.572).
CYCLED = textwrap.dedent("""\
    name: cycled
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12, seed: 1}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.99, platform: Reference}
    schedule:
      - to: 0.60
      - repeat: 3
        legs: [{to: 0.5}, {to: 0.6}]
    output: {every: 0, densities: [0.58], checkpoint_every: 4}
    """)


def _limit_cycle_csv(path, changes):
    """A limit_cycle.csv with two probes on both legs; the probes' largest change into
    cycle c is changes[c - 2] (cycle 1 has none), then one more cycle without its
    decompression."""
    rows, pressure = [], {}
    changes = [*changes, 0.0]
    for cycle in range(1, len(changes) + 2):
        for direction in (1, -1):
            if cycle == len(changes) + 1 and direction == -1:
                continue
            for probe, share in ((0.11, 1.0), (0.12, 0.5)):
                before = pressure.get((probe, direction))
                now = 0.05 if before is None else before + share * changes[cycle - 2]
                pressure[(probe, direction)] = now
                rows.append({"probe": probe, "cycle": cycle, "direction": direction, "leg": 0,
                             "rho": probe, "P": now,
                             "dP_previous": "nan" if before is None else now - before})
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def test_the_replay_stops_where_the_rule_would(tmp_path):
    script = runpy.run_path(str(SCRIPTS / "limit_cycle_rule.py"))
    changes = [1e-2, 1e-5, 1e-2, 1e-5, 1e-5, 1e-5, 1e-2]  # into cycles 2-8; 9 is partial
    _limit_cycle_csv(tmp_path / "limit_cycle.csv", changes)
    largest = script["largest_changes"](tmp_path / "limit_cycle.csv")
    assert list(largest) == list(range(2, 9))  # cycle 9 lacks its decompression probes
    assert largest[3] == pytest.approx(1e-5) and largest[2] == pytest.approx(1e-2)
    assert script["main"]([str(tmp_path), "--tolerances", "1e-4", "1e-1", "1e-6",
                           "--consecutive", "1", "3", "4",
                           "--out", str(tmp_path / "replay.csv"),
                           "--changes", str(tmp_path / "changes.csv")]) == 0
    stops = {(float(r["tolerance"]), int(r["consecutive"])): r["stop_cycle"]
             for r in csv.DictReader(open(tmp_path / "replay.csv"))}
    assert stops[(1e-4, 1)] == "3" and stops[(1e-4, 3)] == "7" and stops[(1e-4, 4)] == ""
    assert stops[(1e-1, 1)] == "2" and stops[(1e-1, 4)] == "5" and stops[(1e-6, 1)] == ""
    assert len(list(csv.DictReader(open(tmp_path / "changes.csv")))) == 7


@pytest.fixture(scope="module")
def cycled_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("cycled")
    (root / "cycled.yaml").write_text(CYCLED)
    assert cli(["run", str(root / "cycled.yaml"), "--out", str(root / "run")]) == 0
    return root / "run"


def test_whole_box_change_is_the_change_of_the_frames_pressure(cycled_run, tmp_path):
    """k = 1: the cell is the box, its pressure the run's P, so the changes are the frames'
    P differences (independent: the run's own virial in its observables)."""
    script = runpy.run_path(str(SCRIPTS / "pressure_noise.py"))
    run = RunDirectory(cycled_run)
    pairs = script["frame_pairs"](run, 1, 4)
    assert {round(rho, 2) for _, _, rho in pairs} == {0.58, 0.6}  # grid points nearest
    assert all(run.frames["cycle"][b] == run.frames["cycle"][a] + 1 for a, b, _ in pairs)
    changes = script["cell_changes"](run, pairs, [1, 2])
    frame_p = dict(zip(run.frames["frame"], run.frames["P"], strict=True))
    expected = [frame_p[b] - frame_p[a] for a, b, _ in pairs]
    np.testing.assert_allclose(changes[1][0], expected, rtol=1e-6, atol=1e-12)
    assert changes[1][1] == 4 and changes[2][1] == 1
    out = tmp_path / "noise.csv"
    assert script["main"]([str(cycled_run), "--cycles", "1", "4", "--cells", "1", "2",
                           "--out", str(out), "--figure", str(tmp_path / "n.png")]) == 0
    rows = list(csv.DictReader(open(out)))
    assert [int(r["cells"]) for r in rows] == [1, 2]
    assert float(rows[0]["rms_dP"]) == pytest.approx(np.sqrt(np.mean(np.square(expected))),
                                                     rel=1e-5, abs=1e-12)
    assert (tmp_path / "n.png").read_bytes().startswith(b"\x89PNG")
