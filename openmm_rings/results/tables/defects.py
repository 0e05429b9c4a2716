"""``defects.csv``: N_def and the fraction of rings with z != 6 at each frame density."""

import numpy as np

from ._table import Table

FILE = "defects.csv"
DEFECT_COLUMNS = (
    "rho_target",
    "rho",
    "frame",
    "step",
    "cycle",
    "leg",
    "direction",
    "N_def",
    "defect_fraction",
    "n_z5",
    "n_z6",
    "n_z7",
    "n_other",
)
COLUMNS = DEFECT_COLUMNS


def compute(analysis):
    """:func:`defect_table` at the analysis' defect densities (:class:`.Table`)."""
    if not analysis.frames_needed("defects"):
        return Table([])
    return Table(*defect_table(analysis.run, analysis.structures, analysis.defect_densities))


def defect_table(run, structures, densities):
    """Defect content and the fraction of rings with z != 6 at each frame density."""
    rows, notes = [], []
    for target in densities:
        hits = run.frames_at_density(target)
        if not hits:
            notes.append(
                f"defects at rho = {target:.6g}: no frame within half a grid step "
                "(add it to output.densities)"
            )
        for frame, leg in hits:
            structure = structures(frame)
            info = run.frame_info(frame)
            z = structure.coordination
            rows.append(
                {
                    "rho_target": float(target),
                    "rho": info["rho"],
                    "frame": frame,
                    "step": info["step"],
                    "cycle": leg.cycle,
                    "leg": leg.number,
                    "direction": leg.direction,
                    "N_def": structure.defect_content,
                    "defect_fraction": structure.defect_fraction,
                    "n_z5": int(np.sum(z == 5)),
                    "n_z6": int(np.sum(z == 6)),
                    "n_z7": int(np.sum(z == 7)),
                    "n_other": int(np.sum((z < 5) | (z > 7))),
                }
            )
    return rows, notes
