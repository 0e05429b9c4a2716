"""Frame tables: stroboscopic series, defects, frame series, D2min, monomer stress."""

import math

import numpy as np
import pytest

from openmm_rings import Assembly
from openmm_rings.analysis import radius_of_gyration
from openmm_rings.geometry import minimum_image
from openmm_rings.results import RunAnalysis, RunDirectory

GRID = 120
"""Voronoi grid for the tests: spacing about 0.3 sigma, far below the ring gaps."""
MOVED, TURNED = 17, 30
SHIFT = np.array([0.4, -0.3])


@pytest.fixture(scope="module")
def analysis(cyclic_run):
    return RunAnalysis(cyclic_run, grid=GRID)


@pytest.fixture(scope="module")
def perturbed(tmp_path_factory, synthetic):
    """Cycle 3's top frame has ring MOVED shifted by SHIFT and ring TURNED rotated 60 deg;
    cycle 4's compression frame at rho_t - 2 steps has ring MOVED shifted by SHIFT."""

    def perturb(info, centers, angles):
        if info["turning"] and info["direction"] == 1 and info["cycle"] == 3:
            centers[MOVED] += SHIFT
            angles[TURNED] = np.pi / 3
        if info["direction"] == 1 and info["cycle"] == 4 and info["j"] == synthetic.J_T - 2:
            centers[MOVED] += SHIFT

    directory = tmp_path_factory.mktemp("runs") / "perturbed"
    return RunAnalysis(synthetic.write_run(directory, perturb=perturb), grid=GRID)


def test_unchanged_turning_frames_compare_equal(analysis):
    rows = analysis.strobe_rows
    assert [(row["direction"], row["visit"]) for row in rows] == [
        (1, 1), (1, 2), (1, 3), (-1, 1), (-1, 2), (-1, 3)
    ]  # fmt: skip
    for row in rows:
        assert row["f_b"] == 0.0
        for key in ("msd", "msd_over_rg2", "dL2", "mean_abs_da"):
            assert row[key] == pytest.approx(0.0, abs=1e-24)
        assert row["mean_cos_dtheta"] == pytest.approx(1.0, abs=1e-12)
        assert row["mean_cos_dtheta_last"] == pytest.approx(1.0, abs=1e-12)


def _lattice_bonds(centers, box_length):
    """Nearest-neighbour pairs of the (slightly strained) triangular lattice."""
    separation = minimum_image(centers[None, :, :] - centers[:, None, :], box_length)
    distance = np.linalg.norm(separation, axis=2)
    spacing = np.min(distance[distance > 0])
    first, second = np.nonzero(np.triu(distance < 1.2 * spacing, k=1))
    return first, second


def test_a_moved_and_a_turned_ring(perturbed, synthetic):
    s = synthetic
    n = s.N_RINGS
    rows = [row for row in perturbed.strobe_rows if row["direction"] == 1]
    assert [(row["cycle_a"], row["cycle_b"]) for row in rows] == [(1, 2), (2, 3), (3, 4)]
    length = s.length(s.J_T)
    centers = s.lattice_centers(length)
    first, second = _lattice_bonds(centers, length)
    assert first.size == 3 * n  # six neighbours per ring
    moved = centers.copy()
    moved[MOVED] += SHIFT
    before = np.linalg.norm(minimum_image(centers[second] - centers[first], length), axis=1)
    after = np.linalg.norm(minimum_image(moved[second] - moved[first], length), axis=1)
    # dL^2 divides by the earlier frame's lengths: moving away and back differ.
    expected_dl2 = [np.mean(((after - before) / before) ** 2)]
    expected_dl2.append(np.mean(((before - after) / after) ** 2))
    plain = s.configuration(length, s.ASPECT_UP)
    rg2 = np.mean(radius_of_gyration(plain, np.repeat(np.arange(n), 10), length) ** 2)
    assert rows[0]["msd"] == pytest.approx(0.0, abs=1e-24)
    for row, dl2 in zip(rows[1:], expected_dl2, strict=True):
        assert row["f_b"] == 0.0  # the moves keep every Voronoi bond
        assert row["msd"] == pytest.approx(SHIFT @ SHIFT / n, rel=1e-9)
        assert row["msd_over_rg2"] == pytest.approx(SHIFT @ SHIFT / n / rg2, rel=1e-9)
        assert row["dL2"] == pytest.approx(dl2, rel=1e-9)
        assert row["mean_cos_dtheta"] == pytest.approx((n - 1 + 0.5) / n, rel=1e-9)
        assert row["mean_abs_da"] == pytest.approx(0.0, abs=1e-12)  # rotation keeps a
    assert rows[1]["mean_cos_dtheta_last"] == pytest.approx((n - 1 + 0.5) / n, rel=1e-9)
    assert rows[2]["mean_cos_dtheta_last"] == pytest.approx(1.0, abs=1e-12)


def test_defect_series_on_the_lattice(analysis, synthetic):
    rows = analysis.defect_rows
    s = synthetic
    targets = sorted({row["rho_target"] for row in rows})
    assert targets == pytest.approx(sorted([s.density(s.J_T - 2), s.density(s.J_JAM + 1)]))
    assert len(rows) == 2 * 8  # both densities on every leg
    for row in rows:
        assert row["N_def"] == 0.0 and row["defect_fraction"] == 0.0
        assert row["n_z6"] == s.N_RINGS and row["n_z5"] == row["n_z7"] == row["n_other"] == 0
    assert [row["cycle"] for row in rows if row["rho_target"] == targets[0]] == [
        1, 1, 2, 2, 3, 3, 4, 4
    ]  # fmt: skip


def test_frame_series_is_affine_and_defect_free(analysis):
    rows = analysis.frame_series_rows
    assert len(rows) == analysis.run.n_frames
    assert math.isnan(rows[0]["f_b"])
    for row in rows[1:]:
        assert row["f_b"] == 0.0 and row["N_def"] == 0.0
        assert row["msd_nonaffine"] == pytest.approx(0.0, abs=1e-20)


def test_d2min_vanishes_for_affine_motion(analysis, synthetic):
    rows = analysis.d2min_rows
    s = synthetic
    assert {row["path"] for row in rows} == {"forward", "reverse"}
    assert sorted({row["delta_rho"] for row in rows}) == pytest.approx(
        sorted(s.density(s.J_T) - s.density(j) for j in (s.J_T - 2, s.J_JAM + 1)), rel=1e-12
    )
    assert len(rows) == 2 * 2 * s.N_RINGS
    assert max(row["D2min"] for row in rows) < 1e-20


def test_d2min_sees_the_forward_move_only(perturbed, synthetic):
    s = synthetic
    rho = s.density(s.J_T - 2)
    rows = [r for r in perturbed.d2min_rows if r["rho"] == pytest.approx(rho, rel=1e-12)]
    forward = np.array([r["D2min"] for r in rows if r["path"] == "forward"])
    reverse = np.array([r["D2min"] for r in rows if r["path"] == "reverse"])
    assert reverse.max() < 1e-20
    # Ring MOVED: least-squares affine map of its six lattice bonds, done here by hand.
    length_a, length_b = s.length(s.J_T - 2), s.length(s.J_T)
    centers_a, centers_b = s.lattice_centers(length_a), s.lattice_centers(length_b)
    centers_a[MOVED] += SHIFT
    first, second = _lattice_bonds(centers_b, length_b)
    others = np.concatenate((second[first == MOVED], first[second == MOVED]))
    sep_a = minimum_image(centers_a[others] - centers_a[MOVED], length_a)
    sep_b = minimum_image(centers_b[others] - centers_b[MOVED], length_b)
    strain, *_ = np.linalg.lstsq(sep_a, sep_b, rcond=None)
    expected = np.sum((sep_b - sep_a @ strain) ** 2) / others.size
    assert forward[MOVED] == pytest.approx(expected, rel=1e-9)
    assert forward[MOVED] > 1e-3
    untouched = np.setdiff1d(np.arange(s.N_RINGS), np.append(others, MOVED))
    assert forward[untouched].max() < 1e-20


def test_monomer_stress_difference_has_the_global_pressure_mean(analysis, synthetic):
    s = synthetic
    rows, samples = analysis.stress
    assert [row["rho"] for row in rows] == pytest.approx(
        [s.density(s.J_T - 2), s.density(s.J_JAM + 1)], rel=1e-12
    )
    assembly = Assembly.from_arrays(np.full(s.N_RINGS, 10), 30.0, s.length(0))
    for k, row in enumerate(rows):
        j = s.J_T - 2 if k == 0 else s.J_JAM + 1
        length = s.length(j)
        p_c = assembly.evaluate(s.configuration(length, s.ASPECT_UP), length).pressure
        p_d = assembly.evaluate(s.configuration(length, s.ASPECT_DOWN), length).pressure
        assert row["P_compression"] == pytest.approx(p_c, rel=1e-12)
        assert row["P_decompression"] == pytest.approx(p_d, rel=1e-12)
        # The mean of P_m is the global pressure, so mean dP_m = P_d - P_c.
        assert row["mean_dP_m"] == pytest.approx(p_d - p_c, rel=1e-9)
        assert samples[f"dP_m_{k}"].shape == (s.N_MONOMERS,)
        assert row["delta_rho"] == pytest.approx(s.density(s.J_T) - s.density(j), rel=1e-12)
        assert row["precise"] is True
    assert not any("float32" in note for note in analysis.notes)


def test_float32_frames_are_flagged(tmp_path, synthetic):
    directory = synthetic.write_run(tmp_path / "single", n_cycles=2, precise=False)
    analysis = RunAnalysis(directory, grid=GRID)
    rows, _ = analysis.stress
    assert rows and all(row["precise"] is False for row in rows)
    assert any("float32" in note for note in analysis.notes)
    assert not RunDirectory(directory).has_precise_positions
