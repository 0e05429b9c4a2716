"""Ring geometry and overlap-free placement of rings in a periodic square box."""

import numpy as np
from scipy.optimize import minimize
from scipy.spatial import cKDTree

from openmm_rings.errors import ParameterError


def circumradius(n_monomers, bond_length):
    """Circumradius of a regular polygon, ``b / (2 sin(pi / n))``.

    Parameters
    ----------
    n_monomers : int or ndarray of int
        Number of vertices n.
    bond_length : float
        Side b (reduced units).
    """
    return bond_length / (2.0 * np.sin(np.pi / np.asarray(n_monomers)))


def regular_polygon(n_monomers, bond_length, center=(0.0, 0.0), angle=0.0):
    """Vertices of a regular polygon, counter-clockwise.

    Parameters
    ----------
    n_monomers : int
        Number of vertices.
    bond_length : float
        Side length (reduced units).
    center : array-like, shape (2,)
        Centre of the polygon.
    angle : float
        Polar angle of the first vertex (radians).

    Returns
    -------
    ndarray, shape (n_monomers, 2)
    """
    t = angle + 2.0 * np.pi * np.arange(n_monomers) / n_monomers
    r = circumradius(n_monomers, bond_length)
    return np.asarray(center, dtype=float) + r * np.column_stack([np.cos(t), np.sin(t)])


def row_dot(a, b):
    """Row-wise dot products of two (M, 2) arrays, shape (M,).

    Equal bit for bit to ``np.sum(a * b, axis=1)`` (a sum of two products is rounded
    the same either way) and about 10x faster: numpy's reduction along an axis of length
    2 costs 0.48 ms for 10^4 rows, the two products and one sum 0.044 ms; the float64
    model evaluates it ~8 times per evaluation.
    """
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]


def rows(a, index):
    """``a[index]``: the rows of a 2-D array at an integer index array, shape (M, d).

    Equal bit for bit to fancy indexing and, through ``np.take``, ~25x faster on the
    model's (N, 2) arrays: 0.36 ms against 0.014 ms for 10^4 rows, and the float64 model
    gathers ~8 such sets per evaluation.
    """
    return np.take(a, index, axis=0)


def wrap(positions, box_length):
    """Wrap coordinates into [0, L) (every column; z = 0 is left at 0).

    Parameters
    ----------
    positions : ndarray, shape (N, d)
    box_length : float

    Returns
    -------
    ndarray, shape (N, d)
    """
    wrapped = positions - box_length * np.floor(positions / box_length)
    return np.where(wrapped >= box_length, wrapped - box_length, wrapped)


def minimum_image(vectors, box_length):
    """Minimum-image convention for separation vectors in a periodic square box."""
    return vectors - box_length * np.round(vectors / box_length)


PLACEMENTS = ("lattice", "random")


def place_disks(radii, box_length, rng, attempts=10, start="lattice"):
    """Centres of non-overlapping disks in a periodic square box.

    With ``start="lattice"`` disks start on a square lattice (random assignment of
    disks to sites); with ``start="random"`` at uniformly random centres, which gives
    a disordered packing. If the start overlaps, overlaps are removed by
    minimising a harmonic overlap energy, which has zero-energy solutions at any
    packing fraction well below random close packing; a start that jams is retried
    from uniformly random centres, up to ``attempts`` times in all.

    Parameters
    ----------
    radii : ndarray, shape (n,)
        Exclusion radii (reduced units): disks i and j end at least
        ``radii[i] + radii[j]`` apart.
    box_length : float
        Box side L.
    rng : numpy.random.Generator
        Seeded generator (site assignment, random restarts).
    attempts : int
        Starts to try before giving up.
    start : {"lattice", "random"}
        Where the disks start.

    Returns
    -------
    ndarray, shape (n, 2)
        Disk centres in [0, L).

    Raises
    ------
    ParameterError
        ``density``, if the disks cannot be placed without overlap.
    """
    radii = np.asarray(radii, dtype=float)
    n = len(radii)
    n_side = int(np.ceil(np.sqrt(n)))
    spacing = box_length / n_side
    grid = (np.arange(n_side) + 0.5) * spacing
    sites = np.stack(np.meshgrid(grid, grid, indexing="ij"), axis=-1).reshape(-1, 2)
    if start not in PLACEMENTS:
        raise ParameterError("placement", f"must be one of {', '.join(PLACEMENTS)}, got {start!r}")
    if start == "random":
        centers = rng.uniform(0.0, box_length, size=(n, 2))
    else:
        centers = sites[rng.permutation(len(sites))[:n]]
        if spacing >= 2.0 * radii.max():
            return centers
    phi = np.pi * np.sum(radii**2) / box_length**2
    if 4.0 * radii.max() >= box_length:
        raise ParameterError("density", "too high: the box is less than two rings across")
    for _ in range(attempts):
        flat = _relax_overlaps(centers.ravel(), radii * (1.0 + 1e-6), box_length)
        centers = wrap(flat.reshape(n, 2), box_length)
        if _worst_overlap(centers, radii, box_length) == 0.0:
            return centers
        centers = rng.uniform(0.0, box_length, size=(n, 2))
    raise ParameterError(
        "density",
        f"too high to place the rings without overlap (their exclusion disks would"
        f" cover {phi:.3f} of the box); lower the starting density or packing fraction",
    )


def _pairs_within(centers, box_length, distance):
    tree = cKDTree(np.mod(centers, box_length), boxsize=box_length)
    return tree.query_pairs(distance, output_type="ndarray")


def _overlaps(centers, radii, box_length):
    pairs = _pairs_within(centers, box_length, 2.0 * radii.max())
    i, j = pairs[:, 0], pairs[:, 1]
    d = minimum_image(centers[i] - centers[j], box_length)
    r = np.linalg.norm(d, axis=1)
    overlap = radii[i] + radii[j] - r
    keep = overlap > 0
    return i[keep], j[keep], d[keep], r[keep], overlap[keep]


def _worst_overlap(centers, radii, box_length):
    overlap = _overlaps(centers, radii, box_length)[4]
    return overlap.max() if len(overlap) else 0.0


def _relax_overlaps(flat, radii, box_length):
    def energy(x):
        centers = x.reshape(-1, 2)
        i, j, d, r, overlap = _overlaps(centers, radii, box_length)
        push = (overlap / r)[:, None] * d
        grad = np.zeros_like(centers)
        np.add.at(grad, i, -push)
        np.add.at(grad, j, push)
        return 0.5 * np.sum(overlap**2), grad.ravel()

    for _ in range(20):
        result = minimize(
            energy,
            flat,
            jac=True,
            method="L-BFGS-B",
            options={"maxiter": 20000, "gtol": 0.0, "ftol": 0.0},
        )
        flat = result.x
        if result.fun == 0.0:
            break
    return flat
