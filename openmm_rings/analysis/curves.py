"""Curves along a run (P, Z, chi_a against rho): bulk modulus, jamming, buckling, hysteresis.

A run is a sequence of quasistatic steps with density rho (monomers / L^2) and
observables such as the pressure P (reduced units). A branch is a stretch of steps of
one direction: compression (rho increasing, ``direction = +1``) or decompression
(rho decreasing, ``direction = -1``). The per-branch functions take the arrays of one
branch (a run directory's legs are cut by :func:`openmm_rings.results.legs.branches`)
and check that rho is strictly monotonic in the expected direction.
"""

import numpy as np

JAMMING_PRESSURE = 1e-6
"""Default P_J: a state is jammed when its pressure exceeds this (reduced units)."""

REFERENCE_PRESSURE = 1e-3
"""Default P_ref of :func:`value_at_pressure`: a small pressure that a compression with
alpha = 0.998 reaches one to three steps past rho_J (P there is 1e-4 to 4e-4 at 100
rings), so Z there compares networks at one distance from jamming (reduced units)."""

COMPRESSION = 1
"""Direction of a compression branch (rho increasing)."""
DECOMPRESSION = -1
"""Direction of a decompression branch (rho decreasing)."""


def _series(name, values, size=None):
    array = np.asarray(values, dtype=np.float64)
    if array.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {array.shape}")
    if size is not None and array.shape[0] != size:
        raise ValueError(f"{name} has {array.shape[0]} samples, rho has {size}")
    return array


def _branch(rho, direction=None):
    """Validate rho of one branch: 1-D, at least two samples, strictly monotonic."""
    rho = _series("rho", rho)
    steps = np.diff(rho)
    if rho.shape[0] < 2 or not (np.all(steps > 0) or np.all(steps < 0)):
        raise ValueError("rho must be one branch: two or more strictly monotonic densities")
    found = COMPRESSION if steps[0] > 0 else DECOMPRESSION
    if direction is not None and found != direction:
        kind = "compression" if direction == COMPRESSION else "decompression"
        raise ValueError(f"rho must be a {kind} branch")
    return rho


def bulk_modulus(rho, pressure):
    """Bulk modulus B = rho dP/drho along one branch.

    dP/drho is taken with ``np.gradient`` on the branch's own (non-uniform) densities:
    second-order central differences inside, second-order one-sided at the two ends
    (first order for a two-sample branch). It is exact where P is quadratic in rho
    over the three samples used.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Densities of one branch, strictly monotonic.
    pressure : array_like, shape (n,)
        Pressure at each density (reduced units).

    Returns
    -------
    ndarray, shape (n,)
        B (reduced pressure units).
    """
    rho = _branch(rho)
    pressure = _series("pressure", pressure, rho.shape[0])
    order = 2 if rho.shape[0] >= 3 else 1
    return rho * np.gradient(pressure, rho, edge_order=order)


def _first(mask):
    hits = np.flatnonzero(mask)
    return int(hits[0]) if hits.size else None


def jamming_density(rho, pressure, p_j=JAMMING_PRESSURE):
    """Jamming density rho_J: the first density of a compression branch with P > P_J.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Densities of one compression branch, strictly increasing.
    pressure : array_like, shape (n,)
        Pressure at each density (reduced units).
    p_j : float
        Jamming threshold P_J (reduced units).

    Returns
    -------
    float
        rho_J; NaN if P never exceeds P_J. A branch that starts jammed returns its
        first density, which then marks no transition.
    """
    rho = _branch(rho, COMPRESSION)
    index = _first(_series("pressure", pressure, rho.shape[0]) > p_j)
    return float("nan") if index is None else float(rho[index])


def unjamming_density(rho, pressure, p_j=JAMMING_PRESSURE):
    """Unjamming density: the first density of a decompression branch with P <= P_J.

    Along decompression rho decreases; this is the first state (highest density) at
    which P no longer exceeds P_J, the mirror of :func:`jamming_density`. The last
    jammed state is the sample before it.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Densities of one decompression branch, strictly decreasing.
    pressure : array_like, shape (n,)
        Pressure at each density (reduced units).
    p_j : float
        Jamming threshold P_J (reduced units).

    Returns
    -------
    float
        The unjamming density; NaN if P stays above P_J. A branch that starts
        unjammed returns its first density.
    """
    rho = _branch(rho, DECOMPRESSION)
    index = _first(_series("pressure", pressure, rho.shape[0]) <= p_j)
    return float("nan") if index is None else float(rho[index])


def z_at_jamming(rho, pressure, contact_number, p_j=JAMMING_PRESSURE):
    """Z_J: the mean contact number at the jamming density of a compression branch.

    Parameters
    ----------
    rho, pressure : array_like, shape (n,)
        As for :func:`jamming_density`.
    contact_number : array_like, shape (n,)
        Z at each density.
    p_j : float
        Jamming threshold P_J (reduced units).

    Returns
    -------
    float
        Z at the first sample with P > P_J; NaN if there is none.
    """
    rho = _branch(rho, COMPRESSION)
    index = _first(_series("pressure", pressure, rho.shape[0]) > p_j)
    contact_number = _series("contact_number", contact_number, rho.shape[0])
    return float("nan") if index is None else float(contact_number[index])


def jamming_onsets(pressure, p_j=JAMMING_PRESSURE):
    """Samples of a compression branch where it jams: P > P_J after a sample with P <= P_J.

    The first onset is SPEC's rho_J. A marginal jammed state can unjam on further
    compression (the next minimum is a rearranged, floppy packing); the branch then jams
    again later, and only the last onset may hold to the branch's end.

    Parameters
    ----------
    pressure : array_like, shape (n,)
        Pressure along one compression branch, in order (reduced units).
    p_j : float
        Jamming threshold P_J (reduced units).

    Returns
    -------
    onsets : ndarray of int64, shape (k,)
        Indices of the onsets, increasing (the first sample counts when it is jammed).
    held : bool
        Whether P stays above P_J from the last onset to the branch's end (False without
        an onset).
    """
    above = _series("pressure", pressure) > p_j
    onsets = np.flatnonzero(above & ~np.concatenate(([False], above[:-1])))
    held = bool(onsets.size) and bool(above[onsets[-1]:].all())
    return onsets, held


def value_at_pressure(pressure, values, p_ref=REFERENCE_PRESSURE, start=0):
    """A series interpolated at P = p_ref, linearly in log P, where P first reaches p_ref.

    Parameters
    ----------
    pressure : array_like, shape (n,)
        Pressure along one compression branch, in order (reduced units).
    values : array_like, shape (n,)
        The series (e.g. Z) at each sample.
    p_ref : float
        Reference pressure, > 0 (reduced units).
    start : int
        First sample searched (e.g. the onset from which the branch stays jammed).

    Returns
    -------
    float
        ``values`` between the first two consecutive samples a, a + 1 >= ``start`` with
        0 < P_a < p_ref <= P_(a+1); NaN if there are none, so a ``start`` sample already at
        or above p_ref gives NaN (no sample brackets p_ref from below).
    """
    pressure = _series("pressure", pressure)
    values = _series("values", values, pressure.shape[0])
    if not p_ref > 0.0:
        raise ValueError(f"p_ref must be > 0, got {p_ref}")
    if not 0 <= start < pressure.shape[0]:
        raise ValueError(f"start must lie in [0, {pressure.shape[0] - 1}], got {start}")
    reached = _first(pressure[start:] >= p_ref)
    if reached is None or reached == 0 or not pressure[start + reached - 1] > 0.0:
        return float("nan")
    b = start + reached
    a = b - 1
    weight = np.log(p_ref / pressure[a]) / np.log(pressure[b] / pressure[a])
    return float(values[a] + weight * (values[b] - values[a]))


def held_jamming(rho, pressure, contact_number, p_j=JAMMING_PRESSURE,
                 p_ref=REFERENCE_PRESSURE):
    """Where a compression branch jams for good, Z there and Z at P = p_ref after it.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Densities of one compression branch, strictly increasing.
    pressure, contact_number : array_like, shape (n,)
        P (reduced units) and Z at each density.
    p_j : float
        Jamming threshold P_J (reduced units).
    p_ref : float
        Reference pressure of :func:`value_at_pressure` (reduced units).

    Returns
    -------
    rho_held : float
        Density of the last onset (:func:`jamming_onsets`) when P stays above P_J from it
        to the branch's end; equal to rho_J when the first jamming holds.
    z_held : float
        Z there.
    z_ref : float
        Z at P = p_ref from that onset on.

    All three are NaN when the branch does not end jammed.
    """
    rho = _branch(rho, COMPRESSION)
    pressure = _series("pressure", pressure, rho.shape[0])
    contact_number = _series("contact_number", contact_number, rho.shape[0])
    onsets, held = jamming_onsets(pressure, p_j)
    if not held:
        return float("nan"), float("nan"), float("nan")
    k = int(onsets[-1])
    return (float(rho[k]), float(contact_number[k]),
            value_at_pressure(pressure, contact_number, p_ref, k))


def buckling_density(rho, chi_a, rho_j=None):
    """Buckling density rho_b: the density of the chi_a peak on a compression branch.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Densities of one compression branch, strictly increasing.
    chi_a : array_like, shape (n,)
        Asphericity susceptibility at each density; NaN samples (e.g. <a> = 0) are
        ignored.
    rho_j : float, optional
        Jamming density; if given, only densities rho > rho_j are searched (NaN
        rho_j, a branch that never jams, leaves nothing to search).

    Returns
    -------
    float
        The density of the largest chi_a sample (no interpolation between samples);
        NaN if no finite chi_a is left to search.
    """
    rho = _branch(rho, COMPRESSION)
    chi_a = _series("chi_a", chi_a, rho.shape[0])
    searched = np.isfinite(chi_a)
    if rho_j is not None:
        searched &= rho > rho_j
    if not np.any(searched):
        return float("nan")
    candidates = np.flatnonzero(searched)
    return float(rho[candidates[np.argmax(chi_a[candidates])]])


PEAK_MARGIN = 0.05
"""How far past a chi_a or B maximum (in ln rho, ~5 %) a branch must go on for the
maximum to count as a buckling density: far enough to have seen the peak's far side."""


def interior_peak(rho_peak, rho_end, margin=PEAK_MARGIN):
    """A peak density (rho_b, the B maximum) if the branch went on past it, else NaN.

    A maximum of chi_a or of B at or near a branch's last density is where the run
    stopped, not a buckling density: a compression stopped short of buckling, or one
    whose B still rises at its end, has no interior maximum to report.

    Parameters
    ----------
    rho_peak : float
        Density of the maximum (NaN passes through).
    rho_end : float
        The branch's last density.
    margin : float, optional
        The least ln(rho_end / rho_peak) for the peak to count (default
        :data:`PEAK_MARGIN`).

    Returns
    -------
    float
        ``rho_peak`` where ln(rho_end / rho_peak) >= ``margin``, else NaN.
    """
    if not np.isfinite(rho_peak) or np.log(rho_end / rho_peak) < margin:
        return float("nan")
    return float(rho_peak)


def hysteresis(rho_c, pressure_c, rho_d, pressure_d, rtol=1e-9):
    """Pressure difference dP = P_decompression - P_compression on shared densities.

    Decompression with alpha_2 = 1 / alpha_1 revisits the compression densities up
    to rounding, so densities of the two branches are matched when they agree to a
    relative tolerance ``rtol``. Only if no density matches is P_d interpolated
    linearly onto the compression densities inside the range both branches cover.

    Parameters
    ----------
    rho_c, pressure_c : array_like, shape (n_c,)
        Compression branch, rho strictly increasing.
    rho_d, pressure_d : array_like, shape (n_d,)
        Decompression branch, rho strictly decreasing.
    rtol : float
        Relative tolerance for two densities to be the same.

    Returns
    -------
    density : ndarray, shape (n,)
        The shared densities (compression values), increasing.
    delta_pressure : ndarray, shape (n,)
        P_d - P_c at those densities (reduced units); negative where compression
        pressure is higher.
    """
    rho_c = _branch(rho_c, COMPRESSION)
    pressure_c = _series("pressure_c", pressure_c, rho_c.shape[0])
    rho_d = _branch(rho_d, DECOMPRESSION)[::-1]
    pressure_d = _series("pressure_d", pressure_d, rho_d.shape[0])[::-1]
    nearest, matched = _match(rho_c, rho_d, rtol)
    if np.any(matched):
        return rho_c[matched], pressure_d[nearest[matched]] - pressure_c[matched]
    inside = (rho_c >= rho_d[0]) & (rho_c <= rho_d[-1])
    density = rho_c[inside]
    return density, np.interp(density, rho_d, pressure_d) - pressure_c[inside]


def _match(rho, sorted_rho, rtol):
    """For each ``rho``, the nearest sample of increasing ``sorted_rho`` (its index) and
    whether the two agree to the relative tolerance ``rtol``."""
    above = np.clip(np.searchsorted(sorted_rho, rho), 1, sorted_rho.shape[0] - 1)
    nearest = np.where(
        np.abs(sorted_rho[above - 1] - rho) <= np.abs(sorted_rho[above] - rho), above - 1, above
    )
    return nearest, np.abs(sorted_rho[nearest] - rho) <= rtol * np.abs(rho)


def branch_difference(rho_a, pressure_a, rho_b, pressure_b, rtol=1e-9):
    """Pressure difference P_b - P_a of two branches at the densities both visited.

    The return-point memory test: a branch run after a perturbation (an overdrive, a
    nested loop) against the same leg before it. Interior steps of every leg lie on
    one density grid, so the densities are matched exactly (to ``rtol``), never
    interpolated.

    Parameters
    ----------
    rho_a, pressure_a : array_like, shape (n_a,)
        The earlier branch (strictly monotonic rho, either direction).
    rho_b, pressure_b : array_like, shape (n_b,)
        The later branch (strictly monotonic rho, either direction).
    rtol : float
        Relative tolerance for two densities to be the same.

    Returns
    -------
    density : ndarray, shape (n,)
        The shared densities (branch a's values), increasing; empty if none.
    delta_pressure : ndarray, shape (n,)
        P_b - P_a at those densities (reduced units).
    """
    rho_a, rho_b = _branch(rho_a), _branch(rho_b)
    pressure_a = _series("pressure_a", pressure_a, rho_a.shape[0])
    pressure_b = _series("pressure_b", pressure_b, rho_b.shape[0])
    order_a, order_b = np.argsort(rho_a), np.argsort(rho_b)
    rho_a, pressure_a = rho_a[order_a], pressure_a[order_a]
    rho_b, pressure_b = rho_b[order_b], pressure_b[order_b]
    nearest, matched = _match(rho_a, rho_b, rtol)
    return rho_a[matched], pressure_b[nearest[matched]] - pressure_a[matched]


def loop_area(rho, pressure):
    """Closed integral of P drho around a cycle (trapezoid rule).

    The samples are taken in run order and the loop is closed from the last sample
    back to the first. A cycle run as compression then decompression with the
    compression pressure above the decompression one (clockwise in the (rho, P)
    plane) gives a positive area: integral of (P_c - P_d) drho.

    Parameters
    ----------
    rho : array_like, shape (n,)
        Densities around the cycle, in run order.
    pressure : array_like, shape (n,)
        Pressure at each sample (reduced units).

    Returns
    -------
    float
        The loop area (reduced pressure times density).
    """
    rho = _series("rho", rho)
    pressure = _series("pressure", pressure, rho.shape[0])
    closed_rho = np.append(rho, rho[0])
    closed_p = np.append(pressure, pressure[0])
    return float(np.sum(0.5 * (closed_p[1:] + closed_p[:-1]) * np.diff(closed_rho)))
