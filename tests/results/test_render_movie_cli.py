"""``openmm-rings render --movie`` through the console entry point.

imageio and imageio-ffmpeg are in the ``test`` extra, so this runs in CI; the skips
below only cover a bare environment.
"""

import numpy as np
import pytest

from openmm_rings.cli import main
from openmm_rings.results import RunDirectory, parse_frames


def test_render_movie_from_the_command_line(cyclic_run, tmp_path, capsys):
    imageio = pytest.importorskip("imageio.v2")
    pytest.importorskip("imageio_ffmpeg")
    movie = tmp_path / "cycles.mp4"
    argv = ["render", str(cyclic_run), "--frames", "every:3", "--movie", str(movie)]
    assert main(argv + ["--no-png", "--fps", "4", "--out", str(tmp_path / "png")]) == 0
    assert capsys.readouterr().out.split() == [str(movie)]
    assert not (tmp_path / "png").exists()  # --no-png: only the movie
    expected = len(parse_frames("every:3", RunDirectory(cyclic_run)))
    assert expected >= 4
    with imageio.get_reader(str(movie)) as reader:
        fps = reader.get_meta_data()["fps"]
        images = [np.asarray(image) for image in reader]
    assert len(images) == expected and fps == pytest.approx(4)
    assert images[0].shape == (640, 640, 3) and images[0].std() > 1  # not a blank frame
    # The box shrinks and grows along the run: the first and the last frame differ.
    assert np.abs(images[0].astype(float) - images[-1].astype(float)).mean() > 0.1
