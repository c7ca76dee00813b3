"""The classroom explorer, headless: set widget values, check what is plotted and read out.

No kernel and no browser: the explorer runs with ``backend="none"`` (artists updated, nothing
rendered) except where a test asks for the PNG path (``backend="image"``, an ``ipywidgets.Image``). Setting a
control's ``value`` triggers the same observer as moving the slider in a browser.
"""

import math
import warnings

import ipywidgets as widgets
import numpy as np
import pytest
from ipywidgets.widgets.widget_link import Link
from matplotlib.figure import Figure

from linkage_lab import FourBar, LinkageError, coupler_curve, fourier_descriptors, grashof_type
from linkage_lab.classroom import explorer as explorer_module
from linkage_lab.classroom.explorer import CONTROL_NAMES, LINKAGE_PRESETS, PARAMETERS, explore
from linkage_lab.core import joint_positions, transmission_angle_range, unassemblable_ranges
from linkage_lab.curves import distances_to_curve, superpose
from linkage_lab.synthesis.dataset import build_dataset
from linkage_lab.synthesis.network import predict_fourbars, train_paper_network


@pytest.fixture
def ex():
    explorer = explore(backend="none")
    yield explorer
    explorer.close()


@pytest.fixture(scope="module")
def small_network():
    """A paper network trained quickly on a small set: good enough to test the overlay."""
    X, Y = build_dataset(1000, cache=False, progress=False)
    return train_paper_network(X, Y, max_iter=100)


def xy(line):
    x, y = line.get_data()
    return np.asarray(x, dtype=float) + 1j * np.asarray(y, dtype=float)


def closed(z):
    return np.append(z, z[:1])


def current_fourbar(explorer):
    v = explorer.values
    return FourBar(*(v[name] for name in PARAMETERS), branch=v["branch"])


# ---------------------------------------------------------------------------- the parts


def test_ui_controls_and_figure(ex):
    assert isinstance(ex.ui, widgets.VBox)
    assert set(ex.controls) == set(CONTROL_NAMES)
    assert all(isinstance(ex.controls[name], widgets.FloatSlider) for name in PARAMETERS)
    assert isinstance(ex.controls["crank_angle"], widgets.IntSlider)
    assert isinstance(ex.controls["branch"], widgets.ToggleButtons)
    assert isinstance(ex.figure, Figure)
    assert set(ex.axes) == {"linkage", "descriptors"}

    def descendants(widget):
        yield widget
        for child in getattr(widget, "children", ()):
            yield from descendants(child)

    inside = list(descendants(ex.ui))
    for widget in [*ex.controls.values(), ex.play, ex.preset_menu, *ex.buttons.values(), ex.image]:
        assert any(widget is w for w in inside), widget


def test_play_is_linked_to_the_crank_angle_in_the_browser(ex):
    link = ex.play_link
    assert isinstance(link, Link)  # jslink: runs in the frontend, no kernel round trip
    assert link.source == (ex.play, "value") and link.target == (ex.controls["crank_angle"], "value")
    assert (ex.play.min, ex.play.max) == (ex.controls["crank_angle"].min, ex.controls["crank_angle"].max)


def test_starts_at_example_1(ex):
    assert ex.values == {**LINKAGE_PRESETS["example 1"].values, "crank_angle": 0}


# ---------------------------------------------------------------------------- plotted data


@pytest.mark.parametrize("values", [
    dict(r1=2.5, r3=3.2, r4=3.1, r5=2.0, theta_c=0.7),
    dict(r1=4.0, r3=2.5, r4=4.5, r5=1.2, theta_c=-1.0, branch=1),
    dict(r1=1.1711, r3=13.8151, r4=13.8736, r5=2.6779, theta_c=-0.8907),
])
def test_plotted_curve_is_the_coupler_curve(ex, values):
    for name, value in values.items():
        ex.controls[name].value = value
    expected = coupler_curve(current_fourbar(ex), n_points=ex.n_points)
    np.testing.assert_allclose(xy(ex.artists["curve"]), closed(expected), atol=1e-12)
    assert ex.fourbar == current_fourbar(ex)


def test_branch_toggle_draws_the_other_assembly(ex):
    before = xy(ex.artists["curve"]).copy()
    ex.controls["branch"].value = 1
    after = xy(ex.artists["curve"])
    np.testing.assert_allclose(after, closed(coupler_curve(FourBar(*ex.fourbar.params, branch=1))), atol=1e-12)
    assert not np.allclose(before, after)


@pytest.mark.parametrize("degrees", [0, 75, 200, 359])
def test_links_and_tracer_at_the_crank_angle(ex, degrees):
    ex.controls["crank_angle"].value = degrees
    pos = joint_positions(ex.fourbar, angles=[math.radians(degrees)])
    A, B, P = pos.A[0], pos.B[0], pos.P[0]
    np.testing.assert_allclose(xy(ex.artists["tracer"]), [P], atol=1e-12)
    np.testing.assert_allclose(xy(ex.artists["crank"]), [0, A], atol=1e-12)
    np.testing.assert_allclose(xy(ex.artists["rocker"]), [ex.fourbar.r1, B], atol=1e-12)
    np.testing.assert_allclose(ex.artists["coupler"].get_xy()[:3], [[A.real, A.imag], [B.real, B.imag],
                                                                   [P.real, P.imag]], atol=1e-12)
    # the tracer is on the plotted curve, at sample k = degrees of the 360 crank angles
    assert np.isclose(xy(ex.artists["curve"])[degrees], P)


def test_crank_angle_moves_links_but_keeps_the_curve(ex):
    curve = xy(ex.artists["curve"]).copy()
    descriptors = ex.descriptors.copy()
    ex.controls["crank_angle"].value = 123
    np.testing.assert_array_equal(xy(ex.artists["curve"]), curve)
    np.testing.assert_array_equal(ex.descriptors, descriptors)


def test_descriptor_bars_are_the_curve_descriptors(ex):
    ex.set(r1=3.4, r5=2.2, theta_c=1.1)
    expected = fourier_descriptors(coupler_curve(ex.fourbar))
    heights = [bar.get_height() for bar in ex.artists["bars"]]
    np.testing.assert_allclose(heights, expected, atol=1e-12)
    assert all(bar.get_visible() for bar in ex.artists["bars"])
    assert ex.artists["descriptor_message"].get_text() == ""
    top = ex.axes["descriptors"].get_ylim()[1]
    assert top >= max(expected.max(), math.pi / 2)


def test_updates_change_artists_in_place(ex):
    artists = {name: id(artist) for name, artist in ex.artists.items() if name not in ("labels", "grid")}
    children = [len(ax.get_children()) for ax in ex.axes.values()]
    figure_children = len(ex.figure.get_children())
    ex.set(r1=6.5, r3=2.0, branch=1, crank_angle=180)
    ex.apply_preset("crunode")
    ex.controls["r4"].value = 0.5
    assert {name: id(artist) for name, artist in ex.artists.items()
            if name not in ("labels", "grid")} == artists
    assert [len(ax.get_children()) for ax in ex.axes.values()] == children
    assert len(ex.figure.get_children()) == figure_children


# ---------------------------------------------------------------------------- readouts


@pytest.mark.parametrize("values, kind", [
    ({}, "crank-rocker"),                                 # example 1
    (dict(r1=0.5), "double-crank"),                       # the ground is the shortest link
    (dict(r1=3, r3=3, r4=2.5, r5=1, theta_c=5), "crank-rocker"),
])
def test_readouts_of_linkages_whose_crank_turns(ex, values, kind):
    ex.set(**values)
    g = grashof_type(ex.fourbar)
    assert g.name == kind
    assert ex.artists["grashof"].get_text().startswith(kind)
    assert ex.artists["crank_rocker"].get_text() == ("yes" if kind == "crank-rocker" else "no")
    low, high = (math.degrees(t) for t in transmission_angle_range(ex.fourbar))
    assert ex.artists["transmission"].get_text() == f"min {low:.1f}°, max {high:.1f}°"
    np.testing.assert_allclose(ex.transmission, transmission_angle_range(ex.fourbar))
    assert ("crank-rocker" in ex.readout) and (f"{low:.1f}°" in ex.readout)
    if kind == "crank-rocker":
        assert ex.artists["message"].get_text() == ""
    else:
        assert f"not a crank-rocker (a {kind})" in ex.artists["message"].get_text()


def test_readouts_of_a_triple_rocker_use_the_positions_that_exist(ex):
    ex.set(r1=6.5)
    assert ex.artists["grashof"].get_text().startswith("triple-rocker (not Grashof")
    assert ex.artists["crank_rocker"].get_text() == "no"
    with pytest.raises(LinkageError):
        transmission_angle_range(ex.fourbar)
    assert ex.artists["transmission"].get_text().endswith("(where it assembles)")


# ---------------------------------------------------------------------------- presets


@pytest.mark.parametrize("name", sorted(LINKAGE_PRESETS))
def test_each_preset_sets_the_sliders_to_its_values(ex, name):
    ex.controls["crank_angle"].value = 40
    ex.preset_menu.value = name                      # as choosing it in the menu does
    preset = LINKAGE_PRESETS[name]
    for parameter, value in zip(PARAMETERS, preset.params):
        assert ex.controls[parameter].value == value, parameter
    assert ex.controls["branch"].value == preset.branch
    assert ex.controls["crank_angle"].value == 40    # a preset keeps the crank where it is
    assert ex.fourbar == FourBar(*preset.params, branch=preset.branch)
    assert ex.preset_menu.value == name
    np.testing.assert_allclose(xy(ex.artists["curve"]), closed(joint_positions(ex.fourbar).P))


def test_moving_a_slider_leaves_the_preset(ex):
    ex.apply_preset("straight line")
    assert ex.preset_menu.value == "straight line"
    ex.controls["r5"].value = 4.0
    assert ex.preset_menu.value == ""
    ex.preset_menu.value = "straight line"           # choosing it again loads it again
    assert ex.controls["r5"].value == 5.0


def test_the_browser_snapping_a_value_to_the_slider_grid_is_not_a_move(ex):
    """Displaying a slider, the browser snaps its value onto the step grid and sends it back
    (2.9587 -> 2.9587000000000003): that must neither recompute nor leave the preset."""
    ex.apply_preset("example 1")
    positions = ex.positions
    ex.controls["r1"].value = 2.9587000000000003
    ex.controls["theta_c"].value = 3.3771 - 4e-16
    assert ex.positions is positions and ex.preset_menu.value == "example 1"
    ex.controls["r1"].value = 2.9588                 # one step of the slider is a move
    assert ex.positions is not positions and ex.preset_menu.value == ""


def test_slider_grid_holds_the_four_decimal_presets(ex):
    for name in PARAMETERS:
        control = ex.controls[name]
        assert control.step == 0.0001
        for preset in LINKAGE_PRESETS.values():
            value = dict(zip(PARAMETERS, preset.params))[name]
            k = (value - control.min) / control.step
            assert abs(k - round(k)) < 1e-6, (name, value)
            assert control.min <= value <= control.max


def test_paper_examples_are_the_published_numbers():
    assert LINKAGE_PRESETS["example 1"].params == (2.9587, 3.4723, 3.5771, 3.3454, 3.3771)
    assert LINKAGE_PRESETS["example 2"].params == (3, 3, 2.5, 1, 5)
    assert LINKAGE_PRESETS["example 3"].params == (1.1711, 13.8151, 13.8736, 2.6779, -0.8907)


def test_classic_shapes_are_what_they_say(ex):
    from linkage_lab import turning_number

    # Hoeken: for half the crank turn P runs along a line, within 0.15% of the curve's width
    ex.apply_preset("straight line")
    curve = coupler_curve(ex.fourbar, n_points=720)
    flat = curve[np.argsort(curve.imag)[:360]]
    line = np.polyfit(flat.real, flat.imag, 1)
    assert np.ptp(flat.real) > 0.9 * np.ptp(curve.real)
    assert np.max(np.abs(np.polyval(line, flat.real) - flat.imag)) < 1.5e-3 * np.ptp(curve.real)
    # the cusp: still a simple curve, but the tracer (nearly) stops there
    ex.apply_preset("cusp")
    curve = coupler_curve(ex.fourbar, n_points=3600)
    speed = np.abs(np.diff(closed(curve)))
    assert turning_number(curve) in (-1, 1)
    assert speed.min() < 2e-3 * speed.mean()
    # the crunode: a loop, so the curve crosses itself and has no descriptors
    ex.apply_preset("crunode")
    assert turning_number(coupler_curve(ex.fourbar)) == 0
    assert ex.descriptors is None and "crosses itself" in ex.artists["descriptor_message"].get_text()
    for name in ("straight line", "cusp", "crunode"):
        assert grashof_type(FourBar(*LINKAGE_PRESETS[name].params)).is_crank_rocker


def test_random_crank_rocker_is_seeded_and_reproducible():
    first, second = explore(seed=7, backend="none"), explore(seed=7, backend="none")
    other = explore(seed=8, backend="none")
    try:
        def draws(explorer, n=3):
            out = []
            for _ in range(n):
                explorer.buttons["random"].click()
                out.append(tuple(explorer.controls[p].value for p in PARAMETERS))
            return out

        a, b, c = draws(first), draws(second), draws(other)
        assert a == b
        assert len(set(a)) == 3                       # each press draws a new linkage
        assert a != c
        for params in a:
            assert grashof_type(FourBar(*params)).is_crank_rocker
            assert all(1 <= x <= 5 for x in params[:4])
        assert "no. 3 (seed 7)" in first.status.value
    finally:
        for explorer in (first, second, other):
            explorer.close()


def test_reset_returns_to_the_start():
    ex = explore("cusp", crank_angle=30, branch=1, backend="none")
    start = ex.values
    ex.set(r1=4, r3=2, crank_angle=200, branch=-1)
    ex.buttons["reset"].click()
    assert ex.values == start
    assert ex.values["branch"] == 1 and ex.values["crank_angle"] == 30
    ex.close()


def test_unknown_names_are_refused(ex):
    with pytest.raises(LinkageError, match="unknown preset"):
        ex.apply_preset("nonsense")
    with pytest.raises(LinkageError, match="unknown control"):
        ex.set(r2=2)
    with pytest.raises(LinkageError, match="unknown preset"):
        explore("nonsense", backend="none")
    with pytest.raises(LinkageError):
        explore((1, 2, 3), backend="none")
    with pytest.raises(LinkageError, match="backend"):
        explore(backend="svg")


# ---------------------------------------------------------------------------- refused values


def picture(explorer):
    """What the figure shows of the linkage: the coupler curve and the readouts."""
    return xy(explorer.artists["curve"]).tolist(), explorer.readout


@pytest.mark.parametrize("name", ["r1", "r3", "r4", "r5", "theta_c"])
def test_a_slider_set_to_nan_is_refused_and_keeps_its_value(ex, name):
    # the slider used to keep the NaN, and every later change raised the same error
    before, shown = ex.values, picture(ex)
    with pytest.raises(LinkageError, match=rf"the control {name} takes a finite number.*got nan; "
                                           rf"it stays at {before[name]!r}"):
        ex.controls[name].value = float("nan")
    assert ex.values == before and picture(ex) == shown
    other = "r4" if name != "r4" else "r3"
    ex.controls[other].value = 2.0                 # later changes work
    assert ex.fourbar == current_fourbar(ex) and getattr(ex.fourbar, other) == 2.0


@pytest.mark.parametrize("values", [dict(r1=float("nan"), r3=2), dict(r3=2, r1=float("nan")),
                                    dict(r3=2, branch=0), dict(crank_angle=90, theta_c="abc"),
                                    dict(r4=1.5, r5=float("inf"))])
def test_set_is_all_or_nothing(ex, values):
    # set(r1=nan, r3=2) used to change r3 before refusing r1
    before, shown = ex.values, picture(ex)
    with pytest.raises(LinkageError, match="the control"):
        ex.set(**values)
    assert ex.values == before and picture(ex) == shown


@pytest.mark.parametrize("values, words", [
    (dict(branch=0), ["the control branch takes -1 (the paper's Eq. 5) or +1, got 0"]),
    (dict(branch=True), ["the control branch takes -1", "got True (a bool)"]),
    (dict(r3="abc"), ["the control r3 takes a finite number (crank lengths; the slider runs from 0.1 to 15",
                      "got 'abc' (a str)"]),
    (dict(theta_c=None), ["the control theta_c takes a finite number (radians", "got None"]),
    (dict(crank_angle="90"), ["the control crank_angle takes a finite number (degrees; the slider runs from 0 to 359",
                              "got '90' (a str)"]),
])
def test_a_refused_value_names_the_control_and_what_it_takes(ex, values, words):
    # set(branch=0) raised traitlets' "Invalid selection", set(r3='abc') a bare ValueError
    with pytest.raises(LinkageError) as info:
        ex.set(**values)
    for word in words:
        assert word in str(info.value)
    with pytest.raises(LinkageError) as info:
        explore(backend="none", **values)
    assert words[0] in str(info.value)


def test_values_a_slider_clips_are_still_accepted(ex):
    ex.set(r1=100, theta_c=-50, crank_angle=500, branch=1.0)
    assert ex.values["r1"] == 15.0 and ex.values["theta_c"] == ex.controls["theta_c"].min
    assert ex.values["crank_angle"] == 359 and ex.values["branch"] == 1
    ex.set(r3=np.float32(2.5), crank_angle=np.int64(45))
    assert ex.values["r3"] == 2.5 and ex.values["crank_angle"] == 45


# ---------------------------------------------------------------------------- failing settings


def test_unassemblable_setting_shows_the_part_that_exists(ex):
    ex.controls["r1"].value = 6.5                  # example 1 with a long ground: a triple-rocker
    fb = ex.fourbar
    ranges = unassemblable_ranges(fb)
    assert ranges, "the setting should not assemble everywhere"
    message = ex.artists["message"].get_text()
    for a, b in ranges:
        assert f"{math.degrees(a):.0f}° to {math.degrees(b):.0f}°" in message
    assert message.startswith("cannot be assembled for crank angles")
    curve = xy(ex.artists["curve"])
    expected = joint_positions(fb).P
    np.testing.assert_array_equal(np.isnan(curve[:-1]), np.isnan(expected))
    np.testing.assert_allclose(curve[:-1][~np.isnan(expected)], expected[~np.isnan(expected)])
    assert np.isnan(curve).any() and np.isfinite(curve).any()
    assert ex.descriptors is None
    assert "incomplete" in ex.artists["descriptor_message"].get_text()
    assert not any(bar.get_visible() for bar in ex.artists["bars"])
    assert ex.unassemblable == ranges


def test_crank_angle_where_it_cannot_close(ex):
    ex.set(r1=6.5, crank_angle=180)
    assert not ex.artists["rocker"].get_visible() and not ex.artists["tracer"].get_visible()
    assert ex.artists["pose_message"].get_text() == "no position at crank angle 180°"
    A = joint_positions(ex.fourbar, angles=[math.pi]).A[0]
    np.testing.assert_allclose(xy(ex.artists["crank"]), [0, A], atol=1e-12)
    ex.controls["crank_angle"].value = 0
    assert ex.artists["tracer"].get_visible() and ex.artists["pose_message"].get_text() == ""


def test_a_linkage_that_never_closes(ex):
    ex.set(r1=10.0, r3=0.5, r4=0.5)
    assert ex.artists["message"].get_text().startswith("cannot be assembled at any crank angle")
    assert np.isnan(xy(ex.artists["curve"])).all()
    assert ex.transmission is None
    assert ex.artists["transmission"].get_text() == "no position exists"
    ex.figure.canvas.draw()                          # and it still draws


def test_rocker_crank_is_labelled_not_a_crank_rocker(ex):
    ex.apply_preset("example 2")
    ex.controls["r4"].value = 0.8
    assert ex.grashof.name == "rocker-crank"
    assert "not a crank-rocker (a rocker-crank)" in ex.artists["message"].get_text()
    assert ex.artists["crank_rocker"].get_text() == "no"


def test_non_simple_curve_shows_a_message_not_bars(ex):
    ex.apply_preset("crunode")
    assert ex.descriptors is None
    assert not any(bar.get_visible() for bar in ex.artists["bars"])
    assert "turning number 0" in ex.artists["descriptor_message"].get_text()
    ex.figure.canvas.draw()
    ex.apply_preset("example 1")                     # and back
    assert ex.descriptors is not None and ex.artists["descriptor_message"].get_text() == ""


def test_extreme_slider_values_never_raise(ex):
    low, high = ex.controls["r1"].min, ex.controls["r1"].max
    for name in ("r1", "r3", "r4", "r5"):
        for value in (low, high):
            ex.controls[name].value = value
            ex.figure.canvas.draw()
    ex.set(theta_c=ex.controls["theta_c"].min, branch=1)
    ex.figure.canvas.draw()


# ---------------------------------------------------------------------------- the network


def test_ask_the_network_overlays_its_proposal(small_network):
    ex = explore("example 2", network=small_network, backend="none")
    proposal = ex.ask_network()
    expected = FourBar.from_params(predict_fourbars(small_network, ex.descriptors[None, :])[0])
    assert proposal == expected == ex.proposal
    text = ex.artists["proposal_text"].get_text()
    for name in ("r1", "r3", "r4", "r5"):
        assert f"{name} = {getattr(proposal, name):.4f}" in text
    assert f"θc = {proposal.theta_c:.4f}" in text
    plotted = xy(ex.artists["proposal_curve"])
    target = coupler_curve(ex.fourbar)
    if "cannot be assembled" in text:
        assert np.isnan(plotted).all()
    else:
        own = joint_positions(proposal).P
        candidates = [superpose(own, target, mirror=m) for m in (False, True)]
        gaps = [np.sqrt(np.mean(distances_to_curve(c, target) ** 2)) for c in candidates]
        best = candidates[int(np.argmin(gaps))]
        np.testing.assert_allclose(plotted, closed(best), atol=1e-9)
        assert ("mirror image" in text) == (int(np.argmin(gaps)) == 1)
    # a new curve forgets the old answer
    ex.controls["r5"].value = 1.5
    assert ex.proposal is None and np.isnan(xy(ex.artists["proposal_curve"])).all()
    assert ex.artists["proposal_text"].get_text() == ""
    # but turning the crank does not
    ex.ask_network()
    ex.controls["crank_angle"].value = 90
    assert ex.proposal is not None
    ex.close()


def test_ask_button_uses_the_injected_network(small_network):
    ex = explore(network=small_network, backend="none")
    ex.buttons["ask"].click()
    assert ex.proposal is not None and ex.network is small_network
    ex.close()


class _Refuses:
    def predict(self, X):
        raise AssertionError("the network must not be asked")


def test_no_descriptors_no_question(ex):
    ex._network = _Refuses()
    ex.apply_preset("crunode")
    assert ex.ask_network() is None
    assert "needs a simple closed curve" in ex.artists["proposal_text"].get_text()
    assert "simple closed curve" in ex.status.value


def test_the_default_network_is_built_lazily_and_kept(monkeypatch, small_network):
    calls = []

    def fake_paper_network():
        calls.append(1)
        return small_network

    monkeypatch.setattr(explorer_module, "_SHARED_NETWORK", None)
    monkeypatch.setattr("linkage_lab.synthesis.network.paper_network", fake_paper_network)
    ex = explore(backend="none")
    other = explore(backend="none")
    assert calls == []                               # building the explorer does not train anything
    ex.ask_network()
    ex.ask_network()
    other.ask_network()
    assert calls == [1]                              # built once, then kept in memory
    ex.close()
    other.close()


# ---------------------------------------------------------------------------- rendering


def test_image_backend_puts_a_png_into_the_image_widget():
    ex = explore(backend="image")
    try:
        first = bytes(ex.image.value)
        assert ex.image.format == "png" and first.startswith(b"\x89PNG")
        ex.controls["crank_angle"].value = 90
        second = bytes(ex.image.value)
        assert second != first
    finally:
        ex.close()


def test_the_old_name_of_the_image_backend_still_works_with_a_warning():
    with pytest.warns(DeprecationWarning, match="'inline' is now called 'image'"):
        ex = explore(backend="inline")
    assert ex.backend == "image" and bytes(ex.image.value).startswith(b"\x89PNG")
    ex.close()


def pixels(canvas):
    return np.asarray(canvas.buffer_rgba())[..., :3].astype(int)


@pytest.mark.parametrize("change", [{}, {"r1": 2.5}, {"crank_angle": 120}, {"r4": 0.8, "crank_angle": 200},
                                    {"r1": 6.3}, {"r5": 0.8, "r1": 1.16, "r3": 2.65, "r4": 2.63, "theta_c": 5.64}])
def test_blitting_shows_what_a_full_draw_shows(ex, change):
    """ExplorerFigure.draw (blitting only what changed) gives the picture a full draw gives."""
    canvas = ex.figure.canvas
    ex.view.draw()                                   # the start, then the change
    ex.set(**change)
    ex.view.draw()
    blitted = pixels(canvas)
    canvas.draw()
    full = pixels(canvas)
    assert (full < 128).any()
    differ = np.abs(blitted - full).max(axis=-1) > 32
    assert differ.sum() <= 25                        # of 460,000: the same but where a line meets a frame


def test_the_view_is_drawn_again_after_the_canvas_changes_size(ex):
    ex.view.draw()
    ex.figure.set_dpi(100)
    ex.set(r1=2.5)
    ex.view.draw()
    blitted = pixels(ex.figure.canvas)
    ex.figure.canvas.draw()
    assert blitted.shape == pixels(ex.figure.canvas).shape == (460, 1000, 3)
    assert (np.abs(blitted - pixels(ex.figure.canvas)).max(axis=-1) > 32).sum() <= 30


def test_draws_after_every_change(ex):
    """Each slider move is followed by a draw, full or blitted (the time it takes: benchmarks/bench_explorer.py)."""
    ex.figure.canvas.draw()
    for k in range(5):
        ex.controls["r1"].value = 2.5 + 0.05 * k
        ex.figure.canvas.draw()
        ex.view.draw()
        assert ex.fourbar.r1 == pytest.approx(2.5 + 0.05 * k)
        np.testing.assert_allclose(xy(ex.artists["curve"])[:-1], joint_positions(ex.fourbar).P)


def test_a_huge_length_is_clipped_by_its_slider_with_a_word_and_no_numpy_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ex = explore(backend="none", r1=1e308)
        assert ex.values["r1"] == 15.0 and "clipped: r1 1e+308 to 15" in ex.status.value
        ex.set(r1=2.5)
        ex.set(r5=1e300, crank_angle=720)
        assert ex.values["r5"] == 15.0 and ex.values["crank_angle"] == 359
        assert "r5 1e+300 to 15, crank_angle 720 to 359" in ex.status.value
        ex.close()


@pytest.mark.parametrize("seed", [-1, 2.5, "a"])
def test_a_seed_for_the_random_series_is_checked_when_the_explorer_is_made(seed):
    with pytest.raises(LinkageError, match="^seed must be"):
        explore(seed=seed, backend="none")


def test_the_fine_mode_narrows_the_sliders_around_their_values_and_follows_them():
    from linkage_lab.classroom.explorer_controls import FINE_HALF_WIDTH

    ex = explore("example 1", backend="none")
    r1 = ex.controls["r1"]
    assert (r1.min, r1.max) == (0.1, 15.0)
    ex.fine.toggle.value = True
    assert r1.max - r1.min == 2 * FINE_HALF_WIDTH and r1.min < r1.value < r1.max and r1.value == 2.9587
    r1.value = r1.max                                      # dragged to the end of its window: it moves on
    assert r1.min < r1.value < r1.max and r1.value == 3.4587
    ex.set(r1=6.3)                                         # a value from code, far away: the window follows
    assert r1.value == 6.3 and r1.min < 6.3 < r1.max
    ex.fine.toggle.value = False
    assert (r1.min, r1.max) == (0.1, 15.0) and r1.value == 6.3
    ex.close()


def test_projector_mode_and_a_widened_slider():
    ex = explore("example 1", backend="none", projector=True)
    assert ex.view.fontsize == 15 and ex.figure.get_size_inches()[1] > 5
    ex.set(widen=True, r3=20.0)
    assert ex.values["r3"] == 20.0 and ex.controls["r3"].max == 20 and "clipped" not in ex.status.value
    ex.close()


def test_projector_mode_enlarges_the_widgets_and_their_widths():
    from linkage_lab.classroom.sizing import PROJECTOR_CLASS

    big, plain = explore(backend="none", projector=True), explore(backend="none")
    assert PROJECTOR_CLASS in big.ui._dom_classes and PROJECTOR_CLASS not in plain.ui._dom_classes
    assert "<style>" in big.ui.children[0].value and big.probe is None is plain.probe
    assert (plain.controls["r1"].layout.width, big.controls["r1"].layout.width) == ("340px", "471px")
    assert (plain.controls["r1"].style.description_width, big.controls["r1"].style.description_width) == (
        "96px", "133px")
    big.close()
    plain.close()
