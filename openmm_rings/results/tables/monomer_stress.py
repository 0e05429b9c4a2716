"""``monomer_stress.csv`` and ``.npz``: dP_m between the legs at shared frame densities."""

import numpy as np

from openmm_rings.analysis import monomer_pressure, monomer_pressure_difference

from ..structure import shared_frame_densities
from ._table import Table

FILE = "monomer_stress.csv"
STRESS_COLUMNS = (
    "cycle",
    "rho",
    "delta_rho",
    "frame_compression",
    "frame_decompression",
    "P_compression",
    "P_decompression",
    "mean_dP_m",
    "std_dP_m",
    "median_dP_m",
    "n_monomers",
    "precise",
)
COLUMNS = STRESS_COLUMNS


def compute(analysis):
    """:func:`monomer_stress_table`; its samples are the table's arrays (:class:`.Table`)."""
    if not analysis.frames_needed("monomer stress"):
        return Table([], arrays={})
    rows, samples, notes = monomer_stress_table(analysis.run, analysis.shared_densities)
    return Table(rows, notes, samples)


def monomer_stress_table(run, densities=None):
    """dP_m = P_m(decompression) - P_m(compression) at shared densities of the last cycle.

    Both frames are re-evaluated in float64 (:meth:`openmm_rings.Assembly.evaluate`).

    Returns
    -------
    rows : list of dict
        :data:`STRESS_COLUMNS`, one per density.
    samples : dict of str to ndarray
        ``dP_m_<k>`` (N,) per row k and ``rho`` (n_rows,).
    notes : list of str
    """
    notes = []
    cycle, pairs, turning = shared_frame_densities(run, densities)
    if cycle is None:
        return [], {}, ["monomer stress: no complete cycle"]
    if not pairs:
        return (
            [],
            {},
            [f"monomer stress: no frames at a shared density on both legs of cycle {cycle}"],
        )
    try:
        assembly = run.assembly()
    except FileNotFoundError as err:
        return [], {}, [f"monomer stress: {err} (ring stiffnesses unknown)"]
    precise = run.has_precise_positions
    if not precise:
        notes.append(
            "monomer stress: the trajectory holds only float32 coordinates; stiff bonds make "
            "P_m from rounded positions unreliable (set output.precise_frames: true)"
        )
    rho_t = float(run.observables["rho"][run.frames["row"][run.frames["frame"] == turning][0]])
    rows, samples = [], {}
    for k, (rho, frame_c, frame_d) in enumerate(pairs):
        evaluated = []
        for frame in (frame_c, frame_d):
            length = run.box_length(frame)
            evaluation = assembly.evaluate(run.positions(frame), length)
            evaluated.append((evaluation, monomer_pressure(evaluation.monomer_virial, length)))
        delta = monomer_pressure_difference(evaluated[0][1], evaluated[1][1])
        samples[f"dP_m_{k}"] = delta
        rows.append(
            {
                "cycle": cycle,
                "rho": rho,
                "delta_rho": rho_t - rho,
                "frame_compression": frame_c,
                "frame_decompression": frame_d,
                "P_compression": evaluated[0][0].pressure,
                "P_decompression": evaluated[1][0].pressure,
                "mean_dP_m": float(delta.mean()),
                "std_dP_m": float(delta.std()),
                "median_dP_m": float(np.median(delta)),
                "n_monomers": int(delta.size),
                "precise": precise,
            }
        )
    samples["rho"] = np.array([row["rho"] for row in rows])
    return rows, samples, notes
