"""OpenMM's ``LocalEnergyMinimizer`` (L-BFGS) behind the minimizers' interface.

Kept for comparison; not a default. Its line search compares energies, and at
|F| ~ 4e-4 (N = 2048 past jamming) the best energy drop along a search direction,
~|F|^2 / 2H with H ~ 1860, falls below the rounding noise of a total energy ~4.6e4:
it stalls there whatever the tolerance, and returns without saying so (measured with
the project's first benchmarks; README.md, "The quasistatic step").
Its tolerance is applied as |F|_2 <= tol sqrt(N_particles), so the target passed is
ftol / sqrt(N). It runs on the System's own ``CustomNonbondedForce`` (no Verlet list:
its steps are not tested against one). On OpenCL through pocl, OpenMM 8.6.1's
LocalEnergyMinimizer kills the process (segmentation fault), so the engine refuses
that combination.
"""

import numpy as np
import openmm

from openmm_rings.minimize.integrator import BUDGET, CONVERGED


class LocalMinimizer:
    """``openmm.LocalEnergyMinimizer`` with iteration counting.

    Parameters
    ----------
    energy_scale : float
        Factor the System's energies were multiplied by.
    """

    name = "local"
    uses_pair_list = False

    def __init__(self, energy_scale=1.0):
        self.energy_scale = float(energy_scale)
        self.integrator = openmm.VerletIntegrator(0.001)
        self._target = 0.0
        self._budget = 0
        self.iterations = 0
        self.force_evaluations = 0
        self.device_fnorm = float("nan")
        self.status = 0

    def begin(self, ftol, max_iterations):
        """Start a minimization with target ``ftol`` and an iteration budget."""
        self._budget = int(max_iterations)
        self.iterations = 0
        self.force_evaluations = 0
        self.set_target(ftol)

    def set_target(self, ftol):
        """Target on |F|_2 (reduced units)."""
        self._target = float(ftol)

    def resume(self, recomputed=False):
        """Nothing to do: every :meth:`run` starts a fresh L-BFGS."""

    def run(self, context):
        """One ``LocalEnergyMinimizer.minimize`` call on ``context``; return the status."""
        reporter = _IterationCounter()
        n = context.getSystem().getNumParticles()
        tolerance = self._target * self.energy_scale / np.sqrt(n)
        remaining = max(1, self._budget - self.iterations)
        openmm.LocalEnergyMinimizer.minimize(context, tolerance, remaining, reporter)
        self.iterations += reporter.iterations
        self.force_evaluations += reporter.iterations
        forces = context.getState(getForces=True).getForces(asNumpy=True)._value
        self.device_fnorm = float(np.sqrt(np.sum(forces[:, :2] ** 2))) / self.energy_scale
        self.status = CONVERGED if self.device_fnorm < self._target else BUDGET
        return self.status


class _IterationCounter(openmm.MinimizationReporter):
    def __init__(self):
        super().__init__()
        self.iterations = 0

    def report(self, iteration, x, grad, args):
        self.iterations = iteration + 1
        return False
