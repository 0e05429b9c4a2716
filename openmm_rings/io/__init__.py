"""Files of a run directory: trajectory, topology, observables table, checkpoints.

- ``trajectory.nc``: :class:`TrajectoryWriter`, :func:`read_frames` and
  :func:`read_frame_index` (AMBER NetCDF);
- ``trajectory.gsd``: :class:`GsdWriter`, :func:`read_gsd_frames` (GSD, bonds, reduced
  units, for OVITO); :class:`FrameWriters` feeds one frame to both trajectory files;
- ``topology.psf``: :func:`write_topology`, :func:`load_topology` (PSF EXT, mdtraj);
- ``observables.csv``: :class:`ObservablesWriter`, :func:`read_observables`;
- ``checkpoint.npz``: :func:`save_checkpoint`, :func:`load_checkpoint` (float64,
  atomic); :func:`atomic_write_text` for the resolved protocol, :func:`atomic_write_csv` for
  the report scripts' tables.

:mod:`.layout` names the files; :func:`run_lock` keeps a second process out of a run;
:mod:`.rundir` is the one reader of a whole run directory (protocol, status, rows and
frames as of the last checkpoint), which every other part goes through.

Every writer that a resumed run reopens can be cut back to what a checkpoint counted:
:meth:`TrajectoryWriter.resume`, :meth:`GsdWriter.resume` and :meth:`ObservablesWriter.resume`.
"""

from openmm_rings.io.atomic import atomic_write_csv, atomic_write_text
from openmm_rings.io.checkpoint import load_checkpoint, save_checkpoint
from openmm_rings.io.frames import FrameWriters
from openmm_rings.io.gsd import GsdWriter, read_gsd_frames
from openmm_rings.io.lock import RunLocked, is_locked, run_lock
from openmm_rings.io.observables import ObservablesWriter, read_observables
from openmm_rings.io.psf import load_topology, ring_bonds, write_topology
from openmm_rings.io.trajectory import TrajectoryWriter, truncate_frames
from openmm_rings.io.trajectory_reader import read_frame_index, read_frames

__all__ = [
    "FrameWriters",
    "GsdWriter",
    "ObservablesWriter",
    "RunLocked",
    "TrajectoryWriter",
    "atomic_write_csv",
    "atomic_write_text",
    "is_locked",
    "load_checkpoint",
    "load_topology",
    "read_frame_index",
    "read_frames",
    "read_gsd_frames",
    "read_observables",
    "ring_bonds",
    "run_lock",
    "save_checkpoint",
    "truncate_frames",
    "write_topology",
]
