"""docs/reproduction/preparation/fork_equilibration.py: a stored equilibration segment,
forked into a protocol with a lower travel target, goes on along the source's trajectory."""

import json
import runpy
from pathlib import Path

import pytest

from openmm_rings import dynamics
from openmm_rings.cli import main

SCRIPT = (Path(__file__).resolve().parents[2] / "docs" / "reproduction" / "preparation"
          / "fork_equilibration.py")

PROTOCOL = """\
name: {name}
system: {{parameter_set: M0, n_rings: 4, mean_monomers: 12, seed: {seed}}}
initial: {{equilibration_time: 1.0, placement: lattice, center_travel: {travel},
          max_equilibration_time: 5.0, friction: 0.2}}
step: {{alpha: 0.99, platform: Reference}}
schedule:
  - to: 0.60
output: {{every: 0, checkpoint_every: 4}}
"""


def _protocol(tmp_path, name, travel, seed=1):
    path = tmp_path / f"{name}.yaml"
    path.write_text(PROTOCOL.format(name=name, travel=travel, seed=seed))
    return path


def test_a_fork_goes_on_from_the_stored_segment_along_the_source_trajectory(
    tmp_path, monkeypatch, stop_equilibration_at
):
    monkeypatch.setattr(dynamics, "SEGMENT_STEPS", 400)  # two intervals of 200 steps
    source, out = tmp_path / "source", tmp_path / "fork"
    with stop_equilibration_at(3.0) as moved:
        assert main(["run", str(_protocol(tmp_path, "far", 100.0)), "--out",
                     str(source)]) == 130
    script = runpy.run_path(str(SCRIPT))
    near = _protocol(tmp_path, "near", 0.001)
    # Refused: a protocol that differs in more than name and center_travel; an existing out.
    with pytest.raises(SystemExit, match="differs from"):
        script["main"]([str(source), str(_protocol(tmp_path, "other", 0.001, seed=2)),
                        str(out)])
    with pytest.raises(SystemExit, match="exists"):
        script["main"]([str(source), str(near), str(source)])
    assert not out.exists()
    script["main"]([str(source), str(near), str(out)])
    record = json.loads((out / "equilibration_fork.json").read_text())
    assert (record["steps"], record["tau"], record["center_travel"]) == (400, 2.0, 0.001)
    assert record["travel"] == pytest.approx(moved[2], rel=1e-12)  # the travel at 2 tau
    assert main(["run", str(near), "--out", str(out), "--resume"]) == 0
    prepared = json.loads((out / "equilibration.json").read_text())
    # One more interval, the source's own (Reference repeats itself): 3 tau, its travel.
    assert prepared["steps"] == 600 and prepared["reached"]
    assert prepared["center_rms"] / prepared["ring_diameter"] == pytest.approx(moved[3],
                                                                               rel=1e-12)
    status = json.loads((out / "status.json").read_text())
    assert status["status"] == "done" and status["unconverged_steps"] == 0
