"""Connectivity of an assembly of closed rings: ring membership, bonds and angles.

Monomers of one ring are consecutive; monomer k of a ring is bonded to k + 1, and the
last to the first. Every consecutive triple (k - 1, k, k + 1), wrapping round the
ring, carries a bending term with its ring's stiffness.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True, eq=False)
class RingTopology:
    """Index arrays of an assembly's rings.

    Parameters
    ----------
    ring_sizes : ndarray of int, shape (n_rings,)
        Monomers per ring.
    ring_K : ndarray of float, shape (n_rings,)
        Bending stiffness of each ring (reduced energy units).
    """

    ring_sizes: np.ndarray
    ring_K: np.ndarray

    @property
    def n_rings(self):
        """Number of rings."""
        return len(self.ring_sizes)

    @property
    def n_monomers(self):
        """Total number of monomers N."""
        return int(self.ring_sizes.sum())

    @cached_property
    def ring_offsets(self):
        """Index of each ring's first monomer, shape (n_rings,)."""
        return np.concatenate([[0], np.cumsum(self.ring_sizes)[:-1]]).astype(np.int64)

    @cached_property
    def ring_index(self):
        """Ring of each monomer, shape (N,)."""
        return np.repeat(np.arange(self.n_rings), self.ring_sizes)

    def _next_in_ring(self, shift):
        idx = np.arange(self.n_monomers)
        ring = self.ring_index
        offset = self.ring_offsets[ring]
        size = self.ring_sizes[ring]
        return offset + (idx - offset + shift) % size

    @cached_property
    def bonds(self):
        """Bonded pairs (k, k + 1), one per monomer, shape (N, 2)."""
        return np.column_stack([np.arange(self.n_monomers), self._next_in_ring(1)])

    @cached_property
    def angles(self):
        """Bending triples (k - 1, k, k + 1), one per monomer, shape (N, 3)."""
        return np.column_stack(
            [self._next_in_ring(-1), np.arange(self.n_monomers), self._next_in_ring(1)]
        )

    @cached_property
    def angle_K(self):
        """Stiffness of each bending triple, shape (N,)."""
        return self.ring_K[self.ring_index]
