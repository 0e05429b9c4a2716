"""``stroboscopic.csv``: consecutive visits of each turning density compared."""

import numpy as np

from openmm_rings.analysis import orientation_change

from ..structure import compare, turning_groups
from ._table import Table

FILE = "stroboscopic.csv"
STROBE_COLUMNS = (
    "rho_turn",
    "direction",
    "visit",
    "cycle_a",
    "cycle_b",
    "frame_a",
    "frame_b",
    "f_b",
    "msd",
    "msd_over_rg2",
    "dL2",
    "mean_cos_dtheta",
    "mean_abs_da",
    "mean_cos_dtheta_last",
)
COLUMNS = STROBE_COLUMNS


def compute(analysis):
    """:func:`stroboscopic_table` of the run (:class:`.Table`)."""
    if not analysis.frames_needed("stroboscopic series"):
        return Table([])
    return Table(*stroboscopic_table(analysis.run, analysis.structures))


def stroboscopic_table(run, structures):
    """Consecutive visits of each turning density compared (f_b, <dr^2>, dL^2, ...).

    ``mean_cos_dtheta_last`` is <cos dtheta> between the later frame and the last
    frame of its group (the paper's orientation change relative to the last state).
    """
    rows, notes = [], []
    for rho_turn, direction, frames in turning_groups(run):
        if frames.size < 2:
            notes.append(
                f"stroboscopic series at rho = {rho_turn:.6g} (direction {direction:+d}): "
                "visited once, nothing to compare"
            )
            continue
        last = structures(frames[-1])
        for visit, (a, b) in enumerate(zip(frames[:-1], frames[1:], strict=True), start=1):
            first, second = structures(a), structures(b)
            row = {
                "rho_turn": rho_turn,
                "direction": direction,
                "visit": visit,
                "cycle_a": run.frame_info(a)["cycle"],
                "cycle_b": run.frame_info(b)["cycle"],
                "frame_a": int(a),
                "frame_b": int(b),
            }
            row.update(compare(first, second))
            row["mean_cos_dtheta_last"] = float(
                np.mean(orientation_change(second.directions, last.directions))
            )
            rows.append(row)
    if not run.n_frames:
        notes.append("stroboscopic series: the run has no trajectory frames")
    return rows, notes
