"""``frame_series.csv``: every frame: N_def, and f_b and non-affine <dr^2> since the last."""

import numpy as np

from openmm_rings.analysis import broken_bond_fraction
from openmm_rings.geometry import minimum_image

from ._table import Table

FILE = "frame_series.csv"
FRAME_SERIES_COLUMNS = (
    "frame",
    "step",
    "rho",
    "P",
    "cycle",
    "leg",
    "direction",
    "N_def",
    "defect_fraction",
    "f_b",
    "msd_nonaffine",
)
COLUMNS = FRAME_SERIES_COLUMNS


def compute(analysis):
    """:func:`frame_series_table`, unless the run has more than ``max_frames`` frames."""
    if not analysis.frames_needed("frame series"):
        return Table([])
    run = analysis.run
    if analysis.max_frames and run.n_frames > analysis.max_frames:
        return Table([], [
            f"frame series: skipped, {run.n_frames} frames is more than "
            f"--max-frames {analysis.max_frames}"
        ])
    return Table(*frame_series_table(run, analysis.structures))


def frame_series_table(run, structures):
    """Every frame in order: N_def, and f_b and non-affine <dr^2> since the previous frame.

    ``msd_nonaffine`` is the mean of |c_B - (L_B / L_A) c_A|^2 (minimum image in
    L_B): the displacement of ring centres with the affine part of the box change
    taken out.
    """
    rows, previous = [], None
    for position, frame in enumerate(run.frames["frame"]):
        current = structures(frame, keep=False)
        info = {key: values[position].item() for key, values in run.frames.items()}
        row = {key: info[key] for key in ("frame", "step", "rho", "P", "cycle", "leg", "direction")}
        row.update(N_def=current.defect_content, defect_fraction=current.defect_fraction)
        if previous is None:
            row.update(f_b=float("nan"), msd_nonaffine=float("nan"))
        else:
            scale = current.box_length / previous.box_length
            step = minimum_image(current.centers - scale * previous.centers, current.box_length)
            row.update(
                f_b=broken_bond_fraction(previous.neighbors, current.neighbors),
                msd_nonaffine=float(np.mean(np.einsum("ij,ij->i", step, step))),
            )
        rows.append(row)
        previous = current
    notes = [] if rows else ["frame series: the run has no trajectory frames"]
    return rows, notes
