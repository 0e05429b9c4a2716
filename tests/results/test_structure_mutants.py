"""results/structure.py's helpers on inputs whose answers are counted by hand.

Written for the mutants of ``structure.py`` that ``test_structure.py`` and
``test_structure_known.py`` let through (tests/README.md, mutation testing): the default
Voronoi grid, N_def of an odd defect sum, the frame cache, and the frame choice of
:func:`turning_groups` and :func:`shared_frame_densities` on a hand-made index of
frames, where frames of one density do not share the same rounding.
"""

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest

from openmm_rings.results import RunDirectory
from openmm_rings.results.structure import (
    FrameStructure,
    FrameStructures,
    default_grid,
    shared_frame_densities,
    turning_groups,
)


@pytest.mark.parametrize(
    ("box_length", "grid"),
    [(0.5, 16), (1.55, 16), (1.61, 17), (40.0, 400), (40.01, 401), (99.85, 999), (99.95, 1000),
     (250.0, 1000)],
)  # fmt: skip
def test_default_grid_is_a_tenth_of_sigma_within_16_and_1000(box_length, grid):
    assert default_grid(box_length) == grid


def _structure(coordination):
    n = len(coordination)
    return FrameStructure(
        frame=0,
        box_length=10.0,
        centers=np.zeros((n, 2)),
        directions=np.zeros((n, 2)),
        eigenvalues=np.zeros((n, 2)),
        asphericity=np.zeros(n),
        rg_squared=1.0,
        neighbors=np.zeros((0, 2), dtype=int),
        coordination=np.asarray(coordination),
    )


@pytest.mark.parametrize(
    ("coordination", "n_def", "fraction"),
    [([6, 6, 6], 0.0, 0.0), ([5, 6, 6], 0.5, 1 / 3), ([5, 7, 6, 6], 1.0, 0.5),
     ([4, 8, 9, 6], 3.5, 0.75), ([3, 6], 1.5, 0.5)],
)  # fmt: skip
def test_defect_content_and_fraction_by_hand(coordination, n_def, fraction):
    structure = _structure(coordination)
    assert structure.defect_content == n_def
    assert structure.defect_fraction == pytest.approx(fraction, rel=1e-15)


def test_a_frame_structure_is_frozen():
    """Cached structures are shared by every table: none may change one."""
    with pytest.raises(dataclasses.FrozenInstanceError):
        _structure([6, 6]).rg_squared = 2.0


def test_frames_are_cached_unless_asked_not_to(cyclic_run):
    run = RunDirectory(cyclic_run)
    structures = FrameStructures(run, grid=120)
    first = structures(0)
    assert structures(0) is first  # kept by default
    assert structures(0, keep=False) is first  # a cached frame is returned as it is
    once = structures(1, keep=False)
    again = structures(1, keep=False)
    assert once is not again  # not kept ...
    np.testing.assert_array_equal(once.coordination, again.coordination)  # ... but the same
    assert structures(1) is not once and structures(1) is structures(1)


def test_default_grid_of_a_run_is_that_of_its_largest_box(cyclic_run, synthetic):
    run = RunDirectory(cyclic_run)
    assert FrameStructures(run).grid == math.ceil(10 * synthetic.length(0))  # L0 = 40: 400
    assert FrameStructures(run, grid=120).grid == 120


# ---- frame choice on a hand-made index of frames ------------------------------------


class _Index(SimpleNamespace):
    """The part of RunDirectory that turning_groups and shared_frame_densities read.

    ``rho`` maps frame -> density; ``legs`` a leg to its frames; ``turning`` a leg to its
    turning frame (or None); ``turns`` a direction to its turning frames; ``targets`` a
    direction to its turning densities.
    """

    def __init__(self, rho, legs=None, turning=None, cycles=(), tolerance=0.01, turns=None,
                 targets=None):  # fmt: skip
        frames = np.array(sorted(rho))
        super().__init__(
            frames={"frame": frames, "rho": np.array([rho[f] for f in frames])},
            density_tolerance=tolerance,
            complete_cycles=list(cycles),
            _legs=legs or {},
            _turning=turning or {},
            _turns=turns or {},
            _targets=targets or {},
        )

    def frames_of_leg(self, leg):
        return np.array(self._legs[leg], dtype=int)

    def turning_frame(self, leg):
        return self._turning.get(leg)

    def turning_frames(self, direction):
        return np.array(self._turns.get(direction, []), dtype=int)

    def turning_densities(self, direction):
        return list(self._targets.get(direction, []))


def test_turning_groups_report_the_last_visit_density():
    # Compression turning frames 3, 7, 11 near rho 2 (each a little off), and 15 at
    # rho 3; decompression turning frames 5, 9 near rho 1. Tolerance 0.01 in ln(rho).
    rho = {3: 2.0, 5: 1.0, 7: 2.002, 9: 1.003, 11: 2.004, 15: 3.0}
    index = _Index(rho, turns={1: [3, 7, 11, 15], -1: [5, 9]},
                   targets={1: [2.0, 3.0], -1: [1.0]})  # fmt: skip
    groups = turning_groups(index)
    assert [(rho_turn, direction) for rho_turn, direction, _ in groups] == [
        (2.004, 1), (3.0, 1), (1.003, -1)
    ]  # fmt: skip
    np.testing.assert_array_equal(groups[0][2], [3, 7, 11])
    np.testing.assert_array_equal(groups[1][2], [15])
    np.testing.assert_array_equal(groups[2][2], [5, 9])


def test_turning_groups_skip_a_density_without_frames():
    index = _Index({3: 2.0}, turns={1: [3]}, targets={1: [2.0, 5.0]})
    groups = turning_groups(index)
    assert len(groups) == 1 and groups[0][0] == 2.0


def _cycle(n_shared, offset=1e-4):
    """One complete cycle (legs "up", "down") visiting n_shared densities twice.

    Compression frames 0 .. n_shared at rho_k = 1 + 0.1 k, the last (rho_t) the turning
    frame; decompression frames n_shared + 1 .. 2 n_shared + 1 at rho_t, then
    rho_{n-1}, ..., rho_0, each off by a relative ``offset`` (well inside the tolerance
    0.01, so that which frame's density is reported shows).
    """
    up = list(range(n_shared + 1))
    rho = {k: 1.0 + 0.1 * k for k in up}
    down = list(range(n_shared + 1, 2 * n_shared + 2))
    for frame, k in zip(down, range(n_shared, -1, -1), strict=True):
        rho[frame] = (1.0 + 0.1 * k) * (1 + offset)
    index = _Index(rho, legs={"up": up, "down": down}, turning={"up": n_shared},
                   cycles=[(7, "up", "down")])  # fmt: skip
    return index, up, down


def test_shared_densities_pair_each_decompression_frame_with_its_compression_frame():
    index, up, down = _cycle(4)
    cycle, pairs, turning = shared_frame_densities(index)
    assert cycle == 7 and turning == 4
    # down frames 5 (rho_t, the turning point: no pair), 6 .. 9 at rho_3 .. rho_0
    expected = [(1.3, 3, 6), (1.2, 2, 7), (1.1, 1, 8), (1.0, 0, 9)]
    assert [p[1:] for p in pairs] == [e[1:] for e in expected]
    # the compression frame's density, not the decompression one's (1e-4 higher)
    assert [p[0] for p in pairs] == pytest.approx([e[0] for e in expected], rel=1e-12)


def test_shared_densities_without_a_turning_frame_keep_every_match():
    """One compression frame, the turning point unwritten: it pairs with its match."""
    rho = {0: 1.0, 1: 1.0005, 2: 0.5}
    index = _Index(rho, legs={"up": [0], "down": [1, 2]}, turning={"up": None},
                   cycles=[(1, "up", "down")])  # fmt: skip
    cycle, pairs, turning = shared_frame_densities(index)
    assert turning is None and pairs == [(1.0, 0, 1)]


def test_shared_densities_skip_densities_visited_once():
    rho = {0: 1.0, 1: 1.5, 2: 2.0, 3: 1.52, 4: 1.2}  # 1.52: ln(1.52/1.5) = 0.013 > 0.01
    index = _Index(rho, legs={"up": [0, 1, 2], "down": [3, 4]}, turning={"up": 2},
                   cycles=[(1, "up", "down")])  # fmt: skip
    assert shared_frame_densities(index)[1] == []


def test_shared_densities_without_a_complete_cycle():
    assert shared_frame_densities(_Index({0: 1.0})) == (None, [], None)


def test_shared_densities_without_compression_frames():
    rho = {1: 1.0}
    index = _Index(rho, legs={"up": [], "down": [1]}, turning={"up": None},
                   cycles=[(2, "up", "down")])  # fmt: skip
    assert shared_frame_densities(index) == (2, [], None)


@pytest.mark.parametrize(
    ("max_densities", "kept"),
    [(6, [0, 2, 4, 6, 8, 10]), (3, [0, 5, 10]), (2, [0, 10]), (11, list(range(11))),
     (12, list(range(11))), (4, [0, 3, 7, 10])],
)  # fmt: skip
def test_shared_densities_are_spread_evenly_from_highest_to_lowest(max_densities, kept):
    """11 shared densities (rho_10 .. rho_0, highest first): the k-th of ``max_densities``
    kept is pair round(10 k / (max - 1)); 4 of 11: 0, 3.33, 6.67, 10 -> 0, 3, 7, 10."""
    index, up, down = _cycle(11)
    _, pairs, _ = shared_frame_densities(index, max_densities=max_densities)
    everything = [(1.0 + 0.1 * k, k, down[-1 - k]) for k in range(10, -1, -1)]
    assert [p[1:] for p in pairs] == [everything[i][1:] for i in kept]


def test_an_even_number_of_shared_densities_is_spread_too():
    """10 shared densities, 6 kept: round(9 k / 5) = 0, 2, 4, 5, 7, 9 (5.4 -> 5, 7.2 -> 7)."""
    index, up, down = _cycle(10)
    _, pairs, _ = shared_frame_densities(index, max_densities=6)
    assert [p[1] for p in pairs] == [9 - i for i in (0, 2, 4, 5, 7, 9)]


def test_six_shared_densities_by_default():
    index, up, down = _cycle(11)
    _, pairs, _ = shared_frame_densities(index)
    assert [p[1] for p in pairs] == [10, 8, 6, 4, 2, 0]


def test_shared_densities_asked_for_keep_only_those():
    index, up, down = _cycle(11)
    _, pairs, _ = shared_frame_densities(index, densities=[1.2, 1.703, 9.0])
    assert [p[1:] for p in pairs] == [(7, down[-8]), (2, down[-3])]
    _, pairs, _ = shared_frame_densities(index, densities=[1.25])  # between two: none
    assert pairs == []
