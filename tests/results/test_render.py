"""The render command: frame specs, snapshots, movies."""

import argparse
import sys
from pathlib import Path

import numpy as np
import pytest

from openmm_rings.errors import ParameterError
from openmm_rings.results import RunDirectory, parse_frames, render
from openmm_rings.results.commands import add_render_parser
from openmm_rings.results.plots import ring_outlines


@pytest.fixture(scope="module")
def run(cyclic_run):
    return RunDirectory(cyclic_run)


def run_cli(*argv):
    root = argparse.ArgumentParser(prog="openmm-rings")
    add_render_parser(root.add_subparsers(dest="command", required=True))
    args = root.parse_args([str(a) for a in argv])
    return args.handler(args)


def test_frame_specs(run):
    frames = list(run.frames["frame"])
    assert parse_frames("0,5,-1", run) == [frames[0], frames[5], frames[-1]]
    assert parse_frames("all", run) == frames
    assert parse_frames("every:10", run) == frames[::10]
    assert parse_frames("turning", run) == list(run.turning_frames())
    assert parse_frames(" 3, 3 ,0", run) == [frames[3], frames[0]]  # repeats dropped


@pytest.mark.parametrize("spec", ["", "first", "every:0", "every:", "1.5", "999", "-999", "0,,1"])
def test_bad_frame_specs_name_frames(run, spec):
    with pytest.raises(ParameterError) as err:
        parse_frames(spec, run)
    assert err.value.field == "--frames"


def test_render_writes_the_requested_snapshots(run, tmp_path):
    written = render(run, "0,-1", out=tmp_path)
    frames = run.frames["frame"]
    assert [path.name for path in written] == [f"frame_{frames[0]:05d}.png",
                                               f"frame_{frames[-1]:05d}.png"]  # fmt: skip
    for path in written:
        assert path.read_bytes().startswith(b"\x89PNG") and path.stat().st_size > 10_000


def test_render_cli_by_coordination(cyclic_run, tmp_path, capsys):
    assert run_cli("render", cyclic_run, "--frames", "turning", "--color", "coordination",
                   "--out", tmp_path, "--grid", 120) == 0  # fmt: skip
    printed = capsys.readouterr().out.split()
    assert len(printed) == 8 and all(Path(p).parent == tmp_path for p in printed)
    assert len(list(tmp_path.glob("frame_*.png"))) == 8


def test_bad_frames_through_the_cli(cyclic_run):
    with pytest.raises(ParameterError) as err:
        run_cli("render", cyclic_run, "--frames", "sometimes")
    assert err.value.field == "--frames"


def test_movie(run, tmp_path):
    imageio = pytest.importorskip("imageio.v2")
    pytest.importorskip("imageio_ffmpeg")
    movie = tmp_path / "run.mp4"
    written = render(run, "every:4", movie=movie, png=False)
    assert written == [movie] and movie.stat().st_size > 1000
    with imageio.get_reader(str(movie)) as reader:
        first = reader.get_data(0)
        count = reader.count_frames()
    assert first.shape == (640, 640, 3)
    assert count == len(parse_frames("every:4", run))


def test_movie_without_imageio_names_the_packages(run, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio", None)
    monkeypatch.setitem(sys.modules, "imageio.v2", None)
    with pytest.raises(ParameterError) as err:
        render(run, "0", movie=tmp_path / "x.mp4", out=tmp_path)
    assert err.value.field == "--movie"
    assert "imageio-ffmpeg" in str(err.value)
    assert not list(tmp_path.iterdir())  # nothing drawn before the check


def test_no_png_needs_a_movie(cyclic_run):
    with pytest.raises(ParameterError) as err:
        run_cli("render", cyclic_run, "--frames", "0", "--no-png")
    assert err.value.field == "--no-png"


def test_outlines_are_never_split_across_the_box():
    """A ring straddling a corner is drawn whole, at its periodic images."""
    box = 10.0
    angles = 2 * np.pi * np.arange(12) / 12
    ring = np.column_stack((0.2 + 1.5 * np.cos(angles), 9.9 + 1.5 * np.sin(angles)))
    outlines, owner = ring_outlines(np.mod(ring, box), np.zeros(12, dtype=int), box)
    assert len(outlines) == 4 and set(owner) == {0}  # the ring and three images
    for outline in outlines:
        steps = np.linalg.norm(np.diff(outline, axis=0), axis=1)
        assert steps.max() < 1.0  # bond length about 0.78: no jump across the box
        np.testing.assert_allclose(outline[0], outline[-1], atol=0)  # closed
