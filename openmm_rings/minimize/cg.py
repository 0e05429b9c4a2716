"""Polak-Ribiere+ conjugate gradient with a secant line search on F . d, as one CustomIntegrator.

The line search uses directional derivatives only (as LAMMPS ``min_modify line
quadratic`` does near convergence): from x along d, with g0 = F(x) . d, one trial
point x + a_t d gives g1 = F(x + a_t d) . d, and the secant (exact for a quadratic)
puts the minimum at a* = a_t g0 / (g0 - g1). Energies are never compared, so the
search keeps working where energy rounding stalls L-BFGS (|F| ~ 4e-4, README.md).

The next trial step is a*. Taking the trial point itself when it already meets a
strong Wolfe curvature test |g1| <= c2 g0 saves evaluations per iteration but costs
far more iterations here (c2 = 0.1: 1.7x the iterations, 1.3x the time, at N = 2048
past jamming), so every iteration moves to a*. Per iteration: two force evaluations,
four ``computeSum`` (|F|^2 with the Verlet test, F . F_old, F . d_old, g1) and two
per-DOF kernels. Safeguards: a* is capped at ``max_growth`` a_t and replaced by it when the
curvature along d is not positive; d restarts along F when it is not a descent
direction; when the trial point fails the Verlet test (the search returns to x,
halves the trial step and, after three such trials in a row, stops for a rebuild);
and when the trial forces are not finite (a FENE bond past R_F: the search returns to
x and cuts the trial step eightfold).
"""

from openmm_rings.minimize.integrator import FLAG, REBUILD, DeviceMinimizer
from openmm_rings.minimize.pairlist import DISPLACEMENT_FLAG

_BAD_TRIALS_BEFORE_REBUILD = 3
"""Consecutive trial points past the Verlet reach (each halving the trial step) before
the run stops to rebuild the list at the base point."""


class ConjugateGradientMinimizer(DeviceMinimizer):
    """PR+ nonlinear conjugate gradient, secant line search on the directional derivative.

    Parameters
    ----------
    energy_scale : float
        Factor the System's energies were multiplied by.
    initial_step : float
        First trial step a_t along d = F (reduced units: length per force). Later
        trial steps are the previous accepted step.
    max_growth : float
        Largest ratio of accepted to trial step.
    """

    name = "cg"

    def __init__(self, energy_scale=1.0, initial_step=1e-3, max_growth=4.0):
        if not initial_step > 0 or not max_growth > 1:
            raise ValueError("need initial_step > 0 and max_growth > 1")
        self.parameters = {"initial_step": initial_step / float(energy_scale),
                           "max_growth": max_growth}
        super().__init__(energy_scale)

    def _add_variables(self):
        for name, value in self.parameters.items():
            self.addGlobalVariable(name, value)
        for name in ("fold2", "fdold", "fd", "beta", "g0", "g1", "trial", "step_length",
                     "curv", "bad", "broken", "restart", "bad_trials"):
            self.addGlobalVariable(name, 0.0)
        for name in ("d", "fold", "xs"):
            self.addPerDofVariable(name, 0.0)

    def _reset(self):
        for name in ("restart", "bad_trials"):
            self.setGlobalVariableByName(name, 0)

    def _add_iteration(self):
        self._add_force_norm()
        self.beginIfBlock("status = 0")
        self.addComputeSum("fdold", "f*fold")
        self.addComputeSum("fd", "f*d")
        g = self.addComputeGlobal
        g("beta", "(1 - max(fresh, restart))*max(0, (fnorm2 - fdold)/select(fold2, fold2, 1))")
        g("beta", "beta*step(fnorm2 + beta*fd - 1e-3*fnorm2)")
        g("g0", "fnorm2 + beta*fd")
        g("trial", "select(fresh, initial_step, step_length)")
        self.addComputePerDof("d", "mask*(f + beta*d)")
        self.addComputePerDof("fold", "f")
        self.addComputePerDof("xs", "x")
        self.addComputePerDof("x", "x + trial*d")
        self.addComputeSum("g1", f"f*d + {FLAG!r}*moved; moved = {DISPLACEMENT_FLAG}")
        g("evaluations", "evaluations + 1")
        g("xmoved", "0")
        g("bad", f"step(g1 - {FLAG / 2!r})")
        g("broken", "1 - min(1, step(g1) + step(-g1))")
        g("curv", "(g0 - g1)/trial")
        g("step_length", "select(bad + broken, 0, select(step(curv*max_growth*trial - g0),"
                         " g0/curv, max_growth*trial))")
        self.addComputePerDof("x", "xs + step_length*d")
        g("xmoved", "1")
        g("step_length", "select(bad, 0.5*trial, select(broken, 0.125*trial, step_length))")
        g("fold2", "fnorm2")
        g("restart", "max(bad, broken)")
        g("bad_trials", "bad*(bad_trials + 1)")
        self._add_counters()
        g("status", f"{REBUILD}*step(bad_trials - {_BAD_TRIALS_BEFORE_REBUILD - 0.5})")
        g("bad_trials", f"bad_trials*(1 - step(bad_trials - {_BAD_TRIALS_BEFORE_REBUILD - 0.5}))")
        self.endBlock()

