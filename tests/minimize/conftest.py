"""Small ring packings for the minimizer tests, and the double-precision platforms present."""

import numpy as np
import pytest

from openmm_rings import Assembly
from openmm_rings.geometry import wrap
from openmm_rings.minimize import minimize
from openmm_rings.platform import available_platforms

DOUBLE_PLATFORMS = [p for p in ("Reference", "OpenCL", "CUDA") if p in available_platforms()]


@pytest.fixture(params=DOUBLE_PLATFORMS)
def platform_name(request):
    """Each double-precision platform present in turn."""
    return request.param


@pytest.fixture(scope="session")
def overlapping():
    """Nine 16-monomer rings at disk packing 0.8, every monomer nudged by ~0.05.

    Returns the assembly, a start configuration (rings overlapping, bonds strained,
    half the box shifted past its edge) and the box side.
    """
    assembly = Assembly.generate("M0", n_rings=9, mean_monomers=16, packing_fraction=0.8, seed=3)
    rng = np.random.default_rng(1)
    positions = assembly.positions.copy()
    positions[:, :2] += rng.normal(scale=0.05, size=(assembly.n_monomers, 2))
    positions[:, 0] += 0.5 * assembly.box_length
    return assembly, positions, assembly.box_length


@pytest.fixture(scope="session")
def jammed():
    """Six polydisperse rings (12-19 monomers) compressed to P ~ 0.8, nudged by 0.02.

    Returns the assembly, the nudged start and the box side.
    """
    assembly = Assembly.generate("P30", n_rings=6, mean_monomers=16, packing_fraction=0.7, seed=5,
                                 size_polydispersity=0.15)
    rng = np.random.default_rng(2)
    length = 0.93 * assembly.box_length
    positions = assembly.positions * [0.93, 0.93, 0.0]
    positions[:, :2] += rng.normal(scale=0.02, size=(assembly.n_monomers, 2))
    return assembly, positions, length


@pytest.fixture(scope="session")
def jammed_minimum(jammed):
    """The jammed packing minimized (Reference FIRE, |F|_2 < 1e-7): assembly, positions, L."""
    assembly, positions, length = jammed
    result = minimize(assembly, positions, length, platform="Reference")
    assert result.converged
    return assembly, result.positions, length


def affine_step(positions, box_length, alpha):
    """Coordinates remapped x -> alpha x into the box of side alpha L, and that side."""
    out = np.zeros_like(positions)
    out[:, :2] = wrap(positions[:, :2] * alpha, alpha * box_length)
    return out, alpha * box_length


@pytest.fixture(scope="session")
def step():
    """:func:`affine_step`, handed to tests as a fixture."""
    return affine_step
