"""docs/reproduction/preparation/order_at_jamming.py: N_def at the start, at the jamming
frame and at the end of the first compression, and the rank correlations per group."""

import csv
import itertools
import runpy
import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import spearmanr

from openmm_rings.cli import main as cli
from openmm_rings.results.rundir import RunDirectory
from openmm_rings.results.structure import FrameStructures

SCRIPT = (Path(__file__).resolve().parents[2] / "docs" / "reproduction" / "preparation"
          / "order_at_jamming.py")


@pytest.fixture(scope="module")
def jittered(tmp_path_factory, synthetic):
    """A synthetic run with a frame per step, each frame's lattice jittered differently."""
    spacing = synthetic.length(0) / synthetic.COLUMNS

    def perturb(info, centers, angles):
        centers += np.random.default_rng(info["step"]).normal(0.0, 0.25 * spacing,
                                                               centers.shape)

    run = synthetic.write_run(tmp_path_factory.mktemp("runs") / "jittered", n_cycles=2,
                              every=1, perturb=perturb)
    assert cli(["analyze", str(run), "--no-figures"]) == 0
    return run


def test_the_three_frames_are_the_start_the_jamming_step_and_the_compression_end(
        jittered, synthetic, tmp_path):
    out = tmp_path / "order.csv"
    script = runpy.run_path(str(SCRIPT))
    script["main"]([str(jittered), f"{jittered}={jittered / 'analysis'}", "--labels", "a",
                    "b", "--groups", "g", "g", "--out", str(out)])
    rows = list(csv.DictReader(open(out)))
    assert [r["run"] for r in rows] == ["a", "b"] and rows[0] == {**rows[1], "run": "a"}
    jamming = next(csv.DictReader(open(jittered / "analysis" / "jamming.csv")))
    # The synthetic first compression jams at grid point J_JAM, one step per grid point,
    # and ends at J_T; one frame per step, so frame = step.
    assert int(jamming["frame"]) == synthetic.J_JAM
    n_def = FrameStructures(RunDirectory(jittered))
    values = {frame: n_def(frame).defect_content for frame in range(synthetic.J_T + 2)}
    start, at_j, end = 0, synthetic.J_JAM, synthetic.J_T
    # The jitter gives these frames N_def unlike their neighbours', so a wrong frame shows.
    assert len({values[start], values[at_j], values[end]}) == 3
    assert values[at_j] not in (values[at_j - 1], values[at_j + 1])
    assert values[end] not in (values[end - 1], values[end + 1])
    assert float(rows[0]["N_def_start"]) == values[start]
    assert float(rows[0]["N_def_J"]) == values[at_j]
    assert float(rows[0]["N_def_end"]) == values[end]
    assert float(rows[0]["rho_J"]) == pytest.approx(synthetic.density(synthetic.J_JAM),
                                                    rel=1e-12)
    assert float(rows[0]["rho_b"]) == pytest.approx(synthetic.density(synthetic.J_BUCKLE),
                                                    rel=1e-12)
    assert int(rows[0]["rings"]) == synthetic.N_RINGS


def test_rank_correlations_per_group_of_three_or_more():
    correlations = runpy.run_path(str(SCRIPT))["correlations"]
    rows = [{"group": "x", "N_def_start": 20 - n, "N_def_J": n, "rho_J": 0.11 - 0.001 * n,
             "Z_J": z, "Z_J_no_rattlers": z}
            for n, z in ((2, 3.0), (5, 3.5), (9, 3.2), (12, 3.1))]
    rows += [{"group": "few", "N_def_start": n, "N_def_J": n, "rho_J": 0.1, "Z_J": 3.0,
              "Z_J_no_rattlers": 3.0} for n in (1, 2)]
    out = correlations(rows)
    assert list(out) == ["x"]
    assert out["x"][("N_def_J", "rho_J")] == pytest.approx(-1.0)
    assert out["x"][("N_def_start", "rho_J")] == pytest.approx(1.0)
    # ranks of Z_J 1, 4, 3, 2 against 1, 2, 3, 4: 1 - 6 * (0 + 4 + 0 + 4) / (4 * 15) = 0.2
    assert out["x"][("N_def_J", "Z_J")] == pytest.approx(0.2)
    assert out["x"][("N_def_start", "Z_J")] == pytest.approx(-0.2)


def test_labels_and_groups_must_match_the_runs(jittered, tmp_path, capsys):
    script = runpy.run_path(str(SCRIPT))
    with pytest.raises(SystemExit) as stop:
        script["main"]([str(jittered), "--labels", "a", "b", "--groups", "g",
                        "--out", str(tmp_path / "x.csv")])
    assert stop.value.code == 2 and "one label, one group" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()


def test_a_retake_gives_n_def_at_its_frame_densities(jittered, synthetic, tmp_path):
    # A retake that took the same steps: here a copy of the run itself, which has a frame
    # at every grid point; N_def at density(j) must be that of frame j.
    retake = tmp_path / "retake"
    shutil.copytree(jittered, retake, ignore=shutil.ignore_patterns("analysis"))
    out = tmp_path / "order.csv"
    j1, j2 = synthetic.J_JAM - 1, synthetic.J_JAM  # N_def unlike (the test above)
    script = runpy.run_path(str(SCRIPT))
    script["main"]([str(jittered), str(jittered), "--labels", "a", "b", "--groups", "g", "g",
                    "--below", str(retake), "-", "--densities",
                    f"{synthetic.density(j1):.6f}", f"{synthetic.density(j2):.6f}",
                    "--out", str(out)])
    rows = list(csv.DictReader(open(out)))
    n_def = FrameStructures(RunDirectory(jittered))
    keys = [f"N_def_{synthetic.density(j):.3f}" for j in (j1, j2)]
    assert float(rows[0][keys[0]]) == n_def(j1).defect_content
    assert float(rows[0][keys[1]]) == n_def(j2).defect_content
    assert n_def(j1).defect_content != n_def(j2).defect_content
    assert rows[1][keys[0]] == rows[1][keys[1]] == ""  # no retake: empty cells


def test_a_retake_that_left_the_source_steps_is_refused(jittered, tmp_path):
    retake = tmp_path / "other_path"
    shutil.copytree(jittered, retake, ignore=shutil.ignore_patterns("analysis"))
    table = retake / "observables.csv"
    rows = list(csv.DictReader(open(table)))
    rows[4]["E"] = repr(float(rows[4]["E"]) + 1e-9)  # another minimum from row 4 on
    with open(table, "w", newline="") as f:  # the run's own line ends
        writer = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    script = runpy.run_path(str(SCRIPT))
    with pytest.raises(ValueError, match="at row 4"):
        script["main"]([str(jittered), "--labels", "a", "--groups", "g", "--below",
                        str(retake), "--out", str(tmp_path / "x.csv")])


def test_exact_permutation_p_counts_the_pairings_at_least_as_extreme():
    permutation_p = runpy.run_path(str(SCRIPT))["permutation_p"]
    # n = 4, perfect order: only the identity and the reversal reach |rho| = 1: 2 / 24.
    assert permutation_p([1, 2, 3, 4], [10, 20, 30, 40]) == (pytest.approx(2 / 24), "exact")
    # Brute force over the 5! pairings, by scipy's rho of each.
    x, y = [3.0, 1.0, 4.0, 1.5, 5.0], [2.0, 7.0, 1.0, 8.0, 2.5]
    observed = abs(spearmanr(x, y).statistic)
    count = sum(abs(spearmanr(x, list(p)).statistic) >= observed - 1e-12
                for p in itertools.permutations(y))
    assert permutation_p(x, y) == (pytest.approx(count / 120), "exact")
    assert permutation_p([1, 2, 3], [5, 5, 5]) is None  # rho undefined


def test_random_permutation_p_estimates_the_exact_one():
    script = runpy.run_path(str(SCRIPT))
    permutation_p = script["permutation_p"]
    # n = 11 > EXACT_UP_TO, perfect order: 2 of the 11! pairings reach |rho| = 1, so the
    # estimate from a million pairings is its floor, 1 / (m + 1).
    assert script["EXACT_UP_TO"] == 10
    assert permutation_p(list(range(11)), list(range(11))) == (
        1 / (script["RANDOM_PAIRINGS"] + 1), "random")
    # n = 7 drawn at random against the exact count over all 7! pairings (scipy's rho of
    # each): within 4 standard errors of 200,000 draws.
    x = [0.3, 1.2, 2.2, 0.7, 5.1, 3.3, 4.8]
    y = [1.0, 0.4, 2.5, 3.1, 2.0, 0.2, 4.4]
    exact, kind = permutation_p(x, y)
    observed = abs(spearmanr(x, y).statistic)
    count = sum(abs(spearmanr(x, list(p)).statistic) >= observed - 1e-12
                for p in itertools.permutations(y))
    assert kind == "exact" and exact == pytest.approx(count / 5040)
    estimate, kind = permutation_p(x, y, exact_up_to=6, pairings=200_000)
    assert kind == "random" and 0.05 < exact < 0.95
    assert abs(estimate - exact) < 4 * np.sqrt(exact * (1 - exact) / 200_000)
