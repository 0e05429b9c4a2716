"""``d2min.csv``: D2min per ring, forward and reverse, in the last complete cycle."""

from openmm_rings.analysis import d2min

from ..structure import shared_frame_densities
from ._table import Table

FILE = "d2min.csv"
D2MIN_COLUMNS = ("cycle", "rho", "delta_rho", "path", "frame_a", "frame_b", "ring", "D2min")
COLUMNS = D2MIN_COLUMNS


def compute(analysis):
    """:func:`d2min_table` at the analysis' shared densities (:class:`.Table`)."""
    if not analysis.frames_needed("D2min"):
        return Table([])
    return Table(*d2min_table(analysis.run, analysis.structures, analysis.shared_densities))


def d2min_table(run, structures, densities=None):
    """D2min per ring, forward (rho_t - drho -> rho_t) and reverse (rho_t -> rho_t - drho).

    Uses the last complete cycle: the compression frame at rho_t - drho and the
    turning frame at rho_t (forward), the turning frame and the decompression frame
    at rho_t - drho (reverse); neighbours are the first frame's Voronoi neighbours.
    """
    cycle, pairs, turning = shared_frame_densities(run, densities)
    if cycle is None:
        return [], ["D2min: no complete cycle"]
    if turning is None:
        return [], [f"D2min: no frame at the turning point of cycle {cycle}"]
    if not pairs:
        return [], [f"D2min: no frames at a shared density on both legs of cycle {cycle}"]
    top = structures(turning)
    rho_t = run.frame_info(turning)["rho"]
    rows = []
    for rho, frame_c, frame_d in pairs:
        for path, first, second in (
            ("forward", structures(frame_c), top),
            ("reverse", top, structures(frame_d)),
        ):
            values = d2min(
                first.centers, second.centers, first.neighbors, first.box_length, second.box_length
            )
            rows.extend(
                {
                    "cycle": cycle,
                    "rho": rho,
                    "delta_rho": rho_t - rho,
                    "path": path,
                    "frame_a": first.frame,
                    "frame_b": second.frame,
                    "ring": ring,
                    "D2min": float(value),
                }
                for ring, value in enumerate(values)
            )
    return rows, []
