"""Double-precision checkpoints of a protocol's state, written atomically.

A checkpoint is one ``.npz`` archive (a zip of uncompressed ``.npy`` arrays, as
:func:`numpy.savez` writes) holding the caller's arrays in their own dtype, bit for
bit (positions and box in float64, counters as integers), plus one entry
:data:`METADATA_KEY` holding a JSON string of the caller's metadata (cycle cursor,
step index, frame and row counts of the trajectory and observables table, ...). It
is written through :func:`openmm_rings.io.atomic.replacing`: an interrupted save
leaves the previous checkpoint in place.

What is portable: the file. ``.npy`` records dtype, byte order and shape, so a
checkpoint reads back bit-identically on another machine or operating system, with
:func:`numpy.load` alone and without pickle (object arrays are refused). What is
not: anything the caller does not store. A checkpoint holds no OpenMM ``Context``,
``System`` or platform state and no minimizer internals (FIRE velocities and
timestep, search directions): a resumed run rebuilds those, so it repeats an
uninterrupted run bit for bit only if each step depends on nothing but the stored
arrays, and only on the same platform and OpenMM version (forces, and so minima,
differ in their last bits between platforms). Metadata must be JSON-serialisable;
NaN and infinities are written as the ``NaN``/``Infinity`` extensions that Python's
:mod:`json` reads back but strict JSON parsers reject.
"""

import json
import zipfile

import numpy as np

from openmm_rings.io.atomic import replacing

METADATA_KEY = "__metadata__"
"""Name of the archive entry that holds the metadata JSON string."""


def save_checkpoint(path, arrays, metadata):
    """Write a checkpoint atomically.

    Parameters
    ----------
    path : path-like
        The checkpoint file (conventionally ``checkpoint.npz``); created or replaced.
    arrays : dict of str to array-like
        State arrays, stored in their own dtype and shape (pass positions as float64,
        shape (N, 3), reduced units).
    metadata : dict
        JSON-serialisable description of the state.

    Raises
    ------
    ValueError
        If a name is not a non-empty string or is :data:`METADATA_KEY`, or an array has
        object dtype.
    TypeError
        If ``metadata`` is not JSON-serialisable.
    """
    entries = {name: _check_array(name, value) for name, value in arrays.items()}
    entries[METADATA_KEY] = np.array(json.dumps(metadata))
    with replacing(path) as temporary, zipfile.ZipFile(temporary, "w") as archive:
        for name, array in entries.items():
            with archive.open(f"{name}.npy", "w", force_zip64=True) as member:
                np.lib.format.write_array(member, array, allow_pickle=False)


def load_checkpoint(path):
    """Read a checkpoint written by :func:`save_checkpoint`.

    Parameters
    ----------
    path : path-like

    Returns
    -------
    arrays : dict of str to ndarray
        The stored arrays, bit-identical to those saved.
    metadata : dict
        The stored metadata.
    """
    with np.load(path, allow_pickle=False) as archive:
        arrays = {name: archive[name] for name in archive.files}
    metadata = json.loads(str(arrays.pop(METADATA_KEY)))
    return arrays, metadata


def _check_array(name, value):
    if not isinstance(name, str) or not name or name == METADATA_KEY:
        raise ValueError(
            f"checkpoint array names must be non-empty strings other than {METADATA_KEY!r}, "
            f"got {name!r}"
        )
    array = np.asarray(value)
    if array.dtype.hasobject:
        raise ValueError(f"checkpoint array {name!r} has object dtype; store numbers or strings")
    return array
