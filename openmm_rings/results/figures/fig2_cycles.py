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
    rho_t (:func:`plot_rod_windows`), (j) <cos dtheta> against cycle."""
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
    plot_rod_windows(axes[7:9], analysis, windows)
    panels.plot_orientation_series(axes[9], analysis)
    label_all(axes)
    return fig


def plot_rod_windows(axes, analysis, windows):
    """Rods over the last ``windows[k]`` visits of rho_t on ``axes[k]``, never twice alike.

    A window at least as long as the run's visits draws all of them (titled so); a
    longer window after it would draw the same picture again, so its panel says how
    many visits it needs and how many the run has instead.
    """
    _, visits = maps.top_frames(analysis)
    everything = None  # the window that already drew every visit
    for ax, window in zip(axes, windows, strict=True):
        if everything is not None and window >= visits.size:
            unavailable(
                ax,
                rf"last {window} visits of $\rho_t$: the run has only {visits.size}"
                "\n(all of them drawn in the panel before)",
            )
            continue
        if maps.plot_rods(ax, analysis, last=window) is not None and visits.size <= window:
            everything = window
