"""The viewer trajectory ``trajectory.gsd``: frames with bonds, in reduced units.

``trajectory.nc`` follows the AMBER conventions, so viewers that read it show every
length in angstrom (10 x reduced) and, without the PSF, no bonds. This file is the
same frames in the GSD format of HOOMD-blue (https://gsd.readthedocs.io, schema
``hoomd``), which OVITO reads with its bonds and without unit conversion: lengths are
reduced (sigma = 1).

Per file (frame 0, the default for every later frame):

- ``particles/types``: one type per ring, ``R0``, ``R1``, ...; ``particles/typeid``:
  the ring of each monomer, so a viewer colours rings apart;
- ``particles/diameter`` = 1 (sigma), so a viewer draws monomers at their WCA size;
- ``bonds/types`` = ``["fene"]``, ``bonds/group``: every ring bond (k, next of k);
- ``configuration/dimensions`` = 2.

Per frame:

- ``configuration/box`` = (L, L, 0, 0, 0, 0), ``configuration/step`` = the
  quasistatic step;
- ``particles/position`` (float32, as the schema fixes): x and y wrapped into
  [-L/2, L/2), the box centred on the origin as HOOMD and OVITO expect, i.e. the
  NetCDF positions (wrapped into [0, L)) shifted by -L/2; z = 0;
- ``log/openmm_rings/<name>`` for the caller's scalars (density, step, cycle,
  pressure) and ``log/openmm_rings/box_length`` (float64, exact L).

GSD files are append-only: :meth:`GsdWriter.resume` cuts one back to the frames a
checkpoint counted by copying them into a temporary file and renaming it over the
original (:func:`openmm_rings.io.atomic.replacing`), as the NetCDF writer does.
"""

from pathlib import Path

import gsd.hoomd
import numpy as np

from openmm_rings.geometry import wrap
from openmm_rings.io.atomic import fsync_path, replacing
from openmm_rings.io.frames import checked_frame
from openmm_rings.io.psf import ring_bonds

LOG_PREFIX = "openmm_rings/"
"""Prefix of the per-frame scalars in the ``log`` section."""

BOND_TYPE = "fene"


class GsdWriter:
    """Writes frames of a protocol to a GSD (HOOMD schema) trajectory.

    Parameters
    ----------
    path : path-like
        The new file (conventionally ``trajectory.gsd``); an existing one raises
        :class:`FileExistsError`.
    ring_sizes : array-like of int, shape (n_rings,)
        Monomers per ring, in monomer order (rings of consecutive monomers).

    Attributes
    ----------
    path : pathlib.Path
    n_atoms : int
    """

    def __init__(self, path, ring_sizes):
        path = Path(path)
        if path.exists():
            raise FileExistsError(f"{path} exists")
        sizes = np.asarray(ring_sizes, dtype=np.int64)
        if sizes.ndim != 1 or len(sizes) == 0 or np.any(sizes < 3):
            raise ValueError("ring_sizes must be a non-empty sequence of ints >= 3")
        self._sizes = sizes
        self._attach(path, gsd.hoomd.open(path, "x"), int(sizes.sum()))

    @classmethod
    def resume(cls, path, n_frames, ring_sizes):
        """Reopen a GSD trajectory for appending, cut back to its first ``n_frames``.

        Parameters
        ----------
        path : path-like
        n_frames : int
            Frames to keep (the count recorded with the checkpoint being resumed).
        ring_sizes : array-like of int, shape (n_rings,)

        Raises
        ------
        ValueError
            If the file holds fewer than ``n_frames`` frames or other atoms.
        """
        path = Path(path)
        truncate_gsd_frames(path, n_frames)
        writer = cls.__new__(cls)
        writer._sizes = np.asarray(ring_sizes, dtype=np.int64)
        trajectory = gsd.hoomd.open(path, "a")
        n_atoms = int(writer._sizes.sum())
        if len(trajectory) and trajectory[0].particles.N != n_atoms:
            trajectory.close()
            raise ValueError(f"{path} holds frames of another system (not {n_atoms} atoms)")
        writer._attach(path, trajectory, n_atoms)
        return writer

    def _attach(self, path, trajectory, n_atoms):
        self.path = path
        self._trajectory = trajectory
        self.n_atoms = n_atoms
        self._n_frames = len(trajectory)
        self._open = True

    @property
    def n_frames(self):
        """Frames written (on disk after :meth:`sync`)."""
        return self._n_frames

    def write(self, positions, box_length, time, **scalars):
        """Append one frame.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            Monomer positions (reduced units, any periodic image); x and y are wrapped
            into [-L/2, L/2), z is written as 0.
        box_length : float
            Box side L (reduced units).
        time : int
            The quasistatic step (``configuration/step``).
        **scalars
            Per-frame scalars, stored as ``log/openmm_rings/<name>``.
        """
        positions, box_length = checked_frame(positions, box_length, self.n_atoms)
        frame = gsd.hoomd.Frame()
        frame.configuration.step = int(time)
        frame.configuration.dimensions = 2
        frame.configuration.box = [box_length, box_length, 0.0, 0.0, 0.0, 0.0]
        centred = np.zeros((self.n_atoms, 3), dtype=np.float32)
        centred[:, :2] = wrap(positions[:, :2], box_length) - 0.5 * box_length
        frame.particles.N = self.n_atoms
        frame.particles.position = centred
        frame.particles.types = [f"R{k}" for k in range(len(self._sizes))]
        frame.particles.typeid = np.repeat(np.arange(len(self._sizes)), self._sizes).astype(
            np.uint32
        )
        frame.particles.diameter = np.ones(self.n_atoms, dtype=np.float32)
        bonds = ring_bonds(self._sizes)
        frame.bonds.N = len(bonds)
        frame.bonds.types = [BOND_TYPE]
        frame.bonds.typeid = np.zeros(len(bonds), dtype=np.uint32)
        frame.bonds.group = bonds.astype(np.uint32)
        frame.log = {f"{LOG_PREFIX}box_length": np.array([box_length], dtype=np.float64)}
        for name, value in scalars.items():
            frame.log[f"{LOG_PREFIX}{name}"] = np.array([value], dtype=np.float64)
        self._trajectory.append(frame)
        self._n_frames += 1

    def sync(self):
        """Write buffered frames to the file, and fsync it."""
        self._trajectory.flush()
        fsync_path(self.path)

    def close(self):
        """Close the file (idempotent)."""
        if self._open:
            self._trajectory.close()
            self._open = False

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()


def truncate_gsd_frames(path, n_frames):
    """Cut a GSD trajectory back to its first ``n_frames`` frames, atomically.

    Nothing is rewritten if the file holds exactly ``n_frames`` frames.

    Raises
    ------
    ValueError
        If the file holds fewer than ``n_frames`` frames.
    """
    with gsd.hoomd.open(path, "r") as source:
        available = len(source)
        if not 0 <= n_frames <= available:
            raise ValueError(
                f"{path} holds {available} frames; cannot resume at frame count {n_frames}"
            )
        if n_frames == available:
            return
        with replacing(path) as temporary:
            Path(temporary).unlink()  # gsd creates the file itself
            with gsd.hoomd.open(temporary, "x") as target:
                for k in range(n_frames):
                    target.append(source[k])


def read_gsd_frames(path):
    """Positions, box lengths and steps of a GSD trajectory (reduced units).

    Returns
    -------
    dict
        ``positions`` (n_frames, N, 3) float32 as stored (centred box),
        ``timestep`` (n_frames,) int64 (``configuration/step``), and each
        ``log/openmm_rings/<name>`` scalar as ``<name>`` (n_frames,) float64.
    """
    with gsd.hoomd.open(path, "r") as trajectory:
        frames = list(trajectory)
    out = {
        "positions": np.array([f.particles.position for f in frames]),
        "timestep": np.array([f.configuration.step for f in frames], dtype=np.int64),
    }
    names = [k for k in (frames[0].log if frames else {}) if k.startswith(LOG_PREFIX)]
    for key in names:
        out[key[len(LOG_PREFIX):]] = np.array([float(f.log[key][0]) for f in frames])
    return out
