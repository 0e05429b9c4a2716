"""Monomer-mediated Voronoi tessellation of ring assemblies and topological defects.

A ring's Voronoi cell is the union of the Voronoi cells of its monomers (SPEC section 6,
the paper's appendix), so deformed rings are handled without centre-of-mass generators.
Rings i != j are Voronoi neighbours when their cells share a boundary. From the
neighbour list: coordination z (distinct neighbours), charge q = 6 - z, defect content
sum |q| / 2 over rings with z != 6 (a 5-7 pair counts 1, a 4-8 pair 2).

Two constructions with the same results interface:

- :class:`GridVoronoi`, the paper's scheme: a G x G grid of points labelled by the ring of
  the nearest monomer (minimum image); neighbours from 4-connected grid points.
- :class:`MonomerVoronoi`, exact: ``scipy.spatial.Voronoi`` of the monomers and their
  periodic images; neighbours from shared Voronoi edges.

They agree when the grid spacing L / G is small compared with every ring-ring
boundary; the grid misses boundaries shorter than about the grid spacing.
"""

import numpy as np
from scipy.spatial import Voronoi, cKDTree

from openmm_rings.geometry import wrap

from ._common import require_computed, unique_pairs
from .shape import _gyration, _rings

DEFECT_COLORS = {5: "red", 6: "green", 7: "blue"}
"""Colour of a ring of coordination z in defect maps; other z are drawn grey."""

_OTHER_COLOR = "grey"


class _RingVoronoi:
    """Results shared by the Voronoi constructions: topology, cell areas, defect map."""

    def __init__(self):
        self._neighbors = None
        self._cell_areas = None
        self._rings = None

    def _store(self, rings, neighbors, cell_areas):
        self._rings = rings
        self._neighbors = neighbors
        self._cell_areas = cell_areas

    @property
    def neighbors(self):
        """(M, 2) int64 Voronoi neighbour pairs (i, j), i < j, sorted, without repeats."""
        return require_computed(self._neighbors, self, "neighbors")

    @property
    def coordination(self):
        """(n_rings,) int64 coordination z, the number of distinct Voronoi neighbours."""
        n_rings = require_computed(self._rings, self, "coordination").counts.size
        return np.bincount(self.neighbors.ravel(), minlength=n_rings)

    @property
    def charge(self):
        """(n_rings,) int64 topological charge q = 6 - z."""
        return 6 - self.coordination

    @property
    def defects(self):
        """(n_rings,) bool, True for rings with z != 6."""
        return self.coordination != 6

    @property
    def defect_content(self):
        """Defect content sum |q| / 2 over rings with z != 6 (float)."""
        return float(np.abs(self.charge).sum() / 2.0)

    @property
    def cell_areas(self):
        """(n_rings,) area of each ring's Voronoi cell (reduced units); they sum to L^2."""
        return require_computed(self._cell_areas, self, "cell_areas")

    def plot(self, ax, linewidth=1.0):
        """Defect map: each ring as a closed polyline coloured by its coordination.

        z = 5 red, 6 green, 7 blue (:data:`DEFECT_COLORS`), any other z grey. Rings
        crossing the boundary are drawn whole around their wrapped centre, so they may
        stick out of the box.

        Parameters
        ----------
        ax : matplotlib.axes.Axes
            Where to draw.
        linewidth : float
            Line width in points.

        Returns
        -------
        matplotlib.collections.LineCollection
            The drawn rings, in ring order.
        """
        from matplotlib.collections import LineCollection

        rings = require_computed(self._rings, self, "plot")
        shift = rings.centers - wrap(rings.centers, rings.box_length)
        drawn = rings.unwrapped - shift[rings.ring]
        stops = rings.starts + rings.counts
        outlines = [
            np.concatenate((drawn[start:stop], drawn[start : start + 1]))
            for start, stop in zip(rings.starts, stops, strict=True)
        ]
        colors = [DEFECT_COLORS.get(int(z), _OTHER_COLOR) for z in self.coordination]
        collection = LineCollection(outlines, colors=colors, linewidths=linewidth)
        ax.add_collection(collection)
        ax.set_xlim(0.0, rings.box_length)
        ax.set_ylim(0.0, rings.box_length)
        ax.set_aspect("equal")
        return collection


class GridVoronoi(_RingVoronoi):
    """Grid-based monomer Voronoi tessellation (the paper's appendix).

    The box is covered by G x G grid points at ((k + 0.5) L / G, (l + 0.5) L / G),
    k, l = 0 .. G - 1: cell-centred, so the grid is symmetric in the box and no point
    lies on the periodic boundary. Each point takes the ring of its nearest monomer
    under the minimum image (``cKDTree`` with ``boxsize=L``); a point equidistant from
    two monomers goes to whichever the tree returns. Rings are neighbours when two
    4-connected grid points (periodic wrap) carry their labels. The grid spacing
    L / G should be well below the monomer spacing (the paper: L / G about sigma); a
    ring that owns no grid point gets z = 0. G = 1000 with N = 1e5 monomers takes
    about 1 s on one core and some 50 MB of memory.

    Parameters
    ----------
    grid : int
        G, grid points per box side (default 1000, the paper's).
    workers : int
        Threads for the nearest-monomer query (``-1``: all cores).

    Examples
    --------
    >>> voronoi = GridVoronoi(grid=1000).compute(positions, ring_index, L)  # doctest: +SKIP
    >>> voronoi.defect_content  # doctest: +SKIP
    """

    def __init__(self, grid=1000, workers=1):
        super().__init__()
        if int(grid) != grid or grid < 2:
            raise ValueError(f"grid must be an integer >= 2, got {grid!r}")
        self.grid = int(grid)
        self.workers = workers
        self._labels = None

    def compute(self, positions, ring_index, box_length):
        """Label the grid and find the Voronoi neighbours of one frame.

        Parameters
        ----------
        positions : array_like, shape (N, 2) or (N, 3)
            Monomer coordinates (reduced units), z = 0, wrapped or not.
        ring_index : array_like of int, shape (N,)
            Ring of each monomer, numbered 0 .. n_rings - 1, each ring's monomers
            consecutive and bonded in order.
        box_length : float
            Side L of the square periodic box (reduced units).

        Returns
        -------
        GridVoronoi
            ``self``.
        """
        rings = _rings(positions, ring_index, box_length)
        length = rings.box_length
        tree = cKDTree(wrap(rings.unwrapped, length), boxsize=length)
        axis = (np.arange(self.grid) + 0.5) * (length / self.grid)
        grid_x, grid_y = np.meshgrid(axis, axis, indexing="ij")
        points = np.column_stack((grid_x.ravel(), grid_y.ravel()))
        _, nearest = tree.query(points, workers=self.workers)
        labels = rings.ring[nearest].reshape(self.grid, self.grid)
        firsts, seconds = [], []
        for axis_index in (0, 1):
            following = np.roll(labels, -1, axis=axis_index)
            boundary = labels != following
            firsts.append(labels[boundary])
            seconds.append(following[boundary])
        neighbors = unique_pairs(np.concatenate(firsts), np.concatenate(seconds))
        pixel_area = (length / self.grid) ** 2
        areas = np.bincount(labels.ravel(), minlength=rings.counts.size) * pixel_area
        self._labels = labels
        self._store(rings, neighbors, areas)
        return self

    @property
    def labels(self):
        """(G, G) int64 ring of the nearest monomer of each grid point.

        ``labels[k, l]`` is at ((k + 0.5) L / G, (l + 0.5) L / G): the first index runs
        along x (transpose for ``imshow``).
        """
        return require_computed(self._labels, self, "labels")


class MonomerVoronoi(_RingVoronoi):
    """Exact monomer Voronoi tessellation with periodic images.

    The monomers (wrapped into [0, L)) are joined by their periodic images that fall
    within a band of width ``margin`` around the box, and ``scipy.spatial.Voronoi``
    (Qhull) tessellates the lot. The result is verified: every Voronoi vertex of a cell
    of an original monomer must have its empty circle inside the band-extended box,
    which makes those cells exact; if not, the band is doubled (up to L) and the
    tessellation redone. Rings are neighbours when monomers of two different rings
    share a Voronoi edge longer than ``min_ridge_length``; this drops the zero-length
    edges that Qhull produces where four or more monomers are co-circular. Monomers
    at exactly the same position are merged by Qhull (one of them gets no cell).

    Parameters
    ----------
    min_ridge_length : float
        Shortest shared edge that makes two rings neighbours (reduced units).
    margin : float, optional
        First band width (reduced units). Default: 1.5 max R_g + 4 L / sqrt(N),
        about the largest empty circle (a ring's interior) plus a few monomer spacings.
    """

    def __init__(self, min_ridge_length=1e-9, margin=None):
        super().__init__()
        self.min_ridge_length = float(min_ridge_length)
        self.margin = margin

    def compute(self, positions, ring_index, box_length):
        """Tessellate one frame and find the Voronoi neighbours.

        Parameters are as for :meth:`GridVoronoi.compute`.

        Returns
        -------
        MonomerVoronoi
            ``self``.

        Raises
        ------
        RuntimeError
            If the cells cannot be verified even with a band of width L (far too few
            monomers for the box).
        """
        rings = _rings(positions, ring_index, box_length)
        length = rings.box_length
        inside = wrap(rings.unwrapped, length)
        n_monomers = inside.shape[0]
        if self.margin is None:
            radius = np.sqrt(np.trace(_gyration(rings), axis1=1, axis2=2)).max()
            margin = 1.5 * radius + 4.0 * length / np.sqrt(n_monomers)
        else:
            margin = float(self.margin)
        margin = min(margin, length)
        while True:
            points, origin = _periodic_images(inside, length, margin)
            tessellation = Voronoi(points)
            ridge_points = tessellation.ridge_points
            own = np.any(ridge_points < n_monomers, axis=1)
            ridge_points = ridge_points[own]
            ridge_vertices = np.asarray(tessellation.ridge_vertices, dtype=np.int64)[own]
            if _cells_verified(
                points, tessellation.vertices, ridge_points, ridge_vertices, length, margin
            ):
                break
            if margin >= length:
                raise RuntimeError("periodic Voronoi cells could not be verified")
            margin = min(2.0 * margin, length)
        ends = tessellation.vertices[ridge_vertices]  # (K, 2, 2)
        ring_of = rings.ring[origin[ridge_points]]  # (K, 2)
        long_enough = np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1) > self.min_ridge_length
        neighbors = unique_pairs(ring_of[long_enough, 0], ring_of[long_enough, 1])
        areas = np.zeros(rings.counts.size)
        for side in (0, 1):
            mine = ridge_points[:, side] < n_monomers
            site = points[ridge_points[mine, side]]
            edge_a = ends[mine, 0] - site
            edge_b = ends[mine, 1] - site
            triangles = 0.5 * np.abs(edge_a[:, 0] * edge_b[:, 1] - edge_a[:, 1] * edge_b[:, 0])
            areas += np.bincount(
                ring_of[mine, side], weights=triangles, minlength=rings.counts.size
            )
        self._store(rings, neighbors, areas)
        return self


def _periodic_images(inside, length, margin):
    """Monomers in [0, L) plus their images inside the band [-margin, L + margin)."""
    points = [inside]
    origin = [np.arange(inside.shape[0])]
    for shift_x in (-1, 0, 1):
        for shift_y in (-1, 0, 1):
            if shift_x == 0 and shift_y == 0:
                continue
            image = inside + length * np.array([shift_x, shift_y], dtype=np.float64)
            keep = np.all((image >= -margin) & (image < length + margin), axis=1)
            points.append(image[keep])
            origin.append(np.flatnonzero(keep))
    return np.concatenate(points), np.concatenate(origin)


def _cells_verified(points, vertices, ridge_points, ridge_vertices, length, margin):
    """Whether every cell of an original monomer is exact.

    True when those cells are bounded and the empty circle of each of their Voronoi
    vertices lies inside the extended box, so that no missing image could cut them.
    """
    if np.any(ridge_vertices < 0):
        return False
    corners = vertices[ridge_vertices]  # (K, 2, 2)
    radius = np.linalg.norm(corners - points[ridge_points[:, :1]], axis=2)[:, :, None]
    return bool(np.all(corners - radius >= -margin) and np.all(corners + radius <= length + margin))
