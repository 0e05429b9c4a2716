"""Observables table: bit-exact values, key checks, resume after a kill mid-line."""

import numpy as np
import pytest

from openmm_rings.io import ObservablesWriter, read_observables

COLUMNS = ("step", "cycle", "box_length", "pressure", "force_norm", "converged")


def rows(n, seed=5):
    rng = np.random.default_rng(seed)
    return [
        {
            "step": k,
            "cycle": np.int64(k // 4),
            "box_length": 100.0 * (1 - 1e-4) ** k,
            "pressure": rng.normal() * 10.0 ** rng.integers(-300, 300),
            "force_norm": np.float64(rng.uniform()) * 1e-7,
            "converged": bool(k % 3),
        }
        for k in range(n)
    ]


def write_rows(path, table):
    with ObservablesWriter(path, COLUMNS) as writer:
        for row in table:
            writer.append(row)


def test_values_round_trip_bit_for_bit(tmp_path):
    table = rows(20)
    table[0]["pressure"] = 0.1 + 0.2
    table[1]["pressure"] = -0.0
    table[2]["pressure"] = float("inf")
    table[3]["pressure"] = 5e-324
    table[4]["pressure"] = np.float32(0.1)
    write_rows(tmp_path / "observables.csv", table)
    data = read_observables(tmp_path / "observables.csv")

    assert list(data) == list(COLUMNS)
    assert data["step"].dtype == np.int64 and data["cycle"].dtype == np.int64
    assert data["converged"].dtype == bool
    for name in ("box_length", "pressure", "force_norm"):
        assert data[name].dtype == np.float64
        expected = np.array([float(row[name]) for row in table])
        # bit-for-bit: compare the 64-bit patterns (also separates -0.0 from 0.0)
        np.testing.assert_array_equal(data[name].view(np.int64), expected.view(np.int64))
    np.testing.assert_array_equal(data["converged"], [row["converged"] for row in table])
    np.testing.assert_array_equal(data["step"], np.arange(20))


def test_nan_round_trips(tmp_path):
    write_rows(tmp_path / "o.csv", [dict(rows(1)[0], pressure=float("nan"))])
    assert np.isnan(read_observables(tmp_path / "o.csv")["pressure"][0])


def test_append_names_missing_and_unexpected_keys(tmp_path):
    with ObservablesWriter(tmp_path / "o.csv", COLUMNS) as writer:
        row = dict(rows(1)[0], energy=1.0)
        del row["cycle"]
        with pytest.raises(
            ValueError, match=r"missing columns \['cycle'\], unexpected \['energy'\]"
        ):
            writer.append(row)
        with pytest.raises(TypeError, match="'pressure'"):
            writer.append(dict(rows(1)[0], pressure="high"))
        assert writer.n_rows == 0
    assert (tmp_path / "o.csv").read_text() == ",".join(COLUMNS) + "\n"


def test_flush_and_sync_reports_rows_and_size(tmp_path):
    path = tmp_path / "o.csv"
    with ObservablesWriter(path, COLUMNS) as writer:
        for row in rows(7):
            writer.append(row)
        n_rows, offset = writer.flush_and_sync()
        assert n_rows == 7
        assert offset == path.stat().st_size
        assert path.read_bytes().count(b"\n") == 8


@pytest.mark.parametrize(
    "tail",
    [b"", b"12,3,99.5,0.25", b"12,3,99.5,0.25,1e-08,True\n13,3,9", b"12,3,99.5,0.25,1e-08,True\n"],
    ids=["clean", "half-line", "row-and-half-line", "extra-row"],
)
def test_resume_after_kill_gives_uninterrupted_content(tmp_path, tail):
    table = rows(10)
    write_rows(tmp_path / "reference.csv", table)

    path = tmp_path / "resumed.csv"
    write_rows(path, table[:6])
    with open(path, "ab") as handle:  # what a kill -9 in mid-write leaves behind
        handle.write(tail)
    with ObservablesWriter.resume(path, COLUMNS, 6) as writer:
        assert writer.n_rows == 6
        for row in table[6:]:
            writer.append(row)

    assert path.read_bytes() == (tmp_path / "reference.csv").read_bytes()


def test_resume_to_header_only(tmp_path):
    path = tmp_path / "o.csv"
    write_rows(path, rows(3))
    with ObservablesWriter.resume(path, COLUMNS, 0) as writer:
        assert writer.n_rows == 0
    assert path.read_text() == ",".join(COLUMNS) + "\n"
    assert all(len(values) == 0 for values in read_observables(path).values())


def test_resume_refuses_short_file_and_wrong_header(tmp_path):
    path = tmp_path / "o.csv"
    write_rows(path, rows(3))
    with open(path, "ab") as handle:
        handle.write(b"3,0,1.0")
    with pytest.raises(ValueError, match="fewer than 4 complete rows"):
        ObservablesWriter.resume(path, COLUMNS, 4)
    with pytest.raises(ValueError, match="does not match"):
        ObservablesWriter.resume(path, COLUMNS[:-1], 3)


def test_read_ignores_half_written_last_line(tmp_path):
    path = tmp_path / "o.csv"
    write_rows(path, rows(3))
    with open(path, "ab") as handle:
        handle.write(b"3,0,1.0")
    assert len(read_observables(path)["step"]) == 3


def test_read_first_rows_skips_a_damaged_tail(tmp_path):
    """n_rows reads the rows a checkpoint counts; what follows them is not parsed."""
    path = tmp_path / "o.csv"
    write_rows(path, rows(5))
    with open(path, "ab") as handle:
        handle.write(b"5,1\n")
    first = read_observables(path, 3)
    assert first["step"].tolist() == [0, 1, 2]
    assert first["pressure"].tolist() == read_observables(path, 5)["pressure"][:3].tolist()
    with pytest.raises(ValueError, match="line 7"):
        read_observables(path)


@pytest.mark.parametrize("columns", [(), ("a", "a"), ("a,b",), ("a b",), ("",)])
def test_bad_column_names_are_refused(tmp_path, columns):
    with pytest.raises(ValueError):
        ObservablesWriter(tmp_path / "o.csv", columns)
    assert not (tmp_path / "o.csv").exists()


def test_existing_table_is_not_overwritten(tmp_path):
    write_rows(tmp_path / "o.csv", rows(2))
    with pytest.raises(FileExistsError):
        ObservablesWriter(tmp_path / "o.csv", COLUMNS)
    assert len(read_observables(tmp_path / "o.csv")["step"]) == 2
