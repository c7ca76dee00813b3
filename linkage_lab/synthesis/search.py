"""The one search of every synthesis: rounds of starts from a candidate source, placed, ranked,
the best fitted to the points by the one point fit, the best fits polished.

A source (:mod:`.sources`) gives its rounds of starts (:class:`Round`) and ranks a round's
starts once placed on the target (best first, as :class:`Candidate`); :func:`search` does the
rest, the same way for every kind of target:

* rank a round (its ``quick`` first few alone first: for a target close to a coupler curve one
  of them is usually within ``tol``, and the search ends there);
* a placed start within ``tol`` is the answer, unfitted (if the source's ranking is a point error);
* otherwise the round's ``n_fits`` best are fitted to the target's points (:func:`point_fit`:
  one free crank angle per point, started at each point's nearest, or in the points' order
  along the curve, and kept in order along an open path);
* no further round once a fit is within ``widen_above`` (or ``tol``);
* the source's ``polish`` best fits get more evaluations at the end;
* the source chooses the answer among the fits (``choose``: the best, or of an open path the
  most compact of those as good as the best).

All in the target's normal frame (centroid 0, RMS radius 1).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..curves import distances_to_curve
from .placement import ordered_angles
from .refine import refine_points_and_angles, refine_points_batch
from .target import arc_fractions

__all__ = ["Candidate", "Round", "Found", "search", "point_fit", "point_error", "in_order"]


class Candidate(NamedTuple):
    """A linkage placed on the target, and how far it is.

    Attributes
    ----------
    error : float
        RMS point error relative to the RMS radius (weighted), or the source's ranking gap.
    start : FourBar
        The start it came from (after descriptor refinement, where the source refines).
    placed : PlacedFourBar
        Normal frame.
    angles : ndarray or None
        Crank angles of the fitted points (initial ones before a fit of an open path).
    """

    error: float
    start: object
    placed: object
    angles: np.ndarray | None = None


@dataclass
class Round:
    """One round of starts of a source.

    Attributes
    ----------
    starts : list
        What the source's ``rank`` takes (linkage parameters).
    n_fits : int
        The best ranked that are fitted.
    max_nfev : int or None
        Point-fit evaluations of each (None: the fit's default).
    quick : int or None
        Rank this many first, alone; the rest only if none is within ``tol``.
    options : dict
        Keyword arguments of the source's ``rank`` for this round.
    widen_above : float or None
        No further round once a fit is within this (None: the search's ``widen_above``).
    """

    starts: list
    n_fits: int
    max_nfev: int | None = None
    quick: int | None = None
    options: dict = field(default_factory=dict)
    widen_above: float | None = None


@dataclass
class Found:
    """What :func:`search` found: the best candidate and the number of starts ranked."""

    best: Candidate
    n_starts: int


def point_error(placed, target, n_points=1440):
    """RMS distance from the target's fitted points to a placed linkage's coupler curve, weighted.

    Parameters
    ----------
    placed : PlacedFourBar
        Normal frame.
    target : Target
    n_points : int, default 1440
        Samples of the coupler curve.

    Returns
    -------
    float
    """
    gaps = distances_to_curve(target.fit_points, placed.coupler_curve(n_points=n_points))
    return float(np.sqrt(np.average(gaps ** 2, weights=target.fit_weights)))


def in_order(angles):
    """Whether crank angles move one way (allowing round-off) through less than a full turn.

    Parameters
    ----------
    angles : ndarray of shape (n,)

    Returns
    -------
    bool
    """
    steps = np.diff(angles)
    sign = np.sign(angles[-1] - angles[0]) or 1.0
    return bool(np.all(sign * steps >= -1e-9) and abs(angles[-1] - angles[0]) < 2 * np.pi)


def point_fit(candidates, target, *, max_nfev=None, start_angles="nearest", tol=0.0, stall=None):
    """The one point fit: placed linkages fitted to the target's points, one free crank angle each.

    Parameters
    ----------
    candidates : list of Candidate
    target : Target
    max_nfev : int, optional
        Evaluations of each fit (default the fit's own).
    start_angles : {"nearest", "in order"}, default "nearest"
        Of a closed curve: each point's angle starts at the nearest point of the placed curve
        (:func:`refine.refine_points_batch` finds it), or at the placed curve's arc length
        aligned with the points' order (:func:`placement.ordered_angles`). An open path starts
        at each candidate's own ``angles`` and keeps them in order (one fit after another,
        until one is within ``tol``); a fit whose angles step back is made monotone (running
        maximum) and measured again, and one still out of order counts as infinitely far.
    tol : float, default 0.0
        Of an open path: stop after a fit within this.
    stall : (int, float), optional
        Of a closed curve: stop a fit whose cost fell by less than this fraction over this
        many evaluations (:func:`refine.refine_points_batch`).

    Returns
    -------
    list of Candidate
        The fitted linkages (normal frame) with their errors, in the order of ``candidates``.
    """
    nfev = {} if max_nfev is None else {"max_nfev": max_nfev}
    points, weights = target.fit_points, target.fit_weights
    if not target.closed:
        fitted = []
        for candidate in candidates:
            placed, angles, error = refine_points_and_angles(candidate.placed, points, candidate.angles,
                                                             weights=weights, ordered=True, **nfev)
            if not in_order(angles):   # the fit's order penalty is soft: steps back of round-off size remain
                angles = _monotone(angles)
                error = _ordered_error(placed, angles, target) if in_order(angles) else np.inf
            fitted.append(Candidate(error, candidate.start, placed, angles))
            if fitted[-1].error < tol:
                break
        return fitted
    angles = None
    if start_angles == "in order":
        fractions = arc_fractions(points, closed=True)
        angles = [ordered_angles(candidate.placed, points, fractions) for candidate in candidates]
    fits = refine_points_batch([candidate.placed for candidate in candidates], points, angles=angles,
                               weights=weights, stall=stall, **nfev)
    return [Candidate(point_error(fit.linkage, target), candidate.start, fit.linkage)
            for fit, candidate in zip(fits, candidates)]


def _monotone(angles):
    """The nearest angles (by running maximum) that move one way, the way of their total turn."""
    sign = np.sign(angles[-1] - angles[0]) or 1.0
    return sign * np.maximum.accumulate(sign * np.asarray(angles, dtype=float))


def _ordered_error(placed, angles, target):
    """(Weighted) RMS distance from the target's fitted points to the coupler point at their angles."""
    gaps = np.abs(placed.coupler_curve(angles=angles) - target.fit_points)
    return float(np.sqrt(np.average(gaps ** 2, weights=target.fit_weights)))


def search(source, target, rounds, *, tol, widen_above, fit_points=True, timings=None, bar=None):
    """Search the source's rounds of starts for the linkage nearest the target (see the module docstring).

    Parameters
    ----------
    source : candidate source
        Has ``rank(target, starts, **options)``, ``choose(fitted, target, tol)``,
        ``start_angles``, ``accept_placed`` and ``polish`` (``(count, max_nfev)`` or None).
    target : Target
    rounds : list of Round
        From ``source.rounds(target)``.
    tol, widen_above : float
        Relative RMS point errors: a placed start within ``tol`` is the answer; no further round
        once a fit is within ``widen_above`` (or ``tol``).
    fit_points : bool, default True
        Fit the best starts; if False, the best placed start is the answer.
    timings : dict, optional
        ``"refine"`` (ranking) and ``"fit"`` seconds are added to it.
    bar : StageProgress, optional
        Hears of each stage.

    Returns
    -------
    Found
    """
    timings = {} if timings is None else timings
    timings.setdefault("refine", 0.0)
    timings.setdefault("fit", 0.0)
    stage = (lambda name: None) if bar is None else bar.stage
    by_error = lambda item: item.error  # noqa: E731
    best_placed, fitted, n_tried = None, [], 0
    for number, round_ in enumerate(rounds, start=1):
        tick = time.perf_counter()
        stage(f"round {number}: refining and placing")
        starts = round_.starts
        first = starts[:round_.quick] if round_.quick else starts
        tried = source.rank(target, first, **round_.options)
        n_tried += len(first)
        if len(first) < len(starts) and not (source.accept_placed and tried[0].error < tol):
            tried = sorted(tried + source.rank(target, starts[len(first):], **round_.options), key=by_error)
            n_tried += len(starts) - len(first)
        timings["refine"] += time.perf_counter() - tick
        best_placed = min(best_placed or tried[0], tried[0], key=by_error)
        if source.accept_placed and best_placed.error < tol:
            return Found(best_placed, n_tried)               # a placed start is good enough: no fit
        if not fit_points:
            if best_placed.error <= widen_above:
                break
            continue
        tick = time.perf_counter()
        stage(f"round {number}: fitting")
        fits = point_fit(tried[:round_.n_fits], target, max_nfev=round_.max_nfev,
                         start_angles=source.start_angles, tol=tol, stall=source.stall)
        fitted = sorted(fitted + fits, key=by_error)
        timings["fit"] += time.perf_counter() - tick
        if fitted[0].error <= (widen_above if round_.widen_above is None else round_.widen_above) \
                or fitted[0].error < tol:
            break
    if not fit_points:
        return Found(best_placed, n_tried)
    if source.polish is None:
        return Found(source.choose(fitted, target, tol), n_tried)
    tick = time.perf_counter()
    stage("polishing the best fits")
    count, max_nfev = source.polish
    polished = sorted(point_fit(fitted[:count], target, max_nfev=max_nfev, start_angles=source.start_angles,
                                stall=source.stall),
                      key=by_error)
    timings["fit"] += time.perf_counter() - tick
    return Found(min(fitted[0], polished[0], key=by_error), n_tried)
