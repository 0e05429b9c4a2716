"""The legs of a run, from its observables (SPEC section 5).

A leg (a *branch* in the paper's words) is one leg of the schedule: all its steps share
a direction. Its first sample is the state the leg starts from (the previous leg's last
step), so consecutive legs share their turning sample. A cycle is one compression and
the decompression after it (the ``cycle`` column).
"""

import numpy as np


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
