"""The minimization engine: one System and Context reused over a protocol's steps.

A :class:`Minimizer` builds the System (energies scaled, WCA on a Verlet pair list) and
its Context once, on the first call, and after that only loads positions and box.
Each :meth:`Minimizer.minimize` runs the device minimizer until it stops, rebuilds the
pair list when the device says it is stale, and verifies the result with the numpy
double-precision evaluator. When the platform claims convergence that the evaluator
does not confirm (fixed-point rounding), it halves the device target and carries on,
at most ``refinements`` times. A minimization that spends its budget is returned with
``converged=False``, after an optional fallback method has had its own budget.
"""

import time

import numpy as np
import openmm

from openmm_rings.errors import ParameterError
from openmm_rings.geometry import wrap
from openmm_rings.minimize.cg import ConjugateGradientMinimizer
from openmm_rings.minimize.fire import FireMinimizer
from openmm_rings.minimize.fused import contiguous_rings, fuse_ring_terms
from openmm_rings.minimize.integrator import (
    BUDGET,
    CONVERGED,
    NONFINITE,
    REBUILD,
    STATUS_NAMES,
)
from openmm_rings.minimize.local import LocalMinimizer
from openmm_rings.minimize.pairlist import NO_LIMIT, VerletPairList
from openmm_rings.minimize.result import MinimizationResult
from openmm_rings.platform import openmm_quietly, select_platform, set_configuration

METHODS = {"fire": FireMinimizer, "cg": ConjugateGradientMinimizer, "local": LocalMinimizer}
"""Method name -> minimizer class."""

FIXED_POINT_ENERGY_SCALE = 1024.0
"""Default energy scale on CUDA and OpenCL: a power of two, so scaling back is exact;
it lowers the 2^-32 fixed-point force rounding 1024-fold and leaves forces up to
~2e6 (reduced units) inside the 64-bit accumulators."""

_EARLY_REBUILD = 0.25
"""Rebuild before starting when compression has left less than this fraction of the
skin's reach."""


class Minimizer:
    """Minimize configurations of one assembly, reusing one Context.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
        Rings and model constants (the fixed physics).
    method : str
        ``"fire"`` (default), ``"cg"`` or ``"local"`` (:data:`METHODS`).
    platform : str, optional
        OpenMM platform name; the fastest double-precision one by default
        (:func:`openmm_rings.platform.select_platform`).
    energy_scale : float, optional
        Factor on every energy term; :data:`FIXED_POINT_ENERGY_SCALE` on CUDA and
        OpenCL, 1 elsewhere.
    pair_list : bool, optional
        Replace the WCA ``CustomNonbondedForce`` by a bond force over a Verlet list
        (:mod:`openmm_rings.minimize.pairlist`). Default: on for ``fire`` and ``cg``;
        ``local`` cannot use it.
    skin : float
        Verlet list skin (reduced length).
    segment : int
        With the pair list, carry each ring's FENE, bonded-pair WCA and bending terms
        in one force term per segment of this many monomers
        (:mod:`openmm_rings.minimize.fused`); 0 keeps the System's own forces.
        Shortened to fit the smallest ring.
    max_iterations : int
        Iteration budget of one minimization (each stage, fallback included).
    refinements : int
        How many times the device target may be halved after the double-precision
        re-measurement disagrees with the platform.
    fallback : str, optional
        Method to continue with, from where the first stopped, when it spends its
        budget unconverged.
    **method_options
        Passed to the method's class (e.g. ``dt_max`` for FIRE).

    Attributes
    ----------
    platform_name : str
    energy_scale : float
    pair_list_builds : int
        Verlet lists built so far (each one costs a ``Context.reinitialize``).
    """

    def __init__(self, assembly, method="fire", platform=None, energy_scale=None,
                 pair_list=None, skin=0.5, segment=8, max_iterations=100000, refinements=3,
                 fallback=None, **method_options):
        if method not in METHODS:
            raise ParameterError("method", f"must be one of {sorted(METHODS)}, got {method!r}")
        if fallback is not None and fallback not in METHODS:
            raise ParameterError("fallback", f"must be one of {sorted(METHODS)} or None")
        if not max_iterations >= 1:
            raise ParameterError("max_iterations", f"must be >= 1, got {max_iterations}")
        self.assembly = assembly
        self._platform, self._properties = select_platform(platform, assembly.n_monomers)
        self.platform_name = self._platform.getName()
        if energy_scale is None:
            fixed_point = self.platform_name in ("CUDA", "OpenCL")
            energy_scale = FIXED_POINT_ENERGY_SCALE if fixed_point else 1.0
        self.energy_scale = float(energy_scale)
        self.method_name = method
        self.method = METHODS[method](self.energy_scale, **method_options)
        uses_pairs = getattr(self.method, "uses_pair_list", True)
        if pair_list and not uses_pairs:
            raise ParameterError("pair_list", f"method {method!r} cannot use a Verlet list")
        self.system = assembly.to_openmm(energy_scale=self.energy_scale)
        use_pairs = uses_pairs if pair_list is None else pair_list
        self.pairs = None
        if use_pairs:
            segment = min(int(segment), int(assembly.ring_sizes.min()) - 2)
            exclude = None
            if segment > 0:
                exclude = fuse_ring_terms(self.system, assembly.topology, assembly.constants,
                                          segment, self.energy_scale)
            self.pairs = VerletPairList(self.system, skin, exclude)
        self.max_iterations = int(max_iterations)
        self.refinements = int(refinements)
        self._fallback_method = fallback
        self._fallback = None
        self._options = {"platform": self.platform_name, "energy_scale": self.energy_scale,
                         "skin": skin, "segment": segment, "max_iterations": max_iterations,
                         "refinements": refinements}
        self.context = None
        self.pair_list_builds = 0
        self._fresh_list = False

    def minimize(self, positions, box_length, ftol=1e-7):
        """Minimize one configuration to |F|_2 < ``ftol``.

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
            Verified by :meth:`openmm_rings.Assembly.evaluate`.

        Raises
        ------
        openmm_rings.BondBrokenError
            If a FENE bond reaches R_F during the minimization.
        """
        start = time.perf_counter()
        result = self._minimize_stage(positions, float(box_length), float(ftol), start)
        if result.converged or self._fallback_method is None:
            return result
        if self._fallback is None:
            self._fallback = Minimizer(self.assembly, self._fallback_method, **self._options)
        second = self._fallback._minimize_stage(result.positions, result.box_length,
                                                result.ftol, start)
        return MinimizationResult(
            **{**second.__dict__,
               "iterations": result.iterations + second.iterations,
               "force_evaluations": result.force_evaluations + second.force_evaluations,
               "method": f"{result.method}+{second.method}",
               "refinements": result.refinements + second.refinements,
               "pair_list_builds": result.pair_list_builds + second.pair_list_builds})

    def _minimize_stage(self, positions, box_length, ftol, start):
        positions = _checked_positions(positions, self.assembly.n_monomers, box_length)
        builds = self.pair_list_builds
        self._load(positions, box_length)
        method = self.method
        method.begin(ftol, self.max_iterations)
        target, refinements = ftol, 0
        while True:
            status = method.run(self.context)
            if status == REBUILD:
                self._rebuild(self._context_positions(), box_length)
                method.resume(recomputed=True)
                continue
            if status == NONFINITE:
                self.assembly.evaluate(wrap(self._context_positions(), box_length), box_length)
                raise FloatingPointError("the minimizer produced non-finite forces")
            final = wrap(self._context_positions(), box_length)
            final[:, 2] = 0.0
            evaluation = self.assembly.evaluate(final, box_length)
            if status == BUDGET or evaluation.fnorm < ftol or refinements == self.refinements:
                break
            refinements += 1
            target = 0.5 * min(target, evaluation.fnorm)
            method.set_target(target)
            method.resume()
        converged = bool(evaluation.fnorm < ftol)
        reason = "converged" if converged else STATUS_NAMES[status]
        if status == CONVERGED and not converged:
            reason = "platform converged, double precision did not confirm"
        return MinimizationResult(
            positions=final, box_length=box_length, fnorm=evaluation.fnorm,
            converged=converged, ftol=ftol, iterations=method.iterations,
            force_evaluations=method.force_evaluations,
            wall_time=time.perf_counter() - start, method=self.method_name,
            platform=self.platform_name, evaluation=evaluation,
            device_fnorm=method.device_fnorm, refinements=refinements,
            pair_list_builds=self.pair_list_builds - builds, stop_reason=reason)

    def _load(self, positions, box_length):
        """Load wrapped positions and the box; build or rebuild the Verlet list if due."""
        if self.pairs is None:
            if self.context is None:
                self._create_context()
            set_configuration(self.context, positions, box_length)
            if hasattr(self.method, "set_pair_test"):
                self.method.set_pair_test(1.0, NO_LIMIT)
            return
        if self.context is None:
            loaded = contiguous_rings(positions, self.assembly.topology, box_length)
            self.pairs.build(loaded, box_length)
            self.pair_list_builds += 1
            self._create_context()
            self.method.set_pair_reference(loaded)
        elif self._fresh_list:
            loaded = contiguous_rings(positions, self.assembly.topology, box_length)
            self._rebuild(loaded, box_length)
        else:
            loaded, displacement = self.pairs.nearest_images(positions, box_length)
            reach = self.pairs.reach(box_length)
            if displacement > reach or reach < _EARLY_REBUILD * self.pairs.skin / np.sqrt(8.0):
                loaded = contiguous_rings(positions, self.assembly.topology, box_length)
                self._rebuild(loaded, box_length)
        self._fresh_list = False
        set_configuration(self.context, loaded, box_length)
        self.method.set_pair_test(box_length / self.pairs.reference_box,
                                  self.pairs.reach(box_length))

    def restart(self):
        """Make the next minimization start as a new Minimizer's would.

        The Verlet list (and the periodic images it holds positions in) depends on
        where it was last built, so two minimizers at the same configuration can
        differ in the last bits. After ``restart`` the next call rebuilds the list
        from its own start positions, exactly as a fresh Minimizer does: a protocol
        that restarts at every checkpoint gives a resumed run bit-identical results.
        """
        if self._fallback is not None:
            self._fallback.restart()
        self._fresh_list = self.pairs is not None and self.context is not None

    def _create_context(self):
        with openmm_quietly():
            self.context = openmm.Context(self.system, self.method.integrator,
                                          self._platform, self._properties)
        if self.method_name == "local" and _is_pocl(self.context):
            raise ParameterError("method", "'local' (LocalEnergyMinimizer) crashes the process"
                                 " on OpenCL through pocl in OpenMM 8.6.1; use platform"
                                 " 'Reference' or another method")
        if hasattr(self.method, "set_mask"):
            self.method.set_mask(self.assembly.n_monomers)

    def _rebuild(self, positions, box_length):
        """New Verlet list from positions as they are (or will be) in the context."""
        self.pairs.build(positions, box_length)
        self.pair_list_builds += 1
        with openmm_quietly():
            self.context.reinitialize(preserveState=True)
        self.method.set_pair_reference(positions)
        self.method.set_pair_test(1.0, self.pairs.reach(box_length))

    def _context_positions(self):
        state = self.context.getState(getPositions=True)
        return np.array(state.getPositions(asNumpy=True).value_in_unit(openmm.unit.nanometer))


def _is_pocl(context):
    if context.getPlatform().getName() != "OpenCL":
        return False
    name = context.getPlatform().getPropertyValue(context, "OpenCLPlatformName")
    return "portable computing language" in name.lower() or "pocl" in name.lower()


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
