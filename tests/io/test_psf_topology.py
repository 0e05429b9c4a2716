"""PSF topology: mdtraj reads every atom, residue and bond back, at 1e5 atoms too."""

import mdtraj
import numpy as np
import pytest

from openmm_rings.errors import ParameterError
from openmm_rings.io import load_topology, ring_bonds, write_topology
from openmm_rings.topology import RingTopology


def bond_array(topology):
    """Bonds as index pairs in file order (mdtraj stores each pair lowest index first)."""
    return np.array([[a.index, b.index] for a, b in topology.bonds])


def unordered(bonds):
    return np.sort(bonds, axis=1)


def test_ring_bonds_match_ring_topology(ring_sizes):
    expected = RingTopology(ring_sizes, np.ones(len(ring_sizes))).bonds
    np.testing.assert_array_equal(ring_bonds(ring_sizes), expected)


def test_mdtraj_reads_small_topology(tmp_path, ring_sizes):
    path = tmp_path / "topology.psf"
    write_topology(path, ring_sizes)
    topology = load_topology(path)

    assert topology.n_atoms == ring_sizes.sum()
    assert topology.n_chains == 1
    assert topology.n_residues == len(ring_sizes)
    assert [r.resSeq for r in topology.residues] == list(range(1, len(ring_sizes) + 1))
    assert {r.name for r in topology.residues} == {"RNG"}
    assert [r.n_atoms for r in topology.residues] == ring_sizes.tolist()
    assert {a.name for a in topology.atoms} == {"M"}
    np.testing.assert_array_equal(bond_array(topology), unordered(ring_bonds(ring_sizes)))
    assert path.read_text().startswith("PSF EXT XPLOR\n")


def test_mdtraj_reads_1e5_atoms_and_five_digit_residue_numbers(tmp_path):
    """10,000 rings of 10: residue numbers past the standard layout's 4 digits."""
    ring_sizes = np.full(10_000, 10)
    path = tmp_path / "topology.psf"
    write_topology(path, ring_sizes)
    topology = mdtraj.load_psf(str(path))

    assert topology.n_atoms == 100_000
    assert topology.n_residues == 10_000
    assert topology.n_bonds == 100_000
    residues = list(topology.residues)
    assert residues[-1].resSeq == 10_000 and residues[-1].n_atoms == 10
    assert topology.atom(99_999).residue.index == 9_999
    np.testing.assert_array_equal(bond_array(topology), unordered(ring_bonds(ring_sizes)))


def test_atom_records_use_extended_columns(tmp_path):
    path = tmp_path / "topology.psf"
    write_topology(path, [6] * 2)
    lines = path.read_text().splitlines()
    atoms = lines[lines.index("        12 !NATOM") + 1 :][:12]
    # I10,1X,A8,1X,A8,1X,A8,1X,A8,1X,A6,1X,2G14.6,I8
    assert atoms[11][:10] == "        12" and atoms[11][11:19] == "RING    "
    assert atoms[11][20:28] == "2       " and atoms[11][29:37] == "RNG     "
    assert atoms[11][38:46] == "M       " and atoms[11][47:53] == "M     "
    assert float(atoms[11][54:68]) == 0.0 and float(atoms[11][68:82]) == 1.0


@pytest.mark.parametrize("sizes", [[], [6, 2], [[6, 6]], [6.0, 7.0]])
def test_bad_ring_sizes_are_refused(tmp_path, sizes):
    with pytest.raises(ParameterError):
        write_topology(tmp_path / "t.psf", sizes)
    assert not (tmp_path / "t.psf").exists()
