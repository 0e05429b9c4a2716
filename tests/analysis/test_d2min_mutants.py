"""D2min at the singular tolerance, and frames of different ring counts.

Written for the mutants of ``analysis/nonaffine.py`` that ``test_d2min.py`` let through
(tests/README.md, mutation testing). Ring 0 has two neighbours, 10 away on either side
and all but on one line through it (the second lifted by 10 eps): Y = sum d d^T has
det Y / (trace Y)^2 = eps^2 / 4 (in any orientation), so J is determined for
eps = 4e-6 (4e-12 > SINGULAR_TOLERANCE = 1e-12) and not for eps = 1e-6 (2.5e-13). With
two neighbours a determined J fits both exactly: D2min = 0 for any motion.
"""

import numpy as np
import pytest

from openmm_rings.analysis import d2min
from openmm_rings.analysis.nonaffine import SINGULAR_TOLERANCE

BOX = 100.0


def _nearly_collinear(eps, angle):
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    return 50.0 + np.array([[0.0, 0.0], [10.0, 0.0], [-10.0, 10.0 * eps]]) @ rotation.T


@pytest.mark.parametrize("angle", [0.0, np.pi / 4, -np.pi / 4, np.pi / 2, 2.0])
@pytest.mark.parametrize(("eps", "determined"), [(4e-6, True), (1e-6, False)])
def test_nearly_collinear_neighbours_at_the_singular_tolerance(angle, eps, determined):
    assert SINGULAR_TOLERANCE == 1e-12
    centers = _nearly_collinear(eps, angle)
    moved = centers + np.random.default_rng(1).normal(0.0, 0.1, centers.shape)
    result = d2min(centers, moved, [(0, 1), (0, 2)], BOX, BOX)
    assert np.isnan(result[1]) and np.isnan(result[2])  # one neighbour each
    if determined:
        # tolerance: J is solved with condition number ~ 1 / eps^2; 1e-6 is far below the
        # 1e-2 that a fit of the wrong J would leave
        assert result[0] == pytest.approx(0.0, abs=1e-6)
    else:
        assert np.isnan(result[0])


@pytest.mark.parametrize("rings", [(5, 6), (6, 5)])
def test_frames_of_different_ring_counts_are_refused(rings):
    a, b = (np.arange(2.0 * n).reshape(n, 2) for n in rings)
    with pytest.raises(ValueError, match="ring count"):
        d2min(a, b, [(0, 1)], BOX, BOX)
