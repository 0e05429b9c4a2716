"""Checkpoints: bit-exact round trip, and an interrupted save leaves the previous one."""

import json
import zipfile

import numpy as np
import pytest

from openmm_rings.io import (
    atomic,
    atomic_write_csv,
    atomic_write_text,
    load_checkpoint,
    save_checkpoint,
)
from openmm_rings.io.checkpoint import METADATA_KEY


def state(seed):
    rng = np.random.default_rng(seed)
    positions = np.column_stack([rng.uniform(0, 50, size=(64, 2)), np.zeros(64)])
    positions[0, 0] = np.nextafter(50.0, 0.0)  # last double below L
    positions[1, 0] = 5e-324  # smallest subnormal
    arrays = {
        "positions": positions,
        "box_length": np.float64(50.0 - seed * 1e-3),
        "ring_sizes": np.arange(6, 14, dtype=np.int64),
        "converged": np.array([True, False]),
    }
    metadata = {"step": seed, "cycle": 2, "leg": "compress", "n_frames": 7, "tolerance": 1e-7}
    return arrays, metadata


def assert_same_state(loaded, expected):
    arrays, metadata = loaded
    assert arrays.keys() == expected[0].keys()
    for name, value in expected[0].items():
        value = np.asarray(value)
        assert arrays[name].dtype == value.dtype and arrays[name].shape == value.shape
        assert arrays[name].tobytes() == value.tobytes(), name
    assert metadata == expected[1]


def test_round_trip_is_bit_exact(tmp_path):
    expected = state(1)
    save_checkpoint(tmp_path / "checkpoint.npz", *expected)
    assert_same_state(load_checkpoint(tmp_path / "checkpoint.npz"), expected)
    # readable by numpy alone, without pickle
    with np.load(tmp_path / "checkpoint.npz", allow_pickle=False) as archive:
        assert json.loads(str(archive[METADATA_KEY])) == expected[1]


def test_save_replaces_previous_checkpoint(tmp_path):
    save_checkpoint(tmp_path / "checkpoint.npz", *state(1))
    save_checkpoint(tmp_path / "checkpoint.npz", *state(2))
    assert_same_state(load_checkpoint(tmp_path / "checkpoint.npz"), state(2))
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.npz"]


def test_failure_mid_write_keeps_previous_checkpoint(tmp_path, monkeypatch):
    path = tmp_path / "checkpoint.npz"
    save_checkpoint(path, *state(1))
    write_array = np.lib.format.write_array
    calls = []

    def fail_on_second_array(member, array, **kwargs):
        calls.append(array.shape)
        if len(calls) == 2:
            member.write(b"\x93NUMPY partial")
            raise OSError("No space left on device")
        write_array(member, array, **kwargs)

    monkeypatch.setattr(np.lib.format, "write_array", fail_on_second_array)
    with pytest.raises(OSError, match="No space left"):
        save_checkpoint(path, *state(2))
    monkeypatch.undo()

    assert len(calls) == 2
    assert_same_state(load_checkpoint(path), state(1))
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.npz"]


def test_failure_at_rename_keeps_previous_checkpoint(tmp_path, monkeypatch):
    path = tmp_path / "checkpoint.npz"
    save_checkpoint(path, *state(1))

    def interrupted(source, target):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(path, *state(2))
    monkeypatch.undo()

    assert_same_state(load_checkpoint(path), state(1))
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.npz"]


def test_unserialisable_metadata_keeps_previous_checkpoint(tmp_path):
    path = tmp_path / "checkpoint.npz"
    save_checkpoint(path, *state(1))
    with pytest.raises(TypeError):
        save_checkpoint(path, state(2)[0], {"rng": object()})
    assert_same_state(load_checkpoint(path), state(1))
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.npz"]


@pytest.mark.parametrize(
    "arrays", [{METADATA_KEY: np.zeros(1)}, {"": np.zeros(1)}, {"x": np.array([{}, None])}]
)
def test_bad_arrays_are_refused(tmp_path, arrays):
    with pytest.raises(ValueError):
        save_checkpoint(tmp_path / "checkpoint.npz", arrays, {})
    assert list(tmp_path.iterdir()) == []


def test_array_names_that_numpy_savez_reserves_are_kept(tmp_path):
    arrays = {"file": np.arange(3), "allow_pickle": np.ones(2)}
    save_checkpoint(tmp_path / "checkpoint.npz", arrays, {})
    loaded, _ = load_checkpoint(tmp_path / "checkpoint.npz")
    np.testing.assert_array_equal(loaded["file"], arrays["file"])
    assert zipfile.is_zipfile(tmp_path / "checkpoint.npz")


def test_atomic_write_text(tmp_path, monkeypatch):
    path = tmp_path / "protocol.resolved.yaml"
    atomic_write_text(path, "legs: []\n")
    atomic_write_text(path, "legs: [compress]\n")
    assert path.read_text() == "legs: [compress]\n"

    monkeypatch.setattr(atomic.os, "replace", lambda source, target: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        atomic_write_text(path, "legs: [broken]\n")
    assert path.read_text() == "legs: [compress]\n"
    assert [p.name for p in tmp_path.iterdir()] == ["protocol.resolved.yaml"]


def test_atomic_write_csv(tmp_path, monkeypatch):
    path = tmp_path / "table.csv"
    atomic_write_csv(path, [{"run": "a", "rho": 0.1}, {"run": "b", "rho": 0.2}])
    assert path.read_bytes() == b"run,rho\r\na,0.1\r\nb,0.2\r\n"  # csv's default dialect
    atomic_write_csv(path, [{"run": "c"}], fieldnames=["run", "rho"])
    assert path.read_bytes() == b"run,rho\r\nc,\r\n"
    with pytest.raises(ValueError, match="no rows and no fieldnames"):
        atomic_write_csv(path, [])
    monkeypatch.setattr(atomic.os, "replace", lambda source, target: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        atomic_write_csv(path, [{"run": "d"}])
    assert path.read_bytes() == b"run,rho\r\nc,\r\n"
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]
