"""The FENE bond between ring neighbours (SPEC section 1: no factor 1/2).

U(r) = -eps k_F R_F^2 ln[1 - (r / (R_F sigma))^2] for r < R_F sigma. With q = r^2 and
x = q / (R_F sigma)^2: phi' = eps k_F / (sigma^2 (1 - x)),
phi'' = eps k_F / (sigma^2 (R_F sigma)^2 (1 - x)^2).
"""

import numpy as np

EXPRESSION = "-2*eps*kF*RF^2*log(sqrt(1-(r/(RF*sig))^2))"
"""OpenMM energy of one bond (``CustomBondForce``). Written with log(sqrt(.)): the same
function as -eps k_F R_F^2 log(1 - (r/R_F)^2) below R_F, but past R_F its force is NaN as
well as its energy, so a broken bond can never pass silently as a finite force."""


def parameters(constants, energy_scale=1.0):
    """Global parameters of :data:`EXPRESSION`."""
    return {"eps": constants.epsilon * energy_scale, "kF": constants.fene_k,
            "RF": constants.fene_r_max, "sig": constants.sigma}


def segment_term(j):
    """The FENE term of a fused segment's bond j (``q{j}`` = squared length).

    Returns
    -------
    term : str
    definitions : list of str
    """
    return f"-eps*kF*RF^2*log(1 - q{j}/(RF*sig)^2)", []


def phi(q, constants):
    """Energy and its first two derivatives in q = r^2.

    Parameters
    ----------
    q : ndarray, shape (M,)
        Squared bond lengths, all below (R_F sigma)^2 (the caller checks).
    constants : openmm_rings.model.ModelConstants

    Returns
    -------
    tuple of ndarray, each shape (M,)
        phi, dphi/dq, d^2phi/dq^2.
    """
    r_max2 = constants.bond_r_max**2
    x = q / r_max2
    k = constants.epsilon * constants.fene_k
    energy = -k * constants.fene_r_max**2 * np.log1p(-x)
    dphi = k / (constants.sigma**2 * (1.0 - x))
    d2phi = k / (constants.sigma**2 * r_max2 * (1.0 - x) ** 2)
    return energy, dphi, d2phi


def phi_change(q, dq, constants):
    """phi(q + dq) - phi(q) = -eps k_F R_F^2 ln[1 - dq / ((R_F sigma)^2 - q)], accurate to
    rounding of the change itself.

    Parameters
    ----------
    q, dq : ndarray, shape (M,)
        Squared bond lengths (below (R_F sigma)^2 before and after) and their changes.
    constants : openmm_rings.model.ModelConstants

    Returns
    -------
    ndarray, shape (M,)
    """
    k = constants.epsilon * constants.fene_k
    return -k * constants.fene_r_max**2 * np.log1p(-dq / (constants.bond_r_max**2 - q))
