"""Comparisons between two frames A and B of the same rings (SPEC section 6).

Frames are stroboscopic (the same density in consecutive cycles) or consecutive steps.
Rings are matched by index. All lengths are reduced units.

- f_b: fraction of A's Voronoi bonds absent in B;
- <dr^2>: mean squared minimum-image displacement of ring centres, optionally divided
  by <R_g^2>;
- dL^2: mean over bonds present in both frames of ((L_B - L_A) / L_A)^2, with L the
  minimum-image centre-to-centre distance in each frame's own box;
- cos(dtheta) = |u_A . u_B| for the principal gyration axes u;
- da = a_B - a_A.
"""

import numpy as np

from openmm_rings.geometry import minimum_image

from ._common import as_box_length, as_pairs, as_xy, require_computed
from .shape import RingShape
from .voronoi import GridVoronoi


def _keys(pairs, base):
    return pairs[:, 0] * base + pairs[:, 1]


def _matched_centers(centers_a, centers_b):
    first = as_xy(centers_a, "centers_a")
    second = as_xy(centers_b, "centers_b")
    if first.shape != second.shape:
        raise ValueError(f"frames differ in ring count: {first.shape} vs {second.shape}")
    return first, second


def broken_bond_fraction(neighbors_a, neighbors_b):
    """Fraction f_b of frame A's Voronoi bonds that are absent in frame B.

    Parameters
    ----------
    neighbors_a, neighbors_b : array_like of int, shape (M_A, 2), (M_B, 2)
        Neighbour pairs of each frame, in either order within a pair.

    Returns
    -------
    float
        f_b in [0, 1]; NaN when A has no bonds.
    """
    bonds_a = as_pairs(neighbors_a)
    bonds_b = as_pairs(neighbors_b)
    if bonds_a.shape[0] == 0:
        return float("nan")
    base = max(bonds_a.max(), bonds_b.max(initial=0)) + 1
    kept = np.isin(_keys(bonds_a, base), _keys(bonds_b, base))
    return float(1.0 - kept.mean())


def mean_squared_displacement(centers_a, centers_b, box_length, mean_rg_squared=None):
    """Mean squared minimum-image displacement <dr^2> of ring centres from A to B.

    Parameters
    ----------
    centers_a, centers_b : array_like, shape (n_rings, 2)
        Ring centres in the two frames (reduced units).
    box_length : float
        Side L of the square box, the same in both frames (reduced units).
    mean_rg_squared : float, optional
        If given, <dr^2> is divided by it (e.g. <R_g^2> of frame A).

    Returns
    -------
    float
        <dr^2> (reduced length squared), or <dr^2> / mean_rg_squared.
    """
    first, second = _matched_centers(centers_a, centers_b)
    step = minimum_image(second - first, as_box_length(box_length))
    msd = float(np.mean(np.einsum("ij,ij->i", step, step)))
    if mean_rg_squared is None:
        return msd
    return msd / float(mean_rg_squared)


def bond_length_fluctuation(centers_a, centers_b, neighbors_a, neighbors_b, box_a, box_b):
    """Mean relative squared change of bond length dL^2 over bonds present in both frames.

    Parameters
    ----------
    centers_a, centers_b : array_like, shape (n_rings, 2)
        Ring centres in the two frames (reduced units).
    neighbors_a, neighbors_b : array_like of int, shape (M_A, 2), (M_B, 2)
        Voronoi neighbour pairs of each frame.
    box_a, box_b : float
        Box sides L of the two frames (reduced units).

    Returns
    -------
    float
        mean of ((L_B - L_A) / L_A)^2, dimensionless; NaN when no bond is shared.
    """
    first, second = _matched_centers(centers_a, centers_b)
    base = first.shape[0]
    bonds_a = as_pairs(neighbors_a)
    bonds_b = as_pairs(neighbors_b)
    if max(bonds_a.max(initial=0), bonds_b.max(initial=0)) >= base:
        raise ValueError(f"neighbour pairs name a ring beyond the {base} rings given")
    shared = bonds_a[np.isin(_keys(bonds_a, base), _keys(bonds_b, base))]
    if shared.shape[0] == 0:
        return float("nan")

    def lengths(centers, box):
        bond = minimum_image(centers[shared[:, 1]] - centers[shared[:, 0]], as_box_length(box))
        return np.linalg.norm(bond, axis=1)

    length_a = lengths(first, box_a)
    return float(np.mean(((lengths(second, box_b) - length_a) / length_a) ** 2))


def orientation_change(directions_a, directions_b):
    """cos(dtheta) = |u_A . u_B| between the principal axes of each ring.

    Parameters
    ----------
    directions_a, directions_b : array_like, shape (n_rings, 2)
        Principal directions (normalised here; the sign of u is irrelevant).

    Returns
    -------
    ndarray, shape (n_rings,)
        Values in [0, 1]; 1 means unchanged orientation. Meaningless for a ring that
        is circular (a = 0) in either frame, whose axis is arbitrary.
    """
    first, second = _matched_centers(directions_a, directions_b)
    first = first / np.linalg.norm(first, axis=1, keepdims=True)
    second = second / np.linalg.norm(second, axis=1, keepdims=True)
    return np.abs(np.einsum("ij,ij->i", first, second))


def asphericity_change(asphericity_a, asphericity_b):
    """Change of asphericity da = a_B - a_A of each ring.

    Parameters
    ----------
    asphericity_a, asphericity_b : array_like, shape (n_rings,)
        Asphericities in the two frames.

    Returns
    -------
    ndarray, shape (n_rings,)
    """
    first = np.asarray(asphericity_a, dtype=np.float64)
    second = np.asarray(asphericity_b, dtype=np.float64)
    if first.shape != second.shape:
        raise ValueError(f"frames differ in ring count: {first.shape} vs {second.shape}")
    return second - first


class StroboscopicSeries:
    """Accumulate comparisons between consecutive frames of a stroboscopic series.

    Each :meth:`compute` call analyses one frame (ring shapes and a Voronoi
    tessellation) and, from the second frame on, appends its comparison with the
    previous frame to the series. ``reset=True`` starts a new series at that frame.
    Every frame must hold the same rings in the same order. The minimum image of a
    displacement uses the earlier frame's box; frames meant for <dr^2> share a box
    side (stroboscopic frames revisit it), otherwise <dr^2> includes the affine part
    of the motion. <R_g^2> for the normalised <dr^2> is that of the earlier frame.

    Parameters
    ----------
    voronoi : GridVoronoi or MonomerVoronoi, optional
        The tessellation used for the bonds (default ``GridVoronoi(grid=1000)``).
    """

    _SERIES = (
        "broken_bond_fraction",
        "mean_squared_displacement",
        "normalized_msd",
        "bond_length_fluctuation",
        "mean_cos_dtheta",
        "mean_abs_da",
    )

    def __init__(self, voronoi=None):
        self.voronoi = GridVoronoi() if voronoi is None else voronoi
        self._previous = None
        self._series = None

    def compute(self, positions, ring_index, box_length, reset=False):
        """Add one frame to the series.

        Parameters
        ----------
        positions : array_like, shape (N, 2) or (N, 3)
            Monomer coordinates (reduced units), z = 0.
        ring_index : array_like of int, shape (N,)
            Ring of each monomer (see :func:`~openmm_rings.analysis.unwrap_rings`).
        box_length : float
            Side L of the square periodic box (reduced units).
        reset : bool
            Forget the accumulated series and start a new one at this frame.

        Returns
        -------
        StroboscopicSeries
            ``self``.
        """
        shape = RingShape().compute(positions, ring_index, box_length)
        frame = {
            "centers": shape.centers,
            "directions": shape.principal_direction,
            "asphericity": shape.asphericity,
            "rg_squared": float(np.mean(shape.radius_of_gyration**2)),
            "neighbors": self.voronoi.compute(positions, ring_index, box_length).neighbors,
            "box_length": float(box_length),
        }
        if reset or self._series is None:
            self._series = {name: [] for name in self._SERIES}
            self._previous = None
        if self._previous is not None:
            self._append(self._previous, frame)
        self._previous = frame
        return self

    def _append(self, first, second):
        msd = mean_squared_displacement(first["centers"], second["centers"], first["box_length"])
        values = (
            broken_bond_fraction(first["neighbors"], second["neighbors"]),
            msd,
            msd / first["rg_squared"],
            bond_length_fluctuation(
                first["centers"],
                second["centers"],
                first["neighbors"],
                second["neighbors"],
                first["box_length"],
                second["box_length"],
            ),
            float(np.mean(orientation_change(first["directions"], second["directions"]))),
            float(np.mean(np.abs(asphericity_change(first["asphericity"], second["asphericity"])))),
        )
        for name, value in zip(self._SERIES, values, strict=True):
            self._series[name].append(value)

    def _get(self, name):
        return np.asarray(require_computed(self._series, self, name)[name], dtype=np.float64)

    @property
    def n_comparisons(self):
        """Number of consecutive-frame comparisons accumulated (frames - 1)."""
        return len(require_computed(self._series, self, "n_comparisons")["mean_abs_da"])

    @property
    def broken_bond_fraction(self):
        """(n_comparisons,) f_b between consecutive frames."""
        return self._get("broken_bond_fraction")

    @property
    def mean_squared_displacement(self):
        """(n_comparisons,) <dr^2> of ring centres (reduced length squared)."""
        return self._get("mean_squared_displacement")

    @property
    def normalized_msd(self):
        """(n_comparisons,) <dr^2> / <R_g^2>, <R_g^2> of the earlier frame."""
        return self._get("normalized_msd")

    @property
    def bond_length_fluctuation(self):
        """(n_comparisons,) dL^2 over bonds present in both frames."""
        return self._get("bond_length_fluctuation")

    @property
    def mean_cos_dtheta(self):
        """(n_comparisons,) <cos dtheta> over rings."""
        return self._get("mean_cos_dtheta")

    @property
    def mean_abs_da(self):
        """(n_comparisons,) <|da|> over rings."""
        return self._get("mean_abs_da")
