"""The certification stage: is a state with |F| < ftol a minimum, and how soft is it?

A state is a minimum when no eigenvalue of the exact Hessian H lies below -tol,
tol = ``rtol`` s with s the stiffest scale (max diag H, which bounds the largest
eigenvalue from below within a factor of ~2). The default rtol = 1e-8 puts tol at
~2e-5 for the model's constants (s ~ 2e3): the exact zero modes sit at |lambda| < 1e-11
(jammed) to ~1e-8 (many free rings), while the saddles that Newton finds at buckling
have eigenvalues of about -2e-4 (benchmarks/RESULTS.md). One factorization of H + tol I
decides it: its negative pivots count the eigenvalues below -tol (:mod:`.factor`),
whatever the zero modes do.

``lambda_min``, the lowest eigenvalue apart from the exact zero modes
(:func:`openmm_rings.hessian.zero_modes`), comes from shift-invert Lanczos (ARPACK) on
P (H + tol I)^-1 P, P the projector off the zero modes, with the same factorization.

A saddle is escaped along its lowest eigenvector v (found by shift-invert with a shift
s' that makes H + s' I positive definite): x -> x + t v, the sign making the force's
work non-negative, t doubled while the energy falls.
"""

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse.linalg as sla

from openmm_rings.errors import BondBrokenError
from openmm_rings.geometry import wrap
from openmm_rings.hessian import zero_modes
from openmm_rings.minimize.factor import SymmetricFactor


@dataclass(frozen=True, eq=False)
class Certificate:
    """The Hessian's verdict on a state.

    Attributes
    ----------
    minimum : bool
        No eigenvalue below -``tolerance``.
    negative : int
        Eigenvalues below -``tolerance`` (0 for a minimum).
    lambda_min : float
        Lowest eigenvalue apart from the exact zero modes (NaN when not computed).
    tolerance : float
        tol = rtol x stiffest scale (reduced energy / length^2).
    hessian : scipy.sparse.csr_matrix
        The Hessian it was read from (an escape starts from it).
    """

    minimum: bool
    negative: int
    lambda_min: float
    tolerance: float
    hessian: object = field(repr=False)


class Certifier:
    """Certify minima and escape saddles.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    rtol : float
        tol relative to the stiffest scale.
    spectrum : bool
        Compute ``lambda_min`` (a few dozen solves); off: NaN.
    """

    name = "hessian"

    def __init__(self, assembly, rtol=1e-8, spectrum=True):
        self.assembly = assembly
        self.rtol = float(rtol)
        self.spectrum = bool(spectrum)

    def certify(self, positions, box_length):
        """The :class:`Certificate` of ``positions`` (N, 3) in a box of side ``box_length``."""
        h = self.assembly.hessian(positions, box_length)
        tol = self.rtol * h.diagonal().max()
        factor = SymmetricFactor(h, tol)
        negative = factor.negative
        if negative is None:
            negative = int(self._lowest(h, positions, box_length, factor, tol) < -tol)
        lam = float("nan")
        if self.spectrum and negative == 0:
            lam = self._lowest(h, positions, box_length, factor, tol)
        return Certificate(negative == 0, negative, lam, tol, h)

    def _lowest(self, h, positions, box_length, factor, shift, vector=False):
        """Lowest eigenvalue off the zero modes, by shift-invert with ``factor`` (H + shift I)."""
        asm = self.assembly
        z = zero_modes(asm.topology, asm.constants, positions, box_length, matrix=h,
                       tolerance=self.rtol * h.diagonal().max())
        zt = z.T.tocsr()

        def project(x):
            return x - z @ (zt @ x)

        n = h.shape[0]
        op = sla.LinearOperator((n, n), matvec=lambda x: project(factor.solve(project(x))),
                                dtype=float)
        v0 = project(np.random.default_rng(0).standard_normal(n))
        theta, vec = sla.eigsh(op, k=1, which="LA", v0=v0, ncv=min(n - 1, 24), tol=1e-8,
                               maxiter=5000)
        value = 1.0 / theta[0] - shift
        return (value, vec[:, 0]) if vector else value

    def escape(self, positions, evaluation, box_length, certificate):
        """Displace a saddle along its lowest eigenvector to lower energy.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
        evaluation : openmm_rings.reference.Evaluation
        box_length : float
        certificate : Certificate
            The saddle's (its Hessian is reused).

        Returns
        -------
        positions : ndarray, shape (N, 3)
            The lowest-energy point found along the direction (the input if none).
        lowest : float
            The eigenvalue along which it moved.
        """
        h = certificate.hessian
        scale = h.diagonal().max()
        shift = self.rtol * scale
        while True:
            shift *= 10.0
            factor = SymmetricFactor(h, shift)
            if factor.negative == 0 or shift > scale:
                break
        lowest, v = self._lowest(h, positions, box_length, factor, shift, vector=True)
        v = v.reshape(-1, 2)
        if np.sum(v * evaluation.forces[:, :2]) < 0:
            v = -v
        v /= np.sqrt(np.max(np.sum(v * v, axis=1)))  # largest monomer step 1
        best, best_energy = positions, evaluation.energy
        t = 1e-3
        while t <= 1.0:
            y = positions.copy()
            y[:, :2] += t * v
            y = wrap(y, box_length)
            try:
                energy = self.assembly.evaluate(y, box_length).energy
            except BondBrokenError:
                break
            if energy >= best_energy:
                if best is not positions:
                    break
            else:
                best, best_energy = y, energy
            t *= 2.0
        return best, float(lowest)
