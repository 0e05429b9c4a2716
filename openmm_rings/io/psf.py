"""The topology file ``topology.psf``: rings as residues, with every bond.

PDB cannot carry a 1e5-monomer topology with its bonds (atom serials wrap at 99,999,
CONECT records hold five-digit serials), so the run directory holds a CHARMM/X-PLOR
PSF in the extended (``EXT``) layout, which mdtraj reads together with the
trajectory (``mdtraj.load("trajectory.nc", top="topology.psf")``); VMD and
MDAnalysis read PSF EXT too (not tested here).

Layout: header ``PSF EXT XPLOR``; one segment ``RING``; one residue per ring (name
``RNG``, number = ring index + 1); one atom per monomer (name ``M``, type ``M``,
charge 0, mass 1.0); the ``NBOND`` section lists the bonds (k, k + 1) within each
ring and (last, first), in monomer order; empty angle, dihedral and improper
sections follow. The extended layout (CHARMM's
``(I10,1X,A8,1X,A8,1X,A8,1X,A8,1X,A6,1X,2G14.6,I8)`` atom records, ``I10`` indices)
holds up to 99,999,999 rings and 9,999,999,999 monomers in its fixed columns; the
standard layout's four-character residue number overflows at 10,000 rings.

mdtraj's reader splits records on whitespace, so it reads either layout (measured
with mdtraj 1.11 up to 7.2e5 atoms and 1.2e5 residues: every residue number and bond
exact); it assigns each atom the element whose mass is nearest (hydrogen, for mass
1.0), and that per-atom search makes loading slow: 5 s for 1e5 atoms, measured on
a shared 2-core machine.
"""

import mdtraj
import numpy as np

from openmm_rings.errors import ParameterError
from openmm_rings.io.atomic import atomic_write_text

SEGMENT = "RING"
RESIDUE_NAME = "RNG"
ATOM_NAME = "M"
ATOM_TYPE = "M"
MASS = 1.0
"""Monomer mass written to the file (reduced units; 1 amu in OpenMM's units)."""

_ATOM_RECORD = "{:10d} {:<8s} {:<8d} {:<8s} {:<8s} {:<6s} {:14.6f}{:14.4f}{:8d}"
_COUNT = "{:10d}"
_INDICES_PER_LINE = 8  # NBOND: four pairs of I10 per line


def ring_bonds(ring_sizes):
    """Bonds of closed rings of consecutive monomers: (k, k + 1) and (last, first).

    Parameters
    ----------
    ring_sizes : array-like of int, shape (n_rings,)

    Returns
    -------
    ndarray of int64, shape (N, 2)
        One bond per monomer k = 0 .. N - 1, as (k, next monomer of its ring); the
        same as :attr:`openmm_rings.topology.RingTopology.bonds`.
    """
    sizes = np.asarray(ring_sizes, dtype=np.int64)
    first = np.repeat(np.cumsum(sizes) - sizes, sizes)
    size = np.repeat(sizes, sizes)
    monomer = np.arange(int(sizes.sum()), dtype=np.int64)
    return np.column_stack([monomer, first + (monomer - first + 1) % size])


def write_topology(path, ring_sizes, title="openmm-rings ring assembly"):
    """Write the PSF topology of an assembly of rings.

    Parameters
    ----------
    path : path-like
        The file (conventionally ``topology.psf``); created or replaced atomically.
    ring_sizes : array-like of int, shape (n_rings,)
        Monomers per ring (each >= 3), in the order the monomers are stored.
    title : str
        One line recorded in the ``NTITLE`` section.
    """
    sizes = np.asarray(ring_sizes)
    if sizes.ndim != 1 or len(sizes) == 0 or not np.issubdtype(sizes.dtype, np.integer):
        raise ParameterError("ring_sizes", "must be a non-empty 1-D array of integers")
    if sizes.min() < 3:
        raise ParameterError("ring_sizes", f"a closed ring needs >= 3 monomers, got {sizes.min()}")
    if "\n" in title:
        raise ValueError("title must be one line")
    n_atoms = int(sizes.sum())
    residue = np.repeat(np.arange(1, len(sizes) + 1), sizes)
    atoms = [
        _ATOM_RECORD.format(
            serial, SEGMENT, resid, RESIDUE_NAME, ATOM_NAME, ATOM_TYPE, 0.0, MASS, 0
        )
        for serial, resid in enumerate(residue.tolist(), start=1)
    ]
    indices = (ring_bonds(sizes) + 1).ravel().tolist()
    bond_lines = [
        "".join(_COUNT.format(i) for i in indices[start : start + _INDICES_PER_LINE])
        for start in range(0, len(indices), _INDICES_PER_LINE)
    ]
    sections = [
        "PSF EXT XPLOR",
        "",
        _COUNT.format(1) + " !NTITLE",
        f"* {title}",
        "",
        _COUNT.format(n_atoms) + " !NATOM",
        *atoms,
        "",
        _COUNT.format(n_atoms) + " !NBOND: bonds",
        *bond_lines,
        "",
        _COUNT.format(0) + " !NTHETA: angles",
        "",
        _COUNT.format(0) + " !NPHI: dihedrals",
        "",
        _COUNT.format(0) + " !NIMPHI: impropers",
        "",
    ]
    atomic_write_text(path, "\n".join(sections) + "\n", encoding="ascii")


def load_topology(path):
    """Read a topology written by :func:`write_topology` with mdtraj.

    Parameters
    ----------
    path : path-like

    Returns
    -------
    mdtraj.Topology
        One chain, one residue per ring (``resSeq`` = ring index + 1), one atom per
        monomer, all bonds. mdtraj's PSF reader takes seconds per 1e5 atoms.
    """
    return mdtraj.load_psf(str(path))
