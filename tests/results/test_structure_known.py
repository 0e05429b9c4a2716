"""Structure tables on packings whose answers are worked out by hand.

The frames are circular 24-monomer rings on the 7 x 8 triangular lattice of a box
84 sigma wide (spacing a = 12, rows 10.5 apart: 1 % strain, exactly periodic), with
one site empty. A bare vacancy is degenerate (six Voronoi cells meet at its centre,
and which diagonals of the neighbours' hexagon appear is decided by round-off), so
each frame resolves it on purpose:

- "fan R": the right neighbour R of the vacancy v moves 0.4 a towards v. Delaunay by
  hand (lattice units, v at 0, R' at (0.6, 0)): the circle through R', UL, UR has
  centre (0, 0.37), radius^2 0.50, and L, LL lie outside (|.|^2 = 1.14, 1.78); the
  circle through R', UL, LL contains L (0.71 < 0.89), so R' bonds to L instead, and
  the circle through R', UL, L (centre (-0.2, 0.115), r^2 = 0.65) leaves LL outside
  (1.05). The hexagon of v's neighbours is fanned from R': R' gains UL, L, LL and
  keeps its five other neighbours (RR stays inside the circle through R', URR, LRR):
  z(R') = 8, z(UR) = z(LR) = 5 (they lose v, gain nothing), every other ring 6.
  N_def = (2 + 1 + 1) / 2 = 2; n_z5 = 2, n_z7 = 0, n_other = 1.
- "fan R + dipole": also a T1 flip far from v (rings A, B along x pushed apart by
  a / 4, their common neighbours C, D pulled together): A, B -> 5, C, D -> 7.
  N_def = 2 + 2 = 4; n_z5 = 4, n_z7 = 2, n_other = 1.
- "fan L": the mirror image, R back on its site and L moved 0.4 a towards v:
  z(L') = 8, z(UL) = z(LL) = 5.

Bonds: 55 rings with sum z = 330 in every frame, so 165 Voronoi bonds. Frames: fan R twice
(the initial state and step 1), fan R + dipole, fan L. Between
consecutive frames (the frame-series table): fan R -> fan R + dipole breaks A-B
(f_b = 1/165); -> fan L breaks C-D, R-UL and R-LL (R-L survives as L-R):
f_b = 3/165. Centres scale with the box, so the non-affine <dr^2> is the moves:
4 (a/4)^2 / 55, then (4 (a/4)^2 + 2 (0.4 a)^2) / 55 with a the later frame's spacing.
"""

import numpy as np
import pytest
import yaml

from openmm_rings import io
from openmm_rings.results import RunAnalysis

RING, COLUMNS, ROWS, SPACING = 24, 7, 8, 12.0
BOND = 0.97
L0 = COLUMNS * SPACING
ALPHA = 0.999
GRID = 420
"""Voronoi grid: spacing 0.2 sigma, a fifth of the monomer spacing."""


def site(column, row):
    return row * COLUMNS + column


VACANCY = site(3, 4)
# Neighbours of (3, 4) (an even row: its upper and lower neighbours sit at columns 2, 3).
R, L = site(4, 4), site(2, 4)
UL, UR, LL, LR = site(2, 5), site(3, 5), site(2, 3), site(3, 3)
# A T1 flip far from the vacancy: A, B on row 1 (odd), C above and D below their gap.
A, B, C, D = site(5, 1), site(6, 1), site(6, 2), site(6, 0)


def lattice(box_length):
    """(56, 2) lattice sites scaled to the box.

    The offset puts the vertical cell edges of even rows on the box edge x = 0 (sites at
    x = -6 and 6): those bonds exist only through the periodic boundary of the grid.
    """
    step_y = L0 / ROWS
    sites = [
        ((column + 0.5 * (row % 2)) * SPACING + 6.0, row * step_y + 5.45)
        for row in range(ROWS)
        for column in range(COLUMNS)
    ]
    return np.asarray(sites) * box_length / L0


def frame(box_length, fan, dipole=False):
    """(centres of the 55 rings, positions (N, 3)), ring ids = site ids minus the vacancy."""
    a = SPACING * box_length / L0
    centers = lattice(box_length)
    mover = {"R": R, "L": L}[fan]
    centers[mover] += 0.4 * (centers[VACANCY] - centers[mover])
    if dipole:
        push = 0.25 * a
        centers[A] += (-push, 0.0)
        centers[B] += (push, 0.0)
        centers[C] += (0.0, -push)
        centers[D] += (0.0, push)
    centers = np.delete(centers, VACANCY, axis=0)
    radius = BOND / (2.0 * np.sin(np.pi / RING))
    t = 0.1 + 2.0 * np.pi * np.arange(RING) / RING
    ring = radius * np.column_stack((np.cos(t), np.sin(t)))
    xy = np.mod(np.concatenate([c + ring for c in centers]), box_length)
    return centers, np.column_stack((xy, np.zeros(len(xy))))


def ring_id(site_id):
    """Ring number of a lattice site once the vacancy is removed."""
    assert site_id != VACANCY
    return site_id - (site_id > VACANCY)


FRAMES = [("R", False), ("R", False), ("R", True), ("L", False)]
"""Step 0 (the initial state, in no leg's defect rows) and three steps of one leg."""
N_RINGS = COLUMNS * ROWS - 1


def expected_coordination(fan, dipole):
    z = np.full(N_RINGS, 6)
    mover, fives = (R, (UR, LR)) if fan == "R" else (L, (UL, LL))
    z[ring_id(mover)] = 8
    z[[ring_id(s) for s in fives]] = 5
    if dipole:
        z[[ring_id(A), ring_id(B)]] = 5
        z[[ring_id(C), ring_id(D)]] = 7
    return z


@pytest.fixture(scope="module")
def known_run(tmp_path_factory):
    """A three-step compression whose frames are the three packings above."""
    directory = tmp_path_factory.mktemp("known") / "run"
    directory.mkdir()
    n_monomers = N_RINGS * RING
    boxes = [L0 * ALPHA**j for j in range(len(FRAMES))]
    rho = [n_monomers / box**2 for box in boxes]
    protocol = {
        "name": "known",
        "system": {"parameter_set": "M0", "n_rings": N_RINGS, "mean_monomers": RING, "seed": 1},
        "initial": {"density": rho[0]},
        "step": {"alpha": ALPHA, "remap": "affine", "ftol": 1e-7, "minimizer": {"method": "fire"}},
        "schedule": [{"to": rho[-1]}],
        "output": {
            "every": 1,
            "densities": rho[1:],
            "turning_points": True,
            "precise_frames": True,
            "checkpoint_every": 50,
        },
    }
    (directory / "protocol.yaml").write_text(yaml.safe_dump(protocol, sort_keys=False))
    sizes = np.full(N_RINGS, RING)
    io.write_topology(directory / "topology.psf", sizes)
    from openmm_rings.protocol.observe import COLUMNS as OBSERVABLE_COLUMNS

    table = io.ObservablesWriter(directory / "observables.csv", OBSERVABLE_COLUMNS)
    writer = io.TrajectoryWriter(directory / "trajectory.nc", n_monomers, precise=True)
    centers = []
    for step, ((fan, dipole), box) in enumerate(zip(FRAMES, boxes, strict=True)):
        c, positions = frame(box, fan, dipole)
        centers.append(c)
        row = dict.fromkeys(OBSERVABLE_COLUMNS, 0.0)
        row.update(step=step, cycle=int(step > 0), leg=0, direction=int(step > 0), rho=rho[step])
        row.update(L=box, fnorm=1e-8, converged=True, iterations=1, force_evaluations=1)
        table.append(row)
        writer.write(
            positions, box, time=step, density=rho[step], step=step, cycle=row["cycle"], pressure=0
        )
    table.close()
    writer.close()
    io.save_checkpoint(
        directory / "checkpoint.npz",
        {"positions": positions, "ring_sizes": sizes, "ring_K": np.full(N_RINGS, 100.0)},
        {"note": "known answers"},
    )
    (directory / "status.json").write_text('{"status": "done"}')
    return {"analysis": RunAnalysis(directory, grid=GRID), "boxes": boxes, "rho": rho}


def test_defect_table_counts_the_hand_derived_defects(known_run):
    rows = known_run["analysis"].defect_rows
    rows = sorted(rows, key=lambda r: r["step"])
    assert [row["step"] for row in rows] == [1, 2, 3]
    expected = [  # (N_def, defect_fraction numerator, n_z5, n_z6, n_z7, n_other)
        (2.0, 3, 2, N_RINGS - 3, 0, 1),
        (4.0, 7, 4, N_RINGS - 7, 2, 1),
        (2.0, 3, 2, N_RINGS - 3, 0, 1),
    ]
    for row, (n_def, n_defective, n5, n6, n7, other) in zip(rows, expected, strict=True):
        assert row["N_def"] == n_def
        assert row["defect_fraction"] == pytest.approx(n_defective / N_RINGS, rel=1e-12)
        assert (row["n_z5"], row["n_z6"], row["n_z7"], row["n_other"]) == (n5, n6, n7, other)
        assert row["rho"] == pytest.approx(known_run["rho"][row["step"]], rel=1e-12)
        assert row["rho_target"] == pytest.approx(row["rho"], rel=1e-12)
        assert (row["cycle"], row["leg"], row["direction"]) == (1, 0, 1)
        assert row["frame"] == row["step"]  # a frame per step, from step 0


def test_each_ring_has_its_hand_derived_coordination(known_run):
    """The same grid Voronoi, ring by ring (which rings are defects, not only how many)."""
    analysis = known_run["analysis"]
    for index, (fan, dipole) in enumerate(FRAMES):
        structure = analysis.structures(index)
        np.testing.assert_array_equal(
            structure.coordination, expected_coordination(fan, dipole), err_msg=f"frame {index}"
        )


def test_frame_series_broken_bonds_and_nonaffine_motion(known_run):
    rows = sorted(known_run["analysis"].frame_series_rows, key=lambda r: r["step"])
    assert [row["N_def"] for row in rows] == [2.0, 2.0, 4.0, 2.0]
    assert [row["step"] for row in rows] == [0, 1, 2, 3]
    assert [row["direction"] for row in rows] == [0, 1, 1, 1]
    np.testing.assert_allclose([row["rho"] for row in rows], known_run["rho"], rtol=1e-12)
    assert [row["defect_fraction"] for row in rows] == pytest.approx(
        [3 / N_RINGS, 3 / N_RINGS, 7 / N_RINGS, 3 / N_RINGS], rel=1e-12
    )
    assert np.isnan(rows[0]["f_b"])
    assert rows[1]["f_b"] == 0.0 and rows[1]["msd_nonaffine"] == pytest.approx(0, abs=1e-20)
    assert rows[2]["f_b"] == pytest.approx(1 / 165, rel=1e-12)
    assert rows[3]["f_b"] == pytest.approx(3 / 165, rel=1e-12)
    a2, a3 = (SPACING * box / L0 for box in known_run["boxes"][2:])
    # tolerance: the ring centres are means of 24 polygon vertices, exact to round-off
    assert rows[2]["msd_nonaffine"] == pytest.approx(4 * (a2 / 4) ** 2 / N_RINGS, rel=1e-9)
    expected = (4 * (a3 / 4) ** 2 + 2 * (0.4 * a3) ** 2) / N_RINGS
    assert rows[3]["msd_nonaffine"] == pytest.approx(expected, rel=1e-9)


# ---- stroboscopic series with a known rearrangement -------------------------------------

# On the synthetic 7 x 8 lattice (results/conftest.py): a T1 flip of rings SA, SB (row 3,
# odd, neighbours along x) and their common neighbours SC (row 4) and SD (row 2), plus
# ring 2 turned by 90 degrees and ring 40 by 45 (cos dtheta = 0 and 1 / sqrt 2), in cycle
# 3's top frame only; ring EDGE (row 0, y = 0.87) moves 0.2 spacing down, across the
# boundary (a move that keeps every bond: Delaunay by hand, the circle through its lower
# neighbours and the ring below them tops out at 0.29 a, EDGE stays 0.67 a above).
SA, SB, SC, SD = 3 * 7 + 4, 3 * 7 + 5, 4 * 7 + 5, 2 * 7 + 5
TURNED = {2: np.pi / 2, 40: np.pi / 4}
COS_SUM = 0.0 + np.sqrt(0.5)
EDGE = 0


@pytest.fixture(scope="module")
def flipped(tmp_path_factory, synthetic):
    spacing = synthetic.length(synthetic.J_T) / synthetic.COLUMNS

    def perturb(info, centers, angles):
        if info["turning"] and info["direction"] == 1 and info["cycle"] == 3:
            push = 0.25 * spacing
            centers[SA] += (-push, 0.0)
            centers[SB] += (push, 0.0)
            centers[SC] += (0.0, -push)
            centers[SD] += (0.0, push)
            centers[EDGE] += (0.0, -0.2 * spacing)
            for ring, angle in TURNED.items():
                angles[ring] = angle

    directory = tmp_path_factory.mktemp("runs") / "flipped"
    run = synthetic.write_run(directory, perturb=perturb)
    return RunAnalysis(run, grid=160), spacing


def _bonds(centers, box_length):
    """Nearest-neighbour pairs of the synthetic lattice, by distance alone."""
    d = centers[None, :, :] - centers[:, None, :]
    d -= box_length * np.round(d / box_length)
    r = np.hypot(d[..., 0], d[..., 1])
    first, second = np.nonzero(np.triu(r < 1.2 * np.min(r[r > 0]), k=1))
    return list(zip(first.tolist(), second.tolist(), strict=True))


def test_stroboscopic_series_of_a_t1_flip_and_turned_rings(flipped, synthetic):
    analysis, spacing = flipped
    s, n = synthetic, synthetic.N_RINGS
    rows = [row for row in analysis.strobe_rows if row["direction"] == 1]
    assert [(row["cycle_a"], row["cycle_b"]) for row in rows] == [(1, 2), (2, 3), (3, 4)]
    box = s.length(s.J_T)
    plain = s.lattice_centers(box)
    flip = plain.copy()
    push = 0.25 * spacing
    flip[SA] += (-push, 0)
    flip[SB] += (push, 0)
    flip[SC] += (0, -push)
    flip[SD] += (0, push)
    flip[EDGE] += (0, -0.2 * spacing)
    assert plain[EDGE, 1] > 0 > flip[EDGE, 1]  # across the boundary
    bonds = _bonds(plain, box)
    assert len(bonds) == 3 * n and (SA, SB) in bonds and (min(SC, SD), max(SC, SD)) not in bonds
    shared = [bond for bond in bonds if bond != (SA, SB)]

    def lengths(centers):
        i, j = np.array(shared).T
        d = centers[j] - centers[i]
        d -= box * np.round(d / box)
        return np.hypot(d[:, 0], d[:, 1])

    before, after = lengths(plain), lengths(flip)
    # cycle 2 -> 3: A-B breaks (1 of 3n bonds); 167 shared bonds change length.
    forward, backward = rows[1], rows[2]
    assert forward["f_b"] == pytest.approx(1 / (3 * n), rel=1e-12)
    assert forward["dL2"] == pytest.approx(np.mean(((after - before) / before) ** 2), rel=1e-9)
    assert forward["msd"] == pytest.approx((4 * push**2 + (0.2 * spacing) ** 2) / n, rel=1e-9)
    assert forward["mean_cos_dtheta"] == pytest.approx((n - len(TURNED) + COS_SUM) / n, rel=1e-12)
    assert forward["mean_abs_da"] == pytest.approx(0.0, abs=1e-12)
    # cycle 3 -> 4: C-D breaks (1 of the flipped frame's 3n bonds); the flip undone.
    assert backward["f_b"] == pytest.approx(1 / (3 * n), rel=1e-12)
    assert backward["dL2"] == pytest.approx(np.mean(((before - after) / after) ** 2), rel=1e-9)
    assert backward["msd"] == pytest.approx((4 * push**2 + (0.2 * spacing) ** 2) / n, rel=1e-9)
    assert backward["mean_cos_dtheta"] == pytest.approx((n - len(TURNED) + COS_SUM) / n, rel=1e-12)
    assert rows[0]["f_b"] == 0.0 and rows[0]["dL2"] == pytest.approx(0.0, abs=1e-24)
    assert [row["visit"] for row in rows] == [1, 2, 3]
    assert all(row["rho_turn"] == pytest.approx(s.density(s.J_T), rel=1e-12) for row in rows)
    # <dr^2> / <R_g^2>: R_g^2 of the earlier frame's rings, by hand (the rings are rigid).
    positions = s.configuration(box, s.ASPECT_UP)[:, :2].reshape(n, -1, 2)
    d = positions - positions[:, :1]
    d -= box * np.round(d / box)
    rg2 = np.mean(np.sum((d - d.mean(axis=1, keepdims=True)) ** 2, axis=2))
    assert forward["msd_over_rg2"] == pytest.approx(forward["msd"] / rg2, rel=1e-9)
    # Orientation against the last visit (cycle 4, unperturbed).
    cos_turned = (n - len(TURNED) + COS_SUM) / n
    assert forward["mean_cos_dtheta_last"] == pytest.approx(cos_turned, rel=1e-12)
    assert backward["mean_cos_dtheta_last"] == pytest.approx(1.0, abs=1e-12)
