"""The contact network at jamming: how many rings are rattlers, and Z without them.

SPEC's Z_J counts every ring, rattlers included (the paper's definition). In a small
system the rattlers are a large share of the rings at rho_J and pull the mean down, so
each compression leg's jamming step is also counted with rattlers removed
(:func:`openmm_rings.analysis.load_bearing`, recursively, at 2 and at 3 contacts). The
step needs a frame; without one the row has ``frame = -1`` and no counts.

``jamming.csv`` (:func:`compute`).
"""

import numpy as np

from openmm_rings.analysis import JAMMING_PRESSURE, contact_numbers, load_bearing, ring_contacts

from ._table import Table

FILE = "jamming.csv"
JAMMING_COLUMNS = (
    "leg",
    "cycle",
    "step",
    "rho_J",
    "P",
    "frame",
    "Z",
    "contacts_histogram",
    "rattlers_2",
    "Z_2",
    "rattlers_3",
    "Z_3",
)
"""``contacts_histogram``: rings with 0, 1, 2, ... contacts, ';'-joined; ``rattlers_k``
and ``Z_k``: rings outside the k-core of the contact network and the mean contact number
of the rings in it."""
COLUMNS = JAMMING_COLUMNS


def compute(analysis):
    """:func:`jamming_contact_table` of the run (:class:`.Table`)."""
    return Table(*jamming_contact_table(analysis.run, analysis.p_j))


def jamming_contact_table(run, p_j=JAMMING_PRESSURE):
    """One row per compression leg that jams: its contact network at rho_J.

    Parameters
    ----------
    run : RunDirectory
    p_j : float
        Jamming threshold on P (rho_J is the leg's first density with P > p_j).

    Returns
    -------
    rows : list of dict
        Columns :data:`JAMMING_COLUMNS`; ``frame`` is -1 and the counts empty when the
        run kept no frame of the jamming step.
    notes : list of str
        Empty: a missing frame shows in its row.
    """
    observables, frames = run.observables, run.frames
    rows = []
    for leg in run.legs:
        if leg.direction != 1:
            continue
        jammed = [r for r in leg.own_rows if observables["P"][r] > p_j]
        if not jammed:
            continue
        r = int(jammed[0])
        step = int(observables["step"][r])
        row = {
            "leg": leg.number,
            "cycle": leg.cycle,
            "step": step,
            "rho_J": float(observables["rho"][r]),
            "P": float(observables["P"][r]),
            "Z": float(observables["Z"][r]),
            "frame": -1,
        }
        where = np.flatnonzero(frames["step"] == step)
        if where.size == 0:  # most cycle protocols keep few frames: not worth a note
            rows.append(row)
            continue
        frame = int(frames["frame"][where[0]])
        pairs = ring_contacts(run.positions(frame), run.ring_index, run.box_length(frame))
        counts = np.bincount(contact_numbers(pairs, run.n_rings))
        row.update(frame=frame, contacts_histogram=";".join(map(str, counts)))
        for k in (2, 3):
            kept, z = load_bearing(pairs, run.n_rings, min_contacts=k)
            row[f"rattlers_{k}"] = int(run.n_rings - kept.sum())
            row[f"Z_{k}"] = z
        rows.append(row)
    return rows, []
