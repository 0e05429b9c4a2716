"""Tables of a run's branches and cycles, from its observables (SPEC section 5).

A branch is one leg of the schedule: all its steps share a direction. Its first
sample is the state the leg starts from (the previous leg's last step), so
consecutive branches share their turning sample. A cycle is one compression and the
decompression after it (the ``cycle`` column). Two branches of one direction compared
on the densities both visited test return-point memory (:func:`memory_table`).
"""

import numpy as np

from openmm_rings.analysis import (
    JAMMING_PRESSURE,
    branch_difference,
    buckling_density,
    bulk_modulus,
    hysteresis,
    jamming_density,
    loop_area,
    unjamming_density,
    z_at_jamming,
)
from openmm_rings.errors import ParameterError

BRANCH_COLUMNS = (
    "branch",
    "cycle",
    "direction",
    "rho_start",
    "rho_end",
    "steps",
    "rho_J",
    "Z_J",
    "rho_unjam",
    "rho_b",
    "B_max",
    "rho_B_max",
    "P_max",
    "unconverged",
)
CYCLE_COLUMNS = (
    "cycle",
    "rho_min",
    "rho_max",
    "rho_J",
    "Z_J",
    "rho_b",
    "rho_unjam",
    "loop_area",
    "dP_min",
    "rho_at_dP_min",
)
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


def branches(observables):
    """Index arrays of each leg of a run, with the leg's starting sample prepended.

    Parameters
    ----------
    observables : dict of ndarray
        Columns of ``observables.csv`` (``step`` order).

    Returns
    -------
    list of (ndarray of int, int, int)
        ``(rows, direction, cycle)`` per leg, in run order.
    """
    leg, direction = observables["leg"], observables["direction"]
    out = []
    moving = np.flatnonzero(direction != 0)
    for value in np.unique(leg[moving]):
        rows = np.flatnonzero((leg == value) & (direction != 0))
        rows = np.concatenate([[rows[0] - 1], rows]) if rows[0] > 0 else rows
        out.append((rows, int(direction[rows[-1]]), int(observables["cycle"][rows[-1]])))
    return out


def branch_table(observables, p_j=JAMMING_PRESSURE):
    """One row per branch: jamming, unjamming and buckling densities, Z_J, peak B.

    Parameters
    ----------
    observables : dict of ndarray
    p_j : float
        Jamming threshold on P (reduced units).

    Returns
    -------
    list of dict
        Keys :data:`BRANCH_COLUMNS`; quantities that do not apply to the branch's
        direction are NaN.
    """
    rows = []
    for k, (idx, direction, cycle) in enumerate(branches(observables)):
        rho, pressure = observables["rho"][idx], observables["P"][idx]
        row = dict.fromkeys(BRANCH_COLUMNS, float("nan"))
        row.update(
            branch=k,
            cycle=cycle,
            direction=direction,
            rho_start=float(rho[0]),
            rho_end=float(rho[-1]),
            steps=len(idx) - 1,
            P_max=float(pressure.max()),
            unconverged=int(np.sum(~observables["converged"][idx[1:]])),
        )
        if len(idx) >= 2:
            modulus = bulk_modulus(rho, pressure)
            row["B_max"] = float(np.max(modulus))
            # past jamming B rises, then falls at buckling: a second estimate of rho_b
            row["rho_B_max"] = float(rho[np.argmax(modulus)])
            if direction == 1:
                row["rho_J"] = jamming_density(rho, pressure, p_j)
                row["Z_J"] = z_at_jamming(rho, pressure, observables["Z"][idx], p_j)
                rho_j = row["rho_J"] if np.isfinite(row["rho_J"]) else None
                row["rho_b"] = buckling_density(rho, observables["chi_a"][idx], rho_j)
            else:
                row["rho_unjam"] = unjamming_density(rho, pressure, p_j)
        rows.append(row)
    return rows


def cycle_table(observables, p_j=JAMMING_PRESSURE):
    """One row per complete cycle (a compression branch followed by a decompression).

    Returns
    -------
    list of dict
        Keys :data:`CYCLE_COLUMNS`: densities of the compression branch, unjamming
        density of the decompression, the loop area (closed integral of P drho,
        positive when compression pressure is higher) and the minimum of
        dP = P_decompression - P_compression on the shared densities.
    """
    legs = branches(observables)
    table = branch_table(observables, p_j)
    rows = []
    for k in range(len(legs) - 1):
        (up, d_up, cycle), (down, d_down, _) = legs[k], legs[k + 1]
        if d_up != 1 or d_down != -1:
            continue
        rho = np.concatenate([observables["rho"][up], observables["rho"][down[1:]]])
        pressure = np.concatenate([observables["P"][up], observables["P"][down[1:]]])
        shared, dp = hysteresis(
            observables["rho"][up],
            observables["P"][up],
            observables["rho"][down],
            observables["P"][down],
        )
        at = int(np.argmin(dp)) if len(dp) else None
        rows.append(
            {
                "cycle": cycle,
                "rho_min": float(min(rho)),
                "rho_max": float(max(rho)),
                "rho_J": table[k]["rho_J"],
                "Z_J": table[k]["Z_J"],
                "rho_b": table[k]["rho_b"],
                "rho_unjam": table[k + 1]["rho_unjam"],
                "loop_area": loop_area(rho, pressure),
                "dP_min": float(dp[at]) if at is not None else float("nan"),
                "rho_at_dP_min": float(shared[at]) if at is not None else float("nan"),
            }
        )
    return rows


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
