"""Structure and mechanics analysis of ring assemblies (SPEC sections 5-7).

Everything works on in-memory numpy arrays in reduced units: monomer positions
(N, 2) or (N, 3) with z = 0, the ring of each monomer (rings numbered 0 .. n_rings - 1,
monomers of a ring consecutive and bonded in order), and the side L of the square
periodic box. Classes follow construct -> ``compute(...)`` (returns self) -> read
properties; a property read before ``compute`` raises :class:`NotComputedError`.

Modules: :mod:`.shape` (gyration tensor, asphericity, areas), :mod:`.contacts`
(contact network, Z), :mod:`.voronoi` (monomer Voronoi, defects), :mod:`.strobe`
(frame-to-frame comparisons), :mod:`.nonaffine` (D2min),
:mod:`.curves` (per-step curves: B, rho_J, rho_b, hysteresis,
branch differences), :mod:`.stress`
(monomer and region pressure).
"""

from ._common import NotComputedError
from .contacts import (
    WCA_CUTOFF,
    contact_numbers,
    load_bearing,
    mean_contact_number,
    ring_contacts,
)
from .curves import (
    COMPRESSION,
    DECOMPRESSION,
    JAMMING_PRESSURE,
    PEAK_MARGIN,
    REFERENCE_PRESSURE,
    branch_difference,
    buckling_density,
    bulk_modulus,
    held_jamming,
    hysteresis,
    interior_peak,
    jamming_density,
    jamming_onsets,
    loop_area,
    unjamming_density,
    value_at_pressure,
    z_at_jamming,
)
from .nonaffine import d2min
from .shape import (
    RingShape,
    asphericity,
    asphericity_susceptibility,
    gyration_tensors,
    packing_fraction,
    principal_directions,
    radius_of_gyration,
    ring_areas,
    ring_centers,
    unwrap_rings,
)
from .stress import (
    grid_regions,
    monomer_pressure,
    monomer_pressure_difference,
    region_pressure,
)
from .strobe import (
    StroboscopicSeries,
    asphericity_change,
    bond_length_fluctuation,
    broken_bond_fraction,
    mean_squared_displacement,
    orientation_change,
)
from .voronoi import DEFECT_COLORS, GridVoronoi, MonomerVoronoi

__all__ = [
    "COMPRESSION",
    "DECOMPRESSION",
    "DEFECT_COLORS",
    "JAMMING_PRESSURE",
    "PEAK_MARGIN",
    "REFERENCE_PRESSURE",
    "WCA_CUTOFF",
    "GridVoronoi",
    "MonomerVoronoi",
    "NotComputedError",
    "RingShape",
    "StroboscopicSeries",
    "asphericity",
    "asphericity_change",
    "asphericity_susceptibility",
    "bond_length_fluctuation",
    "branch_difference",
    "broken_bond_fraction",
    "buckling_density",
    "bulk_modulus",
    "contact_numbers",
    "load_bearing",
    "d2min",
    "gyration_tensors",
    "held_jamming",
    "hysteresis",
    "interior_peak",
    "jamming_density",
    "jamming_onsets",
    "loop_area",
    "mean_contact_number",
    "mean_squared_displacement",
    "grid_regions",
    "monomer_pressure",
    "monomer_pressure_difference",
    "region_pressure",
    "orientation_change",
    "packing_fraction",
    "principal_directions",
    "radius_of_gyration",
    "ring_areas",
    "ring_centers",
    "ring_contacts",
    "unjamming_density",
    "unwrap_rings",
    "value_at_pressure",
    "z_at_jamming",
]
