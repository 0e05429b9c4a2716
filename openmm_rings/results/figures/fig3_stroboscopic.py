"""Fig. 3: stroboscopic comparisons at the turning density (``fig3_stroboscopic.png``)."""

from matplotlib.figure import Figure

from .. import maps, panels
from ..plots import panel_label
from ._figure import DPI, LETTERS, label_all

NAME = "fig3"
FILE = "fig3_stroboscopic.png"
OPTIONS = ((("--last",), {"type": int, "default": 50, "help": "visits of rho_t in the rods (50)"}),)


def missing(analysis):
    """Why one run cannot have this figure, or None."""
    return None if analysis.strobe_rows else "no stroboscopic series"


def draw(analyses, args=None):
    """The figure of the analysed runs; ``args.last``: visits of rho_t in the rods."""
    return figure_stroboscopic(analyses, last=args.last) if args else figure_stroboscopic(analyses)


def figure_stroboscopic(analyses, last=50):
    """Fig. 3: per run P(rho) cycles, P at probes, the configuration at rho_t coloured by
    z, rods over the last ``last`` visits coloured by cos dtheta and scaled by |da|;
    f_b, <dr^2>/<R_g^2> and dL^2 against cycle for all runs."""
    n = len(analyses)
    fig = Figure(figsize=(24.0, 4.6 * n + 0.6), layout="constrained", dpi=DPI)
    left, right = fig.subfigures(1, 2, width_ratios=[5.0, 1.25])
    grid = left.subplots(n, 5, squeeze=False)
    for row, analysis in zip(grid, analyses, strict=True):
        panels.plot_cycles_pressure(row[0], analysis)
        row[0].set_title(analysis.label, fontsize="medium")
        panels.plot_probe_pressure(row[1], analysis)
        maps.plot_configuration(row[2], analysis, color="coordination")
        maps.plot_rods(row[3], analysis, last=last)
        maps.plot_rods(row[4], analysis, last=last, weight_by_da=True)
    label_all(grid.ravel())
    strobe = right.subplots(3, 1, sharex=True)
    for ax, key, ylabel in zip(
        strobe,
        ("f_b", "msd_over_rg2", "dL2"),
        ("$f_b$", r"$\langle dr^2\rangle/\langle R_g^2\rangle$", r"$\langle\delta L^2\rangle$"),
        strict=True,
    ):
        panels.plot_strobe_quantity(ax, analyses, key, ylabel)
    for ax in strobe[:-1]:
        ax.set_xlabel("")
    if strobe[0].get_legend_handles_labels()[0]:
        strobe[0].legend(fontsize="x-small")
    panel_label(strobe[0], LETTERS[5 * n])
    return fig
