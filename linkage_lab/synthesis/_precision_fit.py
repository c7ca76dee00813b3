"""The numerical core of :func:`~linkage_lab.synthesis.precision.solve_precision_points`.

The target points are normalised first (centroid at 0, RMS radius 1, so a residual is already
relative). A normal-form four-bar (O2 = 0, O4 = r1, r2 = 1) traces ``p_i`` at its crank angles
``phi_i``; the similarity ``z = O + F p`` that lays those points best onto the targets is linear
in ``(O, F)``, so it is solved in closed form inside the residual (variable projection):

* free placement: ``F = sum conj(p_i - pbar) z_i / sum |p_i - pbar|**2`` and ``O = -F pbar``;
* crank pivot fixed at ``c``: no offset to choose, ``F = sum conj(p_i) (z_i - c) / sum |p_i|**2``;
* ground direction fixed at ``e = exp(i alpha)``: ``F = e Re(conj(e) G)`` with G the free factor
  (its scale must come out positive).

The unknowns ``u`` are the five normal-form numbers ``(r1, r3, r4, r5, theta_c)`` and the crank
angles: the start ``phi_1`` with prescribed relative timing, nothing with absolute timing, or
``phi_1`` and the ``n - 1`` steps ``d_j >= 0`` (``phi = phi_1 + sigma cumsum(d)``, the points in
their order, ``sigma = +-1`` the crank's direction) without timing. The Jacobian is analytic:
B's derivative follows from differentiating ``|B - O4| = r4`` and ``|B - A| = r3``, and the
projected similarity is differentiated through its closed form. All starts are refined at once
by a batched Levenberg-Marquardt (:func:`refine`; ``scipy.optimize.least_squares`` one start at a
time spent most of its time in per-call overhead, about 8 times slower here), which steps only
where the linkage stays a crank-rocker.
"""

from __future__ import annotations

import numpy as np

from ..core.grashof import crank_rocker_margins
from ..core.joints import solve_joints
from .dataset import ATLAS_RANGES
from .sampling import sample_crank_rockers

__all__ = ["Problem", "normal_form_points", "screen_starts", "initial_unknowns", "refine"]

#: Clearance kept from the crank-rocker boundaries while fitting (crank lengths).
MARGIN = 1e-7
#: The smallest r5 (crank lengths) kept while fitting.
R5_MIN = 1e-9
#: Starts of the same branch and crank direction whose unknowns come this close (largest
#: difference, angles modulo a turn) are one: the worse follows the better from then on.
MERGE = 1e-3
#: Geodesic acceleration of the Levenberg-Marquardt steps (:func:`refine`): the finite-difference
#: probe along the step (a fraction of it), and the largest acceleration kept, relative to the step.
PROBE = 0.1
ACCELERATION = 1.5
#: Iterations between the checks for stalled and merged starts.
CHECK_EVERY = 25


class Problem:
    """The normalised targets and what is prescribed: timing, crank pivot, ground direction.

    Parameters
    ----------
    z : complex ndarray of shape (n,)
        Normalised targets (centroid 0, RMS radius 1).
    tau : ndarray of shape (n,) or None
        Crank angles relative to the first point (``mode="relative"``) or from the ground line
        (``mode="absolute"``); None without timing (``mode="free"``).
    mode : {"relative", "absolute", "free"}
    pivot : complex or None
        The normalised crank pivot, if fixed.
    direction : complex or None
        ``exp(i ground_angle)``, if fixed.
    """

    def __init__(self, z, tau, mode, pivot=None, direction=None):
        self.z, self.tau, self.mode = z, tau, mode
        self.pivot, self.direction = pivot, direction
        self.target = z if pivot is None else z - pivot
        n = len(z)
        self.n_angles = {"relative": 1, "absolute": 0, "free": n}[mode]

    def angles(self, U, sigma):
        """Crank angles ``phi`` (B, n) of unknowns U (B, k) and ``d phi / d u_angles`` (B, n, n_angles)."""
        B, n = len(U), len(self.z)
        if self.mode == "absolute":
            return np.broadcast_to(self.tau, (B, n)).copy(), np.zeros((B, n, 0))
        if self.mode == "relative":
            return U[:, 5:6] + self.tau, np.ones((B, n, 1))
        steps = np.concatenate([np.zeros((B, 1)), np.cumsum(U[:, 6:], axis=1)], axis=1)
        M = np.ones((B, n, n))
        M[:, :, 1:] = sigma[:, None, None] * (np.arange(n)[:, None] > np.arange(n - 1)[None, :])
        return U[:, 5:6] + sigma[:, None] * steps, M

    def lower_bounds(self, k):
        """The box part of the feasible set, (k,): links longer than the crank, r5 > 0, steps >= 0."""
        lower = np.full(k, -np.inf)
        lower[:3], lower[3] = 1 + 2 * MARGIN, 2 * R5_MIN
        if self.mode == "free":
            lower[6:] = 0.0
        return lower

    def similarity(self, p, dp=None):
        """The best factor F for points ``p`` (..., n), and its derivative along ``dp`` (B, n, k).

        Returns ``F, pc, G`` (pc: p centred when the offset is free; G: the factor before the
        ground direction is imposed), and with ``dp`` also ``dG, dF, dpc``.
        """
        pc = p - p.mean(axis=-1, keepdims=True) if self.pivot is None else p
        D = np.sum(np.abs(pc) ** 2, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):   # D = 0: all points one, a NaN row, never kept
            G = np.sum(np.conj(pc) * self.target, axis=-1) / D
        e = self.direction
        F = G if e is None else e * np.real(np.conj(e) * G)
        if dp is None:
            return F, pc, G
        dpc = dp - dp.mean(axis=1, keepdims=True) if self.pivot is None else dp
        dD = 2 * np.real(np.conj(pc)[:, :, None] * dpc).sum(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            dG = ((np.conj(dpc) * self.target[None, :, None]).sum(axis=1) - G[:, None] * dD) / D[:, None]
        dF = dG if e is None else e * np.real(np.conj(e) * dG)
        return F, pc, G, dG, dF, dpc

    def rows(self, U, branch, sigma):
        """Residual rows R (B, 2n), Jacobian J (B, 2n, k) and feasibility (B,) of unknowns U (B, k).

        The rows are the point misfits over sqrt(n), so their root sum of squares is the relative
        RMS error. Feasible means: a crank-rocker with :data:`MARGIN` to spare, ``r5 > 0``,
        without timing steps >= 0 totalling under a turn, with a fixed ground direction a
        positive scale.
        """
        n = len(self.z)
        phi, M = self.angles(U, sigma)
        p, dp_params, dp_phi = normal_form_points(U[:, :5], branch, phi)
        dp = np.concatenate([dp_params, dp_phi[:, :, None] * M], axis=2)
        F, pc, G, dG, dF, dpc = self.similarity(p, dp)
        misfit = (F[:, None] * pc - self.target) / np.sqrt(n)
        dmisfit = (dF[:, None, :] * pc[:, :, None] + F[:, None, None] * dpc) / np.sqrt(n)
        feasible = np.all(crank_rocker_margins(U[:, :3], margin=MARGIN) <= 0, axis=1) & (U[:, 3] > R5_MIN)
        if self.mode == "free":
            feasible &= np.all(U[:, 6:] >= 0, axis=1) & (np.sum(U[:, 6:], axis=1) < 2 * np.pi - 1e-6)
        if self.direction is not None:
            feasible &= np.real(np.conj(self.direction) * G) > 0
        R = np.concatenate([misfit.real, misfit.imag], axis=1)
        J = np.concatenate([dmisfit.real, dmisfit.imag], axis=1)
        return R, J, feasible


def normal_form_points(params, branch, phi):
    """Coupler points of normal-form four-bars (B, 5) at crank angles ``phi`` (B, n), with derivatives.

    Returns ``P`` (B, n), ``dP / d(r1, r3, r4, r5, theta_c)`` (B, n, 5) and ``dP / dphi`` (B, n), complex.
    """
    r1, r3, r4, r5, theta_c = (params[:, j, None] for j in range(5))
    A, B, P = solve_joints(0j, r1, 1.0, r3, r4, r5, theta_c, branch[:, None], phi, clip=True)
    a, b = B - r1, B - A
    cross = np.imag(np.conj(a) * b)
    cross = np.where(np.abs(cross) < 1e-12, 1e-12, cross)
    w = r5 * np.exp(1j * theta_c) / r3
    tracer = P - A
    dA = 1j * A
    beta = np.real(np.conj(b) * dA)
    d_params = np.stack([w * (-1j * a.real * b / cross),            # r1
                         w * (1j * r3 * a / cross) - tracer / r3,    # r3
                         w * (-1j * r4 * b / cross),                 # r4
                         tracer / r5,                                # r5
                         1j * tracer], axis=2)                       # theta_c
    return P, d_params, dA + w * (1j * beta * a / cross - dA)


def _candidate_angles(problem, n_grid):
    """Trial crank angles (C, n) and directions (C,) for the screening of every start."""
    n = len(problem.z)
    if problem.mode == "absolute":
        return problem.tau[None, :], np.ones(1)
    start = 2 * np.pi * np.arange(n_grid) / n_grid
    if problem.mode == "relative":
        return start[:, None] + problem.tau[None, :], np.ones(n_grid)
    chord = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(problem.z)))])
    chord /= chord[-1]
    spans = np.array([0.6, 1.2, 2.0, 2.8, 3.6, 4.4, 5.2, 2 * np.pi * (n - 1) / n])
    s, sp, sg = np.meshgrid(start, spans, [1.0, -1.0], indexing="ij")
    s, sp, sg = s.ravel(), sp.ravel(), sg.ravel()
    return s[:, None] + sg[:, None] * sp[:, None] * chord[None, :], sg


def screen_starts(problem, n_starts, n_pool, rng):
    """The ``n_starts`` most promising starts among ``n_pool`` random crank-rockers.

    Half the pool is drawn over the paper's ranges (section 2.1), half over the wider atlas
    ranges, with both assembly branches; each is tried at a grid of crank angles with its best
    similarity, and the best-fitting (linkage, angles) pairs are kept.

    Returns
    -------
    list of (params (5,), branch, phi (n,), sigma)
    """
    half = n_pool // 2
    params = np.vstack([sample_crank_rockers(half, seed=rng),
                        sample_crank_rockers(n_pool - half, seed=rng, **ATLAS_RANGES)])
    branch = np.where(rng.random(n_pool) < 0.5, -1, 1)
    phis, sigmas = _candidate_angles(problem, 12 if problem.mode == "free" else 36)
    r1, r3, r4, r5, theta_c = (params[:, j, None, None] for j in range(5))
    P = solve_joints(0j, r1, 1.0, r3, r4, r5, theta_c, branch[:, None, None], phis[None], clip=True)[2]
    F, pc, G = problem.similarity(P)
    cost = np.sum(np.abs(F[..., None] * pc - problem.target) ** 2, axis=-1)
    if problem.direction is not None:
        cost = np.where(np.real(np.conj(problem.direction) * G) > 0, cost, np.inf)
    best = np.argmin(cost, axis=1)
    order = np.argsort(cost[np.arange(n_pool), best])[:n_starts]
    return [(params[i], int(branch[i]), phis[best[i]], float(sigmas[best[i]])) for i in order]


def initial_unknowns(problem, starts):
    """The unknowns (B, k), branches (B,) and directions (B,) of screened starts."""
    U = []
    for params, _, phi, sg in starts:
        u = list(params)
        if problem.mode != "absolute":
            u.append(phi[0])
        if problem.mode == "free":
            u += list(np.clip(sg * np.diff(phi), 0.0, 2 * np.pi))
        U.append(u)
    return np.array(U, dtype=float), np.array([s[1] for s in starts]), np.array([s[3] for s in starts], float)


def refine(problem, U, branch, sigma, *, max_iter=2000, stop=1e-13, stall=True):
    """Levenberg-Marquardt on all starts at once (batched), with the analytic Jacobian.

    A step is projected onto the box bounds (:meth:`Problem.lower_bounds`) and taken only if it
    lowers the cost and keeps the unknowns feasible (see :meth:`Problem.rows`), so every start
    stays a crank-rocker. Each start keeps its own damping (Nielsen's update, by the ratio of
    the actual to the predicted gain); a start stops when its residual falls below ``stop``
    (relative RMS), when its damping grows past 1e12 (no step improves it any more) or, with ``stall``, when its cost is
    not halved in :data:`CHECK_EVERY` iterations. At each such check, an active start that has
    come within :data:`MERGE` of a better one (same branch and direction) stops and ends as
    that one's twin: many starts run into the same few solutions, and refining each of them to
    round-off took most of the time.

    Parameters
    ----------
    problem : Problem
    U : ndarray of shape (B, k)
        The starting unknowns.
    branch, sigma : ndarray of shape (B,)
        Assembly branch and crank direction of each start.
    max_iter : int, default 2000
    stop : float, default 1e-13
    stall : bool, default True

    Returns
    -------
    U : ndarray of shape (B, k)
        The unknowns found.
    rms : ndarray of shape (B,)
        Relative RMS error of the points.
    """
    U = U.copy()
    R, J, _ = problem.rows(U, branch, sigma)
    cost = np.sum(R**2, axis=1)
    damping, growth = np.full(len(U), 1e-3), np.full(len(U), 2.0)
    active = np.ones(len(U), bool)
    checkpoint = np.full(len(U), np.inf)
    twin = np.full(len(U), -1)
    for iteration in range(max_iter):
        idx = np.flatnonzero(active)
        if not len(idx):
            break
        Ja, Ra = J[idx], R[idx]
        Jt = Ja.transpose(0, 2, 1)
        H = Jt @ Ja
        g = Jt @ Ra[:, :, None]
        diag = np.diagonal(H, axis1=1, axis2=2)
        H = H + (damping[idx, None] * diag + 1e-15)[:, :, None] * np.eye(H.shape[1])
        step = np.linalg.solve(H, -g)[:, :, 0]
        # geodesic acceleration (Transtrum & Sethna 2012): the residual's second derivative along the
        # step by a finite difference, corrected for; kept where it is at most ACCELERATION times the step
        second = (problem.rows(U[idx] + PROBE * step, branch[idx], sigma[idx])[0] - Ra
                  - PROBE * np.einsum("bij,bj->bi", Ja, step)) * (2 / PROBE ** 2)
        accel = np.linalg.solve(H, -(Jt @ second[:, :, None]))[:, :, 0]
        size = np.linalg.norm(step, axis=1)
        ok = np.isfinite(accel).all(axis=1) & (np.linalg.norm(accel, axis=1) <= ACCELERATION * size)
        step = np.where(ok[:, None], step + 0.5 * accel, step)
        trial = np.maximum(U[idx] + step, problem.lower_bounds(U.shape[1]))   # projected onto the box
        predicted = cost[idx] - np.sum((R[idx] + np.einsum("bij,bj->bi", J[idx], trial - U[idx])) ** 2, axis=1)
        Rt, Jt, feasible = problem.rows(trial, branch[idx], sigma[idx])
        ct = np.sum(Rt**2, axis=1)
        better = feasible & np.isfinite(ct) & (ct < cost[idx])
        good, bad = idx[better], idx[~better]
        gain = np.clip((cost[good] - ct[better]) / np.maximum(predicted[better], 1e-300), 0.0, 1.0)
        U[good], R[good], J[good], cost[good] = trial[better], Rt[better], Jt[better], ct[better]
        # Nielsen's damping update: by the gain ratio on success, doubling growth on failure
        damping[good] = np.maximum(damping[good] * np.maximum(1 / 3, 1 - (2 * gain - 1) ** 3), 1e-15)
        growth[good] = 2.0
        damping[bad] *= growth[bad]
        growth[bad] *= 2
        rms = np.sqrt(cost)
        active = (rms > stop) & (damping < 1e12)
        if iteration % CHECK_EVERY == CHECK_EVERY - 1:
            if stall:  # stalled: the cost not halved since the last check
                active &= cost < 0.5 * checkpoint
                checkpoint = cost.copy()
            twin = _merge(problem, U, branch, sigma, cost, active, twin)
            active &= twin < 0
    merged = np.flatnonzero(twin >= 0)
    into = twin[merged]
    while np.any(twin[into] >= 0):        # a twin of a twin: follow it to the start that went on
        into = np.where(twin[into] >= 0, twin[into], into)
    U[merged], cost[merged] = U[into], cost[into]
    return U, np.sqrt(cost)


def _merge(problem, U, branch, sigma, cost, active, twin):
    """``twin`` (B,) with each active start that has come within :data:`MERGE` of a better one
    (same branch and direction, not itself a twin) pointed at the best such (-1: none)."""
    twin = twin.copy()
    angular = [4] + ([5] if problem.mode != "absolute" else [])
    live = np.flatnonzero(twin < 0)
    gap = np.abs(U[live, None, :] - U[None, live, :])
    gap[..., angular] = np.abs(np.angle(np.exp(1j * (U[live, None][..., angular] - U[None, live][..., angular]))))
    near = (np.max(gap, axis=2) < MERGE) & (branch[live, None] == branch[None, live]) & \
        (sigma[live, None] == sigma[None, live])
    ci, cj = cost[live, None], cost[None, live]
    near &= (ci > cj) | ((ci == cj) & (live[:, None] > live[None, :]))     # the worse, or the later of equals
    near &= active[live, None]
    has = near.any(axis=1)
    better = np.where(near, cost[None, live], np.inf).argmin(axis=1)
    twin[live[has]] = live[better[has]]
    return twin
