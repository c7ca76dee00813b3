"""Roberts-Chebyshev cognates: three linkages, one coupler curve.

Every check is against the original linkage's own kinematics (``joint_positions``), never
against the formulas of ``linkage_lab.core.cognates``: cognate 3 at crank angle ``t + offset``
and cognate 2 at the input angle its link has when the original is at ``t`` must put the
tracer point where the original puts it.
"""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from linkage_lab import PAPER_EXAMPLES, FourBar, PlacedFourBar, Similarity, grashof_type, sample_crank_rockers
from linkage_lab.core import coupler_points, joint_positions
from linkage_lab.core.cognates import cognate_crank_offsets, cognates, third_cognate

ANGLES = 2 * np.pi * np.arange(360) / 360


@st.composite
def placed_crank_rockers(draw):
    """A random crank-rocker of section 2.1, either branch, moved, scaled and maybe mirrored."""
    params = sample_crank_rockers(1, seed=draw(st.integers(0, 2**32 - 1)))[0]
    fourbar = FourBar.from_params(params, branch=draw(st.sampled_from([-1, 1])))
    return fourbar.moved(Similarity(
        offset=complex(draw(st.floats(-50, 50)), draw(st.floats(-50, 50))),
        rotation=draw(st.floats(0, 2 * np.pi)),
        scale=draw(st.floats(0.1, 100)),
        mirror=draw(st.booleans()),
    ))


def _points(placed, angles):
    """Tracer points of a placed four-bar at the given crank angles (NaN where unassembled)."""
    return coupler_points(placed.O2, placed.O4, placed.r2, placed.r3, placed.r4, placed.r5,
                          placed.theta_c, placed.branch, angles)


def _size(placed):
    return max(placed.ground_length, placed.r2, placed.r3, placed.r4, placed.r5)


@given(placed_crank_rockers())
def test_cognate_3_traces_the_original_curve_at_the_offset_crank_angle(original):
    third = cognates(original)[2]
    offset = cognate_crank_offsets(original)
    P = joint_positions(original, angles=ANGLES).P
    P3 = _points(third, ANGLES + offset)
    assert np.isfinite(P).all() and np.isfinite(P3).all(), "both crank-rockers assemble everywhere"
    assert np.abs(P3 - P).max() <= 1e-9 * _size(original)


@given(placed_crank_rockers())
def test_cognate_2_traces_the_original_curve_with_its_branch_chosen_per_angle(original):
    second = cognates(original)[1]
    pos = joint_positions(original, angles=ANGLES)
    P = pos.P
    # cognate 2's input link O2 A2 = w (B - A) = P - A: parallel to the original's A -> P
    input_angle = np.angle(pos.P - pos.A)
    on_branch = np.array([_points(dataclasses.replace(second, branch=b), input_angle)
                          for b in (-1, 1)])
    gaps = np.abs(on_branch - P)                          # (2, n); NaN where a branch fails
    best = np.nanmin(gaps, axis=0)
    assert np.isfinite(best).all(), "one branch assembles at every position of the original"
    assert best.max() <= 1e-9 * _size(original)
    matching = np.nanargmin(gaps, axis=0)
    assert matching[0] == (0 if second.branch == -1 else 1), "its branch is the one at t = 0"
    assert set(matching) == {0, 1}, "a double-rocker passes toggle positions: it needs both branches"


@given(placed_crank_rockers())
@settings(max_examples=30)
def test_cognate_2_points_where_assembled_lie_on_the_original_curve(original):
    """The same without following the original step by step: drive cognate 2's input link
    over the arc of angles that the original's motion sweeps, on both branches. Every point
    that assembles lies on the original's (dense) curve, and both branches assemble."""
    second = cognates(original)[1]
    dense = original.coupler_curve(n_points=7200)
    pos = joint_positions(original, n_points=3600)
    swept = np.unwrap(np.angle(pos.P - pos.A))        # the input link's angle, continuous
    assert np.ptp(swept) < 2 * np.pi, "cognate 2's input link rocks: it never turns fully"
    arc = np.linspace(swept.min(), swept.max(), 401)
    spacing = np.abs(np.diff(dense)).max()
    for branch in (-1, 1):
        P2 = _points(dataclasses.replace(second, branch=branch), arc)
        assert np.isfinite(P2).mean() > 0.95, "it assembles all along the arc (up to the toggles)"
        P2 = P2[np.isfinite(P2)]
        gaps = np.abs(P2[:, None] - dense[None, :]).min(axis=1)
        assert gaps.max() <= spacing, "each point is within one polygon side of the curve"


@given(placed_crank_rockers())
def test_grashof_types_of_a_crank_rockers_cognates(original):
    names = [grashof_type(c).name for c in cognates(original)]
    assert names == ["crank-rocker", "double-rocker", "crank-rocker"]


@given(placed_crank_rockers())
def test_third_ground_pivot_makes_a_triangle_similar_to_the_coupler_triangle(original):
    _, second, third = cognates(original)
    O2, O4 = original.O2, original.O4
    assert second.O2 == O2 and third.O4 == O4, "each cognate keeps one original ground pivot"
    O7 = second.O4
    assert abs(third.O2 - O7) <= 1e-12 * _size(original), "cognates 2 and 3 share O7"
    pos = joint_positions(original, angles=[0.3])
    A, B, P = pos.A[0], pos.B[0], pos.P[0]
    # same shape and orientation: (O7 - O2) / (O4 - O2) == (P - A) / (B - A)
    assert abs((O7 - O2) / (O4 - O2) - (P - A) / (B - A)) <= 1e-12 * (1 + abs((P - A) / (B - A)))
    sides = sorted([abs(O4 - O2), abs(O7 - O4), abs(O7 - O2)])
    coupler = sorted([abs(B - A), abs(P - B), abs(P - A)])
    assert np.allclose(np.array(sides) / np.array(coupler), sides[0] / coupler[0], rtol=1e-9)


@given(st.integers(0, 2**32 - 1))
@settings(max_examples=10)
def test_third_cognate_of_many_linkages_at_once_is_cognates_third(seed):
    params = sample_crank_rockers(20, seed=seed)
    originals = [FourBar.from_params(p) for p in params]
    A, B = (np.array([getattr(joint_positions(f, angles=[0.0]), joint)[0] for f in originals]) for joint in "AB")
    r1, r3, r4, r5, theta_c = params.T
    numbers = third_cognate(0.0, r1, 1.0, r3, r4, r5, theta_c, A, B)
    for k, original in enumerate(originals):
        one = cognates(original)[2]
        assert np.allclose([x[k] for x in numbers[:7]], one.placed_numbers[:7], rtol=1e-14, atol=0)
        assert numbers[7][k] == one.branch


def test_a_worked_case_by_hand():
    """FourBar(3, 3, 2.5, 1, 5): w = (1/3) e^{5i}, so O7 = w * 3 = e^{5i}, and the lengths
    scale by |w| = 1/3 (cognate 2: ground 1, links 3/3, 1/3, 2.5/3) and |1 - w| (cognate 3)."""
    original, second, third = cognates(FourBar(3, 3, 2.5, 1, 5))
    w = np.exp(5j) / 3
    assert abs(second.O4 - np.exp(5j)) < 1e-15 and abs(third.O2 - np.exp(5j)) < 1e-15
    assert np.allclose([second.r2, second.r3, second.r4, second.r5], [1, 1 / 3, 2.5 / 3, 1])
    k = abs(1 - w)
    assert np.allclose([third.r2, third.r3, third.r4, third.r5], [k, 2.5 * k, 3 * k, 2.5 / 3])
    assert np.isclose(cognate_crank_offsets(FourBar(3, 3, 2.5, 1, 5)), np.angle(1 - w))


@given(placed_crank_rockers())
def test_the_original_comes_first_and_equals_the_input(original):
    assert cognates(original)[0] == original
    fourbar = original.to_fourbar()
    from_fourbar = cognates(fourbar)
    assert from_fourbar[0] == fourbar.moved()
    assert all(isinstance(c, PlacedFourBar) for c in from_fourbar)


def test_fourbar_and_its_placed_form_give_the_same_cognates():
    fourbar = PAPER_EXAMPLES["example 1"]
    assert cognates(fourbar) == cognates(fourbar.moved())
    assert cognate_crank_offsets(fourbar) == cognate_crank_offsets(fourbar.moved())


def test_cognates_move_with_the_linkage():
    """Cognates of a placed linkage are the placed cognates: cognates commute with similarities."""
    fourbar = FourBar(3, 3, 2.5, 1, 5)
    turn, shift = 2.5 * np.exp(0.7j), 4 - 3j
    moved = cognates(fourbar.moved(Similarity(offset=shift, rotation=0.7, scale=2.5)))
    for here, there in zip(cognates(fourbar), moved):
        assert abs(shift + turn * here.O2 - there.O2) < 1e-12
        assert abs(shift + turn * here.O4 - there.O4) < 1e-12
        assert np.allclose([2.5 * here.r2, 2.5 * here.r3, 2.5 * here.r4, 2.5 * here.r5],
                           [there.r2, there.r3, there.r4, there.r5])
        assert np.isclose(here.theta_c, there.theta_c) and here.branch == there.branch


@pytest.mark.parametrize("bad", [None, 3.0, "FourBar(3, 3, 2.5, 1, 5)", [3, 3, 2.5, 1, 5],
                                 np.array([3, 3, 2.5, 1, 5])])
def test_a_non_linkage_raises_type_error(bad):
    with pytest.raises(TypeError, match="FourBar or PlacedFourBar"):
        cognates(bad)
    with pytest.raises(TypeError, match="FourBar or PlacedFourBar"):
        cognate_crank_offsets(bad)


def test_a_linkage_that_does_not_assemble_at_crank_angle_0_is_refused():
    """The joints at t = 0 define the cognates; a linkage that is not there cannot have them."""
    triple_rocker = FourBar(1.2, 5.0, 1.1, 1.0, 0.5)   # |A - O4| = 0.2 < r3 - r4 at t = 0
    assert np.isnan(joint_positions(triple_rocker, angles=[0.0]).P[0])
    with pytest.raises(ValueError, match="assemble at crank angle 0"):
        cognates(triple_rocker)


@given(st.floats(min_value=0, max_value=2 * np.pi))
def test_cognates_at_put_all_three_tracer_points_on_the_original(t):
    from linkage_lab.core import joint_positions
    from linkage_lab.core.cognates import cognates_at
    from linkage_lab.synthesis.paper import PAPER_EXAMPLES

    posed = cognates_at(PAPER_EXAMPLES["example 2"], t)
    P = [joint_positions(linkage, angles=[angle]).P[0] for linkage, angle in posed]
    assert posed[0][1] == t
    assert abs(P[1] - P[0]) < 1e-8 and abs(P[2] - P[0]) < 1e-8


@pytest.mark.parametrize("angle", [float("nan"), float("inf"), "1.0", None, True])
def test_cognates_at_refuses_a_crank_angle_that_is_not_a_finite_number(angle):
    from linkage_lab.core.cognates import cognates_at
    from linkage_lab.errors import LinkageLabError
    with pytest.raises(LinkageLabError, match="crank_angle"):
        cognates_at(PAPER_EXAMPLES["example 2"], angle)
