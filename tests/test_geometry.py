"""openmm_rings.geometry helpers against plain numpy."""

import numpy as np

from openmm_rings.geometry import row_dot


def test_row_dot_equals_numpy_sum_bit_for_bit():
    """The fast row-wise dot is the same float64 number as np.sum(a * b, axis=1), also
    for values spanning many decades (a change of rounding would show in the last bit)."""
    rng = np.random.default_rng(11)
    a = rng.normal(size=(5000, 2)) * 10.0 ** rng.integers(-12, 12, size=(5000, 2))
    b = rng.normal(size=(5000, 2)) * 10.0 ** rng.integers(-12, 12, size=(5000, 2))
    assert np.array_equal(row_dot(a, b), np.sum(a * b, axis=1))
    assert row_dot(np.array([[3.0, 4.0]]), np.array([[3.0, 4.0]]))[0] == 25.0
