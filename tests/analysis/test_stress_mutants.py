"""Monomer pressure of one monomer, and the inputs that must be refused.

Written for the mutants of ``analysis/stress.py`` that ``test_stress.py`` let through
(tests/README.md, mutation testing).
"""

import numpy as np
import pytest

from openmm_rings.analysis import monomer_pressure, monomer_pressure_difference

SHAPES = "pressures must both have shape"


def test_one_monomer_has_the_whole_box():
    """N = 1: P_m = W / (2 L^2), the global pressure."""
    np.testing.assert_allclose(monomer_pressure([3.0], 2.0), [3.0 / 8.0], rtol=1e-15)
    np.testing.assert_allclose(monomer_pressure([3.0, -1.0], 2.0), [0.75, -0.25], rtol=1e-15)


@pytest.mark.parametrize("virial", [[], 3.0, [[1.0, 2.0]]])
def test_no_monomer_or_not_one_dimensional_is_refused(virial):
    with pytest.raises(ValueError, match=r"monomer_virial must have shape \(N,\)"):
        monomer_pressure(virial, 2.0)


@pytest.mark.parametrize(
    ("first", "second"),
    [(np.ones(3), np.ones(4)), (np.ones(4), np.ones(3)), (np.ones(1), np.ones(5)),
     (np.ones(5), np.ones(1)), (np.ones((2, 3)), np.ones((2, 3))), (1.0, 2.0)],
)  # fmt: skip
def test_pressures_of_different_or_bad_shapes_are_refused(first, second):
    with pytest.raises(ValueError, match=SHAPES):
        monomer_pressure_difference(first, second)
