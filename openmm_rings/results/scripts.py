"""The command line shared by the per-figure scripts ``analysis/fig1.py`` ... ``fig5.py``.

Each script names its figure in the registry (:func:`figure_script`), which passes the
figure module's ``draw`` and options to :func:`figure_main`; :func:`figure_main` parses
``RUN_DIR ... [--out DIR] [--density RHO ...] [--grid G]`` plus the figure's own
options, analyses the runs and saves ``figN.png`` into ``--out``.
"""

import argparse
import sys
from pathlib import Path

from openmm_rings.errors import ParameterError

from .figures import save
from .options import MAX_SERIES_FRAMES
from .run_analysis import RunAnalysis


def figure_parser(name, description, at_most=None):
    """The parser of one figure script (the figure's own options are added to it)."""
    parser = argparse.ArgumentParser(
        prog=f"{name}.py",
        description=description,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "runs",
        metavar="RUN_DIR",
        nargs="+",
        help="run directories" + (f" (at most {at_most})" if at_most else ""),
    )
    parser.add_argument(
        "--out", metavar="DIR", default=".", help="folder of the figure (default .)"
    )
    parser.add_argument(
        "--density",
        metavar="RHO",
        type=float,
        nargs="+",
        default=None,
        help="densities to analyse instead of the protocols' output.densities",
    )
    parser.add_argument(
        "--grid",
        metavar="G",
        type=int,
        default=None,
        help="grid points per side of the Voronoi grid",
    )
    parser.add_argument(
        "--label",
        metavar="NAME",
        nargs="+",
        default=None,
        help="legend labels of the runs (default: protocol names)",
    )
    return parser


def figure_script(name, description, argv=None):
    """Run the script of a registered figure (:data:`.figures.FIGURES`); its exit code.

    Parameters
    ----------
    name : str
        ``fig1`` ... ``fig5``.
    description : str
        The script's help text (its docstring).
    argv : list of str, optional
    """
    from .figures import FIGURES

    module = FIGURES[name]
    return figure_main(
        name,
        module.draw,
        description,
        argv,
        options=getattr(module, "OPTIONS", ()),
        at_most=getattr(module, "AT_MOST", None),
        max_frames=getattr(module, "MAX_FRAMES", MAX_SERIES_FRAMES),
    )


def figure_main(
    name, draw, description, argv=None, options=(), at_most=None, max_frames=MAX_SERIES_FRAMES
):
    """Run a figure script; returns its exit code (2 for bad input).

    Parameters
    ----------
    name : str
        ``fig1`` ... ``fig5``: the script and file name.
    draw : callable
        ``draw(analyses, args) -> matplotlib.figure.Figure``.
    description : str
        The script's help text.
    argv : list of str, optional
    options : sequence of (args, kwargs)
        Extra ``add_argument`` calls.
    at_most : int, optional
        Largest number of run directories accepted.
    max_frames : int
        Default of ``--max-frames`` (see :class:`RunAnalysis`).
    """
    parser = figure_parser(name, description, at_most)
    parser.add_argument(
        "--max-frames",
        metavar="N",
        type=int,
        default=max_frames,
        help=f"frames analysed one by one at most (default {max_frames}; 0: no limit)",
    )
    for args, kwargs in options:
        parser.add_argument(*args, **kwargs)
    args = parser.parse_args(argv)
    try:
        if at_most is not None and len(args.runs) > at_most:
            raise ParameterError("RUN_DIR", f"{name} takes at most {at_most} run directories")
        labels = args.label if args.label is not None else [None] * len(args.runs)
        if len(labels) != len(args.runs):
            raise ParameterError("--label", "give one label per run directory")
        analyses = [
            RunAnalysis(
                run,
                densities=args.density,
                grid=args.grid,
                label=label,
                max_frames=args.max_frames,
            )
            for run, label in zip(args.runs, labels, strict=True)
        ]
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = save(draw(analyses, args), out / f"{name}.png")
    except ParameterError as err:
        print(f"{name}: error: {err}", file=sys.stderr)
        return 2
    print(path)
    for analysis in analyses:
        for note in dict.fromkeys(analysis.notes):
            print(f"note ({analysis.label}): {note}", file=sys.stderr)
    return 0
