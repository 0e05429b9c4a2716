"""The device side shared by the minimizers: a ``CustomIntegrator`` whose one step is a run.

One ``step(1)`` runs iterations inside a while-block until the device sets ``status``:
converged, pair list stale, iteration budget spent, or forces not finite. Every
iteration starts with one ``computeSum`` that yields both the squared force norm over
the x and y components and, folded into the same sum, the Verlet list test of
:mod:`openmm_rings.minimize.pairlist`: a component past its reach adds ``FLAG``, far
above any squared force the fixed-point buffers can hold. Per-DOF work uses the mask
(1, 1, 0), so z never moves.

Units: the System is built with energies multiplied by ``energy_scale`` (s), so the
device sees forces s F. Device timesteps are Delta t / sqrt(s) and step lengths
alpha / s, which leaves every trajectory the same as in reduced units; tolerances
are multiplied by s.
"""

import numpy as np
import openmm

from openmm_rings.minimize.pairlist import DISPLACEMENT_FLAG

RUNNING, CONVERGED, REBUILD, BUDGET, NONFINITE = range(5)
STATUS_NAMES = {CONVERGED: "converged", REBUILD: "pair list stale",
                BUDGET: "iteration budget spent", NONFINITE: "forces not finite"}

FLAG = 1e200
"""Added to the squared force norm per displaced component."""

_TOO_LARGE = 1e290
"""Squared norms at or above this (or NaN) count as non-finite forces."""

_SHARED_GLOBALS = ("status", "ftol2", "fnorm2", "iteration", "max_iteration", "evaluations",
                   "fresh", "rescale", "reach", "xmoved")


class DeviceMinimizer(openmm.CustomIntegrator):
    """Base of the force-only minimizers that run as one ``CustomIntegrator`` step.

    Subclasses add their own variables in :meth:`_add_variables` and one iteration in
    :meth:`_add_iteration`, which must begin with :meth:`_add_force_norm` and put the
    update inside ``beginIfBlock("status = 0")``.

    Parameters
    ----------
    energy_scale : float
        Factor the System's energies were multiplied by.
    """

    name = None
    uses_pair_list = True

    def __init__(self, energy_scale=1.0):
        super().__init__(0.0)
        self.energy_scale = float(energy_scale)
        for name in _SHARED_GLOBALS:
            self.addGlobalVariable(name, 0.0)
        self.addPerDofVariable("mask", 0.0)
        self.addPerDofVariable("x0", 0.0)
        self._add_variables()
        self.beginWhileBlock("status = 0")
        self._add_iteration()
        self.endBlock()

    @property
    def integrator(self):
        """The ``openmm.Integrator`` to build the Context with (this object)."""
        return self

    def _add_variables(self):
        raise NotImplementedError

    def _add_iteration(self):
        raise NotImplementedError

    def _add_force_norm(self):
        """Sum |f|^2 (x, y) plus the Verlet test into ``fnorm2``; set ``status``."""
        self.addComputeSum("fnorm2", f"mask*f*f + {FLAG!r}*moved; moved = {DISPLACEMENT_FLAG}")
        self.addComputeGlobal("evaluations", "evaluations + xmoved")
        self.addComputeGlobal("xmoved", "0")
        nonfinite = f"1 - min(1, step(fnorm2) + step(-fnorm2)) + step(fnorm2 - {_TOO_LARGE!r})"
        self.addComputeGlobal(
            "status",
            f"select(min(1, {nonfinite}), {NONFINITE}, select(step(fnorm2 - {FLAG / 2!r}),"
            f" {REBUILD}, select(step(ftol2 - fnorm2), {CONVERGED},"
            f" {BUDGET}*step(iteration - max_iteration))))",
        )

    def _add_counters(self):
        """Count the finished iteration; the method's state is no longer fresh."""
        self.addComputeGlobal("iteration", "iteration + 1")
        self.addComputeGlobal("fresh", "0")

    def set_mask(self, n_particles):
        """Upload the (1, 1, 0) mask (after the Context exists)."""
        mask = np.zeros((n_particles, 3))
        mask[:, :2] = 1.0
        self.setPerDofVariableByName("mask", mask)

    def set_pair_reference(self, positions):
        """Upload the positions the Verlet list was built from, shape (N, 3)."""
        self.setPerDofVariableByName("x0", np.asarray(positions, dtype=float))

    def set_pair_test(self, rescale, reach):
        """Globals of the Verlet test: L / L0 and the reach per component."""
        self.setGlobalVariableByName("rescale", rescale)
        self.setGlobalVariableByName("reach", reach)

    def begin(self, ftol, max_iterations):
        """Start a minimization: reset counters and the method's state.

        Parameters
        ----------
        ftol : float
            Device target on |F|_2 (reduced units).
        max_iterations : int
            Iteration budget of this minimization.
        """
        for name, value in (("status", RUNNING), ("iteration", 0), ("evaluations", 0),
                            ("fresh", 1), ("xmoved", 1), ("max_iteration", max_iterations)):
            self.setGlobalVariableByName(name, value)
        self.set_target(ftol)
        self._reset()

    def _reset(self):
        """Reset method-specific globals at :meth:`begin` (subclasses override)."""

    def set_target(self, ftol):
        """Device target on |F|_2 (reduced units)."""
        self.setGlobalVariableByName("ftol2", (ftol * self.energy_scale) ** 2)

    def run(self, context):
        """Run iterations on the device until it sets a status; return the status."""
        self.step(1)
        return self.status

    def resume(self, recomputed=False):
        """Let the next ``step(1)`` carry on from the current state.

        Parameters
        ----------
        recomputed : bool
            The forces will be evaluated anew (the Context was reinitialized); count it.
        """
        self.setGlobalVariableByName("status", RUNNING)
        if recomputed:
            self.setGlobalVariableByName("xmoved", 1)

    @property
    def status(self):
        """The status code the last run stopped with."""
        return int(self.getGlobalVariableByName("status"))

    @property
    def iterations(self):
        """Iterations since :meth:`begin`."""
        return int(self.getGlobalVariableByName("iteration"))

    @property
    def force_evaluations(self):
        """Force evaluations since :meth:`begin`."""
        return int(self.getGlobalVariableByName("evaluations"))

    @property
    def device_fnorm(self):
        """|F|_2 at the last iteration as the device summed it (reduced units)."""
        return float(np.sqrt(self.getGlobalVariableByName("fnorm2"))) / self.energy_scale

