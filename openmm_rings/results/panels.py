"""Curve panels drawn from a :class:`~openmm_rings.results.run_analysis.RunAnalysis`.

Everything plotted against density or cycle: P(rho), B, <a>, chi_a, probe pressures,
N_def, stroboscopic series, dP(rho), monomer-stress histograms. Panels that draw
configurations (defect maps, rings, rods, D2min) are in :mod:`.maps`.

Each function draws one panel of the paper's figures on a given axes. A panel whose
data the run lacks says so on the axes (:func:`.plots.unavailable`) instead of
failing, and returns None.
"""

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator, NullFormatter

from openmm_rings.analysis import bulk_modulus

from .plots import (
    CYCLE_LABEL,
    DP_LABEL,
    NDEF_LABEL,
    NDEF_MEANING,
    P_LABEL,
    RHO_LABEL,
    mark_density,
    unavailable,
)

PROBE_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def first_compression(analysis):
    """``(rows, branch row)`` of the first compression leg, or ``(None, None)``."""
    run = analysis.run
    leg = run.first_compression
    if leg is None:
        return None, None
    return leg.rows, analysis.branch_rows[run.legs.index(leg)]


def plot_compression_pressure(ax, analysis, color="C0", inset=True):
    """P(rho) of the first compression, rho_J marked, with an inset of P against Z."""
    rows, branch = first_compression(analysis)
    if rows is None:
        unavailable(ax, "no compression leg")
        return None
    obs = analysis.run.observables
    ax.plot(obs["rho"][rows], obs["P"][rows], color=color, lw=1.2)
    mark_density(ax, branch["rho_J"], label=rf"$\rho_J = {branch['rho_J']:.4g}$")
    mark_density(ax, branch["rho_b"], label=rf"$\rho_b = {branch['rho_b']:.4g}$", style="--")
    ax.set_xlabel(RHO_LABEL)
    ax.set_ylabel(P_LABEL)
    ax.set_title(analysis.label, fontsize="medium")
    ax.legend(loc="lower right", fontsize="x-small")
    if inset:
        inner = ax.inset_axes([0.13, 0.5, 0.38, 0.42])
        inner.plot(obs["Z"][rows], obs["P"][rows], ".", ms=2, color=color)
        if np.isfinite(branch["Z_J"]):
            inner.axvline(branch["Z_J"], color="0.3", ls=":", lw=1.0)
            inner.text(
                branch["Z_J"],
                0.95,
                rf"$Z_J={branch['Z_J']:.3f}$ ",
                ha="right",
                va="top",
                fontsize="x-small",
                transform=inner.get_xaxis_transform(),
            )
        inner.set_xlabel("$Z$", fontsize="small", labelpad=1)
        inner.set_ylabel("$P$", fontsize="small", labelpad=1)
        inner.tick_params(labelsize="x-small")
    return ax


def plot_compression_curve(ax, analysis, quantity, color="C0", label=None):
    """B, <a> or chi_a against rho along the first compression, rho_b marked.

    chi_a below rho_J (nearly circular rings, <a> -> 0, where chi_a is noise) is drawn
    faint and left out of the y autoscaling.
    """
    rows, branch = first_compression(analysis)
    if rows is None:
        unavailable(ax, "no compression leg")
        return None
    obs = analysis.run.observables
    rho = obs["rho"][rows]
    if quantity == "B":
        values = bulk_modulus(rho, obs["P"][rows])
    else:
        values = obs[quantity][rows]
    if quantity == "chi_a" and np.isfinite(branch["rho_J"]):
        first = int(np.argmax(rho >= branch["rho_J"]))
        # add_artist leaves the data limits alone; the invisible line keeps the x range.
        faint = Line2D(rho[: first + 1], values[: first + 1], color=color, lw=0.8, alpha=0.35)
        ax.add_artist(faint)
        ax.plot(rho[[0, -1]], values[[first, first]], alpha=0.0)
        ax.plot(rho[first:], values[first:], color=color, lw=1.2, label=label)
    else:
        ax.plot(rho, values, color=color, lw=1.2, label=label)
    if np.isfinite(branch["rho_b"]):
        ax.axvline(branch["rho_b"], color=color, ls="--", lw=0.9)
    ax.set_xlabel(RHO_LABEL)
    return ax


def cycle_axis(ax):
    """Label the x axis with the cycle number and keep its ticks on integers."""
    ax.set_xlabel(CYCLE_LABEL)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))


def plot_cycles_pressure(ax, analysis, colorbar="right"):
    """P(rho) of every leg, coloured by cycle number (viridis: the last cycle is yellow).

    ``colorbar``: ``"right"`` (a colourbar beside the axes, taking layout room),
    ``"inset"`` (drawn just right of the axes, taking none) or None.
    """
    run = analysis.run
    if not run.legs:
        unavailable(ax, "no steps")
        return None
    obs = run.observables
    cycles = [leg.cycle for leg in run.legs]
    norm = Normalize(min(cycles), max(max(cycles), min(cycles) + 1))
    lines = LineCollection(
        [np.column_stack((obs["rho"][leg.rows], obs["P"][leg.rows])) for leg in run.legs],
        array=np.asarray(cycles, dtype=float),
        cmap="viridis",
        norm=norm,
        linewidths=1.0,
    )
    ax.add_collection(lines)
    ax.autoscale_view()
    for k, probe in enumerate(analysis.probes):
        mark_density(ax, probe, color="0.6", label="probe densities" if k == 0 else None)
    if analysis.probes:
        ax.legend(loc="upper left", fontsize="x-small")
    ax.set_xlabel(RHO_LABEL)
    ax.set_ylabel(P_LABEL)
    mappable = ScalarMappable(norm, "viridis")
    ticks = MaxNLocator(integer=True)
    if colorbar == "right":
        ax.figure.colorbar(mappable, ax=ax, label=CYCLE_LABEL, fraction=0.05, pad=0.02, ticks=ticks)
    elif colorbar == "inset":
        cax = ax.inset_axes([1.015, 0.0, 0.03, 1.0])
        ax.figure.colorbar(mappable, cax=cax, label=CYCLE_LABEL, ticks=ticks)
    return lines


def plot_probe_pressure(ax, analysis):
    """P at each probe density against cycle: filled compression, open decompression."""
    rows = analysis.limit_cycle_rows
    if not rows:
        unavailable(ax, "no leg reaches a probe density")
        return None
    for k, probe in enumerate(analysis.probes):
        color = PROBE_COLORS[k % len(PROBE_COLORS)]
        for direction, face, style in ((1, color, "-"), (-1, "white", "--")):
            mine = [r for r in rows if r["probe"] == probe and r["direction"] == direction]
            if not mine:
                continue
            ax.plot(
                [r["cycle"] for r in mine],
                [r["P"] for r in mine],
                style,
                color=color,
                marker="o",
                ms=3.5,
                mfc=face,
                lw=0.9,
                label=rf"$\rho={probe:.4g}$ " + ("comp." if direction == 1 else "dec."),
            )
    cycle_axis(ax)
    ax.set_ylabel(P_LABEL)
    ax.legend(fontsize="xx-small", ncol=2)
    return ax


def plot_defect_series(ax, analyses, rho=None):
    """N_def against cycle at a defect density, for one or more runs (compression)."""
    drawn = False
    for k, analysis in enumerate(analyses):
        target = rho if rho is not None else (analysis.defect_densities or [None])[0]
        rows = [
            r
            for r in analysis.defect_rows
            if r["direction"] == 1
            and target is not None
            and abs(np.log(r["rho_target"] / target)) <= analysis.run.density_tolerance
        ]
        if rows:
            ax.plot(
                [r["cycle"] for r in rows],
                [r["N_def"] for r in rows],
                "o-",
                ms=3,
                color=f"C{k}",
                label=rf"{analysis.label}, $\rho={target:.4g}$",
            )
            drawn = True
    if not drawn:
        unavailable(ax, "no defect series")
        return None
    cycle_axis(ax)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # a count of rings
    ax.set_ylabel(NDEF_LABEL)
    ax.legend(fontsize="x-small", title=NDEF_MEANING, title_fontsize="x-small")
    return ax


def plot_strobe_quantity(ax, analyses, key, ylabel, direction=1):
    """A stroboscopic quantity at each run's main turning density against cycle."""
    drawn = False
    for k, analysis in enumerate(analyses):
        rows = analysis.strobe_group(direction)
        if rows:
            ax.plot(
                [r["cycle_b"] for r in rows],
                [r[key] for r in rows],
                "o-",
                ms=2.5,
                lw=0.9,
                color=f"C{k}",
                label=rf"{analysis.label}, $\rho={rows[0]['rho_turn']:.4g}$",
            )
            drawn = True
    if not drawn:
        unavailable(ax, "no stroboscopic series")
        return None
    ax.set_ylabel(ylabel)
    cycle_axis(ax)
    return ax


def plot_orientation_series(ax, analysis):
    """<cos dtheta> at rho_t against cycle: to the last visit and to the previous visit.

    The last visit is never compared with itself: the "to the last visit" curve leaves
    out the row whose later frame is the last visit (it would read 1 by definition), and
    says so in the legend when that leaves no point (a run with two visits).
    """
    rows = analysis.strobe_group(1)
    if not rows:
        unavailable(ax, "no stroboscopic series (needs >= 2 visits of the turning density)")
        return None
    last_frame = rows[-1]["frame_b"]
    to_last = [r for r in rows if r["frame_b"] != last_frame]
    if to_last:
        ax.plot(
            [r["cycle_b"] for r in to_last],
            [r["mean_cos_dtheta_last"] for r in to_last],
            "o-",
            ms=3,
            lw=0.9,
            label="to the last visit",
        )
    else:
        ax.plot([], [], "o-", ms=3, lw=0.9, label="to the last visit: needs >= 3 visits")
    ax.plot(
        [r["cycle_b"] for r in rows],
        [r["mean_cos_dtheta"] for r in rows],
        "s--",
        ms=3,
        lw=0.9,
        label="to the previous visit",
    )
    cycle_axis(ax)
    ax.ticklabel_format(axis="y", useOffset=False)  # values near 1 read as they are
    ax.set_ylabel(r"$\langle\cos\Delta\theta\rangle$")
    ax.legend(fontsize="x-small")
    return ax


def plot_frame_series(ax, analysis):
    """f_b between consecutive frames, with the frame's density on a twin axis."""
    rows = analysis.frame_series_rows
    if len(rows) < 2:
        unavailable(ax, "no frame series (fewer than two frames, or over --max-frames)")
        return None
    frames = [r["frame"] for r in rows]
    ax.plot(frames, [r["f_b"] for r in rows], "-", color="C3", lw=0.9)
    ax.set_xlabel("frame")
    ax.set_ylabel("$f_b$", color="C3")
    ax.tick_params(axis="y", labelcolor="C3")
    twin = ax.twinx()
    twin.plot(frames, [r["rho"] for r in rows], "-", color="0.5", lw=0.8)
    twin.set_ylabel(RHO_LABEL, color="0.4")
    twin.tick_params(axis="y", labelcolor="0.4")
    return ax


def plot_strobe_msd(ax, analysis):
    """Stroboscopic <dr^2> against cycle at every turning density of the run."""
    rows = analysis.strobe_rows
    if not rows:
        unavailable(ax, "no stroboscopic series")
        return None
    keys = list(dict.fromkeys((r["rho_turn"], r["direction"]) for r in rows))
    for k, (rho, direction) in enumerate(keys):
        mine = [r for r in rows if (r["rho_turn"], r["direction"]) == (rho, direction)]
        ax.plot(
            [r["cycle_b"] for r in mine],
            [r["msd"] for r in mine],
            "o-",
            ms=3,
            lw=0.9,
            color=f"C{k}",
            label=rf"$\rho={rho:.4g}$ " + ("max" if direction == 1 else "min"),
        )
    cycle_axis(ax)
    ax.set_ylabel(r"$\langle dr^2\rangle\ [\sigma^2]$")
    ax.legend(fontsize="x-small")
    return ax


def plot_hysteresis(ax, analysis):
    """dP(rho) of the last complete cycle, the monomer-stress densities marked."""
    rows = analysis.hysteresis_rows
    if not rows:
        unavailable(ax, "no complete cycle")
        return None
    ax.plot([r["rho"] for r in rows], [r["dP"] for r in rows], "-", color="C0", lw=1.1)
    ax.axhline(0.0, color="0.6", lw=0.8)
    for k, row in enumerate(analysis.stress[0]):
        mark_density(ax, row["rho"], color=f"C{k + 1}", style="--")
    ax.set_xlabel(RHO_LABEL)
    ax.set_ylabel(DP_LABEL)
    ax.set_title(f"{analysis.label}, cycle {rows[0]['cycle']}", fontsize="small")
    return ax


def unjammed_stress(row, p_j):
    """Whether a monomer-stress row is at an unjammed density: P <= ``p_j`` on both
    branches, or dP_m with no spread (its histogram would be a spike of height
    1 / bin width, some 1e8 on a log axis, that flattens every other curve)."""
    pressure = max(abs(row["P_compression"]), abs(row["P_decompression"]))
    spread = row["std_dP_m"]
    return bool(pressure <= p_j or not np.isfinite(spread) or spread <= 0.0)


def plot_stress_histograms(ax, analysis, bins=60):
    """Distributions of dP_m at the shared frame densities, labelled by drho.

    Densities where the packing is unjammed (:func:`unjammed_stress`) get no
    histogram: a dotted line at their median dP_m and a legend entry saying why, so
    that the y range is the jammed distributions'.
    """
    rows, samples = analysis.stress
    if not rows:
        unavailable(ax, "no frames on both branches at one density")
        return None
    jammed = 0
    for k, row in enumerate(rows):
        label = rf"$\Delta\rho={row['delta_rho']:.2g}$"
        if unjammed_stress(row, analysis.p_j):
            ax.axvline(
                row["median_dP_m"],
                color=f"C{k + 1}",
                ls=":",
                lw=1.2,
                label=label + rf": unjammed ($P\leq P_J$ = {analysis.p_j:g})" "\n"
                r"$\Delta P_m\approx0$: a line at its median, no histogram",
            )
            continue
        ax.hist(
            samples[f"dP_m_{k}"],
            bins=bins,
            histtype="step",
            density=True,
            color=f"C{k + 1}",
            label=label,
        )
        jammed += 1
    if jammed:
        ax.set_yscale("log")
        ax.yaxis.set_minor_formatter(NullFormatter())
        low, high = ax.get_ylim()
        ax.set_ylim(low, high * 30.0)  # room for the legend above the peaks
    else:
        ax.set_yticks([])
        ax.set_title("every density unjammed: no distribution to draw", fontsize="small")
    ax.set_xlabel(r"$\Delta P_m\ [\epsilon\,\sigma^{-2}]$")
    ax.set_ylabel(r"probability density of $\Delta P_m$")
    ax.legend(fontsize="x-small", loc="upper left")
    if not rows[0]["precise"]:
        ax.set_title("float32 frames: unreliable", fontsize="small", color="C3")
    return ax
