"""The exact Hessian of an assembly's energy: a sparse (2N x 2N) float64 matrix.

Degrees of freedom are ordered (x_0, y_0, x_1, y_1, ...); z is not one (it stays 0).
Each term contributes the blocks its module in :mod:`openmm_rings.potential` provides:
a central pair (WCA, FENE) the 2 x 2 block h at (i, i) and (j, j) and -h at (i, j) and
(j, i); an angle its 6 x 6 block over (a, b, c), as nine 2 x 2 blocks. The 2 x 2 blocks
are summed per monomer pair into a block-sparse matrix and returned as CSR, symmetric to
rounding.

The exact zero modes (SPEC section 3) are the rigid motions of every cluster of rings in
contact only with each other (a ring without a contact is such a cluster; a single
cluster spanning the box keeps only the two global translations): :func:`zero_modes`
returns them as an orthonormal basis.
"""

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from openmm_rings import reference
from openmm_rings.analysis import unwrap_rings
from openmm_rings.geometry import minimum_image, wrap


def hessian(topology, constants, positions, box_length):
    """The Hessian d^2 U / dx dx^T over the x, y coordinates, in double precision.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
        Monomer coordinates (reduced units); need not be wrapped.
    box_length : float

    Returns
    -------
    scipy.sparse.csr_matrix, shape (2N, 2N)
        Reduced units (energy / length^2).

    Raises
    ------
    openmm_rings.BondBrokenError
        If any bond is at or beyond R_F.
    """
    rows, cols, blocks = block_contributions(
        *reference.terms(topology, constants, positions, box_length))
    return _summed_blocks(rows, cols, blocks, topology.n_monomers)


def block_contributions(pair, bond, angle):
    """Every term's 2 x 2 Hessian blocks and the monomer pair (row, col) each adds to.

    Parameters
    ----------
    pair, bond : openmm_rings.potential.CentralTerms
    angle : openmm_rings.potential.bending.AngleTerms

    Returns
    -------
    rows, cols : ndarray of int, shape (B,)
    blocks : ndarray, shape (B, 2, 2)
        Unsummed: a monomer pair appears once per term that couples it. The order of
        the blocks depends only on the terms' pair, bond and angle lists.
    """
    rows, cols, blocks = [], [], []
    for term in (pair, bond):
        h = term.hessian_blocks()
        i, j = term.pairs[:, 0], term.pairs[:, 1]
        rows += [i, j, i, j]
        cols += [i, j, j, i]
        blocks += [h, h, -h, -h]
    for (a, b), block in angle.hessian_pairs().items():
        rows.append(angle.angles[:, a])
        cols.append(angle.angles[:, b])
        blocks.append(block)
    return np.concatenate(rows), np.concatenate(cols), np.concatenate(blocks)


def _summed_blocks(rows, cols, blocks, n):
    """CSR matrix (2n, 2n) of 2 x 2 ``blocks`` at monomer (row, col), duplicates added.

    Summed per monomer pair (one sort of M keys, four bincounts) rather than per scalar
    entry: four times fewer indices than a scalar COO matrix.
    """
    keys = rows.astype(np.int64) * n + cols
    unique, inverse = np.unique(keys, return_inverse=True)
    data = np.empty((len(unique), 2, 2))
    for a in range(2):
        for b in range(2):
            data[:, a, b] = np.bincount(inverse, blocks[:, a, b], len(unique))
    block_rows = unique // n
    indptr = np.searchsorted(block_rows, np.arange(n + 1))
    matrix = sp.bsr_matrix((data, unique % n, indptr), shape=(2 * n, 2 * n))
    return matrix.tocsr()


def ring_clusters(topology, constants, positions, box_length):
    """Clusters of rings in contact: connected components of the ring contact graph.

    Two rings are in contact when any monomer pair between them is closer than the
    WCA cutoff (SPEC section 5). A ring without a contact is a cluster of its own.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
    box_length : float

    Returns
    -------
    ndarray of int, shape (n_rings,)
        Cluster label of each ring, 0 ... n_clusters - 1.
    """
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    return connected_components(_contact_graph(topology, constants, xy, box_length)[1],
                                directed=False)[1]


def _contact_graph(topology, constants, xy, box_length):
    """Monomer pairs of different rings within the cutoff, shape (M, 2), and the ring
    contact graph (CSR, n_rings x n_rings, symmetric)."""
    pairs, _ = reference.pair_terms(xy, box_length, constants)
    ring = topology.ring_index
    pairs = pairs[ring[pairs[:, 0]] != ring[pairs[:, 1]]]
    a, b = ring[pairs[:, 0]], ring[pairs[:, 1]]
    n = topology.n_rings
    graph = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    return pairs, (graph + graph.T).tocsr()


def free_rings(topology, constants, positions, box_length):
    """Rings without a contact (clusters of one ring), ascending indices."""
    labels = ring_clusters(topology, constants, positions, box_length)
    return np.flatnonzero(np.bincount(labels)[labels] == 1)


def zero_modes(topology, constants, positions, box_length, matrix=None, tolerance=None):
    """Orthonormal basis of the Hessian's exact zero modes (SPEC section 3).

    SPEC names the two global translations and the three rigid modes of each ring
    without a contact. The same holds for any cluster of rings in contact with each
    other and with no other ring (:func:`ring_clusters`): nothing it touches resists
    its rigid motion. So each cluster contributes its two translations (whose sum over
    clusters is the global translation) and its rotation about its centre, unless the
    cluster wraps the periodic box (then the rotation strains it: the rotation is kept
    only where ``|H r| < tolerance`` for the unit rotation r). With one cluster of rings
    this is SPEC's count; the general rule matters in unjammed states, where touching
    pairs of rings would otherwise pass for soft modes with lambda ~ 1e-14.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
    box_length : float
    matrix : scipy.sparse matrix, optional
        The Hessian at ``positions`` (computed when needed and not given).
    tolerance : float, optional
        Largest |H r| of a rotation kept as a zero mode; 1e-8 x max diag H by default.

    Returns
    -------
    scipy.sparse.csc_matrix, shape (2N, k)
        Orthonormal columns (disjoint supports, or orthogonal within a cluster).
    """
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    pairs, graph = _contact_graph(topology, constants, xy, box_length)
    labels = connected_components(graph, directed=False)[1]
    monomer_label = labels[topology.ring_index]
    rows, cols, values = [], [], []
    rotations = []

    def add(monomers, vectors):
        """One column: ``vectors`` (len(monomers), 2) on ``monomers``, normalised."""
        rows.append((2 * monomers[:, None] + np.arange(2)).ravel())
        cols.append(np.full(2 * len(monomers), len(rows) - 1))
        values.append((vectors / np.linalg.norm(vectors)).ravel())

    whole = _unwrapped_clusters(topology, xy, box_length, pairs, graph)
    for label in range(labels.max() + 1):
        members = np.flatnonzero(monomer_label == label)
        for axis in range(2):
            add(members, np.eye(2)[np.full(len(members), axis)])
        rel = whole[members] - whole[members].mean(axis=0)
        add(members, np.column_stack([-rel[:, 1], rel[:, 0]]))
        rotations.append(len(rows) - 1)
    n = 2 * topology.n_monomers
    modes = sp.csc_matrix((np.concatenate(values), (np.concatenate(rows),
                                                    np.concatenate(cols))), shape=(n, len(rows)))
    if matrix is None:
        matrix = hessian(topology, constants, xy, box_length)
    if tolerance is None:
        tolerance = 1e-8 * matrix.diagonal().max()
    residual = np.sqrt(np.asarray((matrix @ modes[:, rotations]).power(2).sum(axis=0))).ravel()
    keep = np.ones(modes.shape[1], dtype=bool)
    keep[np.array(rotations)[residual >= tolerance]] = False
    return modes[:, np.flatnonzero(keep)]


def _unwrapped_clusters(topology, xy, box_length, pairs, graph):
    """Coordinates with every cluster made whole, shape (N, 2); ``pairs`` and ``graph``
    as :func:`_contact_graph` returns them.

    Rings are made whole bond by bond (:func:`openmm_rings.analysis.unwrap_rings`); then
    each ring is shifted by whole box lengths so that one contact with the ring it was
    reached from (breadth first over the ring contact graph) is at minimum image.
    """
    whole = unwrap_rings(xy, topology.ring_index, box_length)
    if len(pairs) == 0:
        return whole
    ring, n = topology.ring_index, topology.n_rings
    a, b = ring[pairs[:, 0]], ring[pairs[:, 1]]
    link = {}  # (ring, ring) -> one monomer pair of theirs in contact
    columns = (a.tolist(), b.tolist(), pairs[:, 0].tolist(), pairs[:, 1].tolist())
    for ra, rb, i, j in zip(*columns, strict=True):
        link.setdefault((ra, rb), (i, j))
        link.setdefault((rb, ra), (j, i))
    seen = np.zeros(n, dtype=bool)
    offsets, sizes = topology.ring_offsets, topology.ring_sizes
    for root in range(n):
        if seen[root]:
            continue
        order, parent = breadth_first_order(graph, root, directed=False)
        seen[order] = True
        for k in order[1:].tolist():
            i, j = link[(int(parent[k]), k)]
            target = whole[i] + minimum_image(xy[j] - xy[i], box_length)
            members = slice(offsets[k], offsets[k] + sizes[k])
            whole[members] += np.round((target - whole[j]) / box_length) * box_length
    return whole
