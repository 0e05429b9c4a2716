"""The sweep summary: one row per run with its parameters, status and headline results."""

import csv
import json
from pathlib import Path

import numpy as np

from openmm_rings.io import is_locked, read_observables
from openmm_rings.io.layout import OBSERVABLES_FILE, STATUS_FILE
from openmm_rings.results.branches import branch_table, cycle_table

SUMMARY_FILE = "summary.csv"


def run_status(directory):
    """The state of a run directory.

    Returns
    -------
    str
        ``done``; ``failed`` (stopped by an error or a signal; resumable); ``running``
        (a process holds the directory's lock); ``stopped`` (``status.json`` says
        running but no process holds the lock: killed, resumable); ``pending``
        (nothing started).
    """
    status_file = Path(directory) / STATUS_FILE
    locked = is_locked(directory)
    if not status_file.exists():
        return "running" if locked else "pending"
    status = json.loads(status_file.read_text())["status"]
    return "stopped" if status == "running" and not locked else status


def headline(directory):
    """Headline results of one run directory.

    Returns
    -------
    dict
        ``steps``, ``wall_s`` (summed minimization wall time), ``rho_J``, ``Z_J``,
        ``rho_b`` (';'-joined, one per compression leg, so a compression-only run has
        its own; a compression that never jams gives ``nan``) and ``loop_area`` of the
        last complete cycle; empty strings where the run has no data yet.
    """
    path = Path(directory) / OBSERVABLES_FILE
    out = {"steps": "", "wall_s": "", "rho_J": "", "Z_J": "", "rho_b": "", "loop_area": ""}
    if not path.exists():
        return out
    observables = read_observables(path)
    if len(observables["step"]) == 0:
        return out
    cycles = cycle_table(observables)
    out.update(steps=int(observables["step"][-1]), wall_s=float(np.sum(observables["wall_s"])))
    compressions = [row for row in branch_table(observables) if row["direction"] == 1]
    for key in ("rho_J", "Z_J", "rho_b"):
        out[key] = ";".join(f"{row[key]:.6g}" for row in compressions)
    if cycles:
        out["loop_area"] = cycles[-1]["loop_area"]
    return out


def write_summary(sweep, directory):
    """Write ``summary.csv`` for a sweep directory and return its rows."""
    directory = Path(directory)
    rows = []
    for run in sweep.runs:
        row = {
            "run": run.name,
            **{k: v for k, v in run.parameters.items()},
            "status": run_status(directory / run.name),
        }
        row.update(headline(directory / run.name))
        rows.append(row)
    columns = list(rows[0]) if rows else ["run", "status"]
    with open(directory / SUMMARY_FILE, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    return rows
