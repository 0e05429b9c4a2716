"""Protocols: YAML schema, schedule walking, and the runner that writes a run directory."""

from openmm_rings.protocol.fork import fork
from openmm_rings.protocol.prepare import build_assembly, load_protocol
from openmm_rings.protocol.runner import Run
from openmm_rings.protocol.schedule import Cursor, DensityGrid, Schedule
from openmm_rings.protocol.schema import resolve
from openmm_rings.protocol.step import quasistatic_step, rescale

__all__ = [
    "Cursor",
    "DensityGrid",
    "Run",
    "Schedule",
    "build_assembly",
    "fork",
    "load_protocol",
    "quasistatic_step",
    "rescale",
    "resolve",
]
