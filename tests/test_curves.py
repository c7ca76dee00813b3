"""Tests of linkage_lab.curves: input forms, CSV, resampling, smoothing, simplicity,
similarity and superposition, shape distance, point errors, presets."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from linkage_lab import (
    PAPER_EXAMPLES,
    CurveError,
    FourBar,
    as_curve,
    best_similarity,
    coupler_curve,
    load_curve_csv,
    preset_curve,
    resample_by_arc_length,
    rms_point_error,
    shape_distance,
    smooth_closed_curve,
    superpose,
    turning_number,
)
from linkage_lab.curves import (
    PRESETS,
    SEPARATORS,
    Similarity,
    as_curve_batch,
    count_distinct_points,
    distances_to_curve,
    doubling_back,
    evenly_spaced_subset,
    is_simple_curve,
    parse_curve_csv,
    rms_radius,
)
from linkage_lab.curves.topology import _overlapping_interval_pairs

TAU = 2 * np.pi
T = TAU * np.arange(400) / 400
ELLIPSE = 2 * np.cos(T) + 1j * np.sin(T)
CIRCLE = np.exp(1j * T)
BEAN = PRESETS["bean"](T)
FIGURE_EIGHT = np.sin(T) + 1j * np.sin(2 * T)
# no mirror symmetry: harmonics 1, 2 and -3 with unrelated phases (its mirror image is
# 0.07 away in shape_distance without mirroring; the bean, by contrast, is symmetric)
def chiral(t):
    return np.exp(1j * t) + 0.25 * np.exp(2j * t + 0.4j) + 0.12 * np.exp(-3j * t)


CHIRAL = chiral(T)


def perimeter(z):
    return float(np.sum(np.abs(np.roll(z, -1) - z)))


def wire_centroid(z):
    mid = (z + np.roll(z, -1)) / 2
    w = np.abs(np.roll(z, -1) - z)
    return np.sum(w * mid) / w.sum()


def wire_axis_angle(z):
    """Angle (mod pi) of the principal axis of the polygon as a uniform wire, via its
    inertia tensor and numpy's symmetric eigen-solver."""
    mid = (z + np.roll(z, -1)) / 2
    w = np.abs(np.roll(z, -1) - z)
    d = mid - np.sum(w * mid) / w.sum()
    x, y = d.real, d.imag
    cov = np.array([[np.sum(w * x * x), np.sum(w * x * y)], [np.sum(w * x * y), np.sum(w * y * y)]])
    vals, vecs = np.linalg.eigh(cov)
    major = vecs[:, np.argmax(vals)]
    return np.arctan2(major[1], major[0]) % np.pi


def brute_force_distances(points, curve, per_side=4000):
    """Distance from each point to the closed polygon, by densely sampling every side."""
    a, b = curve, np.roll(curve, -1)
    u = np.linspace(0, 1, per_side)
    dense = (a[:, None] + u[None, :] * (b - a)[:, None]).ravel()
    return np.array([np.min(np.abs(dense - p)) for p in points]), np.max(np.abs(b - a)) / per_side


def angle_diff_mod_pi(a, b):
    d = (a - b) % np.pi
    return min(d, np.pi - d)


@st.composite
def smooth_simple_curves(draw, n=300):
    """Random smooth star-shaped curves (simple), without symmetry."""
    c = [draw(st.floats(0.03, 0.15)) for _ in range(3)]
    ph = [draw(st.floats(0, TAU)) for _ in range(3)]
    t = TAU * np.arange(n) / n
    r = 1 + sum(ck * np.cos((k + 1) * t + pk) for k, (ck, pk) in enumerate(zip(c, ph)))
    return r * np.exp(1j * t) * (1 + draw(st.floats(0, 0.8)) * np.cos(t) ** 2)


similarity_params = st.tuples(
    st.complex_numbers(max_magnitude=100, allow_nan=False, allow_infinity=False),
    st.floats(-np.pi, np.pi), st.floats(0.05, 20.0), st.booleans())


# ---------------------------------------------------------------------------------------
# as_curve, as_curve_batch
# ---------------------------------------------------------------------------------------

def test_as_curve_input_forms(unit_square):
    expected = unit_square
    np.testing.assert_array_equal(as_curve(unit_square), expected)
    np.testing.assert_array_equal(as_curve(list(unit_square)), expected)
    np.testing.assert_array_equal(as_curve([[0, 0], [1, 0], [1, 1], [0, 1]]), expected)
    np.testing.assert_array_equal(as_curve(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=int)), expected)
    # the closing point (equal to the first) is dropped, in both forms
    np.testing.assert_array_equal(as_curve(np.append(unit_square, 0)), expected)
    np.testing.assert_array_equal(as_curve([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]), expected)
    assert as_curve(unit_square).dtype == complex


def test_as_curve_batch_forms():
    z, single = as_curve_batch(ELLIPSE)
    assert single and z.shape == (1, 400)
    z, single = as_curve_batch(np.stack([ELLIPSE, CIRCLE]))
    assert not single and z.shape == (2, 400)
    xy = np.stack([np.column_stack([c.real, c.imag]) for c in (ELLIPSE, CIRCLE, BEAN)])
    z, single = as_curve_batch(xy)
    assert not single and z.shape == (3, 400)
    np.testing.assert_array_equal(z[2], BEAN)
    closed = np.stack([np.append(ELLIPSE, ELLIPSE[0]), np.append(CIRCLE, CIRCLE[0])])
    assert as_curve_batch(closed)[0].shape == (2, 400)


@pytest.mark.parametrize("bad, words", [
    (np.stack([ELLIPSE, CIRCLE]), ["one curve", "batch of 2"]),
    (np.zeros((5, 3)), ["(n, 2)"]),
    (np.zeros(5), ["(n, 2)"]),
    (np.zeros((2, 3, 4, 2)), ["(n, 2)"]),
    (np.zeros((2, 2, 2), dtype=complex), ["(n,)"]),
    ([[0, 0], [1, 0], [1]], ["ragged"]),
    ([["a", "b"], ["c", "d"], ["e", "f"], ["g", "h"]], ["must hold numbers"]),
    (np.array([0, 1, np.nan, 1j]), ["NaN", "point 2"]),
    (np.array([0, 1, 1 + 1j, complex(np.inf, 0), 1j]), ["infinite", "point 3"]),
    (np.array([0, 1, 1j]), ["3 distinct points", "at least 4"]),
    (np.array([0, 1, 1, 1j, 1j, 0]), ["3 distinct points"]),
    (np.array([], dtype=complex), ["0 distinct points"]),
])
def test_as_curve_errors_say_what_is_wrong(bad, words):
    with pytest.raises(CurveError) as info:
        as_curve(bad)
    for word in words:
        assert word in str(info.value)


def test_too_few_points_message_names_the_number_needed():
    with pytest.raises(CurveError, match=r"needs at least 8 distinct points, got 1 distinct point "
                                         r"\(repeated points count once\)"):
        as_curve(np.full(8, 2 + 1j), min_points=8)
    with pytest.raises(CurveError, match="needs at least 8 distinct points, got 3 distinct points: give more"):
        as_curve(np.array([0, 1, 1j]), min_points=8)


@given(smooth_simple_curves(n=60), st.integers(-300, 300))
def test_distinct_points_are_counted_free_of_scale(z, power):
    # 1e-300 and 1e300 curves used to round to "1 distinct points" (rounding to 12 decimals)
    z = np.insert(z, [5, 9], z[[5, 9]])   # two repeated points, which count once
    scale = 10.0 ** power
    assert count_distinct_points(z * scale + 3 * scale) == 60
    assert as_curve(z * scale).shape == (62,)


def test_as_curve_min_points():
    assert as_curve([0, 1, 1j], min_points=3).shape == (3,)


# ---------------------------------------------------------------------------------------
# CSV
# ---------------------------------------------------------------------------------------

def test_parse_curve_csv_comments_header_blank_lines():
    text = "# digitised by hand\nx, y\n0,0\n\n1, 0\n  # a comment\n1,1\n0,1\n\n"
    np.testing.assert_array_equal(parse_curve_csv(text), [0, 1, 1 + 1j, 1j])
    # without a header, with a closing point and trailing comma cells
    np.testing.assert_array_equal(parse_curve_csv("0,0\n1,0,\n1,1\n0,1\n0,0\n"), [0, 1, 1 + 1j, 1j])
    np.testing.assert_array_equal(parse_curve_csv("1e0,-2.5\n3,4\n5,6\n7,9\n"),
                                  [1 - 2.5j, 3 + 4j, 5 + 6j, 7 + 9j])


@pytest.mark.parametrize("text, words", [
    ("x,y\n0,0\n1,0\n1,a\n0,1\n", ["line 4", "1,a"]),
    ("0,0\n1,0\n\n1\n0,1\n", ["line 4"]),
    ("0,0\n1,0\n1,1,5\n0,1\n", ["line 3"]),
    ("x,y\nx,y\n0,0\n1,0\n1,1\n0,1\n", ["line 2"]),
    ("0,0\nx,y\n1,0\n1,1\n0,1\n", ["line 2"]),
    ("0,0\n1,0\nnan,1\n0,1\n", ["line 3", "finite"]),
    ("0,0\n1,inf\n1,1\n0,1\n", ["line 2", "finite"]),
    ("# nothing\n\n", ["no x,y points"]),
    ("x,y\n", ["no x,y points"]),
    ("0,0\n1,0\n1,1\n", ["3 distinct points"]),
])
def test_parse_curve_csv_errors(text, words):
    with pytest.raises(CurveError) as info:
        parse_curve_csv(text, source="target.csv")
    for word in words:
        assert word in str(info.value)
    if "line" in words[0]:
        assert "target.csv" in str(info.value)


def test_a_first_line_with_a_number_is_not_taken_for_a_header():
    # '1.0x,2.0' used to be dropped silently as if it were a header: a header holds no number
    with pytest.raises(CurveError, match=r"target\.csv, line 2: .*'1\.0x,2\.0'.*header line must hold no number"):
        parse_curve_csv("# data\n1.0x,2.0\n0,0\n1,0\n1,1\n0,1\n", source="target.csv")
    with pytest.raises(CurveError, match="line 1"):
        parse_curve_csv("x1,y1\n0,0\n1,0\n1,1\n0,1\n")
    # headers in words only, in any of the separators, are fine
    for header in ("x,y", "X (mm); Y (mm)", "x\ty", "east north"):
        np.testing.assert_array_equal(parse_curve_csv(header + "\n0 0\n1 0\n1 1\n0 1\n"), [0, 1, 1 + 1j, 1j])


def test_nan_line_is_not_a_header():
    with pytest.raises(CurveError, match="line 1: coordinates must be finite"):
        parse_curve_csv("nan,nan\n0,0\n1,0\n1,1\n0,1\n")


def write_points(points, separator, decimal_comma=False, header=None, bom=False):
    def number(x):
        text = repr(float(x))
        return text.replace(".", ",") if decimal_comma else text
    lines = ([header] if header else []) + [f"{number(p.real)}{separator}{number(p.imag)}" for p in points]
    return ("\ufeff" if bom else "") + "\n".join(lines) + "\n"


@given(smooth_simple_curves(n=40), st.sampled_from(sorted(SEPARATORS)), st.booleans(),
       st.sampled_from([None, "x,y", "x;y"]), st.booleans())
def test_every_point_is_read_in_every_separator(z, separator, decimal_comma, header, bom):
    assume(not (decimal_comma and separator in ", "))   # "1,5,2,0" and "1,5 2,0" are refused; see below
    text = write_points(z, separator, decimal_comma, header, bom)
    np.testing.assert_array_equal(parse_curve_csv(text), z)


def test_decimal_commas_with_commas_between_are_refused_saying_how_to_fix_it():
    with pytest.raises(CurveError, match="line 1: expected two numbers separated by a comma.*semicolon or a tab"):
        parse_curve_csv("1,5 2,0\n3,5 4,0\n")


@pytest.mark.parametrize("text, words", [
    ("0,0\n1,0\n1;1\n0,1\n", ["line 3", "separated by a comma (as on line 1, the first point)", "'1;1'",
                              "which uses a semicolon"]),
    ("0;0\n1;0\n1\t1\n0;1\n", ["line 3", "separated by a semicolon", "which uses a tab"]),
    ("0\t0\n1\t0\n1;1\n0\t1\n", ["line 3", "separated by a tab", "which uses a semicolon"]),
    ("0 0\n1 0\n1 1 1\n0 1\n", ["line 3", "separated by spaces"]),
])
def test_a_line_in_another_separator_is_an_error_naming_the_separator(text, words):
    with pytest.raises(CurveError) as info:
        parse_curve_csv(text)
    for word in words:
        assert word in str(info.value)


def test_csv_with_a_byte_order_mark_keeps_its_first_point(tmp_path):
    # Excel's "CSV UTF-8" starts with a BOM: the first point used to be taken for a header
    z = ELLIPSE[::10]
    path = tmp_path / "excel.csv"
    path.write_text(write_points(z, ","), encoding="utf-8-sig")
    assert path.read_bytes()[:3] == b"\xef\xbb\xbf"
    np.testing.assert_array_equal(load_curve_csv(path), z)
    assert load_curve_csv(path).shape == (40,)


def test_csv_min_points(tmp_path):
    path = tmp_path / "seven.csv"
    path.write_text(write_points(CIRCLE[::58], ","), encoding="utf-8")
    assert load_curve_csv(path).shape == (7,)
    with pytest.raises(CurveError, match=r"seven\.csv: the curve needs at least 8 distinct points, got 7"):
        load_curve_csv(path, min_points=8)


def test_load_curve_csv(tmp_path):
    path = tmp_path / "curve.csv"
    path.write_text("x,y\n0,0\n2,0\n2,1\n0,1\n", encoding="utf-8")
    np.testing.assert_array_equal(load_curve_csv(path), [0, 2, 2 + 1j, 1j])
    np.testing.assert_array_equal(load_curve_csv(str(path)), [0, 2, 2 + 1j, 1j])
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n2,0\n2;1\n0,1\n", encoding="utf-8")
    with pytest.raises(CurveError, match=r"bad\.csv, line 3"):
        load_curve_csv(bad)


def test_load_curve_csv_missing_file_and_binary(tmp_path):
    with pytest.raises(CurveError, match=r"cannot read .*missing\.csv"):
        load_curve_csv(tmp_path / "missing.csv")
    binary = tmp_path / "image.csv"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00")
    with pytest.raises(CurveError, match="not a text file"):
        load_curve_csv(binary)


# ---------------------------------------------------------------------------------------
# resampling and smoothing
# ---------------------------------------------------------------------------------------

def test_resample_square_by_hand(unit_square):
    # perimeter 4, eight samples every 0.5 along the sides, from vertex 0
    np.testing.assert_allclose(resample_by_arc_length(unit_square, 8),
                               [0, 0.5, 1, 1 + 0.5j, 1 + 1j, 0.5 + 1j, 1j, 0.5j], atol=1e-15)
    # a quarter of the perimeter on: start at vertex 1
    np.testing.assert_allclose(resample_by_arc_length(unit_square, 4, start=0.25),
                               [1, 1 + 1j, 1j, 0], atol=1e-15)
    # negative start goes backwards along the last side
    assert resample_by_arc_length(unit_square, 4, start=-0.125)[0] == pytest.approx(0.5j)
    np.testing.assert_allclose(resample_by_arc_length(unit_square, 4, start=1.25),
                               resample_by_arc_length(unit_square, 4, start=0.25), atol=1e-15)


@given(smooth_simple_curves(), st.integers(20, 500), st.floats(-1, 1))
def test_resample_gives_equal_arc_spacing_on_the_polygon(z, n, start):
    r = resample_by_arc_length(z, n, start=start)
    assert r.shape == (n,)
    # every sample lies on the polygon
    assert distances_to_curve(r, z).max() < 1e-9
    # the arc length along the polygon between consecutive samples is L / n: check by
    # locating each sample's arc position on the original polygon
    sides = np.roll(z, -1) - z
    cum = np.concatenate([[0], np.cumsum(np.abs(sides))])
    L = cum[-1]
    pos = []
    for p in r:
        d = np.abs(p - (z + np.clip(((p - z) * np.conj(sides)).real / np.abs(sides) ** 2, 0, 1) * sides))
        j = int(np.argmin(d))
        pos.append(cum[j] + abs(p - z[j]))
    gaps = np.diff(np.unwrap(np.array(pos) * TAU / L)) * L / TAU
    np.testing.assert_allclose(gaps, L / n, rtol=1e-6, atol=1e-9)
    # and the first sample sits at the start fraction of the perimeter (compared cyclically)
    offset = (pos[0] - (start % 1.0) * L + L / 2) % L - L / 2
    assert abs(offset) < 1e-9


def test_evenly_spaced_subset_keeps_few_points_whole():
    points = ELLIPSE[::10]                                # 40 points
    for cap in (40, 41, 200):
        np.testing.assert_array_equal(evenly_spaced_subset(points, cap), np.arange(40))
    closed = np.append(points, points[0])                # a repeated closing point is never chosen
    np.testing.assert_array_equal(evenly_spaced_subset(closed, 200), np.arange(40))
    np.testing.assert_array_equal(evenly_spaced_subset(np.column_stack([points.real, points.imag]), 10),
                                  evenly_spaced_subset(points, 10))
    with pytest.raises(CurveError, match="max_points"):
        evenly_spaced_subset(points, 0)


@given(st.integers(1, 300), st.integers(4, 3000), st.integers(0, 2**32 - 1))
def test_evenly_spaced_subset_is_at_most_the_cap_in_order_and_spread(cap, n, seed):
    rng = np.random.default_rng(seed)
    points = PRESETS["bean"](np.sort(rng.uniform(0, TAU, n)))     # irregularly spaced
    chosen = evenly_spaced_subset(points, cap)
    assert 1 <= chosen.size <= min(cap, n) and chosen[0] == 0
    assert np.all(np.diff(chosen) > 0) and chosen[-1] < n           # in order, each point once
    if n <= cap:
        return
    # along the polygon through the points, each chosen point is within half an input gap of
    # its place at a multiple of L / cap: so no gap between chosen points exceeds L / cap plus
    # the largest input gap, and inputs denser than L / cap give exactly cap points
    steps = np.abs(np.diff(np.append(points, points[0])))
    arc = np.concatenate([[0], np.cumsum(steps)])
    total, widest = arc[-1], steps.max()
    gaps = np.diff(np.append(arc[chosen], total))
    assert gaps.max() <= total / cap + widest + 1e-9 * total
    if widest < total / cap:
        assert chosen.size == cap


@given(st.integers(1, 60), st.integers(4, 400), st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_evenly_spaced_subset_weights_count_the_points_nearest_each_along_the_curve(cap, n, repeat, seed):
    rng = np.random.default_rng(seed)
    points = np.repeat(PRESETS["kidney"](np.sort(rng.uniform(0, TAU, n))), repeat)   # repeats too
    chosen, weights = evenly_spaced_subset(points, cap, return_weights=True)
    np.testing.assert_array_equal(chosen, evenly_spaced_subset(points, cap))
    assert weights.shape == chosen.shape and weights.min() >= 1 and weights.sum() == points.size
    if points.size > cap:
        assert np.unique(points[chosen]).size == chosen.size            # no repeated point twice
    # by hand: each point belongs to the chosen point nearest along the closed polygon
    arc = np.concatenate([[0], np.cumsum(np.abs(np.diff(np.append(points, points[0]))))])
    total, at = arc[-1], arc[chosen]
    offset = np.abs(arc[:-1, None] - at[None, :])
    along = np.minimum(offset, total - offset)                      # cyclic distance along the curve
    counts = np.bincount(along.argmin(axis=1), minlength=chosen.size)
    ordered = np.sort(along, axis=1)
    ties = (ordered[:, 1] - ordered[:, 0] < 1e-9 * total) if chosen.size > 1 else np.zeros(points.size, bool)
    assert np.abs(weights - counts).sum() <= 2 * ties.sum()              # equal, up to exact ties


def test_smooth_closed_curve_passes_through_the_points():
    # twelve sparse, unevenly spaced points of a convex shape (an ellipse)
    a = TAU * np.arange(12) / 12 + 0.2 * np.sin(np.arange(12))
    pts = 2 * np.cos(a) + 1j * np.sin(a)
    s = smooth_closed_curve(pts, n_points=4000)
    assert s.shape == (4000,)
    # through every point, up to the chord error of the resampled polyline
    # (spacing^2 * curvature / 8, about 2e-6 here), and starting at the first
    spacing = perimeter(s) / 4000
    assert distances_to_curve(pts, s).max() < 1e-4
    assert s[0] == pytest.approx(pts[0], abs=1e-9)
    # closed: the gap from the last sample to the first is one spacing, like every other
    steps = np.abs(np.diff(np.append(s, s[0])))
    np.testing.assert_allclose(steps, spacing, rtol=1e-2)
    # smooth: the tangent turns by small amounts everywhere (no corners at the points)
    turns = np.angle(np.roll(np.diff(np.append(s, s[0])), -1) / np.diff(np.append(s, s[0])))
    assert np.abs(turns).max() < 0.01
    # a convex input gives a simple curve of turning number +-1
    assert is_simple_curve(smooth_closed_curve(pts))
    assert abs(turning_number(smooth_closed_curve(pts))) == 1


def test_smooth_closed_curve_recovers_a_sampled_smooth_shape():
    pts = PRESETS["ellipse"](TAU * np.arange(30) / 30)
    s = smooth_closed_curve(pts, n_points=720)
    # a cubic spline through 30 points of an ellipse lies within ~1e-4 of it
    assert distances_to_curve(s, ELLIPSE).max() < 2e-3
    assert shape_distance(s, ELLIPSE) < 1e-3


def test_smooth_closed_curve_with_smoothing_passes_near_noisy_points():
    rng = np.random.default_rng(3)
    a = TAU * np.arange(40) / 40
    clean = 2 * np.cos(a) + 1j * np.sin(a)
    noisy = clean + 0.02 * (rng.standard_normal(40) + 1j * rng.standard_normal(40))
    exact = smooth_closed_curve(noisy, n_points=720)
    assert rms_point_error(noisy, exact) < 1e-3
    errors = []
    for smoothing in (1e-5, 1e-4, 1e-3):
        smoothed = smooth_closed_curve(noisy, n_points=720, smoothing=smoothing)
        error = rms_point_error(noisy, smoothed)
        # scipy's s bounds the sum of squared residuals; s = smoothing * n * R^2, so the RMS
        # distance from the points is at most sqrt(smoothing) * R (R the RMS radius)
        assert error <= np.sqrt(smoothing) * rms_radius(noisy) * 1.01 + 1e-4
        errors.append(error)
    assert 1e-3 < errors[0] < errors[1] < errors[2]
    # smoothing at about the noise level brings the curve closer to the noise-free points
    smoothed = smooth_closed_curve(noisy, n_points=720, smoothing=1e-4)
    assert rms_point_error(clean, smoothed) < 0.8 * rms_point_error(clean, exact)


def test_smooth_closed_curve_ignores_repeated_points_and_closing_point():
    pts = PRESETS["bean"](TAU * np.arange(20) / 20)
    with_repeats = np.insert(np.append(pts, pts[0]), [3, 3, 10], pts[[3, 3, 10]])
    np.testing.assert_allclose(smooth_closed_curve(with_repeats, 200), smooth_closed_curve(pts, 200), atol=1e-9)


@pytest.mark.parametrize("bad, words", [
    (np.array([0, 1, 1j]), ["3 distinct points"]),
    (np.array([0, 1, np.nan, 1 + 1j, 1j]), ["NaN"]),
])
def test_smooth_closed_curve_bad_points(bad, words):
    with pytest.raises(CurveError) as info:
        smooth_closed_curve(bad)
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize("smoothing", [-1.0, np.nan, np.inf])
def test_smooth_closed_curve_bad_smoothing(smoothing):
    with pytest.raises(CurveError, match="smoothing"):
        smooth_closed_curve(PRESETS["bean"](TAU * np.arange(20) / 20), smoothing=smoothing)


# ---------------------------------------------------------------------------------------
# simplicity
# ---------------------------------------------------------------------------------------

def test_is_simple_curve_basic_cases(unit_square):
    assert is_simple_curve(ELLIPSE)
    assert is_simple_curve(BEAN)
    assert is_simple_curve(unit_square)
    assert not is_simple_curve(FIGURE_EIGHT)
    assert not is_simple_curve(np.sin(TAU * np.arange(101) / 101) + 1j * np.sin(2 * TAU * np.arange(101) / 101))
    assert not is_simple_curve((0.5 + 2 * np.cos(T)) * np.exp(1j * T))   # limacon with a loop


def test_figure_eight_with_a_vertex_exactly_at_the_crossing_is_not_simple():
    bowtie = np.array([0, 1 + 1j, 1 - 1j, 0, -1 + 1j, -1 - 1j])
    assert not is_simple_curve(bowtie)
    # a curve that touches itself at one point, without crossing: vertex 3 lies on side 0
    assert not is_simple_curve(np.array([0, 2, 2 + 2j, 1 + 0j, 0 + 2j]))
    assert is_simple_curve(np.array([0, 2, 2 + 2j, 1 + 0.5j, 0 + 2j]))
    # two sides overlapping along a stretch of the same line
    assert not is_simple_curve(np.array([0, 3, 3 + 1j, 2 + 1j, 2, 1, 1 + 1j, 1j]))


def exact_is_simple(points):
    """Whether a closed polygon with integer vertices is simple, in exact integer arithmetic.

    The textbook test: no two non-adjacent sides intersect (crossing or touching, by
    orientation signs and on-segment checks), and no side doubles back along the next.
    """
    pts = [tuple(p) for p in points]
    pts = [p for k, p in enumerate(pts) if p != pts[(k + 1) % len(pts)]]  # drop repeats
    n = len(pts)

    def orient(p, q, r):
        v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
        return (v > 0) - (v < 0)

    def within(p, q, r):     # r, collinear with p-q, lies on the segment p-q
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])

    def meet(p1, p2, p3, p4):
        d1, d2 = orient(p3, p4, p1), orient(p3, p4, p2)
        d3, d4 = orient(p1, p2, p3), orient(p1, p2, p4)
        if d1 * d2 < 0 and d3 * d4 < 0:
            return True
        return ((d1 == 0 and within(p3, p4, p1)) or (d2 == 0 and within(p3, p4, p2))
                or (d3 == 0 and within(p1, p2, p3)) or (d4 == 0 and within(p1, p2, p4)))

    sides = [(pts[k], pts[(k + 1) % n]) for k in range(n)]
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if meet(*sides[i], *sides[j]):
                return False
    for k in range(n):
        (p, q), (_, r) = sides[k], sides[(k + 1) % n]
        u, v = (q[0] - p[0], q[1] - p[1]), (r[0] - q[0], r[1] - q[1])
        if u[0] * v[1] - u[1] * v[0] == 0 and u[0] * v[0] + u[1] * v[1] < 0:
            return False
    return True


@settings(max_examples=300)   # cheap, and the degenerate cases are many
@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=4, max_size=9))
def test_is_simple_curve_against_exact_integer_geometry(points):
    # small integer grids are full of the hard cases: collinear sides, vertices on sides,
    # points visited twice, sides that double back
    assume(len(set(points)) >= 4)
    assert is_simple_curve(np.array(points, dtype=float)) == exact_is_simple(points)


def test_a_side_that_doubles_back_is_not_simple():
    assert not is_simple_curve(np.array([0, 2, 2 + 2j, 2 + 1j, 2 + 3j, 2j]))   # a spike
    assert not is_simple_curve(np.array([0, 2, 2 + 2j, 2 + 3j, 2 + 2.5j, 2j]))  # a short one
    assert not is_simple_curve(np.array([0, 2, 2 + 2j, 2 - 1j, 3j]))           # overshooting
    assert is_simple_curve(np.array([0, 2, 2 + 1j, 2 + 2j, 2j]))               # straight on


@given(st.lists(st.tuples(st.integers(0, 20), st.integers(0, 6)), min_size=1, max_size=40),
       st.integers(1, 30))
def test_overlapping_interval_pairs_are_all_the_overlapping_pairs_once(intervals, block):
    lo = np.array([a for a, _ in intervals], dtype=float)
    hi = lo + np.array([w for _, w in intervals])
    found = [tuple(sorted(pair)) for i, j in _overlapping_interval_pairs(lo, hi, block) for pair in zip(i, j)]
    expected = [(i, j) for i in range(lo.size) for j in range(i + 1, lo.size) if lo[i] <= hi[j] and lo[j] <= hi[i]]
    assert sorted(found) == expected


@pytest.mark.parametrize("n", [20_000, 200_000])
def test_is_simple_curve_on_a_dense_curve_needs_no_n_by_n_matrix(n):
    import tracemalloc

    t = TAU * np.arange(n) / n
    tracemalloc.start()
    assert is_simple_curve(3 * np.cos(t) + 1.2j * np.sin(t))
    assert is_simple_curve(0.01 * np.cos(t) + 5j * np.sin(t))          # tall and thin
    assert not is_simple_curve(np.sin(t) + 1j * np.sin(2 * t))         # a dense figure-eight
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 300e6, peak                                          # n x n booleans: 40 GB


def test_is_simple_curve_collinear_sides_and_repeated_points_are_fine():
    # a square with many points along each side: non-adjacent sides are collinear
    side = np.linspace(0, 1, 5, endpoint=False)
    square = np.concatenate([side, 1 + 1j * side, 1 + 1j - side, 1j - 1j * side])
    assert is_simple_curve(square)
    assert is_simple_curve(0.1 * square + 0.3j)
    assert is_simple_curve(np.repeat(ELLIPSE[::10], 2))   # each point twice


# ---------------------------------------------------------------------------------------
# similarity, superposition, shape distance
# ---------------------------------------------------------------------------------------

def test_similarity_object():
    s = Similarity.from_factor(2j, 1 + 1j, mirror=True)
    assert s(1 + 1j) == pytest.approx(1 + 1j + 2j * (1 - 1j))
    assert s.scale == pytest.approx(2) and s.rotation == pytest.approx(np.pi / 2)
    np.testing.assert_allclose(Similarity.from_factor(1, 0, mirror=False)(ELLIPSE), ELLIPSE)


@given(similarity_params, st.integers(0, 399), st.booleans())
def test_best_similarity_recovers_a_known_similarity(params, shift, reverse):
    offset, angle, scale, mirror = params
    f = scale * np.exp(1j * angle)
    ref = CHIRAL      # no symmetry, so the similarity is unique
    curve = offset + f * (np.conj(ref) if mirror else ref)
    curve = np.roll(curve[::-1] if reverse else curve, shift)
    sim, residual = best_similarity(curve, ref)
    # the inverse of z -> offset + f * (conj z if mirror): conj or not, then this factor
    if mirror:
        expected_factor, expected_offset = 1 / np.conj(f), -np.conj(offset / f)
    else:
        expected_factor, expected_offset = 1 / f, -offset / f
    assert sim.mirror == mirror
    assert sim.factor == pytest.approx(expected_factor, rel=1e-6)
    assert sim.offset == pytest.approx(expected_offset, abs=1e-6 * (1 + abs(expected_offset)))
    assert residual < 1e-6
    np.testing.assert_allclose(sim(curve), np.roll(ref[::-1] if reverse else ref, shift), atol=1e-6)


def nearly_symmetric_curve(n=300):
    # a smooth star-shaped curve that is almost, but not quite, mirror-symmetric (found by
    # hypothesis): its mirror image fits a whole-sample shift better than the curve itself
    # fits a shift that falls between samples
    t = TAU * np.arange(n) / n
    c, ph = (0.12660658, 0.1456405, 0.04806298), (3.02982979, 5.62166556, 2.65600866)
    r = 1 + sum(ck * np.cos((k + 1) * t + pk) for k, (ck, pk) in enumerate(zip(c, ph)))
    return r * np.exp(1j * t) * (1 + 0.4716016496672385 * np.cos(t) ** 2)


@pytest.mark.parametrize("shift", [0, 1, 4, 41, 192])
def test_best_similarity_of_a_nearly_symmetric_shape_is_not_fooled_by_its_mirror(shift):
    z = nearly_symmetric_curve()
    sim, residual = best_similarity(np.roll(z, shift), z)
    assert residual < 1e-6
    assert not sim.mirror and sim.factor == pytest.approx(1, abs=1e-6)
    assert shape_distance(np.roll(z, shift), z) < 1e-6
    assert shape_distance(z, np.roll(z, shift)) < 1e-6


def test_best_similarity_without_mirror_cannot_undo_a_mirror():
    sim, residual = best_similarity(np.conj(CHIRAL), CHIRAL, mirror=False)
    assert not sim.mirror
    assert residual > 0.03
    sim, residual = best_similarity(np.conj(CHIRAL), CHIRAL, mirror=True)
    assert sim.mirror and residual < 1e-6


def test_best_similarity_between_different_samplings_of_one_shape():
    # the curve sampled at other points than the reference: the fractional shift refinement
    # still finds the similarity
    fine = chiral(TAU * (np.arange(997) + 0.37) / 997)
    coarse = 3 - 2j + 0.5j * chiral(TAU * np.arange(150) / 150)
    sim, residual = best_similarity(coarse, fine)
    assert residual < 5e-3 and not sim.mirror
    assert sim.scale == pytest.approx(2.0, rel=1e-3)
    assert sim.rotation == pytest.approx(-np.pi / 2, abs=1e-3)


@given(similarity_params, st.integers(0, 399))
def test_superpose_centroid_perimeter_and_axes(params, shift):
    offset, angle, scale, mirror = params
    moved = np.roll(offset + scale * np.exp(1j * angle) * (np.conj(BEAN) if mirror else BEAN), shift)
    placed = superpose(moved, BEAN, mirror=mirror)
    assert wire_centroid(placed) == pytest.approx(wire_centroid(BEAN), abs=1e-9)
    assert perimeter(placed) == pytest.approx(perimeter(BEAN), rel=1e-9)
    assert angle_diff_mod_pi(wire_axis_angle(placed), wire_axis_angle(BEAN)) < 1e-6
    # and of the two 180-degree alternatives the one that fits is taken
    assert rms_point_error(placed, BEAN) < 1e-6


def test_superpose_picks_the_better_of_the_180_degree_alternatives():
    teardrop = PRESETS["teardrop"](T)        # not symmetric under a half turn
    for angle in (0.3, 0.3 + np.pi, -2.0):
        placed = superpose(2 + 1j + 0.5 * np.exp(1j * angle) * teardrop, teardrop)
        assert rms_point_error(placed, teardrop) < 1e-6
        flipped = 2 * wire_centroid(placed) - placed    # the other alternative
        assert rms_point_error(flipped, teardrop) > 0.1


@pytest.mark.parametrize("mirrored", [False, True])
def test_superpose_best_mirror_finds_the_mirror_image_only_when_needed(mirrored):
    chiral = coupler_curve(PAPER_EXAMPLES["example 1"])  # Table 2, example 1
    moved = 3 - 2j + 1.5 * np.exp(0.7j) * (np.conj(chiral) if mirrored else chiral)
    best = superpose(moved, chiral, mirror="best")
    assert rms_point_error(best, chiral) < 1e-6
    wrong = superpose(moved, chiral, mirror=not mirrored)
    assert rms_point_error(wrong, chiral) > 1e-2


def test_superpose_of_different_shapes_matches_centroid_and_length_only():
    placed = superpose(ELLIPSE * 3 + 5, BEAN)
    assert wire_centroid(placed) == pytest.approx(wire_centroid(BEAN), abs=1e-9)
    assert perimeter(placed) == pytest.approx(perimeter(BEAN), rel=1e-9)
    assert rms_point_error(placed, BEAN) > 0.01


@given(smooth_simple_curves(), similarity_params, st.integers(0, 299), st.booleans())
def test_shape_distance_is_zero_for_the_same_shape(z, params, shift, reverse):
    offset, angle, scale, mirror = params
    moved = offset + scale * np.exp(1j * angle) * (np.conj(z) if mirror else z)
    moved = np.roll(moved[::-1] if reverse else moved, shift)
    assert shape_distance(moved, z) < 1e-6
    assert shape_distance(z, moved) < 1e-6


def test_shape_distance_is_clearly_positive_for_different_shapes():
    assert shape_distance(ELLIPSE, CIRCLE) > 0.1
    assert shape_distance(CIRCLE, ELLIPSE) > 0.1
    assert shape_distance(ELLIPSE, BEAN) > 0.05
    assert shape_distance(BEAN, ELLIPSE) > 0.05
    # an ellipse of aspect 2 is closer to one of aspect 1.8 than to a circle
    assert shape_distance(1.8 * np.cos(T) + 1j * np.sin(T), ELLIPSE) < shape_distance(CIRCLE, ELLIPSE)


def test_shape_distance_mirror_option_distinguishes_a_chiral_shape():
    mirrored = 4 + 0.3 * np.conj(CHIRAL)
    assert shape_distance(mirrored, CHIRAL, mirror=True) < 1e-6
    assert shape_distance(mirrored, CHIRAL, mirror=False) > 0.03
    # a shape with a mirror axis is its own mirror image either way
    assert shape_distance(np.conj(ELLIPSE), ELLIPSE, mirror=False) < 1e-6


def test_shape_distance_is_roughly_symmetric():
    pairs = [(ELLIPSE, BEAN), (BEAN, CHIRAL), (PRESETS["kidney"](T), PRESETS["d-shape"](T))]
    for a, b in pairs:
        ab, ba = shape_distance(a, b), shape_distance(b, a)
        assert ab > 0.01 and ba > 0.01
        assert 0.5 < ab / ba < 2


def test_shape_distance_scale_is_relative_to_the_reference_radius():
    # a point of a circle moved out by eps in the normal direction changes nothing else:
    # the distance is of the order of the bump size relative to the RMS radius
    bumped = CIRCLE * (1 + 0.05 * np.exp(-((T - np.pi) / 0.2) ** 2))
    d = shape_distance(bumped, CIRCLE)
    assert 1e-3 < d < 0.05
    assert shape_distance(10 * bumped, 10 * CIRCLE) == pytest.approx(d, rel=1e-6)


def test_shape_distance_errors():
    with pytest.raises(CurveError, match="NaN"):
        shape_distance(np.array([0, 1, np.nan, 1j]), ELLIPSE)
    with pytest.raises(CurveError, match="distinct points"):
        shape_distance(ELLIPSE, np.array([0, 1, 1j]))


def test_rms_radius():
    assert rms_radius(3 * CIRCLE + 7) == pytest.approx(3)
    assert rms_radius(ELLIPSE) == pytest.approx(np.sqrt((4 + 1) / 2))


@given(smooth_simple_curves(n=60), st.integers(-300, 300))
def test_measures_of_a_curve_are_free_of_scale(z, power):
    # squares of 1e300 overflow and squares of 1e-300 underflow: none of these may square raw units
    scale = 10.0 ** power
    big = z * scale + (2 - 1j) * scale
    assert rms_radius(big) == pytest.approx(scale * rms_radius(z), rel=1e-12)
    assert is_simple_curve(big)
    assert shape_distance(big, z) < 1e-9 and shape_distance(z, big) < 1e-9
    points = z[::6] * 1.01
    assert rms_point_error(points * scale + (2 - 1j) * scale, big) == pytest.approx(
        scale * rms_point_error(points, z), rel=1e-9)
    np.testing.assert_allclose(smooth_closed_curve(big, 90) / scale, smooth_closed_curve(z + 2 - 1j, 90),
                               rtol=0, atol=1e-9)


# ---------------------------------------------------------------------------------------
# distances to a curve
# ---------------------------------------------------------------------------------------

def test_distances_to_curve_by_hand(unit_square):
    pts = np.array([0.5 + 2j, 0.5 + 0.5j, 2 + 2j, -1 + 0.5j, 1 + 0.25j, 0.25 + 0.75j])
    expected = [1.0, 0.5, np.sqrt(2), 1.0, 0.0, 0.25]
    np.testing.assert_allclose(distances_to_curve(pts, unit_square), expected, atol=1e-15)
    assert rms_point_error(pts, unit_square) == pytest.approx(np.sqrt(np.mean(np.square(expected))))


def test_distances_to_curve_real_forms_agree(unit_square):
    pts = np.array([0.5 + 2j, 2 + 2j, -1 + 0.5j, 0.2 + 0.1j])
    expected = distances_to_curve(pts, unit_square)
    pts_xy = np.column_stack([pts.real, pts.imag])
    sq_xy = np.column_stack([unit_square.real, unit_square.imag])
    np.testing.assert_allclose(distances_to_curve(pts_xy, unit_square), expected)
    np.testing.assert_allclose(distances_to_curve(pts, sq_xy), expected)
    np.testing.assert_allclose(distances_to_curve(pts_xy, sq_xy), expected)
    # as many curve points as query points, the case where mixing up forms would broadcast
    four = np.column_stack([[0.5, 2, -1, 0.2], [2, 2, 0.5, 0.1]])
    np.testing.assert_allclose(distances_to_curve(pts, np.array([[0, 0], [1, 0], [1, 1], [0, 1]])), expected)
    assert rms_point_error(four, sq_xy) == pytest.approx(np.sqrt(np.mean(expected ** 2)))


@given(smooth_simple_curves(n=40),
       st.lists(st.complex_numbers(max_magnitude=3, allow_nan=False, allow_infinity=False),
                min_size=1, max_size=20))
def test_distances_to_curve_against_brute_force(curve, points):
    points = np.array(points)
    brute, resolution = brute_force_distances(points, curve, per_side=2000)
    got = distances_to_curve(points, curve)
    assert np.all(got <= brute + 1e-12)               # exact distance never exceeds a sample's
    np.testing.assert_allclose(got, brute, atol=resolution)
    assert rms_point_error(points, curve) == pytest.approx(np.sqrt(np.mean(got ** 2)))


def test_distances_to_curve_large_batch_is_chunked_correctly():
    rng = np.random.default_rng(0)
    pts = rng.uniform(-3, 3, 1500) + 1j * rng.uniform(-3, 3, 1500)
    got = distances_to_curve(pts, ELLIPSE[::8])
    for k in (0, 511, 512, 1023, 1024, 1499):
        assert got[k] == pytest.approx(distances_to_curve(pts[k:k + 1], ELLIPSE[::8])[0])


def exact_distances(points, curve):
    """Point-to-side distances by the full (points x sides) matrix: for small inputs only."""
    q, a = np.asarray(points)[:, None], np.asarray(curve)[None, :]
    ab = np.roll(a, -1, axis=1) - a
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.nan_to_num(np.clip(((q - a) * np.conj(ab)).real / np.abs(ab) ** 2, 0, 1))
    return np.abs(q - (a + u * ab)).min(axis=1)


def uneven_coupler_curve(n):
    """A coupler curve sampled at equal crank angles: its sides differ in length about 5x."""
    return FourBar(2.9587, 3.4723, 3.5771, 3.3454, 3.3771).placed().coupler_curve(n_points=n)


@pytest.mark.parametrize("n", [1, 2, 3, 10, 100, 1440])
def test_distances_to_curve_equal_the_full_matrix(n):
    """Near, far and equidistant points (the centre of a circle) against a curve of n sides."""
    rng = np.random.default_rng(n)
    curve = uneven_coupler_curve(n) if n > 3 else np.exp(TAU * 1j * np.arange(n) / n)
    centre, size = curve.mean(), np.abs(curve - curve.mean()).max() + 1
    points = np.concatenate([centre + 3 * size * (rng.uniform(-1, 1, 2000) + 1j * rng.uniform(-1, 1, 2000)),
                             curve + 1e-3 * size * rng.standard_normal(n), curve, [centre]])
    np.testing.assert_allclose(distances_to_curve(points, curve), exact_distances(points, curve),
                               rtol=1e-12, atol=1e-15)
    circle = np.exp(TAU * 1j * np.arange(720) / 720)
    assert distances_to_curve([0j, 2 + 0j], circle) == pytest.approx([np.cos(np.pi / 720), 1.0])


def test_distances_to_curve_of_a_curve_with_repeated_points():
    curve = np.repeat(uneven_coupler_curve(90), 3)
    points = uneven_coupler_curve(90).mean() + np.exp(TAU * 1j * np.arange(500) / 500) * np.linspace(0, 9, 500)
    np.testing.assert_allclose(distances_to_curve(points, curve), exact_distances(points, curve), rtol=1e-12)


def test_distances_to_curve_are_nan_only_where_not_finite(unit_square):
    got = distances_to_curve(np.array([np.nan, 2 + 0.5j, np.inf]), unit_square)
    assert np.isnan(got[0]) and got[1] == pytest.approx(1.0) and np.isnan(got[2])
    assert np.isnan(distances_to_curve(np.array([0.5j]), np.array([0, 1, np.nan, 1j]))).all()


def test_rms_point_error_on_many_points_matches_the_full_matrix_and_stays_small():
    """200,000 points against a 7,200-point curve: a few tens of MB (a full matrix would be 23 GB;
    benchmarks/bench_unit_timings.py times it); a sample agrees with the full matrix computed on its own."""
    import tracemalloc

    rng = np.random.default_rng(0)
    curve = uneven_coupler_curve(7200)
    near = curve[rng.integers(0, 7200, 150_000)] + 0.05 * rng.standard_normal(150_000)
    far = curve.mean() + 8 * (rng.uniform(-1, 1, 50_000) + 1j * rng.uniform(-1, 1, 50_000))
    points = np.concatenate([near, far])
    tracemalloc.start()
    got = distances_to_curve(points, curve)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 200e6, peak
    sample = rng.choice(points.size, 1500, replace=False)
    np.testing.assert_allclose(got[sample], exact_distances(points[sample], curve), rtol=1e-12)
    assert rms_point_error(points, curve) == pytest.approx(np.sqrt(np.mean(got ** 2)), rel=1e-12)


def test_rms_point_error_zero_on_the_curve_and_for_coupler_points():
    fb = FourBar(3, 3, 2.5, 1, 5)
    dense = coupler_curve(fb, n_points=3600)
    sparse = coupler_curve(fb, n_points=36)
    assert rms_point_error(sparse, dense) < 1e-12      # the sparse points are dense samples
    assert rms_point_error(ELLIPSE[::7], ELLIPSE) == 0.0


# ---------------------------------------------------------------------------------------
# presets
# ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_is_a_simple_closed_curve(name):
    z = preset_curve(name, n_points=300)
    assert z.shape == (300,) and np.all(np.isfinite(z))
    assert is_simple_curve(z)
    assert abs(turning_number(z)) == 1
    # closed and evenly sampled by arc length: the closing step is like every other
    steps = np.abs(np.diff(np.append(z, z[0])))
    np.testing.assert_allclose(steps, steps.mean(), rtol=0.05)
    assert preset_curve(name).shape == (360,)
    # the preset traces its own formula's curve
    dense = PRESETS[name](TAU * np.arange(20_000) / 20_000)
    assert distances_to_curve(z, dense).max() < 1e-3


def test_presets_are_different_shapes():
    names = sorted(PRESETS)
    curves = [preset_curve(n, 200) for n in names]
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            assert shape_distance(curves[i], curves[j]) > 0.02, (names[i], names[j])


def test_unknown_preset_lists_the_names():
    with pytest.raises(CurveError) as info:
        preset_curve("banana")
    message = str(info.value)
    assert "banana" in message
    for name in PRESETS:
        assert name in message


# --- doubling back ---------------------------------------------------------------------------------

def test_doubling_back_finds_both_ends_of_an_out_and_back_path():
    arc = np.exp(1j * np.linspace(0, 2, 30))
    out_and_back = np.concatenate([arc, arc[-2:0:-1]])
    assert doubling_back(out_and_back).tolist() == [0, 29]


@given(st.integers(min_value=3, max_value=60), st.floats(min_value=0.1, max_value=10),
       st.floats(min_value=-np.pi, max_value=np.pi))
def test_a_convex_polygon_never_doubles_back(n, size, turn):
    polygon = size * np.exp(1j * (turn + 2 * np.pi * np.arange(n) / n))
    assert doubling_back(polygon).size == 0


def test_doubling_back_ignores_repeated_points():
    assert doubling_back([0j, 1, 1, 1 + 1j, 1j]).size == 0
    assert doubling_back([0j, 1, 1, 2, 1]).tolist() == [0, 2]


def test_synthesize_says_an_out_and_back_path_doubles_back():
    from linkage_lab import synthesize

    arc = 3 + np.exp(1j * np.linspace(0, 2, 30))
    with pytest.raises(CurveError, match="doubles back on itself"):
        synthesize(np.concatenate([arc, arc[-2:0:-1]]))


def test_rms_radius_of_an_n_by_2_array_is_that_of_the_curve():
    """A circle of radius 2 given as (x, y) columns: 2, not the RMS of 2n loose numbers (1.41)."""
    t = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    assert rms_radius(np.column_stack([2 * np.cos(t), 2 * np.sin(t)])) == pytest.approx(2.0, rel=1e-12)
    assert rms_radius(3 + 2 * np.exp(1j * t)) == pytest.approx(2.0, rel=1e-12)


@given(st.floats(min_value=-np.pi, max_value=np.pi), st.floats(min_value=0.1, max_value=10),
       st.complex_numbers(max_magnitude=100), st.booleans())
def test_align_undoes_any_similarity(rotation, scale, offset, mirror):
    from linkage_lab.curves import align

    t = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    bean = np.cos(t) + 0.3 * np.cos(2 * t) + 1j * (0.6 * np.sin(t) + 0.1 * np.sin(3 * t))
    moved = offset + scale * np.exp(1j * rotation) * (np.conj(bean) if mirror else bean)
    np.testing.assert_allclose(align(moved, bean), bean, atol=1e-7)


# ----------------------------------------------------------------------------- bad input of the measures
@pytest.mark.parametrize("bad, message", [
    (np.array([np.nan, 1 + 1j]), "NaN or infinite"),
    (np.array([], dtype=complex), "at least 1 point is needed"),
    ("abc", "numeric array"),
    ([[1, 2, 3]], "shape"),
])
def test_centroid_and_rms_radius_refuse_what_is_not_finite_points(bad, message):
    from linkage_lab.curves.measures import centroid
    for measure in (centroid, rms_radius):
        with pytest.raises(CurveError, match=message):
            measure(bad)


def test_centroid_of_xy_columns_is_the_mean_point():
    from linkage_lab.curves.measures import centroid
    assert centroid([[0, 0], [2, 0], [2, 2], [0, 2]]) == 1 + 1j   # columns, not the mean of 8 numbers
    assert centroid(np.array([1 + 1j, 3 + 5j])) == 2 + 3j


@pytest.mark.parametrize("samples, reference, message", [
    ([0, 1, 1j], [0, 1], "3 samples and 2 reference"),
    ([0, 1, np.nan], [0, 1, 2], "NaN or infinite"),
    ([2j, 2j, 2j], [0, 1, 1j], "samples are all one point"),
    ([0, 1, 1j], [5, 5, 5], "reference are all one point"),
    ([0], [0], "at least 2 points"),
])
def test_procrustes_refuses_points_that_fix_no_similarity(samples, reference, message):
    from linkage_lab.curves.alignment import procrustes
    with pytest.raises(CurveError, match=message):
        procrustes(np.asarray(samples, dtype=complex), np.asarray(reference, dtype=complex))
