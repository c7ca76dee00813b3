"""``synthesize(points)``: the whole method, from target points to a placed crank-rocker.

One pipeline for every kind of target:

1. the target is prepared once (:func:`.target.prepare_target`): checked, normalised (centroid
   0, RMS radius 1, so that every tolerance is free of the user's units), classified as a simple
   closed curve, a closed curve that crosses itself or an open path (``mode="partial"``), and
   smoothed;
2. a candidate source for that kind gives rounds of starts (:mod:`.sources`): for a simple
   closed curve the nearest shapes in the atlas of the paper's descriptors plus the network's
   proposal (``method="atlas"``, ours), or the network's proposal alone (``method="paper"``,
   Khan et al. 2015); for a curve that crosses itself the crossing atlas; for an open path the
   partial atlas;
3. the one search (:func:`.search.search`) ranks each round's starts placed on the target, fits
   the best to the points (one free crank angle per point, kept in order along an open path),
   and polishes the best fits;
4. the winner is moved back to the user's frame once and measured, as one :class:`Synthesis`.

The search goes in rounds. For a simple closed curve: the three nearest starts alone (enough
for a target close to a coupler curve), the rest of the nearest, then, while no fit is within
``widen_above``, the farther neighbours and random crank-rockers. Of a dense target (more than
:data:`.target.FIT_POINTS` points), a subset spread evenly by arc length ranks the starts and
is fitted, each of its points weighted by how many given points it stands for, so the cost
does not grow with the number of points; the reported error is measured over all of them.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

from ..core.checks import check_angle, check_seed
from ..core.linkage import FourBar
from ..curves import distances_to_curve, rms_point_error, shape_distance
from ..descriptors import fourier_descriptors
from ..errors import LinkageLabError
from .arguments import ATLAS_KINDS, METHODS, MODES, check_arguments
from .diagnosis import warn_if_far
from .placement import angles_in_interval, nearest_angles
from .precision import as_pivot, check_constraints, check_timing, max_exact_points
from .progress import stage_progress
from .result import Synthesis
from .search import in_order, search
from .sources import CrossingSource, DescriptorSource, PaperSource, PartialSource, PrecisionSource
from .target import MIN_POINTS, looks_open, prepare_target

__all__ = ["synthesize", "synthesize_all", "finish_synthesis", "METHODS", "MODES", "MIN_POINTS", "ERROR_SAMPLES",
           "ATLAS_KINDS", "EXACT_TOL"]

#: Dense samples of a coupler curve when measuring point errors (as the literature index does).
ERROR_SAMPLES = 7200
#: Relative RMS point error at or below which precision points are passed exactly.
EXACT_TOL = 1e-9


def _source(target, method, atlases, network, n_starts, max_starts, n_fits, seed, max_size=None, bounds=None):
    """The candidate source for the target's kind (of an open path, with ``max_size`` and ``bounds``)."""
    atlas = atlases.get(ATLAS_KINDS[target.kind])
    if method == "paper":
        target.require_simple()
        return PaperSource(network, n_fits=n_fits)
    if target.kind == "simple":
        return DescriptorSource(atlas, network, n_starts=n_starts, max_starts=max_starts, n_fits=n_fits, seed=seed)
    return CrossingSource(atlas) if target.kind == "crossing" else PartialSource(atlas, max_size=max_size,
                                                                                   bounds=bounds)


def synthesize(points, *, method="atlas", seed=0, n_starts=12, max_starts=96, n_fits=3, tol=1e-3,
               widen_above=3e-3, fit_points=None, atlas=None, network=None, mode="closed", progress=False,
               timing=None, crank_pivot=None, ground_angle=None, exact=False, max_size=None, bounds=None):
    """Find a crank-rocker whose coupler point traces the given points.

    Parameters
    ----------
    points : complex (N,) or real (N, 2)
        Points along a closed curve (N >= 8), in any units, position and orientation: a dense
        curve or sparse, irregularly spaced points (which are made into a periodic spline); or,
        with ``mode="partial"``, an open path in order (N >= 4).
    method : {"atlas", "paper"}, default "atlas"
    seed : int, numpy.random.Generator or None, default 0
        Seeds the random crank-rockers of the second search round (method "atlas", simple
        closed curves); the same seed gives the same result.
    n_starts : int, default 12
        Atlas neighbours in the first round (method "atlas"); the network's proposal is one more.
    max_starts : int, default 96
        Atlas neighbours in both rounds together. The second round (the farther neighbours and
        a third as many random crank-rockers, all at once) runs only while the best RMS point
        error is above ``widen_above``.
    n_fits : int, default 3
        Best starts of the first round (by point error after placement) that are fitted to the
        points; the wider second round fits :data:`.sources.WIDE_FITS` times as many. The best
        :data:`.sources.POLISHED` fits are then fitted further (:data:`.sources.POLISH_NFEV`
        evaluations).
    tol : float, default 1e-3
        A placed start within this RMS point error (relative to the RMS radius) is the answer,
        unfitted; and no second round runs once a fit is within it.
    widen_above : float, default 3e-3
        Search the second round while the best relative RMS point error is above this.
    fit_points : bool, optional
        Fit the placed linkage to the points at the end; default True for "atlas", False for
        "paper" (which then is the published pipeline plus placement only). Curves that cross
        themselves and open paths are always fitted.
    atlas : Atlas or list of Atlas, optional
        The atlas of each kind to search (see :data:`ATLAS_KINDS`): of the paper's descriptors
        (:func:`atlas.default_atlas`, the default), the crossing atlas
        (:func:`atlas.crossing_atlas`) and the partial atlas (:func:`atlas.partial_atlas`);
        each built and cached on first use. Kinds not given take their default.
    network : fitted estimator, optional
        Default :func:`network.paper_network` (trained and cached on first use).
    mode : {"closed", "partial"}, default "closed"
        "closed": a closed curve; a simple one goes the way above, one that crosses itself
        (method "atlas" only) through the crossing atlas. "partial": the points, in order, form
        an open path traced during part of the crank's turn; the result's ``crank_interval``
        says which part. A closed curve whose closing gap is more than 5 times its median step
        gets a warning.
    progress : {False, True, "auto"}, default False
        Show a progress bar (``tqdm.auto``: a widget in a notebook, a line on stderr elsewhere)
        naming the stage of the search: True from the start, "auto" only once the synthesis has
        run for more than :data:`.progress.PROGRESS_DELAY` seconds (so a quick one shows
        nothing), False never. The bar goes when the synthesis ends.
    timing : array_like of shape (N,), optional
        Prescribed timing: the crank's rotation at each point from the first (radians,
        counterclockwise positive; strictly monotone, totalling under one turn; the start is
        free), or with ``ground_angle`` the absolute crank angles from the ground line O2 -> O4.
        The points are then passed in their order at these angles, closed path or open (at
        least 3 points; ``mode="partial"`` also reports ``crank_interval``).
    crank_pivot : complex or (x, y), optional
        Fixes O2 (user's frame).
    ground_angle : float, optional
        Fixes the direction of O2 -> O4 (radians from the +x axis).
    exact : bool, default False
        Pass the points exactly (relative RMS <= :data:`EXACT_TOL`): refused with more points
        than :func:`.precision.max_exact_points`; 3 points and more accepted, on a line or not.
    max_size : float, optional
        The linkage's extent (pivots and every joint over the traced interval, from the
        points' centroid) as a multiple of the points' (largest distance from the centroid).
    bounds : (float, float), optional
        Lowest and highest link length (r1..r4, user's units).

    Returns
    -------
    Synthesis
        With ``crank_angles``, the crank angle at each point from the ground line.

    Raises
    ------
    CurveError
        For fewer than 8 points (4 for an open path), NaN, collinear points (closed), a curve
        that doubles back on itself, the same points several times over, or (method "paper")
        a curve that crosses itself.
    LinkageLabError
        For any argument it cannot use, naming it, before any work (see
        :func:`.arguments.check_arguments`; ``progress`` is checked by :func:`.progress.stage_progress`);
        for bad ``timing`` (wrong length, not strictly monotone, a turn or more, NaN),
        ``crank_pivot``, ``ground_angle``, ``max_size`` or ``bounds``; for ``exact=True`` with more
        points than can be passed exactly.

    Warns
    -----
    UserWarning
        When no more points than can be passed exactly are given but no crank-rocker passes
        them (for instance with a crank pivot no crank-rocker can use), or ``max_size`` or
        ``bounds`` cannot be met: the best found is returned, the warning says how far it is
        or which constraint binds.

    Notes
    -----
    Precision points go through :class:`.sources.PrecisionSource`: with ``timing``,
    ``crank_pivot``, ``ground_angle``, ``exact=True``, ``max_size``, ``bounds``, or no more
    points than :func:`.precision.max_exact_points` (9 without timing); but an open path of
    more points with ``max_size`` or ``bounds`` only goes through the partial atlas
    (:class:`.sources.PartialSource`), which prefers compact linkages anyway: of the fits as
    good as the best, the most compact.
    """
    n_starts, max_starts, n_fits, tol, widen_above, fit_points, atlases = check_arguments(
        points, method=method, seed=seed, n_starts=n_starts, max_starts=max_starts, n_fits=n_fits, tol=tol,
        widen_above=widen_above, fit_points=fit_points, atlas=atlas, network=network, mode=mode)
    precision = _precision_options(timing, crank_pivot, ground_angle, exact, max_size, bounds)
    with stage_progress(progress) as bar:
        clock = time.perf_counter()
        if mode == "closed" and precision is None and _looks_open(points):
            warnings.warn('the gap from the last point back to the first is more than 5 times the median step and '
                          'twice the longest: if the points form an open path, use mode="partial"', UserWarning,
                          stacklevel=2)
        target, source = _target_and_source(points, mode, method, precision, (atlases, network, n_starts, max_starts,
                                                                             n_fits, seed), tol)
        timings = {"prepare": time.perf_counter() - clock}
        tick = time.perf_counter()
        bar.stage(f"finding starts for {source.description}", 2 + 2 * source.n_rounds + (source.polish is not None))
        rounds = source.rounds(target)
        timings["starts"] = time.perf_counter() - tick
        fit = target.kind in ("crossing", "open") or (
            target.kind == "simple" and ((method == "atlas") if fit_points is None else bool(fit_points)))
        with warnings.catch_warnings(record=True) as caught, _one_blas_thread():   # its warnings go in the result too
            warnings.simplefilter("always", UserWarning)     # the others as the caller's filters say
            found = search(source, target, rounds, tol=source.tol if target.precision else tol,
                           widen_above=widen_above, fit_points=fit, timings=timings, bar=bar)
        notes = _passed_on(caught)
        bar.stage("measuring the result")
        return finish_synthesis(method, target, found.best.placed, start=found.best.start, proposal=source.proposal,
                                angles=found.best.angles, timings=timings, clock=clock, n_starts=found.n_starts,
                                notes=notes)


def _one_blas_thread():
    """BLAS on one thread for the search: its linear algebra is many small problems (9-column QR
    factorisations, products of a few hundred rows), where a second thread costs more in hand-offs
    than it gives (measured: the first synthesis of a closed curve 0.92 s against 1.09 s wall,
    0.92 against 1.19 CPU s, on two cores). Not for the atlas lookups before it (``rounds``), whose
    products over up to 1.4 million rows do gain from more threads. The caller's setting is
    restored after."""
    return threadpool_limits(limits=1, user_api="blas")


def _passed_on(caught):
    """Warnings recorded during the search, warned again at the line that called
    :func:`synthesize` (under the caller's filters), and their messages: the ``UserWarning``
    ones, for ``Synthesis.warnings``."""
    for record in caught:
        warnings.warn(record.message, record.category, stacklevel=3)
    return tuple(str(record.message) for record in caught if issubclass(record.category, UserWarning))


def synthesize_all(points, *, mode="closed", timing=None, crank_pivot=None, ground_angle=None, exact=False,
                   max_size=None, bounds=None, n_starts=None, seed=0):
    """Every distinct crank-rocker found through precision points: a Burmester solution set, numerically.

    Parameters
    ----------
    points : complex (N,) or real (N, 2)
        At least 3 points, in the order the coupler passes them.
    mode : {"closed", "partial"}, default "closed"
        With "partial" each result also reports ``crank_interval``.
    timing, crank_pivot, ground_angle, exact, max_size, bounds
        As for :func:`synthesize`.
    n_starts : int, optional
        Starts refined (:func:`.precision.solve_precision_points`'s default if None).
    seed : int, numpy.random.Generator or None, default 0

    Returns
    -------
    list of Synthesis
        The exact ones (relative RMS <= :data:`EXACT_TOL`), best worst transmission angle
        first; if none is exact, all found, by error. Each with its ``crank_angles``.

    Raises
    ------
    LinkageLabError
        As for :func:`synthesize`.

    Examples
    --------
    >>> fb = FourBar(3.0, 3.5, 2.5, 1.5, 0.6)
    >>> t = np.array([0.1, 0.5, 0.9, 1.4, 2.0])
    >>> found = synthesize_all(fb.coupler_curve(angles=t), timing=t - t[0], n_starts=16)
    >>> len(found) > 1, bool(found[0].rms_error_relative < 1e-9)
    (True, True)
    """
    if mode not in MODES:
        raise LinkageLabError(f"mode must be one of {', '.join(f'{k!r} ({v})' for k, v in MODES.items())}; "
                              f"got {mode!r}")
    check_seed(seed)
    options = _precision_options(timing, crank_pivot, ground_angle, exact, max_size, bounds, n_starts=n_starts)
    clock = time.perf_counter()
    target, source = _target_and_source(points, mode, "atlas", options, ({}, None, 0, 0, 0, seed), EXACT_TOL)
    with _one_blas_thread():
        source.rank(target, [None])
    exact_ones = [s for s in source.solutions if s.exact]
    return [finish_synthesis("precision", target, s.placed, start=s.placed.to_fourbar(),
                             angles=s.crank_angles + s.placed.ground_angle, clock=clock)
            for s in exact_ones or source.solutions]


def _precision_options(timing, crank_pivot, ground_angle, exact, max_size, bounds, n_starts=None):
    """The precision-point options checked (timing still unchecked for its length), or None if none is given."""
    if timing is None and crank_pivot is None and ground_angle is None and not exact and max_size is None \
            and bounds is None and n_starts is None:
        return None
    max_size, bounds = check_constraints(max_size, bounds)
    if bounds is not None:
        bounds = tuple(bounds)
    return {"timing": timing, "crank_pivot": None if crank_pivot is None else as_pivot(crank_pivot),
            "ground_angle": None if ground_angle is None else check_angle("ground_angle", ground_angle),
            "exact": bool(exact), "max_size": max_size, "bounds": bounds, "n_starts": n_starts}


def _target_and_source(points, mode, method, precision, general, tol):
    """The prepared target and its candidate source: precision points when an option of theirs
    is given or no more points than can be passed exactly (:func:`.precision.max_exact_points`)."""
    if precision is None:
        target = prepare_target(points, mode=mode)
        if target.given.size > max_exact_points(timed=False) or method != "atlas":
            return target, _source(target, method, *general)
        precision = {}
    elif method != "atlas":
        raise LinkageLabError(f"timing, crank_pivot, ground_angle, exact, max_size and bounds need method=\"atlas\"; "
                              f"got method={method!r}")
    elif mode == "partial" and not _precise(precision):
        target = prepare_target(points, mode=mode)
        if target.given.size > max_exact_points(timed=False):
            return target, _source(target, method, *general, max_size=precision["max_size"],
                                   bounds=precision["bounds"])
    target = prepare_target(points, mode=mode, precision=True)
    n = target.given.size
    timing = None if precision.get("timing") is None else check_timing(precision["timing"], n)
    pivot, angle = precision.get("crank_pivot"), precision.get("ground_angle")
    limit = max_exact_points(timed=timing is not None, crank_pivot=pivot is not None, ground_angle=angle is not None)
    if precision.get("exact") and n > limit:
        raise LinkageLabError(f"exact=True: a four-bar passes at most {limit} such points exactly in general, got {n}; "
                              "pass exact=False for the least-squares fit")
    source = PrecisionSource(timing=timing, crank_pivot=pivot, ground_angle=angle, tol=min(tol, EXACT_TOL),
                             n_starts=precision.get("n_starts"), seed=general[-1], max_size=precision.get("max_size"),
                             bounds=precision.get("bounds"))
    return target, source


def _precise(options):
    """Whether precision-point options ask for more than ``max_size`` and ``bounds`` (which an
    open path of many points meets through :class:`.sources.PartialSource`)."""
    return any(options.get(name) is not None for name in ("timing", "crank_pivot", "ground_angle", "n_starts")) \
        or bool(options.get("exact"))


def _looks_open(points):
    """Whether closed-curve points look like an open path (:func:`.target.looks_open`); False
    for input that is not points (:func:`.target.prepare_target` says what is wrong)."""
    try:
        return looks_open(points)
    except LinkageLabError:
        return False


def finish_synthesis(method, target, placed_n, *, clock, start=None, proposal=None, angles=None, timings=None,
                     n_starts=1, notes=()):
    """Move a linkage found in the target's normal frame back to the user's, measure it.

    Parameters
    ----------
    method : str
        The method's name, as ``Synthesis.method``.
    target : Target
        From :func:`.target.prepare_target`.
    placed_n : PlacedFourBar
        The result in the target's normal frame.
    clock : float
        ``time.perf_counter()`` at the start.
    start : FourBar, optional
        The start it came from (after refinement on descriptors, if refined).
    proposal : ndarray of shape (5,), optional
        The network's proposal.
    angles : ndarray, optional
        Of an open path: the crank angles at the fitted points (see :func:`.search.point_fit`);
        of precision points, the absolute crank angle at each point.
    timings : dict of str to float, optional
        Seconds per stage; ``"total"`` is added.
    n_starts : int, default 1
        Starts tried.
    notes : tuple of str, default ()
        Warnings already given about this result (a constraint that binds, say), first in
        ``Synthesis.warnings``.

    Returns
    -------
    Synthesis
        Of a closed curve, the RMS point error is the RMS distance from every given point to
        the coupler curve. Of an open path, the RMS distance from each point to the coupler
        point at that point's crank angle (all in order within ``crank_interval``): an upper
        bound of the distance to the part of the coupler curve traced in the interval;
        ``shape_distance`` and ``descriptor_error`` are NaN (defined for closed curves only).
        Of precision points, the RMS distance from each point to the coupler point at its crank
        angle. ``crank_angles``: those angles, or (a closed curve, or an open path not kept in
        order) the crank angle of each point's nearest coupler point.
    """
    timings = {} if timings is None else timings
    placed = target.to_user_frame(placed_n)       # crank angles are the same in both frames
    z, interval = target.given, None
    if target.precision:
        target_curve, distance, descriptor_error = z.copy(), float("nan"), float("nan")
        at = np.asarray(angles, dtype=float)
        if not target.closed:
            interval = (float(np.mod(at[0], 2 * np.pi)), float(np.mod(at[0], 2 * np.pi) + at[-1] - at[0]))
        gaps = np.abs(placed_n.coupler_curve(angles=at) - target.points)
        rms = float(np.sqrt(np.mean(gaps ** 2))) * target.radius
    elif target.closed:
        curve = placed.coupler_curve(n_points=ERROR_SAMPLES)
        target_curve = target.centre + target.radius * target.curve
        rms = rms_point_error(z, curve)
        distance = shape_distance(curve, target_curve)
        descriptor_error = float("nan")
        if target.descriptors is not None:
            result_descriptors = fourier_descriptors(curve[None])[0]  # NaN if the result is not simple
            descriptor_error = float(np.sqrt(np.mean((result_descriptors - target.descriptors) ** 2)))
        at = nearest_angles(placed_n, target.points, n_points=ERROR_SAMPLES)
    else:
        target_curve, distance, descriptor_error = z.copy(), float("nan"), float("nan")
        if angles is None or not in_order(angles):
            # no fit kept the points in order: the best one, honestly measured
            gaps = distances_to_curve(target.points, placed_n.coupler_curve(n_points=1440))
            at = nearest_angles(placed_n, target.points, n_points=ERROR_SAMPLES)
        else:
            first = float(np.mod(angles[0], 2 * np.pi))
            interval = (first, first + float(angles[-1] - angles[0]))
            at = angles - angles[0] + first if target.fit_weights is None else \
                angles_in_interval(placed_n, target.points, interval)
            gaps = np.abs(placed_n.coupler_curve(angles=at) - target.points)
        rms = float(np.sqrt(np.mean(gaps ** 2))) * target.radius
    crank_angles = np.mod(np.asarray(at, dtype=float) - placed.ground_angle, 2 * np.pi)
    timings["total"] = time.perf_counter() - clock
    return Synthesis(method=method, points=z, target_curve=target_curve,
                     proposal=None if proposal is None else FourBar.from_params(proposal), refined=start,
                     fourbar=placed.to_fourbar(), placed=placed, descriptor_error=descriptor_error,
                     shape_distance=distance, rms_error=rms, rms_error_relative=rms / target.radius,
                     timings=timings, n_starts=n_starts, mode="closed" if target.closed else "partial",
                     crank_interval=interval, warnings=notes + warn_if_far(target, rms / target.radius),
                     crank_angles=crank_angles)
