"""Fig. 1: response to compression (``fig1_compression.png``, ``analysis/fig1.py``)."""

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from .. import panels
from ..plots import B_LABEL, LINE_CMAP, draw_rings, panel_label, unavailable
from ._figure import DPI, LETTERS, label_all

NAME = "fig1"
FILE = "fig1_compression.png"
SNAPSHOTS = 3
"""Snapshots per run in Fig. 1."""


def missing(analysis):
    """Why one run cannot have this figure, or None."""
    return "no compression leg" if analysis.run.first_compression is None else None


def draw(analyses, args=None):
    """The figure of the analysed runs (``args``: the script's options, none here)."""
    return figure_compression(analyses)


def compression_snapshots(analysis, count=SNAPSHOTS):
    """Frames of the first compression to show: nearest rho_J, rho_b and its end.

    Returns
    -------
    list of int
        Distinct frames, in density order (may be fewer than ``count``).
    """
    run = analysis.run
    leg = run.first_compression
    if leg is None:
        return []
    frames = run.frames_of_leg(leg)
    if frames.size == 0:
        return []
    rho = run.frames["rho"][np.searchsorted(run.frames["frame"], frames)]
    _, branch = panels.first_compression(analysis)
    targets = [branch["rho_J"], branch["rho_b"], rho[-1]]
    targets = [t for t in targets if np.isfinite(t)]
    if len(targets) < count:
        targets = list(np.linspace(rho[0], rho[-1], count))
    chosen = {int(frames[np.argmin(np.abs(rho - t))]) for t in targets}
    return sorted(chosen)[:count]


def figure_compression(analyses):
    """Fig. 1: P(rho) of the first compression per run (P(Z) inset, Z_J and rho_J marked),
    snapshots coloured by asphericity, and B(rho), <a>(rho), chi_a(rho) of all runs."""
    n = len(analyses)
    width = max(5.5 * n, 11.0)
    strip = 1.1 * width / (SNAPSHOTS * n) + 0.3  # height of the snapshot row (inches)
    fig = Figure(figsize=(width, 7.6 + strip), layout="constrained", dpi=DPI)
    top, middle, bottom = fig.subfigures(3, 1, height_ratios=[4.0, strip, 3.6])
    pressure_axes = top.subplots(1, n, squeeze=False)[0]
    for k, (ax, analysis) in enumerate(zip(pressure_axes, analyses, strict=True)):
        panels.plot_compression_pressure(ax, analysis, color=f"C{k}")
    label_all(pressure_axes)
    snapshots = [compression_snapshots(a) for a in analyses]
    shown = [(a, f) for a, frames in zip(analyses, snapshots, strict=True) for f in frames]
    top_a = max([float(np.nanmax(a.structures(f).asphericity)) for a, f in shown] or [1.0])
    norm = Normalize(0.0, max(top_a, 1e-3))
    snapshot_axes = middle.subplots(1, SNAPSHOTS * n, squeeze=False)[0]
    collection = None
    for k, (analysis, frames) in enumerate(zip(analyses, snapshots, strict=True)):
        axes = snapshot_axes[SNAPSHOTS * k : SNAPSHOTS * (k + 1)]
        if not frames:
            unavailable(axes[0], "no frames on the first compression")
        for ax in axes[len(frames) :]:
            ax.set_axis_off()
        run = analysis.run
        for ax, frame in zip(axes, frames, strict=False):
            collection = draw_rings(
                ax,
                run.positions(frame),
                run.ring_index,
                run.box_length(frame),
                values=analysis.structures(frame).asphericity,
                norm=norm,
                cmap=LINE_CMAP,
                linewidth=0.6,
            )
            # the run is named above its pressure panel, in the same column
            ax.set_title(rf"$\rho={run.frame_info(frame)['rho']:.4g}$", fontsize="small")
    if collection is not None:
        middle.colorbar(
            collection, ax=list(snapshot_axes), label="asphericity $a$", shrink=0.8, fraction=0.03
        )
    curve_axes = bottom.subplots(1, 3)
    for k, analysis in enumerate(analyses):
        for ax, quantity in zip(curve_axes, ("B", "mean_a", "chi_a"), strict=True):
            panels.plot_compression_curve(
                ax, analysis, quantity, color=f"C{k}", label=analysis.label
            )
    curve_axes[0].set_ylabel(B_LABEL)
    curve_axes[1].set_ylabel(r"$\langle a\rangle$")
    curve_axes[2].set_ylabel(r"$\chi_a = \langle a^2\rangle/\langle a\rangle^2 - 1$")
    curve_axes[2].legend(
        fontsize="x-small",
        title=r"dashed: $\rho_b$; faint: $\rho<\rho_J$",
        title_fontsize="x-small",
    )
    for letter, ax in zip(LETTERS[n:], curve_axes, strict=False):
        panel_label(ax, letter)
    return fig
