"""Headline results of one run directory for summary.csv."""

import math

import numpy as np
import pytest

from openmm_rings.io import ObservablesWriter
from openmm_rings.io.layout import OBSERVABLES_FILE
from openmm_rings.protocol.observe import COLUMNS
from openmm_rings.sweep.summary import headline


def write_run(directory, rho, pressure, z, direction):
    """Observables of a run through the given states (other columns zero)."""
    writer = ObservablesWriter(directory / OBSERVABLES_FILE, COLUMNS)
    leg = np.concatenate([[0], np.cumsum(np.abs(np.diff(direction)) > 0)])
    for k in range(len(rho)):
        row = dict.fromkeys(COLUMNS, 0.0)
        row.update(step=k, cycle=1, leg=int(leg[k]), direction=int(direction[k]), rho=rho[k],
                   P=pressure[k], Z=z[k], chi_a=0.1 * k, converged=True, wall_s=2.0)
        writer.append(row)
    writer.close()


def test_a_compression_only_run_has_its_jamming_density(tmp_path):
    # The first compression jams at the third state (P > P_J = 1e-6): rho_J = 0.10,
    # Z_J = 3.2, and there is no cycle, so no loop area.
    rho = [0.090, 0.095, 0.100, 0.105]
    write_run(tmp_path, rho, [1e-10, 1e-9, 1e-4, 1e-3], [0.5, 1.0, 3.2, 3.6], [1] * 4)
    out = headline(tmp_path)
    assert out["steps"] == 3 and out["wall_s"] == pytest.approx(8.0)
    assert float(out["rho_J"]) == pytest.approx(0.100, rel=1e-5)
    assert float(out["Z_J"]) == pytest.approx(3.2, rel=1e-5)
    assert out["loop_area"] == ""


def test_a_compression_that_never_jams_says_nan(tmp_path):
    write_run(tmp_path, [0.090, 0.095], [1e-10, 1e-9], [0.5, 1.0], [1, 1])
    assert math.isnan(float(headline(tmp_path)["rho_J"]))


def test_no_observables_gives_empty_cells(tmp_path):
    assert set(headline(tmp_path).values()) == {""}
