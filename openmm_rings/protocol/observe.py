"""Observables of one minimized state (SPEC section 5), as one row of observables.csv."""

from openmm_rings.analysis import (
    asphericity,
    asphericity_susceptibility,
    mean_contact_number,
    packing_fraction,
    ring_contacts,
)

COLUMNS = (
    "step",
    "cycle",
    "leg",
    "direction",
    "rho",
    "L",
    "P",
    "E",
    "E_wca",
    "E_fene",
    "E_bend",
    "Z",
    "mean_a",
    "chi_a",
    "phi",
    "fnorm",
    "converged",
    "iterations",
    "force_evaluations",
    "wall_s",
    "newton_solves",
    "lambda_min",
)
"""Columns of ``observables.csv``; energies are per monomer, everything reduced.
``lambda_min`` is the lowest Hessian eigenvalue apart from the exact zero modes
(NaN when not computed or the step did not converge)."""


def state_observables(assembly, positions, box_length, evaluation):
    """Structural and mechanical observables of a configuration.

    Parameters
    ----------
    assembly : openmm_rings.Assembly
    positions : ndarray, shape (N, 3)
    box_length : float
    evaluation : openmm_rings.reference.Evaluation
        The double-precision evaluation of this configuration.

    Returns
    -------
    dict
        ``rho, L, P, E, E_wca, E_fene, E_bend`` (energies per monomer), ``Z`` (mean
        number of rings in contact per ring), ``mean_a``, ``chi_a`` (NaN when
        <a> = 0), ``phi`` (ring-area packing fraction).
    """
    n = assembly.n_monomers
    ring_index = assembly.ring_index
    a = asphericity(positions, ring_index, box_length)
    pairs = ring_contacts(positions, ring_index, box_length, assembly.constants.wca_cutoff)
    return {
        "rho": n / box_length**2,
        "L": box_length,
        "P": evaluation.pressure,
        "E": evaluation.energy / n,
        "E_wca": evaluation.energy_wca / n,
        "E_fene": evaluation.energy_fene / n,
        "E_bend": evaluation.energy_bend / n,
        "Z": float(mean_contact_number(pairs, assembly.topology.n_rings)),
        "mean_a": float(a.mean()),
        "chi_a": asphericity_susceptibility(a),
        "phi": float(packing_fraction(positions, ring_index, box_length)),
    }
