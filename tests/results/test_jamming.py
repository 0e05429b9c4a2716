"""The contact network at jamming, on a real run with a frame at every step."""

import numpy as np

from openmm_rings.analysis import JAMMING_PRESSURE, contact_numbers, load_bearing, ring_contacts
from openmm_rings.results import RunDirectory
from openmm_rings.results.tables.jamming import jamming_contact_table


def test_the_jamming_step_is_counted_with_and_without_rattlers(every_step_run):
    run = RunDirectory(every_step_run)
    rows, notes = jamming_contact_table(run)
    assert notes == [] and len(rows) == 1  # one compression leg
    row = rows[0]
    obs = run.observables
    step = int(np.flatnonzero(obs["P"][1:] > JAMMING_PRESSURE)[0]) + 1
    assert row["step"] == step and row["rho_J"] == obs["rho"][step]
    # The histogram is the runner's Z, recomputed from the step's own frame.
    counts = np.array(row["contacts_histogram"].split(";"), dtype=int)
    assert counts.sum() == run.n_rings
    assert (np.arange(counts.size) * counts).sum() / run.n_rings == obs["Z"][step]
    frame = row["frame"]
    assert run.frames["step"][run.frames["frame"] == frame] == step
    pairs = ring_contacts(run.positions(frame), run.ring_index, run.box_length(frame))
    np.testing.assert_array_equal(np.bincount(contact_numbers(pairs, run.n_rings)), counts)
    kept, z = load_bearing(pairs, run.n_rings, 2)
    assert row["rattlers_2"] == run.n_rings - kept.sum()
    assert row["Z_2"] == z or (np.isnan(z) and np.isnan(row["Z_2"]))


def test_a_jamming_step_without_a_frame_has_no_counts(cyclic_run):
    run = RunDirectory(cyclic_run)  # synthetic: frames only at some steps
    rows, _ = jamming_contact_table(run)
    kept = set(run.frames["step"].tolist())
    assert len(rows) == 4  # four compressions, each jams
    for row in rows:
        assert (row["frame"] >= 0) == (row["step"] in kept)
        assert ("Z_2" in row) == (row["frame"] >= 0)
