"""Snapshots of a run's frames as PNG files and movies (``openmm-rings render``).

Frames are chosen with a small spec (:func:`parse_frames`): comma-separated items,
each a frame position (``0``, ``5``, ``-1``: negative counts from the end), ``all``,
``turning`` (the last step of every leg) or ``every:K`` (every K-th frame). Rings are
drawn as closed polylines coloured by asphericity (one colour scale for all the
frames drawn) or by Voronoi coordination (z = 5 red, 6 green, 7 blue, other grey).
Movies are written with imageio and its ffmpeg plugin (optional packages
``imageio`` and ``imageio-ffmpeg``, which ships its own ffmpeg binary).
"""

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from openmm_rings.analysis import asphericity
from openmm_rings.errors import ParameterError

from .options import COLORINGS, FRAME_SPEC_HELP
from .plots import LINE_CMAP, coordination_legend, draw_defect_map, draw_rings
from .structure import FrameStructures

SNAPSHOT_INCHES = 6.4
SNAPSHOT_DPI = 100
"""6.4 in at 100 dpi: 640 x 640 pixels, a multiple of the 16-pixel blocks of H.264."""
MOVIE_PACKAGES = "imageio and imageio-ffmpeg"


def parse_frames(spec, run):
    """Frames (trajectory indices) selected by a spec, in order, without repeats.

    Raises
    ------
    ParameterError
        Field ``--frames``, for an empty or malformed spec, a position outside the
        trajectory, or a run without frames.
    """
    frames = run.frames["frame"]
    if not isinstance(spec, str) or not spec.strip():
        raise ParameterError("--frames", f"is empty; {FRAME_SPEC_HELP}")
    if frames.size == 0:
        raise ParameterError("--frames", f"{run.path} has no trajectory frames to draw")
    chosen = []
    for item in (part.strip() for part in spec.split(",")):
        if item == "all":
            chosen.extend(frames)
        elif item == "turning":
            chosen.extend(run.turning_frames())
        elif item.startswith("every:"):
            stride = _integer(item[len("every:") :], item)
            if stride < 1:
                raise ParameterError("--frames", f"{item!r}: the stride must be >= 1")
            chosen.extend(frames[::stride])
        else:
            position = _integer(item, item)
            if not -frames.size <= position < frames.size:
                raise ParameterError(
                    "--frames", f"{item!r} is outside the {frames.size} frames of {run.path}"
                )
            chosen.append(frames[position])
    return list(dict.fromkeys(int(frame) for frame in chosen))


def _integer(text, item):
    try:
        return int(text)
    except ValueError:
        raise ParameterError("--frames", f"{item!r} is not understood; {FRAME_SPEC_HELP}") from None


def asphericity_norm(run, frames):
    """One colour scale for the asphericity of all ``frames``: [0, max a]."""
    top = max(
        float(np.nanmax(asphericity(run.positions(f), run.ring_index, run.box_length(f))))
        for f in frames
    )
    return Normalize(0.0, max(top, 1e-3))


def snapshot(run, frame, color="asphericity", structures=None, norm=None):
    """A 640 x 640 pixel figure of one frame.

    Parameters
    ----------
    run : RunDirectory
    frame : int
    color : {"asphericity", "coordination"}
    structures : FrameStructures, optional
        Needed for ``coordination`` (built with the default grid if omitted).
    norm : matplotlib.colors.Normalize, optional
        Asphericity colour scale (default: this frame's range).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(SNAPSHOT_INCHES, SNAPSHOT_INCHES), dpi=SNAPSHOT_DPI, layout="constrained")
    ax = fig.subplots()
    info = run.frame_info(frame)
    direction = {1: "compression", -1: "decompression", 0: "initial state"}[info["direction"]]
    ax.set_title(
        rf"frame {frame}, step {info['step']}, cycle {info['cycle']} ({direction})"
        "\n"
        rf"$\rho = {info['rho']:.5g}\ \sigma^{{-2}}$, $P = {info['P']:.3g}\ \epsilon\sigma^{{-2}}$",
        fontsize="small",
    )
    if color == "coordination":
        structures = structures if structures is not None else FrameStructures(run)
        structure = structures(frame)
        draw_defect_map(ax, run, frame, structure, legend=False, linewidth=0.7)
        coordination_legend(ax, structure.coordination)
    else:
        values = asphericity(run.positions(frame), run.ring_index, run.box_length(frame))
        collection = draw_rings(
            ax,
            run.positions(frame),
            run.ring_index,
            run.box_length(frame),
            values=values,
            norm=norm,
            cmap=LINE_CMAP,
            linewidth=0.7,
        )
        fig.colorbar(collection, ax=ax, label="asphericity $a$", fraction=0.046, pad=0.02)
    return fig


def figure_pixels(fig):
    """(height, width, 3) uint8 RGB pixels of a figure drawn with Agg."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def movie_writer(path, fps):
    """An imageio writer of an H.264 movie.

    Raises
    ------
    ParameterError
        Field ``--movie``, when imageio or imageio-ffmpeg is not installed.
    """
    try:
        import imageio.v2 as imageio
        import imageio_ffmpeg  # noqa: F401  (the ffmpeg plugin's binary)
    except ImportError as err:
        raise ParameterError(
            "--movie",
            f"writing a movie needs the packages {MOVIE_PACKAGES} ({err.name} is missing): "
            "pip install imageio imageio-ffmpeg, or install openmm-rings[movie]",
        ) from None
    return imageio.get_writer(str(path), fps=fps, codec="libx264", macro_block_size=16)


def render(run, spec, color="asphericity", out=None, movie=None, fps=10, png=True, grid=None):
    """Draw the frames a spec selects as PNG files and, optionally, a movie.

    Parameters
    ----------
    run : RunDirectory
    spec : str
        Frame spec (:func:`parse_frames`).
    color : {"asphericity", "coordination"}
    out : str or Path, optional
        Folder of the PNG files (default ``RUN_DIR/analysis/frames``).
    movie : str or Path, optional
        Movie file to write (``.mp4``).
    fps : int
        Movie frames per second.
    png : bool
        Write the PNG files.
    grid : int, optional
        Voronoi grid for ``coordination``.

    Returns
    -------
    list of Path
        Files written (PNGs, then the movie).
    """
    if color not in COLORINGS:
        raise ParameterError("--color", f"must be one of {', '.join(COLORINGS)}, got {color!r}")
    if int(fps) != fps or fps < 1:
        raise ParameterError("--fps", f"must be an integer >= 1, got {fps!r}")
    frames = parse_frames(spec, run)
    writer = movie_writer(movie, int(fps)) if movie is not None else None
    out = Path(out) if out is not None else run.path / "analysis" / "frames"
    if png:
        out.mkdir(parents=True, exist_ok=True)
    structures = FrameStructures(run, grid) if color == "coordination" else None
    norm = asphericity_norm(run, frames) if color == "asphericity" else None
    written = []
    try:
        for frame in frames:
            fig = snapshot(run, frame, color, structures, norm)
            if png:
                path = out / f"frame_{frame:05d}.png"
                fig.savefig(path, dpi=SNAPSHOT_DPI)
                written.append(path)
            if writer is not None:
                writer.append_data(figure_pixels(fig))
    finally:
        if writer is not None:
            writer.close()
    if movie is not None:
        written.append(Path(movie))
    return written
