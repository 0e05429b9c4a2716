"""The one reader of a run directory: protocol, status, rows and frames.

Every part that reads a run directory goes through this module (the results, a fork,
the sweep summary and ``openmm-rings status``), so that a run is read the same way
everywhere: *as of its last checkpoint*. Rows and frames written after the checkpoint
(by a run that is still going, or was killed) are left out, as a resume would cut
them, so a running, stopped or finished run reads consistently. ``status.json`` and
``protocol.yaml`` are parsed here and nowhere else; ``trajectory.nc`` is read through
:mod:`openmm_rings.io.trajectory_reader`.
"""

import json
from functools import cached_property
from pathlib import Path

import numpy as np
import yaml

from openmm_rings.io.checkpoint import load_checkpoint
from openmm_rings.io.lock import is_locked
from openmm_rings.io.observables import read_observables
from openmm_rings.io.trajectory_reader import read_frame_index, read_frames

from .layout import (
    CHECKPOINT_FILE,
    FORK_FILE,
    OBSERVABLES_FILE,
    PROTOCOL_FILE,
    STATUS_FILE,
    TOPOLOGY_FILE,
    TRAJECTORY_FILE,
)


def read_status(directory):
    """The contents of ``status.json`` (dict); empty when the file is missing."""
    path = Path(directory) / STATUS_FILE
    return json.loads(path.read_text()) if path.is_file() else {}


def read_protocol(directory):
    """The resolved protocol of ``protocol.yaml`` (dict); empty when missing."""
    path = Path(directory) / PROTOCOL_FILE
    return yaml.safe_load(path.read_text()) if path.is_file() else {}


def read_fork_origin(directory):
    """``forked_from.json`` of a forked run (source, step, ...), else None."""
    path = Path(directory) / FORK_FILE
    return json.loads(path.read_text()) if path.is_file() else None


def is_done(directory):
    """Whether ``status.json`` says the run has finished."""
    return read_status(directory).get("status") == "done"


def run_status(directory):
    """The state of a run directory.

    Returns
    -------
    str
        ``done``; ``failed`` (stopped by an error or a signal; resumable); ``running``
        (a process holds the directory's lock); ``forked`` (written by a fork and not
        run past its fork step: a sweep runs it in turn, ``--resume`` alone);
        ``stopped`` (``status.json`` says running but no process holds the lock:
        killed, resumable); ``pending`` (nothing started).
    """
    locked = is_locked(directory)
    if not (Path(directory) / STATUS_FILE).exists():
        return "running" if locked else "pending"
    status = read_status(directory)
    if status["status"] != "running" or locked:
        return status["status"]
    origin = read_fork_origin(directory)
    return "forked" if origin is not None and status.get("steps") == origin["step"] else "stopped"


class RunRecord:
    """The files of one run directory, read lazily and as of the last checkpoint.

    Parameters
    ----------
    path : str or Path
        The run directory; every file in it is optional (a property of a missing file
        is empty, see each one).
    """

    def __init__(self, path):
        self.path = Path(path)

    @cached_property
    def protocol(self):
        """The resolved protocol (dict); empty when ``protocol.yaml`` is missing."""
        return read_protocol(self.path)

    @cached_property
    def status(self):
        """The contents of ``status.json`` (dict); empty when missing."""
        return read_status(self.path)

    @property
    def state(self):
        """:func:`run_status` of the directory (it asks the lock each time)."""
        return run_status(self.path)

    @cached_property
    def checkpoint_record(self):
        """(arrays, metadata) of ``checkpoint.npz``, or (None, {}) without one."""
        path = self.path / CHECKPOINT_FILE
        return load_checkpoint(path) if path.is_file() else (None, {})

    @property
    def checkpoint(self):
        """The arrays of ``checkpoint.npz`` (positions, ring_sizes, ring_K), or None."""
        return self.checkpoint_record[0]

    @property
    def counted(self):
        """``rows`` and ``frames`` the checkpoint counts (empty without a checkpoint)."""
        meta = self.checkpoint_record[1]
        return {key: meta[key] for key in ("rows", "frames") if key in meta}

    @property
    def has_observables(self):
        """Whether ``observables.csv`` exists."""
        return (self.path / OBSERVABLES_FILE).is_file()

    @cached_property
    def observables(self):
        """Columns of ``observables.csv``: dict of (n_rows,) arrays, ``step`` order.

        Only the rows the checkpoint counts (all rows without a checkpoint).
        """
        return read_observables(self.path / OBSERVABLES_FILE, self.counted.get("rows"))

    @property
    def has_trajectory(self):
        """Whether ``trajectory.nc`` exists."""
        return (self.path / TRAJECTORY_FILE).is_file()

    @cached_property
    def frame_index(self):
        """``(steps, box_length, precise)`` of the counted frames
        (:func:`~openmm_rings.io.trajectory_reader.read_frame_index`); empty arrays and
        False without a trajectory."""
        if not self.has_trajectory:
            return np.zeros(0, dtype=np.int64), np.zeros(0), False
        return read_frame_index(self.path / TRAJECTORY_FILE, slice(self.counted.get("frames")))

    def read_frames(self, frames=None):
        """:func:`~openmm_rings.io.trajectory_reader.read_frames` of counted frames.

        Parameters
        ----------
        frames : slice, optional
            Which of the counted frames (all by default).
        """
        frames = frames if frames is not None else slice(None)
        n = self.counted.get("frames")
        if n is not None:
            chosen = range(n)[frames]
            frames = slice(chosen.start, chosen.stop)
        return read_frames(self.path / TRAJECTORY_FILE, frames)

    @cached_property
    def ring_sizes(self):
        """(n_rings,) monomers per ring, from the checkpoint, else from the topology.

        Raises
        ------
        FileNotFoundError
            When the directory holds neither file.
        """
        if self.checkpoint is not None:
            return np.asarray(self.checkpoint["ring_sizes"], dtype=np.int64)
        psf = self.path / TOPOLOGY_FILE
        if not psf.is_file():
            raise FileNotFoundError(f"{self.path} holds neither {CHECKPOINT_FILE} nor {psf.name}")
        from openmm_rings.io.psf import load_topology

        residues = load_topology(psf).residues
        return np.array([residue.n_atoms for residue in residues], dtype=np.int64)
