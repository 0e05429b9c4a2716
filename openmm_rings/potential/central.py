"""Central pair terms U(r) = phi(q), q = r^2: forces, virial and Hessian blocks, float64.

With d = r_i - r_j (minimum image) and phi', phi'' the derivatives in q,

    F_i = -F_j = -2 phi' d,         r . F = d . F_i = -2 phi' q,
    d^2 U / dd dd^T = 2 phi' I + 4 phi'' d d^T        (the 2 x 2 block h),

and the 4 x 4 Hessian block over (r_i, r_j) is [[h, -h], [-h, h]]. A term module
(:mod:`.wca`, :mod:`.fene`) provides ``phi(q, constants) -> (phi, phi', phi'')`` and
``phi_change(q, dq, constants) -> phi(q + dq) - phi(q)``, the latter accurate to rounding
of the change (differences of energies below the rounding of the total steer the last
decades of a minimization: :func:`openmm_rings.reference.energy_change`).
"""

from dataclasses import dataclass

import numpy as np

from openmm_rings.geometry import row_dot


@dataclass(frozen=True, eq=False)
class CentralTerms:
    """One central term evaluated on a set of pairs, reduced units.

    Attributes
    ----------
    pairs : ndarray of int, shape (M, 2)
        Monomer indices (i, j).
    d : ndarray, shape (M, 2)
        Minimum-image separations r_i - r_j.
    energy : ndarray, shape (M,)
        U of each pair.
    dphi, d2phi : ndarray, shape (M,)
        First and second derivatives of U in q = r^2.
    """

    pairs: np.ndarray
    d: np.ndarray
    energy: np.ndarray
    dphi: np.ndarray
    d2phi: np.ndarray

    @classmethod
    def evaluate(cls, term, pairs, d, constants):
        """Evaluate ``term.phi`` on the pairs' separations ``d``, shape (M, 2)."""
        energy, dphi, d2phi = term.phi(row_dot(d, d), constants)
        return cls(pairs, d, energy, dphi, d2phi)

    def energy_change(self, term, delta, constants):
        """U(d + delta) - U(d) of each pair, shape (M,), accurate to rounding of the change
        itself (``term.phi_change`` on q and dq = 2 d . delta + delta . delta).

        Parameters
        ----------
        term : module
            :mod:`.wca` or :mod:`.fene`, the term these were evaluated with.
        delta : ndarray, shape (M, 2)
            Changes of the separations d.
        constants : openmm_rings.model.ModelConstants
        """
        dq = 2.0 * row_dot(self.d, delta) + row_dot(delta, delta)
        return term.phi_change(row_dot(self.d, self.d), dq, constants)

    def forces_on_first(self):
        """F_i of each pair, shape (M, 2) (F_j = -F_i)."""
        return -2.0 * self.dphi[:, None] * self.d

    def virials(self):
        """r . F of each pair, shape (M,)."""
        return -2.0 * self.dphi * row_dot(self.d, self.d)

    def hessian_blocks(self):
        """2 x 2 blocks h = d^2 U / dd dd^T of each pair, shape (M, 2, 2)."""
        h = 4.0 * self.d2phi[:, None, None] * self.d[:, :, None] * self.d[:, None, :]
        h[:, 0, 0] += 2.0 * self.dphi
        h[:, 1, 1] += 2.0 * self.dphi
        return h
