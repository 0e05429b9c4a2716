"""The minimization engine: a pipeline of stages, device phase -> polish -> certify.

One :meth:`Minimizer.minimize` call, as stages (each one module, one interface):

1. **device** (:mod:`.device`): FIRE (or CG, or OpenMM's LocalEnergyMinimizer) on the
   OpenMM platform, to the switch norm |F|_2 < ``switch`` (to ``ftol`` without a
   second-order stage; skipped where the switch norm is infinite);
2. **second order** (``polish``), with the exact sparse Hessian to ``ftol``: either
   trust-region Newton from the affine start (:mod:`.trust`, ``"trust"``), or a Newton
   polish from |F| < 1e-3 (:mod:`.newton`, ``"newton"``); when it stalls, the device
   phase takes over again to a tenth of the norm the stage reached, then the stage again;
3. **certify** (:mod:`.certify`): the Hessian's inertia decides minimum or saddle; a
   saddle is escaped along its lowest eigenvector and the pipeline runs again from
   step 1 (at most ``escapes`` times); a minimum gets its ``lambda_min``.

A result is ``converged`` only if its force norm, measured by the numpy float64
evaluator, is below ``ftol`` and the certificate says minimum. The iteration budget
``max_iterations`` counts device iterations over the whole call; ``fallback`` names a
second device method that continues, from where the first stopped, when the first
spends its share.
"""

import time

import numpy as np

from openmm_rings.errors import ParameterError
from openmm_rings.geometry import wrap
from openmm_rings.minimize.certify import Certifier
from openmm_rings.minimize.device import METHODS, DevicePhase
from openmm_rings.minimize.newton import CONVERGED as POLISHED
from openmm_rings.minimize.newton import NewtonPolish
from openmm_rings.minimize.result import MinimizationResult
from openmm_rings.minimize.trust import TrustRegionNewton

POLISHES = ("auto", "trust", "newton", "none")
"""Second-order stages: chosen by size and platform, trust-region Newton from the start,
a Newton polish after the device phase, or none (device phase alone)."""

SWITCH = {"trust": float("inf"), "newton": 1e-3}
"""Default switch norm of each second-order stage."""

TRUST_UP_TO = 20000
"""``polish="auto"`` takes ``"trust"`` up to this many monomers unless the platform is
CUDA or the device method is not FIRE, and ``"newton"`` otherwise (benchmarks/RESULTS.md,
"Trust-region Newton"): a trust-region step costs a factorization, about 6 ms at 2,500
monomers and growing faster than N, against a FIRE iteration's 0.5-2 ms on the CPU's
OpenCL; a GPU's FIRE iteration is far cheaper, so the device phase keeps the decades it
is good at."""

_MAX_ROUNDS = 12
"""Device <-> polish hand-overs per pipeline pass."""


class Minimizer:
    """Minimize configurations of one assembly, reusing one Context.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
        Rings and model constants (the fixed physics).
    method : str
        Device method: ``"fire"`` (default), ``"cg"`` or ``"local"`` (:data:`METHODS`).
    polish : str or None
        ``"auto"`` (default: ``"trust"`` or ``"newton"``, see :data:`TRUST_UP_TO`),
        ``"trust"``, ``"newton"`` or ``"none"``
        (:data:`POLISHES`; None means ``"none"``).
    switch : float, optional
        Force norm at which the device phase hands over to the second-order stage
        (reduced units; default :data:`SWITCH` of the stage; ``inf``: no device phase
        before the stage).
    platform : str, optional
        OpenMM platform name; the fastest double-precision one by default
        (:func:`openmm_rings.platform.select_platform`).
    energy_scale : float, optional
        Factor on every energy term of the device System.
    pair_list : bool, optional
        WCA on a Verlet pair list on the device (default: on for fire and cg).
    skin : float
        Verlet list skin (reduced length).
    segment : int
        Monomers per fused bonded term on the device (:mod:`.fused`; 0: the System's
        own forces).
    max_iterations : int
        Device iteration budget of one minimization (each device method its own).
    refinements : int
        Device target halvings after the float64 re-measurement disagrees.
    fallback : str, optional
        Device method that continues when ``method`` spends its budget.
    max_solves : int, optional
        Factorizations per call of the second-order stage (default for ``"trust"``:
        8 per monomer, at least 20,000 (:attr:`.trust.TrustRegionNewton.solves_per_monomer`);
        30 for ``"newton"``).
    certify_rtol : float
        Saddle tolerance relative to the stiffest scale (:mod:`.certify`).
    lambda_min : bool
        Compute the lowest non-zero eigenvalue of each minimum (an observable).
    escapes : int
        Saddle escapes per minimization.
    **method_options
        Passed to the device method's class (e.g. ``dt_max`` for FIRE).
    """

    def __init__(self, assembly, method="fire", polish="auto", switch=None, platform=None,
                 energy_scale=None, pair_list=None, skin=0.5, segment=8, max_iterations=100000,
                 refinements=3, fallback=None, max_solves=None, certify_rtol=1e-8,
                 lambda_min=True, escapes=3, **method_options):
        if fallback is not None and fallback not in METHODS:
            raise ParameterError("fallback", f"must be one of {sorted(METHODS)} or None")
        polish = "none" if polish is None else polish
        if polish not in POLISHES:
            raise ParameterError("polish", f"must be one of {list(POLISHES)}, got {polish!r}")
        if not max_iterations >= 1:
            raise ParameterError("max_iterations", f"must be >= 1, got {max_iterations}")
        if switch is not None and not switch > 0:
            raise ParameterError("switch", f"must be > 0, got {switch}")
        if max_solves is not None and not max_solves >= 1:
            raise ParameterError("max_solves", f"must be >= 1, got {max_solves}")
        self.assembly = assembly
        self.device = DevicePhase(assembly, method, platform, energy_scale, pair_list, skin,
                                  segment, refinements, **method_options)
        self.platform_name = self.device.platform_name
        self.energy_scale = self.device.energy_scale
        self.method_name = method
        if polish == "auto":
            polish = _auto(assembly.n_monomers, self.platform_name, method)
        self.polish = _second_order(polish, assembly, max_solves)
        self.certifier = Certifier(assembly, certify_rtol, lambda_min)
        self.switch = float(SWITCH.get(polish, 0.0) if switch is None else switch)
        self.max_iterations = int(max_iterations)
        self.escapes = int(escapes)
        self._fallback_method = fallback
        self._fallback = None
        self._device_options = (platform, energy_scale, pair_list, skin, segment, refinements)

    def describe(self):
        """One line on how a step is minimized, for a run's log."""
        if self.polish is not None and self.polish.name == "trust" and self.switch == np.inf:
            return ("step: trust-region Newton with the exact Hessian from the affine start, "
                    f"float64 on the CPU (the {self.platform_name} platform only if it stalls)")
        second = {"newton": f", then Newton polish from |F| < {self.switch:g}",
                  "trust": f", then trust-region Newton from |F| < {self.switch:g}"}
        name = None if self.polish is None else self.polish.name
        return f"step: {self.method_name} on {self.platform_name}{second.get(name, '')}"

    @property
    def pair_list_builds(self):
        """Verlet lists built so far by the device phase."""
        return self.device.pair_list_builds

    def minimize(self, positions, box_length, ftol=1e-7):
        """Minimize one configuration to a certified minimum with |F|_2 < ``ftol``.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            Start coordinates (reduced units), z = 0; need not be wrapped.
        box_length : float
            Side L of the periodic square box.
        ftol : float
            Tolerance on the 2-norm of the global force vector (x and y).

        Returns
        -------
        MinimizationResult
            Verified by :meth:`openmm_rings.Assembly.evaluate` and certified by the
            exact Hessian.

        Raises
        ------
        openmm_rings.BondBrokenError
            If a FENE bond reaches R_F during the minimization.
        """
        start = time.perf_counter()
        box_length, ftol = float(box_length), float(ftol)
        x = _checked_positions(positions, self.assembly.n_monomers, box_length)
        work = _Work(self.platform_name, self.method_name,
                     None if self.polish is None else self.polish.name)
        escapes = 0
        while True:
            x, ev, reason = self._descend(x, box_length, ftol, work)
            if ev.fnorm >= ftol:
                certificate = None
                break
            t0 = time.perf_counter()
            certificate = self.certifier.certify(x, box_length)
            work.times["certify"] += time.perf_counter() - t0
            if certificate.minimum:
                break
            if escapes == self.escapes:
                reason = f"saddle ({certificate.negative} negative modes) after {escapes} escapes"
                break
            t0 = time.perf_counter()
            x, _ = self.certifier.escape(x, ev, box_length, certificate)
            work.times["certify"] += time.perf_counter() - t0
            escapes += 1
        converged = bool(ev.fnorm < ftol and certificate is not None and certificate.minimum)
        return work.result(x, box_length, ev, ftol, converged, "converged" if converged else reason,
                           certificate, escapes, time.perf_counter() - start)

    def _descend(self, x, box_length, ftol, work):
        """Device phase and polish, handing over until |F| < ftol or the budget is spent.

        After :data:`_MAX_ROUNDS` hand-overs the device phase finishes alone.
        """
        target = self.switch if self.polish is not None else ftol
        for round_ in range(_MAX_ROUNDS + 1):
            last = self.polish is None or round_ == _MAX_ROUNDS
            if last or np.isfinite(target):
                outcome = self._device_run(x, box_length, ftol if last else max(target, ftol),
                                           work)
                x, ev, reason = outcome.positions, outcome.evaluation, outcome.reason
                if last or not outcome.reached:
                    return x, ev, reason
            else:  # the second-order stage from the start
                ev = self.assembly.evaluate(x, box_length)
                work.float64_evaluations += 1
            handed = ev.fnorm
            t0 = time.perf_counter()
            polished = self.polish.run(x, ev, box_length, ftol)
            work.times["polish"] += time.perf_counter() - t0
            work.solves += polished.solves
            work.float64_evaluations += polished.evaluations
            x, ev = polished.positions, polished.evaluation
            if polished.reason == POLISHED:
                return x, ev, "converged"
            target = 0.1 * min(handed, ev.fnorm)
        raise AssertionError("unreachable")

    def _device_run(self, x, box_length, target, work):
        """The device phase, then the fallback method if the first spent its budget."""
        t0 = time.perf_counter()
        remaining = max(1, self.max_iterations - work.primary_iterations)
        outcome = self.device.run(x, box_length, target, remaining)
        work.add(outcome, primary=True)
        if not outcome.reached and self._fallback_method is not None:
            if self._fallback is None:
                self._fallback = DevicePhase(self.assembly, self._fallback_method,
                                             *self._device_options)
            remaining = max(1, self.max_iterations - work.fallback_iterations)
            outcome = self._fallback.run(outcome.positions, box_length, target, remaining)
            work.add(outcome, primary=False, method=self._fallback_method)
        work.times["device"] += time.perf_counter() - t0
        return outcome

    def restart(self):
        """Make the next minimization start as a new Minimizer's would (see
        :meth:`.device.DevicePhase.restart`): resumed runs stay bit-identical."""
        self.device.restart()
        if self.polish is not None:
            self.polish.restart()
        if self._fallback is not None:
            self._fallback.restart()


class _Work:
    """Counters of one minimization, summed over its stages."""

    def __init__(self, platform, method, polish):
        self.platform = platform
        self.method, self.polish = method, polish
        self.methods = []
        self.primary_iterations = self.fallback_iterations = 0
        self.iterations = self.force_evaluations = self.refinements = self.builds = 0
        self.solves = self.float64_evaluations = 0
        self.device_fnorm = float("nan")
        self.times = {"device": 0.0, "polish": 0.0, "certify": 0.0}

    def add(self, outcome, primary, method=None):
        if primary:
            self.primary_iterations += outcome.iterations
            method = self.method
        else:
            self.fallback_iterations += outcome.iterations
        if method not in self.methods:
            self.methods.append(method)
        self.iterations += outcome.iterations
        self.force_evaluations += outcome.force_evaluations
        self.refinements += outcome.refinements
        self.builds += outcome.pair_list_builds
        self.device_fnorm = outcome.device_fnorm

    def result(self, x, box_length, ev, ftol, converged, reason, certificate, escapes, wall):
        stages = self.methods + ([self.polish] if self.solves else [])
        method = "+".join(stages) or self.method
        return MinimizationResult(
            positions=x, box_length=box_length, fnorm=ev.fnorm, converged=converged, ftol=ftol,
            iterations=self.iterations, force_evaluations=self.force_evaluations,
            wall_time=wall, method=method, platform=self.platform, evaluation=ev,
            device_fnorm=self.device_fnorm, refinements=self.refinements,
            pair_list_builds=self.builds, stop_reason=reason, newton_solves=self.solves,
            escapes=escapes, minimum=None if certificate is None else certificate.minimum,
            lambda_min=float("nan") if certificate is None else certificate.lambda_min,
            stage_times=dict(self.times))


def _auto(n_monomers, platform_name, method):
    """What ``polish="auto"`` means here: ``"trust"`` for FIRE (the default method) off
    CUDA up to :data:`TRUST_UP_TO` monomers, else ``"newton"`` (a device method named
    other than FIRE is asked for, so it runs)."""
    small = n_monomers <= TRUST_UP_TO
    return "trust" if small and platform_name != "CUDA" and method == "fire" else "newton"


def _second_order(polish, assembly, max_solves):
    """The second-order stage named ``polish`` (None for ``"none"``)."""
    if polish == "none":
        return None
    stage = {"trust": TrustRegionNewton, "newton": NewtonPolish}[polish]
    return stage(assembly) if max_solves is None else stage(assembly, max_solves)


def _checked_positions(positions, n_monomers, box_length):
    positions = np.array(positions, dtype=float)
    if positions.shape != (n_monomers, 3):
        raise ParameterError("positions", f"must have shape ({n_monomers}, 3), got "
                             f"{positions.shape}")
    if np.any(positions[:, 2] != 0.0):
        raise ParameterError("positions", "z must be exactly 0 (the model is two-dimensional)")
    if not box_length > 0:
        raise ParameterError("box_length", f"must be > 0, got {box_length}")
    return wrap(positions, box_length)
