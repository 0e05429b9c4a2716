"""The shifted WCA repulsion, between every pair of monomers (bonded neighbours included).

U(r) = 4 eps [(sigma/r)^12 - (sigma/r)^6] + eps for r < 2^(1/6) sigma, else 0. With
q = r^2 and s = (sigma^2 / q)^3: phi = 4 eps (s^2 - s) + eps,
phi' = -(4 eps / q)(6 s^2 - 3 s), phi'' = (4 eps / q^2)(42 s^2 - 12 s).
"""

import numpy as np

EXPRESSION = "4*eps*(sr6^2-sr6)+eps; sr6=(sig/r)^6"
"""OpenMM energy of one pair (``CustomNonbondedForce``, cut off at the WCA cutoff)."""


def parameters(constants, energy_scale=1.0):
    """Global parameters of :data:`EXPRESSION`: ``{"eps": ..., "sig": ...}``."""
    return {"eps": constants.epsilon * energy_scale, "sig": constants.sigma}


def segment_term(j):
    """The WCA term of a fused segment's bond j (``q{j}`` = squared length; ``rc`` cutoff).

    Returns
    -------
    term : str
    definitions : list of str
    """
    return (f"step(rc^2 - q{j})*(4*eps*(s{j}^2 - s{j}) + eps)", [f"s{j} = (sig^2/q{j})^3"])


def phi(q, constants):
    """Energy and its first two derivatives in q = r^2 (zero at and past the cutoff).

    Parameters
    ----------
    q : ndarray, shape (M,)
        Squared distances.
    constants : openmm_rings.model.ModelConstants

    Returns
    -------
    tuple of ndarray, each shape (M,)
        phi, dphi/dq, d^2phi/dq^2.
    """
    eps = constants.epsilon
    s = (constants.sigma**2 / q) ** 3
    inside = q < constants.wca_cutoff**2
    energy = np.where(inside, 4.0 * eps * (s * s - s) + eps, 0.0)
    dphi = np.where(inside, -4.0 * eps * (6.0 * s * s - 3.0 * s) / q, 0.0)
    d2phi = np.where(inside, 4.0 * eps * (42.0 * s * s - 12.0 * s) / (q * q), 0.0)
    return energy, dphi, d2phi


def phi_change(q, dq, constants):
    """phi(q + dq) - phi(q), accurate to rounding of the change itself.

    Inside the cutoff phi = eps w^2 with w = 2 s - 1 (zero at the cutoff), so the change
    is eps (w1 - w0)(w1 + w0); for two states inside, w1 - w0 = 2 (s1 - s0) with
    s1 - s0 = -sigma^6 dq (q0^2 + q0 q1 + q1^2) / (q0 q1)^3: no difference of two
    energies of order eps is ever formed.

    Parameters
    ----------
    q, dq : ndarray, shape (M,)
        Squared distances and their changes.
    constants : openmm_rings.model.ModelConstants

    Returns
    -------
    ndarray, shape (M,)
    """
    sig2 = constants.sigma**2
    q1 = q + dq
    cut2 = constants.wca_cutoff**2
    in0, in1 = q < cut2, q1 < cut2
    t0, t1 = sig2 / q, sig2 / q1
    w0 = np.where(in0, 2.0 * t0 * t0 * t0 - 1.0, 0.0)
    w1 = np.where(in1, 2.0 * t1 * t1 * t1 - 1.0, 0.0)
    p = q * q1
    dw = -2.0 * sig2**3 * dq * (q * q + p + q1 * q1) / (p * p * p)
    dw = np.where(in0 & in1, dw, w1 - w0)
    return constants.epsilon * dw * (w0 + w1)


def cutoff_stiffness(constants):
    """d^2 U / dr^2 just inside the cutoff, 72 eps / r_c^2 (about 57 eps / sigma^2): the
    stiffness a contact has as it forms (U and U' vanish there, U'' does not)."""
    return 72.0 * constants.epsilon / constants.wca_cutoff**2
