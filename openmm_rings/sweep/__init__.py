"""Sweeps: one protocol over systems x seeds x parameters, run as Dask tasks."""

from openmm_rings.sweep.execute import make_client, run_sweep, run_task
from openmm_rings.sweep.spec import Sweep, SweepRun, load_sweep
from openmm_rings.sweep.summary import write_summary

__all__ = [
    "Sweep",
    "SweepRun",
    "load_sweep",
    "make_client",
    "run_sweep",
    "run_task",
    "write_summary",
]
