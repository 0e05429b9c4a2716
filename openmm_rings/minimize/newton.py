"""The polish stage: Newton steps with the exact sparse Hessian, in double precision.

From a state the device phase brought below the switch norm, each step solves
(H + mu s I) p = -g (s the stiffest scale, max diag H) with one sparse factorization
(:mod:`.factor`). The damping mu (Levenberg-Marquardt) starts at ``shift`` and is raised
tenfold until the factorization has no negative pivot, so that H + mu s I is positive
definite and p a descent direction; it falls back tenfold after every full step and
rises tenfold after every step the line search had to cut (a trust-region rule: nearly
free rings and contacts at the cutoff, where H jumps, make the quadratic model wrong far
out, and a larger damping bounds the step along the softest directions by |g| / mu s). g has
its mean removed per axis (the total force is zero analytically; its rounding would
otherwise drive the translation zero modes through 1 / mu). The step is capped at
``max_step`` per monomer and backtracked (halving): on the energy (Armijo) while the
predicted decrease g . p stands well above the rounding of the energy change, and below
that on |F|, |F(x + t p)|^2 <= (1 - 1e-4 t) |F(x)|^2 with the energy not rising beyond
that rounding. The change is summed term by term from x's terms
(:func:`openmm_rings.reference.energy_change`): differences of two totals fall below
rounding at |F| ~ 1e-5 (which is why OpenMM's L-BFGS stalls), the term-by-term change
steers to |F| < 1e-7; where even it cannot, a positive definite Newton direction makes |F|
a valid merit function.

Right after an affine step, compressed rings sit on negative curvature (their
buckling modes): a state that needs more damping than ``max_shift``, or that does not
halve |F| within ``patience`` solves, is handed back to the device phase. Newton with
a small damping can still converge to a saddle whose negative eigenvalues are smaller
than mu s: the certification stage (:mod:`.certify`) decides.
"""

from dataclasses import dataclass

import numpy as np

from openmm_rings import reference
from openmm_rings.errors import BondBrokenError
from openmm_rings.geometry import wrap
from openmm_rings.minimize.factor import SymmetricFactor

CONVERGED, STALLED, INDEFINITE, BUDGET = "converged", "no step accepted", "not descent", "budget"


def vector_dot(a, b):
    """a . b of two float64 vectors, summed by numpy itself rather than by BLAS.

    OpenBLAS threads ``ddot`` for long vectors: at 2 x 10^4 entries (10,000 monomers)
    one product took 250 us against 19 us on one thread on the 2-core benchmark machine
    (far more while other processes held the cores: 28 % of a trust-region step's time),
    and its partial sums, hence the last bits, depend on the thread count. ``einsum``
    without ``optimize`` does not call BLAS.
    """
    return float(np.einsum("i,i->", a, b))


@dataclass(frozen=True, eq=False)
class PolishOutcome:
    """What the polish stage returned.

    Attributes
    ----------
    positions : ndarray, shape (N, 3)
    evaluation : openmm_rings.reference.Evaluation
    reason : str
        :data:`CONVERGED`, :data:`STALLED`, :data:`INDEFINITE` or :data:`BUDGET`; when not
        converged, ``positions`` is the state of lowest |F| the stage saw.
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
    """Levenberg-Marquardt-damped Newton steps on the exact Hessian until |F|_2 < ftol.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    max_solves : int
        Factorizations per call.
    shift : float
        Smallest damping mu, relative to the stiffest scale.
    max_shift : float
        Largest damping (relative): a state that needs more is far from any minimum's
        basin of quadratic convergence, and the stage hands back to the device phase.
    max_step : float
        Largest displacement of one monomer in one step (reduced length).
    patience : int
        Solves allowed without halving |F| before the stage hands back.
    """

    name = "newton"

    def __init__(self, assembly, max_solves=30, shift=1e-10, max_shift=1e-4, max_step=0.3,
                 patience=6):
        self.assembly = assembly
        self.max_solves = int(max_solves)
        self.shift = float(shift)
        self.max_shift = float(max_shift)
        self.max_step = float(max_step)
        self.patience = int(patience)

    def restart(self):
        """Nothing to forget: every call assembles its Hessian anew."""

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
        mu = self.shift
        checkpoint, since = ev.fnorm, 0
        h = None
        best = (x, ev)

        def stop(reason):
            """Hand back the state of lowest |F| seen (the device phase goes on from it)."""
            return PolishOutcome(*best, reason, solves, evaluations)

        while ev.fnorm >= ftol:
            if solves == self.max_solves:
                return stop(BUDGET)
            if since == self.patience:
                return stop(STALLED)
            if h is None:
                h = asm.hessian(x, box_length)
                scale = h.diagonal().max()
            factor = SymmetricFactor(h, mu * scale)
            solves += 1
            since += 1
            if factor.negative != 0 or factor.singular:
                mu *= 10.0
                if mu > self.max_shift:
                    return stop(INDEFINITE)
                continue
            g = -ev.forces[:, :2]
            g = (g - g.mean(axis=0)).ravel()
            p = -factor.solve(g)
            slope = vector_dot(g, p)
            trial, t, tried = self._line_search(x, ev, p.reshape(-1, 2), slope, box_length)
            evaluations += tried
            if trial is None:
                mu *= 10.0
                if mu > self.max_shift:
                    return stop(STALLED)
                continue
            x, ev = trial
            h = None
            if ev.fnorm < best[1].fnorm:
                best = (x, ev)
            if t == 1.0:
                mu = max(self.shift, 0.1 * mu)
            elif mu * 10.0 <= self.max_shift:
                mu *= 10.0  # a cut step: the quadratic model is not trusted this far
            if ev.fnorm < 0.5 * checkpoint:
                checkpoint, since = ev.fnorm, 0
        return PolishOutcome(x, ev, CONVERGED, solves, evaluations)

    def _line_search(self, x, ev, p, slope, box_length):
        """Backtrack along p from x: Armijo on the energy where its predicted change
        (``slope`` = g . p < 0) stands well above the rounding of the energy change
        (summed term by term, :func:`openmm_rings.reference.energy_change`), else on |F|^2.

        Returns ``((positions, evaluation) or None, t, evaluations)``.
        """
        asm = self.assembly
        longest = np.sqrt(np.max(np.sum(p * p, axis=1)))
        t = min(1.0, self.max_step / longest)
        g_p = np.sum(np.abs(ev.forces[:, :2] * p))
        # x's terms once, on every pair that can come within the cutoff along the line
        # (no monomer moves more than t |p_i|): each trial's change then needs only them
        reach = asm.constants.wca_cutoff + 2.0 * t * longest
        pairs = reference.pair_terms(wrap(x[:, :2], box_length), box_length, asm.constants,
                                     reach)[0]
        start = reference.terms(asm.topology, asm.constants, x, box_length, pairs)
        for tried in range(1, 21):
            y = x.copy()
            y[:, :2] += t * p
            moved = y[:, :2] - x[:, :2]
            y = wrap(y, box_length)
            try:
                trial = asm.evaluate(y, box_length)
                change, scale = reference.energy_change(*start, moved, asm.constants)
            except BondBrokenError:
                trial = None
            if trial is not None:
                noise = 2e-15 * (scale + t * g_p)
                if -t * slope > 100.0 * noise:
                    ok = change <= 1e-4 * t * slope
                else:
                    ok = trial.fnorm**2 <= (1 - 1e-4 * t) * ev.fnorm**2 and change <= noise
                if ok:
                    return (y, trial), t, tried
            t *= 0.5
        return None, t, tried
