"""Monomer-level and region pressure from the per-monomer virial (SPEC section 6).

W_m is monomer m's share of the virial W (half of each pair term r_ij . F_ij it takes
part in, a third of each angle's virial; the LAMMPS ``compute stress/atom``
convention, so that sum_m W_m = W). With A = L^2 and N monomers, each monomer is given
the mean area per monomer A / N:

    P_m = W_m / (2 A / N),

so the mean of P_m over monomers is the global virial pressure P = W / (2 A).
The array W_m comes from the package's force evaluation; it is not computed here.
"""

import numpy as np

from ._common import as_box_length


def monomer_pressure(monomer_virial, box_length):
    """Per-monomer pressure P_m = W_m / (2 A / N_monomers).

    Parameters
    ----------
    monomer_virial : array_like, shape (N,)
        Virial share W_m of each monomer (reduced energy units).
    box_length : float
        Side L of the square box (reduced units), A = L^2.

    Returns
    -------
    ndarray, shape (N,)
        P_m (reduced pressure units); its mean is the global pressure.
    """
    virial = np.asarray(monomer_virial, dtype=np.float64)
    if virial.ndim != 1 or virial.size == 0:
        raise ValueError(f"monomer_virial must have shape (N,), N > 0, got {virial.shape}")
    area = as_box_length(box_length) ** 2
    return virial / (2.0 * area / virial.size)


def monomer_pressure_difference(pressure_a, pressure_b):
    """Monomer-by-monomer pressure difference dP_m = P_m(B) - P_m(A).

    With A on the compression branch and B on the decompression branch at the same
    density, the sign matches the hysteresis dP = P_d - P_c.

    Parameters
    ----------
    pressure_a, pressure_b : array_like, shape (N,)
        Monomer pressures of the same monomers in frames A and B.

    Returns
    -------
    ndarray, shape (N,)
        dP_m (reduced pressure units).
    """
    first = np.asarray(pressure_a, dtype=np.float64)
    second = np.asarray(pressure_b, dtype=np.float64)
    if first.ndim != 1 or first.shape != second.shape:
        raise ValueError(f"pressures must both have shape (N,), got {first.shape}, {second.shape}")
    return second - first


def grid_regions(centers, box_length, cells):
    """Label each ring by the cell of a ``cells`` x ``cells`` grid that holds its centre.

    The grid divides the box into equal squares in fractional coordinates, so under an
    affine compression a ring keeps its cell unless it moves relative to the box.

    Parameters
    ----------
    centers : array_like, shape (n_rings, 2)
        Ring centres (reduced units), any image.
    box_length : float
        Side L of the square box.
    cells : int
        Cells per side (>= 1).

    Returns
    -------
    ndarray of int, shape (n_rings,)
        Cell index ``i + cells * j`` in [0, cells^2).
    """
    if int(cells) != cells or cells < 1:
        raise ValueError(f"cells must be an integer >= 1, got {cells!r}")
    cells = int(cells)
    xy = np.asarray(centers, dtype=np.float64)[:, :2]
    fractional = np.mod(xy / as_box_length(box_length), 1.0)
    index = np.minimum((fractional * cells).astype(int), cells - 1)
    return index[:, 0] + cells * index[:, 1]


def region_pressure(monomer_pressures, labels, n_regions):
    """Pressure of each region: the mean P_m over the monomers it holds.

    With P_m = W_m / (2 A / N) this is the region's virial over twice its share of the
    area (A N_r / N), so the regions' pressures weighted by their monomer counts average
    to the global P.

    Parameters
    ----------
    monomer_pressures : array_like, shape (N,)
        P_m of each monomer (:func:`monomer_pressure`).
    labels : array_like of int, shape (N,)
        Region of each monomer, in [0, n_regions).
    n_regions : int

    Returns
    -------
    pressure : ndarray, shape (n_regions,)
        NaN for a region with no monomer.
    counts : ndarray of int, shape (n_regions,)
        Monomers per region.
    """
    values = np.asarray(monomer_pressures, dtype=np.float64)
    labels = np.asarray(labels)
    if labels.shape != values.shape:
        raise ValueError(f"labels must have shape {values.shape}, got {labels.shape}")
    counts = np.bincount(labels, minlength=n_regions)
    sums = np.bincount(labels, weights=values, minlength=n_regions)
    return np.where(counts > 0, sums / np.maximum(counts, 1), np.nan), counts
