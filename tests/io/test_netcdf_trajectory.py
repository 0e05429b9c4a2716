"""AMBER NetCDF trajectory: conventions, units, mdtraj round trip, truncate-and-resume."""

import os
import signal
import subprocess
import sys
import textwrap

import mdtraj
import netCDF4
import numpy as np
import pytest

from openmm_rings.io import TrajectoryWriter, read_frames, write_topology
from openmm_rings.system import BOX_HEIGHT


def write_all(path, frames, **kwargs):
    n_atoms = len(frames[0]["positions"])
    with TrajectoryWriter(path, n_atoms, **kwargs) as writer:
        for frame in frames:
            writer.write(frame["positions"], frame["box_length"], frame["time"], **frame["scalars"])
        return writer.n_frames


def periodic_difference(a, b, box_length):
    d = a - b
    return d - box_length * np.round(d / box_length)


def test_mdtraj_loads_trajectory_with_topology(tmp_path, ring_sizes, frames):
    write_topology(tmp_path / "topology.psf", ring_sizes)
    assert write_all(tmp_path / "trajectory.nc", frames) == len(frames)

    trajectory = mdtraj.load(str(tmp_path / "trajectory.nc"), top=str(tmp_path / "topology.psf"))

    assert trajectory.n_frames == len(frames)
    assert trajectory.n_atoms == ring_sizes.sum()
    assert trajectory.topology.n_bonds == ring_sizes.sum()
    assert trajectory.topology.n_residues == len(ring_sizes)
    for xyz, lengths, angles, frame in zip(
        trajectory.xyz,
        trajectory.unitcell_lengths,
        trajectory.unitcell_angles,
        frames,
        strict=True,
    ):
        box_length = frame["box_length"]
        # nm in mdtraj == reduced units; float32 storage: 1e-6 of L.
        d = periodic_difference(xyz.astype(float), frame["positions"], box_length)
        assert np.max(np.abs(d)) < 1e-6 * box_length
        assert np.all((xyz[:, :2] >= 0) & (xyz[:, :2] <= box_length))
        assert np.all(xyz[:, 2] == 0)
        # cell lengths are float64 in the file; mdtraj's nm conversion costs ~1 ulp.
        np.testing.assert_allclose(lengths, [box_length, box_length, BOX_HEIGHT], rtol=1e-6)
        np.testing.assert_array_equal(angles, 90.0)
    np.testing.assert_array_equal(trajectory.time, [frame["time"] for frame in frames])


def test_file_follows_amber_conventions(tmp_path, frames):
    write_all(tmp_path / "trajectory.nc", frames, title="unit test")
    with netCDF4.Dataset(tmp_path / "trajectory.nc") as dataset:
        assert dataset.data_model == "NETCDF3_64BIT_OFFSET"
        assert dataset.Conventions == "AMBER"
        assert dataset.ConventionVersion == "1.0"
        assert dataset.program == "openmm-rings"
        assert dataset.title == "unit test"
        assert {"programVersion", "application"} <= set(dataset.ncattrs())
        assert dataset.dimensions["frame"].isunlimited()
        sizes = {name: len(dim) for name, dim in dataset.dimensions.items()}
        assert sizes == {
            "frame": len(frames),
            "spatial": 3,
            "atom": len(frames[0]["positions"]),
            "cell_spatial": 3,
            "cell_angular": 3,
            "label": 5,
        }
        v = dataset.variables
        assert [c.decode() for c in v["spatial"][:]] == ["x", "y", "z"]
        assert [c.decode() for c in v["cell_spatial"][:]] == ["a", "b", "c"]
        angular = ["".join(c.decode() for c in row).strip() for row in v["cell_angular"][:]]
        assert angular == ["alpha", "beta", "gamma"]
        expected = {
            "time": ("f4", ("frame",), "picosecond"),
            "coordinates": ("f4", ("frame", "atom", "spatial"), "angstrom"),
            "cell_lengths": ("f8", ("frame", "cell_spatial"), "angstrom"),
            "cell_angles": ("f8", ("frame", "cell_angular"), "degree"),
        }
        for name, (dtype, dimensions, units) in expected.items():
            assert v[name].dtype == np.dtype(dtype)
            assert v[name].dimensions == dimensions
            assert v[name].units == units
        # angstrom = 10 x reduced
        np.testing.assert_array_equal(
            v["cell_lengths"][0], 10.0 * np.array([frames[0]["box_length"]] * 2 + [BOX_HEIGHT])
        )


def test_extra_variables_read_back_exactly(tmp_path, frames):
    write_all(tmp_path / "trajectory.nc", frames)
    data = read_frames(tmp_path / "trajectory.nc")

    assert set(data) == {
        "coordinates",
        "time",
        "box_length",
        "density",
        "step",
        "cycle",
        "pressure",
    }
    assert data["step"].dtype == np.int32 and data["cycle"].dtype == np.int32
    assert data["coordinates"].dtype == np.float64
    np.testing.assert_array_equal(data["box_length"], [f["box_length"] for f in frames])
    for name in ("density", "step", "cycle", "pressure"):
        np.testing.assert_array_equal(data[name], [f["scalars"][name] for f in frames])
    for positions, frame in zip(data["coordinates"], frames, strict=True):
        d = periodic_difference(positions, frame["positions"], frame["box_length"])
        assert np.max(np.abs(d)) < 1e-6 * frame["box_length"]


def test_caller_named_extra_variables(tmp_path, frames):
    n_atoms = len(frames[0]["positions"])
    with TrajectoryWriter(tmp_path / "t.nc", n_atoms, extra=("energy", "converged")) as writer:
        writer.write(frames[0]["positions"], 5.0, 0, energy=-1.25, converged=1.0)
    data = read_frames(tmp_path / "t.nc")
    assert data["energy"].tolist() == [-1.25] and data["energy"].dtype == np.float64
    assert data["converged"].tolist() == [1.0]


@pytest.mark.parametrize("n_extra", [0, 2])
def test_resume_gives_the_uninterrupted_file(tmp_path, frames, n_extra):
    """Frames past the checkpoint are cut and rewritten; the file ends byte-identical."""
    write_all(tmp_path / "reference.nc", frames)

    n_kept = 3
    path = tmp_path / "resumed.nc"
    junk = [dict(frames[-1], box_length=3.0, time=99)] * n_extra
    write_all(path, frames[:n_kept] + junk)
    with TrajectoryWriter.resume(path, n_kept) as writer:
        assert writer.n_frames == n_kept
        assert writer.extra == ("density", "step", "cycle", "pressure")
        for frame in frames[n_kept:]:
            writer.write(frame["positions"], frame["box_length"], frame["time"], **frame["scalars"])

    resumed, reference = read_frames(path), read_frames(tmp_path / "reference.nc")
    assert resumed.keys() == reference.keys()
    for name in reference:
        np.testing.assert_array_equal(resumed[name], reference[name], err_msg=name)
    assert path.read_bytes() == (tmp_path / "reference.nc").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["reference.nc", "resumed.nc"]


def test_resume_after_kill_9(tmp_path, frames):
    """A writer killed with SIGKILL after a sync resumes to the uninterrupted file."""
    write_all(tmp_path / "reference.nc", frames)
    np.savez(tmp_path / "frames.npz", positions=[f["positions"] for f in frames])
    script = textwrap.dedent(
        f"""
        import os, signal
        import numpy as np
        from openmm_rings.io import TrajectoryWriter
        frames = {[(f["box_length"], f["time"], f["scalars"]) for f in frames]!r}
        positions = np.load({str(tmp_path / "frames.npz")!r})["positions"]
        writer = TrajectoryWriter({str(tmp_path / "killed.nc")!r}, positions.shape[1])
        for k, (box_length, time, scalars) in enumerate(frames):
            writer.write(positions[k], box_length, time, **scalars)
            if k == 2:
                writer.sync()
        os.kill(os.getpid(), signal.SIGKILL)
        """
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=60)
    assert result.returncode == -signal.SIGKILL, result.stderr.decode()

    with TrajectoryWriter.resume(tmp_path / "killed.nc", 3) as writer:
        for frame in frames[3:]:
            writer.write(frame["positions"], frame["box_length"], frame["time"], **frame["scalars"])
    assert (tmp_path / "killed.nc").read_bytes() == (tmp_path / "reference.nc").read_bytes()


def test_resume_rejects_missing_frames(tmp_path, frames):
    write_all(tmp_path / "t.nc", frames[:2])
    with pytest.raises(ValueError, match="holds 2 frames"):
        TrajectoryWriter.resume(tmp_path / "t.nc", 3)


def test_resume_rejects_foreign_file(tmp_path):
    with netCDF4.Dataset(tmp_path / "other.nc", "w", format="NETCDF3_64BIT_OFFSET") as dataset:
        dataset.createDimension("frame", None)
    with pytest.raises(ValueError, match="not an openmm-rings trajectory"):
        TrajectoryWriter.resume(tmp_path / "other.nc", 0)


def test_write_names_missing_and_unexpected_scalars(tmp_path, frames):
    frame = frames[0]
    with TrajectoryWriter(tmp_path / "t.nc", len(frame["positions"])) as writer:
        scalars = dict(frame["scalars"], energy=1.0)
        del scalars["cycle"]
        with pytest.raises(
            ValueError, match=r"missing scalars \['cycle'\], unexpected \['energy'\]"
        ):
            writer.write(frame["positions"], frame["box_length"], 0, **scalars)
        with pytest.raises(ValueError, match="not representable as int32"):
            writer.write(frame["positions"], 1.0, 0, **dict(frame["scalars"], step=2.5))
        with pytest.raises(ValueError, match="NaN"):
            writer.write(frame["positions"] * np.nan, 1.0, 0, **frame["scalars"])
        assert writer.n_frames == 0


def test_existing_file_is_not_overwritten(tmp_path, frames):
    write_all(tmp_path / "t.nc", frames[:1])
    with pytest.raises(FileExistsError):
        TrajectoryWriter(tmp_path / "t.nc", len(frames[0]["positions"]))
    assert write_all(tmp_path / "t.nc", frames[:2], overwrite=True) == 2


def test_reserved_extra_names_are_refused(tmp_path):
    with pytest.raises(ValueError, match="reserved"):
        TrajectoryWriter(tmp_path / "t.nc", 4, extra=("density", "box_length"))
    assert not os.path.exists(tmp_path / "t.nc")


def test_precise_frames_round_trip_exactly(tmp_path):
    rng = np.random.default_rng(8)
    length = 17.3
    frames = [rng.uniform(0, length, size=(20, 3)) * [1, 1, 0] for _ in range(3)]
    path = tmp_path / "precise.nc"
    with TrajectoryWriter(path, 20, extra=(), precise=True) as writer:
        for k, positions in enumerate(frames):
            writer.write(positions, length, time=k)
        writer.sync()
    with TrajectoryWriter.resume(path, 2) as writer:
        assert writer.precise
        writer.write(frames[2], length, time=2)
    data = read_frames(path)
    np.testing.assert_array_equal(data["positions"], np.array(frames))
    assert np.abs(data["coordinates"] - np.array(frames)).max() < 1e-6 * length
