"""Fig. 5: hysteresis, monomer stress and D2min (``fig5_hysteresis.png``)."""

from matplotlib.figure import Figure

from .. import maps, panels
from ._figure import DPI, label_all

NAME = "fig5"
FILE = "fig5_hysteresis.png"
OPTIONS = (
    (("--delta-rho",), {"type": float, "default": None,
                        "help": "drho of the D2min maps (default: the frame density "
                                "nearest 1 %% below rho_t)"}),
)  # fmt: skip


def missing(analysis):
    """Why one run cannot have this figure, or None."""
    return None if analysis.run.complete_cycles else "no complete cycle"


def draw(analyses, args=None):
    """The figure of the analysed runs; ``args.delta_rho``: drho of the D2min maps."""
    return figure_hysteresis(analyses, delta_rho=args.delta_rho if args else None)


def figure_hysteresis(analyses, delta_rho=None):
    """Fig. 5: per run dP(rho) of the last cycle, distributions of dP_m at the marked
    densities, and D2min maps forward and reverse at ``delta_rho`` below rho_t."""
    n = len(analyses)
    fig = Figure(figsize=(21.0, 4.8 * n + 0.4), layout="constrained", dpi=DPI)
    axes = fig.subplots(n, 4, squeeze=False)
    for row, analysis in zip(axes, analyses, strict=True):
        panels.plot_hysteresis(row[0], analysis)
        panels.plot_stress_histograms(row[1], analysis)
        maps.plot_d2min_maps(row[2:], analysis, delta_rho)
    label_all(axes.ravel())
    return fig
