"""The structure of a run's frames, and the frames that tables compare.

Each frame is analysed once (:class:`FrameStructures`: ring shapes and a grid
Voronoi tessellation, SPEC section 6); the frame-level tables of :mod:`.tables`
compare frames with the array functions of :mod:`openmm_rings.analysis`, with the
definitions that :class:`~openmm_rings.analysis.StroboscopicSeries` uses.
:func:`turning_groups` and :func:`shared_frame_densities` choose the frames.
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
    mean_squared_displacement,
    orientation_change,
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
