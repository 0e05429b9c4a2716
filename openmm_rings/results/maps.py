"""Configuration panels drawn from a :class:`~openmm_rings.results.run_analysis.RunAnalysis`.

Panels that draw the rings themselves, in the box: Voronoi defect maps, rings coloured
by asphericity or coordination, rod superpositions over cycles, D2min maps; and the
frame choices behind them. A panel whose data the run lacks says so on the axes
(:func:`.plots.unavailable`) and returns None.
"""

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize

from .plots import (
    LINE_CMAP,
    NDEF_MEANING,
    ROD_CMAP,
    draw_defect_map,
    draw_rings,
    draw_rods,
    unavailable,
)


def defect_frames(analysis, rho=None):
    """First and last compression frame at a defect density: ``(rho, first, last)``."""
    run = analysis.run
    densities = [rho] if rho is not None else analysis.defect_densities
    for target in densities:
        hits = run.frames_at_density(target, direction=1)
        if hits:
            return target, hits[0], hits[-1]
    return None, None, None


def plot_defect_map(ax, analysis, hit):
    """Defect map of one ``(frame, leg)`` entry, titled with cycle, rho and N_def."""
    if hit is None:
        unavailable(ax, "no frame at a defect density")
        return None
    frame, leg = hit
    structure = analysis.structures(frame)
    draw_defect_map(ax, analysis.run, frame, structure)
    info = analysis.run.frame_info(frame)
    defects = structure.defect_content
    legend = ax.get_legend()
    if legend is not None:
        legend.set_title(NDEF_MEANING, prop={"size": "x-small"})
    ax.set_title(
        rf"cycle {leg.cycle}, $\rho={info['rho']:.4g}$, $N_\mathrm{{def}}={defects:g}$",
        fontsize="small",
    )
    return ax


def top_frames(analysis, last=None):
    """Compression turning frames at the most visited maximum density, the last ``last``."""
    run = analysis.run
    densities = run.turning_densities(1)
    if not densities:
        return None, np.zeros(0, dtype=np.int64)
    rho_t = densities[0]
    frames = run.turning_frames(1)
    rho = run.frames["rho"][np.searchsorted(run.frames["frame"], frames)]
    frames = frames[np.abs(np.log(rho / rho_t)) <= run.density_tolerance]
    return rho_t, frames if last is None else frames[-last:]


def last_top_frame(analysis):
    """The last compression turning frame at the main rho_t, or None."""
    _, frames = top_frames(analysis)
    return int(frames[-1]) if frames.size else None


def plot_configuration(ax, analysis, color="asphericity", frame=None, norm=None):
    """The last configuration at rho_t (or a given frame), coloured by a or z.

    ``norm``: the asphericity colour scale (default [0, max a] of this frame).
    """
    run = analysis.run
    frame = last_top_frame(analysis) if frame is None else frame
    if frame is None:
        unavailable(ax, "no frame at a turning point")
        return None
    structure = analysis.structures(frame)
    info = run.frame_info(frame)
    ax.set_title(rf"cycle {info['cycle']}, $\rho={info['rho']:.4g}$", fontsize="small")
    if color == "coordination":
        return draw_defect_map(ax, run, frame, structure)
    collection = draw_rings(
        ax,
        run.positions(frame),
        run.ring_index,
        run.box_length(frame),
        values=structure.asphericity,
        norm=norm or Normalize(0.0, max(float(np.nanmax(structure.asphericity)), 1e-3)),
        cmap=LINE_CMAP,
    )
    ax.figure.colorbar(collection, ax=ax, label="asphericity $a$", fraction=0.046, pad=0.02)
    return collection


def plot_rods(ax, analysis, last=10, weight_by_da=False):
    """Rods at rho_t over the last ``last`` visits, coloured by cos(dtheta) to the last.

    A run with fewer visits draws all it has and says so in the title ("all 3 visits
    (< 10)"), never "last 10".

    With ``weight_by_da`` each rod is also scaled by |da| to the previous visit
    divided by the 95th percentile of the |da| drawn, capped at 1 (so that a few large
    changes do not shrink every other rod to a dot).
    """
    rho_t, frames = top_frames(analysis)
    if frames.size < 2:
        unavailable(ax, "fewer than two visits of the turning density")
        return None
    window = frames[-last:] if not weight_by_da else frames[-last - 1 :]
    shortened = window.size < (last + 1 if weight_by_da else last)
    structures = [analysis.structures(f) for f in window]
    last_axes = structures[-1].directions
    values = [np.abs(np.einsum("ij,ij->i", s.directions, last_axes)) for s in structures]
    weights = None
    if weight_by_da:
        weights = [
            np.abs(b.asphericity - a.asphericity)
            for a, b in zip(structures[:-1], structures[1:], strict=True)
        ]
        top = float(np.nanpercentile(np.concatenate(weights), 95.0))
        if not top > 0:
            top = float(np.nanmax(np.concatenate(weights)))
        if not top > 0:
            unavailable(ax, r"$|\Delta a| = 0$ for every ring: no rod to draw")
            return None
        weights = [np.minimum(w / top, 1.0) for w in weights]
        structures, values = structures[1:], values[1:]
    low = float(np.nanpercentile(np.concatenate(values), 1.0))
    low = min(np.floor(20.0 * low) / 20.0, 0.95) if np.isfinite(low) else 0.0
    rods = draw_rods(
        ax,
        structures,
        values=values,
        weights=weights,
        norm=Normalize(low, 1.0),
        cmap=ROD_CMAP,
        alpha=0.6,
    )
    what = r"rods $\times|\Delta a|$" if weight_by_da else "rods"
    if not shortened:
        visits = f"last {len(structures)} visits"
    elif weight_by_da:
        visits = f"all {len(structures)} visits after the 1st (< {last})"  # da needs a previous
    else:
        visits = f"all {len(structures)} visits (< {last})"
    ax.set_title(rf"{what}, $\rho_t={rho_t:.4g}$, {visits}", fontsize="small")
    ax.figure.colorbar(
        ScalarMappable(rods.norm, rods.get_cmap()),
        ax=ax,
        label=r"$\cos\Delta\theta$ to the last visit",
        fraction=0.046,
        pad=0.02,
        extend="min" if low > 0 else "neither",
    )
    return rods


def d2min_choice(analysis, delta_rho=None):
    """The drho of the D2min maps: the one nearest ``delta_rho`` (default 1 % of rho_t)."""
    rows = analysis.d2min_rows
    if not rows:
        return None
    offsets = sorted({r["delta_rho"] for r in rows})
    if delta_rho is None:
        delta_rho = 0.01 * (rows[0]["rho"] + rows[0]["delta_rho"])
    return min(offsets, key=lambda d: abs(d - delta_rho))


def plot_d2min_maps(axes, analysis, delta_rho=None):
    """Forward and reverse D2min maps on two axes, one colour scale (99th percentile)."""
    chosen = d2min_choice(analysis, delta_rho)
    if chosen is None:
        for ax in axes:
            unavailable(ax, "no D2min (needs frames at rho_t - drho on both legs)")
        return None
    rows = [r for r in analysis.d2min_rows if r["delta_rho"] == chosen]
    values = {
        path: np.array([r["D2min"] for r in rows if r["path"] == path])
        for path in ("forward", "reverse")
    }
    finite = np.concatenate([v[np.isfinite(v)] for v in values.values()])
    top = float(np.percentile(finite, 99)) if finite.size else 1.0
    norm = Normalize(0.0, top if top > 0 else 1.0)
    run = analysis.run
    turning = next(r["frame_b"] for r in rows if r["path"] == "forward")
    collection = None
    for ax, path in zip(axes, ("forward", "reverse"), strict=True):
        collection = draw_rings(
            ax,
            run.positions(turning),
            run.ring_index,
            run.box_length(turning),
            values=values[path],
            cmap="magma_r",
            norm=norm,
            fill=True,
            linewidth=0.3,
        )
        arrow = (
            r"\rho_t-\Delta\rho\to\rho_t" if path == "forward" else r"\rho_t\to\rho_t-\Delta\rho"
        )
        ax.set_title(rf"{path}: ${arrow}$, $\Delta\rho={chosen:.2g}$", fontsize="small")
    axes[-1].figure.colorbar(
        collection,
        ax=list(axes),
        label=r"$D^2_\mathrm{min}\ [\sigma^2]$",
        fraction=0.046,
        pad=0.02,
        extend="max",
    )
    return collection
