"""Precision points (issue 19): exact through few points, timing, fixed pivots, the classic problems."""

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import linkage_lab as ll
from linkage_lab.core import FourBar, PlacedFourBar, coupler_points, grashof_type
from linkage_lab.errors import LinkageLabError
from linkage_lab.synthesis.precision import max_exact_points, solve_precision_points
from linkage_lab.synthesis.sampling import sample_crank_rockers

CLASSIC = Path(__file__).resolve().parents[1] / "notebooks" / "data" / "classic"
TOL = 1e-9


def coupler_targets(n_points, seed, spread=0.9):
    """``n_points`` of a random placed crank-rocker's coupler curve, at known crank angles from its ground line."""
    rng = np.random.default_rng(seed)
    fourbar = FourBar.from_params(sample_crank_rockers(1, seed=rng)[0], branch=int(rng.choice([-1, 1])))
    placed = fourbar.placed(translation=complex(*rng.normal(size=2)), rotation=rng.uniform(0, 6), scale=2.0)
    angles = np.sort(rng.uniform(0, spread * 2 * np.pi, n_points)) + rng.uniform(0, 2 * np.pi)
    return coupler_points(*placed.placed_numbers, angles + placed.ground_angle), angles, placed


def traced(solution):
    placed = solution.placed
    return coupler_points(*placed.placed_numbers, solution.crank_angles + placed.ground_angle)


def load_classic(name):
    data = json.loads((CLASSIC / f"{name}.json").read_text())
    return data, np.array(data["points"], float)


def published_best(data, points):
    """The best published crank-rocker's tracking error (sum of squares), recomputed from its design."""
    z = points[:, 0] + 1j * points[:, 1]
    errors = []
    for design in data["designs"]:
        placed = PlacedFourBar.from_dict(design["placed"])
        if grashof_type(placed).is_crank_rocker:   # the designs' crank angles are absolute (from +x)
            traced_points = coupler_points(*placed.placed_numbers, np.asarray(design["crank_angles"]))
            errors.append(np.sum(np.abs(traced_points - z) ** 2))
    return min(errors)


def test_five_timed_points_of_a_coupler_curve_are_passed_exactly_at_their_timing():
    points, angles, _ = coupler_targets(5, seed=1)
    solutions = solve_precision_points(points, timing=angles - angles[0])
    best = solutions[0]
    assert best.exact and best.rms_error_relative <= TOL
    assert grashof_type(best.placed).is_crank_rocker
    assert np.allclose(np.abs(traced(best) - points), 0, atol=1e-8)
    steps = np.angle(np.exp(1j * (best.crank_angles - best.crank_angles[0])))
    assert np.allclose(steps, np.angle(np.exp(1j * (angles - angles[0]))), atol=1e-9)
    # ranked: the exact ones by their worst transmission angle, best first
    worst = [s.worst_transmission_angle for s in solutions if s.exact]
    assert worst == sorted(worst, reverse=True)


def test_nine_untimed_points_of_a_coupler_curve_are_passed_exactly():
    points, _, _ = coupler_targets(9, seed=4)
    best = solve_precision_points(points)[0]
    assert best.exact and best.rms_error_relative <= TOL
    # in the points' order, the crank turning one way less than a turn
    steps = np.diff(np.unwrap(best.crank_angles))
    steps = np.mod(np.diff(best.crank_angles) * np.sign(steps.sum()), 2 * np.pi)
    assert steps.sum() < 2 * np.pi


def test_three_points_the_standard_dyad_case_have_many_exact_solutions():
    points = np.array([[0.0, 0.0], [1.0, 0.4], [2.0, 0.1]])
    solutions = solve_precision_points(points, n_starts=24)
    exact = [s for s in solutions if s.exact]
    assert len(exact) >= 5
    assert all(np.max(np.abs(traced(s) - (points[:, 0] + 1j * points[:, 1]))) < 1e-8 for s in exact)


def test_a_fixed_crank_pivot_is_honoured_exactly():
    points, angles, placed = coupler_targets(4, seed=7)   # 4 timed points: the limit with O2 fixed
    best = solve_precision_points(points, timing=angles - angles[0], crank_pivot=placed.O2)[0]
    assert best.exact
    assert best.placed.O2 == placed.O2
    xy = solve_precision_points(points, timing=angles - angles[0], n_starts=16,
                                crank_pivot=(placed.O2.real, placed.O2.imag))[0]
    assert xy.placed.O2 == placed.O2


def test_a_ground_angle_is_honoured_and_timing_is_then_absolute():
    points, angles, placed = coupler_targets(4, seed=11)
    best = solve_precision_points(points, timing=angles, ground_angle=placed.ground_angle)[0]
    assert best.exact
    assert abs(np.angle(np.exp(1j * (best.placed.ground_angle - placed.ground_angle)))) < 1e-12
    assert np.allclose(best.crank_angles, np.mod(angles, 2 * np.pi), atol=1e-12)


def test_the_limits_are_counted_again_with_fixed_pivots():
    assert [max_exact_points(timed=False, crank_pivot=p, ground_angle=g)
            for p, g in ((0, 0), (1, 0), (0, 1), (1, 1))] == [9, 7, 8, 6]
    assert [max_exact_points(timed=True, crank_pivot=p, ground_angle=g)
            for p, g in ((0, 0), (1, 0), (0, 1), (1, 1))] == [5, 4, 4, 3]


def test_the_classic_five_timed_points_no_worse_than_the_best_published_design():
    data, points = load_classic("five_timed")
    published = published_best(data, points)
    assert published == pytest.approx(1.284e-6, rel=1e-3)     # reproduced before compared
    solve = data["solve"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")      # 5 > 3 points: approximate, and no warning for that
        solutions = solve_precision_points(points, timing=solve["timing"], crank_pivot=complex(*solve["crank_pivot"]),
                                           ground_angle=solve["ground_angle"], n_starts=24)
    best = min(solutions, key=lambda s: s.sum_sq_error)
    assert not best.exact
    assert best.placed.O2 == 0 and abs(best.placed.ground_angle) < 1e-12
    assert np.allclose(best.crank_angles, solve["timing"])
    assert best.sum_sq_error <= published


def test_cabreras_six_points_on_a_line_no_worse_than_the_best_published_crank_rocker():
    data, points = load_classic("line6")
    published = published_best(data, points)
    assert published == pytest.approx(4.067e-12, rel=1e-3)
    solutions = solve_precision_points(points, n_starts=32)
    assert grashof_type(solutions[0].placed).is_crank_rocker
    assert min(s.sum_sq_error for s in solutions) <= published


@settings(max_examples=8, deadline=None)
@given(rotation=st.floats(-np.pi, np.pi), scale=st.floats(1e-3, 1e3),
       shift=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)))
def test_a_similarity_of_the_points_gives_the_same_relative_error(rotation, scale, shift):
    # seven timed points: more than a four-bar passes exactly, so the error is a real least-squares figure
    points = np.exp(1j * np.linspace(0, 2.5, 7)) * (1 + 0.3 * np.linspace(0, 1, 7) ** 2)
    timing = np.linspace(0, 1.5, 7)
    moved = complex(*shift) + scale * np.exp(1j * rotation) * points
    a = solve_precision_points(points, timing=timing, n_starts=6)[0]
    b = solve_precision_points(moved, timing=timing, n_starts=6)[0]
    assert a.rms_error_relative > 1e-6
    assert b.rms_error_relative == pytest.approx(a.rms_error_relative, rel=1e-6)


POINTS5 = [[0, 0], [1, 0.2], [2, 0.5], [3, 0.3], [4, 0]]


@pytest.mark.parametrize("timing, words", [
    ([0, 0.1, 0.2], "one crank angle per point, 5, got 3"),
    ([0, 0.2, 0.1, 0.3, 0.4], "strictly monotone"),
    ([0, 0.1, 0.1, 0.3, 0.4], "strictly monotone"),
    ([0, 2, 4, 6, 6.3], "under one turn"),
    ([0, 0.1, np.nan, 0.3, 0.4], "finite"),
])
def test_bad_timing_is_refused_naming_the_problem(timing, words):
    with pytest.raises(LinkageLabError, match=words):
        solve_precision_points(POINTS5, timing=timing)


@pytest.mark.parametrize("points, words", [
    ([[0, 0], [1, np.nan], [2, 0]], "finite"),
    ([[0, 0], [1, 1]], "at least 3"),
    ([[0, 0], [1, 1], [0, 0], [2, 1]], "points 0 and 2 repeat"),
    ([1, 2, 3], r"\(n, 2\) array"),
])
def test_bad_points_are_refused_naming_the_problem(points, words):
    with pytest.raises(LinkageLabError, match=words):
        solve_precision_points(points)


def test_exact_is_refused_with_more_points_than_can_be_passed_exactly():
    points = np.exp(1j * np.linspace(0, 3, 6))
    with pytest.raises(LinkageLabError, match="at most 5"):
        solve_precision_points(points, timing=np.linspace(0, 1, 6), exact=True)


def test_a_crank_pivot_no_crank_rocker_can_use_gives_the_best_with_a_warning():
    points = [[0, 0], [1, 0], [2, 0], [3, 0]]
    with pytest.warns(UserWarning, match=r"no crank-rocker passes the 4 points exactly with the crank pivot at "
                                         r"\(1.5\+0j\): the best found is at relative RMS"):
        solutions = solve_precision_points(points, timing=[0, 0.3, 0.6, 0.9], crank_pivot=1.5, n_starts=8)
    assert solutions[0].placed.O2 == 1.5 and not solutions[0].exact


def test_a_size_budget_that_cannot_be_met_names_the_binding_constraint():
    points, _, _ = coupler_targets(3, seed=2)
    with pytest.warns(UserWarning, match=r"satisfies max_size=0.01"):
        solutions = solve_precision_points(points, n_starts=4, max_size=0.01)
    assert len(solutions) == 1
    roomy = solve_precision_points(points, n_starts=8, max_size=20)
    assert all(s.size <= 20 for s in roomy)


# --- precision points through synthesize (the one pipeline) ---

def synthesised_error_at_angles(result):
    """RMS distance from each given point to the coupler point at its reported crank angle."""
    placed = result.placed
    traced_points = placed.coupler_curve(angles=result.crank_angles + placed.ground_angle)
    return float(np.sqrt(np.mean(np.abs(traced_points - result.points) ** 2)))


@pytest.mark.parametrize("mode", ["closed", "partial"])
def test_synthesize_with_timing_passes_five_points_exactly_at_their_timing(mode):
    points, angles, _ = coupler_targets(5, seed=11)
    result = ll.synthesize(points, timing=angles - angles[0], mode=mode)
    assert result.rms_error_relative <= TOL
    assert synthesised_error_at_angles(result) <= result.rms_error * (1 + 1e-9) + 1e-15
    steps = np.angle(np.exp(1j * (result.crank_angles - result.crank_angles[0])))
    assert np.allclose(steps, np.angle(np.exp(1j * (angles - angles[0]))), atol=1e-8)
    assert result.to_dict()["crank_angles"] == pytest.approx(result.crank_angles.tolist())
    assert (result.crank_interval is None) == (mode == "closed")


def test_synthesize_routes_nine_untimed_points_to_the_exact_fit():
    points, _, _ = coupler_targets(9, seed=2)
    result = ll.synthesize(points)
    assert result.rms_error_relative <= TOL
    assert synthesised_error_at_angles(result) <= result.rms_error * (1 + 1e-9) + 1e-15


def test_synthesize_with_a_crank_pivot_and_ground_angle_honours_both():
    points, angles, placed = coupler_targets(3, seed=4)
    result = ll.synthesize(points, timing=angles, crank_pivot=placed.O2, ground_angle=placed.ground_angle)
    assert abs(result.placed.O2 - placed.O2) < 1e-9
    assert abs(np.angle(np.exp(1j * (result.placed.ground_angle - placed.ground_angle)))) < 1e-9
    assert result.rms_error_relative <= TOL


def test_synthesize_all_returns_the_distinct_exact_solutions_ranked_by_transmission_angle():
    points, angles, _ = coupler_targets(5, seed=1)
    found = ll.synthesize_all(points, timing=angles - angles[0], n_starts=24)
    assert len(found) >= 2 and all(r.rms_error_relative <= TOL for r in found)
    worst = [solution.worst_transmission_angle for solution in
             solve_precision_points(points, timing=angles - angles[0], n_starts=24) if solution.exact]
    assert len(worst) == len(found) and worst == sorted(worst, reverse=True)
    for r in found:
        assert synthesised_error_at_angles(r) <= r.rms_error * (1 + 1e-9) + 1e-15


@pytest.mark.parametrize(("timing", "words"), [
    ([0.0, 0.1, 0.2], "one crank angle per point, 5"),
    ([0.0, 0.3, 0.2, 0.5, 0.6], "strictly monotone"),
    ([0.0, 2.0, 4.0, 6.0, 7.0], "under one turn"),
    ([0.0, np.nan, 0.2, 0.3, 0.4], "finite"),
])
def test_synthesize_refuses_bad_timing_naming_the_problem(timing, words):
    points, _, _ = coupler_targets(5, seed=1)
    with pytest.raises(LinkageLabError, match=words):
        ll.synthesize(points, timing=timing)


def test_synthesize_refuses_exact_with_too_many_points():
    points, angles, _ = coupler_targets(6, seed=1)
    with pytest.raises(LinkageLabError, match="at most 5"):
        ll.synthesize(points, timing=angles - angles[0], exact=True)


def test_synthesize_with_an_impossible_crank_pivot_returns_the_best_with_a_warning():
    points, angles, _ = coupler_targets(4, seed=3)
    with pytest.warns(UserWarning, match="exactly with the crank pivot"):
        result = ll.synthesize(points, timing=angles - angles[0], crank_pivot=(1e3, 1e3))
    assert result.rms_error_relative > TOL


@pytest.mark.parametrize(("option", "words"), [
    ({"crank_pivot": (1.0, np.nan)}, "crank_pivot"),
    ({"ground_angle": "east"}, "ground_angle"),
    ({"max_size": -1.0}, "max_size"),
    ({"bounds": (2.0, 1.0)}, "bounds"),
])
def test_synthesize_refuses_bad_precision_options_before_any_work(option, words):
    points, _, _ = coupler_targets(5, seed=1)
    with pytest.raises(LinkageLabError, match=words):
        ll.synthesize(points, **option)


@pytest.mark.parametrize("mode", ["closed", "partial"])
def test_every_result_reports_the_crank_angle_at_each_point(mode):
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False) if mode == "closed" else np.linspace(0.3, 2.5, 40)
    fourbar = FourBar(3.0, 3.5, 2.5, 1.5, 0.6)
    points = fourbar.coupler_curve(angles=t)
    result = ll.synthesize(points, mode=mode)
    assert result.crank_angles.shape == (len(points),)
    assert np.all((result.crank_angles >= 0) & (result.crank_angles < 2 * np.pi))
    assert synthesised_error_at_angles(result) <= result.rms_error * (1 + 1e-3) + 1e-9


def test_synthesize_keeps_the_binding_constraint_warning_in_the_result():
    points, _, _ = coupler_targets(3, seed=2)
    with pytest.warns(UserWarning, match=r"satisfies max_size=0.01") as record:
        result = ll.synthesize(points, max_size=0.01)
    assert record[0].filename == __file__                     # warned at the caller's line
    assert any("satisfies max_size=0.01" in w for w in result.warnings)
    assert result.to_dict()["warnings"] == list(result.warnings)
