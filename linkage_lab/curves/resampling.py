"""Arc length along a curve: the one resampler, an evenly spaced subset, and the smoothing spline."""

from __future__ import annotations

import numpy as np
from scipy import interpolate

from ..core.checks import check_count, check_flag, check_real, check_size
from ..core.magnitudes import times_power_of_two
from ..errors import CurveError
from .input import as_curve, as_points
from .measures import _unit_sized, rms_radius

__all__ = ["resample_by_arc_length", "evenly_spaced_subset", "smooth_closed_curve", "RESAMPLE_BYTES", "SPLINE_BYTES"]

#: Working memory of :func:`resample_by_arc_length` per sample and curve, in bytes (measured: about 75).
RESAMPLE_BYTES = 100
#: Working memory of :func:`smooth_closed_curve` per sample, in bytes (measured: about 3300; the
#: spline is evaluated 20 times as densely, then resampled).
SPLINE_BYTES = 4000


def _arc_parameter(z):
    """Cumulative chord length at each point of a closed polygon, and the perimeter."""
    seg = np.abs(np.diff(np.append(z, z[0])))
    return np.concatenate([[0], np.cumsum(seg)]), seg.sum()


def _brackets(s, t):
    """Per row, ``searchsorted(s[r], t[r], side="right") - 1`` clipped to ``[0, n - 2]``, batched.

    One search of all rows at once, each scaled to [0, 1] and set 2 apart, finds the side of
    each target to within rounding; exact comparisons in the rows' own units then move each
    index to its side (rarely more than one step). ``s`` is (N, n), non-decreasing and finite
    along each row; ``t`` is (N, m).
    """
    N, n = s.shape
    lengths = np.where(s[:, -1:] > 0, s[:, -1:], 1.0)
    offset = 2.0 * np.arange(N)[:, None]
    found = np.searchsorted((s / lengths + offset).ravel(), (t / lengths + offset).ravel(), side="right")
    rows = np.arange(N)[:, None]
    idx = np.clip(found.reshape(t.shape) - 1 - rows * n, 0, n - 2)
    while True:
        up = (idx < n - 2) & (s[rows, idx + 1] <= t)
        down = (idx > 0) & (s[rows, idx] > t)
        if not (up.any() or down.any()):
            return idx
        idx = idx + up - down


def _interp(t, s, f, idx):
    """``np.interp(t, s, f)`` row by row given each target's side ``idx`` (:func:`_brackets`),
    with the same arithmetic, so the same numbers to the last bit."""
    flat = idx + (np.arange(len(s)) * s.shape[1])[:, None]     # the flattened arrays' indices: take is faster
    s_flat, f_flat = s.ravel(), f.ravel()                        # than fancy indexing by (row, column)
    s0, s1, f0, f1 = s_flat.take(flat), s_flat.take(flat + 1), f_flat.take(flat), f_flat.take(flat + 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        value = (f1 - f0) / (s1 - s0) * (t - s0) + f0
    value = np.where(t == s0, f0, value)
    return np.where(t >= s[:, -1:], f[:, -1:], value)


def resample_by_arc_length(curves, n_points=360, start=0.0, *, closed=True):
    """Resample polygons at ``n_points`` equally spaced arc lengths: closed or open, one or a batch.

    Parameters
    ----------
    curves : complex (n,) or real (n, 2); or a batch, complex (N, n) or real (N, n, 2)
        Closed polygons (a repeated closing point is dropped), or open paths if not ``closed``.
    n_points : int, default 360
    start : float, default 0.0
        Closed polygons only: where the first sample lies, as a fraction of the perimeter from
        the first point.
    closed : bool, default True
        Closed polygons: samples at ``(start + j / n_points) L``, the closing side included.
        Open paths: ``n_points`` samples from the first point to the last, both included.

    Returns
    -------
    complex ndarray of shape (n_points,), or (N, n_points) for a batch

    Raises
    ------
    CurveError
        One curve with NaN or inf or fewer than 2 distinct points; a batch with a row whose
        points all coincide (rows with NaN give NaN rows); ``start`` for an open path.

    Examples
    --------
    >>> resample_by_arc_length([0, 1, 1 + 1j, 1j], 8).round(6)[:3].tolist()
    [0j, (0.5+0j), (1+0j)]
    >>> resample_by_arc_length([0, 1, 1 + 1j, 1j], 3, closed=False).round(6).tolist()
    [0j, (1+0.5j), 1j]
    """
    start = check_real("start", start)
    closed = check_flag("closed", closed)
    if not closed and start != 0:
        raise CurveError(f"start is a point along a closed curve; an open path starts at its first point, "
                         f"got start={start!r} with closed=False")
    z, single = as_points(curves, "curve" if closed else "path", batch=True, min_points=2)
    n_points = check_size("n_points", n_points, 1, bytes_each=RESAMPLE_BYTES, times=len(z))
    if closed:
        z = np.concatenate([z, z[:, :1]], axis=1)
    seg = np.abs(np.diff(z, axis=1))
    s = np.concatenate([np.zeros((len(z), 1)), np.cumsum(seg, axis=1)], axis=1)
    finite = np.isfinite(s[:, -1])
    if np.any(s[finite, -1] <= 0):
        row = int(np.flatnonzero(finite & (s[:, -1] <= 0))[0])
        raise CurveError(f"a curve whose points all coincide cannot be resampled by arc length (row {row})")
    if closed:
        total = seg.sum(axis=1, keepdims=True)
        t = np.mod((start + np.arange(n_points) / n_points) * total, total)
    else:
        t = np.linspace(0, 1, n_points) * s[:, -1:]
    s, t = np.where(finite[:, None], s, 0.0), np.where(finite[:, None], t, 0.0)
    idx = _brackets(s, t)
    out = _interp(t, s, z.real, idx) + 1j * _interp(t, s, z.imag, idx)
    out[~finite] = np.nan
    return out[0] if single else out


def evenly_spaced_subset(points, max_points, return_weights=False):
    """Indices of at most ``max_points`` of the points, spread evenly by arc length along them.

    All the points when there are no more than ``max_points``; otherwise, for each of
    ``max_points`` equally spaced arc lengths along the closed polygon through the points (in
    their order), the point nearest it along the polygon, each point once. The first point is
    always kept. A cheap stand-in for a dense curve: O(N) time and memory.

    Parameters
    ----------
    points : complex (N,) or real (N, 2)
        Points in order along a closed curve.
    max_points : int, >= 1
    return_weights : bool, default False
        Also return how many of the points each chosen one stands for: those nearer to it
        than to any other chosen point, along the polygon.

    Returns
    -------
    indices : ndarray of int, shape (k,), k <= max_points
        Increasing indices into ``points`` (a repeated closing point is never chosen).
    weights : ndarray of int, shape (k,)
        Only if ``return_weights``: each at least 1, summing to the number of distinct-end
        points (N, or N - 1 with a repeated closing point). Fitting the chosen points with
        these weights approximates fitting all of them where they are unevenly spaced.

    Examples
    --------
    >>> evenly_spaced_subset(np.exp(2j * np.pi * np.arange(12) / 12), 4)
    array([0, 3, 6, 9])
    """
    max_points = check_count("max_points", max_points, 1, error=CurveError)
    return_weights = check_flag("return_weights", return_weights)
    z = as_curve(points, min_points=1)
    if z.size <= max_points:
        chosen = np.arange(z.size)
        return (chosen, np.ones(z.size, dtype=int)) if return_weights else chosen
    s, total = _arc_parameter(z)                      # s[N] = total closes the polygon at z[0]
    wanted = np.arange(max_points) * (total / max_points)
    after = np.clip(np.searchsorted(s, wanted), 1, z.size)
    nearer = np.where(wanted - s[after - 1] <= s[after] - wanted, after - 1, after)
    chosen = np.unique(nearer % z.size)
    chosen = chosen[np.append(True, np.diff(s[chosen]) > 0)]   # of repeated points, one
    if not return_weights:
        return chosen
    at = s[chosen]
    owner = np.searchsorted((at[:-1] + at[1:]) / 2, s[:-1], side="right")
    owner[s[:-1] > (at[-1] + total) / 2] = 0          # past the last one, nearer the first again
    return chosen, np.bincount(owner, minlength=chosen.size)


def smooth_closed_curve(points, n_points=360, smoothing=0.0):
    """Make sparse points into a smooth closed curve: a periodic cubic spline.

    The spline is parameterised by chord length and passes through the points when
    ``smoothing == 0``; a positive ``smoothing`` (scipy's ``s``, relative to the number of
    points times the squared RMS radius) lets it pass near noisy points instead. The result is
    resampled by arc length, starting at the first point.

    Parameters
    ----------
    points : complex (n,) or real (n, 2), n >= 4 distinct
    n_points : int, default 360
    smoothing : float, default 0.0

    Returns
    -------
    curve : complex ndarray of shape (n_points,)
    """
    z = as_curve(points)
    n_points = check_size("n_points", n_points, 1, bytes_each=SPLINE_BYTES)
    smoothing = check_real("smoothing (0 passes through the points)", smoothing, minimum=0, error=CurveError)
    keep = np.append(np.abs(np.diff(z)) > 0, np.abs(z[-1] - z[0]) > 0)
    z, exponent = _unit_sized(z[keep])   # the spline's sums of squares, at unit size
    s, total = _arc_parameter(z)
    closed = np.append(z, z[0])
    scale = rms_radius(z) ** 2 * len(z)
    tck, _ = interpolate.splprep([closed.real, closed.imag], u=s / total, s=smoothing * scale,
                                 per=1, k=3, quiet=2)
    u = np.linspace(0, 1, 20 * n_points, endpoint=False)
    x, y = interpolate.splev(u, tck)
    return times_power_of_two(resample_by_arc_length(x + 1j * y, n_points), exponent)
