"""Observable tables against the synthetic run's analytic curves (see conftest)."""

import math

import pytest

from openmm_rings.errors import ParameterError
from openmm_rings.results import RunAnalysis, RunDirectory, compare_branches
from openmm_rings.results.legs import branches
from openmm_rings.results.tables import limit_cycle_table, probe_densities

REL = 1e-9
"""Relative tolerance for values that are exact up to rounding of a few operations."""


@pytest.fixture(scope="module")
def analysis(cyclic_run):
    return RunAnalysis(cyclic_run, grid=120)


def test_branch_table_recovers_jamming_buckling_and_unjamming(analysis, synthetic):
    s = synthetic
    rows = analysis.branch_rows
    assert [row["direction"] for row in rows] == [1, -1] * 4
    for row in rows:
        if row["direction"] == 1:
            assert row["rho_J"] == pytest.approx(s.density(s.J_JAM), rel=1e-14)
            assert row["Z_J"] == pytest.approx(3.4, abs=1e-12)
            assert row["rho_b"] == pytest.approx(s.density(s.J_BUCKLE), rel=1e-14)
            # P is linear above the kink, so B = rho dP/drho peaks at rho_t: k_c rho_t.
            assert row["B_max"] == pytest.approx(s.slope(row["cycle"]) * s.density(s.J_T), rel=REL)
            assert row["rho_B_max"] == pytest.approx(s.density(s.J_T), rel=1e-14)
            assert math.isnan(row["rho_unjam"])
        else:
            assert row["rho_unjam"] == pytest.approx(s.density(s.J_UNJAM), rel=1e-14)
            assert math.isnan(row["rho_J"]) and math.isnan(row["rho_b"])


def test_cycle_table_loop_area_and_pressure_difference(analysis, synthetic):
    s = synthetic
    rows = analysis.cycle_rows
    assert [row["cycle"] for row in rows] == [1, 2, 3, 4]
    gap = s.density(s.J_UNJAM) - s.density(s.J_JAM - 1)
    for row in rows:
        cycle = row["cycle"]
        # The loop is the triangle (rho_kink, 0), (rho_unjam, 0), (rho_t, P_t).
        assert row["loop_area"] == pytest.approx(0.5 * gap * s.top_pressure(cycle), rel=REL)
        assert row["dP_min"] == pytest.approx(-s.slope(cycle) * gap, rel=REL)
        assert row["rho_at_dP_min"] == pytest.approx(s.density(s.J_UNJAM), rel=1e-14)


def test_memory_table_compares_legs_of_one_direction(analysis, synthetic):
    # Compressions of cycles a < b share the grid J_M .. J_T (the first compression
    # starts at 0): dP = (k_b - k_a)(rho - rho_kink) above the kink. Every
    # decompression follows one curve through (rho_t, P_t(c)).
    s = synthetic
    rows = {(r["branch_a"], r["branch_b"]): r for r in analysis.memory_rows}
    assert all(r["direction"] in (1, -1) for r in rows.values())
    assert len(rows) == 6 + 6  # 4 legs of each direction: 6 pairs each
    grid = range(s.J_M, s.J_T + 1)
    for (a, b), row in rows.items():
        cycle_a, cycle_b = a // 2 + 1, b // 2 + 1
        direction = 1 if a % 2 == 0 else -1
        assert row["direction"] == direction
        assert row["n_shared"] == len(grid)
        assert row["rho_low"] == pytest.approx(s.density(s.J_M), rel=1e-14)
        assert row["rho_high"] == pytest.approx(s.density(s.J_T), rel=1e-14)
        dp = [s.pressure(j, cycle_b, direction) - s.pressure(j, cycle_a, direction)
              for j in grid]
        p_a = [abs(s.pressure(j, cycle_a, direction)) for j in grid]
        rms = math.sqrt(sum(d * d for d in dp) / len(dp))
        assert row["dP_rms"] == pytest.approx(rms, rel=REL)
        assert row["dP_max"] == pytest.approx(max(abs(d) for d in dp), rel=REL)
        assert row["relative_rms"] == pytest.approx(rms / (sum(p_a) / len(p_a)), rel=REL)


def test_compare_branches_within_a_run_repeats_the_memory_table(analysis):
    observables = analysis.run.observables
    for row in analysis.memory_rows:
        across = compare_branches(observables, row["branch_a"], observables, row["branch_b"])
        assert across == pytest.approx(row, rel=1e-15)


def test_compare_branches_across_runs_sees_a_uniform_shift(analysis):
    # A second run that is the first with P raised by 0.01 everywhere: every leg against
    # its copy differs by exactly 0.01 at every density.
    observables = analysis.run.observables
    shifted = {**observables, "P": observables["P"] + 0.01}
    moved = {**observables, "rho": observables["rho"] * 1.5}
    for k, (rows, direction, _) in enumerate(branches(observables)):
        row = compare_branches(observables, k, shifted, k)
        assert row["direction"] == direction and row["n_shared"] == len(rows)
        assert row["dP_rms"] == pytest.approx(0.01, rel=1e-9)
        assert row["dP_max"] == pytest.approx(0.01, rel=1e-9)
        scale = abs(observables["P"][rows]).mean()
        assert row["relative_rms"] == pytest.approx(0.01 / scale, rel=1e-9)
        # no density in common: nothing to compare
        apart = compare_branches(observables, k, moved, k)
        assert apart["n_shared"] == 0 and math.isnan(apart["dP_rms"])


def test_compare_branches_names_a_branch_that_is_not_there(analysis):
    observables = analysis.run.observables
    n = len(branches(observables))
    with pytest.raises(ParameterError, match=f"branch_b: must be in 0 .. {n - 1}, got {n}"):
        compare_branches(observables, 0, observables, n)


def test_limit_cycle_table_follows_each_probe(analysis, synthetic):
    s = synthetic
    high, low = s.density(s.J_T - 2), s.density(s.J_JAM + 1)
    assert analysis.probes == pytest.approx([low, high], rel=1e-14)
    rows = analysis.limit_cycle_rows
    assert len(rows) == 2 * 8  # two probes, every leg reaches both
    for row in rows:
        j = s.J_T - 2 if row["probe"] == analysis.probes[1] else s.J_JAM + 1
        expected = s.pressure(j, row["cycle"], row["direction"])
        assert row["P"] == pytest.approx(expected, rel=REL, abs=1e-15)
        if row["cycle"] == 1:
            assert math.isnan(row["dP_previous"])
        else:
            before = s.pressure(j, row["cycle"] - 1, row["direction"])
            assert row["dP_previous"] == pytest.approx(expected - before, rel=1e-6, abs=1e-14)


def test_probes_fall_back_to_the_last_compression(cyclic_run, synthetic):
    run = RunDirectory(cyclic_run)
    run.protocol["output"]["densities"] = []
    probes = probe_densities(run)
    assert len(probes) == 4
    # Spread between the last cycle's jamming density and rho_t, on grid points.
    assert min(probes) > synthetic.density(synthetic.J_JAM) * (1 - 1e-12)
    assert max(probes) < synthetic.density(synthetic.J_T)
    rows, notes = limit_cycle_table(run, probes)
    assert len(rows) == 4 * 8 and notes == []


def test_requested_probes_win(cyclic_run, synthetic):
    rho = synthetic.density(3)
    analysis = RunAnalysis(cyclic_run, densities=[rho])
    assert analysis.probes == [rho]
    # Below rho_J on every leg, so P = 0 everywhere.
    assert all(row["P"] == 0.0 for row in analysis.limit_cycle_rows)


def test_hysteresis_table_of_the_last_cycle(analysis, synthetic):
    s = synthetic
    rows = analysis.hysteresis_rows
    assert {row["cycle"] for row in rows} == {4}
    assert len(rows) == s.J_T - s.J_M + 1  # every grid point of the cycle
    for row in rows:
        j = round(math.log(s.length(0) ** 2 * row["rho"] / s.N_MONOMERS) / -math.log(0.99) / 2)
        assert row["rho"] == pytest.approx(s.density(j), rel=1e-12)
        expected = s.pressure(j, 4, -1) - s.pressure(j, 4, 1)
        assert row["dP"] == pytest.approx(expected, rel=REL, abs=1e-14)
        assert row["P_decompression"] - row["P_compression"] == pytest.approx(row["dP"], abs=1e-14)
