"""Reading ``trajectory.nc`` back: frames in reduced units, or only their index.

The file format (AMBER NetCDF conventions, the reduced-unit variables) is described
and written by :mod:`openmm_rings.io.trajectory`; this module is the only reader, so
that units are converted in one place.
"""

import netCDF4
import numpy as np

from openmm_rings.io.trajectory import (
    ANGSTROM_PER_REDUCED_LENGTH,
    BOX_LENGTH,
    PRECISE,
    _extra_names,
)


def read_frames(path, frames=slice(None)):
    """Read frames of a trajectory in reduced units.

    Parameters
    ----------
    path : path-like
    frames : slice
        Which frames (all by default).

    Returns
    -------
    dict of str to ndarray
        ``coordinates`` (n_frames, N, 3) float64, reduced (the float32 file values /
        10); ``time`` (n_frames,) float64; ``box_length`` (n_frames,) float64; and
        each extra variable (n_frames,) in its file dtype; ``positions`` (n_frames, N, 3)
        float64 when the file holds exact coordinates.
    """
    with netCDF4.Dataset(path) as dataset:
        dataset.set_auto_mask(False)
        variables = dataset.variables
        coordinates = variables["coordinates"][frames].astype(np.float64)
        result = {
            "coordinates": coordinates / ANGSTROM_PER_REDUCED_LENGTH,
            "time": variables["time"][frames].astype(np.float64),
            BOX_LENGTH: variables[BOX_LENGTH][frames],
        }
        if PRECISE in variables:
            result[PRECISE] = variables[PRECISE][frames]
        for name in _extra_names(dataset):
            result[name] = variables[name][frames]
    return result


def read_frame_index(path, frames=slice(None)):
    """The per-frame scalars of a trajectory, without the coordinates.

    Parameters
    ----------
    path : path-like
    frames : slice
        Which frames (all by default).

    Returns
    -------
    steps : ndarray of int64, shape (n_frames,)
        The ``step`` of each frame.
    box_length : ndarray of float64, shape (n_frames,)
        L of each frame (reduced).
    precise : bool
        Whether the file stores exact float64 ``positions``.
    """
    with netCDF4.Dataset(path) as dataset:
        dataset.set_auto_mask(False)
        variables = dataset.variables
        steps = np.asarray(variables["step"][frames], dtype=np.int64)
        box = np.asarray(variables[BOX_LENGTH][frames], dtype=np.float64)
        return steps, box, PRECISE in variables
