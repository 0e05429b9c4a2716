"""Double-precision numpy implementation of the ring model's energy, forces and virial.

This is the yardstick for every OpenMM platform and the engine of the pressure and
stress observables (SPEC sections 1, 5 and 6). Pairs within the WCA cutoff are found
with a periodic KD-tree; each term's arithmetic lives in :mod:`openmm_rings.potential`
(shared with the Hessian, :mod:`openmm_rings.hessian`); here it is summed in float64.

Virial convention: W = sum over interactions of sum_k r_k . F_k with the relative,
minimum-image coordinates of the interaction (pairs r_ij . F_ij; angles
(r_1 - r_2) . F_1 + (r_3 - r_2) . F_3), P = W / (2 L^2) in 2-D. The per-monomer share
W_m takes half of each pair term and a third of each angle term (LAMMPS
``compute stress/atom``), so that sum_m W_m = W.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from openmm_rings.errors import BondBrokenError
from openmm_rings.geometry import minimum_image, row_dot, rows, wrap
from openmm_rings.potential import CentralTerms, bending, fene, wca


@dataclass(frozen=True, eq=False)
class Evaluation:
    """Energy, forces and virial of one configuration, all in reduced units.

    Attributes
    ----------
    energy, energy_wca, energy_fene, energy_bend : float
        Total potential energy and its terms (whole system, not per monomer).
    forces : ndarray, shape (N, 3)
        Force on each monomer; the z column is exactly 0.
    virial : float
        W = sum of r . F over all interactions.
    pressure : float
        Athermal virial pressure W / (2 L^2).
    monomer_virial : ndarray, shape (N,)
        Per-monomer share W_m of the virial; sums to ``virial``.
    """

    energy: float
    energy_wca: float
    energy_fene: float
    energy_bend: float
    forces: np.ndarray
    virial: float
    pressure: float
    monomer_virial: np.ndarray

    @property
    def fnorm(self):
        """2-norm of the global force vector (all monomers, x and y), SPEC section 3."""
        return float(np.sqrt(np.sum(self.forces[:, :2] ** 2)))



def pair_terms(positions, box_length, constants, reach=None):
    """WCA pairs within the cutoff (or ``reach``) and their separation vectors.

    Parameters
    ----------
    positions : ndarray, shape (N, 2)
        Coordinates wrapped into [0, L).
    box_length : float
    constants : openmm_rings.model.ModelConstants
    reach : float, optional
        Search radius, below L / 2 (default: the WCA cutoff).

    Returns
    -------
    pairs : ndarray of int, shape (M, 2)
        Index pairs i < j closer than the cutoff.
    d : ndarray, shape (M, 2)
        Minimum-image separations r_i - r_j.
    """
    tree = cKDTree(positions, boxsize=box_length)
    pairs = tree.query_pairs(constants.wca_cutoff if reach is None else reach,
                             output_type="ndarray")
    if len(pairs) == 0:
        pairs = np.zeros((0, 2), dtype=np.int64)
    d = minimum_image(rows(positions, pairs[:, 0]) - rows(positions, pairs[:, 1]), box_length)
    return pairs, d


def terms(topology, constants, positions, box_length, pairs=None):
    """Every interaction of one configuration, evaluated per term in double precision.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
        Monomer coordinates (reduced units); need not be wrapped.
    box_length : float
    pairs : ndarray of int, shape (M, 2), optional
        Candidate WCA pairs, a superset of those within the cutoff (a Verlet list; WCA
        is exactly zero past the cutoff); by default the pairs within the cutoff are
        found with a periodic KD-tree.

    Returns
    -------
    pair : openmm_rings.potential.CentralTerms
        WCA on every pair within the cutoff (bonded neighbours included), or on every
        candidate of ``pairs``.
    bond : openmm_rings.potential.CentralTerms
        FENE on every bond.
    angle : openmm_rings.potential.bending.AngleTerms
        Bending on every angle.

    Raises
    ------
    BondBrokenError
        If any bond is at or beyond R_F, where FENE diverges.
    """
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    if len(xy) != topology.n_monomers:
        raise ValueError(f"positions has {len(xy)} rows, the topology {topology.n_monomers}"
                         " monomers")
    if pairs is None:
        pairs, d = pair_terms(xy, box_length, constants)
    else:
        d = minimum_image(rows(xy, pairs[:, 0]) - rows(xy, pairs[:, 1]), box_length)
    pair = CentralTerms.evaluate(wca, pairs, d, constants)
    bonds = topology.bonds
    d = minimum_image(rows(xy, bonds[:, 0]) - rows(xy, bonds[:, 1]), box_length)
    r = np.sqrt(row_dot(d, d))
    broken = r >= constants.bond_r_max
    if broken.any():
        raise BondBrokenError(bonds[broken], r[broken], constants.bond_r_max)
    bond = CentralTerms.evaluate(fene, bonds, d, constants)
    a, b, c = topology.angles.T
    at_b = rows(xy, b)
    angle = bending.AngleTerms(topology.angles, minimum_image(rows(xy, a) - at_b, box_length),
                               minimum_image(rows(xy, c) - at_b, box_length), topology.angle_K)
    return pair, bond, angle


def energy_change(pair, bond, angle, step, constants):
    """U(x + step) - U(x) summed term by term from the changes of each term's arguments.

    The energy of a ring assembly is a sum of terms of order one (FENE bonds, bending),
    so two float64 totals differ by rounding of ~1e-15 of the total (1e-10 at 10^4
    monomers), far above the changes that steer a minimization's last decades. Here each
    term's change is computed from its separations' changes, never from two energies
    (:meth:`.potential.CentralTerms.energy_change`,
    :meth:`.potential.bending.AngleTerms.energy_change`): the error is rounding of the
    changes themselves, a few 1e-16 of ``scale``.

    Parameters
    ----------
    pair, bond, angle
        The terms of x (:func:`terms`); ``pair`` must hold every pair within the cutoff
        at x or at x + step.
    step : ndarray, shape (N, 2)
        Displacements; for the change to a state stored as floats, the difference of the
        unwrapped state and x, as floats.
    constants : openmm_rings.model.ModelConstants

    Returns
    -------
    change : float
    scale : float
        Sum of the terms' absolute changes, the size of the change's rounding.
    """
    step = np.asarray(step, dtype=float)
    a, b, c = angle.angles.T
    at_b = rows(step, b)
    changes = (
        pair.energy_change(wca, rows(step, pair.pairs[:, 0]) - rows(step, pair.pairs[:, 1]),
                           constants),
        bond.energy_change(fene, rows(step, bond.pairs[:, 0]) - rows(step, bond.pairs[:, 1]),
                           constants),
        angle.energy_change(rows(step, a) - at_b, rows(step, c) - at_b),
    )
    return (float(sum(np.sum(x) for x in changes)),
            float(sum(np.sum(np.abs(x)) for x in changes)))


def change_along(topology, constants, positions, step, box_length, pairs=None):
    """:func:`energy_change` from ``positions`` along ``step``, on ``pairs`` and the pairs
    within the cutoff at both ends (periodic KD-trees).

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
    constants : openmm_rings.model.ModelConstants
    positions : ndarray, shape (N, 3) or (N, 2)
    step : ndarray, shape (N, 2)
    box_length : float
    pairs : ndarray of int, shape (M, 2), optional
        Further candidate pairs (i < j).

    Returns
    -------
    change, scale : float
    """
    x = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    y = wrap(x + step, box_length)
    found = [pair_terms(z, box_length, constants)[0] for z in (x, y)]
    union = union_pairs(topology.n_monomers, *found, *([] if pairs is None else [pairs]))
    return energy_change(*terms(topology, constants, x, box_length, union), step, constants)


def union_pairs(n, *lists):
    """The sorted union of pair lists (rows (i, j), i < j < n), shape (M, 2)."""
    keys = np.unique(np.concatenate(lists).astype(np.int64) @ np.array([n, 1]))
    return np.column_stack(np.divmod(keys, n))


def evaluate(topology, constants, positions, box_length, pairs=None):
    """Evaluate the model on one configuration in double precision.

    Parameters
    ----------
    topology : openmm_rings.topology.RingTopology
        Rings, bonds and angles.
    constants : openmm_rings.model.ModelConstants
        Pair and bond constants.
    positions : ndarray, shape (N, 3) or (N, 2)
        Monomer coordinates (reduced units); z, if given, must be 0. They need not be
        wrapped into the box.
    box_length : float
        Side L of the periodic square box.
    pairs : ndarray of int, shape (M, 2), optional
        Candidate WCA pairs (see :func:`terms`).

    Returns
    -------
    Evaluation

    Raises
    ------
    BondBrokenError
        If any bond is at or beyond R_F, where FENE diverges.
    """
    return sum_terms(*terms(topology, constants, positions, box_length, pairs),
                     topology.n_monomers, box_length)


def sum_terms(pair, bond, angle, n, box_length):
    """The :class:`Evaluation` of terms computed by :func:`terms`.

    Parameters
    ----------
    pair, bond : openmm_rings.potential.CentralTerms
    angle : openmm_rings.potential.bending.AngleTerms
    n : int
        Monomers.
    box_length : float

    Returns
    -------
    Evaluation
    """
    forces = np.zeros((n, 2))
    w_monomer = np.zeros(n)
    e_wca, w_wca = _add_central(pair, forces, w_monomer)
    e_fene, w_fene = _add_central(bond, forces, w_monomer)
    e_bend, w_bend = _add_angles(angle, forces, w_monomer)
    virial = w_wca + w_fene + w_bend
    return Evaluation(
        energy=e_wca + e_fene + e_bend,
        energy_wca=e_wca,
        energy_fene=e_fene,
        energy_bend=e_bend,
        forces=np.column_stack([forces, np.zeros(n)]),
        virial=virial,
        pressure=virial / (2.0 * box_length**2),
        monomer_virial=w_monomer,
    )


def _add_central(term, forces, w_monomer):
    """Add a central term's forces and virial shares; return its energy and virial."""
    f = term.forces_on_first()
    i, j = term.pairs[:, 0], term.pairs[:, 1]
    n = len(forces)
    for axis in range(2):
        forces[:, axis] += np.bincount(i, f[:, axis], n) - np.bincount(j, f[:, axis], n)
    w = term.virials()
    w_monomer += 0.5 * (np.bincount(i, w, n) + np.bincount(j, w, n))
    return float(np.sum(term.energy)), float(np.sum(w))


def _add_angles(term, forces, w_monomer):
    """Add the bending forces and virial shares; return energy and virial."""
    f_a, f_c = term.forces()
    a, b, c = term.angles.T
    n = len(forces)
    for axis in range(2):
        forces[:, axis] += np.bincount(a, f_a[:, axis], n) + np.bincount(c, f_c[:, axis], n)
        forces[:, axis] -= np.bincount(b, f_a[:, axis] + f_c[:, axis], n)
    w = term.virials()
    third = w / 3.0
    w_monomer += np.bincount(a, third, n) + np.bincount(b, third, n) + np.bincount(c, third, n)
    return float(np.sum(term.energy())), float(np.sum(w))
