"""Protocols: YAML schema, schedule walking, and the runner that writes a run directory."""

from openmm_rings.protocol.schedule import Cursor, DensityGrid, Schedule
from openmm_rings.protocol.schema import resolve
from openmm_rings.protocol.step import quasistatic_step, rescale

__all__ = [
    "Cursor",
    "DensityGrid",
    "Schedule",
    "quasistatic_step",
    "rescale",
    "resolve",
]
