"""Walking schedules on the density grid: exact revisits, clipped leg ends, limit cycles."""

import math

import pytest

from openmm_rings.protocol.schedule import DensityGrid, Schedule

N, L0, ALPHA = 1000, 100.0, 0.99


def _walk(items, pressure=lambda length: 1.0 / length, n_rings=None, drift=None, legs=None):
    """Walk ``items`` to the end (or through ``legs`` legs); P from ``pressure(L)``, plus
    on cycle c (1-based) the sum of ``drift[:c]`` when given (the cycle-to-cycle change at
    every probe)."""
    schedule = Schedule(items, DensityGrid(N, L0, ALPHA), n_rings)
    cursor = schedule.start()
    steps = []
    while not cursor.done and cursor.legs_done != legs:
        schedule.begin_step(cursor)
        length, ends = schedule.next_length(cursor)
        direction = schedule.direction(cursor)
        offset = sum(drift[: cursor.cycle]) if drift else 0.0
        schedule.record_step(cursor, length, pressure(length) + offset)
        steps.append({"L": length, "ends": ends, "cycle": cursor.cycle, "dir": direction})
        if ends:
            schedule.finish_leg(cursor)
    return schedule, cursor, steps


def test_leg_ends_exactly_on_target_and_interior_steps_on_grid():
    schedule, cursor, steps = _walk([{"to": 0.12}])
    assert N / steps[-1]["L"] ** 2 == pytest.approx(0.12, rel=1e-14)
    for k, step in enumerate(steps[:-1]):
        assert step["L"] == L0 * ALPHA ** (k + 1)
    assert L0 * ALPHA ** len(steps) < steps[-1]["L"] <= L0 * ALPHA ** (len(steps) - 1)
    assert cursor.done and cursor.step == len(steps)


def test_decompression_revisits_compression_densities_exactly():
    _, _, steps = _walk([{"to": 0.12}, {"to": 0.1}])
    compression = {s["L"] for s in steps if s["dir"] == 1 and not s["ends"]}
    decompression = {s["L"] for s in steps if s["dir"] == -1 and not s["ends"]}
    assert decompression and decompression <= compression


def test_cycles_count_compression_legs():
    _, cursor, steps = _walk([{"to": 0.12}, {"repeat": 3, "legs": [{"to": 0.11}, {"to": 0.12}]}])
    assert cursor.cycle == 4
    assert [s["cycle"] for s in steps if s["ends"]] == [1, 1, 2, 2, 3, 3, 4]


def test_count_steps_matches_the_walk():
    items = [{"to": 0.12}, {"repeat": 2, "legs": [{"to": 0.105}, {"to": 0.12}]}]
    schedule, cursor, steps = _walk(items)
    assert schedule.count_steps(L0) == len(steps) == cursor.step


def test_until_block_stops_at_limit_cycle():
    items = [
        {
            "until": {"probes": [0.11], "tolerance": 1e-6, "max_cycles": 10},
            "legs": [{"to": 0.12}, {"to": 0.105}],
        }
    ]
    _, cursor, steps = _walk(items)
    # P depends on L only, so cycle 2 repeats cycle 1 exactly (the first one starts at rho_0).
    assert cursor.converged_cycles == {"0": 2}
    assert sum(s["ends"] for s in steps) == 4


def test_until_block_gives_up_at_max_cycles():
    counter = iter(range(10**6))
    items = [
        {
            "until": {"probes": [0.11], "tolerance": 1e-6, "max_cycles": 3},
            "legs": [{"to": 0.12}, {"to": 0.105}],
        }
    ]
    _, cursor, steps = _walk(items, pressure=lambda length: float(next(counter)))
    assert cursor.converged_cycles == {"0": -1}
    assert sum(s["ends"] for s in steps) == 6


@pytest.mark.parametrize(
    ("consecutive", "expected"),
    # changes of P at the probe into cycles 2-10: 1e-2, 1e-5, 1e-2, 1e-5, 1e-2, 1e-5, 1e-2,
    # then 1e-5 twice (cycles 9 and 10)
    [(1, 3), (2, 10)],
)
def test_a_limit_cycle_needs_consecutive_quiet_cycles(consecutive, expected):
    """One quiet cycle between noisy ones stops a ``consecutive: 1`` rule, not a
    ``consecutive: 2`` one; that stops where two quiet changes follow each other."""
    changes = [0.0, 1e-2, 1e-5, 1e-2, 1e-5, 1e-2, 1e-5, 1e-2, 1e-5, 1e-5, 1e-5]
    items = [
        {
            "until": {"probes": [0.11], "tolerance": 1e-4, "max_cycles": 20,
                      "consecutive": consecutive},
            "legs": [{"to": 0.12}, {"to": 0.105}],
        }
    ]
    _, cursor, _ = _walk(items, drift=changes)
    assert cursor.converged_cycles == {"0": expected}


@pytest.mark.parametrize(("n_rings", "scale", "stops"),
                         [(100, 1.0, True), (400, 0.5, False), (25, 1.0, True), (None, 1.0, True)])
def test_the_tolerance_scales_as_one_over_sqrt_rings(n_rings, scale, stops):
    """A tolerance of 2e-3 stated for 100 rings is 1e-3 at 400: a change of 1.5e-3 per
    cycle passes at 100 rings (and where the ring count is unknown) and not at 400. It is
    not loosened below 100 rings."""
    items = [
        {
            "until": {"probes": [0.11], "tolerance": 2e-3, "max_cycles": 4,
                      "reference_rings": 100},
            "legs": [{"to": 0.12}, {"to": 0.105}],
        }
    ]
    schedule, cursor, _ = _walk(items, drift=[0.0] + [1.5e-3] * 5, n_rings=n_rings)
    assert schedule.tolerance(items[0]["until"]) == pytest.approx(2e-3 * scale)
    assert cursor.converged_cycles == {"0": 2 if stops else -1}


SETTLING = {2: 1e-2, 3: 1e-5, 4: 1e-5, 5: 1e-5}


@pytest.mark.parametrize(("legs", "changes", "quiet"),
                         [(2, {}, 0), (5, {2: 1e-2}, 0), (10, SETTLING, 3), (11, SETTLING, 3)])
def test_limit_cycle_progress_counts_the_quiet_cycles_so_far(legs, changes, quiet):
    """Mid-block, the progress holds the change into each completed cycle (not the one
    being walked) and the quiet cycles that end the record: what the rule will count."""
    items = [
        {
            "until": {"probes": [0.11], "tolerance": 2e-3, "max_cycles": 20,
                      "consecutive": 4, "reference_rings": 100},
            "legs": [{"to": 0.12}, {"to": 0.105}],
        }
    ]
    drift = [0.0, 1e-2, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5]
    schedule, cursor, _ = _walk(items, drift=drift, n_rings=400, legs=legs)
    progress = schedule.limit_cycle_progress(cursor)
    assert progress.block == 0 and progress.consecutive == 4
    assert progress.tolerance == pytest.approx(1e-3)
    assert progress.changes.keys() == changes.keys()
    for cycle, change in changes.items():
        assert progress.changes[cycle] == pytest.approx(change, rel=1e-6)
    assert progress.quiet == quiet
    _, done, _ = _walk(items, drift=drift, n_rings=400)
    assert done.converged_cycles == {"0": 6}
    assert schedule.limit_cycle_progress(done) is None
    assert Schedule([{"to": 0.12}], None).limit_cycle_progress(cursor) is None


def test_zero_length_leg_is_rejected():
    schedule = Schedule([{"to": 0.12}, {"to": 0.12}], DensityGrid(N, L0, ALPHA))
    with pytest.raises(ValueError) as info:
        schedule.count_steps(L0)
    assert info.value.args[0] == "schedule[1]"
    start = Schedule([{"to": N / L0**2}], DensityGrid(N, L0, ALPHA))
    with pytest.raises(ValueError):
        start.count_steps(L0)


def test_grid_index_and_nearest_index():
    grid = DensityGrid(N, L0, ALPHA)
    assert grid.grid_index(L0 * ALPHA**7) == 7
    assert grid.grid_index(L0 * ALPHA**7.5) is None
    rho = N / (L0 * ALPHA**12.2) ** 2
    assert grid.nearest_index(rho) == 12
    assert math.isclose(grid.length_at_density(N / 50.0**2), 50.0)
