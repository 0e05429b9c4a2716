"""Energy, forces and Hessian on a Verlet candidate list, with a fixed sparsity pattern.

The trust-region stage (:mod:`.trust`) evaluates the float64 model and its exact Hessian
hundreds of times per quasistatic step at nearby states. Two things are the same from one
evaluation to the next as long as no monomer has moved more than half the skin since the
list was built: the WCA candidate pairs (every pair within r_c + skin at the build), and
with them the positions of the Hessian's nonzero entries. This module keeps both:

- the energy and forces are :func:`openmm_rings.reference.terms` on the candidate pairs,
  summed by :func:`openmm_rings.reference.sum_terms` (WCA is exactly zero past the
  cutoff, so the sums are the same as over the pairs within the cutoff; no KD-tree per
  evaluation), and the terms of the last state are kept for its Hessian;
- the Hessian is returned as the upper triangle in CSC form on a pattern fixed per build
  (entries of pairs past the cutoff are explicit zeros), its values summed from the
  terms' 2 x 2 blocks (:func:`openmm_rings.hessian.block_contributions`) by one
  precomputed scatter. A fixed pattern lets the sparse factorization reuse its ordering
  and elimination tree (:class:`.factor.PatternFactor`).

Both agree with :meth:`openmm_rings.Assembly.evaluate` and
:meth:`openmm_rings.Assembly.hessian` to rounding (tests/minimize/test_trust.py).
"""

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from openmm_rings import reference
from openmm_rings.geometry import minimum_image, row_dot, rows, wrap
from openmm_rings.hessian import block_contributions


class VerletModel:
    """The float64 model of one assembly on a Verlet list, rebuilt when due.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    skin : float
        Verlet skin (reduced length): candidates are the pairs within r_c + ``skin``;
        the list is rebuilt once any monomer has moved more than ``skin / 2``.

    Attributes
    ----------
    builds : int
        Lists (and Hessian patterns) built so far.
    pattern : object
        A token of the current build's Hessian pattern (a new object at every build).
    """

    def __init__(self, assembly, skin=0.5):
        self.assembly = assembly
        self.skin = float(skin)
        self.builds = 0
        self.pattern = None
        self._origin = None
        self._box_length = None
        self._last = None
        self._anchor = None
        self._pairs = None

    def evaluate(self, positions, box_length):
        """:class:`openmm_rings.reference.Evaluation` of ``positions`` (N, 3), wrapped."""
        terms = self._terms(positions, box_length)
        return reference.sum_terms(*terms, self.assembly.n_monomers, box_length)

    def upper_hessian(self, positions, box_length):
        """The Hessian's upper triangle (diagonal included) on this build's pattern.

        Returns
        -------
        scipy.sparse.csc_matrix, shape (2N, 2N)
            Same ``indices`` and ``indptr`` for every call between two builds.
        """
        terms = self._terms(positions, box_length)
        self._anchor = self._last
        _, _, blocks = block_contributions(*terms)
        data = np.bincount(self._slots, np.take(blocks.reshape(-1), self._kept),
                           len(self._indices))
        n = 2 * self.assembly.n_monomers
        return sp.csc_matrix((data, self._indices, self._indptr), shape=(n, n))

    def energy_change(self, positions, step, box_length):
        """U(positions + step) - U(positions), term by term
        (:func:`openmm_rings.reference.energy_change`), to a state the current list
        covers (the state evaluated last, or one :meth:`covers`).

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            The start x, best the state of the last :meth:`upper_hessian` (whose terms
            are kept).
        step : ndarray, shape (N, 2)
            That state's unwrapped coordinates minus x, as floats.
        box_length : float

        Returns
        -------
        change, scale : float
        """
        asm = self.assembly
        anchor = self._anchor
        if (anchor is None or anchor[1] != box_length
                or not np.array_equal(anchor[0], positions)):
            return reference.change_along(asm.topology, asm.constants, positions, step,
                                          box_length, self._pairs)
        terms = anchor[2]
        if terms[0].pairs is not self._pairs:  # the trial rebuilt the list: both lists
            union = reference.union_pairs(asm.n_monomers, terms[0].pairs, self._pairs)
            terms = reference.terms(asm.topology, asm.constants, positions, box_length, union)
        return reference.energy_change(*terms, step, asm.constants)

    @property
    def candidates(self):
        """Candidate pairs of the current build (M)."""
        return len(self._pairs)

    def entering(self, positions, step):
        """Candidate pairs outside the WCA cutoff at ``positions`` and inside it at
        ``positions + step``, or None where ``positions`` is not the state of the last
        :meth:`upper_hessian` on the current list.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
        step : ndarray, shape (N, 2)

        Returns
        -------
        ndarray of bool, shape (M,) or None
            Over the candidate pairs of this build.
        """
        pair = self._anchor_pairs(positions)
        if pair is None:
            return None
        delta = rows(step, pair.pairs[:, 0]) - rows(step, pair.pairs[:, 1])
        q0 = row_dot(pair.d, pair.d)
        q1 = q0 + 2.0 * row_dot(pair.d, delta) + row_dot(delta, delta)
        cut2 = self.assembly.constants.wca_cutoff ** 2
        return (q0 >= cut2) & (q1 < cut2)

    def outside(self, positions):
        """Candidate pairs at or past the WCA cutoff at ``positions`` (bool, shape (M,)),
        or None as for :meth:`entering`."""
        pair = self._anchor_pairs(positions)
        if pair is None:
            return None
        return row_dot(pair.d, pair.d) >= self.assembly.constants.wca_cutoff ** 2

    def normal_stiffness(self, positions, stiffness):
        """Data of :meth:`upper_hessian`'s pattern holding k_p n_p n_p^T on each
        candidate pair p, n_p its unit separation at ``positions``: the Hessian of
        springs k_p / 2 (n_p . (dr_i - dr_j))^2 across the pairs.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            The state of the last :meth:`upper_hessian` on the current list.
        stiffness : ndarray, shape (M,)
            k_p >= 0 per candidate pair of this build (reduced energy / length^2).

        Returns
        -------
        ndarray, shape (nnz,)
            To add to the ``data`` of the upper triangle (same pattern).
        """
        pair = self._anchor_pairs(positions)
        if pair is None:
            raise ValueError("positions is not the state of the last Hessian on this list")
        on = np.nonzero(stiffness > 0.0)[0]
        d = rows(pair.d, on)
        n = d / np.sqrt(row_dot(d, d))[:, None]
        h = (stiffness[on, None, None] * n[:, :, None] * n[:, None, :]).reshape(-1, 4)
        data = np.zeros(len(self._indices))
        m = len(self._pairs)
        for t, sign in enumerate((1.0, 1.0, -1.0, -1.0)):  # blocks (i,i), (j,j), (i,j), (j,i)
            slots = self._scalar_slots[(4 * (t * m + on))[:, None] + np.arange(4)]
            kept = slots >= 0
            np.add.at(data, slots[kept], sign * h[kept])
        return data

    def _anchor_pairs(self, positions):
        """The pair terms of the last Hessian's state if that is ``positions`` and they are
        on the current list, else None."""
        anchor = self._anchor
        if (anchor is None or anchor[2][0].pairs is not self._pairs
                or not np.array_equal(anchor[0], positions)):
            return None
        return anchor[2][0]

    def diagonal_slots(self):
        """Indices of the diagonal entries in the data of :meth:`upper_hessian`, shape (2N,)."""
        return self._diagonal

    def _terms(self, positions, box_length):
        """:func:`openmm_rings.reference.terms` on the candidate pairs; the last state's
        are kept, so that the Hessian of a state just evaluated (an accepted trial step)
        does not compute them again."""
        last = self._last
        if (last is not None and last[1] == box_length
                and np.array_equal(last[0], positions)):
            return last[2]
        self._ensure(positions, box_length)
        asm = self.assembly
        terms = reference.terms(asm.topology, asm.constants, positions, box_length,
                                self._pairs)
        self._last = (np.array(positions, dtype=float), box_length, terms)
        return terms

    def covers(self, positions, box_length):
        """Whether the current list serves ``positions`` (N, 3): no monomer has moved
        more than half the skin since the build, in a box of the same side."""
        if self._origin is None or box_length != self._box_length:
            return False
        moved = minimum_image(np.asarray(positions, dtype=float)[:, :2] - self._origin,
                              box_length)
        return bool(np.max(row_dot(moved, moved)) < (0.5 * self.skin) ** 2)

    def _ensure(self, positions, box_length):
        if not self.covers(positions, box_length):
            xy = np.asarray(positions, dtype=float)[:, :2]
            self._build(wrap(xy, box_length), float(box_length))

    def _build(self, xy, box_length):
        asm = self.assembly
        reach = asm.constants.wca_cutoff + self.skin
        if reach >= 0.5 * box_length:
            raise ValueError(f"the box (L = {box_length}) is too small for a Verlet list "
                             f"of reach {reach}")
        pairs = cKDTree(xy, boxsize=box_length).query_pairs(reach, output_type="ndarray")
        self._pairs = pairs.reshape(-1, 2).astype(np.int64)
        rows, cols, _ = block_contributions(
            *reference.terms(asm.topology, asm.constants, xy, box_length, self._pairs))
        # scalar entry (2 I + a, 2 J + b) of every block, kept where row <= col
        a = np.array([0, 0, 1, 1])
        b = np.array([0, 1, 0, 1])
        r = (2 * rows[:, None] + a).ravel()
        c = (2 * cols[:, None] + b).ravel()
        kept = np.nonzero(r <= c)[0]
        n = 2 * asm.n_monomers
        keys = c[kept] * n + r[kept]  # column-major: CSC order
        unique, slots = np.unique(keys, return_inverse=True)
        self._kept, self._slots = kept, slots
        # the data slot of every scalar of every block (-1: below the diagonal); the
        # pair blocks come first, (i,i), (j,j), (i,j), (j,i), each over every pair
        self._scalar_slots = np.full(len(r), -1, dtype=np.int64)
        self._scalar_slots[kept] = slots
        self._indices = (unique % n).astype(np.int32)
        self._indptr = np.searchsorted(unique // n, np.arange(n + 1)).astype(np.int32)
        self._diagonal = np.searchsorted(unique, np.arange(n) * (n + 1))
        self._origin, self._box_length = xy, box_length
        self.builds += 1
        self.pattern = object()
