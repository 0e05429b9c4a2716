"""The ``analyze`` and ``render`` subcommands of ``openmm-rings``.

Each ``add_*_parser(subparsers)`` registers its subcommand on an argparse
sub-parsers object and sets ``handler(args) -> exit code``. Bad input raises
:class:`~openmm_rings.errors.ParameterError`, which the CLI prints (exit code 2).
"""

import sys

from openmm_rings.errors import ParameterError

from .options import COLORINGS, FRAME_SPEC_HELP, MAX_SERIES_FRAMES, check_grid


def analyze_run(args):
    """The ``analyze`` handler for a run directory (``openmm-rings`` itself sends a sweep
    directory to :func:`openmm_rings.sweep.aggregate.aggregate`)."""
    from .run_analysis import analyze

    written, notes = analyze(
        args.run_dir,
        out=args.out,
        densities=args.density,
        grid=args.grid,
        figures=not args.no_figures,
        max_frames=args.max_frames,
    )
    for path in written:
        print(path)
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    return 0


def _render(args):
    from .rundir import RunDirectory
    from .snapshots import render

    check_grid(args.grid)
    if args.no_png and args.movie is None:
        raise ParameterError("--no-png", "without --movie there would be nothing to write")
    run = RunDirectory(args.run_dir)
    written = render(
        run,
        args.frames,
        color=args.color,
        out=args.out,
        movie=args.movie,
        fps=args.fps,
        png=not args.no_png,
        grid=args.grid,
    )
    for path in written:
        print(path)
    return 0


def add_analyze_parser(subparsers):
    """Register ``analyze RUN_DIR [--out DIR] [--density RHO ...] [--grid G]``."""
    parser = subparsers.add_parser(
        "analyze",
        help="write a run's tables and figures (CSV and PNG) into RUN_DIR/analysis",
        description="Turn a run directory into the paper's tables and figures. Analyses the "
        "run does not allow (no cycles, no frames, ...) are skipped with a note.",
    )
    parser.add_argument("run_dir", metavar="RUN_DIR", help="run directory")
    parser.add_argument(
        "--out", metavar="DIR", default=None, help="output folder (default RUN_DIR/analysis)"
    )
    parser.add_argument(
        "--density",
        metavar="RHO",
        type=float,
        nargs="+",
        default=None,
        help="densities for probes, defect maps, monomer stress and D2min "
        "(default: the protocol's output.densities)",
    )
    parser.add_argument(
        "--grid",
        metavar="G",
        type=int,
        default=None,
        help="grid points per side of the Voronoi grid (default: spacing 0.1 sigma, at most 1000)",
    )
    parser.add_argument(
        "--max-frames",
        metavar="N",
        type=int,
        default=MAX_SERIES_FRAMES,
        help="skip the frame-by-frame series (frame_series.csv, Fig. 4) of runs with more "
        f"frames than this (default {MAX_SERIES_FRAMES}; 0: no limit)",
    )
    parser.add_argument("--no-figures", action="store_true", help="write the tables only")
    parser.set_defaults(handler=analyze_run)
    return parser


def add_render_parser(subparsers):
    """Register ``render RUN_DIR --frames SPEC [--color ...] [--movie out.mp4] [--out DIR]``."""
    parser = subparsers.add_parser(
        "render",
        help="draw frames of a run as PNG snapshots and optionally a movie",
        description="Draw chosen frames with rings as closed outlines coloured by "
        "asphericity or Voronoi coordination. Movies need imageio and imageio-ffmpeg.",
    )
    parser.add_argument("run_dir", metavar="RUN_DIR", help="run directory")
    parser.add_argument("--frames", metavar="SPEC", required=True, help=FRAME_SPEC_HELP)
    parser.add_argument(
        "--color",
        choices=COLORINGS,
        default="asphericity",
        help="ring colouring (default asphericity)",
    )
    parser.add_argument(
        "--movie", metavar="OUT.mp4", default=None, help="also write the frames as a movie"
    )
    parser.add_argument("--fps", type=int, default=10, help="movie frames per second (10)")
    parser.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="folder of the PNG files (default RUN_DIR/analysis/frames)",
    )
    parser.add_argument("--no-png", action="store_true", help="write only the movie")
    parser.add_argument(
        "--grid", metavar="G", type=int, default=None, help="Voronoi grid for --color coordination"
    )
    parser.set_defaults(handler=_render)
    return parser
