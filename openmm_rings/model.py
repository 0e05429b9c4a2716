"""The ring model's constants and the single-bond mechanics derived from them.

The formulas live in :mod:`openmm_rings.potential`; here they are evaluated on one bond.
"""

from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import brentq

from openmm_rings import forcefield
from openmm_rings.potential import fene, wca

WCA_CUTOFF_FACTOR = 2.0 ** (1.0 / 6.0)


@dataclass(frozen=True)
class ModelConstants:
    """Constants of the pair, bond and mass terms (SPEC section 1), reduced units.

    Parameters
    ----------
    epsilon : float
        WCA energy scale (and the unit of energy).
    sigma : float
        Monomer diameter (and the unit of length).
    fene_k : float
        FENE spring constant k_F in ``U = -eps k_F R_F^2 ln[1 - (r / R_F sigma)^2]``.
    fene_r_max : float
        FENE maximum extension R_F, in units of sigma.
    mass : float
        Monomer mass.
    """

    epsilon: float = 1.0
    sigma: float = 1.0
    fene_k: float = 15.0
    fene_r_max: float = 1.5
    mass: float = 1.0

    @classmethod
    def default(cls):
        """The constants shipped in ``forcefield/model.yaml``."""
        return cls(**forcefield.load_model_constants())

    @property
    def wca_cutoff(self):
        """WCA cutoff 2^(1/6) sigma, where the shifted potential and force vanish."""
        return WCA_CUTOFF_FACTOR * self.sigma

    @property
    def bond_r_max(self):
        """Bond length R_F sigma at which FENE diverges."""
        return self.fene_r_max * self.sigma

    def as_dict(self):
        """The constants as a plain dict (for YAML and NetCDF attributes)."""
        return asdict(self)

    def bond_energy(self, r):
        """FENE plus WCA energy of one bonded pair at distance ``r`` (array-like)."""
        q = np.asarray(r, dtype=float) ** 2
        return fene.phi(q, self)[0] + wca.phi(q, self)[0]

    def bond_force(self, r):
        """Radial force ``-dU/dr`` of one bonded pair (FENE plus WCA) at distance ``r``."""
        r = np.asarray(r, dtype=float)
        q = r**2
        return -2.0 * r * (fene.phi(q, self)[1] + wca.phi(q, self)[1])

    def wca_energy(self, r):
        """Shifted WCA energy at distance ``r`` (zero beyond the cutoff)."""
        return wca.phi(np.asarray(r, dtype=float) ** 2, self)[0]

    def wca_force(self, r):
        """Radial WCA force ``-dU/dr`` at distance ``r`` (zero beyond the cutoff)."""
        r = np.asarray(r, dtype=float)
        return -2.0 * r * wca.phi(r**2, self)[1]

    def equilibrium_bond_length(self):
        """Bond length where the FENE and WCA forces of a bonded pair balance (~0.97).

        A regular polygon with this side is an exact mechanical equilibrium of an
        isolated ring: the bending energy depends only on angles, so it exerts no
        net radial force on a regular polygon.
        """
        return brentq(
            lambda r: float(self.bond_force(r)),
            0.8 * self.sigma,
            self.wca_cutoff,
            xtol=1e-15,
            rtol=1e-15,
        )
