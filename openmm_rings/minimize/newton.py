"""The polish stage: Newton steps with the exact sparse Hessian, in double precision.

From a state the device phase brought below the switch norm, each step solves
(H + mu s I) p = -g (s the stiffest scale, max diag H; mu = ``shift``) with one sparse
factorization (:mod:`.factor`). g has its mean removed per axis (the total force is
zero analytically; its rounding would otherwise drive the translation zero modes
through 1 / mu). The step is capped at ``max_step`` per monomer and backtracked
(halving) until the force norm falls, |F(x + t p)|^2 <= (1 - 1e-4 t) |F(x)|^2, and the
energy does not rise beyond its rounding noise. Energies alone cannot steer here (their
differences fall below rounding at |F| ~ 1e-4, which is why OpenMM's L-BFGS stalls), but
Newton's direction makes |F| a valid merit function.

Newton converges to whatever stationary point is near, a saddle included: the
certification stage (:mod:`.certify`) decides. When no step is accepted, or the
direction is not one of descent (H indefinite), the stage stops and hands back to the
device phase.
"""

from dataclasses import dataclass

import numpy as np

from openmm_rings.errors import BondBrokenError
from openmm_rings.geometry import wrap
from openmm_rings.hessian import hessian
from openmm_rings.minimize.factor import SymmetricFactor

CONVERGED, STALLED, INDEFINITE, BUDGET = "converged", "no step accepted", "not descent", "budget"


@dataclass(frozen=True, eq=False)
class PolishOutcome:
    """What the polish stage returned.

    Attributes
    ----------
    positions : ndarray, shape (N, 3)
    evaluation : openmm_rings.reference.Evaluation
    reason : str
        :data:`CONVERGED`, :data:`STALLED`, :data:`INDEFINITE` or :data:`BUDGET`.
    solves : int
        Factorizations (one per Newton step).
    evaluations : int
        float64 force evaluations of the line searches.
    """

    positions: np.ndarray
    evaluation: object
    reason: str
    solves: int
    evaluations: int


class NewtonPolish:
    """Newton steps on the exact Hessian until |F|_2 < ftol.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    max_solves : int
        Newton steps per call.
    shift : float
        mu: the shift relative to the stiffest scale.
    max_step : float
        Largest displacement of one monomer in one step (reduced length).
    """

    name = "newton"

    def __init__(self, assembly, max_solves=30, shift=1e-10, max_step=0.3):
        self.assembly = assembly
        self.max_solves = int(max_solves)
        self.shift = float(shift)
        self.max_step = float(max_step)

    def run(self, positions, evaluation, box_length, ftol):
        """Polish from ``positions`` (whose float64 ``evaluation`` is given).

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            Wrapped, z = 0.
        evaluation : openmm_rings.reference.Evaluation
        box_length : float
        ftol : float

        Returns
        -------
        PolishOutcome
        """
        asm = self.assembly
        x, ev = positions, evaluation
        solves = evaluations = 0
        while ev.fnorm >= ftol:
            if solves == self.max_solves:
                return PolishOutcome(x, ev, BUDGET, solves, evaluations)
            h = hessian(asm.topology, asm.constants, x, box_length)
            g = -ev.forces[:, :2]
            g = (g - g.mean(axis=0)).ravel()
            factor = SymmetricFactor(h, self.shift * h.diagonal().max())
            solves += 1
            p = -factor.solve(g)
            if not g @ p < 0:
                return PolishOutcome(x, ev, INDEFINITE, solves, evaluations)
            p = p.reshape(-1, 2)
            t = min(1.0, self.max_step / np.sqrt(np.max(np.sum(p * p, axis=1))))
            noise = 1e-13 * (abs(ev.energy) + asm.n_monomers)
            for _ in range(20):
                y = x.copy()
                y[:, :2] += t * p
                y = wrap(y, box_length)
                try:
                    trial = asm.evaluate(y, box_length)
                except BondBrokenError:
                    trial = None
                evaluations += 1
                if (trial is not None and trial.fnorm**2 <= (1 - 1e-4 * t) * ev.fnorm**2
                        and trial.energy <= ev.energy + noise):
                    break
                t *= 0.5
            else:
                return PolishOutcome(x, ev, STALLED, solves, evaluations)
            x, ev = y, trial
        return PolishOutcome(x, ev, CONVERGED, solves, evaluations)
