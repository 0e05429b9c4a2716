"""Atomic replacement of a file: write next to it, make it durable, rename it over.

A reader sees either the old file or the complete new one, never a mixture, even if
the writer is killed at any instant: the new content goes to a hidden temporary file
in the same directory (so the rename stays on one filesystem), which is flushed to
disk (``fsync``) and then moved onto the target with :func:`os.replace`; finally the
directory itself is fsynced so that the rename survives a power loss. The idea is
that of OpenMM's ``openmm/app/internal/safesave.py``. POSIX semantics are assumed
(fsync of a directory is a no-op where the platform does not support it).
"""

import contextlib
import csv
import io
import os
import secrets
from pathlib import Path

TEMPORARY_SUFFIX = ".tmp"
"""Suffix of the hidden temporary files (``.<name>.<random hex>.tmp``)."""


def fsync_path(path):
    """Flush a file's data to disk (``fsync`` of a fresh descriptor; POSIX).

    Parameters
    ----------
    path : path-like
    """
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def fsync_directory(path):
    """Make renames and creations in a directory durable (no-op where unsupported).

    Parameters
    ----------
    path : path-like
        The directory.
    """
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextlib.contextmanager
def replacing(path):
    """A temporary path whose content atomically replaces ``path`` on success.

    The temporary file is created empty (permissions from the umask) next to
    ``path``. If the body raises, the temporary file is removed and ``path`` is left
    as it was; otherwise the temporary file is fsynced and renamed onto ``path``.

    Parameters
    ----------
    path : path-like
        The file to create or replace.

    Yields
    ------
    pathlib.Path
        Where to write the new content (by path; the file exists and is empty).
    """
    path = Path(path)
    temporary = path.with_name(f".{path.name}.{secrets.token_hex(6)}{TEMPORARY_SUFFIX}")
    os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    try:
        yield temporary
        fsync_path(temporary)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    fsync_directory(path.parent)


def atomic_write_text(path, text, encoding="utf-8"):
    """Write a text file atomically (the resolved protocol, a manifest).

    Parameters
    ----------
    path : path-like
        The file to create or replace.
    text : str
        Its complete new content.
    encoding : str
        Text encoding.
    """
    with replacing(path) as temporary, open(temporary, "w", encoding=encoding) as handle:
        handle.write(text)


def atomic_write_csv(path, rows, fieldnames=None, restval=""):
    """Write rows (dicts) to a CSV file atomically, a header row first (csv's default
    dialect: the tables of the report scripts).

    Parameters
    ----------
    path : path-like
        The file to create or replace.
    rows : list of dict
        One dict per row.
    fieldnames : list of str, optional
        The columns, in order; the first row's keys by default.
    restval : str
        Written for a column that a row lacks.

    Raises
    ------
    ValueError
        If there are neither rows nor ``fieldnames`` (no header to write).
    """
    if fieldnames is None:
        if not rows:
            raise ValueError(f"{path}: no rows and no fieldnames: nothing to write")
        fieldnames = list(rows[0])
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fieldnames, restval=restval)
    writer.writeheader()
    writer.writerows(rows)
    with replacing(path) as temporary, open(temporary, "w", newline="",
                                             encoding="utf-8") as handle:
        handle.write(buffer.getvalue())
