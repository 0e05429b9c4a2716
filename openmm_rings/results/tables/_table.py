"""What every table module returns, and how a table is written."""

import csv
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Table:
    """A computed table.

    Attributes
    ----------
    rows : list of dict
        One dict per table row, keyed by the module's ``COLUMNS``.
    notes : list of str
        What could not be computed and why.
    arrays : dict of str to ndarray, optional
        Samples written beside the CSV as ``.npz`` (the monomer stress), else None.
    """

    rows: list
    notes: list = field(default_factory=list)
    arrays: dict | None = None


def write_table(path, rows, columns):
    """Write rows (dicts) to a CSV file with the given columns, floats with ``repr``."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_text(row.get(name, "")) for name in columns])


def _text(value):
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, float | np.floating):
        return repr(float(value))
    return str(value)
