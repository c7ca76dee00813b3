"""Tests of linkage_lab.synthesis.refine: crank-rocker repair, descriptor and point refinement."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from linkage_lab import (
    PAPER_EXAMPLES,
    FourBar,
    LinkageLabError,
    PlacedFourBar,
    Similarity,
    UnassemblableError,
    coupler_curve,
    crank_turns_fully,
    fourier_descriptors,
    grashof_type,
    is_crank_rocker,
    rms_point_error,
    sample_crank_rockers,
    shape_distance,
)
from linkage_lab.descriptors import shape_embedding
from linkage_lab.synthesis.least_squares import batched_least_squares
from linkage_lab.synthesis.refine import (
    RefineResult,
    _coupler_derivatives,
    _point_residuals,
    _search_vector,
    nearest_crank_angles,
    refine_descriptors,
    refine_descriptors_batch,
    refine_points,
    refine_points_batch,
    repair_crank_rocker,
)

#: The paper's Table 2, example 1, input four-bar.
EXAMPLE1 = PAPER_EXAMPLES["example 1"]

length = st.floats(1e-3, 50.0, allow_nan=False)
angle = st.floats(-10.0, 10.0, allow_nan=False)
five = st.tuples(length, length, length, length, angle)


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def descriptors_of(params, n_points=180):
    return fourier_descriptors(coupler_curve(FourBar.from_params(params), n_points=n_points))


# --- is_crank_rocker on rows ---------------------------------------------------------------------------

def test_is_crank_rocker_on_rows_agrees_with_grashof_type():
    rng = np.random.default_rng(0)
    P = np.column_stack([rng.uniform(0.2, 6, (3000, 3)), rng.uniform(0.1, 3, 3000), rng.uniform(0, 6, 3000)])
    vectorised = is_crank_rocker(P)
    one_by_one = np.array([grashof_type(FourBar.from_params(p)).is_crank_rocker for p in P])
    np.testing.assert_array_equal(vectorised, one_by_one)
    assert 100 < vectorised.sum() < 2900            # both kinds are well represented


def test_is_crank_rocker_margin_is_stricter():
    P = sample_crank_rockers(2000, seed=1)
    assert is_crank_rocker(P).all()
    strict = is_crank_rocker(P, margin=0.05)
    assert 0 < (~strict).sum() < len(P)
    assert not is_crank_rocker([1.0, 3.0, 3.0, 1.0, 0.0])        # r1 equals the crank
    assert not is_crank_rocker([3.0, 1.5, 4.0, 1.0, 0.0])        # crank cannot turn


# --- repair_crank_rocker ------------------------------------------------------------------------------

@given(five)
@settings(max_examples=60)
def test_repair_always_returns_a_crank_rocker(params):
    p = repair_crank_rocker(params)
    assert p.shape == (5,)
    assert crank_turns_fully(p)
    assert grashof_type(FourBar.from_params(p)).is_crank_rocker
    assert is_crank_rocker(p)
    assert p[4] == params[4]                              # theta_c untouched
    assert p[3] == max(params[3], 1e-2)                   # r5 only lifted to its floor
    coupler_curve(FourBar.from_params(p), n_points=36)             # and it assembles everywhere


def test_repair_leaves_a_crank_rocker_unchanged():
    P = sample_crank_rockers(3000, seed=2)
    clear = P[is_crank_rocker(P, margin=0.01)]     # off the repair's 1e-2 safety margin
    assert len(clear) > 2500
    for p in clear:
        np.testing.assert_array_equal(repair_crank_rocker(p), p)
    np.testing.assert_array_equal(repair_crank_rocker(EXAMPLE1.params), EXAMPLE1.params)


def test_repair_does_not_modify_its_argument():
    p = np.array([0.5, 0.5, 9.0, 1.0, 2.0])
    repair_crank_rocker(p)
    np.testing.assert_array_equal(p, [0.5, 0.5, 9.0, 1.0, 2.0])


def test_repair_by_hand():
    # r3 + r4 = 4 cannot reach r1 + r2 = 5.01 + ...: both are stretched by the same factor
    p = repair_crank_rocker([4.0, 2.0, 2.0, 1.0, 0.5])
    assert p[0] == 4.0 and p[1] == pytest.approx(p[2]) and p[1] + p[2] == pytest.approx(5.01)
    # |r3 - r4| = 4 is more than r1 - r2 = 1: both are moved to the middle, the sum kept
    p = repair_crank_rocker([2.0, 1.5, 5.5, 1.0, 0.5])
    assert p[1] + p[2] == pytest.approx(7.0)
    assert abs(p[1] - p[2]) == pytest.approx(1.0 - 0.01)


# --- refine_descriptors -------------------------------------------------------------------------------

@pytest.mark.parametrize("objective", ["paper", "shape"])
def test_refine_descriptors_recovers_a_coupler_curve(objective):
    target = descriptors_of(EXAMPLE1.params)
    start = EXAMPLE1.params * np.array([1.03, 0.97, 1.02, 1.04, 1.01])
    start_residual = rms(descriptors_of(start) - target)
    result = refine_descriptors(start, target, objective=objective)
    assert isinstance(result, RefineResult) and result.nfev > 0
    assert is_crank_rocker(result.linkage) and result.linkage.branch == -1
    final_residual = rms(descriptors_of(result.linkage.params) - target)
    assert final_residual < start_residual / 100
    assert result.cost < 1e-6
    assert result.cost == pytest.approx(final_residual, abs=1e-9)   # the cost is what it says
    shape = shape_distance(coupler_curve(result.linkage), coupler_curve(EXAMPLE1))
    assert shape < 1e-5


def test_table2_optimised_four_bar_is_a_near_fixed_point(table2_example1):
    """The paper's optimised four-bar has nearly the input's descriptors; refinement from it
    cannot make the residual worse."""
    given_input, optimised = table2_example1
    target = descriptors_of(given_input)
    before = rms(descriptors_of(optimised) - target)
    result = refine_descriptors(optimised, target, max_nfev=15)
    assert result.cost <= before + 1e-12


@given(five)
@settings(max_examples=15)
def test_refine_descriptors_never_raises_from_any_start(params):
    target = descriptors_of(EXAMPLE1.params)
    result = refine_descriptors(params, target, max_nfev=4)
    assert is_crank_rocker(result.linkage)
    assert np.isfinite(result.cost)
    coupler_curve(result.linkage, n_points=36)


def test_refine_descriptors_from_an_unassemblable_start():
    start = [1.0, 1.0, 5.0, 1.0, 0.0]                    # the crank cannot turn at all
    with pytest.raises(UnassemblableError, match="cannot be assembled"):
        coupler_curve(FourBar.from_params(start))
    target = descriptors_of(EXAMPLE1.params)
    result = refine_descriptors(start, target, max_nfev=20)
    assert is_crank_rocker(result.linkage)
    assert result.cost < rms(target)                       # closer than the empty descriptor


def test_refine_descriptors_rejects_an_unknown_objective():
    with pytest.raises(LinkageLabError, match="objective.*'bogus'"):
        refine_descriptors(EXAMPLE1.params, np.zeros(22), objective="bogus")


# --- refine_descriptors_batch -------------------------------------------------------------------------

def test_refine_descriptors_batch_recovers_a_coupler_curve_from_each_start():
    target = descriptors_of(EXAMPLE1.params)
    starts = EXAMPLE1.params * np.array([[1.03, 0.97, 1.02, 1.04, 1.01], [0.98, 1.02, 0.99, 0.97, 1.0],
                                         [1.01, 1.01, 1.01, 1.01, 0.99]])
    results = refine_descriptors_batch(starts, target, max_nfev=40)
    assert len(results) == 3
    for start, result in zip(starts, results):
        assert isinstance(result, RefineResult) and result.nfev > 1
        assert is_crank_rocker(result.linkage) and result.linkage.branch == -1
        start_residual = rms(shape_embedding(descriptors_of(start)) - shape_embedding(target))
        assert result.cost < start_residual / 100
        assert shape_distance(coupler_curve(result.linkage), coupler_curve(EXAMPLE1)) < 1e-4


def test_refine_descriptors_batch_is_each_start_refined_alone():
    """The starts of a batch do not see each other: each ends where it ends alone."""
    target = descriptors_of(EXAMPLE1.params)
    starts = sample_crank_rockers(4, seed=8)
    together = refine_descriptors_batch(starts, target)
    for start, result in zip(starts, together):
        alone = refine_descriptors_batch([start], target)[0]
        np.testing.assert_allclose(result.linkage.params, alone.linkage.params, rtol=1e-9, atol=1e-12)
        assert result.nfev == alone.nfev


@given(st.lists(five, min_size=1, max_size=4))
@settings(max_examples=10, deadline=None)
def test_refine_descriptors_batch_never_raises_from_any_start(starts):
    target = descriptors_of(EXAMPLE1.params)
    for result in refine_descriptors_batch(starts, target, max_nfev=4):
        assert is_crank_rocker(result.linkage) and np.isfinite(result.cost)
        assert np.all(result.linkage.params[:3] <= 60) and result.linkage.params[3] <= 60     # within the bounds
        coupler_curve(result.linkage, n_points=36)


def test_refine_descriptors_batch_rejects_an_unknown_objective():
    with pytest.raises(LinkageLabError, match="objective.*'bogus'"):
        refine_descriptors_batch([EXAMPLE1.params], np.zeros(22), objective="bogus")


# --- the batched Levenberg-Marquardt ---------------------------------------------------------------------

def test_batched_least_squares_solves_linear_problems_with_own_numbers():
    """Residuals ``a_i . s + b_i t_i - y_i`` (x rows) and ``c_i . s + d_i t_i - w_i`` (y rows)
    plus two rows on s alone: linear, so the answer is numpy's least squares of the full matrix."""
    rng = np.random.default_rng(3)
    K, p, N = 3, 4, 7
    a, c = rng.normal(size=(K, N, p)), rng.normal(size=(K, N, p))
    b, d = rng.normal(size=(K, N)), rng.normal(size=(K, N))
    e = rng.normal(size=(K, 2, p))
    y, w, v = rng.normal(size=(K, N)), rng.normal(size=(K, N)), rng.normal(size=(K, 2))

    def residuals(x, owner):
        s, t = x[:, :p], x[:, p:]
        return np.concatenate([np.einsum("knp,kp->kn", a[owner], s) + b[owner] * t - y[owner],
                               np.einsum("knp,kp->kn", c[owner], s) + d[owner] * t - w[owner],
                               np.einsum("kip,kp->ki", e[owner], s) - v[owner]], axis=1)

    def jacobian(x, owner, r):
        return np.concatenate([a[owner], c[owner], e[owner]], axis=1), b[owner], d[owner]

    fit = batched_least_squares(residuals, jacobian, np.zeros((K, p + N)), p, max_nfev=50)
    for k in range(K):
        full = np.zeros((2 * N + 2, p + N))
        full[:N, :p], full[N:2 * N, :p], full[2 * N:, :p] = a[k], c[k], e[k]
        full[np.arange(N), p + np.arange(N)], full[N + np.arange(N), p + np.arange(N)] = b[k], d[k]
        exact = np.linalg.lstsq(full, np.concatenate([y[k], w[k], v[k]]), rcond=None)[0]
        # it stops once a step lowers the cost by less than 1e-12 of it
        least = np.sum(residuals(exact[None], [k]) ** 2)
        assert least * (1 - 1e-12) <= np.sum(residuals(fit.x[k][None], [k]) ** 2) <= least * (1 + 1e-11)
        np.testing.assert_allclose(fit.x[k], exact, rtol=1e-6, atol=1e-8)
        assert 1 < fit.nfev[k] < 50


def _rosenbrock_problems():
    """Rosenbrock's valley from three starts (no own numbers): a slow crawl along the floor."""
    def residuals(x, owner):
        return np.column_stack([10 * (x[:, 1] - x[:, 0] ** 2), 1 - x[:, 0]])

    def jacobian(x, owner, r):
        J = np.zeros((len(x), 2, 2))
        J[:, 0, 0], J[:, 0, 1], J[:, 1, 0] = -20 * x[:, 0], 10, -1
        return J, np.zeros((len(x), 0)), np.zeros((len(x), 0))

    return residuals, jacobian, np.array([[-1.2, 1.0], [-2.0, 3.0], [0.5, -1.0]])


def test_batched_least_squares_without_a_stall_rule_is_unchanged_by_a_zero_fraction():
    residuals, jacobian, x0 = _rosenbrock_problems()
    plain = batched_least_squares(residuals, jacobian, x0, 2, max_nfev=200)
    never = batched_least_squares(residuals, jacobian, x0, 2, max_nfev=200, stall=(5, 0.0))
    np.testing.assert_array_equal(never.x, plain.x)
    np.testing.assert_array_equal(never.nfev, plain.nfev)
    np.testing.assert_allclose(plain.x, 1.0, atol=1e-6)        # the valley's end, (1, 1)


@pytest.mark.parametrize("window", [1, 3, 7])
def test_batched_least_squares_stops_a_fit_at_its_first_stalled_window(window):
    residuals, jacobian, x0 = _rosenbrock_problems()
    # a cost that must fall by all of itself in each window always stalls: at the first check
    fit = batched_least_squares(residuals, jacobian, x0, 2, max_nfev=200, stall=(window, 1.0))
    np.testing.assert_array_equal(fit.nfev, 1 + window)


def test_batched_least_squares_stall_rule_leaves_fits_that_gain_enough():
    residuals, jacobian, x0 = _rosenbrock_problems()
    cost = lambda x: np.sum(residuals(x, None) ** 2, axis=1)  # noqa: E731
    plain = batched_least_squares(residuals, jacobian, x0, 2, max_nfev=200)
    # every 4 evaluations of these three fits lower the cost by more than half: no stall
    halving = batched_least_squares(residuals, jacobian, x0, 2, max_nfev=200, stall=(4, 0.5))
    np.testing.assert_array_equal(halving.x, plain.x)
    # asking for 90%, the first start's first 4 evaluations fall short and it stops there
    ruled = batched_least_squares(residuals, jacobian, x0, 2, max_nfev=200, stall=(4, 0.9))
    np.testing.assert_array_equal(ruled.nfev, [5, *plain.nfev[1:]])
    assert cost(ruled.x[:1])[0] > 0.1 * cost(x0[:1])[0]
    np.testing.assert_array_equal(ruled.x[1:], plain.x[1:])


@given(st.integers(0, 2**32 - 1), st.booleans())
@settings(max_examples=20, deadline=None)
def test_coupler_derivatives_agree_with_central_differences(seed, mirror):
    """The chain rule through Eqs 3-8 against central differences of the residuals themselves."""
    rng = np.random.default_rng(seed)
    fourbar = FourBar.from_params(sample_crank_rockers(1, seed=rng)[0])
    placed = fourbar.moved(Similarity(offset=complex(*rng.normal(size=2)), rotation=rng.uniform(0, 6),
                                      scale=rng.uniform(0.3, 3), mirror=mirror))
    angles = rng.uniform(0, 2 * np.pi, 12)
    x = _search_vector(placed, angles)[None]
    z = placed.coupler_curve(angles=angles) + 0.1
    root = rng.uniform(0.5, 1.5, 12)
    shared, own = _coupler_derivatives(x, placed.branch, root)
    h = 1e-6

    def gaps(x):
        r = _point_residuals(x, z, placed.branch, 100.0, placed.r2, root)[0]
        return r[:12] + 1j * r[12:24]

    for j in range(9):
        step = np.zeros_like(x)
        step[0, j] = h
        central = (gaps(x + step) - gaps(x - step)) / (2 * h)
        np.testing.assert_allclose(shared[0, j], central, rtol=1e-5, atol=1e-6 * np.abs(central).max())
    step = np.zeros_like(x)
    step[0, 9:] = h
    np.testing.assert_allclose(own[0], (gaps(x + step) - gaps(x - step)) / (2 * h), rtol=1e-5, atol=1e-7)


# --- refine_points ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def placed_target():
    placed = EXAMPLE1.moved(Similarity(offset=3 + 4j, rotation=0.8, scale=2.5, mirror=True))
    rng = np.random.default_rng(0)
    angles = np.sort(rng.uniform(0, 2 * np.pi, 50))
    return placed, angles, placed.coupler_curve(angles=angles)


def perturbed(placed, k=0.01):
    return PlacedFourBar(placed.O2 + 2 * k, placed.O4 - 3j * k, placed.r2 * (1 + k), placed.r3 * (1 - k),
                         placed.r4 * (1 + k), placed.r5 * (1 + k), placed.theta_c + 2 * k, branch=placed.branch)


def test_refine_points_fits_the_true_curve(placed_target):
    placed, _, points = placed_target
    start = perturbed(placed)
    start_error = rms_point_error(points, start.coupler_curve(n_points=20_000))
    result = refine_points(start, points)
    assert isinstance(result.linkage, PlacedFourBar)
    assert is_crank_rocker(result.linkage) and result.linkage.branch == placed.branch
    scale = placed.r2
    assert result.cost < 1e-6 * scale
    fitted_error = rms_point_error(points, result.linkage.coupler_curve(n_points=20_000))
    assert fitted_error < 1e-6 * scale < start_error / 1000
    # the cost is at angles the fit chose; the distance to the whole curve cannot exceed it
    assert fitted_error <= result.cost + 1e-7 * scale


def test_refine_points_with_given_angles(placed_target):
    placed, angles, points = placed_target
    result = refine_points(perturbed(placed, 0.003), points, angles=angles + 0.01, max_nfev=40)
    assert result.cost < 1e-6 * placed.r2
    assert is_crank_rocker(result.linkage)


def test_refine_points_keeps_a_crank_rocker_when_pulled_away():
    """Points of an ellipse far wider than the linkage can trace: the fit must still end on
    a crank-rocker (the start itself if nothing better is found), with a finite cost."""
    start = EXAMPLE1.moved(Similarity(offset=-1 - 1j, scale=0.5))
    t = np.linspace(0, 2 * np.pi, 30, endpoint=False)
    points = 40 * np.cos(t) + 1j * np.sin(t)
    result = refine_points(start, points, max_nfev=30)
    assert is_crank_rocker(result.linkage)
    assert np.isfinite(result.cost)
    assert rms_point_error(points, result.linkage.coupler_curve(n_points=2000)) <= result.cost + 1e-9


def test_refine_points_batch_fits_each_start_as_refine_points_does(placed_target):
    """Starts fitted together (of both branches) end where each ends alone."""
    placed, _, points = placed_target
    mirrored = placed.moved(Similarity(mirror=True))
    starts = [perturbed(placed), perturbed(placed, 0.02), perturbed(mirrored, 0.005)]
    together = refine_points_batch(starts, points, max_nfev=40)
    assert [r.linkage.branch for r in together] == [s.branch for s in starts]
    for start, result in zip(starts, together):
        alone = refine_points(start, points, max_nfev=40)
        assert result.cost == pytest.approx(alone.cost, rel=1e-6, abs=1e-12)
        assert result.nfev == alone.nfev
        np.testing.assert_allclose(result.linkage.to_fourbar().params, alone.linkage.to_fourbar().params,
                                   rtol=1e-6, atol=1e-9)
    assert together[0].cost < 1e-6 * placed.r2          # the true curve, found from the near starts


def test_refine_points_uses_no_more_than_max_nfev(placed_target):
    placed, _, points = placed_target
    for budget in (1, 2, 7):
        result = refine_points(perturbed(placed, 0.05), points, max_nfev=budget)
        assert result.nfev <= budget
    unmoved = refine_points(perturbed(placed, 0.05), points, max_nfev=1).linkage     # only the start evaluated
    np.testing.assert_allclose(unmoved.to_fourbar().params, perturbed(placed, 0.05).to_fourbar().params, rtol=1e-12)


# --- nearest_crank_angles ----------------------------------------------------------------------------

def test_nearest_crank_angles_on_grid_points_are_exact(placed_target):
    placed, _, _ = placed_target
    grid = 2 * np.pi * np.arange(720) / 720
    pick = grid[::37]
    np.testing.assert_array_equal(nearest_crank_angles(placed, placed.coupler_curve(angles=pick)), pick)


def test_nearest_crank_angles_are_within_one_step(placed_target):
    placed, angles, points = placed_target
    found = nearest_crank_angles(placed, points, n_points=360)
    assert found.shape == angles.shape
    assert np.all((found >= 0) & (found < 2 * np.pi))
    gap = np.abs(np.angle(np.exp(1j * (found - angles))))
    assert gap.max() <= 2 * np.pi / 360
    # and real points as an (N, 2)-like complex input of any shape
    assert nearest_crank_angles(placed, points.reshape(5, 10)).shape == (50,)


# --- refine_points with weights -------------------------------------------------------------------------

def test_refine_points_equal_weights_are_no_weights(placed_target):
    placed, _, points = placed_target
    plain = refine_points(perturbed(placed), points, max_nfev=30)
    equal = refine_points(perturbed(placed), points, max_nfev=30, weights=np.full(points.size, 7.0))
    assert equal.linkage == plain.linkage and equal.cost == plain.cost


def test_integer_weights_fit_like_repeated_points(placed_target):
    """Weight k on a point is k copies of it (each copy's own angle ends at the same place)."""
    placed, _, points = placed_target
    rng = np.random.default_rng(5)
    noisy = points + 0.01 * placed.r2 * (rng.standard_normal(points.size) + 1j * rng.standard_normal(points.size))
    weights = rng.integers(1, 5, points.size)
    weighted = refine_points(perturbed(placed), noisy, weights=weights)
    repeated = refine_points(perturbed(placed), np.repeat(noisy, weights))
    assert weighted.cost == pytest.approx(repeated.cost, rel=1e-4)
    fitted = rms_point_error(noisy, weighted.linkage.coupler_curve(n_points=20_000))
    assert fitted == pytest.approx(rms_point_error(noisy, repeated.linkage.coupler_curve(n_points=20_000)), rel=1e-3)
    # and the weighted cost is the weighted RMS of the distances, not the plain one
    gaps = np.abs(noisy - weighted.linkage.coupler_curve(angles=nearest_crank_angles(weighted.linkage, noisy,
                                                                                    n_points=20_000)))
    assert weighted.cost == pytest.approx(np.sqrt(np.average(gaps ** 2, weights=weights)), rel=2e-2)


@pytest.mark.parametrize("weights", [np.ones(3), np.zeros(50), np.full(50, np.nan), -np.ones(50)])
def test_refine_points_refuses_bad_weights(placed_target, weights):
    from linkage_lab import LinkageLabError

    placed, _, points = placed_target
    with pytest.raises(LinkageLabError, match="weights must be 50 positive"):
        refine_points(placed, points, weights=weights)


def test_nearest_crank_angles_are_the_brute_force_nearest(placed_target):
    placed, _, points = placed_target
    noisy = points + 0.05 * np.exp(1j * np.arange(points.size))
    grid = 2 * np.pi * np.arange(720) / 720
    brute = grid[np.argmin(np.abs(noisy[:, None] - placed.coupler_curve(angles=grid)[None, :]), axis=1)]
    np.testing.assert_array_equal(nearest_crank_angles(placed, noisy), brute)


def test_nearest_crank_angles_of_a_point_that_is_not_finite_is_nan(placed_target):
    placed, _, points = placed_target
    found = nearest_crank_angles(placed, np.array([points[0], np.nan, complex(np.inf, 0), points[1]]))
    assert np.isnan(found[1:3]).all() and np.isfinite(found[[0, 3]]).all()


def test_nearest_crank_angles_of_an_unassemblable_linkage_is_refused():
    with pytest.raises(UnassemblableError, match="cannot be assembled"):
        nearest_crank_angles(FourBar.from_params([10, 1.5, 1.5, 1, 0.3]), [0j])
