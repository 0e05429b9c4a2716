"""Voronoi defects of the thermal states stored along the equilibrated preparations.

Issue 18, item 1: does a long preparation at packing 0.68 order the rings (crystallise a
monodisperse system) rather than sample a supercooled liquid? Each commit of a live run's
``equilibration_checkpoint.npz`` (``docs/reproduction/live/<run>/``) holds the Langevin
state at one segment end; this reads every stored version from the git history and
counts the rings whose grid-Voronoi cell (as ``defects.csv``: spacing 0.1 sigma) does not
have six neighbours, with the rms centre travel at that time, and the same for the
placed start (before any dynamics)::

    python docs/reproduction/preparation/order_history.py equilibrated_M0 equilibrated_P30 \\
        equilibrated_seeds/seed-2 --out docs/reproduction/preparation/order_history.csv
"""

import argparse
import io
import json
import subprocess
from pathlib import Path

import numpy as np

from openmm_rings.analysis.voronoi import GridVoronoi
from openmm_rings.dynamics import center_rms, ring_diameter
from openmm_rings.io import atomic_write_csv
from openmm_rings.io.rundir import read_protocol
from openmm_rings.protocol.prepare import build_assembly
from openmm_rings.results.structure import default_grid

LIVE = Path("docs/reproduction/live")


def stored_states(path):
    """(commit, arrays) of every version of ``path`` in the git history, newest first."""
    commits = subprocess.run(["git", "log", "--format=%h", "--", str(path)],
                             capture_output=True, text=True, check=True).stdout.split()
    for commit in commits:
        blob = subprocess.run(["git", "show", f"{commit}:{path}"], capture_output=True).stdout
        if blob:
            yield commit, np.load(io.BytesIO(blob), allow_pickle=False)


def defects(assembly, positions):
    """Rings whose grid-Voronoi cell has other than six neighbours, and sum |q| / 2."""
    length = assembly.box_length
    voronoi = GridVoronoi(grid=default_grid(length), workers=1)
    voronoi.compute(positions % length, assembly.topology.ring_index, length)
    return int(voronoi.defects.sum()), voronoi.defect_content


def rows(run):
    """One row per stored state of ``run`` (a folder under live/), oldest first."""
    assembly = build_assembly(read_protocol(LIVE / run))
    dt = read_protocol(LIVE / run)["initial"]["timestep"]
    diameter = ring_diameter(assembly, assembly.positions, assembly.box_length)
    count, content = defects(assembly, assembly.positions)
    out = {0: {"run": run, "commit": "", "tau": 0.0, "travel": 0.0, "defects": count,
               "defect_content": content}}
    for commit, state in stored_states(LIVE / run / "equilibration_checkpoint.npz"):
        steps = json.loads(str(state["__metadata__"]))["steps"]
        if steps in out:
            continue
        count, content = defects(assembly, state["positions"])
        travel = center_rms(assembly, state["positions"] - state["origin"]) / diameter
        out[steps] = {"run": run, "commit": commit, "tau": steps * dt, "travel": travel,
                      "defects": count, "defect_content": content}
    return [out[s] for s in sorted(out)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="folders under docs/reproduction/live/")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    table = [row for run in args.runs for row in rows(run)]
    atomic_write_csv(args.out, table)
    for row in table:
        print(f"{row['run']}: {row['tau']:g} tau, travel {row['travel']:.3f}, "
              f"{row['defects']} defects")


if __name__ == "__main__":
    main()
