"""Frame-level tables of a run: stroboscopic series, defects, frame series, D2min, P_m.

Each frame is analysed once (:class:`FrameStructures`: ring shapes and a grid
Voronoi tessellation, SPEC section 6) and the tables compare frames with the array
functions of :mod:`openmm_rings.analysis`, with the definitions that
:class:`~openmm_rings.analysis.StroboscopicSeries` uses. Every table function
returns ``(rows, notes)``: a list of dicts (one per table row) and a list of strings
saying what could not be computed and why.
"""

import math
from dataclasses import dataclass

import numpy as np

from openmm_rings.analysis import (
    GridVoronoi,
    RingShape,
    asphericity_change,
    bond_length_fluctuation,
    broken_bond_fraction,
    d2min,
    mean_squared_displacement,
    monomer_pressure,
    monomer_pressure_difference,
    orientation_change,
)
from openmm_rings.geometry import minimum_image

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
D2MIN_COLUMNS = ("cycle", "rho", "delta_rho", "path", "frame_a", "frame_b", "ring", "D2min")
STRESS_COLUMNS = (
    "cycle",
    "rho",
    "delta_rho",
    "frame_compression",
    "frame_decompression",
    "P_compression",
    "P_decompression",
    "mean_dP_m",
    "std_dP_m",
    "median_dP_m",
    "n_monomers",
    "precise",
)
MAX_SHARED_DENSITIES = 6
"""Shared frame densities used for P_m and D2min when none were asked for."""


def default_grid(box_length):
    """Grid points per side: spacing 0.1 sigma, at most the paper's G = 1000."""
    return int(min(1000, max(16, math.ceil(10.0 * box_length))))


@dataclass(frozen=True)
class FrameStructure:
    """Ring shapes and Voronoi topology of one frame (reduced units).

    Attributes
    ----------
    frame : int
    box_length : float
    centers : ndarray, shape (n_rings, 2)
        Ring centres wrapped into [0, L).
    directions : ndarray, shape (n_rings, 2)
        Principal gyration axes.
    eigenvalues : ndarray, shape (n_rings, 2)
        Gyration eigenvalues (l1, l2).
    asphericity : ndarray, shape (n_rings,)
    rg_squared : float
        <R_g^2> over rings.
    neighbors : ndarray of int, shape (M, 2)
        Grid-Voronoi neighbour pairs.
    coordination : ndarray of int, shape (n_rings,)
        z of each ring.
    """

    frame: int
    box_length: float
    centers: np.ndarray
    directions: np.ndarray
    eigenvalues: np.ndarray
    asphericity: np.ndarray
    rg_squared: float
    neighbors: np.ndarray
    coordination: np.ndarray

    @property
    def defect_content(self):
        """N_def = sum |6 - z| / 2 over rings with z != 6."""
        return float(np.abs(6 - self.coordination).sum() / 2.0)

    @property
    def defect_fraction(self):
        """Fraction of rings with z != 6."""
        return float(np.mean(self.coordination != 6))


class FrameStructures:
    """Per-frame structure of a run, computed on first use and cached.

    Parameters
    ----------
    run : RunDirectory
    grid : int, optional
        G of the grid Voronoi; default :func:`default_grid` of the run's largest box.
    """

    def __init__(self, run, grid=None):
        self.run = run
        self.grid = int(grid) if grid is not None else default_grid(run.observables["L"].max())
        self._voronoi = GridVoronoi(grid=self.grid, workers=-1)  # same labels, all cores
        self._cache = {}

    def __call__(self, frame, keep=True):
        """The :class:`FrameStructure` of a frame.

        ``keep=False`` does not cache a newly computed frame (for passes over every
        frame of a long run, which would not fit in memory).
        """
        frame = int(frame)
        if frame in self._cache:
            return self._cache[frame]
        run = self.run
        positions, length = run.positions(frame), run.box_length(frame)
        shape = RingShape().compute(positions, run.ring_index, length)
        voronoi = self._voronoi.compute(positions, run.ring_index, length)
        structure = FrameStructure(
            frame=frame,
            box_length=length,
            centers=shape.centers,
            directions=shape.principal_direction,
            eigenvalues=shape.eigenvalues,
            asphericity=shape.asphericity,
            rg_squared=float(np.mean(shape.radius_of_gyration**2)),
            neighbors=voronoi.neighbors,
            coordination=voronoi.coordination,
        )
        if keep:
            self._cache[frame] = structure
        return structure


def compare(first, second):
    """Stroboscopic comparison of two :class:`FrameStructure` (SPEC section 6).

    Returns
    -------
    dict
        ``f_b``, ``msd`` (<dr^2>, minimum image in the first frame's box),
        ``msd_over_rg2`` (/ <R_g^2> of the first frame), ``dL2``,
        ``mean_cos_dtheta``, ``mean_abs_da``.
    """
    msd = mean_squared_displacement(first.centers, second.centers, first.box_length)
    return {
        "f_b": broken_bond_fraction(first.neighbors, second.neighbors),
        "msd": msd,
        "msd_over_rg2": msd / first.rg_squared,
        "dL2": bond_length_fluctuation(
            first.centers,
            second.centers,
            first.neighbors,
            second.neighbors,
            first.box_length,
            second.box_length,
        ),
        "mean_cos_dtheta": float(np.mean(orientation_change(first.directions, second.directions))),
        "mean_abs_da": float(
            np.mean(np.abs(asphericity_change(first.asphericity, second.asphericity)))
        ),
    }


def turning_groups(run):
    """Turning frames grouped by turning density and direction.

    Returns
    -------
    list of (float, int, ndarray of int)
        ``(rho_turn, direction, frames)``, frames in run order; compression turning
        points first, each direction ordered by the number of visits.
    """
    groups = []
    for direction in (1, -1):
        frames = run.turning_frames(direction)
        rho = run.frames["rho"][np.searchsorted(run.frames["frame"], frames)]
        for target in run.turning_densities(direction):
            mine = np.abs(np.log(rho / target)) <= run.density_tolerance
            if np.any(mine):
                groups.append((float(rho[mine][-1]), direction, frames[mine]))
    return groups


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


def shared_frame_densities(run, densities=None, max_densities=MAX_SHARED_DENSITIES):
    """Frame pairs at the same density on both legs of the last complete cycle.

    Parameters
    ----------
    run : RunDirectory
    densities : sequence of float, optional
        Keep only pairs within half a grid step of one of these; without them at
        most ``max_densities`` pairs, evenly spread over the shared densities.

    Returns
    -------
    cycle : int or None
        The last complete cycle (None if there is none).
    pairs : list of (float, int, int)
        ``(rho, compression frame, decompression frame)``, highest density first; the
        turning point itself (one state) is not a pair.
    turning_frame : int or None
        The frame at the cycle's maximum density.
    """
    if not run.complete_cycles:
        return None, [], None
    cycle, up, down = run.complete_cycles[-1]
    up_frames, down_frames = run.frames_of_leg(up), run.frames_of_leg(down)
    index = run.frames["frame"]
    up_rho = run.frames["rho"][np.searchsorted(index, up_frames)]
    down_rho = run.frames["rho"][np.searchsorted(index, down_frames)]
    turning = run.turning_frame(up)
    pairs = []
    for frame, rho in zip(down_frames, down_rho, strict=True):
        if up_rho.size == 0:
            break
        distance = np.abs(np.log(up_rho / rho))
        best = int(np.argmin(distance))
        if distance[best] <= run.density_tolerance and up_frames[best] != turning:
            pairs.append((float(up_rho[best]), int(up_frames[best]), int(frame)))
    pairs.sort(key=lambda pair: -pair[0])
    if densities:
        pairs = [
            pair
            for pair in pairs
            if any(abs(np.log(pair[0] / rho)) <= run.density_tolerance for rho in densities)
        ]
    elif len(pairs) > max_densities:
        keep = np.unique(np.linspace(0, len(pairs) - 1, max_densities).round().astype(int))
        pairs = [pairs[k] for k in keep]
    return cycle, pairs, turning


def monomer_stress_table(run, densities=None):
    """dP_m = P_m(decompression) - P_m(compression) at shared densities of the last cycle.

    Both frames are re-evaluated in float64 (:meth:`openmm_rings.Assembly.evaluate`).

    Returns
    -------
    rows : list of dict
        :data:`STRESS_COLUMNS`, one per density.
    samples : dict of str to ndarray
        ``dP_m_<k>`` (N,) per row k and ``rho`` (n_rows,).
    notes : list of str
    """
    notes = []
    cycle, pairs, turning = shared_frame_densities(run, densities)
    if cycle is None:
        return [], {}, ["monomer stress: no complete cycle"]
    if not pairs:
        return (
            [],
            {},
            [f"monomer stress: no frames at a shared density on both legs of cycle {cycle}"],
        )
    try:
        assembly = run.assembly()
    except FileNotFoundError as err:
        return [], {}, [f"monomer stress: {err} (ring stiffnesses unknown)"]
    precise = run.has_precise_positions
    if not precise:
        notes.append(
            "monomer stress: the trajectory holds only float32 coordinates; stiff bonds make "
            "P_m from rounded positions unreliable (set output.precise_frames: true)"
        )
    rho_t = float(run.observables["rho"][run.frames["row"][run.frames["frame"] == turning][0]])
    rows, samples = [], {}
    for k, (rho, frame_c, frame_d) in enumerate(pairs):
        evaluated = []
        for frame in (frame_c, frame_d):
            length = run.box_length(frame)
            evaluation = assembly.evaluate(run.positions(frame), length)
            evaluated.append((evaluation, monomer_pressure(evaluation.monomer_virial, length)))
        delta = monomer_pressure_difference(evaluated[0][1], evaluated[1][1])
        samples[f"dP_m_{k}"] = delta
        rows.append(
            {
                "cycle": cycle,
                "rho": rho,
                "delta_rho": rho_t - rho,
                "frame_compression": frame_c,
                "frame_decompression": frame_d,
                "P_compression": evaluated[0][0].pressure,
                "P_decompression": evaluated[1][0].pressure,
                "mean_dP_m": float(delta.mean()),
                "std_dP_m": float(delta.std()),
                "median_dP_m": float(np.median(delta)),
                "n_monomers": int(delta.size),
                "precise": precise,
            }
        )
    samples["rho"] = np.array([row["rho"] for row in rows])
    return rows, samples, notes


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
