"""The trajectory file ``trajectory.nc``: frames in AMBER NetCDF conventions.

The file follows https://ambermd.org/netcdf/nctraj.xhtml (version 1.0) in the
64-bit-offset NetCDF 3 format that mdtraj (tested here), VMD, MDAnalysis and cpptraj
read. Units are converted only here, at the boundary: reduced length sigma maps to
1 nm (as in :mod:`openmm_rings.system`), so ``coordinates`` and ``cell_lengths``
hold 10 x the reduced values in angstrom, and ``mdtraj.load("trajectory.nc",
top="topology.psf")`` gives ``xyz`` (nm) and ``unitcell_lengths`` equal to the
reduced positions and to (L, L, Lz), with Lz the OpenMM box height.

Variables per frame:

- ``time`` (float32, ``units = "picosecond"`` as the conventions require): the
  quasistatic step number (exact up to 2^24), since athermal steps have no time;
- ``coordinates`` (float32, angstrom): positions wrapped into [0, L) in x and y;
  float32 keeps about 7 digits, enough to view and analyse, not to restart (use
  :mod:`openmm_rings.io.checkpoint`);
- ``cell_lengths`` (float64, angstrom) = 10 (L, L, Lz); ``cell_angles`` (float64,
  degree) = 90;
- ``box_length`` (float64, reduced): L exactly;
- optionally ``positions`` (float64, reduced, x and y wrapped): the exact
  minimized coordinates, for analyses that re-evaluate forces (monomer stress),
  where float32 rounding of stiff bonds would dominate;
- the caller's extra scalars (by default ``density``, ``step``, ``cycle``,
  ``pressure``): float64, reduced units, except the counters in
  :data:`INTEGER_VARIABLES`, int32.

A NetCDF record dimension cannot shrink: :meth:`TrajectoryWriter.resume` cuts a file
back to the frames a checkpoint counted by rewriting them into a temporary file and
renaming it over the original (:func:`openmm_rings.io.atomic.replacing`).
"""

from importlib import metadata
from pathlib import Path

import netCDF4
import numpy as np

from openmm_rings.geometry import wrap
from openmm_rings.io.atomic import fsync_path, replacing
from openmm_rings.io.frames import checked_frame
from openmm_rings.system import BOX_HEIGHT

FORMAT = "NETCDF3_64BIT_OFFSET"
ANGSTROM_PER_REDUCED_LENGTH = 10.0
"""Reduced length sigma -> 1 nm = 10 angstrom."""

PROGRAM = "openmm-rings"
DEFAULT_EXTRA = ("density", "step", "cycle", "pressure")
INTEGER_VARIABLES = frozenset({"step", "cycle"})
"""Extra variables written as int32; every other extra variable is float64."""

BOX_LENGTH = "box_length"
BOX_HEIGHT_ATTRIBUTE = "box_height"
"""Global attribute holding Lz (reduced), so that a resumed writer continues with it."""

PRECISE = "positions"
"""Optional float64 copy of the coordinates in reduced units."""

_FIXED_VARIABLES = frozenset(
    {
        PRECISE,
        "time",
        "coordinates",
        "cell_lengths",
        "cell_angles",
        "spatial",
        "cell_spatial",
        "cell_angular",
        BOX_LENGTH,
    }
)
_COPY_CHUNK_BYTES = 1 << 26


class TrajectoryWriter:
    """Writes frames of a protocol to an AMBER NetCDF trajectory.

    Parameters
    ----------
    path : path-like
        The new file (conventionally ``trajectory.nc``).
    n_atoms : int
        Monomers per frame N.
    extra : sequence of str
        Names of the per-frame scalars every :meth:`write` must pass (besides
        ``box_length``, always stored). Names in :data:`INTEGER_VARIABLES` are int32,
        the others float64.
    box_height : float
        Lz written into ``cell_lengths`` (reduced; the OpenMM box height).
    title : str
        Global ``title`` attribute.
    application : str
        Global ``application`` attribute.
    overwrite : bool
        Replace an existing file instead of raising :class:`FileExistsError`.
    precise : bool
        Also store float64 coordinates in reduced units (variable ``positions``).

    Attributes
    ----------
    path : pathlib.Path
    n_atoms : int
    extra : tuple of str
    box_height : float
    precise : bool

    Notes
    -----
    Call :meth:`sync` before recording :attr:`n_frames` in a checkpoint, so that the
    file on disk holds at least the frames the checkpoint counts.
    """

    def __init__(
        self,
        path,
        n_atoms,
        extra=DEFAULT_EXTRA,
        box_height=BOX_HEIGHT,
        title="",
        application="athermal quasistatic compression",
        overwrite=False,
        precise=False,
    ):
        path = Path(path)
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
        extra = tuple(extra)
        _check_extra(extra)
        if int(n_atoms) < 1:
            raise ValueError(f"n_atoms must be >= 1, got {n_atoms}")
        if not float(box_height) > 0:
            raise ValueError(f"box_height must be > 0, got {box_height}")
        dataset = netCDF4.Dataset(path, "w", format=FORMAT)
        _define(dataset, int(n_atoms), extra, float(box_height), title, application, precise)
        self._attach(path, dataset)

    @classmethod
    def resume(cls, path, n_frames):
        """Reopen a trajectory for appending, cut back to its first ``n_frames`` frames.

        Parameters
        ----------
        path : path-like
            A trajectory written by this class.
        n_frames : int
            Frames to keep (the count recorded with the checkpoint being resumed).

        Returns
        -------
        TrajectoryWriter
            Appending after frame ``n_frames - 1``, with the file's atoms, extra
            variables and box height.

        Raises
        ------
        ValueError
            If the file is not an openmm-rings trajectory or holds fewer than
            ``n_frames`` frames.
        """
        path = Path(path)
        truncate_frames(path, n_frames)
        writer = cls.__new__(cls)
        writer._attach(path, netCDF4.Dataset(path, "a"))
        return writer

    def _attach(self, path, dataset):
        dataset.set_fill_off()
        dataset.set_auto_mask(False)
        self.path = path
        self._dataset = dataset
        self.n_atoms = dataset.dimensions["atom"].size
        self.extra = _extra_names(dataset)
        self.box_height = float(dataset.getncattr(BOX_HEIGHT_ATTRIBUTE))
        self.precise = PRECISE in dataset.variables

    @property
    def n_frames(self):
        """Frames in the file."""
        return self._dataset.dimensions["frame"].size

    def write(self, positions, box_length, time, **scalars):
        """Append one frame.

        Parameters
        ----------
        positions : ndarray, shape (N, 3)
            Monomer positions (reduced units, any periodic image); x and y are
            wrapped into [0, L) before writing.
        box_length : float
            Box side L (reduced units).
        time : float
            Value of the ``time`` variable: the quasistatic step number.
        **scalars
            Exactly the names in :attr:`extra`, one scalar each.

        Raises
        ------
        ValueError
            On a wrong shape, non-finite positions, L <= 0, missing or unexpected
            scalars (all are named), or a non-integral value for an int32 variable.
        """
        positions, box_length = checked_frame(positions, box_length, self.n_atoms)
        missing = [name for name in self.extra if name not in scalars]
        unexpected = [name for name in scalars if name not in self.extra]
        if missing or unexpected:
            raise ValueError(
                f"trajectory frame: missing scalars {missing}, unexpected {unexpected}"
            )
        variables = self._dataset.variables
        values = {name: _scalar(name, scalars[name], variables[name].dtype) for name in self.extra}
        wrapped = positions.copy()
        wrapped[:, :2] = wrap(positions[:, :2], box_length)
        cell = np.array([box_length, box_length, self.box_height])

        frame = self.n_frames
        variables["coordinates"][frame] = (ANGSTROM_PER_REDUCED_LENGTH * wrapped).astype(np.float32)
        if self.precise:
            variables[PRECISE][frame] = wrapped
        variables["cell_lengths"][frame] = ANGSTROM_PER_REDUCED_LENGTH * cell
        variables["cell_angles"][frame] = np.full(3, 90.0)
        variables["time"][frame] = time
        variables[BOX_LENGTH][frame] = box_length
        for name, value in values.items():
            variables[name][frame] = value

    def sync(self):
        """Write buffered frames and the frame count to the file, and fsync it."""
        self._dataset.sync()
        fsync_path(self.path)

    def close(self):
        """Close the file (idempotent)."""
        if self._dataset.isopen():
            self._dataset.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()


def truncate_frames(path, n_frames):
    """Cut a trajectory back to its first ``n_frames`` frames, atomically.

    The first ``n_frames`` frames, the attributes and the fixed variables are copied
    to a temporary file in the same directory, which then replaces ``path``. Nothing
    is rewritten if the file holds exactly ``n_frames`` frames.

    Parameters
    ----------
    path : path-like
    n_frames : int

    Raises
    ------
    ValueError
        If the file is not an openmm-rings trajectory or holds fewer than
        ``n_frames`` frames.
    """
    with netCDF4.Dataset(path) as source:
        _check_ours(path, source)
        available = source.dimensions["frame"].size
    if not 0 <= n_frames <= available:
        raise ValueError(
            f"{path} holds {available} frames; cannot resume at frame count {n_frames}"
        )
    if n_frames == available:
        return
    with (
        replacing(path) as temporary,
        netCDF4.Dataset(path) as source,
        netCDF4.Dataset(temporary, "w", format=FORMAT) as target,
    ):
        _copy_frames(source, target, n_frames)


def _define(dataset, n_atoms, extra, box_height, title, application, precise):
    """Attributes, dimensions and variables of a new file (AMBER order)."""
    dataset.setncatts(
        {
            "Conventions": "AMBER",
            "ConventionVersion": "1.0",
            "program": PROGRAM,
            "programVersion": _program_version(),
            "application": application,
            "title": title,
            BOX_HEIGHT_ATTRIBUTE: box_height,
        }
    )
    dataset.createDimension("frame", None)
    dataset.createDimension("spatial", 3)
    dataset.createDimension("atom", n_atoms)
    dataset.createDimension("cell_spatial", 3)
    dataset.createDimension("cell_angular", 3)
    dataset.createDimension("label", 5)
    for name, letters in (("spatial", "xyz"), ("cell_spatial", "abc")):
        dataset.createVariable(name, "S1", (name,))[:] = np.array(list(letters), dtype="S1")
    angular = dataset.createVariable("cell_angular", "S1", ("cell_angular", "label"))
    angular[:] = netCDF4.stringtochar(np.array(["alpha", "beta ", "gamma"], dtype="S5"))
    per_frame = [
        ("time", "f4", ("frame",), "picosecond"),
        ("coordinates", "f4", ("frame", "atom", "spatial"), "angstrom"),
        ("cell_lengths", "f8", ("frame", "cell_spatial"), "angstrom"),
        ("cell_angles", "f8", ("frame", "cell_angular"), "degree"),
        (BOX_LENGTH, "f8", ("frame",), "reduced"),
    ]
    if precise:
        per_frame.append((PRECISE, "f8", ("frame", "atom", "spatial"), "reduced"))
    per_frame += [
        (name, "i4" if name in INTEGER_VARIABLES else "f8", ("frame",), None) for name in extra
    ]
    for name, dtype, dimensions, units in per_frame:
        variable = dataset.createVariable(name, dtype, dimensions)
        if units is not None:
            variable.units = units


def _copy_frames(source, target, n_frames):
    """Copy attributes, dimensions, variables and the first ``n_frames`` records."""
    for dataset in (source, target):
        dataset.set_auto_maskandscale(False)
        dataset.set_auto_chartostring(False)
    target.set_fill_off()
    target.setncatts({name: source.getncattr(name) for name in source.ncattrs()})
    for name, dimension in source.dimensions.items():
        target.createDimension(name, None if dimension.isunlimited() else dimension.size)
    for name, variable in source.variables.items():
        copy = target.createVariable(name, variable.dtype, variable.dimensions)
        copy.setncatts({key: variable.getncattr(key) for key in variable.ncattrs()})
        if "frame" not in variable.dimensions:
            copy[:] = variable[:]
    record_bytes = sum(
        variable.dtype.itemsize * int(np.prod(variable.shape[1:]))
        for variable in source.variables.values()
        if "frame" in variable.dimensions
    )
    step = max(1, _COPY_CHUNK_BYTES // max(record_bytes, 1))
    for start in range(0, n_frames, step):
        stop = min(start + step, n_frames)
        for name, variable in source.variables.items():
            if "frame" in variable.dimensions:
                target.variables[name][start:stop] = variable[start:stop]


def _check_ours(path, dataset):
    if dataset.data_model != FORMAT or getattr(dataset, "program", None) != PROGRAM:
        raise ValueError(
            f"{path} is not an openmm-rings trajectory ({dataset.data_model}, "
            f"program {getattr(dataset, 'program', None)!r})"
        )


def _check_extra(extra):
    reserved = sorted(set(extra) & _FIXED_VARIABLES)
    duplicates = sorted({name for name in extra if extra.count(name) > 1})
    if reserved or duplicates or not all(isinstance(name, str) and name for name in extra):
        raise ValueError(
            f"extra variable names must be unique non-empty strings other than the AMBER "
            f"variables and {BOX_LENGTH!r}; reserved {reserved}, duplicated {duplicates}"
        )


def _extra_names(dataset):
    return tuple(
        name
        for name, variable in dataset.variables.items()
        if variable.dimensions == ("frame",) and name not in _FIXED_VARIABLES
    )


def _scalar(name, value, dtype):
    array = np.asarray(value)
    if array.shape != ():
        raise ValueError(f"trajectory scalar {name!r} must be a scalar, got shape {array.shape}")
    converted = array.astype(dtype)
    if np.issubdtype(dtype, np.integer) and converted != array:
        raise ValueError(f"trajectory scalar {name!r} = {value!r} is not representable as {dtype}")
    return converted


def _program_version():
    try:
        return metadata.version(PROGRAM)
    except metadata.PackageNotFoundError:
        return "unknown"
