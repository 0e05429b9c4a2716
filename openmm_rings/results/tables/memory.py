"""``memory.csv``: pairs of legs of one direction compared where both ran (Fig. 4).

Two legs of one direction compared on the densities both visited test return-point
memory (:func:`memory_table`); :func:`compare_branches` compares legs of two runs.
"""

import numpy as np

from openmm_rings.analysis import branch_difference
from openmm_rings.errors import ParameterError

from ..legs import branches
from ._table import Table

FILE = "memory.csv"
MEMORY_COLUMNS = (
    "branch_a",
    "branch_b",
    "direction",
    "rho_start_a",
    "rho_end_a",
    "rho_start_b",
    "rho_end_b",
    "n_shared",
    "rho_low",
    "rho_high",
    "dP_rms",
    "dP_max",
    "P_mean",
    "relative_rms",
)
COLUMNS = MEMORY_COLUMNS


def compute(analysis):
    """:func:`memory_table` of the run (:class:`.Table`)."""
    rows = memory_table(analysis.run.observables)
    return Table(rows, [] if rows else ["memory: no two legs of one direction share 3 densities"])


def memory_table(observables, min_shared=3):
    """Every pair of branches of one direction compared on the densities both visited.

    The memory tests of Fig. 4 ask whether a leg run after a perturbation (a larger
    cycle, an overdrive, a nested loop) retraces the same leg before it: a small
    ``relative_rms`` for the pair (before, after) says it does. Pairs of consecutive
    training cycles give the scale of cycle-to-cycle change to compare with.

    Parameters
    ----------
    observables : dict of ndarray
    min_shared : int
        Least number of shared densities for a pair to be listed.

    Returns
    -------
    list of dict
        Keys :data:`MEMORY_COLUMNS`, ``branch_a < branch_b`` (the numbering of
        :func:`branch_table`): the shared density range, the rms and the largest
        absolute value of dP = P_b - P_a there, the mean of |P_a| there, and
        ``relative_rms = dP_rms / P_mean`` (NaN when P_mean is 0).
    """
    legs = branches(observables)
    rows = []
    for a, (idx_a, direction, _) in enumerate(legs):
        for b in range(a + 1, len(legs)):
            idx_b, direction_b, _ = legs[b]
            if direction_b != direction or len(idx_a) < 2 or len(idx_b) < 2:
                continue
            row = _compare(observables, idx_a, observables, idx_b)
            if row["n_shared"] >= min_shared:
                rows.append({"branch_a": a, "branch_b": b, "direction": direction, **row})
    return rows


def compare_branches(observables_a, branch_a, observables_b, branch_b):
    """Branch ``branch_a`` of one run against ``branch_b`` of another (or the same) run.

    The memory test of :func:`memory_table` across runs: a run forked from another
    (``openmm-rings run --from``) and perturbed (an overdrive) against the parent's leg
    at the same place of the schedule unperturbed.

    Parameters
    ----------
    observables_a, observables_b : dict of ndarray
        Columns of the two runs' ``observables.csv``.
    branch_a, branch_b : int
        Branch numbers (those of :func:`branch_table`, from 0) in each run.

    Returns
    -------
    dict
        Keys :data:`MEMORY_COLUMNS`; ``direction`` is branch a's. ``n_shared`` is 0, and
        the differences NaN, when the branches share no density.

    Raises
    ------
    ParameterError
        ``branch_a`` or ``branch_b`` is not a branch of its run.
    """
    picked = []
    for name, observables, k in (("branch_a", observables_a, branch_a),
                                 ("branch_b", observables_b, branch_b)):
        legs = branches(observables)
        if not 0 <= k < len(legs):
            raise ParameterError(name, f"must be in 0 .. {len(legs) - 1}, got {k}")
        picked.append(legs[k])
    (idx_a, direction, _), (idx_b, _, _) = picked
    return {"branch_a": branch_a, "branch_b": branch_b, "direction": direction,
            **_compare(observables_a, idx_a, observables_b, idx_b)}


def _compare(observables_a, idx_a, observables_b, idx_b):
    """The MEMORY_COLUMNS past ``direction`` for rows ``idx_a`` of a and ``idx_b`` of b."""
    rho_a, p_a = observables_a["rho"][idx_a], observables_a["P"][idx_a]
    rho_b, p_b = observables_b["rho"][idx_b], observables_b["P"][idx_b]
    shared, dp = branch_difference(rho_a, p_a, rho_b, p_b)
    row = {"rho_start_a": float(rho_a[0]), "rho_end_a": float(rho_a[-1]),
           "rho_start_b": float(rho_b[0]), "rho_end_b": float(rho_b[-1]),
           "n_shared": len(shared)}
    if not len(shared):
        nan = float("nan")
        return {**row, "rho_low": nan, "rho_high": nan, "dP_rms": nan, "dP_max": nan,
                "P_mean": nan, "relative_rms": nan}
    scale = float(np.mean(np.abs(p_a[np.isin(rho_a, shared)])))
    rms = float(np.sqrt(np.mean(dp**2)))
    return {**row, "rho_low": float(shared[0]), "rho_high": float(shared[-1]),
            "dP_rms": rms, "dP_max": float(np.max(np.abs(dp))), "P_mean": scale,
            "relative_rms": rms / scale if scale > 0 else float("nan")}
