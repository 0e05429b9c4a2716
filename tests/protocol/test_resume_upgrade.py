"""Resuming a run whose stored protocol predates a field the code has since gained."""

import numpy as np
import pytest
import yaml

from openmm_rings import io
from openmm_rings.cli import main
from openmm_rings.io import read_observables
from openmm_rings.protocol import runner as runner_module
from openmm_rings.protocol.observe import COLUMNS
from openmm_rings.protocol.prepare import protocol_hash

COMPARED = [c for c in COLUMNS if c != "wall_s"]


def _interrupted_run(tiny_protocol, out, monkeypatch, after=7):
    """Run the tiny protocol and stop it (as Ctrl-C would) in step ``after``."""
    real = runner_module.quasistatic_step
    calls = {"n": 0}

    def stopping(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] > after:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(runner_module, "quasistatic_step", stopping)
    assert main(["run", str(tiny_protocol), "--out", str(out)]) == 130  # the CLI's Ctrl-C
    monkeypatch.setattr(runner_module, "quasistatic_step", real)


def _as_if_written_before(out, edit):
    """Rewrite the stored protocol with ``edit`` applied, and the checkpoint's hash to
    match it: the run directory an older version of the code would have left."""
    stored = yaml.safe_load((out / "protocol.yaml").read_text())
    edit(stored)
    (out / "protocol.yaml").write_text(yaml.safe_dump(stored, sort_keys=False))
    arrays, meta = io.load_checkpoint(out / "checkpoint.npz")
    meta["protocol_sha256"] = protocol_hash(stored)
    io.save_checkpoint(out / "checkpoint.npz", arrays, meta)
    return stored


def test_a_field_added_since_the_run_began_resumes_to_identical_outputs(
        tiny_protocol, tmp_path, monkeypatch, capsys):
    reference = tmp_path / "whole"
    assert main(["run", str(tiny_protocol), "--out", str(reference)]) == 0
    out = tmp_path / "old"
    _interrupted_run(tiny_protocol, out, monkeypatch)
    full = yaml.safe_load((out / "protocol.yaml").read_text())
    _as_if_written_before(out, lambda p: p["step"]["minimizer"].pop("max_solves"))
    capsys.readouterr()
    assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 0
    printed = capsys.readouterr().out
    assert "new field step.minimizer.max_solves = None (its default)" in printed
    resumed, whole = read_observables(out / "observables.csv"), read_observables(
        reference / "observables.csv")
    for column in COMPARED:
        np.testing.assert_array_equal(resumed[column], whole[column], err_msg=column)
    # the run directory now records the field, and its checkpoint the new protocol
    assert yaml.safe_load((out / "protocol.yaml").read_text()) == full
    assert io.load_checkpoint(out / "checkpoint.npz")[1]["protocol_sha256"] == protocol_hash(full)


@pytest.mark.parametrize("edit, field", [
    (lambda p: p["step"]["minimizer"].__setitem__("max_iterations", 123),
     "step.minimizer.max_iterations"),
    (lambda p: p["step"].__setitem__("retired_option", 1), "step.retired_option"),
    (lambda p: p["schedule"][0].__setitem__("to", 0.61), "schedule[0].to"),
])
def test_a_changed_or_retired_field_is_refused_naming_it(
        tiny_protocol, tmp_path, monkeypatch, capsys, edit, field):
    out = tmp_path / "old"
    _interrupted_run(tiny_protocol, out, monkeypatch)
    before = (out / "observables.csv").read_bytes()
    _as_if_written_before(out, edit)
    capsys.readouterr()
    assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert field in err and "--resume" in err
    assert (out / "observables.csv").read_bytes() == before


def test_a_checkpoint_of_neither_protocol_is_refused(tiny_protocol, tmp_path, monkeypatch,
                                                     capsys):
    out = tmp_path / "old"
    _interrupted_run(tiny_protocol, out, monkeypatch)
    _as_if_written_before(out, lambda p: p["step"]["minimizer"].pop("max_solves"))
    arrays, meta = io.load_checkpoint(out / "checkpoint.npz")
    meta["protocol_sha256"] = "0" * 64
    io.save_checkpoint(out / "checkpoint.npz", arrays, meta)
    assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 2
    assert "another protocol" in capsys.readouterr().err



def test_a_new_field_set_in_the_file_is_refused(tiny_protocol, tmp_path, monkeypatch, capsys):
    """Only a field left to its default may join a resumed run: a value written in the
    file would change the run's behaviour half-way."""
    out = tmp_path / "old"
    _interrupted_run(tiny_protocol, out, monkeypatch)
    _as_if_written_before(out, lambda p: p["output"].pop("jamming_frames"))
    before = (out / "observables.csv").read_bytes()
    edited = tmp_path / "edited.yaml"
    text = tiny_protocol.read_text()
    edited.write_text(text.replace("checkpoint_every: 4}", "checkpoint_every: 4, "
                                                           "jamming_frames: true}"))
    capsys.readouterr()
    assert main(["run", str(edited), "--out", str(out), "--resume"]) == 2
    assert "sets output.jamming_frames" in capsys.readouterr().err
    assert (out / "observables.csv").read_bytes() == before
