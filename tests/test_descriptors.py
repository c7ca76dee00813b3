"""Tests of linkage_lab.descriptors: Zahn-Roskies descriptors (Eqs 9-19), turning number,
reconstruction.

The reference here is an independent numerical evaluation of Eq 1: the angular function
phi*(t) = phi(L t / 2 pi) + t of a polygon (oriented clockwise) is tabulated on a fine grid
straight from the polygon's sides, and its Fourier coefficients are integrated numerically.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from linkage_lab import (
    PAPER_EXAMPLES,
    CurveError,
    FourBar,
    coupler_curve,
    fourier_descriptors,
    fourier_series,
    reconstruct_curve,
    shape_distance,
    turning_number,
)
from linkage_lab.curves import PRESETS, resample_by_arc_length
from linkage_lab.descriptors import (
    angular_function,
    normalise_phases,
    reconstruct_angular_function,
    shape_embedding,
)

TAU = 2 * np.pi


# ---------------------------------------------------------------------------------------
# independent reference
# ---------------------------------------------------------------------------------------

def signed_area(z):
    return 0.5 * np.sum((np.conj(z) * np.roll(z, -1)).imag)


def clockwise_from_first(z):
    """The same polygon traversed clockwise, still starting at z[0]."""
    z = np.asarray(z, complex)
    return z if signed_area(z) < 0 else np.concatenate([z[:1], z[:0:-1]])


def phi_star_on_grid(z, n_grid):
    """phi*(t) of Eq 1 at the midpoints of n_grid cells of [0, 2 pi)."""
    z = clockwise_from_first(z)
    sides = np.roll(z, -1) - z
    sides = sides[np.abs(sides) > 0]
    length = np.abs(sides)
    L = length.sum()
    # the tangent angle on side j relative to side 0: sum of the turns before it,
    # each turn the angle of sides[j] / sides[j-1] in (-pi, pi]
    turns = np.angle(sides[1:] / sides[:-1])
    phi_on_side = np.concatenate([[0.0], np.cumsum(turns)])
    ends = np.cumsum(length)
    t = (np.arange(n_grid) + 0.5) * TAU / n_grid
    side = np.searchsorted(ends, t * L / TAU, side="right")
    return t, phi_on_side[side] + t


def integrated_series(z, m, n_grid=400_000):
    """mu_0, a_k, b_k of phi* = mu_0 + sum a_k cos kt + b_k sin kt, by the midpoint rule."""
    t, f = phi_star_on_grid(z, n_grid)
    k = np.arange(1, m + 1)[:, None]
    return f.mean(), 2 * np.mean(f * np.cos(k * t), axis=1), 2 * np.mean(f * np.sin(k * t), axis=1)


# ---------------------------------------------------------------------------------------
# strategies: random smooth simple curves
# ---------------------------------------------------------------------------------------

@st.composite
def star_shaped_curves(draw, n=200):
    """A smooth star-shaped (hence simple) closed curve without symmetry, counter-clockwise."""
    c = [draw(st.floats(0.02, 0.12)) for _ in range(4)]
    ph = [draw(st.floats(0, TAU)) for _ in range(4)]
    stretch = draw(st.floats(1.0, 2.0))
    t = TAU * np.arange(n) / n
    r = 1 + sum(ck * np.cos((k + 1) * t + pk) for k, (ck, pk) in enumerate(zip(c, ph)))
    z = r * np.exp(1j * t)
    return z.real * stretch + 1j * z.imag


similarities = st.tuples(
    st.complex_numbers(max_magnitude=100, allow_nan=False, allow_infinity=False),
    st.floats(-np.pi, np.pi), st.floats(1e-2, 1e2))


def regular_polygon(n_sides, radius=1.0, phase=0.0):
    return radius * np.exp(1j * (phase + TAU * np.arange(n_sides) / n_sides))


def subdivided(polygon, parts):
    """The same polygon with each side cut into ``parts`` equal pieces (the new vertices turn by 0)."""
    u = np.arange(parts) / parts
    return (polygon[:, None] + u[None, :] * (np.roll(polygon, -1) - polygon)[:, None]).ravel()


TABLE2_TOLERANCE_AMPLITUDE = 0.005   # "nearly equal descriptors" (the tolerance)


# ---------------------------------------------------------------------------------------
# exact cases worked by hand
# ---------------------------------------------------------------------------------------

def test_circle_has_no_harmonics():
    # a finely sampled circle bends uniformly: phi*(t) is (almost) constant
    s = fourier_series(np.exp(1j * TAU * np.arange(720) / 720), m=11)
    np.testing.assert_allclose(s.amplitudes, 0, atol=1e-9)
    d = fourier_descriptors(3 + 2j + 5 * np.exp(-1j * TAU * np.arange(720) / 720))
    np.testing.assert_allclose(d[:11], 0, atol=1e-9)


@pytest.mark.parametrize("n_sides", [4, 5, 6, 8])
def test_regular_polygon_worked_by_hand(n_sides):
    # clockwise, each vertex turns -2 pi / N at t_i = 2 pi i / N (i = 1..N), so
    #   a_k = -1/(k pi) sum dphi sin(k t_i) = 0,
    #   b_k = +1/(k pi) sum dphi cos(k t_i) = -2/k if N divides k, else 0 (Zahn-Roskies +),
    #   mu_0 = -pi - (1/L) sum l_i dphi_i = -pi + (2 pi / N) (N + 1) / 2 = pi / N.
    m = 3 * n_sides
    s = fourier_series(regular_polygon(n_sides, radius=2.5, phase=0.3), m=m)
    k = np.arange(1, m + 1)
    expected_b = np.where(k % n_sides == 0, -2.0 / k, 0.0)
    np.testing.assert_allclose(s.a, 0, atol=1e-12)
    np.testing.assert_allclose(s.b, expected_b, atol=1e-12)
    assert s.mu0 == pytest.approx(np.pi / n_sides)
    assert s.length == pytest.approx(n_sides * 2 * 2.5 * np.sin(np.pi / n_sides))
    # as descriptors, m = 3N harmonics need more than 6N points: the same polygon, sides cut in 7
    d = fourier_descriptors(subdivided(regular_polygon(n_sides), 7), m=m)
    np.testing.assert_allclose(d[:m], np.abs(expected_b), atol=1e-12)
    # the non-zero harmonics' phases normalise to 0
    np.testing.assert_allclose(d[m:][k % n_sides == 0], 0, atol=1e-9)


def test_square_amplitudes_by_hand(unit_square):
    # only multiples of 4: A_4 = 1/2, A_8 = 1/4, A_12 = 1/6
    d = fourier_descriptors(subdivided(unit_square, 7), m=12)   # 12 harmonics need more than 24 points
    expected = np.zeros(12)
    expected[[3, 7, 11]] = [1 / 2, 1 / 4, 1 / 6]
    np.testing.assert_allclose(d[:12], expected, atol=1e-12)


def test_zahn_roskies_plus_sign_for_b():
    # the square has b_4 = +1/(4 pi) sum(-pi/2 * cos(4 t_i)) = -1/2 with the Zahn-Roskies
    # sign; the paper's printed minus would give +1/2.
    s = fourier_series(np.array([0, 1j, 1 + 1j, 1]), m=4)
    assert s.b[3] == pytest.approx(-0.5)
    # and the direct integral (1/pi) int phi*(t) sin 4t dt agrees
    _, _, b = integrated_series(np.array([0, 1j, 1 + 1j, 1]), 4)
    assert b[3] == pytest.approx(-0.5, abs=1e-4)


def test_rectangle_worked_by_hand():
    # 2 x 1 rectangle, clockwise from 0: 0 -> 1j -> 2 + 1j -> 2. Sides 1, 2, 1, 2 (L = 6),
    # turns of -pi/2 at arc lengths 1, 3, 4, 6, so t_i = pi/3, pi, 4 pi/3, 2 pi.
    z = np.array([0, 1j, 2 + 1j, 2])
    t = np.array([np.pi / 3, np.pi, 4 * np.pi / 3, TAU])
    s = fourier_series(z, m=6)
    k = np.arange(1, 7)[:, None]
    a = -1 / (k[:, 0] * np.pi) * np.sum(-np.pi / 2 * np.sin(k * t), axis=1)
    b = +1 / (k[:, 0] * np.pi) * np.sum(-np.pi / 2 * np.cos(k * t), axis=1)
    mu0 = -np.pi - np.sum(np.array([1, 3, 4, 6]) * -np.pi / 2) / 6
    np.testing.assert_allclose(s.a, a, atol=1e-12)
    np.testing.assert_allclose(s.b, b, atol=1e-12)
    assert s.mu0 == pytest.approx(mu0)
    assert s.length == pytest.approx(6)


@pytest.mark.parametrize("z", [
    np.array([0, 2, 2 + 1j, 1 + 0.4j, 0.3 + 1.5j]),                     # concave pentagon
    np.array([0, 3, 3 + 2j, 2 + 2j, 2 + 0.7j, 1 + 0.7j, 1 + 2j, 2j]),    # a U shape, ccw
    np.array([0, 1j, 1 + 1.2j, 1.4 + 0.2j]),                            # clockwise quadrilateral
], ids=["pentagon", "u-shape", "cw-quad"])
def test_series_equals_numerical_integration_of_eq1(z):
    m = 8
    s = fourier_series(z, m=m)
    mu0, a, b = integrated_series(z, m)
    # the midpoint rule on a staircase with few jumps is accurate to about 1e-5 here
    assert s.mu0 == pytest.approx(mu0, abs=1e-4)
    np.testing.assert_allclose(s.a, a, atol=1e-4)
    np.testing.assert_allclose(s.b, b, atol=1e-4)
    # Eqs 15-16: A_k sin(k t + alpha_k) = a_k cos kt + b_k sin kt
    np.testing.assert_allclose(s.amplitudes, np.hypot(a, b), atol=1e-4)
    tt = np.linspace(0, TAU, 7)[:, None]
    kk = np.arange(1, m + 1)
    np.testing.assert_allclose(s.amplitudes * np.sin(kk * tt + s.phases),
                               s.a * np.cos(kk * tt) + s.b * np.sin(kk * tt), atol=1e-12)


@settings(max_examples=15)   # each example integrates on a 200 000-point grid
@given(star_shaped_curves(n=60))
def test_series_equals_numerical_integration_property(z):
    s = fourier_series(z, m=5)
    mu0, a, b = integrated_series(z, 5, n_grid=200_000)
    assert s.mu0 == pytest.approx(mu0, abs=2e-4)
    np.testing.assert_allclose(s.a, a, atol=2e-4)
    np.testing.assert_allclose(s.b, b, atol=2e-4)


def test_descriptor_vector_layout():
    z = PRESETS["bean"](TAU * np.arange(300) / 300)
    d = fourier_descriptors(z, m=7)
    s = fourier_series(z, m=7)
    assert d.shape == (14,)
    np.testing.assert_allclose(d[:7], s.amplitudes)
    np.testing.assert_allclose(d[7:], normalise_phases(s.amplitudes, s.phases))
    assert fourier_descriptors(z).shape == (22,)
    assert np.all((d[7:] >= 0) & (d[7:] <= np.pi / 2))
    assert d[7] == 0.0   # alpha_1 (the first non-zero harmonic) is the reference


@given(star_shaped_curves())
def test_papers_minus_sign_gives_the_same_normalised_phases(z):
    # the paper prints b_k with a minus; that maps alpha_k to pi - alpha_k, and Eqs 17-19
    # fold both to the same value (the module docstring's claim)
    s = fourier_series(z)
    ours = normalise_phases(s.amplitudes, np.arctan2(s.a, s.b))
    papers = normalise_phases(s.amplitudes, np.arctan2(s.a, -s.b))
    np.testing.assert_allclose(papers, ours, atol=1e-9)


def test_normalise_phases_eqs_17_to_19_by_hand():
    # j = 1 (first non-zero), dalpha = alpha_1 = 0.5:
    #   alpha_2: (2.0 - 1.0) mod 2pi = 1.0 -> not > pi -> not > pi/2 -> 1.0
    #   alpha_3: (-3.0 - 1.5) mod 2pi = 1.783 -> > pi/2 -> pi - 1.783 = 1.358
    #   alpha_4: (6.0 - 2.0) mod 2pi = 4.0 > pi -> 4.0 - pi = 0.858 -> not > pi/2 -> 0.858
    amp = np.array([1.0, 0.5, 0.3, 0.2])
    ph = np.array([0.5, 2.0, -3.0, 6.0])
    expected = [0.0, 1.0, np.pi - np.mod(-4.5, TAU), 4.0 - np.pi]
    np.testing.assert_allclose(normalise_phases(amp, ph), expected, atol=1e-12)
    # when harmonic 1 is zero, j = 2 and dalpha = alpha_2 / 2
    amp0 = np.array([0.0, 0.5, 0.3])
    ph0 = np.array([1.0, 1.0, 2.0])
    np.testing.assert_allclose(normalise_phases(amp0, ph0)[1:], [0.0, 0.5], atol=1e-12)


# ---------------------------------------------------------------------------------------
# the shape embedding
# ---------------------------------------------------------------------------------------

amplitude = st.floats(0.0, 5.0, allow_nan=False)
phase = st.floats(-20.0, 20.0, allow_nan=False)


def fold(alpha):
    """Eqs 18-19 on a phase taken mod 2 pi: the distance to the nearest multiple of pi."""
    a = np.mod(alpha, 2 * np.pi)
    a = np.where(a > np.pi, a - np.pi, a)
    return np.where(a > np.pi / 2, np.pi - a, a)


def test_shape_embedding_by_hand():
    d = [2.0, 1.0, 0.0, np.pi / 4]          # m = 2: A = (2, 1), alpha = (0, pi/4)
    np.testing.assert_allclose(shape_embedding(d), [2.0, 0.0, 0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(shape_embedding([3.0, np.pi / 2]), [-3.0, 0.0], atol=1e-15)


def test_shape_embedding_shapes():
    d = np.zeros((4, 3, 22))
    assert shape_embedding(d).shape == (4, 3, 22)
    assert shape_embedding(np.zeros(6)).shape == (6,)


@given(st.lists(st.tuples(amplitude, phase), min_size=1, max_size=11))
@settings(max_examples=30)
def test_shape_embedding_is_invariant_to_a_half_turn_of_any_phase(pairs):
    A, alpha = (np.array(x) for x in zip(*pairs))
    base = shape_embedding(np.concatenate([A, alpha]))
    shifted = shape_embedding(np.concatenate([A, alpha + np.pi]))
    np.testing.assert_allclose(shifted, base, atol=1e-9)


@given(st.lists(st.tuples(amplitude, phase), min_size=1, max_size=11))
@settings(max_examples=30)
def test_embedding_of_folded_phases_depends_only_on_the_fold_class(pairs):
    """alpha, -alpha, alpha + pi, pi - alpha fold (Eqs 17-19) to the same phase, so the
    embedding of the folded descriptor is [A cos 2 alpha, A |sin 2 alpha|] for each of them."""
    A, alpha = (np.array(x) for x in zip(*pairs))
    expected = np.concatenate([A * np.cos(2 * alpha), A * np.abs(np.sin(2 * alpha))])
    for variant in (alpha, -alpha, alpha + np.pi, np.pi - alpha):
        folded = fold(variant)
        assert np.all((folded >= 0) & (folded <= np.pi / 2))
        np.testing.assert_allclose(shape_embedding(np.concatenate([A, folded])), expected, atol=1e-9)


@given(st.floats(0.01, 5.0), st.floats(1e-9, 1e-3))
@settings(max_examples=30)
def test_phases_near_the_pi_over_2_fold_map_close(A, eps):
    """A phase just below pi/2 and one just above (which Eq 19 folds back) embed close together,
    closer than the phases' own distance times the amplitude (the embedding is Lipschitz)."""
    below = shape_embedding([A, np.pi / 2 - eps])
    above_raw = shape_embedding([A, np.pi / 2 + eps])
    above_folded = shape_embedding([A, float(fold(np.pi / 2 + eps))])
    assert np.linalg.norm(below - above_raw) <= 2 * A * (2 * eps) + 1e-12
    assert np.linalg.norm(below - above_folded) <= 1e-12 + 1e-9 * A


def test_embedding_is_continuous_through_the_folds_of_normalise_phases():
    """Sweep a raw phase through several fold points; after normalisation the embedding moves
    in small steps (the folded phase has corners but no jumps)."""
    raw = np.linspace(-2 * np.pi, 2 * np.pi, 4001)
    A = np.array([1.0, 0.5, 0.8])
    phases = np.column_stack([np.zeros_like(raw), raw, 0.3 * np.ones_like(raw)])
    alpha = normalise_phases(np.tile(A, (len(raw), 1)), phases)
    e = shape_embedding(np.concatenate([np.tile(A, (len(raw), 1)), alpha], axis=1))
    steps = np.linalg.norm(np.diff(e, axis=0), axis=1)
    assert steps.max() < 4 * A.max() * (raw[1] - raw[0])


# ---------------------------------------------------------------------------------------
# invariances
# ---------------------------------------------------------------------------------------

@given(star_shaped_curves(), similarities)
def test_invariant_to_translation_rotation_scale(z, sim):
    offset, angle, scale = sim
    d = fourier_descriptors(z)
    moved = offset + scale * np.exp(1j * angle) * z
    np.testing.assert_allclose(fourier_descriptors(moved), d, atol=1e-8)


@given(star_shaped_curves(), st.integers(1, 199))
def test_invariant_to_start_point_cyclic_shift(z, shift):
    np.testing.assert_allclose(fourier_descriptors(np.roll(z, shift)), fourier_descriptors(z), atol=1e-9)


@given(star_shaped_curves(), st.integers(0, 199))
def test_invariant_to_direction_and_mirror(z, shift):
    d = fourier_descriptors(z)
    np.testing.assert_allclose(fourier_descriptors(z[::-1]), d, atol=1e-9)
    np.testing.assert_allclose(fourier_descriptors(np.conj(z)), d, atol=1e-9)
    # mirror about another line, reversed and shifted too
    other = np.roll(-np.conj(z)[::-1] * np.exp(0.7j), shift)
    np.testing.assert_allclose(fourier_descriptors(other), d, atol=1e-9)


@given(star_shaped_curves(n=4000), st.floats(0.0, 1.0))
def test_start_point_between_vertices(dense, start):
    # resample the same smooth curve by arc length from a different start fraction: the
    # polygons differ by O(h^2) (h = 2 pi / 360). Tolerances: amplitudes within 1e-5 (seen:
    # below 1e-6); a phase is only as well determined as its harmonic is strong, so the
    # phase error times the amplitude, A_k |d alpha_k|, within 1e-4 (seen: below 2e-5).
    n = 360
    d0 = fourier_descriptors(resample_by_arc_length(dense, n))
    d1 = fourier_descriptors(resample_by_arc_length(dense, n, start=start))
    np.testing.assert_allclose(d1[:11], d0[:11], atol=1e-5)
    assert np.max(d0[:11] * np.abs(d1[11:] - d0[11:])) < 1e-4


def test_convergence_with_more_points():
    # the same smooth curve sampled more finely: the polygon's descriptors converge, with
    # the error falling roughly four-fold per doubling (second order)
    shape = PRESETS["bean"]
    ref = fourier_descriptors(shape(TAU * np.arange(25_600) / 25_600))
    errors = [np.abs(fourier_descriptors(shape(TAU * np.arange(n) / n)) - ref).max()
              for n in (50, 100, 200, 400, 800)]
    assert all(later < earlier for earlier, later in zip(errors, errors[1:]))
    assert all(earlier / later > 3 for earlier, later in zip(errors, errors[1:]))
    assert errors[-1] < 1e-4


def test_repeated_points_do_not_change_descriptors():
    z = PRESETS["kidney"](TAU * np.arange(200) / 200)
    d = fourier_descriptors(z)
    repeated = np.insert(z, [0, 5, 5, 17, 100, 199], z[[0, 5, 5, 17, 100, 199]])
    np.testing.assert_allclose(fourier_descriptors(repeated), d, atol=1e-12)
    # a repeated closing point is dropped as well
    np.testing.assert_allclose(fourier_descriptors(np.append(z, z[0])), d, atol=1e-12)
    s, s_rep = fourier_series(z), fourier_series(repeated)
    np.testing.assert_allclose([s_rep.mu0, s_rep.length], [s.mu0, s.length], atol=1e-12)


@given(star_shaped_curves(n=80), st.lists(st.integers(0, 79), min_size=1, max_size=10))
def test_repeated_points_property(z, where):
    np.testing.assert_allclose(fourier_descriptors(np.insert(z, where, z[where])),
                               fourier_descriptors(z), atol=1e-10)


def test_real_n_by_2_input_is_the_same_curve():
    z = PRESETS["teardrop"](TAU * np.arange(150) / 150)
    xy = np.column_stack([z.real, z.imag])
    np.testing.assert_array_equal(fourier_descriptors(xy), fourier_descriptors(z))
    assert turning_number(xy) == turning_number(z)


# ---------------------------------------------------------------------------------------
# Table 2 of the paper
# ---------------------------------------------------------------------------------------

def test_table2_example1_input_and_optimised_have_nearly_equal_descriptors(table2_example1):
    given_p, optimised_p = table2_example1
    a = fourier_descriptors(coupler_curve(FourBar(*given_p, branch=-1)))
    b = fourier_descriptors(coupler_curve(FourBar(*optimised_p, branch=-1)))
    # the paper reports these two four-bars as the same curve shape: amplitudes within
    # 0.005, and the normalised phases (which live in [0, pi/2]) within 0.01 rad
    np.testing.assert_allclose(a[:11], b[:11], atol=TABLE2_TOLERANCE_AMPLITUDE)
    np.testing.assert_allclose(a[11:], b[11:], atol=0.01)
    # and they are not trivially equal to an unrelated crank-rocker's descriptors
    c = fourier_descriptors(coupler_curve(FourBar(3, 3, 2.5, 1, 5)))
    assert np.abs(a[:11] - c[:11]).max() > 10 * TABLE2_TOLERANCE_AMPLITUDE


# ---------------------------------------------------------------------------------------
# turning number
# ---------------------------------------------------------------------------------------

T400 = TAU * np.arange(400) / 400


@pytest.mark.parametrize("curve, expected", [
    (np.exp(1j * T400), 1),
    (np.exp(-1j * T400), -1),
    (PRESETS["bean"](T400), 1),
    (PRESETS["bean"](T400)[::-1], -1),
    (np.sin(T400) + 1j * np.sin(2 * T400), 0),             # figure-eight
    ((0.5 + 2 * np.cos(T400)) * np.exp(1j * T400), 2),     # limacon with an inner loop
    ((0.5 + 2 * np.cos(T400)) * np.exp(-1j * T400), -2),
    (np.exp(2j * T400), 2),                                 # a circle traversed twice
    (np.array([0, 1, 1 + 1j, 1j]), 1),
], ids=["ccw", "cw", "bean", "bean-reversed", "figure-eight", "limacon", "limacon-cw",
        "double-circle", "square"])
def test_turning_number(curve, expected):
    assert turning_number(curve) == expected
    assert isinstance(turning_number(curve), int)


def test_turning_number_batch_and_bad_curves():
    batch = np.stack([np.exp(1j * T400), np.sin(T400) + 1j * np.sin(2 * T400),
                      np.full(400, np.nan), np.exp(-1j * T400)])
    got = turning_number(batch)
    np.testing.assert_array_equal(got, [1, 0, np.nan, -1])
    with pytest.raises(CurveError, match="NaN"):
        turning_number(np.array([0, 1, np.nan, 1j]))
    with pytest.raises(CurveError, match="fewer than 4 distinct points"):
        turning_number(np.array([0, 1, 1j]))


def test_turning_number_of_a_batch_is_nan_only_without_enough_finite_points():
    """A curve on a line, or one that is not simple, has a turning number, though no descriptors."""
    back_and_forth = np.concatenate([np.linspace(0, 1, 200), np.linspace(1, 0, 200)]) * (1 + 1j)
    three_points = np.repeat([0, 1, 1j, 0], 100)                 # each point repeated
    batch = np.stack([back_and_forth, FIGURE_EIGHT, three_points, np.exp(1j * T400)])
    got = turning_number(batch)
    assert np.isfinite(got[0]) and got[0] == turning_number(back_and_forth)   # (+-pi turns at the ends)
    np.testing.assert_array_equal(got[1:], [0, np.nan, 1])
    np.testing.assert_array_equal(fourier_descriptors(batch, return_mask=True)[1], [False, False, False, True])


def test_why_a_curve_is_unusable_is_coded_with_the_first_reason_that_applies():
    """NaN before too few points, before a line, before not simple; one message per code."""
    from linkage_lab.descriptors.zahn_roskies import (
        _WHY_UNUSABLE,
        NOT_FINITE,
        NOT_SIMPLE,
        ON_A_LINE,
        TOO_FEW_POINTS,
        USABLE,
        _bend,
    )

    line = np.concatenate([np.linspace(0, 1, 200), np.linspace(1, 0, 200)])
    two_points = np.repeat([0, 1], 200).astype(complex)           # few points, and on a line
    nan_and_few = np.repeat([0, 1, np.nan, 0], 100).astype(complex)
    batch = np.stack([np.exp(1j * T400), nan_and_few, two_points, line + 0j, LIMACON])
    bend = _bend(batch)
    np.testing.assert_array_equal(bend.code, [USABLE, NOT_FINITE, TOO_FEW_POINTS, ON_A_LINE, NOT_SIMPLE])
    np.testing.assert_array_equal(bend.usable, [True, False, False, False, False])
    assert bend.why_unusable(4).startswith("it is not a simple closed curve: its turning number is +2,")
    assert len(set(_WHY_UNUSABLE.values())) == len(_WHY_UNUSABLE) == 4


# ---------------------------------------------------------------------------------------
# unusable curves: single raises, batch gives NaN rows and a mask
# ---------------------------------------------------------------------------------------

FIGURE_EIGHT = np.sin(T400) + 1j * np.sin(2 * T400)
LIMACON = (0.5 + 2 * np.cos(T400)) * np.exp(1j * T400)


@pytest.mark.parametrize("curve, words", [
    (FIGURE_EIGHT, ["not a simple closed curve", "turning number is +0"]),
    (LIMACON, ["not a simple closed curve", "turning number is +2"]),
    (np.array([0, 1, 1j]), ["fewer than 4 distinct points"]),
    (np.array([0, 1, 1, 1j, 0]), ["fewer than 4 distinct points"]),
    (np.array([0, 1, np.nan, 1 + 1j, 1j]), ["NaN or infinite"]),
    (np.array([0, 1, complex(np.inf, 0), 1 + 1j, 1j]), ["NaN or infinite"]),
], ids=["figure-eight", "limacon", "triangle", "three-distinct", "nan", "inf"])
@pytest.mark.parametrize("function", [fourier_descriptors, fourier_series, angular_function])
def test_single_unusable_curve_raises_curve_error_saying_why(curve, words, function):
    with pytest.raises(CurveError) as info:
        function(curve)
    for word in words:
        assert word in str(info.value)


def test_bad_m():
    with pytest.raises(CurveError, match="m .* at least 1"):
        fourier_descriptors(np.exp(1j * T400), m=0)
    with pytest.raises(CurveError, match="m .* at least 1"):
        fourier_series(np.exp(1j * T400), m=-2)


@pytest.mark.parametrize("empty", [np.empty((0, 2)), np.array([], dtype=complex)])
@pytest.mark.parametrize("function", [fourier_descriptors, fourier_series, angular_function, turning_number])
def test_a_curve_without_points_is_a_curve_error(empty, function):
    # fourier_descriptors(np.empty((0, 2))) used to raise numpy's IndexError
    with pytest.raises(CurveError, match="fewer than 4 distinct points"):
        function(empty)


def test_a_batch_of_curves_without_points_cannot_carry_any_harmonic():
    with pytest.raises(CurveError, match="the curve has 0"):
        fourier_descriptors(np.empty((3, 0), dtype=complex), return_mask=True)
    assert np.isnan(turning_number(np.empty((3, 0), dtype=complex))).all()


@given(st.integers(4, 60), st.complex_numbers(min_magnitude=0.1, max_magnitude=10, allow_nan=False,
                                              allow_infinity=False), st.floats(-100, 100), st.booleans())
def test_points_on_a_line_are_refused(n, direction, offset, back_and_forth):
    # a closed polygon along a line used to get descriptors (its two end turns are +-pi)
    t = np.linspace(0, 1, n)
    t = np.concatenate([t, t[-2:0:-1]]) if back_and_forth else t
    line = offset * (1 + 1j) + direction * t
    with pytest.raises(CurveError, match="its points lie on a line: a closed curve needs some width"):
        fourier_descriptors(line, m=3)
    with pytest.raises(CurveError, match="lie on a line"):
        fourier_series(line, m=3)


def test_a_line_in_a_batch_is_a_nan_row_and_masked():
    line = np.linspace(0, 3, 400) * (2 - 1j)
    thin = 2 * np.cos(T400) + 1e-4j * np.sin(T400)      # 2e4 times longer than wide: still a curve
    d, mask = fourier_descriptors(np.stack([PRESETS["bean"](T400), line, thin]), return_mask=True)
    np.testing.assert_array_equal(mask, [True, False, True])
    assert np.isnan(d[1]).all() and np.isfinite(d[[0, 2]]).all()


@pytest.mark.parametrize("n_points, m", [(40, 20), (40, 1000), (22, 11), (5, 3)])
def test_more_harmonics_than_the_points_carry_are_refused(n_points, m):
    # fourier_descriptors(curve, m=1000) on 40 points used to return 2,000 numbers
    curve = PRESETS["bean"](TAU * np.arange(n_points) / n_points)
    with pytest.raises(CurveError, match=rf"m = {m} harmonics need more than {2 * m} points, and the curve "
                                         rf"has {n_points}.* at most \(n - 1\) // 2 = {(n_points - 1) // 2}"):
        fourier_descriptors(curve, m=m)
    with pytest.raises(CurveError, match=f"has {n_points}"):
        fourier_descriptors(np.stack([curve, curve]), m=m, return_mask=True)
    assert fourier_descriptors(curve, m=(n_points - 1) // 2).shape == (2 * ((n_points - 1) // 2),)


@pytest.mark.parametrize("bad", [2.5, "11", True, None])
def test_m_must_be_a_whole_number(bad):
    with pytest.raises(CurveError, match="m \\(the number of harmonics\\) must be a whole number"):
        fourier_descriptors(PRESETS["bean"](T400), m=bad)


@given(star_shaped_curves(n=60), st.integers(-300, 300))
def test_descriptors_are_free_of_scale_from_1e_minus_300_to_1e300(z, power):
    # 1e300 overflowed (turning number nan), 1e-300 underflowed (turning number 0)
    scale = 10.0 ** power
    np.testing.assert_allclose(fourier_descriptors(z * scale + scale), fourier_descriptors(z), atol=1e-9)
    assert turning_number(z * scale) == turning_number(z)
    series, unit = fourier_series(z * scale, m=5), fourier_series(z, m=5)
    assert series.length == pytest.approx(scale * unit.length, rel=1e-12)
    np.testing.assert_allclose(series.b, unit.b, atol=1e-9)


def test_batch_returns_nan_rows_and_mask_and_valid_rows_equal_single_results():
    good1 = PRESETS["bean"](T400)
    good2 = coupler_curve(FourBar(3, 3, 2.5, 1, 5), n_points=400)
    degenerate = np.array([0, 1, 1j] * 133 + [0])
    batch = np.stack([good1, FIGURE_EIGHT, good2, np.where(T400 > 3, np.nan, good1), LIMACON,
                      degenerate])
    d, mask = fourier_descriptors(batch, return_mask=True)
    assert d.shape == (6, 22)
    np.testing.assert_array_equal(mask, [True, False, True, False, False, False])
    assert np.isnan(d[~mask]).all()
    np.testing.assert_allclose(d[0], fourier_descriptors(good1), atol=1e-12)
    np.testing.assert_allclose(d[2], fourier_descriptors(good2), atol=1e-12)
    np.testing.assert_array_equal(fourier_descriptors(batch), d)   # no mask by default
    s = fourier_series(batch, m=5)
    assert s.a.shape == (6, 5) and np.isnan(s.a[~mask]).all() and np.isnan(s.length[~mask]).all()
    np.testing.assert_allclose(s.b[2], fourier_series(good2, m=5).b, atol=1e-12)
    # and as a real (N, n, 2) batch
    xy = np.stack([batch.real, batch.imag], axis=-1)
    d_xy, mask_xy = fourier_descriptors(xy, return_mask=True)
    np.testing.assert_array_equal(mask_xy, mask)
    np.testing.assert_allclose(d_xy[mask], d[mask])


# ---------------------------------------------------------------------------------------
# angular function and reconstruction
# ---------------------------------------------------------------------------------------

def staircase_on_grid(curve, n_grid):
    """phi*(t) on a grid, built from angular_function's corner values (t_i, phi*(t_i+))."""
    t_corner, phi_corner = angular_function(curve)
    t = (np.arange(n_grid) + 0.5) * TAU / n_grid
    i = np.searchsorted(t_corner, t, side="right") - 1     # the last corner at or before t
    before_first = i < 0
    value = np.where(before_first, t, phi_corner[np.maximum(i, 0)] + (t - t_corner[np.maximum(i, 0)]))
    return t, value


def test_angular_function_ends_and_agrees_with_the_independent_phi_star():
    z = coupler_curve(PAPER_EXAMPLES["example 1"], n_points=90)
    t_corner, phi_corner = angular_function(z)
    assert t_corner[-1] == pytest.approx(TAU)
    assert phi_corner[-1] == pytest.approx(0, abs=1e-12)   # total bend -2 pi cancels + t
    assert np.all(np.diff(t_corner) > 0)
    t, f = staircase_on_grid(z, 50_000)
    _, g = phi_star_on_grid(z, 50_000)
    np.testing.assert_allclose(f, g, atol=1e-9)


def test_angular_function_takes_one_curve():
    with pytest.raises(CurveError, match="one curve"):
        angular_function(np.stack([np.exp(1j * T400)] * 2))


def test_reconstructed_angular_function_converges_in_l2_with_parseval():
    z = coupler_curve(FourBar(3, 3, 2.5, 1, 5), n_points=120)
    m = 64
    s = fourier_series(z, m=m)
    t, f = staircase_on_grid(z, 100_000)
    errors = []
    for K in (1, 2, 4, 8, 16, 32, 64):
        g = reconstruct_angular_function(s, t, m=K)
        err2 = np.mean((f - g) ** 2) * TAU            # integral of the squared error
        # Parseval: ||f - S_K||^2 = ||f||^2 - 2 pi mu0^2 - pi sum_{k<=K} (a_k^2 + b_k^2);
        # the midpoint rule over the staircase's 120 jumps on this grid is good to ~1e-5
        parseval = np.mean(f ** 2) * TAU - TAU * s.mu0 ** 2 - np.pi * np.sum(s.a[:K] ** 2 + s.b[:K] ** 2)
        assert err2 == pytest.approx(parseval, abs=2e-5)
        errors.append(err2)
    assert all(later < earlier for earlier, later in zip(errors, errors[1:]))
    assert errors[-1] < 0.05 * errors[0]
    # all harmonics kept by default
    np.testing.assert_allclose(reconstruct_angular_function(s, t[:100]),
                               reconstruct_angular_function(s, t[:100], m=m))


def test_reconstruct_curve_from_enough_harmonics_has_the_original_shape(table2_example1):
    z = coupler_curve(FourBar(*table2_example1[0]))
    s = fourier_series(z, m=60)
    distances = [shape_distance(reconstruct_curve(s, 720, m=K), z) for K in (5, 20, 60)]
    assert distances[-1] < 1e-3
    assert distances[0] > distances[1] > distances[2]
    rebuilt = reconstruct_curve(s, 720)
    assert rebuilt.shape == (720,)
    # the perimeter is the original's and the start is at the origin, traversed clockwise
    assert np.sum(np.abs(np.diff(np.append(rebuilt, rebuilt[0])))) == pytest.approx(s.length, rel=1e-3)
    assert rebuilt[0] == 0
    assert signed_area(rebuilt) < 0


def test_reconstruct_curve_of_a_circle_is_a_circle():
    s = fourier_series(3 * np.exp(1j * TAU * np.arange(1000) / 1000), m=5)
    c = reconstruct_curve(s, 500)
    radius = np.abs(c - c.mean())
    np.testing.assert_allclose(radius, 3, rtol=1e-3)


@given(star_shaped_curves(n=300))
def test_reconstruction_property(z):
    s = fourier_series(z, m=40)
    assume(np.all(np.isfinite(s.a)))
    assert shape_distance(reconstruct_curve(s, 600), z) < 0.02


def test_a_batch_larger_than_a_chunk_matches_curve_by_curve():
    """fourier_descriptors works through large batches in chunks of DESCRIPTOR_CHUNK rows; the
    rows, the NaN rows and the mask must not depend on where the chunks fall."""
    from linkage_lab import coupler_curves, sample_crank_rockers
    from linkage_lab.descriptors import DESCRIPTOR_CHUNK

    n = 2 * DESCRIPTOR_CHUNK + 7
    curves = coupler_curves(sample_crank_rockers(n, seed=5), n_points=120)
    curves[DESCRIPTOR_CHUNK - 1] = np.nan                       # unusable rows on both sides of a seam
    curves[DESCRIPTOR_CHUNK] = curves[DESCRIPTOR_CHUNK, 0]
    batch, mask = fourier_descriptors(curves, return_mask=True)
    assert batch.shape == (n, 22) and mask.sum() <= n - 2
    assert not mask[DESCRIPTOR_CHUNK - 1] and not mask[DESCRIPTOR_CHUNK]
    for i in range(n):
        if mask[i]:
            np.testing.assert_allclose(batch[i], fourier_descriptors(curves[i]), rtol=0, atol=1e-12)
        else:
            assert np.all(np.isnan(batch[i]))


def test_an_empty_batch_gives_no_rows():
    out, mask = fourier_descriptors(np.empty((0, 50), dtype=complex), return_mask=True)
    assert out.shape == (0, 22) and mask.shape == (0,)


@pytest.mark.parametrize("amplitudes, phases, message", [
    ([1.0, 2.0], [1.0], "one shape"),
    ([], [], "m >= 1"),
    (["a"], [1.0], "real numbers"),
])
def test_normalise_phases_refuses_mismatched_or_non_numeric_input(amplitudes, phases, message):
    from linkage_lab.descriptors.zahn_roskies import normalise_phases
    with pytest.raises(CurveError, match=message):
        normalise_phases(amplitudes, phases)


def test_normalise_phases_keeps_a_nan_row_as_nan_and_the_others_exact():
    from linkage_lab.descriptors.zahn_roskies import normalise_phases
    folded = normalise_phases([[1.0, 0.5], [np.nan, 1.0]], [[0.3, 0.6], [0.1, 0.2]])
    assert folded[0] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert np.isnan(folded[1]).all()


@pytest.mark.parametrize("descriptors", [[1.0, 2.0, 3.0], [], "ab"])
def test_shape_embedding_refuses_what_is_not_amplitudes_then_phases(descriptors):
    from linkage_lab.descriptors.zahn_roskies import shape_embedding
    with pytest.raises(CurveError, match="descriptors must"):
        shape_embedding(descriptors)
