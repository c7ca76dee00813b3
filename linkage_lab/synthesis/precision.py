"""Precision points: crank-rockers through given points, with or without prescribed timing.

The numerical counterpart of a Burmester solution set: many starts (random crank-rockers over
the paper's and the atlas's ranges, screened on a grid of crank angles), all refined together
by Levenberg-Marquardt with the similarity onto the points solved in closed form and an
analytic Jacobian (see :mod:`linkage_lab.synthesis._precision_fit`), and the distinct
crank-rockers found returned, best first.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..core.checks import check_angle, check_count, check_point, check_positive, check_seed
from ..core.grashof import grashof_type
from ..core.joints import coupler_points, solve_joints
from ..core.linkage import FourBar, PlacedFourBar
from ..core.similarity import Similarity
from ..errors import LinkageLabError
from ._precision_fit import Problem, initial_unknowns, refine, screen_starts

__all__ = ["PrecisionSolution", "max_exact_points", "solve_precision_points", "check_precision_points",
           "check_timing", "as_pivot", "check_constraints", "linkage_size", "constraint_violations"]

#: How many of the nearly converged starts are refined on without the stall rule, when no
#: start passes the points within ``tol`` yet.
POLISHED = 4
#: When no start of the first round passes points that can be passed exactly, a second round
#: (fresh starts) of this many times as many.
SECOND_ROUND = 2


@dataclass(frozen=True)
class PrecisionSolution:
    """One crank-rocker through (or near) the precision points.

    Attributes
    ----------
    placed : PlacedFourBar
        In the points' units and frame.
    crank_angles : ndarray of shape (n,)
        The crank angle at each point, radians in [0, 2 pi), measured counterclockwise from the
        ground line O2 -> O4.
    rms_error_relative : float
        RMS distance from the coupler point to the target over the points, divided by the
        points' RMS radius (RMS distance from their centroid).
    sum_sq_error : float
        Sum over the points of the squared distance (the literature's tracking error), in the
        points' units squared.
    worst_transmission_angle : float
        Radians: the smallest of ``mu`` and ``pi - mu`` over the crank's whole turn (pi/2 is ideal).
    exact : bool
        ``rms_error_relative <= tol``.
    size : float
        The linkage's extent: the largest distance from the points' centroid of a pivot or a
        joint over the traced crank interval, divided by the largest distance of a point from it.
    """

    placed: PlacedFourBar
    crank_angles: np.ndarray
    rms_error_relative: float
    sum_sq_error: float
    worst_transmission_angle: float
    exact: bool
    size: float


def max_exact_points(*, timed, crank_pivot=False, ground_angle=False):
    """How many points a four-bar can pass exactly, in general: equations ``2n`` <= unknowns.

    The unknowns are the five normal-form numbers, the crank angles (one per point without
    timing; the start with relative timing; none with absolute timing, i.e. timing with a
    ground angle) and the similarity onto the points: 4 free, 2 with the crank pivot fixed, 3
    with the ground direction fixed, 1 with both.

    ============================  ===========  =========
    fixed                         no timing    timing
    ============================  ===========  =========
    nothing                       9            5
    crank pivot                   7            4
    ground angle                  8            4
    crank pivot and ground angle  6            3
    ============================  ===========  =========

    Parameters
    ----------
    timed : bool
    crank_pivot, ground_angle : bool, default False
        Whether each is fixed.

    Returns
    -------
    int

    Examples
    --------
    >>> max_exact_points(timed=False), max_exact_points(timed=True)
    (9, 5)
    >>> max_exact_points(timed=True, crank_pivot=True, ground_angle=True)
    3
    """
    similarity = 4 - 2 * bool(crank_pivot) - bool(ground_angle)
    if not timed:
        return 5 + similarity
    return (5 + (0 if ground_angle else 1) + similarity) // 2


def check_precision_points(points):
    """Precision points as a complex array, or a LinkageLabError naming what is wrong.

    Parameters
    ----------
    points : array_like of shape (n, 2), or complex array_like of shape (n,)

    Returns
    -------
    complex ndarray of shape (n,)

    Raises
    ------
    LinkageLabError
        For points that are not numbers, NaN or inf, fewer than 3, or a point repeated.
    """
    try:
        values = np.asarray(points)
    except ValueError:
        raise LinkageLabError(f"points must be an (n, 2) array of x, y or n complex numbers, got {points!r}") from None
    if values.dtype.kind not in "iufc":
        raise LinkageLabError(f"points must be numbers, got an array of {values.dtype}")
    if values.dtype.kind != "c":
        if values.ndim != 2 or values.shape[1] != 2:
            raise LinkageLabError(f"points must be an (n, 2) array of x, y, got shape {values.shape}")
        values = values[:, 0] + 1j * values[:, 1]
    z = values.astype(complex).ravel()
    if not np.all(np.isfinite(z)):
        raise LinkageLabError(f"points must be finite, got NaN or inf at index {int(np.argmin(np.isfinite(z)))}")
    if len(z) < 3:
        raise LinkageLabError(f"precision points need at least 3 points, got {len(z)}")
    gap = np.where(np.eye(len(z), dtype=bool), np.inf, np.abs(z[:, None] - z[None, :]))
    i, j = np.unravel_index(np.argmin(gap), gap.shape)
    if gap[i, j] <= 1e-12 * np.max(np.abs(z - z.mean())):
        raise LinkageLabError(f"points {min(i, j)} and {max(i, j)} repeat the same point {z[i]}; "
                              "give each precision point once")
    return z


def check_timing(timing, n):
    """Timing as a float array, or a LinkageLabError naming what is wrong.

    Parameters
    ----------
    timing : array_like of shape (n,)
        Crank angles (radians), strictly monotone, spanning under one turn.
    n : int
        The number of points.

    Returns
    -------
    ndarray of shape (n,)

    Raises
    ------
    LinkageLabError
        For the wrong length, NaN or inf, not strictly monotone, or one turn or more.
    """
    try:
        tau = np.asarray(timing, dtype=float).ravel()
    except (TypeError, ValueError):
        raise LinkageLabError(f"timing must be {n} numbers (radians), got {timing!r}") from None
    if len(tau) != n:
        raise LinkageLabError(f"timing must hold one crank angle per point, {n}, got {len(tau)}")
    if not np.all(np.isfinite(tau)):
        raise LinkageLabError(f"timing must be finite, got NaN or inf at index {int(np.argmin(np.isfinite(tau)))}")
    steps = np.diff(tau)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        raise LinkageLabError(f"timing must be strictly monotone (the crank turns one way), got {tau.tolist()}")
    if abs(tau[-1] - tau[0]) >= 2 * np.pi:
        raise LinkageLabError(f"timing must total under one turn (2 pi), got {abs(tau[-1] - tau[0]):.6g} rad")
    return tau


def check_constraints(max_size, bounds):
    """``max_size`` and ``bounds`` checked, or a LinkageLabError naming what is wrong.

    Parameters
    ----------
    max_size : float or None
        Positive.
    bounds : (float, float) or None
        ``0 <= low < high``, ``low`` finite.

    Returns
    -------
    max_size : float or None
    bounds : (float, float) or None
    """
    if max_size is not None:
        max_size = check_positive("max_size", max_size)
    if bounds is not None:
        try:
            low, high = (float(b) for b in bounds)
        except (TypeError, ValueError):
            raise LinkageLabError(f"bounds must be a (low, high) pair of link lengths, got {bounds!r}") from None
        if not (0 <= low < high and math.isfinite(low)):
            raise LinkageLabError(f"bounds must satisfy 0 <= low < high, got {bounds!r}")
        bounds = (low, high)
    return max_size, bounds


def _worst_transmission(fourbar):
    """min(mu, pi - mu) over the whole turn of a normal-form crank-rocker (extremes at d = r1 -+ 1)."""
    d = np.array([fourbar.r1 - 1.0, fourbar.r1 + 1.0])
    mu = np.arccos(np.clip((fourbar.r3**2 + fourbar.r4**2 - d**2) / (2 * fourbar.r3 * fourbar.r4), -1, 1))
    return float(np.min(np.minimum(mu, np.pi - mu)))


def _solution(problem, u, branch, sigma, z, pivot, tol):
    """The PrecisionSolution of unknowns ``u`` (None unless a crank-rocker with a positive scale)."""
    centre = z.mean()
    radius = float(np.sqrt(np.mean(np.abs(z - centre) ** 2)))
    phi = problem.angles(u[None], np.array([sigma]))[0][0]
    fourbar = FourBar(*u[:4], np.mod(u[4], 2 * np.pi), branch=int(branch))
    if not grashof_type(fourbar).is_crank_rocker:
        return None
    p = solve_joints(0j, fourbar.r1, 1.0, *u[1:5], fourbar.branch, phi)[2]
    F, pc, G = problem.similarity(p)
    if problem.direction is not None and np.real(np.conj(problem.direction) * G) <= 0:
        return None
    offset = centre - radius * F * p.mean() if pivot is None else pivot   # the given pivot, not a round trip
    placed = fourbar.moved(Similarity.from_factor(radius * F, offset))
    angles = np.mod(phi, 2 * np.pi)
    traced = coupler_points(*placed.placed_numbers, angles + placed.ground_angle)
    sq = np.abs(traced - z) ** 2
    rms = float(np.sqrt(np.mean(sq)) / radius)
    size = linkage_size(placed, phi + placed.ground_angle, z)
    return PrecisionSolution(placed, angles, rms, float(np.sum(sq)), _worst_transmission(fourbar),
                             rms <= tol, size)


def linkage_size(placed, angles, points):
    """A linkage's extent over the traced interval, relative to the points': the largest
    distance from the points' centroid of a pivot or a joint (A, B, P) while the crank turns
    from the first angle to the last, over the points' largest distance from it.

    Parameters
    ----------
    placed : PlacedFourBar
    angles : ndarray of shape (n,)
        Absolute crank angles at the points, in order (the traced interval runs from the first
        to the last).
    points : complex ndarray of shape (n,)

    Returns
    -------
    float

    Examples
    --------
    >>> placed = FourBar(3.0, 3.5, 2.5, 1.5, 0.6).placed()
    >>> t = np.linspace(0.0, 1.0, 5)
    >>> bool(linkage_size(placed, t, placed.coupler_curve(angles=t)) > 1)
    True
    """
    centre = np.mean(points)
    span = angles[0] + np.linspace(0.0, 1.0, 90) * (angles[-1] - angles[0])
    A, B, P = solve_joints(*placed.placed_numbers, span)
    joints = np.concatenate([[placed.O2, placed.O4], A, B, P])
    return float(np.max(np.abs(joints - centre)) / np.max(np.abs(points - centre)))


def _distinct(solutions, radius):
    """Solutions, lowest error first, without repeats of the same linkage (to 1e-6 of the points' size)."""
    kept, keys = [], []
    for s in sorted(solutions, key=lambda s: s.rms_error_relative):
        q = s.placed
        key = np.array([q.O2.real, q.O2.imag, q.O4.real, q.O4.imag, q.r2, q.r3, q.r4, q.r5]) / radius
        if any(b == q.branch and np.max(np.abs(k - key)) < 1e-6 and
               abs(np.angle(np.exp(1j * (t - q.theta_c)))) < 1e-6 for k, b, t in keys):
            continue
        kept.append(s)
        keys.append((key, q.branch, q.theta_c))
    return kept


def constraint_violations(size, lengths, max_size, bounds):
    """The constraints a linkage breaks, as phrases for a warning.

    Parameters
    ----------
    size : float
        Its :func:`linkage_size`.
    lengths : sequence of float
        Its link lengths.
    max_size : float or None
    bounds : (float, float) or None

    Returns
    -------
    list of str
        Empty if it meets both.
    """
    broken = []
    if max_size is not None and size > max_size:
        broken.append(f"max_size={max_size:g} (its size is {size:.3g})")
    if bounds is not None and (min(lengths) < bounds[0] or max(lengths) > bounds[1]):
        broken.append(f"bounds={bounds} (its links run {min(lengths):.4g}..{max(lengths):.4g})")
    return broken


def solve_precision_points(points, *, timing=None, crank_pivot=None, ground_angle=None, n_starts=None, seed=0,
                           tol=1e-9, exact=False, max_size=None, bounds=None):
    """The distinct crank-rockers found whose coupler passes through (or nearest) the points.

    Parameters
    ----------
    points : array_like of shape (n, 2), or complex array_like of shape (n,)
        The precision points, n >= 3, no point repeated, in the order the coupler point
        passes them.
    timing : array_like of shape (n,), optional
        The crank's rotation at each point from the first (radians, counterclockwise positive;
        strictly monotone, totalling under one turn; only differences count). With
        ``ground_angle`` given, the absolute crank angles measured from the ground line.
        Without timing the crank angles are unknowns, taken in the points' order (the crank
        turning one way, less than one turn from the first point to the last).
    crank_pivot : complex or (x, y), optional
        Fixes O2.
    ground_angle : float, optional
        Fixes the direction of O2 -> O4 (radians from the +x axis).
    n_starts : int, optional
        How many starts are refined (from a pool of 8 times as many random crank-rockers,
        screened); default 48 with timing, 72 without (more unknowns, more local minima). With
        no more points than :func:`max_exact_points` and none passed exactly, a second round
        of :data:`SECOND_ROUND` times as many fresh starts follows.
    seed : int or numpy.random.Generator, default 0
    tol : float, default 1e-9
        A solution is exact when its relative RMS error is at most ``tol``.
    exact : bool, default False
        Refuse (LinkageLabError) when there are more points than can be passed exactly.
    max_size : float, optional
        Keep only linkages whose pivots and joints over the traced interval stay within
        ``max_size`` times the points' largest distance from their centroid (about it).
    bounds : (float, float), optional
        Keep only linkages whose four links (r1..r4, points' units) lie within ``(low, high)``.

    Returns
    -------
    list of PrecisionSolution
        The exact ones first, by their worst transmission angle (best first), then the others
        by error. With ``max_size`` or ``bounds``, only those that satisfy them (if none does,
        the best found, with a warning naming the binding constraint).

    Raises
    ------
    LinkageLabError
        For bad points (NaN, fewer than 3, repeated), bad timing (wrong length, not strictly
        monotone, a turn or more, NaN), bad options, ``exact=True`` with more points than
        :func:`max_exact_points`, or when no crank-rocker is found at all.

    Warns
    -----
    UserWarning
        When no more points than :func:`max_exact_points` are given but no crank-rocker passes
        them within ``tol`` (for instance with a crank pivot no crank-rocker can use): the
        best found is returned, and the warning says how far it is.

    Notes
    -----
    A four-bar passes exactly, in general, through at most 9 points without timing and 5 with
    timing (4 with a fixed crank pivot or a fixed ground direction, 3 with both; without timing
    7, 8 and 6): see :func:`max_exact_points`. With more points the least-squares fits are
    returned, none flagged exact. ``max_size`` and ``bounds`` select among the solutions
    found; they do not steer each local fit.

    Examples
    --------
    >>> fb = FourBar(3.0, 3.5, 2.5, 1.5, 0.6)
    >>> t = np.array([0.1, 0.5, 0.9, 1.4, 2.0])
    >>> pts = coupler_points(*fb.placed_numbers, t)
    >>> best = solve_precision_points(pts, timing=t - t[0], n_starts=16)[0]
    >>> bool(best.exact), bool(np.allclose(np.diff(best.crank_angles), np.diff(t)))
    (True, True)
    """
    z = check_precision_points(points)
    n = len(z)
    n_starts = check_count("n_starts", (48 if timing is not None else 72) if n_starts is None else n_starts, 1)
    seed = check_seed(seed)
    tol = check_positive("tol", tol)
    max_size, bounds = check_constraints(max_size, bounds)
    tau = None if timing is None else check_timing(timing, n)
    pivot = None if crank_pivot is None else as_pivot(crank_pivot)
    direction = None if ground_angle is None else np.exp(1j * check_angle("ground_angle", ground_angle))
    limit = max_exact_points(timed=tau is not None, crank_pivot=pivot is not None, ground_angle=direction is not None)
    if exact and n > limit:
        raise LinkageLabError(f"exact=True: a four-bar passes at most {limit} such points exactly in general, "
                              f"got {n}; pass exact=False for the least-squares fit")
    centre = z.mean()
    radius = float(np.sqrt(np.mean(np.abs(z - centre) ** 2)))
    if tau is None:
        mode = "free"
    elif direction is None:
        mode, tau = "relative", tau - tau[0]
    else:
        mode = "absolute"
    problem = Problem((z - centre) / radius, tau, mode,
                      None if pivot is None else (pivot - centre) / radius, direction)
    rng = np.random.default_rng(seed)
    found = []
    for size in (n_starts, SECOND_ROUND * n_starts):
        U, branches, sigmas = initial_unknowns(problem, screen_starts(problem, size, 8 * size, rng))
        U, rms = refine(problem, U, branches, sigmas)
        close = np.flatnonzero((rms > tol) & (rms < 1e-3)) if not np.any(rms <= tol) else np.array([], int)
        close = close[np.argsort(rms[close])][:POLISHED]   # slow valleys: go on without the stall rule
        U[close], rms[close] = refine(problem, U[close], branches[close], sigmas[close], max_iter=800, stall=False)
        found += [s for s in (_solution(problem, u, b, sg, z, pivot, tol) for u, b, sg in zip(U, branches, sigmas))
                  if s is not None]
        if n > limit or any(s.exact for s in found):
            break
    if not found:
        raise LinkageLabError(f"no crank-rocker was found near the {n} points; try more n_starts or fewer constraints")
    solutions = _distinct(found, radius)
    broken = [constraint_violations(s.size, s.placed.link_lengths, max_size, bounds) for s in solutions]
    allowed = [s for s, b in zip(solutions, broken) if not b]
    if not allowed:
        warnings.warn(f"no crank-rocker found satisfies {' and '.join(broken[0])}; "
                      "returning the best found", UserWarning, stacklevel=2)
        allowed = solutions[:1]
    if n <= limit and not allowed[0].exact:
        where = "" if pivot is None else f" with the crank pivot at {pivot}"
        warnings.warn(f"no crank-rocker passes the {n} points exactly{where}: the best found is at relative RMS "
                      f"{allowed[0].rms_error_relative:.3g} (tol {tol:g})", UserWarning, stacklevel=2)
    exact_ones = sorted((s for s in allowed if s.exact), key=lambda s: (-s.worst_transmission_angle,
                                                                         s.rms_error_relative))
    return exact_ones + [s for s in allowed if not s.exact]


def as_pivot(value):
    """A crank pivot given as x + iy or as (x, y), as a complex number.

    Parameters
    ----------
    value : complex or (float, float)

    Returns
    -------
    complex

    Raises
    ------
    LinkageLabError
        For anything else, or a point that is not finite.
    """
    if np.ndim(value) == 1 and len(value) == 2:
        value = complex(float(value[0]), float(value[1])) if all(np.isreal(value)) else value
    return check_point("crank_pivot", value)
