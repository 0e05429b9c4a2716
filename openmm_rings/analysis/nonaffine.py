"""Non-affine displacement D2min of rings between two frames (Falk and Langer 1998).

For ring i with neighbours j (pairs of frame A, SPEC section 6), d_ij is the
minimum-image centre-to-centre separation in each frame's own square box. The best
local affine map J (2 x 2) minimises sum_j |d_ij(B) - J d_ij(A)|^2; in closed form
J = X Y^-1 with X = sum_j d_ij(B) d_ij(A)^T and Y = sum_j d_ij(A) d_ij(A)^T. Then
D2min_i = (the minimum) / (number of neighbours of i), in reduced length squared.
"""

import numpy as np

from openmm_rings.geometry import minimum_image

from ._common import as_box_length, as_pairs, as_xy

SINGULAR_TOLERANCE = 1e-12
"""Y counts as singular when det Y <= SINGULAR_TOLERANCE * (trace Y)^2."""


def _sum_by_ring(source, tensors, n_rings):
    """Sum (K, 2, 2) tensors into (n_rings, 2, 2) by the ring in ``source``."""
    flat = tensors.reshape(-1, 4)
    sums = [np.bincount(source, weights=flat[:, k], minlength=n_rings) for k in range(4)]
    return np.stack(sums, axis=1).reshape(n_rings, 2, 2)


def d2min(centers_a, centers_b, neighbors, box_a, box_b):
    """D2min of every ring from frame A to frame B.

    Parameters
    ----------
    centers_a, centers_b : array_like, shape (n_rings, 2)
        Ring centres in frames A and B (reduced units), rings matched by index.
    neighbors : array_like of int, shape (M, 2)
        Neighbour pairs, usually frame A's Voronoi neighbours. Each pair makes each
        ring a neighbour of the other.
    box_a, box_b : float
        Box sides L of frames A and B (reduced units); square boxes.

    Returns
    -------
    ndarray, shape (n_rings,)
        D2min (reduced length squared); 0 for a locally affine motion. NaN for rings
        whose J is undetermined: fewer than 2 neighbours, or neighbours all on one
        line through the ring (Y singular, see :data:`SINGULAR_TOLERANCE`).
    """
    first = as_xy(centers_a, "centers_a")
    second = as_xy(centers_b, "centers_b")
    if first.shape != second.shape:
        raise ValueError(f"frames differ in ring count: {first.shape} vs {second.shape}")
    n_rings = first.shape[0]
    pairs = as_pairs(neighbors)
    if pairs.size and pairs.max() >= n_rings:
        raise ValueError(f"neighbors name ring {pairs.max()} but there are {n_rings} rings")
    source = np.concatenate((pairs[:, 0], pairs[:, 1]))
    target = np.concatenate((pairs[:, 1], pairs[:, 0]))
    sep_a = minimum_image(first[target] - first[source], as_box_length(box_a))
    sep_b = minimum_image(second[target] - second[source], as_box_length(box_b))
    x_sum = _sum_by_ring(source, sep_b[:, :, None] * sep_a[:, None, :], n_rings)
    y_sum = _sum_by_ring(source, sep_a[:, :, None] * sep_a[:, None, :], n_rings)
    count = np.bincount(source, minlength=n_rings)
    det = y_sum[:, 0, 0] * y_sum[:, 1, 1] - y_sum[:, 0, 1] * y_sum[:, 1, 0]
    trace = y_sum[:, 0, 0] + y_sum[:, 1, 1]
    solvable = (count >= 2) & (det > SINGULAR_TOLERANCE * trace**2)
    adjugate = np.empty_like(y_sum)
    adjugate[:, 0, 0] = y_sum[:, 1, 1]
    adjugate[:, 1, 1] = y_sum[:, 0, 0]
    adjugate[:, 0, 1] = -y_sum[:, 0, 1]
    adjugate[:, 1, 0] = -y_sum[:, 1, 0]
    safe_det = np.where(solvable, det, 1.0)
    strain = np.einsum("nij,njk->nik", x_sum, adjugate) / safe_det[:, None, None]
    residual = sep_b - np.einsum("kij,kj->ki", strain[source], sep_a)
    total = np.bincount(
        source, weights=np.einsum("ki,ki->k", residual, residual), minlength=n_rings
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        result = total / count
    result[~solvable] = np.nan
    return result
