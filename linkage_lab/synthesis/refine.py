"""Local refinement of a four-bar against a target (bounded least squares).

Two objectives:

* :func:`refine_descriptors`, the paper's: make the linkage's Fourier descriptors match the
  target's (shape only: position, size, orientation and mirror do not enter), with
  scipy.optimize.least_squares; :func:`refine_descriptors_batch` refines many starts at once.
* :func:`refine_points`, ours: move the *placed* linkage in the user's frame so that its
  coupler curve passes through the given points. Each point gets its own crank angle as an
  extra unknown (precision points without prescribed timing); a residual sees only the nine
  linkage numbers and its own angle, so each Levenberg-Marquardt step eliminates the angles
  and solves for the nine numbers alone. :func:`refine_points_batch` fits several starts at once.

The batched refinements run one Levenberg-Marquardt iteration for all their problems together
(:func:`~linkage_lab.synthesis.least_squares.batched_least_squares`, numpy over the problems), so
that a search over many starts costs a few large array operations per iteration rather than many
small ones. The point fit's Jacobian is analytic: the coupler point's derivatives come from the
same joint solve as the coupler points (:func:`~linkage_lab.core.joints.coupler_point_derivatives`).

A trial linkage that stops assembling is penalised, never a crash; every result is checked
to be a crank-rocker (the crank turns fully).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize, spatial

from ..core.grashof import crank_rocker_margins, is_crank_rocker
from ..core.joints import coupler_point_derivatives, coupler_points
from ..core.linkage import FourBar, PlacedFourBar
from ..core.motion import coupler_curves
from ..descriptors import fourier_descriptors, shape_embedding
from ..errors import LinkageLabError
from .least_squares import batched_least_squares, forward_differences

__all__ = ["RefineResult", "repair_crank_rocker", "refine_descriptors", "refine_descriptors_batch", "refine_points",
           "refine_points_batch", "refine_points_and_angles", "nearest_crank_angles"]

#: Bounds of the normalised dimensions during refinement (r2 = 1): r1, r3, r4 stay longer
#: than the crank, so a linkage whose crank turns fully is a crank-rocker.
LOWER = np.array([1.0 + 1e-3, 1.0 + 1e-3, 1.0 + 1e-3, 1e-2, -np.inf])
UPPER = np.array([60.0, 60.0, 60.0, 60.0, np.inf])
#: Margin kept from the dead-centre (change-point) boundary, in crank lengths.
MARGIN = 1e-3
#: A Levenberg-Marquardt step may try absurd lengths; their logarithms are clipped here.
LOG_LENGTH_LIMIT = 20.0
#: Residual given to each descriptor of a trial linkage that does not trace a simple curve.
INFEASIBLE = 1.0


@dataclass(frozen=True)
class RefineResult:
    """Outcome of a refinement.

    Attributes
    ----------
    linkage : FourBar or PlacedFourBar
    cost : float
        RMS of the objective's residuals at the end.
    nfev : int
        Objective evaluations used.
    """

    linkage: object
    cost: float
    nfev: int


def repair_crank_rocker(params):
    """The nearest-looking crank-rocker: lengths lifted above the crank, the r3-r4 dyad
    stretched or evened until the crank turns fully with a safety margin of 0.01 crank
    lengths. Leaves a crank-rocker clear of that margin unchanged.

    Parameters
    ----------
    params : array_like of shape (5,)

    Returns
    -------
    ndarray of shape (5,)
    """
    p = np.array(params, dtype=float)
    p[:3] = np.maximum(p[:3], 1 + 10 * MARGIN)
    p[3] = max(p[3], LOWER[3])
    r1, r3, r4 = p[:3]
    if r3 + r4 < r1 + 1 + 10 * MARGIN:                   # too short to reach: lengthen both
        stretch = (r1 + 1 + 10 * MARGIN) / (r3 + r4)
        r3, r4 = r3 * stretch, r4 * stretch
    gap = abs(r3 - r4) - (r1 - 1 - 10 * MARGIN)
    if gap > 0:                                           # too uneven: move both to the middle
        shift = np.sign(r3 - r4) * gap / 2
        r3, r4 = r3 - shift, r4 + shift
    p[1:3] = r3, r4
    return p


def _descriptor_residuals(batch, target, objective, m, n_points):
    curves = coupler_curves(batch, n_points=n_points)
    d, ok = fourier_descriptors(curves, m, return_mask=True)
    feature = shape_embedding if objective == "shape" else (lambda x: x)
    diff = feature(d) - feature(target)
    diff[~ok] = INFEASIBLE
    hinge = np.maximum(crank_rocker_margins(batch, margin=MARGIN)[:, 3:], 0)
    return np.concatenate([diff, 10 * hinge], axis=1)


def _checked_target(objective, target_descriptors):
    """The target descriptors as floats, once the objective is known to be "paper" or "shape"."""
    if objective not in ("paper", "shape"):
        raise LinkageLabError(f"objective must be 'paper' or 'shape', got {objective!r}")
    return np.asarray(target_descriptors, dtype=float)


def refine_descriptors(params, target_descriptors, *, objective="paper", m=11, n_points=180,
                       max_nfev=40):
    """Refine normalised dimensions so the descriptors match a target's (the paper's step).

    Parameters
    ----------
    params : array_like of shape (5,)
        Start ``(r1, r3, r4, r5, theta_c)``; repaired into a crank-rocker first.
    target_descriptors : array_like of shape (2m,)
    objective : {"paper", "shape"}, default "paper"
        "paper": differences of the 22 descriptors ``[A, alpha]`` as printed;
        "shape": differences of :func:`shape_embedding`, smoother where a phase folds.
    m : int, default 11
    n_points : int, default 180
        Points of the trial coupler curves (a coarse curve is cheap and enough).
    max_nfev : int, default 40

    Returns
    -------
    RefineResult
        ``linkage`` a crank-rocker :class:`FourBar` (branch -1); ``cost`` the RMS residual.

    Raises
    ------
    LinkageLabError
        For an unknown ``objective``.
    """
    target = _checked_target(objective, target_descriptors)
    x0 = np.clip(repair_crank_rocker(params), LOWER + 1e-9, UPPER - 1e-9)
    step = 1e-6 * np.maximum(1.0, np.abs(x0))

    def residuals(x):
        return _descriptor_residuals(x[None], target, objective, m, n_points)[0]

    def jacobian(x):
        # one batched call evaluates the base point and all five forward steps
        batch = np.vstack([x, x + np.diag(step)])
        r = _descriptor_residuals(batch, target, objective, m, n_points)
        return ((r[1:] - r[0]) / step[:, None]).T

    fit = optimize.least_squares(residuals, x0, jac=jacobian, bounds=(LOWER, UPPER),
                                 max_nfev=max_nfev, x_scale="jac")
    best = fit.x if is_crank_rocker(fit.x, margin=MARGIN / 2) else x0
    cost = float(np.sqrt(np.mean(residuals(best)[: 2 * m] ** 2)))
    return RefineResult(FourBar.from_params(best), cost, int(fit.nfev))


def refine_descriptors_batch(starts, target_descriptors, *, objective="shape", m=11, n_points=180, max_nfev=20):
    """:func:`refine_descriptors` of many starts at once, vectorised over the starts.

    The same residuals, bounds and forward-difference steps, minimised by one
    Levenberg-Marquardt run over all the starts together (steps clipped into the bounds)
    instead of a trust-region run per start, so that each iteration evaluates the coupler
    curves and descriptors of every start and its five steps in one batch. The atlas search of
    :func:`~linkage_lab.synthesis.pipeline.synthesize` refines its starts this way; the paper's pipeline keeps
    :func:`refine_descriptors`.

    Parameters
    ----------
    starts : array_like of shape (K, 5)
        Rows ``(r1, r3, r4, r5, theta_c)``; each repaired into a crank-rocker first.
    target_descriptors : array_like of shape (2m,)
    objective : {"paper", "shape"}, default "shape"
    m : int, default 11
    n_points : int, default 180
    max_nfev : int, default 20
        Most residual evaluations per start (Jacobians not counted).

    Returns
    -------
    list of RefineResult
        One per start, in order: ``linkage`` a crank-rocker :class:`FourBar` (branch -1, the
        repaired start if the refinement could not keep one), ``cost`` the RMS descriptor residual.

    Raises
    ------
    LinkageLabError
        For an unknown ``objective``.
    """
    target = _checked_target(objective, target_descriptors)
    x0 = np.array([repair_crank_rocker(p) for p in np.atleast_2d(np.asarray(starts, dtype=float))])
    x0 = np.clip(x0, LOWER + 1e-9, UPPER - 1e-9)

    def residuals(x, owner):
        return _descriptor_residuals(x, target, objective, m, n_points)

    jacobian = forward_differences(residuals, 1e-6 * np.maximum(1.0, np.abs(x0)))
    fit = batched_least_squares(residuals, jacobian, x0, 5, max_nfev, LOWER, UPPER)
    best = np.where(is_crank_rocker(fit.x, margin=MARGIN / 2)[:, None], fit.x, x0)
    costs = np.sqrt(np.mean(residuals(best, None)[:, : 2 * m] ** 2, axis=1))
    return [RefineResult(FourBar.from_params(x), float(c), int(e)) for x, c, e in zip(best, costs, fit.nfev)]


def _linkage_numbers(x):
    """(O2, O4, r2, r3, r4, r5, theta_c) of rows of search vectors ``x`` (K, 9 or more), each a
    (K, 1) column; lengths are searched as logs (clipped at :data:`LOG_LENGTH_LIMIT`)."""
    col = (slice(None), None)
    O2, O4 = (x[:, 0] + 1j * x[:, 1])[col], (x[:, 2] + 1j * x[:, 3])[col]
    lengths = np.exp(np.clip(x[:, 4:8], -LOG_LENGTH_LIMIT, LOG_LENGTH_LIMIT))
    return (O2, O4, *(lengths[:, k][col] for k in range(4)), x[:, 8][col])


def _unpack(x):
    """(O2, O4, r2, r3, r4, r5, theta_c) of one search vector, as numbers."""
    return tuple(v.item() for v in _linkage_numbers(np.asarray(x)[None]))


def _point_residuals(x, z, branch, penalty, scale, root_weights):
    """Residuals of :func:`refine_points` for rows of search vectors ``x`` (K, 9 + N): the x and
    y gaps from the points, then the hinges; ``branch`` and ``scale`` (the crank length the
    hinges are measured in) are numbers or (K, 1) columns."""
    numbers = _linkage_numbers(x)
    P = coupler_points(*numbers, branch, x[:, 9:], clip=True)
    gap = (P - z) * root_weights
    return np.concatenate([gap.real, gap.imag, _hinges(numbers, penalty, scale)], axis=1)


def _hinges(numbers, penalty, scale):
    """The crank-rocker hinge penalties of linkages given by :func:`_linkage_numbers`."""
    O2, O4, r2, r3, r4 = numbers[:5]
    r2 = r2[:, 0]
    r1_r3_r4 = np.concatenate([np.abs(O4 - O2), r3, r4], axis=1)
    return penalty * np.maximum(crank_rocker_margins(r1_r3_r4, r2=r2, margin=MARGIN * r2), 0) / scale


def _coupler_derivatives(x, branch, root_weights):
    """Derivatives of the weighted coupler positions ``P * root_weights`` of search vectors
    ``x`` (K, 9 + N) at their own crank angles: :func:`~linkage_lab.core.joints.coupler_point_derivatives`
    (with the clipping of the residuals, so that where the loop cannot close, B does not move with
    cos psi), by the logarithms of the lengths where the search vector holds those.

    Returns
    -------
    shared : complex ndarray of shape (K, 9, N)
        By O2 (x, y), O4 (x, y), log r2..r5 and theta_c.
    own : complex ndarray of shape (K, N)
        By each point's own crank angle.
    """
    numbers = _linkage_numbers(x)
    _, by_numbers, by_angle = coupler_point_derivatives(*numbers, branch, x[:, 9:], clip=True)
    # d/d log r = r d/dr, and a length clipped at the limit does not move
    chain = np.ones((len(x), 9))
    chain[:, 4:8] = np.concatenate(numbers[2:6], axis=1) * (np.abs(x[:, 4:8]) < LOG_LENGTH_LIMIT)
    shared = (by_numbers * chain[:, None, :]).transpose(0, 2, 1)
    return shared * root_weights, by_angle * root_weights


def _search_vector(placed, angles):
    """The search vector of :func:`refine_points`: O2, O4, log r2..r5, theta_c, the angles."""
    return np.concatenate([[placed.O2.real, placed.O2.imag, placed.O4.real, placed.O4.imag],
                           np.log([placed.r2, placed.r3, placed.r4, placed.r5]), [placed.theta_c], angles])


def refine_points(placed, points, *, angles=None, max_nfev=100, penalty=100.0, weights=None):
    """Fit a placed four-bar to target points, each point with its own free crank angle.

    The unknowns are the pivots O2 and O4, the logarithms of r2..r5 (so lengths stay
    positive), theta_c, and one crank angle per point. Each residual sees only the nine
    linkage numbers and its own angle, so each Levenberg-Marquardt step eliminates the angles
    exactly and solves for the nine numbers alone (one nine-column QR factorisation per step,
    whatever the number of points; :func:`~linkage_lab.synthesis.least_squares.batched_least_squares`).
    The Jacobian of the gaps is analytic, the chain rule through Eqs 3-8
    (:func:`~linkage_lab.core.joints.coupler_point_derivatives`); that of the hinge penalties,
    which see the nine numbers only, is by forward differences.
    :func:`refine_points_batch` fits several starts at once.

    Parameters
    ----------
    placed : PlacedFourBar
        The start, in the points' frame (for example from a similarity placement).
    points : complex ndarray of shape (N,)
    angles : ndarray of shape (N,), optional
        Start crank angles; by default the angle of the nearest point of the placed curve.
    max_nfev : int, default 100
        Most evaluations of the residuals (Jacobians not counted).
    penalty : float, default 100
        Weight of the hinge penalties that keep the linkage a crank-rocker.
    weights : array_like of shape (N,), optional
        Positive weights of the points (for example how many points of a denser target each
        one stands for); the fit and the cost are then weighted means. Default: all equal.

    Returns
    -------
    RefineResult
        ``linkage`` a crank-rocker PlacedFourBar (the start if the fit could not keep one);
        ``cost`` the (weighted) RMS distance from the points to the coupler positions at their
        angles.
    """
    angles = None if angles is None else np.asarray(angles, dtype=float).ravel()[None]
    return refine_points_batch([placed], points, angles=angles, max_nfev=max_nfev, penalty=penalty,
                               weights=weights)[0]


def refine_points_batch(starts, points, *, angles=None, max_nfev=100, penalty=100.0, weights=None, stall=None):
    """:func:`refine_points` of several starts at once, vectorised over the starts.

    Parameters
    ----------
    starts : sequence of PlacedFourBar
        In the points' frame; their branches may differ.
    points : complex ndarray of shape (N,)
    angles : ndarray of shape (K, N), optional
        Start crank angles, one row per start; by default each start's nearest curve points.
    max_nfev, penalty, weights
        As for :func:`refine_points`, the same for every start.
    stall : (int, float), optional
        Stop a fit whose cost fell by less than this fraction over this many evaluations
        (:func:`~linkage_lab.synthesis.least_squares.batched_least_squares`).

    Returns
    -------
    list of RefineResult
        One per start, in order, each what :func:`refine_points` returns for it (to round-off:
        the starts do not interact).
    """
    z = np.asarray(points, dtype=complex).ravel()
    N = z.size
    root = _root_weights(weights, N)
    starts = list(starts)
    if angles is None:
        angles = [nearest_crank_angles(placed, z) for placed in starts]
    angles = np.asarray(angles, dtype=float).reshape(len(starts), N)
    x0 = np.array([_search_vector(placed, a) for placed, a in zip(starts, angles)])
    branch = np.array([placed.branch for placed in starts], dtype=float)[:, None]
    scale = np.array([placed.r2 for placed in starts])[:, None]

    def residuals(x, owner):
        return _point_residuals(x, z, branch[owner], penalty, scale[owner], root)

    hinge_jacobian = forward_differences(lambda rows, k: _hinges(_linkage_numbers(rows), penalty, scale[k]),
                                          np.full((len(starts), 9), 1e-7))

    def jacobian(x, owner, r):
        shared, own = _coupler_derivatives(x, branch[owner], root)
        J_hinge = hinge_jacobian(x[:, :9], owner, r[:, 2 * N:])[0]
        J_shared = np.concatenate([shared.real.transpose(0, 2, 1), shared.imag.transpose(0, 2, 1), J_hinge], axis=1)
        return J_shared, own.real, own.imag

    fit = batched_least_squares(residuals, jacobian, x0, 9, max_nfev, stall=stall)
    results = []
    for i, (placed, x) in enumerate(zip(starts, fit.x)):
        candidate = PlacedFourBar(*_unpack(x), branch=placed.branch)
        if not is_crank_rocker(candidate, margin=MARGIN / 2):
            candidate, x = placed, x0[i]
        gap = residuals(x[None], [i])[0][: 2 * N]
        results.append(RefineResult(candidate, float(np.sqrt(np.mean(gap ** 2) * 2)), int(fit.nfev[i])))
    return results


def _root_weights(weights, n):
    """Square roots of the weights scaled to mean 1 (ones if None), which multiply the gaps."""
    if weights is None:
        return np.ones(n)
    w = np.asarray(weights, dtype=float).ravel()
    if w.shape != (n,) or not np.all(np.isfinite(w) & (w > 0)):
        raise LinkageLabError(f"weights must be {n} positive finite numbers, one per point, got shape {w.shape}")
    return np.sqrt(w / w.mean())


def nearest_crank_angles(placed, points, *, n_points=720):
    """For each point, the crank angle of the nearest of ``n_points`` coupler-curve points.

    Parameters
    ----------
    placed : FourBar or PlacedFourBar
    points : complex array_like
    n_points : int, default 720
        Equally spaced crank angles to choose from.

    Returns
    -------
    ndarray of shape (N,)
        Absolute crank angles in [0, 2 pi), one per point (flattened); NaN for a point that is
        not finite.

    Raises
    ------
    UnassemblableError
        If the linkage cannot be assembled at some of the ``n_points`` crank angles.
    """
    t = 2 * np.pi * np.arange(n_points) / n_points
    curve = placed.coupler_curve(angles=t)
    z = np.asarray(points, dtype=complex).ravel()
    finite = np.isfinite(z)
    tree = spatial.cKDTree(np.column_stack([curve.real, curve.imag]))
    nearest = np.full(z.size, np.nan)
    nearest[finite] = t[tree.query(np.column_stack([z[finite].real, z[finite].imag]))[1]]
    return nearest


def refine_points_and_angles(placed, points, angles, weights=None, ordered=False, max_nfev=100, penalty=100.0):
    """Fit a placed four-bar to points, one free crank angle each (as :func:`refine_points`),
    returning the angles too; with ``ordered``, the angles are kept in order along the path.

    Parameters
    ----------
    placed : PlacedFourBar
    points : complex ndarray of shape (N,)
    angles : ndarray of shape (N,)
        Start crank angles.
    weights : ndarray of shape (N,), optional
    ordered : bool, default False
        Penalise every step ``angles[i+1] - angles[i]`` against the direction of the start's
        total turn, and a total turn of 2 pi or more.

    Returns
    -------
    placed : PlacedFourBar
        A crank-rocker (the start, if the fit could not keep one).
    angles : ndarray of shape (N,)
    cost : float
        (Weighted) RMS distance from the points to the coupler positions at their angles.
    """
    z = np.asarray(points, dtype=complex).ravel()
    N = z.size
    root = _root_weights(weights, N)
    args = (z, placed.branch, penalty, placed.r2, root)
    angles = np.asarray(angles, dtype=float)
    sign = 1.0 if angles[-1] >= angles[0] else -1.0
    x0 = _search_vector(placed, angles)
    h = 1e-7
    rows = np.arange(N)
    order_weight = 10.0

    def order(x):
        t = x[9:]
        steps = np.maximum(-sign * np.diff(t), 0)
        total = np.maximum(sign * (t[-1] - t[0]) - (2 * np.pi - 1e-3), 0)
        return order_weight * np.append(steps, total)

    def residuals(x):
        r = _point_residuals(x[None], *args)[0]
        return np.concatenate([r, order(x)]) if ordered else r

    def jacobian(x):
        steps = np.tile(x, (11, 1))
        steps[np.arange(1, 10), np.arange(9)] += h
        steps[10, 9:] += h
        r = _point_residuals(steps, *args)
        diff = (r[1:] - r[0]) / h
        J = np.zeros((r.shape[1] + (N if ordered else 0), x.size))
        J[:r.shape[1], :9] = diff[:9].T
        J[rows, 9 + rows] = diff[9, :N]
        J[N + rows, 9 + rows] = diff[9, N:2 * N]
        if ordered:
            t = x[9:]
            active = (-sign * np.diff(t)) > 0
            base = r.shape[1]
            i = np.arange(N - 1)
            J[base + i, 9 + i] = np.where(active, sign * order_weight, 0)
            J[base + i, 10 + i] = np.where(active, -sign * order_weight, 0)
            if sign * (t[-1] - t[0]) > 2 * np.pi - 1e-3:
                J[base + N - 1, 9 + N - 1] = sign * order_weight
                J[base + N - 1, 9] = -sign * order_weight
        return J

    fit = optimize.least_squares(residuals, x0, jac=jacobian, method="lm", max_nfev=max_nfev, x_scale="jac")

    def cost(x):
        gap = _point_residuals(x[None], *args)[0][:2 * N]
        return float(np.sqrt(np.mean(gap ** 2) * 2))

    candidate = PlacedFourBar(*_unpack(fit.x), branch=placed.branch)
    if not is_crank_rocker(candidate, margin=MARGIN / 2):
        return placed, angles, cost(x0)
    return candidate, fit.x[9:].copy(), cost(fit.x)
