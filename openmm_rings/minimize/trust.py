"""The trust-region stage: damped Newton on the exact Hessian from the affine start.

Right after an affine step the compressed rings sit on negative curvature, and the
decades from |F| ~ 1e-1 to 1e-3, where they re-expand, take FIRE tens of thousands of
iterations (benchmarks/RESULTS.md). This stage takes them with Levenberg-Marquardt
steps on the exact sparse Hessian instead, from wherever it is handed the state (by
default the start of the step):

    (H + mu s I) p = -g,        s = max diag H,

with mu raised fourfold until the factorization has no negative pivot (so H + mu s I is
positive definite and p a descent direction whatever the curvature) and until no
monomer moves more than ``max_step``. Pairs that a rejected step brought into the WCA
cutoff, where H has no stiffness yet, are damped along their separation instead of
everywhere (*contact damping*):

    (H + mu s I + sum_p k_p n_p n_p^T) p = -g,

k_p four times the contact's stiffness at the cutoff, decaying with mu after each
accepted step and dropped once the pair is inside the cutoff (its stiffness is then in
H) or at a new Verlet list; the step is re-solved with the same mu. A rejection with no
new pair entering raises mu as before. The damping is positive semidefinite, so p stays
a descent direction, and the model that judges the step is H's alone. Rings then slide
past a forming contact instead of the whole system's step shrinking for it: on the
25-ring chain half the solves, on 100-ring touching steps a fifth
(benchmarks/RESULTS.md, "Contact damping"). The step is accepted on the ratio of the actual to
the predicted energy change, rho = dU / (g . p + p . H p / 2) > 1e-3, and mu follows
Nielsen's rule (mu x max(1/10, 1 - (2 rho - 1)^3) after an accepted step, x 2, 4, 8, 16,
16, ... after rejected ones; Nielsen's floor is 1/3): a trust region in the metric of
H + mu s I. Contacts entering and leaving the WCA cutoff, where H jumps, are what the
rejections catch. The actual change dU is summed term by term from the changes of the
terms' separations (:meth:`.verlet_model.VerletModel.energy_change`), never as the
difference of two totals: a total of 10^4 monomers rounds at ~1e-10, and differences of
totals stop steering at |F| ~ 1e-5 (which is why OpenMM's L-BFGS stalls), while the
term-by-term change is accurate to ~1e-16 of the terms' own changes and steers to
|F| < 1e-7. Only where even the predicted change falls below 10x that rounding is the
ratio taken of |g|^2 against the model's |g + H p|^2, the energy not allowed to rise
(with H + mu s I positive definite, |g| is a valid merit function there).

Each step costs one Hessian, one or more numeric refactorizations on a pattern fixed per
Verlet build (:class:`.verlet_model.VerletModel`, :class:`.factor.PatternFactor`) and one
float64 evaluation, about 6 ms at 2,500 monomers on one core. Its result is re-measured
by :meth:`openmm_rings.Assembly.evaluate` (its own pair search) before it is returned.
Like any Newton method it can end on a saddle with negative eigenvalues smaller than
mu s: the certification stage (:mod:`.certify`) decides.
"""

import numpy as np

from openmm_rings.errors import BondBrokenError
from openmm_rings.geometry import row_dot, wrap
from openmm_rings.minimize.factor import PatternFactor
from openmm_rings.minimize.newton import (
    BUDGET,
    CONVERGED,
    STALLED,
    PolishOutcome,
    vector_dot,
)
from openmm_rings.minimize.verlet_model import VerletModel
from openmm_rings.potential import wca


class TrustRegionNewton:
    """Trust-region (Levenberg-Marquardt) Newton steps until |F|_2 < ftol.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    max_solves : int, optional
        Factorizations per call; the stage hands back to the device phase when spent.
        By default :attr:`solves_per_monomer` per monomer, at least
        :attr:`least_solves`.
    shift : float
        Initial damping mu, relative to the stiffest scale s.
    max_shift : float
        Largest damping: beyond it no step is accepted (steepest descent with steps
        below rounding) and the stage hands back.
    max_step : float
        Largest displacement of one monomer in one step (reduced length).
    skin : float
        Verlet skin of the stage's model (:class:`.verlet_model.VerletModel`).
    """

    name = "trust"

    fastest_decrease = 0.1
    """Smallest factor mu is multiplied by after an accepted step. Nielsen's 1/3 regrows
    the steps slowly after each run of rejections (contacts entering the cutoff): 1/10
    took 29 % fewer solves on the touching steps 1-4 of the 25-ring chain, 13 % on a
    touching step of the 100-ring run, 11-12 % on jammed ones (benchmarks/RESULTS.md);
    1/30 and 1/100 were not better on all of them."""

    energy_rounding = 2e-15
    """Relative rounding error assumed for a float64 sum of M terms (:func:`_accept`):
    numpy's pairwise sum errs by at most about log2(M) x 1.1e-16 of the sum of the terms'
    magnitudes (1.5e-15 at M = 1e4). Applied to the term-by-term energy change and to the
    predicted change g . p + p . H p / 2 (the sums of |dU_term|, |g_i p_i| and
    |p_i (H p)_i| / 2), the energy decides a step where its predicted change exceeds 10 x
    this. On the first touching step after the 100-ring run's checkpoint (step 32) the
    difference of totals (rounding 2e-15 of U ~ 2e5) left the energy at |F| ~ 1e-5, and
    the |g| steps stalled at |F| = 2.5e-6 after 5,146 solves (FIRE then took 43,413
    iterations); the term-by-term change converged in 4,058-4,301 solves (two forms of
    its WCA rounding; benchmarks/RESULTS.md). Near jamming, steps that lower the energy
    while |F| rises (a ring sliding along a flat valley) are the way to the minimum."""

    contact_stiffness = 4.0
    """Damping of a pair that a rejected trial step brought into the WCA cutoff, in units
    of the contact's own stiffness there (:func:`.potential.wca.cutoff_stiffness`, 57
    eps / sigma^2). The 25-ring chain's steps 1-13 (alpha 0.99) took 5,983, 5,662,
    4,106, 5,102 and 4,580 solves at 1/4, 1, 4, 16 and 88 (decay 1), and 11,585 without
    contact damping (benchmarks/RESULTS.md, "Contact damping")."""

    contact_decay = 0.5
    """A damped pair's stiffness falls by mu's factor to this power after each accepted
    step (so it relaxes more slowly than mu): 0.25, 0.5, 1 and 2 took 3,978, 4,144,
    4,106 and 6,566 solves on the same steps; without decay (0) the jammed steps crept
    (steps 5-13: 24,056 solves), the damped pairs' normal motion held for good."""

    solves_per_monomer = 8
    """Default budget per monomer. A touching step's path (rings sliding past each
    other, every contact entering the cutoff a rejected trial) grows with the system:
    the costliest 25-ring steps took 5,400 solves (2.2 per monomer), 100-ring touching
    steps 2,800-16,000, and step 41 of the 100-ring P30 sweep run 33,188 (3.3 per
    monomer), converging by the stage alone where a budget of 20,000 would have handed
    it to FIRE (benchmarks/RESULTS.md, "The trust stage's budget")."""

    least_solves = 20000
    """Smallest default budget (the fixed budget before 2026-12-17)."""

    def __init__(self, assembly, max_solves=None, shift=1e-4, max_shift=1e6, max_step=0.3,
                 skin=0.5):
        self.assembly = assembly
        if max_solves is None:
            max_solves = max(self.least_solves, self.solves_per_monomer * assembly.n_monomers)
        self.max_solves = int(max_solves)
        self.shift = float(shift)
        self.max_shift = float(max_shift)
        self.max_step = float(max_step)
        self.skin = float(skin)
        self.restart()

    def restart(self):
        """Forget the Verlet list and the factorization's ordering: the next call runs as
        a new stage's would (rounding-level differences in the candidate list's sums
        would otherwise make a resumed run differ in the last bits)."""
        self.model = VerletModel(self.assembly, self.skin)
        self._factor = PatternFactor()

    def run(self, positions, evaluation, box_length, ftol):
        """Minimize from ``positions`` (wrapped, z = 0; its float64 ``evaluation`` given)
        to |F|_2 < ``ftol`` in a box of side ``box_length``: the interface of
        :meth:`openmm_rings.minimize.newton.NewtonPolish.run`.

        Returns
        -------
        openmm_rings.minimize.newton.PolishOutcome
            When not converged, the state of lowest energy the stage reached.
        """
        asm, model = self.assembly, self.model
        x, ev = positions, evaluation
        solves = evaluations = 0
        mu, nu = self.shift, 2.0
        upper = pattern = None
        contact = self.contact_stiffness * wca.cutoff_stiffness(asm.constants)
        reason = CONVERGED
        while ev.fnorm >= ftol:
            if solves >= self.max_solves:
                reason = BUDGET
                break
            if mu > self.max_shift:
                reason = STALLED
                break
            if upper is None:
                upper = model.upper_hessian(x, box_length)
                diagonal = model.diagonal_slots()
                scale = upper.data[diagonal].max()
                if model.pattern is not pattern:  # a new list: no pair is damped
                    pattern, damping = model.pattern, np.zeros(model.candidates)
                else:  # pairs now in contact are in the Hessian
                    damping[~model.outside(x) | (damping < 1e-6 * contact)] = 0.0
                damped = self._damped(upper, x, damping)
            self._factor.factor(damped, mu * scale, diagonal, pattern)
            solves += 1
            if self._factor.negative != 0 or self._factor.singular:
                mu *= 4.0
                continue
            g = -ev.forces[:, :2]
            g = (g - g.mean(axis=0)).ravel()  # the total force is zero analytically
            p = -self._factor.solve(g)
            step = p.reshape(-1, 2)
            if np.max(row_dot(step, step)) > self.max_step**2:
                mu *= 4.0
                continue
            hp = upper @ p + upper.T @ p - upper.data[diagonal] * p  # H p
            gg = vector_dot(g, g)
            change = (vector_dot(g, p) + 0.5 * vector_dot(p, hp), gg - np.sum((g + hp) ** 2))
            size = np.sum(np.abs(g * p)) + 0.5 * np.sum(np.abs(p * hp))
            trial = self._trial(x, step, box_length, change[0], size)
            evaluations += 1
            accepted, rho = _accept(ev, gg, trial, change)
            if accepted:
                x, ev = trial[:2]
                upper = None
                factor = max(self.fastest_decrease, 1.0 - (2.0 * rho - 1.0) ** 3)
                mu = max(mu * factor, 1e-12)
                nu = 2.0
                damping *= factor**self.contact_decay
                continue
            entering = model.entering(x, step) if contact > 0 else None  # None: list rebuilt
            if entering is not None and np.any(entering & (damping == 0.0)):
                damping[entering] = np.maximum(damping[entering], contact)
                damped = self._damped(upper, x, damping)
            else:
                mu *= nu
                nu = min(2.0 * nu, 16.0)
        ev = asm.evaluate(x, box_length)  # the independent float64 measurement
        if reason == CONVERGED and ev.fnorm >= ftol:
            reason = STALLED
        return PolishOutcome(x, ev, reason, solves, evaluations + 1)

    def _damped(self, upper, x, damping):
        """``upper`` plus the contact damping: k_p n_p n_p^T on each damped pair p."""
        if not np.any(damping):
            return upper
        damped = upper.copy()
        damped.data += self.model.normal_stiffness(x, damping)
        return damped

    def _trial(self, x, step, box_length, predicted, size):
        """(positions, evaluation, energy change, its rounding) of x + step, or None where
        a bond broke or where the energy alone rejects it.

        The change is the model's term by term
        (:meth:`.verlet_model.VerletModel.energy_change`), its rounding
        :attr:`energy_rounding` x (the sum of |dU_term| + ``size``, the predicted
        change's own sum of magnitudes). Where the list covers x + step the change comes
        first, from x's terms: a step that the energy rejects (:func:`_accept`; a third to
        a half of them on touching steps) is never evaluated, and nothing else differs.
        """
        model = self.model
        y = x.copy()
        y[:, :2] += step
        moved = y[:, :2] - x[:, :2]  # the step as stored, exactly
        y = wrap(y, box_length)
        covered = model.covers(y, box_length)
        if covered:
            actual, noise = self._change(x, moved, box_length, size)
            if -predicted > 10.0 * noise and not actual / predicted > 1e-3:
                return None
        try:
            new = model.evaluate(y, box_length)
        except BondBrokenError:
            return None
        if not covered:
            actual, noise = self._change(x, moved, box_length, size)
        return y, new, actual, noise

    def _change(self, x, moved, box_length, size):
        """(the model's term-by-term energy change along ``moved``, its rounding)."""
        with np.errstate(invalid="ignore", divide="ignore"):  # a bond past R_F: NaN
            actual, scale = self.model.energy_change(x, moved, box_length)
        return actual, self.energy_rounding * (scale + size)


def _accept(ev, gg, trial, change):
    """(accepted, rho): the ratio of the actual to the model's change, of the energy where
    its predicted change stands well above rounding, else of |g|^2 (the energy not rising
    beyond rounding).

    ``trial`` is :meth:`TrustRegionNewton._trial`'s (positions, evaluation, energy change,
    its rounding); ``change`` is (predicted energy change g . p + p . H p / 2 < 0,
    predicted decrease of |g|^2, |g|^2 - |g + H p|^2); ``gg`` is |g|^2 of the gradient g
    (mean removed).
    """
    if trial is None:
        return False, -1.0
    new, actual, noise = trial[1], trial[2], trial[3]
    predicted, decrease = change
    if -predicted > 10.0 * noise:
        rho = actual / predicted
        return rho > 1e-3, rho
    f = new.forces[:, :2]
    fall = gg - np.sum((f - f.mean(axis=0)) ** 2)
    rho = fall / decrease if decrease > 0 else -1.0
    return bool(rho > 1e-3 and actual <= noise), rho
