"""benchmarks/lammps_crosscheck.py: an interrupted LAMMPS chain resumed is the same chain.

The cross-check follows a run's first compression in LAMMPS (hours at 100 rings), so it
writes its rows and the LAMMPS state after every step; ``--resume`` continues from them.
Resumed or not, the rows must be the same numbers, and a state file of another length
than the CSV must be refused rather than continued.
"""

import csv
import runpy
import sys
from pathlib import Path

import numpy as np
import pytest

from openmm_rings.results import RunDirectory

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"
COMPARED = ("step", "rho", "L", "P_lammps", "E_lammps", "Z_lammps", "rattlers_lammps",
            "Z_2_lammps", "mean_a_lammps", "fnorm_lammps", "negative_lammps",
            "iterations_lammps")


@pytest.fixture(scope="module")
def crosscheck(lammps_module):
    sys.path.insert(0, str(BENCHMARKS))  # lammps_rings, beside the script
    try:
        yield runpy.run_path(str(BENCHMARKS / "lammps_crosscheck.py"))
    finally:
        sys.path.remove(str(BENCHMARKS))


def _rows(path):
    with open(path) as handle:
        return [{k: r[k] for k in COMPARED} for r in csv.DictReader(handle)]


def test_a_resumed_chain_repeats_the_uninterrupted_one(crosscheck, every_step_run, tmp_path):
    run = RunDirectory(every_step_run)
    lengths = crosscheck["compression_lengths"](run)[:4]
    whole, part = tmp_path / "whole.csv", tmp_path / "part.csv"
    crosscheck["run_lammps"](run, lengths, ["cg", "fire"], 20000, whole)
    crosscheck["run_lammps"](run, lengths[:2], ["cg", "fire"], 20000, part)
    done = crosscheck["_read"](part)
    assert len(done) == 2
    crosscheck["run_lammps"](run, lengths, ["cg", "fire"], 20000, part, done)
    rows = _rows(whole)
    assert len(rows) == 4 and _rows(part) == rows
    for r in rows:
        assert float(r["fnorm_lammps"]) < 1e-7 and r["negative_lammps"] == "0"
    with np.load(part.with_suffix(".state.npz")) as state:
        assert int(state["step"]) == 4 and float(state["box_length"]) == float(rows[-1]["L"])


def test_a_state_of_another_step_is_refused(crosscheck, every_step_run, tmp_path):
    run = RunDirectory(every_step_run)
    lengths = crosscheck["compression_lengths"](run)[:3]
    out = tmp_path / "x.csv"
    crosscheck["run_lammps"](run, lengths[:2], ["cg"], 20000, out)
    done = crosscheck["_read"](out)[:1]  # the CSV says one step, the state two
    with pytest.raises(SystemExit, match="not one chain"):
        crosscheck["run_lammps"](run, lengths, ["cg"], 20000, out, done)
