"""Drawing primitives for run figures: ring snapshots, defect maps, rods, curves.

Rings are drawn as closed polylines through their monomers, unwrapped across the
periodic boundary and placed with their centre in the box; a ring that sticks out of
the box is drawn again at its periodic images and the axes are clipped to the box,
so no ring is split with a line through it. Every function draws on a given
matplotlib axes and returns what a colourbar or legend needs.
"""

import numpy as np
from matplotlib import colormaps
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.lines import Line2D

from openmm_rings.analysis import DEFECT_COLORS, unwrap_rings
from openmm_rings.geometry import wrap

OTHER_COLOR = "grey"


def _truncated(name, high=0.85):
    """A colour map without its palest end, so that thin lines stay visible on white."""
    return ListedColormap(colormaps[name](np.linspace(0.0, high, 256)), name=f"{name}_dark")


LINE_CMAP = _truncated("plasma")
"""Colour map of per-ring scalars drawn as lines (asphericity)."""
ROD_CMAP = _truncated("viridis")
"""Colour map of rods coloured by cos(dtheta)."""
RHO_LABEL = r"$\rho\ [\sigma^{-2}]$"
P_LABEL = r"$P\ [\epsilon\,\sigma^{-2}]$"
B_LABEL = r"$B = \rho\,\mathrm{d}P/\mathrm{d}\rho\ [\epsilon\,\sigma^{-2}]$"
DP_LABEL = r"$\Delta P = P_\mathrm{dec} - P_\mathrm{comp}\ [\epsilon\,\sigma^{-2}]$"
CYCLE_LABEL = r"cycle $C_n$"
NDEF_LABEL = r"$N_\mathrm{def} = \sum_{z\neq 6}|6-z|/2$"
"""N_def as a formula (SPEC section 6): sum of |q|/2, q = 6 - z, over rings with z != 6."""
NDEF_MEANING = r"$N_\mathrm{def}$: defect content $\sum|q|/2$, $q=6-z$, over rings with $z\neq6$"
"""What N_def means, for a legend title."""


def ring_outlines(positions, ring_index, box_length):
    """Closed outlines of every ring, with periodic copies of rings crossing an edge.

    Parameters
    ----------
    positions : array_like, shape (N, 2) or (N, 3)
        Monomer coordinates (reduced units), wrapped or not.
    ring_index : array_like of int, shape (N,)
        Ring of each monomer.
    box_length : float
        Side L of the square box.

    Returns
    -------
    outlines : list of ndarray, shape (n_i + 1, 2)
        Closed polylines (first vertex repeated at the end).
    owner : ndarray of int
        The ring each outline draws.
    """
    drawn = unwrap_rings(positions, ring_index, box_length)
    ring_index = np.asarray(ring_index)
    counts = np.bincount(ring_index)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    centers = np.add.reduceat(drawn, starts, axis=0) / counts[:, None]
    drawn = drawn + (wrap(centers, box_length) - centers)[ring_index]
    low = np.minimum.reduceat(drawn, starts, axis=0)
    high = np.maximum.reduceat(drawn, starts, axis=0)
    outlines, owner = [], []
    for ring, (start, count) in enumerate(zip(starts, counts, strict=True)):
        ring_xy = drawn[start : start + count]
        closed = np.concatenate((ring_xy, ring_xy[:1]))
        shifts = [
            [0.0]
            + [box_length] * bool(low[ring, axis] < 0)
            + [-box_length] * bool(high[ring, axis] > box_length)
            for axis in (0, 1)
        ]
        for dx in shifts[0]:
            for dy in shifts[1]:
                outlines.append(closed + np.array([dx, dy]))
                owner.append(ring)
    return outlines, np.asarray(owner, dtype=np.int64)


def set_box(ax, box_length, labels=True):
    """Square axes clipped to the box [0, L)^2, with the box drawn."""
    ax.set_xlim(0.0, box_length)
    ax.set_ylim(0.0, box_length)
    ax.set_aspect("equal")
    if labels:
        ax.set_xlabel(r"$x\ [\sigma]$")
        ax.set_ylabel(r"$y\ [\sigma]$")
    else:
        ax.set_xticks([])
        ax.set_yticks([])


def draw_rings(
    ax,
    positions,
    ring_index,
    box_length,
    values=None,
    colors=None,
    cmap="viridis",
    norm=None,
    fill=False,
    linewidth=0.8,
):
    """Draw every ring of one frame.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    positions, ring_index, box_length
        As for :func:`ring_outlines`.
    values : array_like, shape (n_rings,), optional
        A scalar per ring, coloured through ``cmap`` and ``norm``.
    colors : sequence, optional
        A colour per ring (instead of ``values``); black when both are omitted.
    cmap, norm
        Colour map and normalisation for ``values``.
    fill : bool
        Fill the rings with their colour (a thin dark outline is kept).
    linewidth : float
        Outline width in points.

    Returns
    -------
    matplotlib.collections.Collection
        The drawn rings (a colourbar can be made from it when ``values`` is given).
    """
    outlines, owner = ring_outlines(positions, ring_index, box_length)
    kind = PolyCollection if fill else LineCollection
    collection = kind(outlines, linewidths=linewidth)
    if values is not None:
        values = np.asarray(values, dtype=np.float64)
        collection.set_array(values[owner])
        collection.set_cmap(cmap)
        collection.set_norm(norm if norm is not None else Normalize(*_finite_range(values)))
        if fill:
            collection.set_edgecolor((0.1, 0.1, 0.1, 0.6))
    else:
        per_ring = list(colors) if colors is not None else ["black"] * (owner.max() + 1)
        chosen = [per_ring[k] for k in owner]
        if fill:
            collection.set_facecolor(chosen)
            collection.set_edgecolor((0.1, 0.1, 0.1, 0.6))
        else:
            collection.set_color(chosen)
    ax.add_collection(collection)
    set_box(ax, box_length, labels=False)
    return collection


def coordination_colors(coordination):
    """Defect-map colour of each ring: z = 5 red, 6 green, 7 blue, any other grey."""
    return [DEFECT_COLORS.get(int(z), OTHER_COLOR) for z in coordination]


def coordination_legend(ax, coordination, **kwargs):
    """Legend of the defect-map colours with the number of rings of each z."""
    z = np.asarray(coordination)
    entries = [(5, "red"), (6, "green"), (7, "blue")]
    handles = [
        Line2D([], [], color=color, lw=2, label=f"$z={value}$ ({int(np.sum(z == value))})")
        for value, color in entries
    ]
    others = int(np.sum((z < 5) | (z > 7)))
    handles.append(Line2D([], [], color=OTHER_COLOR, lw=2, label=f"other $z$ ({others})"))
    options = {
        "loc": "upper center",
        "bbox_to_anchor": (0.5, 0.0),
        "ncol": 4,
        "fontsize": "x-small",
        "frameon": False,
        "handlelength": 1.2,
        "columnspacing": 1.0,
    }
    options.update(kwargs)
    return ax.legend(handles=handles, **options)


def draw_defect_map(ax, run, frame, structure, legend=True, linewidth=0.8):
    """Rings of a frame coloured by Voronoi coordination, with a legend of counts."""
    collection = draw_rings(
        ax,
        run.positions(frame),
        run.ring_index,
        run.box_length(frame),
        colors=coordination_colors(structure.coordination),
        linewidth=linewidth,
    )
    if legend:
        coordination_legend(ax, structure.coordination)
    return collection


def draw_rods(
    ax,
    structures,
    values=None,
    weights=None,
    scale=2.0,
    cmap="viridis",
    norm=None,
    alpha=0.7,
    linewidth=0.8,
):
    """Superpose the rod representation of several frames (same box).

    Each ring is a segment through its centre along its principal axis, of length
    ``scale * sqrt(l1)`` (times its weight, if given).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    structures : sequence of FrameStructure
        Frames to superpose; the first one's box is drawn.
    values : sequence of array_like, optional
        Per frame, a colour value per ring.
    weights : sequence of array_like, optional
        Per frame, a length factor per ring.
    scale, cmap, norm, alpha, linewidth
        Drawing options.

    Returns
    -------
    matplotlib.collections.LineCollection
    """
    segments, colours, box = [], [], structures[0].box_length
    for k, structure in enumerate(structures):
        half = 0.5 * scale * np.sqrt(structure.eigenvalues[:, 0])
        if weights is not None:
            half = half * np.asarray(weights[k], dtype=np.float64)
        offset = half[:, None] * structure.directions
        segments.append(np.stack((structure.centers - offset, structure.centers + offset), axis=1))
        if values is not None:
            colours.append(np.asarray(values[k], dtype=np.float64))
    rods = LineCollection(np.concatenate(segments), linewidths=linewidth, alpha=alpha)
    if values is not None:
        rods.set_array(np.concatenate(colours))
        rods.set_cmap(cmap)
        rods.set_norm(norm if norm is not None else Normalize(0.0, 1.0))
    else:
        rods.set_color("black")
    ax.add_collection(rods)
    set_box(ax, box, labels=False)
    return rods


def mark_density(ax, rho, label=None, color="0.3", style=":"):
    """A vertical line at a density, optionally labelled in the legend."""
    if rho is not None and np.isfinite(rho):
        ax.axvline(rho, color=color, linestyle=style, linewidth=1.0, label=label)


def unavailable(ax, reason):
    """Blank axes that say why the panel could not be drawn."""
    ax.text(
        0.5,
        0.5,
        reason,
        ha="center",
        va="center",
        wrap=True,
        fontsize="small",
        transform=ax.transAxes,
        color="0.35",
    )
    ax.set_xticks([])
    ax.set_yticks([])


def panel_label(ax, text):
    """A bold panel letter in the top-left corner, outside the data."""
    ax.text(-0.02, 1.02, text, transform=ax.transAxes, fontweight="bold", ha="right", va="bottom")


def _finite_range(values):
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return 0.0, 1.0
    low, high = float(finite.min()), float(finite.max())
    return (low, high) if high > low else (low, low + 1.0)
