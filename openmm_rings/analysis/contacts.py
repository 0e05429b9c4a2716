"""Ring contact network and mean contact number Z (SPEC section 5).

Rings i != j are in contact when any monomer of i and any monomer of j are closer than
the WCA cutoff 2^(1/6) (minimum image in the square periodic box). Z is the mean number
of rings in contact per ring, 2 M / n_rings for M contacting pairs; every ring counts in
the mean, rattlers included.
"""

import numpy as np
from scipy.spatial import cKDTree

from openmm_rings.geometry import minimum_image, wrap
from openmm_rings.model import WCA_CUTOFF_FACTOR as WCA_CUTOFF

from ._common import as_box_length, as_pairs, as_xy, ring_blocks, unique_pairs


def ring_contacts(positions, ring_index, box_length, cutoff=WCA_CUTOFF):
    """Pairs of rings with at least one monomer pair closer than ``cutoff``.

    Parameters
    ----------
    positions : array_like, shape (N, 2) or (N, 3)
        Monomer coordinates (reduced units), z = 0, wrapped or not.
    ring_index : array_like of int, shape (N,)
        Ring of each monomer, numbered 0 .. n_rings - 1, each ring's monomers consecutive.
    box_length : float
        Side L of the square periodic box (reduced units).
    cutoff : float
        Contact distance (reduced units); a monomer pair is a contact when its
        minimum-image distance is strictly below it. Must be below L / 2.

    Returns
    -------
    ndarray of int64, shape (M, 2)
        Contacting ring pairs (i, j), i < j, sorted, without repeats.
    """
    xy = as_xy(positions)
    length = as_box_length(box_length)
    ring, _, _ = ring_blocks(ring_index, xy.shape[0])
    if not 0.0 < cutoff < 0.5 * length:
        raise ValueError(f"cutoff must lie in (0, L/2) = (0, {0.5 * length}), got {cutoff}")
    inside = wrap(xy, length)
    tree = cKDTree(inside, boxsize=length)
    close = tree.query_pairs(r=cutoff, output_type="ndarray")
    first, second = close[:, 0], close[:, 1]
    between = ring[first] != ring[second]
    first, second = first[between], second[between]
    # query_pairs keeps distances equal to r; the contact definition is strict.
    separation = minimum_image(inside[second] - inside[first], length)
    strict = np.einsum("ij,ij->i", separation, separation) < cutoff**2
    return unique_pairs(ring[first[strict]], ring[second[strict]])


def contact_numbers(pairs, n_rings):
    """Number of rings in contact with each ring.

    Parameters
    ----------
    pairs : array_like of int, shape (M, 2)
        Contacting ring pairs, as returned by :func:`ring_contacts`.
    n_rings : int
        Number of rings in the frame.

    Returns
    -------
    ndarray of int64, shape (n_rings,)
        Contacts of each ring.
    """
    pairs = as_pairs(pairs)
    if pairs.size and pairs.max() >= n_rings:
        raise ValueError(f"pairs name ring {pairs.max()} but n_rings = {n_rings}")
    return np.bincount(pairs.ravel(), minlength=n_rings)


def mean_contact_number(pairs, n_rings):
    """Mean number of contacting rings per ring, Z = 2 M / n_rings.

    Parameters
    ----------
    pairs : array_like of int, shape (M, 2)
        Contacting ring pairs, as returned by :func:`ring_contacts`.
    n_rings : int
        Number of rings in the frame (rings without contacts count).

    Returns
    -------
    float
        Z (dimensionless).
    """
    return float(contact_numbers(pairs, n_rings).sum() / n_rings)


def load_bearing(pairs, n_rings, min_contacts=2):
    """Rings left after rattlers are removed, recursively.

    A ring with fewer than ``min_contacts`` contacts cannot be held in place by its
    neighbours (a rattler); removing it can leave a neighbour with too few, so rings are
    removed until every ring left has at least ``min_contacts`` contacts among the rings
    left (the ``min_contacts``-core of the contact network). The paper and SPEC count
    rattlers in Z; this is the count that jamming studies of disks usually quote.

    Parameters
    ----------
    pairs : array_like of int, shape (M, 2)
        Contacting ring pairs, as returned by :func:`ring_contacts`.
    n_rings : int
    min_contacts : int
        Fewest contacts of a load-bearing ring (2: a ring held by two opposite forces
        counts; 3: d + 1, the rattler criterion for frictionless disks in 2-D).

    Returns
    -------
    kept : ndarray of bool, shape (n_rings,)
        The load-bearing rings.
    z : float
        Their mean number of contacts with each other, 2 M' / n' (nan if none is left).
    """
    pairs = as_pairs(pairs)
    kept = np.ones(n_rings, dtype=bool)
    while True:
        inside = pairs[kept[pairs[:, 0]] & kept[pairs[:, 1]]]
        counts = np.bincount(inside.ravel(), minlength=n_rings)
        loose = kept & (counts < min_contacts)
        if not loose.any():
            break
        kept &= ~loose
    z = 2.0 * len(inside) / kept.sum() if kept.any() else float("nan")
    return kept, float(z)
