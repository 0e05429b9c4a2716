"""The device phase: a first-order minimizer run on the OpenMM platform to a target norm.

A :class:`DevicePhase` builds the System (energies scaled, WCA on a Verlet pair list)
and its Context once, on the first call, and after that only loads positions and box.
:meth:`DevicePhase.run` runs the device minimizer until it stops, rebuilds the pair
list when the device says it is stale, and re-measures the result with the numpy
double-precision evaluator. When the platform claims a target that the evaluator does
not confirm (fixed-point rounding), it halves the device target and carries on, at
most ``refinements`` times.
"""

from dataclasses import dataclass

import numpy as np
import openmm

from openmm_rings.errors import ParameterError
from openmm_rings.geometry import wrap
from openmm_rings.minimize.cg import ConjugateGradientMinimizer
from openmm_rings.minimize.fire import FireMinimizer
from openmm_rings.minimize.fused import contiguous_rings, fuse_ring_terms
from openmm_rings.minimize.integrator import BUDGET, CONVERGED, NONFINITE, REBUILD, STATUS_NAMES
from openmm_rings.minimize.local import LocalMinimizer
from openmm_rings.minimize.pairlist import NO_LIMIT, VerletPairList
from openmm_rings.platform import openmm_quietly, select_platform, set_configuration

METHODS = {"fire": FireMinimizer, "cg": ConjugateGradientMinimizer, "local": LocalMinimizer}
"""Device method name -> minimizer class."""

FIXED_POINT_ENERGY_SCALE = 1024.0
"""Default energy scale on CUDA and OpenCL: a power of two, so scaling back is exact;
it lowers the 2^-32 fixed-point force rounding 1024-fold and leaves forces up to
~2e6 (reduced units) inside the 64-bit accumulators."""

_EARLY_REBUILD = 0.25
"""Rebuild before starting when compression has left less than this fraction of the
skin's reach."""


@dataclass(frozen=True, eq=False)
class DeviceOutcome:
    """What one device run returned, re-measured in double precision.

    Attributes
    ----------
    positions : ndarray, shape (N, 3)
        Wrapped, z exactly 0.
    evaluation : openmm_rings.reference.Evaluation
    reached : bool
        ``evaluation.fnorm < target``.
    reason : str
        Why the device stopped (``"converged"``, ``"iteration budget spent"``, ...).
    iterations, force_evaluations, refinements, pair_list_builds : int
    device_fnorm : float
        |F|_2 as the platform last summed it.
    """

    positions: np.ndarray
    evaluation: object
    reached: bool
    reason: str
    iterations: int
    force_evaluations: int
    refinements: int
    pair_list_builds: int
    device_fnorm: float


class DevicePhase:
    """A first-order minimizer on the platform, reusing one Context.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    method : str
        ``"fire"``, ``"cg"`` or ``"local"`` (:data:`METHODS`).
    platform : str, optional
        OpenMM platform name; the fastest double-precision one by default.
    energy_scale : float, optional
        Factor on every energy term; :data:`FIXED_POINT_ENERGY_SCALE` on CUDA and
        OpenCL, 1 elsewhere.
    pair_list : bool, optional
        WCA on a Verlet list (default: on for ``fire`` and ``cg``).
    skin : float
    segment : int
        Monomers per fused bonded term (0: the System's own forces).
    refinements : int
    **method_options
        Passed to the method's class.
    """

    def __init__(self, assembly, method="fire", platform=None, energy_scale=None,
                 pair_list=None, skin=0.5, segment=8, refinements=3, **method_options):
        if method not in METHODS:
            raise ParameterError("method", f"must be one of {sorted(METHODS)}, got {method!r}")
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
        self.segment = int(segment)
        if use_pairs:
            self.segment = min(self.segment, int(assembly.ring_sizes.min()) - 2)
            exclude = None
            if self.segment > 0:
                exclude = fuse_ring_terms(self.system, assembly.topology, assembly.constants,
                                          self.segment, self.energy_scale)
            self.pairs = VerletPairList(self.system, skin, exclude)
        self.skin = skin
        self.refinements = int(refinements)
        self.context = None
        self.pair_list_builds = 0
        self._fresh_list = False

    def run(self, positions, box_length, target, max_iterations):
        """Minimize on the device until |F|_2 < ``target`` (float64) or the budget is spent.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            Wrapped start coordinates, z = 0.
        box_length : float
        target : float
            Tolerance on the global force norm (reduced units).
        max_iterations : int
            Iteration budget of this run.

        Returns
        -------
        DeviceOutcome
        """
        builds = self.pair_list_builds
        self._load(positions, box_length)
        method = self.method
        method.begin(target, max_iterations)
        device_target, refinements = target, 0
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
            if status == BUDGET or evaluation.fnorm < target or refinements == self.refinements:
                break
            refinements += 1
            device_target = 0.5 * min(device_target, evaluation.fnorm)
            method.set_target(device_target)
            method.resume()
        reached = bool(evaluation.fnorm < target)
        reason = "converged" if reached else STATUS_NAMES[status]
        if status == CONVERGED and not reached:
            reason = "platform converged, double precision did not confirm"
        return DeviceOutcome(final, evaluation, reached, reason, method.iterations,
                             method.force_evaluations, refinements,
                             self.pair_list_builds - builds, method.device_fnorm)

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
        """Make the next run start as a new phase's would (rebuild the list from its start).

        The Verlet list (and the periodic images it holds positions in) depends on
        where it was last built, so two phases at the same configuration can differ in
        the last bits; after ``restart`` a protocol that restarts at every checkpoint
        gives a resumed run bit-identical results.
        """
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
