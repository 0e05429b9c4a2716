"""GSD viewer trajectory: OVITO opens it with frames, box, bonds, z = 0; resume truncates."""

import numpy as np
import pytest

from openmm_rings.io import GsdWriter, read_gsd_frames, ring_bonds

ovito_io = pytest.importorskip("ovito.io", reason="OVITO's Python module (pip install ovito)")


def write_all(path, ring_sizes, frames):
    with GsdWriter(path, ring_sizes) as writer:
        for frame in frames:
            writer.write(frame["positions"], frame["box_length"], frame["time"], **frame["scalars"])
        writer.sync()
        return writer.n_frames


def periodic_difference(a, b, box_length):
    d = a - b
    return d - box_length * np.round(d / box_length)


def test_ovito_reads_frames_box_bonds_and_flat_z(tmp_path, ring_sizes, frames):
    path = tmp_path / "trajectory.gsd"
    assert write_all(path, ring_sizes, frames) == len(frames)

    pipeline = ovito_io.import_file(str(path))
    assert pipeline.num_frames == len(frames)
    bonds = ring_bonds(ring_sizes)
    for k, frame in enumerate(frames):
        data = pipeline.compute(k)
        L = frame["box_length"]
        # Reduced units (no factor 10), a square 2-D cell centred on the origin.
        assert data.cell.is2D
        np.testing.assert_allclose(data.cell[:2, :2], L * np.eye(2), rtol=1e-6)
        np.testing.assert_allclose(data.cell[:2, 3], [-L / 2, -L / 2], rtol=1e-6)
        positions = np.asarray(data.particles.positions)
        assert positions.shape == (ring_sizes.sum(), 3)
        assert np.all(positions[:, 2] == 0.0)
        assert np.all(np.abs(positions[:, :2]) <= L / 2 * (1 + 1e-6))
        # The NetCDF frame's positions, wrapped into [0, L), shifted by -L/2.
        d = periodic_difference(positions[:, :2] + L / 2, frame["positions"][:, :2], L)
        np.testing.assert_allclose(d, 0.0, atol=1e-5 * L)  # float32, as the schema stores
        topology = np.asarray(data.particles.bonds.topology)
        assert data.particles.bonds.count == len(bonds) == ring_sizes.sum()
        np.testing.assert_array_equal(np.sort(topology, axis=1), np.sort(bonds, axis=1))
        types = np.asarray(data.particles.particle_types)
        np.testing.assert_array_equal(types, np.repeat(np.arange(len(ring_sizes)), ring_sizes))
        assert data.attributes["openmm_rings/step"] == frame["scalars"]["step"]
        assert data.attributes["openmm_rings/box_length"] == L  # float64: exact
        assert data.attributes["Timestep"] == frame["time"]


def test_bond_lengths_in_ovito_are_reduced(tmp_path):
    """A square ring of side 0.96 sigma: OVITO measures 0.96, not 9.6 (angstrom)."""
    from ovito.modifiers import ComputePropertyModifier

    square = np.array([[1.0, 1.0, 0], [1.96, 1.0, 0], [1.96, 1.96, 0], [1.0, 1.96, 0]])
    path = tmp_path / "square.gsd"
    with GsdWriter(path, [4]) as writer:
        writer.write(square, 10.0, 0)
    pipeline = ovito_io.import_file(str(path))
    pipeline.modifiers.append(
        ComputePropertyModifier(
            operate_on="bonds", output_property="Length", expressions=["BondLength"]
        )
    )
    np.testing.assert_allclose(pipeline.compute().particles.bonds["Length"], 0.96, rtol=1e-6)


def test_resume_truncates_to_the_checkpoint_and_appends(tmp_path, ring_sizes, frames):
    path = tmp_path / "trajectory.gsd"
    write_all(path, ring_sizes, frames)
    with GsdWriter.resume(path, 4, ring_sizes) as writer:
        assert writer.n_frames == 4
        last = frames[-1]
        writer.write(last["positions"], last["box_length"], 99, **last["scalars"])
        writer.sync()
    read = read_gsd_frames(path)
    assert list(read["timestep"]) == [0, 1, 2, 3, 99]
    np.testing.assert_array_equal(read["box_length"][:4], [f["box_length"] for f in frames[:4]])
    assert read["box_length"][4] == last["box_length"]
    assert ovito_io.import_file(str(path)).num_frames == 5
    with pytest.raises(ValueError, match="holds 5 frames"):
        GsdWriter.resume(path, 6, ring_sizes)
    with pytest.raises(ValueError, match="another system"):
        GsdWriter.resume(path, 5, [4, 4])


def test_writer_refuses_bad_input(tmp_path, ring_sizes, frames):
    path = tmp_path / "trajectory.gsd"
    with GsdWriter(path, ring_sizes) as writer:
        with pytest.raises(ValueError, match="shape"):
            writer.write(np.zeros((3, 3)), 10.0, 0)
        with pytest.raises(ValueError, match="box_length"):
            writer.write(frames[0]["positions"], -1.0, 0)
    with pytest.raises(FileExistsError):
        GsdWriter(path, ring_sizes)
