"""Compact linkages for open paths (issue 19 item 4): of the fits as good as the best the most
compact is the answer, and ``max_size`` and ``bounds`` hold for open paths too."""

import warnings

import numpy as np
import pytest

from linkage_lab.synthesis.pipeline import synthesize
from linkage_lab.synthesis.precision import constraint_violations, linkage_size
from linkage_lab.synthesis.search import _monotone, in_order
from linkage_lab.synthesis.sources import COMPACT_SLACK, PartialSource, roughness
from linkage_lab.synthesis.target import prepare_target
from linkage_lab.teaching.evaluation import hand_drawn_strokes


@pytest.fixture(scope="module")
def strokes():
    return hand_drawn_strokes(6)


def size_of(result, points):
    return linkage_size(result.placed, result.crank_angles + result.placed.ground_angle, points)


def test_hand_drawn_strokes_come_back_close_and_compact(strokes):
    for kind, points in strokes:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            result = synthesize(points, mode="partial")
        assert result.rms_error_relative <= 0.01, kind
        assert size_of(result, points) <= 5, kind


def test_choose_takes_the_most_compact_of_the_fits_as_good_as_the_best(strokes):
    points = strokes[2][1]
    target = prepare_target(points, mode="partial")
    source = PartialSource()
    laid = source.rank(target, source.rounds(target)[0].starts)
    sizes = [linkage_size(c.placed, c.angles, target.fit_points) for c in laid]
    big, small = int(np.argmax(sizes)), int(np.argmin(sizes))
    allowance = COMPACT_SLACK * min(roughness(target.fit_points), 0.003)
    fits = [laid[big]._replace(error=0.003), laid[small]._replace(error=0.003 + 0.99 * allowance)]
    assert source.choose(fits, target, 1e-3) is fits[1]
    fits[1] = fits[1]._replace(error=0.003 + 1.01 * allowance)
    assert source.choose(fits, target, 1e-3) is fits[0]
    within_tol = [laid[big]._replace(error=1e-4), laid[small]._replace(error=0.05)]
    assert source.choose(within_tol, target, 0.1) is within_tol[1]
    far = [laid[big]._replace(error=0.02), laid[small]._replace(error=0.0201)]   # the best is not close: no trade
    assert source.choose(far, target, 1e-3) is far[0]


def test_max_size_and_bounds_hold_for_open_paths_through_the_partial_atlas(strokes):
    points = strokes[1][1]
    result = synthesize(points, mode="partial", max_size=4)
    assert result.crank_interval is not None and size_of(result, points) <= 4
    lengths = result.placed.link_lengths
    low, high = 0.5 * min(lengths), 2 * max(lengths)
    assert not constraint_violations(0, synthesize(points, mode="partial", bounds=(low, high)).placed.link_lengths,
                                     None, (low, high))


@pytest.mark.parametrize("options, binds", [({"max_size": 1.01}, "max_size=1.01"), ({"bounds": (0, 1e-6)}, "bounds=")])
def test_constraints_no_fit_meets_warn_naming_the_one_that_binds(strokes, options, binds):
    points = strokes[1][1]
    with pytest.warns(UserWarning, match=f"no crank-rocker found satisfies {binds}") as record:
        result = synthesize(points, mode="partial", **options)
    assert result.rms_error_relative <= 0.01     # the best found
    assert record[0].filename == __file__
    # and the result says so too (Synthesis.warnings, to_dict): once, as warned
    assert [w for w in result.warnings if "satisfies" in w] == [str(record[0].message)]
    assert result.to_dict()["warnings"] == list(result.warnings)


def test_constraint_violations_names_each_broken_constraint():
    assert constraint_violations(3.0, [1, 2, 3, 4], 5, (0.5, 5)) == []
    broken = constraint_violations(6.0, [1, 2, 3, 4], 5, (1.5, 5))
    assert len(broken) == 2 and broken[0].startswith("max_size=5") and broken[1].startswith("bounds=(1.5, 5)")


def test_angles_that_step_back_by_round_off_are_made_monotone():
    angles = np.array([0.0, 0.5, 0.49999, 1.0, 2.0])
    assert not in_order(angles) and in_order(_monotone(angles))
    assert np.array_equal(_monotone(angles), [0.0, 0.5, 0.5, 1.0, 2.0])
    assert np.array_equal(_monotone(-angles), -_monotone(angles))
