"""Double-precision numpy implementation of the ring model's energy, forces and virial.

This is the yardstick for every OpenMM platform and the engine of the pressure and
stress observables (SPEC sections 1, 5 and 6). Pairs within the WCA cutoff are found
with a periodic KD-tree; every term is vectorised and accumulated in float64.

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
from openmm_rings.geometry import minimum_image, wrap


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

    @property
    def fmax(self):
        """Largest force magnitude on any monomer."""
        return float(np.sqrt(np.max(np.sum(self.forces[:, :2] ** 2, axis=1))))


def pair_terms(positions, box_length, constants):
    """WCA pairs within the cutoff and their separation vectors.

    Parameters
    ----------
    positions : ndarray, shape (N, 2)
        Coordinates wrapped into [0, L).
    box_length : float
    constants : openmm_rings.model.ModelConstants

    Returns
    -------
    pairs : ndarray of int, shape (M, 2)
        Index pairs i < j closer than the cutoff.
    d : ndarray, shape (M, 2)
        Minimum-image separations r_i - r_j.
    """
    tree = cKDTree(positions, boxsize=box_length)
    pairs = tree.query_pairs(constants.wca_cutoff, output_type="ndarray")
    if len(pairs) == 0:
        pairs = np.zeros((0, 2), dtype=np.int64)
    d = minimum_image(positions[pairs[:, 0]] - positions[pairs[:, 1]], box_length)
    return pairs, d


def evaluate(topology, constants, positions, box_length):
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

    Returns
    -------
    Evaluation

    Raises
    ------
    BondBrokenError
        If any bond is at or beyond R_F, where FENE diverges.
    """
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    n = len(xy)
    if n != topology.n_monomers:
        raise ValueError(f"positions has {n} rows, the topology {topology.n_monomers} monomers")
    forces = np.zeros((n, 2))
    w_monomer = np.zeros(n)

    pairs, d = pair_terms(xy, box_length, constants)
    e_wca, w_wca = _central(d, pairs, _wca, constants, forces, w_monomer)

    bonds = topology.bonds
    d = minimum_image(xy[bonds[:, 0]] - xy[bonds[:, 1]], box_length)
    r = np.sqrt(np.sum(d * d, axis=1))
    broken = r >= constants.bond_r_max
    if broken.any():
        raise BondBrokenError(bonds[broken], r[broken], constants.bond_r_max)
    e_fene, w_fene = _central(d, bonds, _fene, constants, forces, w_monomer)

    e_bend, w_bend = _bending(xy, box_length, topology, forces, w_monomer)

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


def _wca(r2, constants):
    """Energy and f/r = -(dU/dr)/r of the shifted WCA potential."""
    s6 = (constants.sigma**2 / r2) ** 3
    energy = 4.0 * constants.epsilon * (s6 * s6 - s6) + constants.epsilon
    return energy, 24.0 * constants.epsilon * (2.0 * s6 * s6 - s6) / r2


def _fene(r2, constants):
    """Energy and f/r = -(dU/dr)/r of the FENE bond (no factor 1/2, SPEC section 1)."""
    x = r2 / constants.bond_r_max**2
    k = constants.epsilon * constants.fene_k
    energy = -k * constants.fene_r_max**2 * np.log1p(-x)
    return energy, -2.0 * k / (constants.sigma**2 * (1.0 - x))


def _central(d, pairs, potential, constants, forces, w_monomer):
    """Add a central pair potential's forces and virial; return its energy and virial."""
    r2 = np.sum(d * d, axis=1)
    energy, f_over_r = potential(r2, constants)
    f = f_over_r[:, None] * d
    n = len(forces)
    for axis in range(2):
        forces[:, axis] += np.bincount(pairs[:, 0], f[:, axis], n)
        forces[:, axis] -= np.bincount(pairs[:, 1], f[:, axis], n)
    w = f_over_r * r2
    w_monomer += 0.5 * (np.bincount(pairs[:, 0], w, n) + np.bincount(pairs[:, 1], w, n))
    return float(np.sum(energy)), float(np.sum(w))


def _bending(xy, box_length, topology, forces, w_monomer):
    """Add the bending forces K (1 + cos theta); return energy and virial."""
    angles = topology.angles
    a, b, c = angles[:, 0], angles[:, 1], angles[:, 2]
    u = minimum_image(xy[a] - xy[b], box_length)
    v = minimum_image(xy[c] - xy[b], box_length)
    uu = np.sum(u * u, axis=1)
    vv = np.sum(v * v, axis=1)
    inv_uv = 1.0 / np.sqrt(uu * vv)
    cos = np.sum(u * v, axis=1) * inv_uv
    K = topology.angle_K
    energy = K * (1.0 + cos)
    # F_a = -K dcos/du, F_c = -K dcos/dv, F_b = -(F_a + F_c)
    f_a = -K[:, None] * (v * inv_uv[:, None] - (cos / uu)[:, None] * u)
    f_c = -K[:, None] * (u * inv_uv[:, None] - (cos / vv)[:, None] * v)
    n = len(forces)
    for axis in range(2):
        forces[:, axis] += np.bincount(a, f_a[:, axis], n) + np.bincount(c, f_c[:, axis], n)
        forces[:, axis] -= np.bincount(b, f_a[:, axis] + f_c[:, axis], n)
    w = np.sum(u * f_a, axis=1) + np.sum(v * f_c, axis=1)
    third = w / 3.0
    w_monomer += np.bincount(a, third, n) + np.bincount(b, third, n) + np.bincount(c, third, n)
    return float(np.sum(energy)), float(np.sum(w))
