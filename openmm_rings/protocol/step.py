"""One quasistatic step: rescale the box, remap coordinates, minimize, verify.

Observables of the minimized state are computed separately (:mod:`.observe`).
"""

import numpy as np

from openmm_rings.analysis import unwrap_rings
from openmm_rings.geometry import wrap


def rescale(positions, ring_index, box_length, new_box_length, remap="affine"):
    """Map coordinates from a box of side L to one of side L' = alpha L.

    Parameters
    ----------
    positions : ndarray, shape (N, 3)
        Coordinates in the old box, z = 0.
    ring_index : ndarray of int, shape (N,)
    box_length, new_box_length : float
    remap : {"affine", "centers"}
        ``"affine"``: every coordinate x -> alpha x (LAMMPS ``change_box ... remap``).
        ``"centers"``: each ring's centre of mass moves affinely and the ring is
        translated rigidly, keeping its relaxed shape (an unjammed assembly is then
        still at its minimum).

    Returns
    -------
    ndarray, shape (N, 3)
        Coordinates wrapped into the new box, z = 0.
    """
    alpha = new_box_length / box_length
    xy = wrap(np.asarray(positions, dtype=float)[:, :2], box_length)
    if remap == "affine":
        xy = alpha * xy
    elif remap == "centers":
        whole = unwrap_rings(xy, ring_index, box_length)
        centers = np.zeros((ring_index.max() + 1, 2))
        np.add.at(centers, ring_index, whole)
        centers /= np.bincount(ring_index)[:, None]
        xy = whole + (alpha - 1.0) * centers[ring_index]
    else:
        raise ValueError(f"remap must be 'affine' or 'centers', got {remap!r}")
    out = np.zeros((len(xy), 3))
    out[:, :2] = wrap(xy, new_box_length)
    return out


def quasistatic_step(
    minimizer, positions, ring_index, box_length, new_box_length, remap="affine", ftol=1e-7
):
    """Rescale, remap and minimize; the result's force norm is measured in float64.

    Parameters
    ----------
    minimizer : openmm_rings.minimize.Minimizer
        A minimizer bound to the assembly (its context is reused step after step).
    positions : ndarray, shape (N, 3)
        Minimized coordinates in the old box.
    ring_index : ndarray of int, shape (N,)
    box_length, new_box_length : float
    remap : {"affine", "centers"}
    ftol : float
        Tolerance on the 2-norm of the global force vector.

    Returns
    -------
    openmm_rings.minimize.MinimizationResult
        ``converged`` is True only if the independent double-precision evaluation
        of the final state has ``|F|_2 < ftol``.

    Raises
    ------
    RuntimeError
        If any z coordinate left 0.
    """
    start = rescale(positions, ring_index, box_length, new_box_length, remap)
    result = minimizer.minimize(start, new_box_length, ftol=ftol)
    if np.any(result.positions[:, 2] != 0.0):
        raise RuntimeError("a z coordinate left 0 during minimization")
    return result
