"""Ring shape: unwrapping, centres, gyration tensor, asphericity, areas (SPEC section 5).

Every function takes the monomer positions of one frame, the ring of each monomer and
the side L of the square periodic box. A ring may cross the periodic boundary: it is
first unwrapped by following its bonds (monomer i to i + 1, last to first) with
minimum-image bond vectors, so no bond may be longer than L / 2.

The gyration tensor of a ring of n monomers is S = (1/n) sum_k (r_k - r_cm)(r_k - r_cm)^T
with eigenvalues l1 >= l2 (squared lengths, reduced units). Then

- asphericity a = (l1 - l2)^2 / (l1 + l2)^2, in [0, 1], 0 for a circle;
- radius of gyration R_g = sqrt(l1 + l2);
- principal direction u = unit eigenvector of l1, with u_x >= 0 (u and -u are the
  same axis); it is undefined for an isotropic ring (a = 0).

A ring of a single monomer has S = 0 and a = NaN.
"""

from typing import NamedTuple

import numpy as np

from openmm_rings.geometry import wrap

from ._common import as_box_length, as_xy, require_computed, ring_blocks


class _Rings(NamedTuple):
    unwrapped: np.ndarray  # (N, 2)
    ring: np.ndarray  # (N,)
    starts: np.ndarray  # (n_rings,)
    counts: np.ndarray  # (n_rings,)
    centers: np.ndarray  # (n_rings, 2), unwrapped frame
    box_length: float


def _rings(positions, ring_index, box_length):
    """Validate the inputs, unwrap the rings and find their (unwrapped) centres."""
    xy = as_xy(positions)
    length = as_box_length(box_length)
    ring, starts, counts = ring_blocks(ring_index, xy.shape[0])
    # Integer image shift of each monomer relative to the first monomer of its ring:
    # adding L * shift makes every bond a minimum-image vector. Integers keep it exact.
    jumps = -np.round(np.diff(xy, axis=0) / length).astype(np.int64)
    jumps[starts[1:] - 1] = 0
    images = np.zeros_like(xy, dtype=np.int64)
    images[1:] = np.cumsum(jumps, axis=0)
    images -= images[starts][ring]
    unwrapped = xy + length * images
    first = unwrapped[starts]
    centers = first + np.add.reduceat(unwrapped - first[ring], starts, axis=0) / counts[:, None]
    return _Rings(unwrapped, ring, starts, counts, centers, length)


def _gyration(rings):
    dr = rings.unwrapped - rings.centers[rings.ring]
    outer = dr[:, :, None] * dr[:, None, :]
    return np.add.reduceat(outer, rings.starts, axis=0) / rings.counts[:, None, None]


def _shoelace(rings):
    dr = rings.unwrapped - rings.centers[rings.ring]
    following = np.arange(1, dr.shape[0] + 1)
    following[rings.starts + rings.counts - 1] = rings.starts
    cross = dr[:, 0] * dr[following, 1] - dr[following, 0] * dr[:, 1]
    return 0.5 * np.abs(np.add.reduceat(cross, rings.starts))


def _invariants(tensors):
    """Trace, eigenvalue split l1 - l2 and principal angle of (n, 2, 2) symmetric tensors."""
    sxx, syy, sxy = tensors[:, 0, 0], tensors[:, 1, 1], tensors[:, 0, 1]
    trace = sxx + syy
    split = np.hypot(sxx - syy, 2.0 * sxy)
    angle = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)
    return trace, split, angle


def _asphericity(tensors):
    trace, split, _ = _invariants(tensors)
    with np.errstate(invalid="ignore", divide="ignore"):
        return split**2 / trace**2


def _directions(tensors):
    _, _, angle = _invariants(tensors)
    return np.stack((np.cos(angle), np.sin(angle)), axis=1)


def unwrap_rings(positions, ring_index, box_length):
    """Monomer positions with every ring made whole across the periodic boundary.

    Parameters
    ----------
    positions : array_like, shape (N, 2) or (N, 3)
        Monomer coordinates (reduced units), z = 0; wrapped or not.
    ring_index : array_like of int, shape (N,)
        Ring of each monomer, rings numbered 0 .. n_rings - 1, monomers of a ring
        consecutive and bonded in order (last to first).
    box_length : float
        Side L of the square periodic box (reduced units).

    Returns
    -------
    ndarray, shape (N, 2)
        Each monomer shifted by a multiple of L so that every bond of its ring is the
        minimum-image bond vector; the first monomer of each ring is not moved.
    """
    return _rings(positions, ring_index, box_length).unwrapped


def ring_centers(positions, ring_index, box_length):
    """Ring centres: means of the unwrapped monomers, wrapped into [0, L).

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    ndarray, shape (n_rings, 2)
        Centre of each ring (reduced units), in [0, L).
    """
    rings = _rings(positions, ring_index, box_length)
    return wrap(rings.centers, rings.box_length)


def gyration_tensors(positions, ring_index, box_length):
    """Gyration tensor S = (1/n) sum (r - r_cm)(r - r_cm)^T of each unwrapped ring.

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    ndarray, shape (n_rings, 2, 2)
        Symmetric tensors (reduced units of length squared).
    """
    return _gyration(_rings(positions, ring_index, box_length))


def asphericity(positions, ring_index, box_length):
    """Asphericity a = (l1 - l2)^2 / (l1 + l2)^2 of each ring.

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    ndarray, shape (n_rings,)
        Dimensionless, 0 for a circle, NaN for a one-monomer ring.
    """
    return _asphericity(gyration_tensors(positions, ring_index, box_length))


def radius_of_gyration(positions, ring_index, box_length):
    """Radius of gyration R_g = sqrt(l1 + l2) = sqrt(trace S) of each ring.

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    ndarray, shape (n_rings,)
        Reduced units of length.
    """
    tensors = gyration_tensors(positions, ring_index, box_length)
    return np.sqrt(np.trace(tensors, axis1=1, axis2=2))


def principal_directions(positions, ring_index, box_length):
    """Unit eigenvector of the largest gyration eigenvalue l1 of each ring.

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    ndarray, shape (n_rings, 2)
        Unit vectors with u_x >= 0 (u and -u are the same axis); arbitrary for a = 0.
    """
    return _directions(gyration_tensors(positions, ring_index, box_length))


def ring_areas(positions, ring_index, box_length):
    """Area enclosed by each unwrapped ring polygon (absolute shoelace formula).

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    ndarray, shape (n_rings,)
        Reduced units of area; a self-intersecting polygon gives its signed-area
        magnitude.
    """
    return _shoelace(_rings(positions, ring_index, box_length))


def packing_fraction(positions, ring_index, box_length):
    """Packing fraction phi = sum of ring polygon areas / L^2.

    Parameters are as for :func:`unwrap_rings`.

    Returns
    -------
    float
        Dimensionless.
    """
    rings = _rings(positions, ring_index, box_length)
    return float(_shoelace(rings).sum() / rings.box_length**2)


def asphericity_susceptibility(values):
    """Asphericity susceptibility chi_a = <a^2> / <a>^2 - 1 over rings.

    Parameters
    ----------
    values : array_like, shape (n_rings,)
        Asphericity of each ring.

    Returns
    -------
    float
        Dimensionless; NaN when <a> = 0 (all rings circular) or any a is NaN.
    """
    a = np.asarray(values, dtype=np.float64)
    mean = a.mean()
    if mean == 0.0:
        return float("nan")
    return float(np.mean(a**2) / mean**2 - 1.0)


class RingShape:
    """Shape descriptors of every ring in one frame.

    Construct, call :meth:`compute`, then read the properties; reading one before
    :meth:`compute` raises :class:`~openmm_rings.analysis.NotComputedError`.

    Examples
    --------
    >>> shape = RingShape().compute(positions, ring_index, box_length)  # doctest: +SKIP
    >>> shape.mean_asphericity, shape.chi_a  # doctest: +SKIP
    """

    def __init__(self):
        self._tensors = None
        self._centers = None
        self._area = None
        self._box_length = None

    def compute(self, positions, ring_index, box_length):
        """Compute all descriptors for one frame.

        Parameters
        ----------
        positions : array_like, shape (N, 2) or (N, 3)
            Monomer coordinates (reduced units), z = 0.
        ring_index : array_like of int, shape (N,)
            Ring of each monomer (see :func:`unwrap_rings`).
        box_length : float
            Side L of the square periodic box (reduced units).

        Returns
        -------
        RingShape
            ``self``.
        """
        rings = _rings(positions, ring_index, box_length)
        self._tensors = _gyration(rings)
        self._centers = wrap(rings.centers, rings.box_length)
        self._area = _shoelace(rings)
        self._box_length = rings.box_length
        return self

    @property
    def gyration_tensor(self):
        """(n_rings, 2, 2) gyration tensors S (reduced length squared)."""
        return require_computed(self._tensors, self, "gyration_tensor")

    @property
    def eigenvalues(self):
        """(n_rings, 2) gyration eigenvalues (l1, l2), l1 >= l2 (reduced length squared)."""
        trace, split, _ = _invariants(self.gyration_tensor)
        return np.stack((0.5 * (trace + split), 0.5 * (trace - split)), axis=1)

    @property
    def centers(self):
        """(n_rings, 2) ring centres wrapped into [0, L) (reduced units)."""
        return require_computed(self._centers, self, "centers")

    @property
    def asphericity(self):
        """(n_rings,) asphericity a = (l1 - l2)^2 / (l1 + l2)^2."""
        return _asphericity(self.gyration_tensor)

    @property
    def radius_of_gyration(self):
        """(n_rings,) R_g = sqrt(l1 + l2) (reduced units)."""
        return np.sqrt(np.trace(self.gyration_tensor, axis1=1, axis2=2))

    @property
    def principal_direction(self):
        """(n_rings, 2) unit eigenvector of l1, u_x >= 0."""
        return _directions(self.gyration_tensor)

    @property
    def area(self):
        """(n_rings,) shoelace area of each ring polygon (reduced units)."""
        return require_computed(self._area, self, "area")

    @property
    def packing_fraction(self):
        """Sum of ring areas / L^2 (dimensionless)."""
        return float(self.area.sum() / self._box_length**2)

    @property
    def mean_asphericity(self):
        """<a>, mean asphericity over rings."""
        return float(np.mean(self.asphericity))

    @property
    def chi_a(self):
        """chi_a = <a^2> / <a>^2 - 1 (NaN when <a> = 0)."""
        return asphericity_susceptibility(self.asphericity)

    def rods(self, scale=1.0, weights=None):
        """Rod representation: one segment per ring along its principal direction.

        Parameters
        ----------
        scale : float
            Rod length per unit sqrt(l1); a rod is ``scale * sqrt(l1)`` long.
        weights : array_like, shape (n_rings,), optional
            Extra factor per rod, e.g. ``abs(da)`` to show shape change.

        Returns
        -------
        ndarray, shape (n_rings, 2, 2)
            End points ``[centre - h u, centre + h u]`` with h the half-length
            (reduced units); rods are centred on the wrapped ring centres.
        """
        length = scale * np.sqrt(self.eigenvalues[:, 0])
        if weights is not None:
            length = length * np.asarray(weights, dtype=np.float64)
        half = 0.5 * length[:, None] * self.principal_direction
        return np.stack((self.centers - half, self.centers + half), axis=1)

    def plot(self, ax, values=None, scale=1.0, weights=None, cmap="viridis"):
        """Draw the rod representation on a matplotlib axes.

        Parameters
        ----------
        ax : matplotlib.axes.Axes
            Where to draw.
        values : array_like, shape (n_rings,), optional
            Colour of each rod through ``cmap`` (e.g. cos(dtheta) or z); black if omitted.
        scale, weights
            As for :meth:`rods`.
        cmap : str or matplotlib colormap
            Colormap for ``values``.

        Returns
        -------
        matplotlib.collections.LineCollection
            The drawn rods.
        """
        from matplotlib.collections import LineCollection

        rods = LineCollection(self.rods(scale, weights), colors="black", linewidths=1.0)
        if values is not None:
            rods.set_array(np.asarray(values, dtype=np.float64))
            rods.set_cmap(cmap)
        ax.add_collection(rods)
        ax.set_xlim(0.0, self._box_length)
        ax.set_ylim(0.0, self._box_length)
        ax.set_aspect("equal")
        return rods
