"""Input checks and small array helpers shared by the analysis modules.

All functions work in reduced units on a square periodic box of side ``box_length``.
"""

import numpy as np


class NotComputedError(RuntimeError):
    """A result property was read before ``compute`` was called."""


def require_computed(value, owner, name):
    """Return ``value``, or raise :class:`NotComputedError` if it is still ``None``.

    Parameters
    ----------
    value : object
        The stored result; ``None`` means not computed yet.
    owner : object
        The analysis object, named in the message.
    name : str
        The property name, named in the message.
    """
    if value is None:
        raise NotComputedError(
            f"{type(owner).__name__}.{name} is not available until compute() has been called"
        )
    return value


def as_box_length(box_length):
    """The side L of the square box as a positive finite float (reduced units)."""
    length = float(box_length)
    if not np.isfinite(length) or length <= 0.0:
        raise ValueError(f"box_length must be positive and finite, got {box_length!r}")
    return length


def as_xy(positions, name="positions"):
    """Planar coordinates as an (N, 2) float64 array.

    Parameters
    ----------
    positions : array_like, shape (N, 2) or (N, 3)
        Coordinates (reduced units). A third column must be exactly zero (2-D model).
    name : str
        What the array is, for error messages.
    """
    xyz = np.asarray(positions, dtype=np.float64)
    if xyz.ndim != 2 or xyz.shape[1] not in (2, 3):
        raise ValueError(f"{name} must have shape (N, 2) or (N, 3), got {xyz.shape}")
    if xyz.shape[1] == 3 and np.any(xyz[:, 2] != 0.0):
        raise ValueError(f"{name} must lie in the plane z = 0")
    if not np.all(np.isfinite(xyz)):
        raise ValueError(f"{name} contain non-finite values")
    return np.ascontiguousarray(xyz[:, :2])


def ring_blocks(ring_index, n_monomers):
    """Validate ring membership and return where each ring starts and how long it is.

    Parameters
    ----------
    ring_index : array_like of int, shape (N,)
        Ring of each monomer. Rings are numbered 0 .. n_rings - 1 in order and the
        monomers of one ring are consecutive, i.e. ``ring_index`` is non-decreasing
        with steps of 0 or 1, starting at 0.
    n_monomers : int
        N, the number of rows of the positions array.

    Returns
    -------
    ring : ndarray of int64, shape (N,)
        The validated ring index.
    starts : ndarray of int64, shape (n_rings,)
        Index of the first monomer of each ring.
    counts : ndarray of int64, shape (n_rings,)
        Monomers per ring.
    """
    ring = np.asarray(ring_index)
    if ring.ndim != 1 or ring.shape[0] != n_monomers:
        raise ValueError(f"ring_index must have shape ({n_monomers},), got {ring.shape}")
    if n_monomers == 0:
        raise ValueError("at least one monomer is required")
    if not np.issubdtype(ring.dtype, np.integer):
        raise ValueError("ring_index must be an integer array")
    ring = ring.astype(np.int64)
    steps = np.diff(ring)
    if ring[0] != 0 or np.any((steps != 0) & (steps != 1)):
        raise ValueError(
            "ring_index must number the rings 0 .. n_rings - 1 in order, with the "
            "monomers of each ring consecutive"
        )
    counts = np.bincount(ring)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    return ring, starts, counts


def unique_pairs(first, second):
    """Distinct unordered pairs {i, j} with i != j as sorted (M, 2) rows, i < j.

    Parameters
    ----------
    first, second : array_like of int, shape (K,)
        Both members of K (possibly repeated, possibly reversed) pairs.

    Returns
    -------
    ndarray of int64, shape (M, 2)
        Rows (i, j) with i < j, sorted lexicographically, no duplicates.
    """
    first = np.asarray(first, dtype=np.int64)
    second = np.asarray(second, dtype=np.int64)
    keep = first != second
    low = np.minimum(first[keep], second[keep])
    high = np.maximum(first[keep], second[keep])
    if low.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    base = high.max() + 1
    keys = np.unique(low * base + high)
    return np.stack((keys // base, keys % base), axis=1)


def as_pairs(pairs):
    """Validate a neighbour list and return it as sorted unique (M, 2) rows, i < j.

    Parameters
    ----------
    pairs : array_like of int, shape (M, 2)
        Pairs of ring ids in either order; repeats are merged.
    """
    array = np.asarray(pairs)
    if array.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if array.ndim != 2 or array.shape[1] != 2 or not np.issubdtype(array.dtype, np.integer):
        raise ValueError(f"pairs must be an integer array of shape (M, 2), got {array.shape}")
    if np.any(array[:, 0] == array[:, 1]) or array.min() < 0:
        raise ValueError("pairs must join two different rings with non-negative ids")
    return unique_pairs(array[:, 0], array[:, 1])
