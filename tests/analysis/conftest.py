"""Tiny ring assemblies with known geometry and topology for the analysis tests.

Builders are handed to tests through the ``build`` fixture (not imported from this
file), so the tests do not depend on how pytest puts test folders on ``sys.path``.
"""

from types import SimpleNamespace
from typing import NamedTuple

import numpy as np
import pytest

BOND = 0.97
RING_SIZE = 24
COLUMNS = 7
ROWS = 8
SPACING = 12.0  # lattice constant along x; the box is COLUMNS * SPACING on a side


class Assembly(NamedTuple):
    """One frame built by the fixtures."""

    positions: np.ndarray  # (N, 3), z = 0, wrapped into [0, L)
    ring_index: np.ndarray  # (N,)
    box_length: float
    centers: np.ndarray  # (n_rings, 2) the centres the rings were built around


def circumradius(n_monomers, bond=BOND):
    """Circumradius of a regular polygon of ``n_monomers`` sides of length ``bond``."""
    return bond / (2.0 * np.sin(np.pi / n_monomers))


def polygon(n_monomers, center, phase=0.0, bond=BOND):
    """(n, 2) vertices of a regular polygon, counter-clockwise from angle ``phase``."""
    angles = phase + 2.0 * np.pi * np.arange(n_monomers) / n_monomers
    radius = circumradius(n_monomers, bond)
    return np.asarray(center) + radius * np.column_stack((np.cos(angles), np.sin(angles)))


def assemble(rings, box_length, centers):
    """Stack rings (list of (n_i, 2) arrays) into a wrapped (N, 3) frame."""
    xy = np.mod(np.concatenate(rings), box_length)
    positions = np.column_stack((xy, np.zeros(xy.shape[0])))
    ring_index = np.repeat(np.arange(len(rings)), [len(ring) for ring in rings])
    return Assembly(positions, ring_index, float(box_length), np.asarray(centers, dtype=float))


def lattice_centers(offset=(0.0, 0.0)):
    """Sites of a triangular lattice, COLUMNS x ROWS, in a square periodic box.

    Rows are L / ROWS apart instead of sqrt(3) / 2 * SPACING: a 1 % uniaxial strain
    that makes the lattice exactly periodic in the square box (ROWS is even).
    """
    box_length = COLUMNS * SPACING
    row_step = box_length / ROWS
    sites = [
        ((column + 0.5 * (row % 2)) * SPACING, row * row_step)
        for row in range(ROWS)
        for column in range(COLUMNS)
    ]
    return np.asarray(sites) + np.asarray(offset), box_length


def site(column, row):
    """Ring id of the lattice site (column, row)."""
    return row * COLUMNS + column


@pytest.fixture
def build():
    """Ring builders: ``polygon``, ``circumradius``, ``assemble``, ``lattice_centers``."""
    return SimpleNamespace(
        polygon=polygon,
        circumradius=circumradius,
        assemble=assemble,
        lattice_centers=lattice_centers,
        bond=BOND,
    )


@pytest.fixture
def triangular_lattice():
    """Circular 24-monomer rings on a triangular lattice; many straddle the boundary."""
    centers, box_length = lattice_centers(offset=(0.3, 0.2))
    rings = [polygon(RING_SIZE, center, phase=0.1) for center in centers]
    return assemble(rings, box_length, centers)


@pytest.fixture
def dislocation_dipole():
    """The lattice with one T1 flip: a dislocation dipole of two 5-7 pairs.

    Rings A and B (neighbours along x) are pushed apart and their two common
    neighbours C (above) and D (below) pulled together until C and D touch through
    the A-B gap: A and B lose a neighbour (z = 5), C and D gain one (z = 7). A single
    5-7 pair (defect content 1) cannot be built in a periodic box: the Burgers vectors
    of all dislocations in a periodic crystal sum to zero, so they come in pairs.

    Returns
    -------
    assembly : Assembly
    defects : dict
        ``{"A": id, "B": id, "C": id, "D": id}``.
    """
    centers, box_length = lattice_centers(offset=(0.3, 0.2))
    ids = {"A": site(3, 4), "B": site(4, 4), "C": site(3, 5), "D": site(3, 3)}
    push = 0.25 * SPACING
    centers[ids["A"]] += (-push, 0.0)
    centers[ids["B"]] += (push, 0.0)
    centers[ids["C"]] += (0.0, -push)
    centers[ids["D"]] += (0.0, push)
    rings = [polygon(RING_SIZE, center, phase=0.1) for center in centers]
    return assemble(rings, box_length, centers), ids


@pytest.fixture
def disordered_packing():
    """A disordered packing with defects whose ring-ring boundaries are all long.

    Lattice sites displaced by up to 3 sigma, ring sizes 16-32, random orientations.
    With this seed the exact monomer Voronoi has 4 rings of z = 5 and 4 of z = 7.
    """
    rng = np.random.default_rng(0)
    centers, box_length = lattice_centers()
    centers = centers + rng.uniform(-3.0, 3.0, centers.shape)
    sizes = rng.integers(16, 33, centers.shape[0])
    phases = rng.uniform(0.0, 2.0 * np.pi, centers.shape[0])
    rings = [
        polygon(size, center, phase)
        for size, center, phase in zip(sizes, centers, phases, strict=True)
    ]
    return assemble(rings, box_length, centers)
