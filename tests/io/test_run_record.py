"""The one reader of a run directory: status, protocol, and rows as of the checkpoint."""

import json

import numpy as np

from openmm_rings.io import ObservablesWriter, save_checkpoint
from openmm_rings.io.layout import CHECKPOINT_FILE, OBSERVABLES_FILE, STATUS_FILE
from openmm_rings.io.rundir import RunRecord, read_status, run_status
from openmm_rings.protocol.observe import COLUMNS
from openmm_rings.sweep.summary import headline


def write_rows(directory, n_rows):
    with ObservablesWriter(directory / OBSERVABLES_FILE, COLUMNS) as writer:
        for k in range(n_rows):
            row = dict.fromkeys(COLUMNS, 0.0)
            row.update(step=k, cycle=1, leg=0, direction=int(k > 0), rho=0.1 + 0.01 * k,
                       P=1e-3 * k, converged=True, wall_s=1.0)
            writer.append(row)


def test_an_empty_directory_reads_as_pending_with_no_records(tmp_path):
    record = RunRecord(tmp_path)
    assert record.status == {} and record.protocol == {} and record.counted == {}
    assert not record.has_observables and not record.has_trajectory
    assert run_status(tmp_path) == "pending"


def test_rows_past_the_checkpoint_are_left_out_everywhere(tmp_path):
    # Five rows on disk, a checkpoint that counts three: a killed run, as a resume cuts it.
    write_rows(tmp_path, 5)
    save_checkpoint(tmp_path / CHECKPOINT_FILE, {"positions": np.zeros((2, 3))},
                    {"rows": 3, "frames": 0, "cursor": {"step": 2}})
    (tmp_path / STATUS_FILE).write_text(json.dumps({"status": "running"}))
    record = RunRecord(tmp_path)
    assert record.observables["step"].tolist() == [0, 1, 2]
    assert headline(tmp_path)["steps"] == 2  # the sweep summary reads the same rows
    assert read_status(tmp_path) == {"status": "running"}
    assert record.state == "stopped"  # says running, but nobody holds the lock
