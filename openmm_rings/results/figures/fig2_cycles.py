"""Fig. 2: monodisperse rings under cyclic compression (``fig2_cycles.png``)."""

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from .. import maps, panels
from ..plots import unavailable
from ._figure import DPI, label_all

NAME = "fig2"
FILE = "fig2_cycles.png"
AT_MOST = 1
OPTIONS = (
    (("--compare",), {"metavar": "RUN_DIR", "nargs": "+", "default": (),
                      "help": "runs whose N_def is drawn beside the main run's"}),
)  # fmt: skip


def missing(analysis):
    """Why one run cannot have this figure, or None."""
    return None if analysis.run.complete_cycles else "no complete cycle"


def draw(analyses, args=None):
    """The figure of one run; ``args.compare``: more runs for the N_def panel."""
    from ..run_analysis import RunAnalysis

    compare = getattr(args, "compare", ()) if args is not None else ()
    others = [RunAnalysis(run, densities=args.density, grid=args.grid) for run in compare]
    return figure_cycles(analyses[0], others=others)


def figure_cycles(analysis, others=(), windows=(10, 50)):
    """Fig. 2: (a) cycles coloured by cycle number, (b) P at the probes against cycle,
    (c) the last configuration at the defect density, (d, e) its defect maps in the last
    and first cycle, (f) N_def against cycle (``others``: more runs for that panel),
    (g) the last configuration at rho_t, (h, i) rods over the last ``windows`` visits of
    rho_t, (j) <cos dtheta> against cycle."""
    fig = Figure(figsize=(25.0, 9.5), layout="constrained", dpi=DPI)
    axes = fig.subplots(2, 5).ravel()
    panels.plot_cycles_pressure(axes[0], analysis)
    axes[0].set_title(analysis.label, fontsize="medium")
    panels.plot_probe_pressure(axes[1], analysis)
    _, first, last = maps.defect_frames(analysis)
    shown = [f for f in (last and last[0], maps.last_top_frame(analysis)) if f is not None]
    top_a = max([float(np.nanmax(analysis.structures(f).asphericity)) for f in shown] or [1.0])
    norm = Normalize(0.0, max(top_a, 1e-3))  # one asphericity scale for (c) and (g)
    if last is None:
        unavailable(axes[2], "no frame at a defect density")
    else:
        maps.plot_configuration(axes[2], analysis, frame=last[0], norm=norm)
    maps.plot_defect_map(axes[3], analysis, last)
    maps.plot_defect_map(axes[4], analysis, first)
    panels.plot_defect_series(axes[5], [analysis, *others])
    maps.plot_configuration(axes[6], analysis, norm=norm)
    for ax, window in zip(axes[7:9], windows, strict=True):
        maps.plot_rods(ax, analysis, last=window)
    panels.plot_orientation_series(axes[9], analysis)
    label_all(axes)
    return fig
