"""A tiny ring assembly and a short series of frames for the run-directory file tests."""

import numpy as np
import pytest

RING_SIZES = np.array([6, 7, 9, 12, 6])


@pytest.fixture
def ring_sizes():
    """Monomers per ring, shape (5,): 40 monomers."""
    return RING_SIZES.copy()


@pytest.fixture
def frames():
    """Six frames of a shrinking box, as dicts of ``write`` arguments.

    Positions are spread over three periodic images in x and y (so writing must
    wrap them), z = 0; the extra scalars are the default set.
    """
    rng = np.random.default_rng(2024)
    n_atoms = int(RING_SIZES.sum())
    result = []
    for step in range(6):
        box_length = 12.345678901234567 * (1.0 - 0.01 * step)
        xy = rng.uniform(-box_length, 2.0 * box_length, size=(n_atoms, 2))
        result.append(
            {
                "positions": np.column_stack([xy, np.zeros(n_atoms)]),
                "box_length": box_length,
                "time": step,
                "scalars": {
                    "density": n_atoms / box_length**2,
                    "step": step,
                    "cycle": step // 3,
                    "pressure": rng.normal(),
                },
            }
        )
    return result
