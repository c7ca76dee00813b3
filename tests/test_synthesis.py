"""Tests of linkage_lab.synthesis.pipeline: synthesize(points) end to end for simple closed curves, placement,
the prepared target, the search's rounds, results, bad inputs."""

import json

import numpy as np
import pytest

import linkage_lab as ll
from linkage_lab import (
    PAPER_EXAMPLES,
    CurveError,
    FourBar,
    PlacedFourBar,
    Similarity,
    is_crank_rocker,
    preset_curve,
    rms_point_error,
    sample_crank_rockers,
    shape_distance,
)
from linkage_lab.curves import rms_radius
from linkage_lab.synthesis.atlas import Atlas
from linkage_lab.synthesis.dataset import build_atlas, build_dataset
from linkage_lab.synthesis.network import train_paper_network
from linkage_lab.synthesis.pipeline import synthesize
from linkage_lab.synthesis.placement import place_fourbar, place_fourbars
from linkage_lab.synthesis.result import Synthesis
from linkage_lab.synthesis.sources import (
    POLISH_NFEV,
    POLISHED,
    QUICK_STARTS,
    ROUND_REFINEMENT,
    SCREEN_NFEV,
    WIDE_FITS,
    DescriptorSource,
    network_proposal,
)
from linkage_lab.synthesis.target import FIT_POINTS, prepare_target
from linkage_lab.teaching.evaluation import heldout_targets

PLACED_KEYS = {"O2", "O4", "r2", "r3", "r4", "r5", "theta_c", "branch"}


# --- helpers independent of the package ------------------------------------------------------------

def design_coupler_points(d, t):
    """The coupler point of the placed four-bar dict ``d`` at crank angles ``t``, written from
    the text of docs/conventions.md (not from the package)."""
    O2, O4 = complex(*d["O2"]), complex(*d["O4"])
    A = O2 + d["r2"] * np.exp(1j * np.asarray(t))
    AO4 = A - O4
    dist = np.abs(AO4)
    psi = np.arccos(np.clip((d["r4"] ** 2 + dist ** 2 - d["r3"] ** 2) / (2 * d["r4"] * dist), -1, 1))
    B = O4 + d["r4"] * np.exp(1j * (np.angle(AO4) + d["branch"] * psi))
    return A + d["r5"] * np.exp(1j * (np.angle(B - A) + d["theta_c"]))


def exact_rms_distance(d, points, n_grid=4096, steps=8):
    """RMS distance from points to the coupler curve of dict ``d``: nearest grid angle, then
    Gauss-Newton steps on the angle (all points at once) towards the foot of the normal."""
    z = np.asarray(points)
    t = 2 * np.pi * np.arange(n_grid) / n_grid
    grid = design_coupler_points(d, t)
    nearest = np.abs(grid[None, :] - z[:, None])
    s = t[np.argmin(nearest, axis=1)]
    h = 1e-6
    for _ in range(steps):
        gap = design_coupler_points(d, s) - z
        speed = (design_coupler_points(d, s + h) - design_coupler_points(d, s - h)) / (2 * h)
        s = s - (np.conj(speed) * gap).real / np.abs(speed) ** 2
    polished = np.abs(design_coupler_points(d, s) - z)
    return float(np.sqrt(np.mean(np.minimum(polished, nearest.min(axis=1)) ** 2)))


def similarity(z, offset=0.0, factor=1.0, mirror=False):
    z = np.asarray(z)
    return offset + factor * (np.conj(z) if mirror else z)


# --- a small atlas and network, built once ------------------------------------------------------------

@pytest.fixture(scope="module")
def atlas():
    X, Y = build_atlas(20_000, cache=False)
    return Atlas.from_descriptors(X, Y)


@pytest.fixture(scope="module")
def net():
    X, Y = build_dataset(1000, seed=0, cache=False)
    return train_paper_network(X, Y, max_iter=100)


@pytest.fixture(scope="module")
def run(atlas, net):
    def run(points, **kwargs):
        return synthesize(points, atlas=atlas, network=net, **kwargs)
    return run


@pytest.fixture(scope="module")
def targets():
    return heldout_targets(10, seed=2024)


@pytest.fixture(scope="module")
def atlas_results(run, targets):
    return [run(points) for points, _ in targets]


@pytest.fixture(scope="module")
def one(atlas_results):
    return atlas_results[0]


# --- quality on held-out coupler curves ------------------------------------------------------------------

def test_atlas_method_reproduces_heldout_coupler_curves(atlas_results, targets):
    errors = np.array([r.rms_error_relative for r in atlas_results])
    assert (errors <= 0.01).sum() >= 9, errors
    for result, (points, _) in zip(atlas_results, targets):
        assert result.method == "atlas"
        assert is_crank_rocker(result.placed) and result.grashof.name == "crank-rocker"
        assert result.points.shape == points.shape


def test_atlas_method_beats_the_papers_pipeline(atlas_results, targets, run):
    paper = []
    for points, _ in targets:
        result = run(points, method="paper")
        assert result.method == "paper" and result.n_starts == 1
        assert is_crank_rocker(result.placed)
        paper.append(result.rms_error_relative)
    atlas_median = np.median([r.rms_error_relative for r in atlas_results])
    assert atlas_median < 0.1 * np.median(paper), (atlas_median, paper)


# --- invariance ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("offset, factor", [(120 - 75j, 1.0), (0.0, 0.03), (-4 + 9j, 7.5 * np.exp(2.2j))])
def test_similar_points_give_a_similar_linkage(run, targets, one, offset, factor):
    points = targets[0][0]
    moved = run(similarity(points, offset, factor))
    assert moved.rms_error_relative == pytest.approx(one.rms_error_relative, rel=1e-3, abs=1e-7)
    assert moved.rms_error == pytest.approx(abs(factor) * one.rms_error, rel=1e-3, abs=1e-7 * abs(factor))
    # the placed linkage moved with the points
    size = abs(factor) * rms_radius(points)
    assert abs(moved.placed.O2 - similarity(one.placed.O2, offset, factor)) < 1e-5 * size
    assert abs(moved.placed.O4 - similarity(one.placed.O4, offset, factor)) < 1e-5 * size
    for name in ("r2", "r3", "r4", "r5"):
        assert getattr(moved.placed, name) == pytest.approx(abs(factor) * getattr(one.placed, name), rel=1e-5)
    assert moved.placed.branch == one.placed.branch
    # and its coupler curve passes near the moved points
    assert rms_point_error(moved.points, moved.coupler_curve(n_points=7200)) < 0.01 * size


@pytest.mark.parametrize("factor", [1e300, 1e-300, 3e301 * np.exp(1j), 2e-301])
def test_points_1e300_or_1e_minus_300_across_give_the_same_relative_error(run, targets, one, factor):
    # 1e300 used to give overflow warnings and then "1 distinct points"; 1e-300 "1 distinct points"
    points = targets[0][0]
    moved = run(similarity(points, 5 * factor, factor))
    assert moved.rms_error_relative == pytest.approx(one.rms_error_relative, rel=1e-3, abs=1e-7)
    assert moved.rms_error == pytest.approx(abs(factor) * one.rms_error, rel=1e-3)
    assert moved.shape_distance == pytest.approx(one.shape_distance, rel=1e-3, abs=1e-7)
    assert moved.descriptor_error == pytest.approx(one.descriptor_error, rel=1e-3, abs=1e-7)
    assert is_crank_rocker(moved.placed)
    assert moved.placed.r2 == pytest.approx(abs(factor) * one.placed.r2, rel=1e-5)
    assert rms_point_error(moved.points, moved.coupler_curve(n_points=7200)) < 0.01 * abs(factor) * rms_radius(points)


@pytest.mark.parametrize("factor, words", [(1e306, ["too large", "divide the points by 1e30"]),
                                           (1e-306, ["too small", "multiply the points by 1e30"])])
def test_points_beyond_what_floats_hold_the_linkage_for_are_refused_in_one_line(factor, words):
    with pytest.raises(CurveError) as info:
        prepare_target(circle(20) * factor + factor)
    message = str(info.value)
    assert "\n" not in message and all(word in message for word in words)


def test_mirrored_and_reversed_points_are_fitted_as_well(run, targets, one):
    points = targets[0][0]
    for name, variant in (("mirror", np.conj(points)), ("reversed", points[::-1]),
                          ("rolled", np.roll(points, 17))):
        result = run(variant)
        assert is_crank_rocker(result.placed)
        assert result.rms_error_relative < max(0.01, 2 * one.rms_error_relative)
        assert rms_point_error(variant, result.coupler_curve(n_points=7200)) / rms_radius(variant) < 0.01
        if name == "mirror":
            assert result.placed.branch == -one.placed.branch


def test_real_n_by_2_input_is_the_same_as_complex(run, targets, one):
    points = targets[0][0]
    result = run(np.column_stack([points.real, points.imag]))
    assert result.placed == one.placed
    np.testing.assert_array_equal(result.points, points)


# --- the result ---------------------------------------------------------------------------------------

def test_placed_dict_has_the_design_keys_and_round_trips(one):
    d = one.to_dict()
    assert set(d["placed"]) == PLACED_KEYS
    assert d["placed"]["branch"] in (-1, 1)
    assert len(d["placed"]["O2"]) == 2 and len(d["placed"]["O4"]) == 2
    assert PlacedFourBar.from_dict(d["placed"]) == one.placed
    assert d["method"] == "atlas" and d["grashof_type"] == "crank-rocker"
    assert d["n_points"] == len(one.points)
    assert d["errors"]["rms_point_error"] == one.rms_error


def test_to_json_parses_and_matches_to_dict(one):
    parsed = json.loads(one.to_json())
    assert parsed == json.loads(json.dumps(one.to_dict()))
    assert PlacedFourBar.from_dict(parsed["placed"]) == one.placed
    assert parsed["errors"]["rms_point_error_relative"] == one.rms_error_relative


def test_placed_dict_means_what_design_md_says(one):
    """The coupler curve computed from the dict by the formulas of docs/conventions.md is the package's."""
    d = one.to_dict()["placed"]
    t = np.linspace(0, 2 * np.pi, 97)
    np.testing.assert_allclose(design_coupler_points(d, t), one.placed.coupler_curve(angles=t),
                               rtol=0, atol=1e-9 * rms_radius(one.points))


def test_reported_rms_error_is_an_independent_recomputation(atlas_results):
    for result in atlas_results:
        d = result.to_dict()["placed"]
        exact = exact_rms_distance(d, result.points)
        scale = rms_radius(result.points)
        assert result.rms_error == pytest.approx(exact, rel=1e-2, abs=1e-6 * scale)
        assert result.rms_error_relative == pytest.approx(result.rms_error / scale, rel=1e-12)


def test_result_fields_are_consistent(one):
    assert isinstance(one, Synthesis)
    assert one.fourbar == one.placed.to_fourbar()
    assert one.fourbar.r2 == 1.0
    assert isinstance(one.proposal, FourBar) and isinstance(one.refined, FourBar)
    assert 1 <= one.n_starts <= 96 + 1 + 32                     # starts actually tried
    assert set(one.timings) >= {"prepare", "starts", "refine", "fit", "total"}
    assert all(v >= 0 for v in one.timings.values())
    assert one.timings["total"] >= one.timings["refine"]
    assert one.target_curve.shape == (360,)
    assert shape_distance(one.target_curve, one.points) < 0.01
    assert 0 <= one.shape_distance < 0.01
    assert 0 <= one.descriptor_error < 0.05
    assert one.coupler_curve(n_points=100).shape == (100,)


# --- sparse points, plot ---------------------------------------------------------------------------------

def test_sparse_twelve_point_ellipse(run):
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False) + 0.1
    points = 30 + 3 * np.cos(t) + 1.5j * np.sin(t)
    result = run(points)
    assert is_crank_rocker(result.placed)
    assert result.points.size == 12
    assert result.rms_error_relative < 0.01
    assert rms_point_error(points, result.coupler_curve(n_points=7200)) == pytest.approx(result.rms_error, rel=1e-3)


def ellipse_points(n):
    t = 2 * np.pi * np.arange(n) / n + 0.1
    return 30 + 3 * np.cos(t) + 1.5j * np.sin(t)


def test_dense_ellipse_is_quick_and_as_good_as_a_sparse_one(run):
    """20,000 points cost about what 200 do (a spread subset is fitted); the error is over all."""
    points = ellipse_points(20_000)
    result = run(points)   # its time against the number of points: benchmarks/bench_dense.py
    assert is_crank_rocker(result.placed)
    assert result.points.size == 20_000
    assert result.rms_error_relative < 0.01
    assert rms_point_error(points, result.coupler_curve(n_points=7200)) == pytest.approx(result.rms_error, rel=1e-9)
    sparse = run(ellipse_points(200))
    assert result.rms_error_relative < 1.5 * sparse.rms_error_relative


@pytest.mark.parametrize("n", [40, FIT_POINTS, 5000])
def test_the_final_fit_sees_all_of_few_points_and_a_spread_subset_of_many(run, monkeypatch, n):
    fitted = []

    def spy(starts, points, *args, weights=None, **kwargs):
        fitted.append((np.asarray(points), weights))
        return refine_points_batch(starts, points, *args, weights=weights, **kwargs)

    refine_points_batch = ll.synthesis.search.refine_points_batch
    monkeypatch.setattr(ll.synthesis.search, "refine_points_batch", spy)
    points = ellipse_points(n)
    run(points, tol=0.0, n_fits=1, max_starts=12)
    target = prepare_target(points).points
    assert fitted
    for z, weights in fitted:
        if n <= FIT_POINTS:
            np.testing.assert_array_equal(z, target)
            assert weights is None
        else:
            assert FIT_POINTS // 2 < z.size <= FIT_POINTS and np.isin(z, target).all()
            assert weights.shape == z.shape and weights.sum() == n     # each stands for its share


def test_plot_returns_axes_and_closes(one):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    try:
        out = one.plot(ax=ax)
        assert out is ax
        assert len(ax.lines) >= 3
        x, y = ax.lines[-1].get_data() if ax.lines[-1].get_label() == "given points" else \
            next(l for l in ax.lines if l.get_label() == "given points").get_data()
        np.testing.assert_allclose(np.asarray(x) + 1j * np.asarray(y), one.points)
        assert "RMS point error" in ax.get_title()
    finally:
        plt.close(fig)
    assert not plt.fignum_exists(fig.number)
    ax2 = one.plot()                      # makes its own axes
    assert ax2 is not None and ax2.figure is not fig
    plt.close(ax2.figure)


# --- placement and preparation -------------------------------------------------------------------------

def test_place_fourbar_recovers_a_placement():
    fb = PAPER_EXAMPLES["example 1"]
    placed = fb.moved(Similarity(offset=5 - 2j, rotation=1.1, scale=0.7, mirror=True))
    target = placed.coupler_curve(n_points=500)
    found = place_fourbar(fb, target)
    assert isinstance(found, PlacedFourBar)
    assert rms_point_error(target, found.coupler_curve(n_points=5000)) < 1e-3 * rms_radius(target)
    assert found.branch == placed.branch
    assert abs(found.O2 - placed.O2) < 1e-3 and found.r2 == pytest.approx(0.7, rel=1e-3)


@pytest.mark.parametrize("mirror", [False, True])
def test_place_fourbars_recovers_placements(mirror):
    fourbars = [PAPER_EXAMPLES["example 1"], FourBar.from_params(sample_crank_rockers(1, seed=3)[0])]
    for k, fb in enumerate(fourbars):
        placed = fb.moved(Similarity(offset=5 - 2j * k, rotation=1.1 + k, scale=0.7 + k, mirror=mirror))
        target = placed.coupler_curve(n_points=500)
        (found,), gaps = place_fourbars([fb], target)
        assert isinstance(found, PlacedFourBar) and found.branch == placed.branch
        assert rms_point_error(target, found.coupler_curve(n_points=5000)) < 1e-4 * rms_radius(target)
        assert gaps.shape == (1,) and gaps[0] < 1e-4
        assert abs(found.O2 - placed.O2) < 1e-4 * placed.r2 and found.r2 == pytest.approx(placed.r2, rel=1e-4)


def test_place_fourbars_places_each_as_place_fourbar_does():
    """On a shape no linkage traces exactly, the batched placement is as good as the scalar one."""
    target = preset_curve("bean", 200)
    fourbars = [FourBar.from_params(p) for p in sample_crank_rockers(8, seed=11)]
    together, gaps = place_fourbars(fourbars, target)
    for fb, found, gap in zip(fourbars, together, gaps):
        alone = place_fourbar(fb, target)
        ours, theirs = (rms_point_error(target, p.coupler_curve(n_points=2000)) for p in (found, alone))
        assert ours <= 1.02 * theirs + 1e-6
        assert rms_point_error(target, found.coupler_curve(n_points=2000)) <= 1.05 * gap * rms_radius(target) + 1e-9


def test_place_fourbars_moves_with_the_target():
    """Moving the target moves each placement the same way (no sample falls differently). The
    target, another linkage's coupler curve, has no symmetry that would make two placements tie."""
    target = FourBar.from_params(sample_crank_rockers(1, seed=99)[0]).coupler_curve(n_points=150)
    fourbars = [FourBar.from_params(p) for p in sample_crank_rockers(5, seed=2)]
    move = Similarity(offset=3 + 1j, rotation=1.0, scale=2.5)
    placed, gaps = place_fourbars(fourbars, target)
    placed_moved, moved_gaps = place_fourbars(fourbars, move(target))
    np.testing.assert_allclose(moved_gaps, gaps, rtol=1e-9)
    for plain, moved in zip(placed, placed_moved):
        assert abs(move(plain.O2) - moved.O2) < 1e-9 * moved.r2
        assert abs(move(plain.O4) - moved.O4) < 1e-9 * moved.r2
        assert moved.r5 == pytest.approx(2.5 * plain.r5, rel=1e-9) and moved.theta_c == pytest.approx(plain.theta_c)


def test_prepare_target_normalises():
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    points = 100 + 20 * np.cos(t) + 5j * np.sin(t)
    target = prepare_target(points)
    assert abs(target.points.mean()) < 1e-12
    assert rms_radius(target.points) == pytest.approx(1.0)
    assert target.centre == pytest.approx(100)
    assert target.radius == pytest.approx(rms_radius(points))
    assert target.curve.shape == (360,) and target.descriptors.shape == (22,)


# --- the search: rounds, fits, seeds, progress ----------------------------------------------------------

@pytest.fixture()
def calls(monkeypatch):
    """Record (number of starts, settings) of every descriptor refinement and point fit."""
    seen = {"refine": [], "fit": []}
    refine, fit = ll.synthesis.sources.refine_descriptors_batch, ll.synthesis.search.refine_points_batch

    def refine_spy(starts, target, **kwargs):
        seen["refine"].append((len(starts), kwargs))
        return refine(starts, target, **kwargs)

    def fit_spy(starts, points, **kwargs):
        seen["fit"].append((len(starts), kwargs["max_nfev"]))
        return fit(starts, points, **kwargs)

    monkeypatch.setattr(ll.synthesis.sources, "refine_descriptors_batch", refine_spy)
    monkeypatch.setattr(ll.synthesis.search, "refine_points_batch", fit_spy)
    return seen


def test_a_coupler_curve_is_found_among_the_nearest_starts_without_a_fit(run, targets, calls):
    result = run(targets[0][0])
    assert result.n_starts == QUICK_STARTS
    assert calls["refine"] == [(QUICK_STARTS, ROUND_REFINEMENT[0])] and calls["fit"] == []
    assert result.timings["fit"] == 0.0 and result.rms_error_relative < 1e-3


def test_a_shape_no_coupler_curve_traces_runs_both_rounds_then_polishes_the_best(run, calls):
    result = run(preset_curve("bean", 60))
    farther = 96 - 12
    assert result.n_starts == 12 + 1 + farther + farther // 3
    assert calls["refine"] == [(QUICK_STARTS, ROUND_REFINEMENT[0]), (13 - QUICK_STARTS, ROUND_REFINEMENT[0]),
                               (farther + farther // 3, ROUND_REFINEMENT[1])]
    assert calls["fit"] == [(3, SCREEN_NFEV), (3 * WIDE_FITS, SCREEN_NFEV), (POLISHED, POLISH_NFEV)]
    assert is_crank_rocker(result.placed) and result.rms_error_relative < 0.03


def test_no_second_round_once_a_fit_is_within_widen_above(run, calls):
    result = run(preset_curve("bean", 60), widen_above=0.5, n_fits=2)
    assert result.n_starts == 13
    assert calls["fit"] == [(2, SCREEN_NFEV), (2, POLISH_NFEV)]      # both fits polished


def test_without_fit_points_the_best_placed_start_is_the_answer(run, calls):
    result = run(preset_curve("bean", 60), fit_points=False)
    assert calls["fit"] == [] and result.timings["fit"] == 0.0
    assert result.n_starts == 125 and is_crank_rocker(result.placed)
    assert result.placed == result.refined.moved(Similarity()) or result.rms_error_relative < 0.2


def test_the_same_seed_gives_the_same_linkage(run):
    bean = preset_curve("bean", 60)
    first, again = run(bean, seed=5), run(bean, seed=5)
    assert first.placed.to_dict() == again.placed.to_dict()
    assert first.rms_error_relative == again.rms_error_relative


def test_the_seed_draws_the_random_starts_of_the_second_round(atlas, net):
    target = prepare_target(preset_curve("bean", 60))
    assert network_proposal(target, net).shape == (5,)
    rounds = {seed: [round_.starts for round_ in DescriptorSource(atlas, net, n_starts=12, max_starts=96,
                                                                  seed=seed).rounds(target)] for seed in (5, 6)}
    np.testing.assert_array_equal(np.array(rounds[5][0]), np.array(rounds[6][0]))    # the nearest: no chance
    first, second = np.array(rounds[5][1]), np.array(rounds[6][1])
    np.testing.assert_array_equal(first[:84], second[:84])                           # the farther neighbours
    assert first.shape == second.shape == (84 + 28, 5) and not np.allclose(first[84:], second[84:])


def test_progress_true_names_the_stages_on_stderr(run, capsys):
    run(preset_curve("bean", 60), progress=True)
    out, err = capsys.readouterr()
    assert out == ""
    for stage in ("finding starts", "round 1: fitting", "round 2: refining and placing", "polishing the best fits"):
        assert stage in err


def test_progress_false_shows_nothing(run, capsys):
    run(preset_curve("bean", 60), progress=False)
    assert capsys.readouterr() == ("", "")


@pytest.mark.parametrize("delay, shown", [(0.0, True), (3600.0, False)])
def test_progress_auto_shows_only_once_the_synthesis_has_run_longer_than_the_delay(run, capsys, monkeypatch,
                                                                                    delay, shown):
    monkeypatch.setattr(ll.synthesis.progress, "PROGRESS_DELAY", delay)
    run(preset_curve("bean", 60), progress="auto")
    assert ("round 1: fitting" in capsys.readouterr().err) == shown


def test_progress_of_an_open_path_and_of_a_figure_eight(capsys):
    t = np.linspace(0, 2.5, 30)
    synthesize(np.exp(1j * t) + 0.2 * np.exp(-2j * t), mode="partial", progress=True)
    assert "open path" in capsys.readouterr().err
    eight = PAPER_EXAMPLES["example 1"]
    s = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    synthesize(np.sin(s) + 1j * np.sin(2 * s), progress=True)
    assert "crosses itself" in capsys.readouterr().err
    assert eight is PAPER_EXAMPLES["example 1"]


@pytest.mark.parametrize("progress", ["yes", 1, None, 0.5])
def test_a_bad_progress_is_refused_before_any_work(monkeypatch, progress):
    def no_work(*args, **kwargs):
        raise AssertionError("the target was prepared before progress was checked")

    monkeypatch.setattr(ll.synthesis.pipeline, "prepare_target", no_work)
    with pytest.raises(ll.LinkageLabError, match=r'progress must be False, True or "auto"'):
        synthesize(circle(20), progress=progress)


# --- bad inputs ------------------------------------------------------------------------------------------

def circle(n):
    return np.exp(2j * np.pi * np.arange(n) / n)


@pytest.mark.parametrize("points, message", [
    (circle(7), "at least 8 distinct points"),
    (np.where(np.arange(20) == 4, np.nan, circle(20)), "NaN"),
    (np.where(np.arange(20) == 9, np.inf, circle(20)), "infinite"),
    ((1 + 2j) * np.linspace(0, 1, 30), "line"),
    (np.full(20, 3 + 4j), "distinct points"),
    (np.tile(circle(5), 3), "distinct points"),             # a pentagon traced three times: 5 points
    (np.tile(circle(9), 3), "simple"),                      # a 9-gon traced three times
    (np.zeros((10, 3)), "shape"),
])
def test_bad_targets_raise_curve_error(run, points, message):
    with pytest.raises(CurveError, match=message):
        run(points)


def test_the_papers_method_refuses_a_figure_eight_and_names_the_method_that_accepts_it(run):
    t = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    with pytest.raises(CurveError, match=r'turning number \+0.*method="atlas".*figure-eights'):
        run(np.sin(t) + 1j * np.sin(2 * t), method="paper")


def test_curve_errors_are_value_errors():
    with pytest.raises(ValueError):
        synthesize(circle(3))


def test_unknown_method_is_a_value_error_before_any_work(monkeypatch):
    def no_work(*args, **kwargs):
        raise AssertionError("the target was prepared before the method was checked")

    monkeypatch.setattr(ll.synthesis.pipeline, "prepare_target", no_work)
    with pytest.raises(ValueError, match="method.*'bogus'"):
        synthesize(circle(20), method="bogus")


@pytest.mark.parametrize("points, message", [
    (circle(3), "the curve needs at least 8 distinct points, got 3 distinct points"),
    (np.full(8, 1 + 1j), "the curve needs at least 8 distinct points, got 1 distinct point"),
])
def test_too_few_points_say_eight_are_needed(points, message):
    # 3 points (or 8 equal ones) used to be told "at least 4 are needed"
    with pytest.raises(CurveError, match=message):
        prepare_target(points)


def test_unknown_method_lists_the_valid_values_in_a_linkage_lab_error():
    message = r"method must be one of 'atlas' \(ours.*\), 'paper' \(.*\); got 'bogus'"
    with pytest.raises(ll.LinkageLabError, match=message):
        synthesize(circle(20), method="bogus")


@pytest.mark.parametrize("seed", ["x", 1.5, -1, True])
def test_a_bad_seed_is_refused_before_any_work(monkeypatch, seed):
    def no_work(*args, **kwargs):
        raise AssertionError("the target was prepared before the seed was checked")

    monkeypatch.setattr(ll.synthesis.pipeline, "prepare_target", no_work)
    with pytest.raises(ll.LinkageLabError, match="seed must be None, a whole number >= 0 or a numpy.random.Generator"):
        synthesize(circle(20), seed=seed)


# --- the real defaults (one test: cached under ~/.cache/linkage_lab after the first build) --------------

def test_synthesize_with_the_default_atlas_and_network(targets):
    points, _ = targets[3]
    result = ll.synthesize(points)
    assert is_crank_rocker(result.placed)
    assert result.rms_error_relative < 1e-3
    assert result.n_starts >= 1


# --- BLAS on one thread for the search ----------------------------------------------------------------

def _blas_threads():
    from threadpoolctl import threadpool_info

    return [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]


def test_the_search_runs_blas_on_one_thread_and_restores_the_callers_setting(run, targets, monkeypatch):
    from threadpoolctl import threadpool_limits

    from linkage_lab.synthesis import pipeline

    seen, search = [], pipeline.search

    def watched(*args, **kwargs):
        seen.append(_blas_threads())
        return search(*args, **kwargs)

    monkeypatch.setattr(pipeline, "search", watched)
    with threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        run(targets[0][0])
        assert _blas_threads() == before
    assert seen and seen[0] and all(threads == 1 for threads in seen[0])   # numpy's BLAS is seen, on one thread
