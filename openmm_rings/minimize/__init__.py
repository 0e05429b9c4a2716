"""Energy minimization to a certified minimum with |F|_2 < ftol, in double precision.

A minimization is a pipeline (:mod:`.engine`): a second-order stage with the exact sparse
Hessian, by default trust-region Newton from the affine start (:mod:`.trust`, on CPUs and
up to :data:`.engine.TRUST_UP_TO` monomers) or a device phase on the OpenMM platform
(:mod:`.device`; methods :data:`METHODS`: ``"fire"``, FIRE 2.0, default; ``"cg"``,
Polak-Ribiere+ with a secant line search on F . d; ``"local"``, OpenMM's
LocalEnergyMinimizer, for comparison: it stalls at |F| ~ 4e-4 on jammed packings) to a
switch norm followed by a Newton polish (:mod:`.newton`; ``polish: none`` turns the
second-order stage off), and a certification by the Hessian's inertia that rejects and
escapes saddles (:mod:`.certify`). ``fire`` and ``cg`` run as one ``CustomIntegrator``
step per device run, on a force representation built for them (WCA on a Verlet pair
list, bonded terms fused per ring segment); every result is re-measured with the numpy
double-precision evaluator before it is called converged.

On OpenCL through pocl (CPUs), set ``POCL_DEVICES=basic`` in the environment for systems
of a few thousand monomers (the single-threaded device has the lowest synchronisation
latency: 2x faster at N = 2048) and leave pocl's default ``pthread`` device for ~1e5
(1.7x faster there); see benchmarks/RESULTS.md.
"""

from openmm_rings.minimize.engine import METHODS, Minimizer
from openmm_rings.minimize.result import MinimizationResult

__all__ = ["METHODS", "MinimizationResult", "Minimizer", "minimize"]


def minimize(assembly, positions, box_length, ftol=1e-7, **options):
    """Minimize one configuration of an assembly to |F|_2 < ``ftol``.

    Builds a :class:`Minimizer` for this one call; to minimize many configurations
    of one assembly (a protocol), build a :class:`Minimizer` once and call its
    :meth:`Minimizer.minimize`.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    positions : ndarray, shape (N, 3)
        Start coordinates (reduced units), z = 0.
    box_length : float
        Side L of the periodic square box.
    ftol : float
        Tolerance on the 2-norm of the global force vector (x and y components).
    **options
        :class:`Minimizer` options: ``method``, ``polish``, ``switch``, ``platform``,
        ``energy_scale``, ``pair_list``, ``skin``, ``segment``, ``max_iterations``,
        ``refinements``, ``fallback``, ``max_solves``, ``certify_rtol``, ``lambda_min``,
        ``escapes`` and the method's own (e.g. FIRE's ``dt_max``, CG's
        ``initial_step``).

    Returns
    -------
    MinimizationResult
    """
    return Minimizer(assembly, **options).minimize(positions, box_length, ftol)
