"""The run directory's lock: one process at a time writes a run.

``fcntl.flock`` on ``DIR/.lock`` (:data:`~openmm_rings.io.layout.LOCK_FILE`). The lock
is released when the holder exits, however it exits (``kill -9`` included), so a stale
lock file never blocks a resume. It is advisory and local to one machine's kernel, and
on network file systems only as good as their ``flock`` support (NFSv4 and Lustre with
``flock`` mounts honour it).
"""

import fcntl
from contextlib import contextmanager
from pathlib import Path

from openmm_rings.io.layout import LOCK_FILE


class RunLocked(RuntimeError):
    """Another process holds the run directory's lock."""


@contextmanager
def run_lock(directory, wait=True):
    """Hold the lock of a run directory (created if missing) for a ``with`` block.

    Parameters
    ----------
    directory : path-like
    wait : bool
        Block until the lock is free; with False raise :class:`RunLocked` at once.

    Raises
    ------
    RunLocked
        ``wait=False`` and another process (or another open of the file in this
        process) holds the lock.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / LOCK_FILE, "w") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            raise RunLocked(f"{directory} is being written by another process") from None
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def is_locked(directory):
    """Whether a process holds the lock of ``directory`` now (False without a lock file)."""
    path = Path(directory) / LOCK_FILE
    if not path.exists():
        return False
    with open(path) as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(handle, fcntl.LOCK_UN)
    return False
