"""Levenberg-Marquardt for many least-squares problems at once, vectorised over the problems.

:func:`batched_least_squares` runs one Levenberg-Marquardt iteration for K problems together
(numpy over the problems), so that a search over many starts costs a few large array operations
per iteration rather than many small ones. A problem's unknowns are shared numbers (the nine of
a placed four-bar, say) and, optionally, own numbers each seen by two residuals only (a point's
crank angle, seen by its x and y gaps): each damped step eliminates the own numbers exactly, so
its cost does not grow with their count beyond the residuals themselves.
:func:`forward_differences` gives a Jacobian for problems without own numbers.

:mod:`linkage_lab.synthesis.refine` fits descriptors and points with it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LeastSquaresFit", "forward_differences", "batched_least_squares"]


@dataclass(frozen=True)
class LeastSquaresFit:
    """The outcome of :func:`batched_least_squares`.

    Attributes
    ----------
    x : ndarray of shape (K, n)
        The solutions, one row per problem.
    nfev : ndarray of shape (K,)
        Residual evaluations each problem used (Jacobians not counted).
    """

    x: np.ndarray
    nfev: np.ndarray


def forward_differences(residuals, step):
    """A Jacobian by forward steps, for :func:`batched_least_squares` problems without own numbers.

    Parameters
    ----------
    residuals : callable
        As for :func:`batched_least_squares`.
    step : ndarray of shape (K, p)
        The step of each number of each problem.

    Returns
    -------
    callable
        ``jacobian(x, owner, r)``: the (k, R, p) Jacobians at rows ``x`` (k, p) whose residuals
        are ``r``, from one batched evaluation of all the steps, and two empty (k, 0) arrays.
    """
    def jacobian(x, owner, r):
        k, p = x.shape
        h = step[owner]
        stepped = np.repeat(x[:, None, :], p, axis=1)
        stepped[:, np.arange(p), np.arange(p)] += h
        diff = residuals(stepped.reshape(-1, p), np.repeat(owner, p)).reshape(k, p, -1) - r[:, None, :]
        return (diff / h[..., None]).transpose(0, 2, 1), np.zeros((k, 0)), np.zeros((k, 0))

    return jacobian


def batched_least_squares(residuals, jacobian, x0, n_shared, max_nfev, lower=None, upper=None,
                           ftol=1e-12, xtol=1e-12, stall=None):
    """Levenberg-Marquardt for K least-squares problems at once, vectorised over the problems.

    Each search vector is ``n_shared`` shared numbers and N = n - n_shared own numbers (N may
    be 0); residual ``i`` and ``N + i`` see the shared numbers and own number i only, the rest
    the shared numbers only (a point fit: x and y of point i, its crank angle, then hinges).
    Each damped step eliminates the own numbers exactly (for fixed shared numbers each is a
    one-dimensional damped least-squares problem in its two rows), which leaves a problem in
    the shared numbers alone, solved by a QR factorisation of its Jacobian stacked over the
    damping (as MINPACK does, so that near-singular directions are not squared): one
    ``n_shared``-column QR per problem, whatever N. The damping is Marquardt's (scaled by the
    largest column norms of the Jacobian seen so far, as MINPACK scales), adapted by Nielsen's
    rule; steps are clipped into the bounds. A problem stops when a step changes its cost or its
    search vector by less than ``ftol``/``xtol`` relative, or after ``max_nfev`` evaluations of
    its residuals (Jacobians not counted). The tolerances are tight (a fit from any start near
    a minimum ends at that minimum to about 1e-9, as a few more steps cost little next to the
    budgets). With ``stall``, a problem also stops when its cost fell by less than a fraction
    over a number of evaluations: a fit crawling along a valley floor far from any exact fit
    (where the tight tolerances would spend the whole budget for gains in the fifth digit).

    Parameters
    ----------
    residuals : callable
        ``residuals(X, owner)``: residual rows (M, R) of search vectors X (M, n), where
        ``owner`` (M,) says which problem each row belongs to.
    jacobian : callable
        ``jacobian(X, owner, r)``, at rows X whose residuals are r: the derivatives by the
        shared numbers (M, R, n_shared), and those of residuals ``i`` and ``N + i`` by own
        number i (two (M, N) arrays).
    x0 : ndarray of shape (K, n)
    n_shared : int
    max_nfev : int
    lower, upper : ndarray of shape (n,), optional
        Bounds (steps are clipped into them).
    ftol, xtol : float, default 1e-12
        Relative change of the cost (actual and predicted) and of the search vector below which
        a problem stops.
    stall : (int, float), optional
        ``(window, fraction)``: a problem stops once its cost fell by less than ``fraction`` of
        itself over the last ``window`` evaluations (checked every ``window`` evaluations).

    Returns
    -------
    LeastSquaresFit
    """
    K, n = x0.shape
    N = n - n_shared
    x = x0.copy()
    r = residuals(x, np.arange(K))
    cost = np.sum(r ** 2, axis=1)
    mu, nu = np.full(K, 1e-3), np.full(K, 2.0)
    nfev = np.ones(K, dtype=int)
    active = np.isfinite(cost) & (max_nfev > 1)
    fresh = np.ones(K, dtype=bool)          # the Jacobian is to be computed at x
    J_s = np.zeros((K, r.shape[1], n_shared))
    own_x, own_y = np.zeros((K, N)), np.zeros((K, N))
    D_s, D_t = np.zeros((K, n_shared)), np.zeros((K, N))
    eye = np.eye(n_shared)
    window, fraction = (max_nfev + 1, 0.0) if stall is None else stall
    anchor_cost, anchor_nfev = cost.copy(), nfev.copy()      # the cost and count when last checked
    while active.any():
        update = np.flatnonzero(active & fresh)
        if update.size:
            J_s[update], own_x[update], own_y[update] = jacobian(x[update], update, r[update])
            D_s[update] = np.maximum(D_s[update], np.sum(J_s[update] ** 2, axis=1))
            D_t[update] = np.maximum(D_t[update], own_x[update] ** 2 + own_y[update] ** 2)
            fresh[update] = False
        k = np.flatnonzero(active)
        floor = np.maximum(1e-12 * np.maximum(D_s[k].max(axis=1), D_t[k].max(axis=1, initial=0)), 1e-30)[:, None]
        a, b = own_x[k], own_y[k]
        speed = a * a + b * b
        damp_t = mu[k, None] * np.maximum(D_t[k], floor)
        # eliminating own number i leaves rows x_i, y_i multiplied by I - alpha c c^T / |c|^2,
        # c = (a_i, b_i), with (1 - alpha)^2 = damping / (|c|^2 + damping)
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.where(speed > 0, (1 - np.sqrt(damp_t / (speed + damp_t))) / speed, 0.0)
        J, rr = J_s[k].copy(), r[k].copy()
        if N:
            along = a[..., None] * J[:, :N] + b[..., None] * J[:, N:2 * N]         # c^T J, per point
            along_r = a * rr[:, :N] + b * rr[:, N:2 * N]
            J[:, :N] -= (alpha * a)[..., None] * along
            J[:, N:2 * N] -= (alpha * b)[..., None] * along
            rr[:, :N] -= alpha * a * along_r
            rr[:, N:2 * N] -= alpha * b * along_r
        stacked = np.concatenate([J, np.sqrt(mu[k, None] * np.maximum(D_s[k], floor))[..., None] * eye], axis=1)
        q, upper_triangle = np.linalg.qr(stacked)
        with np.errstate(all="ignore"):
            step_s = -np.linalg.solve(upper_triangle, np.matmul(q[:, : J.shape[1]].transpose(0, 2, 1),
                                                                 rr[..., None]))[..., 0]
            moved_rows = r[k] + np.matmul(J_s[k], step_s[..., None])[..., 0]
            step_t = -(a * moved_rows[:, :N] + b * moved_rows[:, N:2 * N]) / (speed + damp_t)
        trial = x[k] + np.concatenate([step_s, step_t], axis=1)
        if lower is not None:
            trial = np.clip(trial, lower, upper)
        moved = trial - x[k]
        r_trial = residuals(trial, k)
        cost_trial = np.sum(r_trial ** 2, axis=1)
        nfev[k] += 1
        # the reduction the linear model predicts for the step taken
        model = r[k] + np.matmul(J_s[k], moved[:, :n_shared, None])[..., 0]
        if N:
            model[:, :N] += a * moved[:, n_shared:]
            model[:, N:2 * N] += b * moved[:, n_shared:]
        predicted = cost[k] - np.sum(model ** 2, axis=1)
        with np.errstate(all="ignore"):
            rho = (cost[k] - cost_trial) / predicted
        good = np.isfinite(rho) & (rho > 1e-4) & np.isfinite(cost_trial)
        small_step = np.linalg.norm(moved, axis=1) <= xtol * (np.linalg.norm(x[k], axis=1) + xtol)
        small_gain = (np.abs(cost[k] - cost_trial) <= ftol * cost[k]) & (predicted <= ftol * cost[k])
        accepted, rejected = k[good], k[~good]
        x[accepted], r[accepted], cost[accepted], fresh[accepted] = trial[good], r_trial[good], cost_trial[good], True
        mu[accepted] *= np.maximum(1 / 3, 1 - (2 * rho[good] - 1) ** 3)
        nu[accepted] = 2.0
        mu[rejected] *= nu[rejected]
        nu[rejected] *= 2.0
        done = small_step | small_gain | (cost[k] == 0) | (mu[k] > 1e16) | (nfev[k] >= max_nfev)
        due = nfev[k] - anchor_nfev[k] >= window
        done |= due & (cost[k] > (1 - fraction) * anchor_cost[k])
        anchor_cost[k[due]], anchor_nfev[k[due]] = cost[k[due]], nfev[k[due]]
        active[k[done]] = False
    return LeastSquaresFit(x, nfev)
