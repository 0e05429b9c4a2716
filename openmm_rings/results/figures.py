"""The paper's figures (SPEC section 7) from one or more analysed runs.

Each ``figure_*`` function takes :class:`~openmm_rings.results.run_analysis.RunAnalysis`
objects and returns a :class:`matplotlib.figure.Figure` (no pyplot state; saving to
PNG uses the Agg canvas). :func:`write_run_figures` writes every figure one run
allows into a folder.
"""

from pathlib import Path

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from . import maps, panels
from .plots import B_LABEL, LINE_CMAP, draw_rings, panel_label, unavailable

DPI = 150
SNAPSHOTS = 3
"""Snapshots per run in Fig. 1."""
LETTERS = "abcdefghijklmnopqrstuvwxyz"


def _label_all(axes):
    for letter, ax in zip(LETTERS, axes, strict=False):
        panel_label(ax, letter)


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
    _label_all(pressure_axes)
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
    _label_all(axes)
    return fig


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
    _label_all(grid.ravel())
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
    _label_all(axes.ravel())
    return fig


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
    _label_all(axes.ravel())
    return fig


def save(fig, path):
    """Save a figure as PNG and return the path."""
    path = Path(path)
    fig.savefig(path, dpi=fig.dpi)
    return path


def write_run_figures(analysis, out):
    """Write every figure one run allows; the others are noted in ``analysis.notes``.

    Returns
    -------
    list of Path
    """
    out = Path(out)
    run = analysis.run
    plans = (
        (
            "fig1_compression.png",
            run.first_compression is not None,
            "no compression leg",
            lambda: figure_compression([analysis]),
        ),
        (
            "fig2_cycles.png",
            bool(run.complete_cycles),
            "no complete cycle",
            lambda: figure_cycles(analysis),
        ),
        (
            "fig3_stroboscopic.png",
            bool(analysis.strobe_rows),
            "no stroboscopic series",
            lambda: figure_stroboscopic([analysis]),
        ),
        (
            "fig4_memory.png",
            run.n_frames >= 2,
            "fewer than two frames",
            lambda: figure_memory([analysis]),
        ),
        (
            "fig5_hysteresis.png",
            bool(run.complete_cycles),
            "no complete cycle",
            lambda: figure_hysteresis([analysis]),
        ),
    )
    written = []
    for name, possible, reason, draw in plans:
        if possible:
            written.append(save(draw(), out / name))
        else:
            analysis.notes.append(f"{name}: skipped ({reason})")
    return written
