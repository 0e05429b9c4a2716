"""Monomer-level pressure from the per-monomer virial (SPEC section 6).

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
