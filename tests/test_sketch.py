"""The drawing pad without a browser: mouse events fed to the canvas, and the state behind it.

A stroke drawn with matplotlib MouseEvents must give exactly what ``synthesize`` gives on the
same points; bad strokes get a message and lose nothing; undo, clear, the mode switch, the
save buttons and "send to explorer" do what they say.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from matplotlib.backend_bases import LocationEvent, MouseEvent

import linkage_lab as ll
from linkage_lab.classroom.sketch import (
    LINKAGE_FILE,
    MIN_STROKE_POINTS,
    PAD_LIMITS,
    POINTS_FILE,
    SketchState,
    sketch,
    stroke_to_csv,
)
from linkage_lab.core import PlacedFourBar, joint_positions

#: An ellipse-like stroke of 41 points, as a hand would draw it (pad units).
_T = np.linspace(0, 2 * np.pi, 42)[:-1]
ELLIPSE = 5 + 3 * np.cos(_T) + 1j * (5 + 2 * np.sin(_T)) + 0.3 * np.sin(3 * _T)
#: An open arc of 30 points: its ends are far apart.
ARC = 5 + 3 * np.exp(1j * np.linspace(0.2, 3.0, 30))

_RESULTS = {}


def real_synthesize(points, **kwargs):
    """``ll.synthesize`` itself, remembered by its arguments (so that tests can share a synthesis)."""
    key = (np.asarray(points).tobytes(), tuple(sorted(kwargs.items())))
    if key not in _RESULTS:
        _RESULTS[key] = ll.synthesize(points, **kwargs)
    return _RESULTS[key]


class Counting:
    """A synthesize that counts its calls and passes them on to :func:`real_synthesize`."""

    def __init__(self):
        self.calls = []

    def __call__(self, points, **kwargs):
        self.calls.append((np.asarray(points).copy(), kwargs))
        return real_synthesize(points, **kwargs)


def without_timings(result):
    d = result.to_dict()
    d.pop("timings_s")
    return d


def fire(pad, name, x, y, button=1):
    """Send the pad's canvas a MouseEvent at data point (x, y), as a browser's mouse would."""
    canvas = pad.view.figure.canvas
    px, py = pad.view.ax.transData.transform((x, y))
    event = MouseEvent(name, canvas, px, py, button=button)
    canvas.callbacks.process(name, event)
    return event


def draw(pad, points):
    """Press at the first point, move through the others, release at the last.

    Returns the points the events carried (``xdata + 1j * ydata``: the given points to within
    the rounding of data -> pixels -> data), without the release's repeat of the last one.
    """
    z = np.asarray(points, dtype=complex)
    events = [fire(pad, "button_press_event", z[0].real, z[0].imag)]
    events += [fire(pad, "motion_notify_event", p.real, p.imag, button=None) for p in z[1:]]
    fire(pad, "button_release_event", z[-1].real, z[-1].imag)
    return np.array([complex(e.xdata, e.ydata) for e in events])


@pytest.fixture
def pad():
    counting = Counting()
    pad = sketch(backend="none", synthesize=counting)
    pad.calls = counting.calls
    yield pad
    pad.close()


def test_a_stroke_drawn_with_the_mouse_is_synthesised_as_synthesize_does(pad):
    carried = draw(pad, ELLIPSE)
    np.testing.assert_allclose(carried, ELLIPSE, rtol=1e-14)
    stroke = pad.state.current
    np.testing.assert_array_equal(stroke.points, carried)       # every move became a point, in order
    assert len(pad.calls) == 1
    expected = ll.synthesize(carried)                            # independent of the memo
    assert without_timings(pad.state.result) == without_timings(expected)
    # what is shown: the stroke, the linkage's coupler curve, the error and the time
    a = pad.view.artists
    np.testing.assert_array_equal(a["stroke"].get_xydata(), np.column_stack([carried.real, carried.imag]))
    curve = joint_positions(expected.placed, n_points=360).P
    np.testing.assert_allclose(a["linkage"]["curve"].get_xydata()[:-1], np.column_stack([curve.real, curve.imag]))
    assert a["linkage"]["curve"].get_visible() and a["linkage"]["crank"].get_visible()
    relative = f"{expected.rms_error_relative:.2%}"
    assert f"RMS error {relative}" in pad.state.message
    assert f"RMS error {relative}" in a["message"].get_text().replace("\n", " ")
    assert f"RMS error {relative}" in pad.status.value and " s" in pad.status.value
    assert f"r3 {expected.placed.r3:.3f}" in pad.linkage_line.value
    assert pad.state.problem is False


def test_the_crank_slider_moves_the_links_to_that_angle(pad):
    draw(pad, ELLIPSE)
    pad.crank.value = 75
    here = joint_positions(pad.state.result.placed, angles=[np.radians(75)])
    tracer = pad.view.artists["linkage"]["tracer"].get_xydata()[0]
    np.testing.assert_allclose(tracer, [here.P[0].real, here.P[0].imag])


def test_the_view_stays_on_the_pad_and_zooms_out_to_the_whole_linkage_only_when_asked(pad):
    draw(pad, ELLIPSE)
    cycle = joint_positions(pad.state.result.placed)
    every = np.concatenate([[cycle.O2, cycle.O4], cycle.A, cycle.B, cycle.P])
    assert pad.view.ax.get_xlim() == PAD_LIMITS and pad.view.ax.get_ylim() == PAD_LIMITS   # the stroke's scale
    assert pad.view.beyond and "zoom out to all of the linkage" in pad.status.value
    pad.whole.value = True
    (x0, x1), (y0, y1) = pad.view.ax.get_xlim(), pad.view.ax.get_ylim()
    assert x0 <= every.real.min() and every.real.max() <= x1 and y0 <= every.imag.min() and every.imag.max() <= y1
    assert x0 <= PAD_LIMITS[0] and x1 >= PAD_LIMITS[1]
    pad.whole.value = False
    assert pad.view.ax.get_xlim() == PAD_LIMITS
    pad.whole.value = True
    pad.buttons["clear"].click()
    assert pad.view.ax.get_xlim() == PAD_LIMITS and pad.view.ax.get_ylim() == PAD_LIMITS


def test_a_mode_switch_or_an_undo_never_moves_the_pad_under_the_next_stroke():
    from linkage_lab.classroom.backend import new_figure
    from linkage_lab.classroom.sketch_figure import SketchFigure

    state = SketchState(synthesize=real_synthesize)
    view = SketchFigure(new_figure("none", (5.6, 5.4), 90))
    state.add_stroke(ELLIPSE)
    state.press(1.0, 1.0)                          # a stroke begun, not finished
    state.move(2.0, 1.5)
    view.show(state)
    limits = [(view.ax.get_xlim(), view.ax.get_ylim())]
    state.release()
    for step in (lambda: None, lambda: state.set_mode("partial"), lambda: state.add_stroke(ARC),
                 lambda: state.set_mode("closed"), state.undo, lambda: state.set_mode("partial"), state.undo):
        step()
        view.show(state)
        limits.append((view.ax.get_xlim(), view.ax.get_ylim()))
    assert limits == [(PAD_LIMITS, PAD_LIMITS)] * len(limits)


def test_an_open_stroke_in_partial_mode_keeps_its_width_on_the_pad():
    from linkage_lab.classroom.backend import new_figure
    from linkage_lab.classroom.sketch_figure import SketchFigure

    state = SketchState(mode="partial", synthesize=real_synthesize)
    view = SketchFigure(new_figure("none", (5.6, 5.4), 90))
    state.add_stroke(ARC)
    view.show(state)
    view.figure.canvas.draw()
    x = view.ax.transData.transform(np.column_stack([ARC.real, ARC.imag]))[:, 0]
    assert np.ptp(x) >= view.ax.bbox.width / 3 and state.result is not None


@pytest.mark.parametrize("stroke, expected", [
    ([5 + 5j, 5 + 5j], "a single dot is not a curve"),                     # press and release on one spot
    ([5 + 5j], "a single dot is not a curve"),
    (5 + 5j + np.arange(MIN_STROKE_POINTS - 1) * 0.1, f"only {MIN_STROKE_POINTS - 1} points"),
    ([5 + 5j, 5.1 + 5j, 5.1 + 5j, 5.1 + 5j, 5.2 + 5j], "only 3 points"),     # repeats count once
])
def test_a_dot_or_a_few_points_get_a_message_and_nothing_is_lost(pad, stroke, expected):
    draw(pad, ELLIPSE)
    before_result, before_message = pad.state.result, pad.state.message
    before_curve = pad.view.artists["linkage"]["curve"].get_xydata().copy()
    draw(pad, stroke)
    assert expected in pad.state.message and pad.state.problem
    assert expected in pad.status.value and expected in pad.view.artists["message"].get_text().replace("\n", " ")
    assert len(pad.state.strokes) == 1 and pad.state.result is before_result     # the ellipse is kept
    assert len(pad.calls) == 1                                                  # nothing synthesised
    np.testing.assert_array_equal(pad.view.artists["linkage"]["curve"].get_xydata(), before_curve)
    assert np.isnan(pad.view.artists["drawing"].get_xydata()).all()          # no stroke left half-drawn
    assert before_message != pad.state.message


def test_an_open_stroke_in_closed_mode_suggests_partial_and_the_switch_synthesises_it(pad):
    arc = draw(pad, ARC)
    assert pad.state.result is None and pad.state.problem
    assert "partial" in pad.state.message and "far apart" in pad.state.message
    assert pad.calls == []                         # not synthesised as a closed curve
    assert not pad.view.artists["linkage"]["curve"].get_visible()
    np.testing.assert_array_equal(pad.state.current.points, arc)   # the stroke is kept, for the switch

    pad.mode.value = "partial"                     # the toggle
    assert pad.state.mode == "partial" and len(pad.calls) == 1
    assert pad.calls[0][1] == {"mode": "partial"}
    result = pad.state.result
    assert without_timings(result) == without_timings(ll.synthesize(arc, mode="partial"))
    assert result.crank_interval is not None and "open path" in pad.state.message
    traced = pad.view.artists["traced"].get_xydata()
    expected = result.placed.coupler_curve(angles=np.linspace(*result.crank_interval, 200))
    np.testing.assert_allclose(traced, np.column_stack([expected.real, expected.imag]))

    pad.set_mode("closed")                         # back: the message again, nothing recomputed
    assert pad.mode.value == "closed" and pad.state.result is None and "partial" in pad.state.message
    pad.set_mode("partial")
    assert pad.state.result is result and len(pad.calls) == 1


def test_a_curve_synthesize_refuses_gets_its_message_not_a_traceback(pad):
    pad.set_mode("partial")
    back_and_forth = np.concatenate([ARC, ARC[-2::-1]])           # traced out and back: doubles back
    outcome = pad.add_stroke(back_and_forth)
    assert outcome.result is None and pad.state.problem
    assert pad.state.message.startswith("cannot synthesise this stroke: ") and "doubles back" in pad.state.message
    with pytest.raises(ll.CurveError) as error:
        ll.synthesize(back_and_forth, mode="partial")
    assert str(error.value) in pad.state.message


def test_undo_brings_back_the_stroke_before_and_clear_empties_the_pad(pad):
    ellipse = draw(pad, ELLIPSE)
    ellipse_result, ellipse_message = pad.state.result, pad.state.message
    draw(pad, ARC)                                  # kept, not synthesised (closed mode)
    assert len(pad.state.strokes) == 2 and pad.state.result is None
    old = pad.view.artists["old_strokes"].get_xydata()
    np.testing.assert_array_equal(old[:-1], np.column_stack([ellipse.real, ellipse.imag]))   # drawn light grey

    pad.buttons["undo"].click()
    assert len(pad.state.strokes) == 1 and pad.state.result is ellipse_result
    assert pad.state.message == ellipse_message and len(pad.calls) == 1
    assert pad.view.artists["linkage"]["curve"].get_visible()

    pad.buttons["clear"].click()
    assert pad.state.strokes == [] and pad.state.result is None and pad.linkage_line.value == ""
    assert not pad.view.artists["linkage"]["curve"].get_visible()
    assert np.isnan(pad.view.artists["stroke"].get_xydata()).all()
    pad.buttons["undo"].click()
    assert pad.state.message == "nothing to undo" and pad.state.problem


def test_events_off_the_pad_or_of_other_buttons_draw_nothing(pad):
    canvas = pad.view.figure.canvas
    canvas.callbacks.process("button_press_event", MouseEvent("button_press_event", canvas, 2, 2, button=1))
    assert pad.state.drawing is None                               # pressed beside the axes
    fire(pad, "button_press_event", 5, 5, button=3)                # the right button
    fire(pad, "motion_notify_event", 6, 6, button=None)            # moving without a press
    assert pad.state.drawing is None and pad.state.strokes == []
    # a stroke that leaves the axes is finished there
    events = [fire(pad, "button_press_event", ELLIPSE[0].real, ELLIPSE[0].imag)]
    events += [fire(pad, "motion_notify_event", p.real, p.imag, button=None) for p in ELLIPSE[1:]]
    canvas.callbacks.process("axes_leave_event", LocationEvent("axes_leave_event", canvas, 2, 2))
    assert pad.state.drawing is None
    np.testing.assert_array_equal(pad.state.current.points, [complex(e.xdata, e.ydata) for e in events])
    assert pad.state.result is not None


def test_save_buttons_write_the_points_and_the_linkage(pad, tmp_path, monkeypatch):
    pad.buttons["save_points"].click()
    assert "no stroke to save yet" in pad.state.message and pad.state.problem
    ellipse = draw(pad, ELLIPSE)
    monkeypatch.chdir(tmp_path)
    pad.buttons["save_points"].click()                             # the default names, in the cwd
    pad.buttons["save_linkage"].click()
    assert str(tmp_path / LINKAGE_FILE) in pad.state.message
    np.testing.assert_array_equal(ll.load_curve_csv(tmp_path / POINTS_FILE), ellipse)     # exactly
    saved = json.loads((tmp_path / LINKAGE_FILE).read_text())
    assert saved["placed"] == pad.state.result.placed.to_dict()
    assert PlacedFourBar.from_dict(saved["placed"]) == pad.state.result.placed
    assert saved["mode"] == "closed"
    assert saved["errors"]["rms_point_error_relative"] == pad.state.result.rms_error_relative

    pad.points_file.value = str(tmp_path / "mine.csv")             # a name typed in the box
    pad.buttons["save_points"].click()
    assert (tmp_path / "mine.csv").read_text() == stroke_to_csv(ellipse)
    pad.linkage_file.value = str(tmp_path / "no such folder" / "x.json")
    pad.buttons["save_linkage"].click()
    assert pad.state.message.startswith("cannot write ") and pad.state.problem
    assert len(pad.state.strokes) == 1 and pad.state.result is not None    # nothing lost


def test_save_linkage_without_a_result_says_so(tmp_path):
    state = SketchState(synthesize=Counting())
    state.add_stroke(ARC)                                          # open, closed mode: no result
    assert state.save_linkage(tmp_path / "x.json") is None
    assert "no linkage to save yet" in state.message and not (tmp_path / "x.json").exists()


def test_send_to_explorer_opens_it_with_the_linkage_and_later_moves_its_sliders(pad):
    assert pad.send_to_explorer() is None and "no linkage to send yet" in pad.state.message
    draw(pad, ELLIPSE)
    explorer = pad.send_to_explorer()
    assert pad.explorer_box.children == (explorer.ui,)
    fourbar = pad.state.result.fourbar
    shown = explorer.fourbar
    np.testing.assert_array_equal(shown.params[:4], fourbar.params[:4])
    assert shown.branch == fourbar.branch and explorer.values["crank_angle"] == 0
    assert -np.pi <= shown.theta_c <= np.pi and np.isclose(np.exp(1j * shown.theta_c), np.exp(1j * fourbar.theta_c))
    np.testing.assert_allclose(ll.coupler_curve(shown), ll.coupler_curve(fourbar), atol=1e-12)   # the same linkage
    assert "in the explorer, shown in place of the pad" in pad.state.message and "clipped" not in pad.state.message
    assert pad.ui.children == (pad.explorer_view,)                 # where the pad was
    pad.buttons["back"].click()
    assert pad.ui.children == (pad.pad_box,)
    explorer.controls["r1"].value = fourbar.r1 + 0.5               # the class tweaks it ...
    assert pad.send_to_explorer() is explorer                      # ... and sends it again: the same explorer
    assert explorer.fourbar == shown


def test_send_to_explorer_widens_a_slider_rather_than_clip_a_length():
    long_links = ll.FourBar(3, 20, 18, 2, 7.0)                    # r3, r4 beyond the sliders' 15; theta_c > 2 pi
    ellipse = real_synthesize(ELLIPSE, mode="closed")
    found = dataclasses.replace(ellipse, fourbar=long_links, placed=long_links.moved())
    pad = sketch(backend="none", synthesize=lambda points, **kwargs: found)
    pad.add_stroke(ELLIPSE)
    explorer = pad.send_to_explorer()
    assert "clipped" not in pad.state.message and "clipped" not in explorer.status.value
    assert explorer.values["r3"] == 20 and explorer.values["r4"] == 18 and explorer.controls["r3"].max == 20
    assert explorer.values["r1"] == 3 and np.isclose(explorer.values["theta_c"], 7.0 - 2 * np.pi)
    np.testing.assert_allclose(ll.coupler_curve(explorer.fourbar), ll.coupler_curve(long_links), atol=1e-9)
    pad.close()


def test_hiding_the_linkage_for_the_class_to_guess(pad):
    pad.reveal.value = False
    draw(pad, ELLIPSE)
    assert pad.state.result is not None
    assert not pad.view.artists["linkage"]["curve"].get_visible()
    assert "hidden" in pad.linkage_line.value and "RMS error" in pad.state.message
    pad.reveal.value = True
    assert pad.view.artists["linkage"]["curve"].get_visible() and "r3 " in pad.linkage_line.value


def test_synthesis_options_are_passed_on():
    calls = []

    def refusing(points, **kwargs):
        calls.append(kwargs)
        raise ll.LinkageLabError("refused on purpose")

    state = SketchState(synthesize=refusing, seed=3)
    assert state.add_stroke(ELLIPSE).message == "cannot synthesise this stroke: refused on purpose"
    assert calls == [{"mode": "closed", "seed": 3}]


def test_bad_arguments_are_refused():
    with pytest.raises(ll.LinkageLabError, match="mode must be one of 'closed', 'partial'"):
        SketchState(mode="open")
    with pytest.raises(ll.LinkageLabError, match="backend must be"):
        sketch(backend="tk")
    state = SketchState(synthesize=Counting())
    with pytest.raises(ll.LinkageLabError, match="mode must be"):
        state.set_mode(None)
    assert state.mode == "closed"


def test_without_ipympl_the_pad_is_a_picture_that_says_so():
    pad = sketch(backend="image", synthesize=Counting())
    assert pad.image.value[:4] == b"\x89PNG"
    assert "ipympl is not installed" in pad.state.message and "add_stroke" in pad.state.message
    pad.close()


def test_the_ipympl_pad_leaves_pyplots_backend_as_it_was():
    """Importing ipympl the first time makes it pyplot's backend; the pad puts the old one back."""
    code = ("import matplotlib; matplotlib.use('agg'); import matplotlib.pyplot as plt\n"
            "from linkage_lab.classroom.sketch import sketch\n"
            "pad = sketch(backend='ipympl', synthesize=lambda *a, **k: None)\n"
            "print(matplotlib.get_backend(), type(pad.view.figure.canvas).__module__)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["agg", "ipympl.backend_nbagg"]


def test_sketch_is_exported_lazily():
    assert ll.sketch is sketch and "sketch" in ll.__all__ and "sketch" in dir(ll)


@given(st.lists(st.tuples(st.floats(-1e12, 1e12, allow_nan=False), st.floats(-1e12, 1e12, allow_nan=False)),
                min_size=4, max_size=30, unique=True))
def test_a_saved_stroke_reads_back_exactly(xy):
    points = np.array([complex(x, y) for x, y in xy])
    from linkage_lab.curves import parse_curve_csv

    np.testing.assert_array_equal(parse_curve_csv(stroke_to_csv(points), min_points=1), points)


@given(st.lists(st.sampled_from([0, 1, 2, 1j, 1 + 1j]), min_size=1, max_size=40))
def test_a_stroke_keeps_its_points_in_order_without_consecutive_repeats(moves):
    state = SketchState(synthesize=Counting())
    state.press(moves[0].real, moves[0].imag)
    for z in moves[1:]:
        state.move(z.real, z.imag)
    np.testing.assert_array_equal(np.array(state.drawing), moves)
    from linkage_lab.classroom.sketch_state import _stroke_points

    kept = _stroke_points(moves)
    assert np.all(np.diff(kept) != 0)
    assert [z for i, z in enumerate(moves) if i == 0 or moves[i - 1] != z] == kept.tolist()


# ---------------------------------------------------------------------------- what the state takes


@pytest.mark.parametrize("x, y, named", [("a", 1, "x"), (None, None, "x"), (1, float("nan"), "y"), (True, 2, "x")])
def test_a_mouse_position_that_is_not_a_number_is_refused_naming_it(x, y, named):
    state = SketchState(synthesize=Counting())
    with pytest.raises(ll.LinkageLabError, match=f"^{named} must be a finite number"):
        state.press(x, y)
    assert state.drawing is None
    state.press(1, 1)
    with pytest.raises(ll.LinkageLabError, match=f"^{named} must be a finite number"):
        state.move(x, y)
    assert state.drawing == [1 + 1j]                 # the stroke being drawn is untouched
    with pytest.raises(ll.LinkageLabError, match="both x and y, or neither"):
        state.release(2, None)


def test_a_stroke_of_x_y_pairs_is_its_points():
    counting = Counting()
    state = SketchState(synthesize=counting)
    pairs = np.column_stack([ELLIPSE.real, ELLIPSE.imag])
    state.add_stroke(pairs)
    np.testing.assert_array_equal(state.current.points, ELLIPSE)      # n points, not 2n numbers
    np.testing.assert_array_equal(counting.calls[0][0], ELLIPSE)


@pytest.mark.parametrize("points", [np.ones((3, 8, 2)), np.ones((8, 3)), [[1, 2], [3]], "a stroke", [1j, "2"]])
def test_what_is_not_a_stroke_is_refused_and_nothing_changes(points):
    state = SketchState(synthesize=Counting())
    state.add_stroke(ELLIPSE)
    before = state.message
    with pytest.raises(ll.LinkageLabError, match="points must be complex numbers"):
        state.add_stroke(points)
    assert len(state.strokes) == 1 and state.message == before


def test_a_synthesis_that_fails_becomes_a_message_and_keeps_the_strokes_before():
    def broken(points, **kwargs):
        if len(points) != ELLIPSE.size:
            raise ZeroDivisionError("a bug")
        return real_synthesize(points, **kwargs)

    pad = sketch(backend="none", synthesize=broken)
    first = pad.add_stroke(ELLIPSE)
    outcome = pad.add_stroke(ELLIPSE[:-3] * 0.9 + 0.5)
    assert outcome.result is None and "the synthesis failed (ZeroDivisionError: a bug)" in outcome.message
    assert pad.state.problem and "ZeroDivisionError" in pad.status.value
    assert pad.state.strokes[0].outcomes["closed"] is first and first.result is not None
    pad.state.undo()
    assert pad.state.result is first.result
    pad.close()


def test_a_canvas_beside_its_controls_takes_the_width_they_leave_and_stays_in_view():
    from linkage_lab.classroom.sizing import fitted_size

    assert fitted_size(900, 2000, aspect=1.0, reserve=400, least=300) == (500, 500)
    assert fitted_size(600, 2000, aspect=1.0, reserve=400, least=300) == (600, 600)   # the controls wrap under it
    assert fitted_size(900, 400, aspect=1.0, reserve=400, least=300, margin=40) == (360, 360)   # a low window
    assert fitted_size(900, 200, aspect=1.0, reserve=400, least=300, margin=40) == (300, 300)   # never below least
    assert fitted_size(3000, None, aspect=0.5, least=600, most=1600) == (1600, 800)
    assert fitted_size(250, None, aspect=0.5, least=600) == (250, 125)                # nor wider than the output


#: Run in a fresh interpreter (ipympl's first import makes it pyplot's backend): the ipympl pad
#: and explorer, their probes given a width as the browser would, and a press sent as ipympl's
#: front end sends it (pixels from the canvas's top left corner).
_FOLLOW_THE_WIDTH = """
import json
import numpy as np
from linkage_lab.classroom.explorer import explore
from linkage_lab.classroom.sizing import PROJECTOR_CLASS, fitted_size
from linkage_lab.classroom.sketch import CANVAS_LEAST, CONTROLS_LEAST, sketch

out = {}
pad = sketch(backend="ipympl", synthesize=lambda *a, **k: None)
before = [round(v) for v in pad.view.figure.bbox.size]
pad.probe.width, pad.probe.height = 1100, 560
figure = pad.view.figure
out["pad"] = [list(before), [round(v) for v in figure.bbox.size], list(pad.follow.size),
              list(fitted_size(1100, 560, aspect=5.4 / 5.6, reserve=CONTROLS_LEAST + 12, least=CANVAS_LEAST))]
x, y = pad.view.ax.transData.transform((3.0, 4.0))
for kind, buttons in (("button_press", 1), ("motion_notify", 1)):
    figure.canvas.handle_event({"type": kind, "x": x, "y": figure.bbox.height - y, "button": 0, "buttons": buttons,
                                "modifiers": []})
out["landed"] = [pad.state.drawing[0].real, pad.state.drawing[0].imag]
out["pad_children"] = [type(w).__name__ for w in pad.ui.children]
big = sketch(backend="ipympl", projector=True, synthesize=lambda *a, **k: None)
out["big"] = [PROJECTOR_CLASS in big.ui._dom_classes, [type(w).__name__ for w in big.ui.children],
              big.mode.style.button_width, big.crank.layout.width]
ex = explore(backend="ipympl")
ex.probe.width, ex.probe.height = 780, 300
out["explorer"] = [[round(v) for v in ex.figure.bbox.size], round(ex.figure.dpi, 3), list(ex.figure.get_size_inches())]
canvas = ex.figure.canvas
out["explorer_bare"] = [canvas.toolbar_visible, canvas.footer_visible, canvas.resizable, canvas.header_visible]
print(json.dumps(out))
"""


def test_the_ipympl_canvases_follow_the_notebooks_width_and_the_mouse_still_lands_right():
    done = subprocess.run([sys.executable, "-c", _FOLLOW_THE_WIDTH], capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.splitlines()[-1])
    before, after, size, fitted = out["pad"]
    assert before == [504, 486] and after == size == fitted and after[0] > before[0]   # the controls' 312 px left
    np.testing.assert_allclose(out["landed"], [3.0, 4.0], atol=1e-9)     # a press lands where it was sent
    assert out["pad_children"] == ["WidthProbe", "HBox"]
    assert out["big"] == [True, ["WidthProbe", "HTML", "HBox"], "105px", "346px"]
    # the explorer's picture is scaled, its shape and size in inches kept (its layout is made for them)
    (width, height), dpi, inches = out["explorer"]
    assert (width, height, dpi) == (780, 358, 78.0)
    np.testing.assert_allclose(inches, [10.0, 4.6], atol=0.02)      # to a pixel of rounding
    # no ipympl toolbar over the readouts at its left edge, no footer, no drag handle (it follows the width)
    assert out["explorer_bare"] == [False, False, False, False]


def test_projector_mode_enlarges_the_widgets_text_with_one_style():
    import ipywidgets as widgets

    from linkage_lab.classroom.sizing import PROJECTOR_CLASS, PROJECTOR_TEXT_PX, projector_style

    pad = sketch(backend="none", projector=True, synthesize=Counting())
    style = pad.ui.children[0]
    assert PROJECTOR_CLASS in pad.ui._dom_classes and isinstance(style, widgets.HTML)
    assert style.value == projector_style(widgets).value
    assert f".{PROJECTOR_CLASS} {{ --jp-widgets-font-size: {PROJECTOR_TEXT_PX}px;" in style.value
    assert pad.points_file.layout.width == "235px" and pad.mode.style.description_width == "58px"
    plain = sketch(backend="none", synthesize=Counting())
    assert plain.ui._dom_classes == () and not any(isinstance(w, widgets.HTML) for w in plain.ui.children)
    assert plain.points_file.layout.width == "170px"
    pad.close()
    plain.close()
