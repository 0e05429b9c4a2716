"""Fig. 4: memory of the protocol (``fig4_memory.png``)."""

from matplotlib.figure import Figure

from .. import panels
from ._figure import DPI, label_all

NAME = "fig4"
FILE = "fig4_memory.png"
MAX_FRAMES = 0
"""The script analyses every frame (its f_b series) by default."""


def missing(analysis):
    """Why one run cannot have this figure, or None."""
    return None if analysis.run.n_frames >= 2 else "fewer than two frames"


def draw(analyses, args=None):
    """The figure of the analysed runs."""
    return figure_memory(analyses)


def figure_memory(analyses):
    """Fig. 4: per run the protocol's P(rho) coloured by cycle, f_b between consecutive
    frames with the density on a twin axis, and stroboscopic <dr^2> at each turning
    density."""
    n = len(analyses)
    fig = Figure(figsize=(6.5 * n + 1.0, 12.0), layout="constrained", dpi=DPI)
    axes = fig.subplots(3, n, squeeze=False)
    for column, analysis in zip(axes.T, analyses, strict=True):
        panels.plot_cycles_pressure(column[0], analysis, colorbar="inset")
        column[0].set_title(analysis.label, fontsize="medium")
        panels.plot_frame_series(column[1], analysis)
        panels.plot_strobe_msd(column[2], analysis)
    label_all(axes.ravel())
    return fig
