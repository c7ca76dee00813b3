"""Sizes of a curve: centroid, RMS radius and second moments (principal axes), at any scale.

Squares of coordinates beyond ``2**+-256`` overflow or underflow; these helpers rescale by
powers of two (exactly, :mod:`linkage_lab.core.magnitudes`) where that matters.
"""

from __future__ import annotations

import numpy as np

from ..core.magnitudes import largest_coordinate, rescaling_exponent, times_power_of_two
from .input import as_points

__all__ = ["centroid", "rms_radius", "principal_moments"]


def _unit_sized(z):
    """``z`` divided by a power of two near its largest coordinate if that is beyond 2**+-256, and the exponent.

    Exact (see :mod:`linkage_lab.core.magnitudes`): ``z == times_power_of_two(w, exponent)``.
    """
    exponent = int(rescaling_exponent(largest_coordinate(z)))
    return (times_power_of_two(z, -exponent) if exponent else z), exponent


def _rms(values):
    """Root mean square of non-negative values, without squaring 1e300 into inf or 1e-300 into 0."""
    exponent = int(rescaling_exponent(np.max(values, initial=0.0)))
    return float(np.ldexp(np.sqrt(np.mean(np.ldexp(values, -exponent) ** 2)), exponent))


def centroid(curve):
    """The mean of the points, as a complex number (computed without overflow at any scale).

    Parameters
    ----------
    curve : complex array_like of shape (n,), or real of shape (n, 2) (x, y columns)
        At least one point, all finite.

    Returns
    -------
    complex

    Raises
    ------
    CurveError
        For no points, NaN or inf, or what is not points (:func:`.input.as_points`).

    Examples
    --------
    >>> centroid([[0, 0], [2, 0], [2, 2], [0, 2]])
    (1+1j)
    """
    w, exponent = _unit_sized(as_points(curve, "points", min_points=1))
    return complex(times_power_of_two(w.mean(), exponent))


def rms_radius(curve):
    """RMS distance of the points from their centroid (in the curve's units, at any scale).

    Parameters
    ----------
    curve : complex ndarray of shape (n,) or real ndarray of shape (n, 2)
        At least one point, all finite.

    Returns
    -------
    float

    Raises
    ------
    CurveError
        For no points, NaN or inf, or what is not points (:func:`.input.as_points`).

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> round(rms_radius(2 * np.exp(1j * t)), 12)
    2.0
    >>> round(rms_radius(np.column_stack([2 * np.cos(t), 2 * np.sin(t)])), 12)   # (x, y) columns
    2.0
    """
    w, exponent = _unit_sized(as_points(curve, "points", min_points=1))
    return float(np.ldexp(_rms(np.abs(w - w.mean())), exponent))


def principal_moments(points, weights=None):
    """Centroid and second moments of points (of each row, along the last axis), in complex form.

    With ``d = z - centre`` the points from their (weighted) centroid, ``moment = mean(w d**2)``
    is ``(Ixx - Iyy) + 2i Ixy`` and ``spread = mean(w |d|**2)`` is ``Ixx + Iyy`` (means weighted by
    ``w``). So the principal second moments are ``(spread +- |moment|) / 2``, and the major
    principal axis points along ``exp(0.5j * angle(moment))``: the direction of the line that the
    points are, in the least-squares sense, nearest to.

    Parameters
    ----------
    points : complex ndarray of shape (..., n)
        Finite; rescale points beyond ``2**+-256`` first, whose squares overflow.
    weights : ndarray of shape (..., n), optional
        Non-negative, not all zero (default all equal): for instance the lengths of a polygon's
        sides, with ``points`` their midpoints, for the polygon as a uniform wire.

    Returns
    -------
    centre : complex or ndarray of shape (...)
    moment : complex or ndarray of shape (...)
    spread : float or ndarray of shape (...)

    Examples
    --------
    Points on the line at 45 degrees: all the spread is along the major axis.

    >>> centre, moment, spread = principal_moments(np.array([0, 1 + 1j, 2 + 2j, 3 + 3j]))
    >>> complex(centre), round(float(np.degrees(np.angle(moment) / 2)), 9), bool(np.isclose(abs(moment), spread))
    ((1.5+1.5j), 45.0, True)
    """
    z = np.asarray(points)
    if weights is None:
        centre = z.mean(axis=-1)
        d = z - centre[..., None]
        return centre, np.mean(d * d, axis=-1), np.mean(d.real ** 2 + d.imag ** 2, axis=-1)
    w = np.asarray(weights)
    total = w.sum(axis=-1)
    centre = np.sum(w * z, axis=-1) / total
    d = z - centre[..., None]
    return centre, np.sum(w * d * d, axis=-1) / total, np.sum(w * (d.real ** 2 + d.imag ** 2), axis=-1) / total
