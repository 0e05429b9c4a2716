"""The per-step observables table ``observables.csv``.

Plain CSV: one header line with the column names, then one row per quasistatic step,
ASCII, ``\\n`` line ends, no quoting (names and values never contain commas). Floats
are written with :func:`repr`, the shortest text that parses back to the same double,
so every value round-trips bit for bit (``nan`` and ``inf`` included); integers as
decimal integers; booleans as ``True``/``False``. The table is only ever appended to,
so after a crash (even ``kill -9`` in the middle of a line) :meth:`ObservablesWriter.resume`
restores it to exactly the rows a checkpoint counted.
"""

import numbers
import os
from pathlib import Path

import numpy as np

_CHUNK = 1 << 20
_BOOLEANS = {"True": True, "False": False}
_FORBIDDEN_IN_NAMES = ",\"' "


class ObservablesWriter:
    """Append-only writer of the observables table.

    Parameters
    ----------
    path : path-like
        The table; created with its header line.
    columns : sequence of str
        Column names, in order (non-empty, unique, without commas, quotes or
        whitespace).
    overwrite : bool
        Replace an existing file instead of raising :class:`FileExistsError`.

    Attributes
    ----------
    path : pathlib.Path
    columns : tuple of str
    n_rows : int
        Rows written so far (not counting the header).
    """

    def __init__(self, path, columns, overwrite=False):
        self.path = Path(path)
        self.columns = _check_columns(columns)
        self._handle = open(self.path, "wb" if overwrite else "xb")
        self._handle.write(_header(self.columns))
        self.n_rows = 0

    @classmethod
    def resume(cls, path, columns, n_rows):
        """Reopen a table for appending, cut back to its header and first ``n_rows`` rows.

        Complete lines are counted; whatever follows the ``n_rows``-th row (later rows,
        a half-written last line) is truncated away.

        Parameters
        ----------
        path : path-like
            An existing table.
        columns : sequence of str
            The columns it must have, in order.
        n_rows : int
            Rows to keep (the count recorded with the checkpoint being resumed).

        Returns
        -------
        ObservablesWriter

        Raises
        ------
        ValueError
            If the header differs from ``columns`` or the file holds fewer than
            ``n_rows`` complete rows.
        """
        path = Path(path)
        columns = _check_columns(columns)
        if n_rows < 0:
            raise ValueError(f"n_rows must be >= 0, got {n_rows}")
        header = _header(columns)
        with open(path, "rb") as handle:
            found = handle.readline()
            if found != header:
                raise ValueError(
                    f"{path}: header {found.decode(errors='replace').strip()!r} does not match "
                    f"the columns {','.join(columns)!r}"
                )
            end = _offset_after_lines(handle, n_rows)
        if end is None:
            raise ValueError(f"{path}: fewer than {n_rows} complete rows; cannot resume")
        writer = cls.__new__(cls)
        writer.path = path
        writer.columns = columns
        writer._handle = open(path, "r+b")
        writer._handle.truncate(end)
        writer._handle.seek(end)
        writer.n_rows = n_rows
        return writer

    def append(self, row):
        """Append one row and flush it to the operating system (no ``fsync``).

        Parameters
        ----------
        row : dict
            One value per column: bool, integer or real number (numpy scalars
            included).

        Raises
        ------
        ValueError
            If keys are missing or unexpected (all are named).
        TypeError
            If a value is not a bool or a number.
        """
        missing = [name for name in self.columns if name not in row]
        unexpected = [name for name in row if name not in self.columns]
        if missing or unexpected:
            raise ValueError(f"observables row: missing columns {missing}, unexpected {unexpected}")
        fields = [_format(name, row[name]) for name in self.columns]
        self._handle.write((",".join(fields) + "\n").encode("ascii"))
        self._handle.flush()  # readers (tail, a notebook) see each step; fsync waits
        self.n_rows += 1

    def flush_and_sync(self):
        """Flush to the operating system and to disk (``fsync``).

        Returns
        -------
        n_rows : int
            Rows in the file (not counting the header).
        offset : int
            Its size in bytes.
        """
        self._handle.flush()
        os.fsync(self._handle.fileno())
        return self.n_rows, self._handle.tell()

    def close(self):
        """Flush, sync and close the file (idempotent)."""
        if not self._handle.closed:
            self.flush_and_sync()
            self._handle.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()


def read_observables(path, n_rows=None):
    """Read an observables table, or its first ``n_rows`` rows.

    Each column's type is inferred from its text: ``True``/``False`` -> bool,
    decimal integers -> int64, anything else -> float64 (floats are always written
    with a decimal point or exponent, so a float column never reads as integers).

    Parameters
    ----------
    path : path-like
    n_rows : int, optional
        Read only the first rows, e.g. those a checkpoint counts (a run that is still
        going, or was killed, may have written rows past its last checkpoint). All rows
        by default.

    Returns
    -------
    dict of str to ndarray, shape (n_rows,)
        One array per column, in file order. A table without rows gives float64
        arrays of length 0. A half-written last line (no line end) is ignored.
    """
    with open(path, encoding="ascii", newline="\n") as handle:
        lines = handle.read().split("\n")
    columns = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:-1][:n_rows]]
    for number, fields in enumerate(rows, start=2):
        if len(fields) != len(columns):
            raise ValueError(f"{path}: line {number} has {len(fields)} fields, not {len(columns)}")
    if not rows:
        return {name: np.zeros(0) for name in columns}
    return {
        name: _parse_column(values)
        for name, values in zip(columns, zip(*rows, strict=True), strict=True)
    }


def _check_columns(columns):
    columns = tuple(columns)
    bad = [name for name in columns if not _is_plain_name(name)]
    if not columns or bad:
        raise ValueError(f"column names must be non-empty without commas, quotes or spaces: {bad}")
    duplicates = sorted({name for name in columns if columns.count(name) > 1})
    if duplicates:
        raise ValueError(f"duplicate column names: {duplicates}")
    return columns


def _is_plain_name(name):
    if not isinstance(name, str) or not name or not name.isascii() or not name.isprintable():
        return False
    return not any(character in name for character in _FORBIDDEN_IN_NAMES)


def _header(columns):
    return (",".join(columns) + "\n").encode("ascii")


def _format(name, value):
    if isinstance(value, bool | np.bool_):
        return str(bool(value))
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    raise TypeError(f"observables column {name!r}: expected a bool or a number, got {value!r}")


def _offset_after_lines(handle, n_lines):
    """Byte offset just after the next ``n_lines`` complete lines, or None if fewer."""
    offset = handle.tell()
    while n_lines > 0:
        chunk = handle.read(_CHUNK)
        if not chunk:
            return None
        count = chunk.count(b"\n")
        if count < n_lines:
            n_lines -= count
            offset += len(chunk)
            continue
        position = -1
        for _ in range(n_lines):
            position = chunk.index(b"\n", position + 1)
        return offset + position + 1
    return offset


def _parse_column(values):
    if all(value in _BOOLEANS for value in values):
        return np.array([_BOOLEANS[value] for value in values], dtype=bool)
    try:
        return np.array([int(value) for value in values], dtype=np.int64)
    except ValueError:
        return np.array([float(value) for value in values], dtype=np.float64)
