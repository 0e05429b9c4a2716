"""The exact Hessian of an assembly's energy: a sparse (2N x 2N) float64 matrix.

Degrees of freedom are ordered (x_0, y_0, x_1, y_1, ...); z is not one (it stays 0).
Each term contributes the blocks its module in :mod:`openmm_rings.potential` provides:
a central pair (WCA, FENE) the 2 x 2 block h at (i, i) and (j, j) and -h at (i, j) and
(j, i); an angle its 6 x 6 block over (a, b, c). Blocks are summed as COO triplets into
a CSR matrix (duplicates added), so the matrix is symmetric to rounding.

The exact zero modes (SPEC section 3) are the two global translations and, for every
ring without a contact, its own two translations and its rotation about its centre:
:func:`zero_modes` returns them as an orthonormal basis.
"""

import numpy as np
import scipy.sparse as sp

from openmm_rings import reference
from openmm_rings.geometry import minimum_image, wrap

_PAIR_SIGNS = np.array([[1.0, -1.0], [-1.0, 1.0]])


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
    pair, bond, angle = reference.terms(topology, constants, positions, box_length)
    rows, cols, values = [], [], []
    for term in (pair, bond):
        h = term.hessian_blocks()[:, None, :, None, :] * _PAIR_SIGNS[None, :, None, :, None]
        _add_blocks(term.pairs, h.reshape(len(h), 4, 4), rows, cols, values)
    _add_blocks(angle.angles, angle.hessian_blocks(), rows, cols, values)
    n = 2 * topology.n_monomers
    matrix = sp.coo_matrix((np.concatenate(values), (np.concatenate(rows),
                                                     np.concatenate(cols))), shape=(n, n))
    return matrix.tocsr()


def _add_blocks(particles, blocks, rows, cols, values):
    """COO triplets of dense blocks over the x, y of ``particles``, shape (M, k)."""
    dof = (2 * particles[:, :, None] + np.arange(2)[None, None, :]).reshape(len(particles), -1)
    size = dof.shape[1]
    rows.append(np.repeat(dof, size, axis=1).ravel())
    cols.append(np.tile(dof, (1, size)).ravel())
    values.append(blocks.reshape(len(particles), size * size).ravel())


def free_rings(topology, constants, positions, box_length):
    """Rings without a contact: no monomer closer than the WCA cutoff to another ring's.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
    box_length : float

    Returns
    -------
    ndarray of int
        Ring indices, ascending.
    """
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    pairs, _ = reference.pair_terms(xy, box_length, constants)
    ring = topology.ring_index
    between = ring[pairs[:, 0]] != ring[pairs[:, 1]]
    touching = np.zeros(topology.n_rings, dtype=bool)
    touching[ring[pairs[between].ravel()]] = True
    return np.flatnonzero(~touching)


def zero_modes(topology, constants, positions, box_length):
    """Orthonormal basis of the Hessian's exact zero modes (SPEC section 3).

    The two global translations and, for each ring without a contact
    (:func:`free_rings`), its two translations and its rotation about its centre. The
    free rings' modes have disjoint supports; the global translations, restricted to
    the monomers of rings in contact, complete the set orthogonally (they are dropped
    when every ring is free: they are then sums of the rings' translations).

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
    box_length : float

    Returns
    -------
    scipy.sparse.csc_matrix, shape (2N, k)
        Orthonormal columns: k = 3 n_free + 2 (k = 3 n_free when every ring is free).
    """
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    free = free_rings(topology, constants, xy, box_length)
    offsets, sizes = topology.ring_offsets, topology.ring_sizes
    rows, cols, values = [], [], []

    def add(monomers, vectors):
        """One column: ``vectors`` (len(monomers), 2) on ``monomers``, normalised."""
        rows.append((2 * monomers[:, None] + np.arange(2)).ravel())
        cols.append(np.full(2 * len(monomers), len(rows) - 1))
        values.append((vectors / np.linalg.norm(vectors)).ravel())

    in_contact = np.ones(topology.n_monomers, dtype=bool)
    for k in free:
        members = np.arange(offsets[k], offsets[k] + sizes[k])
        in_contact[members] = False
        steps = minimum_image(np.diff(xy[members], axis=0), box_length)
        whole = np.vstack([np.zeros((1, 2)), np.cumsum(steps, axis=0)])
        rel = whole - whole.mean(axis=0)
        for axis in range(2):
            add(members, np.eye(2)[np.full(len(members), axis)])
        add(members, np.column_stack([-rel[:, 1], rel[:, 0]]))
    contacting = np.flatnonzero(in_contact)
    if len(contacting):
        for axis in range(2):
            add(contacting, np.eye(2)[np.full(len(contacting), axis)])
    return sp.csc_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(2 * topology.n_monomers, len(rows)))
