"""Files of a run directory: trajectory, topology, observables table, checkpoints.

- ``trajectory.nc``: :class:`TrajectoryWriter`, :func:`read_frames` (AMBER NetCDF);
- ``topology.psf``: :func:`write_topology`, :func:`load_topology` (PSF EXT, mdtraj);
- ``observables.csv``: :class:`ObservablesWriter`, :func:`read_observables`;
- ``checkpoint.npz``: :func:`save_checkpoint`, :func:`load_checkpoint` (float64,
  atomic); :func:`atomic_write_text` for the resolved protocol.

:mod:`.layout` names the files.

Every writer that a resumed run reopens can be cut back to what a checkpoint counted:
:meth:`TrajectoryWriter.resume` and :meth:`ObservablesWriter.resume`.
"""

from openmm_rings.io.atomic import atomic_write_text
from openmm_rings.io.checkpoint import load_checkpoint, save_checkpoint
from openmm_rings.io.observables import ObservablesWriter, read_observables
from openmm_rings.io.topology import load_topology, ring_bonds, write_topology
from openmm_rings.io.trajectory import TrajectoryWriter, read_frames, truncate_frames

__all__ = [
    "ObservablesWriter",
    "TrajectoryWriter",
    "atomic_write_text",
    "load_checkpoint",
    "load_topology",
    "read_frames",
    "read_observables",
    "ring_bonds",
    "save_checkpoint",
    "truncate_frames",
    "write_topology",
]
