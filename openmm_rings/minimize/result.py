"""The outcome of one minimization."""

from dataclasses import dataclass

import numpy as np

from openmm_rings.reference import Evaluation


@dataclass(frozen=True, eq=False)
class MinimizationResult:
    """A minimized configuration and what it cost, verified in double precision.

    Attributes
    ----------
    positions : ndarray, shape (N, 3)
        Final coordinates wrapped into [0, L), z exactly 0 (reduced units).
    box_length : float
        Side L the minimization ran at.
    fnorm : float
        2-norm of the global force vector (x and y of every monomer), re-measured by
        the numpy double-precision evaluator on ``positions``.
    converged : bool
        ``fnorm < ftol`` and ``minimum``. Never set from the platform's own force norm
        alone, nor for a saddle.
    ftol : float
        The tolerance asked for.
    iterations : int
        Minimizer iterations, summed over every stage.
    force_evaluations : int
        Force evaluations on the platform, summed over every stage.
    wall_time : float
        Seconds, from the call to the verified result.
    method : str
        The method, or methods joined by ``+`` when a fallback ran.
    platform : str
        OpenMM platform name.
    evaluation : openmm_rings.reference.Evaluation
        Energy, forces, pressure and monomer virial of ``positions``.
    device_fnorm : float
        |F|_2 as the platform last summed it (diagnostic).
    refinements : int
        Times the device target was tightened because the double-precision
        re-measurement disagreed with the platform.
    pair_list_builds : int
        Verlet pair lists built during this minimization.
    stop_reason : str
        Why the last stage stopped (``"converged"``, ``"iteration budget spent"``, ...).
    newton_solves : int
        Sparse factorizations of the second-order stage (trust-region or Newton polish).
    escapes : int
        Saddles escaped along their lowest eigenvector.
    minimum : bool or None
        The exact Hessian's verdict at ``positions`` (no eigenvalue below -tol); None
        when the force tolerance was not reached and nothing was certified.
    lambda_min : float
        Lowest Hessian eigenvalue apart from the exact zero modes (NaN when not
        computed): it goes to 0 at an instability.
    stage_times : dict
        Seconds spent in the ``device``, ``polish`` and ``certify`` stages.
    """

    positions: np.ndarray
    box_length: float
    fnorm: float
    converged: bool
    ftol: float
    iterations: int
    force_evaluations: int
    wall_time: float
    method: str
    platform: str
    evaluation: Evaluation
    device_fnorm: float
    refinements: int
    pair_list_builds: int
    stop_reason: str
    newton_solves: int = 0
    escapes: int = 0
    minimum: bool | None = None
    lambda_min: float = float("nan")
    stage_times: dict | None = None

    @property
    def energy(self):
        """Total potential energy (reduced units, whole system)."""
        return self.evaluation.energy

    @property
    def pressure(self):
        """Athermal virial pressure W / (2 L^2)."""
        return self.evaluation.pressure
