"""CLI paths end to end, each checked against numbers the test derives itself.

- ``openmm-rings sweep`` on a LocalCluster: two tiny runs, summary.csv against each
  run's own observables.csv (steps, summed wall time, rho_J, Z_J, rho_b, loop area,
  recomputed here from SPEC section 5 with plain numpy);
- ``until`` blocks through the runner: a jammed cycle that repeats itself (limit cycle
  after the block's second repetition) and an unjammed one held to an unreachable
  tolerance (gives up at max_cycles), status.json and the cycle count against the
  probe pressures read back from observables.csv;
- ``remap: centers`` through the runner: unjammed steps start at their minimum (zero
  iterations) and every frame is the previous one with ring centres rescaled, shapes
  kept (a numpy rescale written here).
"""

import csv
import json
import textwrap

import netCDF4
import numpy as np
import pytest

from openmm_rings.cli import main

P_J = 1e-6  # SPEC section 5: the jamming pressure threshold


def read_table(path):
    """A CSV file as {column: ndarray of float} (``True``/``False`` read as 1/0)."""
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    convert = {"True": 1.0, "False": 0.0}
    return {key: np.array([float(convert.get(r[key], r[key])) for r in rows]) for key in rows[0]}


def legs(table):
    """Row indices of each leg, each including the row it starts from (the previous end)."""
    out = []
    for leg in np.unique(table["leg"][1:]):
        rows = np.flatnonzero((table["leg"] == leg) & (table["step"] > 0))
        out.append((np.concatenate(([rows[0] - 1], rows)), int(table["direction"][rows[0]])))
    return out


# ---- sweep -----------------------------------------------------------------------------

SWEEP_BASE = textwrap.dedent("""\
    name: tiny
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12}
    initial: {equilibration_time: 0.5}
    step: {alpha: 0.98}
    schedule:
      - to: 0.66
      - to: 0.55
      - to: 0.66
      - to: 0.55
    output: {every: 0, checkpoint_every: 5}
    """)
SWEEP = "name: two\nbase: base.yaml\naxes: {seed: [1, 2]}\ncluster: {kind: local, workers: 2}\n"


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sweep")
    (tmp / "base.yaml").write_text(SWEEP_BASE)
    (tmp / "sweep.yaml").write_text(SWEEP)
    sweep = str(tmp / "sweep.yaml")
    assert main(["sweep", sweep, "--out", str(tmp / "dry"), "--dry-run"]) == 0
    assert not (tmp / "dry").exists()  # a dry run writes nothing
    argv = ["sweep", sweep, "--out", str(tmp / "out"), "--platform", "Reference"]
    assert main(argv) == 0
    return tmp / "out"


def expected_headline(table):
    """rho_J, Z_J, rho_b per compression leg and the last complete cycle's loop area."""
    rho_j, z_j, rho_b, loops = [], [], [], []
    found = legs(table)
    for k, (rows, direction) in enumerate(found):
        if direction != 1:
            continue
        moved = rows[1:]
        above = moved[table["P"][moved] > P_J]
        rho_j.append(table["rho"][above[0]] if above.size else np.nan)
        z_j.append(table["Z"][above[0]] if above.size else np.nan)
        # rho_b: the chi_a peak above rho_J (below it, a ~ 1e-19 and chi_a is noise)
        jammed = moved[table["rho"][moved] > rho_j[-1]]
        rho_b.append(table["rho"][jammed[np.argmax(table["chi_a"][jammed])]])
        if k + 1 < len(found) and found[k + 1][1] == -1:
            path = np.concatenate((rows, found[k + 1][0][1:]))
            rho, p = table["rho"][path], table["P"][path]
            rho, p = np.append(rho, rho[0]), np.append(p, p[0])
            loops.append(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(rho)))
    return rho_j, z_j, rho_b, loops[-1]


def test_sweep_command_summary_matches_each_runs_observables(sweep_dir):
    summary = list(csv.DictReader(open(sweep_dir / "summary.csv", newline="")))
    assert sorted(row["run"] for row in summary) == ["seed-1", "seed-2"]
    for row in summary:
        run = sweep_dir / row["run"]
        status = json.loads((run / "status.json").read_text())
        assert row["status"] == "done" == status["status"]
        assert status["platform"] == "Reference"  # --platform reached every run
        assert int(row["seed"]) == int(row["run"].split("-")[1])
        table = read_table(run / "observables.csv")
        assert int(row["steps"]) == int(table["step"][-1]) == status["steps"]
        assert float(row["wall_s"]) == pytest.approx(table["wall_s"].sum(), rel=1e-9)
        rho_j, z_j, rho_b, loop = expected_headline(table)
        assert len(rho_j) == 2 and np.all(np.isfinite(rho_j))  # both compressions jam
        # tolerance: the summary prints 6 significant digits
        for key, want in (("rho_J", rho_j), ("Z_J", z_j), ("rho_b", rho_b)):
            got = [float(v) for v in row[key].split(";")]
            np.testing.assert_allclose(got, want, rtol=1e-5, err_msg=f"{row['run']} {key}")
        # dissipation is not negative: compression above decompression, or the same path
        # (this tiny reversible cycle: |area| ~ 1e-13, rounding)
        assert loop > -1e-10
        assert float(row["loop_area"]) == pytest.approx(loop, rel=1e-9, abs=1e-12)


def test_sweep_runs_are_the_protocol_run_alone(sweep_dir, tmp_path):
    """A sweep run is the base protocol with its seed: a plain `run` gives the same rows."""
    alone_protocol = SWEEP_BASE.replace("mean_monomers: 12", "mean_monomers: 12, seed: 2")
    alone_protocol = alone_protocol.replace("alpha: 0.98", "alpha: 0.98, platform: Reference")
    (tmp_path / "p.yaml").write_text(alone_protocol)
    assert main(["run", str(tmp_path / "p.yaml"), "--out", str(tmp_path / "alone")]) == 0
    alone = read_table(tmp_path / "alone" / "observables.csv")
    swept = read_table(sweep_dir / "seed-2" / "observables.csv")
    for key in ("step", "rho", "P", "E", "Z", "iterations"):
        np.testing.assert_array_equal(swept[key], alone[key], err_msg=key)


# ---- until -----------------------------------------------------------------------------

UNTIL_JAMMED = textwrap.dedent("""\
    name: until-jammed
    system: {parameter_set: M0, n_rings: 6, mean_monomers: 12, seed: 2}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.98, platform: Reference}
    schedule:
      - to: 0.70
      - until: {probes: [0.66], tolerance: 1.0e-9, max_cycles: 4}
        legs: [{to: 0.62}, {to: 0.70}]
    output: {every: 0, turning_points: true}
    """)
UNTIL_NEVER = textwrap.dedent("""\
    name: until-never
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12, seed: 1}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.98, platform: Reference}
    schedule:
      - to: 0.60
      - until: {probes: [0.55], tolerance: 1.0e-30, max_cycles: 2}
        legs: [{to: 0.5}, {to: 0.60}]
    output: {every: 0, turning_points: true}
    """)


def run_protocol(tmp_path, text, name):
    (tmp_path / f"{name}.yaml").write_text(text)
    out = tmp_path / name
    assert main(["run", str(tmp_path / f"{name}.yaml"), "--out", str(out)]) == 0
    return read_table(out / "observables.csv"), json.loads((out / "status.json").read_text())


def probe_pressures(table, probe, block_legs):
    """P at the step nearest ``probe`` (in ln rho) on each leg, grouped by repetition."""
    reps = []
    found = legs(table)[1:]  # after the first compression
    for start in range(0, len(found), block_legs):
        group = []
        for rows, _ in found[start : start + block_legs]:
            moved = rows[1:]
            group.append(table["P"][moved[np.argmin(np.abs(np.log(table["rho"][moved] / probe)))]])
        reps.append(np.array(group))
    return reps


def test_until_block_stops_on_a_limit_cycle(tmp_path):
    table, status = run_protocol(tmp_path, UNTIL_JAMMED, "jammed")
    reps = probe_pressures(table, 0.66, 2)
    assert np.all(reps[0] > 1.0)  # jammed at the probe
    # The first repetition whose probe pressures repeat the previous one's within 1e-9.
    changes = [np.max(np.abs(b - a)) for a, b in zip(reps[:-1], reps[1:], strict=True)]
    first = next(k for k, change in enumerate(changes, start=1) if change < 1e-9)
    assert len(reps) == first + 1  # and the block stopped there
    assert status["limit_cycles"] == {"1": first + 1}
    assert status["cycles"] == 1 + len(reps) == table["cycle"].max()
    assert table["rho"][-1] == pytest.approx(0.70, rel=1e-12)
    assert status["steps"] == table["step"][-1] < status["expected_steps"]


def test_until_block_gives_up_at_max_cycles(tmp_path):
    table, status = run_protocol(tmp_path, UNTIL_NEVER, "never")
    reps = probe_pressures(table, 0.55, 2)
    assert len(reps) == 2  # max_cycles repetitions, no more
    assert np.max(np.abs(reps[1] - reps[0])) > 1e-30
    assert status["limit_cycles"] == {"1": -1}
    assert status["cycles"] == 3 == table["cycle"].max()
    assert status["steps"] == table["step"][-1] == status["expected_steps"]


# ---- remap: centers --------------------------------------------------------------------

CENTERS = textwrap.dedent("""\
    name: centers
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12, seed: 3}
    initial: {equilibration_time: 1.0}
    step: {alpha: 0.99, remap: centers, platform: Reference}
    schedule:
      - to: 0.40
    output: {every: 1, turning_points: true}
    """)


def centers_rescaled(xy, sizes, box, new_box):
    """Each ring made whole, translated by (alpha - 1) x its centre, wrapped."""
    out, start = [], 0
    for size in sizes:
        ring = xy[start : start + size]
        steps = np.diff(ring, axis=0)
        steps -= box * np.round(steps / box)
        whole = ring[0] + np.vstack(([0.0, 0.0], np.cumsum(steps, axis=0)))
        out.append(whole + (new_box / box - 1.0) * whole.mean(axis=0))
        start += size
    return np.mod(np.concatenate(out), new_box)


def test_centers_remap_keeps_unjammed_rings_at_their_minimum(tmp_path):
    table, status = run_protocol(tmp_path, CENTERS, "centers")
    assert status["status"] == "done" and table["P"].max() < 1e-8  # unjammed throughout
    with netCDF4.Dataset(tmp_path / "centers" / "trajectory.nc") as ds:
        xy = np.array(ds["positions"][:], dtype=np.float64)[:, :, :2]
        boxes = np.array(ds["box_length"][:], dtype=np.float64)
        steps = np.array(ds["step"][:])
    with np.load(tmp_path / "centers" / "checkpoint.npz") as checkpoint:
        sizes = checkpoint["ring_sizes"]
    assert np.array_equal(steps, table["step"]) and len(steps) > 5
    # From a state without a contact (the quench may leave two rings touching at forces
    # ~1e-8, which the first step parts), each step starts at its minimum: no iteration,
    # no factorization, and the frame is the remapped one.
    separated = np.flatnonzero(table["P"][:-1] < 1e-10) + 1
    assert len(separated) >= 5
    assert np.all(table["iterations"][separated] == 0)
    assert np.all(table["newton_solves"][separated] == 0)
    # Rings cut by the boundary (a centre taken from wrapped coordinates would be wrong).
    cut = np.abs(np.diff(xy[0].reshape(len(sizes), -1, 2), axis=1)).max(axis=(1, 2))
    assert np.sum(cut > boxes[0] / 2) >= 1
    for k in separated:
        expected = centers_rescaled(xy[k - 1], sizes, boxes[k - 1], boxes[k])
        d = xy[k] - expected
        d -= boxes[k] * np.round(d / boxes[k])
        # tolerance: round-off of unwrapping and wrapping coordinates of size ~10
        assert np.abs(d).max() < 1e-12, f"step {k}"

    # Shapes kept: each ring's bond vectors are those of the first separated state.
    def bonds(frame, box):
        d = np.diff(frame.reshape(len(sizes), -1, 2), axis=1)
        return d - box * np.round(d / box)

    first = separated[0] - 1
    np.testing.assert_allclose(bonds(xy[-1], boxes[-1]), bonds(xy[first], boxes[first]),
                               atol=1e-12)
