"""The legs of a run, from its observables (SPEC section 5).

A leg (a *branch* in the paper's words) is one leg of the schedule: all its steps share
a direction. Its first sample is the state the leg starts from (the previous leg's last
step), so consecutive legs share their turning sample. A cycle is one compression and
the decompression after it (the ``cycle`` column).
"""

from dataclasses import dataclass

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


@dataclass(frozen=True)
class Leg:
    """One leg of a run.

    Attributes
    ----------
    number : int
        The ``leg`` column (global leg counter).
    cycle : int
        The ``cycle`` column of the leg's rows.
    direction : int
        +1 compression, -1 decompression.
    rows : ndarray of int
        Observables rows of the leg with its starting state prepended (the previous
        leg's last row, or row 0 for the first leg).
    complete : bool
        Whether the leg has ended: another leg follows it, or the run is done. The
        last leg of a run still in progress is not complete, and its last row is not
        a turning point.
    """

    number: int
    cycle: int
    direction: int
    rows: np.ndarray
    complete: bool = True

    @property
    def turning_row(self):
        """The leg's last row: the turning point it ends on."""
        return int(self.rows[-1])

    @property
    def own_rows(self):
        """The leg's own rows, without the prepended starting state."""
        return self.rows[1:]


def cluster_densities(values, tolerance):
    """Group values whose ln differ by at most ``tolerance``; each group sorted."""
    groups = []
    for value in sorted(values):
        if groups and abs(np.log(value / groups[-1][-1])) <= tolerance:
            groups[-1].append(value)
        else:
            groups.append([value])
    return groups
