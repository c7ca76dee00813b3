"""The drawing pad: draw a curve with the mouse, get the crank-rocker that traces it.

``sketch()`` builds a :class:`SketchPad`. Display it in JupyterLab, press, drag and release:
the stroke is synthesised (:func:`linkage_lab.synthesize`, closed by default, ``"partial"``
for an open path), the linkage is drawn over the stroke, Play turns its crank, and the pad
says the relative RMS error and how long the synthesis took. Buttons clear the pad, undo the
last stroke, switch between closed and partial, send the linkage to the classroom explorer
(:func:`linkage_lab.explore`, whose sliders then tweak it) and save the stroke's points as
CSV and the linkage as JSON (file names in the text boxes beside the buttons, relative to the
working directory).

Three layers, as in the classroom explorer:
:class:`~linkage_lab.classroom.sketch_state.SketchState` holds the strokes and their
syntheses and decides what the pad says (no widgets, no figure; nothing a student draws makes
it raise); :class:`~linkage_lab.classroom.sketch_figure.SketchFigure` draws a state by
changing the data of artists made once; :class:`SketchPad`, here, puts the buttons on top and
turns the canvas's mouse events into calls of the state. The mouse comes from ipympl
(matplotlib's widget backend, see :mod:`linkage_lab.classroom.backend`): its canvas widget is
used directly, whatever backend pyplot has, so no ``%matplotlib widget`` is needed. Without
ipympl the pad shows the figure as a picture and takes strokes from code
(:meth:`SketchPad.add_stroke`), and says so.

Importing this module costs nothing: matplotlib, ipywidgets and ipympl are imported when a
pad is made.
"""

from __future__ import annotations

import html
import math

from ..core.linkage import PARAMETER_NAMES
from ..synthesis.arguments import MODES
from .backend import check_backend, close_widgets, new_figure
from .sizing import PROJECTOR_CLASS, FollowWidth, projector_style, px, width_probe
from .sketch_state import (
    LINKAGE_FILE,
    MIN_STROKE_POINTS,
    PAD_LIMITS,
    POINTS_FILE,
    Outcome,
    SketchState,
    Stroke,
    stroke_to_csv,
)

#: The pad's resolution (dots per inch), and with ``projector=True``: the text's size on screen.
#: At 90 dpi the 5.6 x 5.4 inch figure is 504 x 486 px until the notebook's width is known;
#: then the canvas takes the width its controls leave (:mod:`~linkage_lab.classroom.sizing`).
DPI, PROJECTOR_DPI = 90, 115
#: The controls' column beside the canvas: its least width (in projector mode too: its widest
#: control, the crank's slider, then takes 346 px) and its greatest (scaled with the
#: projector's text), px; the canvas is never narrower than CANVAS_LEAST px.
CONTROLS_LEAST, PROJECTOR_CONTROLS_LEAST, CONTROLS_MOST, CANVAS_LEAST = 300, 360, 460, 300
#: The style of the status and linkage lines: wrapped lines close together, a gap above.
_LINES = "line-height: 1.3; margin: 4px 0"

__all__ = ["sketch", "SketchPad", "SketchState", "Stroke", "Outcome", "PAD_LIMITS", "MIN_STROKE_POINTS",
           "POINTS_FILE", "LINKAGE_FILE", "stroke_to_csv"]


class SketchPad:
    """The drawing pad: a canvas that takes strokes, buttons, and the linkage found. Build it with :func:`sketch`.

    Attributes
    ----------
    ui : ipywidgets.VBox
        The root widget: ``display(pad.ui)`` (or just ``pad`` as a cell's last line).
    state : SketchState
        The strokes, their syntheses and the message (see :class:`SketchState`).
    view : SketchFigure
        The figure and its artists.
    backend : str
        ``"ipympl"`` (the mouse draws), ``"image"`` (no ipympl: a picture; strokes from code) or
        ``"none"`` (no kernel: nothing is rendered until asked, as in tests); see
        :mod:`linkage_lab.classroom.backend`.
    buttons : dict of str to ipywidgets.Button
        ``"clear"``, ``"undo"``, ``"explorer"`` (send to the explorer), ``"back"`` (back to the
        pad), ``"save_points"`` and ``"save_linkage"``.
    mode : ipywidgets.ToggleButtons
        ``"closed"`` or ``"partial"``.
    reveal : ipywidgets.Checkbox
        Show the linkage (untick it while the class guesses).
    whole : ipywidgets.Checkbox
        Zoom out to show all of a linkage that reaches beyond the pad (the view is the pad's
        otherwise, so that the stroke keeps its size).
    points_file, linkage_file : ipywidgets.Text
        Where the save buttons write (relative to the working directory).
    play : ipywidgets.Play
        Turns :attr:`crank` (linked in the browser).
    crank : ipywidgets.IntSlider
        The crank angle, degrees.
    status : ipywidgets.HTML
        The state's message, the relative error and the time taken.
    linkage_line : ipywidgets.HTML
        The linkage found: pivots, lengths, theta_c, branch (pad units); :attr:`linkage_text`
        as text.
    explorer : Explorer or None
        The classroom explorer opened by "send to explorer", shown in place of the pad (in
        :attr:`explorer_view`, with the "back to the pad" button) until :meth:`back_to_pad`.
    projector : bool
        A larger presentation: the figure at 115 dpi instead of 90, the widgets' text at 18 px
        instead of 13 (:func:`~linkage_lab.classroom.sizing.projector_style`), and the
        explorer's ``projector`` mode.
    probe : WidthProbe or None
        With ipympl (and anywidget): measures the notebook's width, which the canvas follows
        (:attr:`follow`, a :class:`~linkage_lab.classroom.sizing.FollowWidth`); else None.
    """

    def __init__(self, *, mode="closed", backend=None, synthesize=None, projector=False, figsize=(5.6, 5.4),
                 dpi=None, play_interval=60, play_step=3, **options):
        import ipywidgets as widgets

        from .sketch_figure import SketchFigure

        self.backend = check_backend(backend, mouse=True)
        self.state = SketchState(mode=mode, synthesize=synthesize, **options)
        self.projector = bool(projector)
        self._controls_least = PROJECTOR_CONTROLS_LEAST if projector else CONTROLS_LEAST
        figure = new_figure(self.backend, figsize, dpi or (PROJECTOR_DPI if projector else DPI), bare=True)
        self.view = SketchFigure(figure)
        self.explorer = None
        self._holding = False
        self.probe = width_probe(widgets) if self.backend == "ipympl" else None
        self.follow = None if self.probe is None else FollowWidth(
            self.probe, figure, reserve=self._controls_least + 12, least=CANVAS_LEAST)

        def button(description, icon, tooltip):
            return widgets.Button(description=description, icon=icon, tooltip=tooltip,
                                  layout=widgets.Layout(width="auto", flex="0 0 auto"))

        def size(pixels):
            return px(pixels, projector=projector)

        self.buttons = {
            "clear": button("clear", "trash", "remove every stroke"),
            "undo": button("undo", "undo", "remove the last stroke; the one before it comes back"),
            "explorer": button("send to explorer", "sliders", "show the classroom explorer, with this linkage, "
                                                              "in place of the pad"),
            "back": button("back to the pad", "pencil", "show the pad again in place of the explorer"),
            "save_points": button("save points (CSV)", "download", "write the stroke's points to the file named"),
            "save_linkage": button("save linkage (JSON)", "download", "write the linkage to the file named"),
        }
        self.mode = widgets.ToggleButtons(options=list(MODES), value=mode, description="mode",
                                          tooltips=list(MODES.values()),
                                          style={"button_width": size(76), "description_width": size(42)})
        self.reveal = widgets.Checkbox(value=True, description="show the linkage", indent=False,
                                       layout=widgets.Layout(width="auto"))
        self.whole = widgets.Checkbox(value=False, description="zoom out to all of the linkage", indent=False,
                                      layout=widgets.Layout(width="auto"))
        self.points_file = widgets.Text(value=POINTS_FILE, layout=widgets.Layout(width=size(170)))
        self.linkage_file = widgets.Text(value=LINKAGE_FILE, layout=widgets.Layout(width=size(170)))
        self.crank = widgets.IntSlider(value=0, min=0, max=359, step=1, description="crank θ2 (°)",
                                       style={"description_width": size(82)},
                                       layout=widgets.Layout(width=size(250), flex="0 0 auto"))
        self.play = widgets.Play(value=0, min=0, max=359, step=int(play_step), interval=int(play_interval),
                                 repeat=True, description="turn the crank", show_repeat=False)
        self.play_link = widgets.jslink((self.play, "value"), (self.crank, "value"))
        self.status = widgets.HTML(value="", layout=widgets.Layout(width="100%"))
        self.linkage_line = widgets.HTML(value="", layout=widgets.Layout(width="100%"))
        self.image = widgets.Image(format="png", layout=widgets.Layout(width=f"{figure.bbox.width:.0f}px",
                                                                       max_width="100%", height="auto"))
        self.explorer_box = widgets.VBox([])
        # of no height, above the pad: the probe of the notebook's width, the projector's style
        self._head = tuple(w for w in (self.probe, projector_style(widgets) if projector else None) if w is not None)
        self.ui, self.pad_box, self.explorer_view = _layout(widgets, self,
                                                            figure.canvas if self.backend == "ipympl" else self.image)

        canvas = figure.canvas
        self._connections = [canvas.mpl_connect(name, handler) for name, handler in (
            ("button_press_event", self._on_press), ("motion_notify_event", self._on_move),
            ("button_release_event", self._on_release), ("axes_leave_event", self._on_leave))]
        self.buttons["clear"].on_click(lambda _: self._act(self.state.clear))
        self.buttons["undo"].on_click(lambda _: self._act(self.state.undo))
        self.buttons["explorer"].on_click(lambda _: self.send_to_explorer())
        self.buttons["back"].on_click(lambda _: self.back_to_pad())
        self.whole.observe(lambda _: self.refresh(), names="value")
        self.buttons["save_points"].on_click(lambda _: self._act(self.state.save_points, self.points_file.value))
        self.buttons["save_linkage"].on_click(lambda _: self._act(self.state.save_linkage, self.linkage_file.value))
        self.mode.observe(self._on_mode, names="value")
        self.reveal.observe(lambda _: self.refresh(), names="value")
        self.crank.observe(self._on_crank, names="value")
        if self.backend == "image":
            self.state.say("ipympl is not installed, so this pad cannot follow the mouse (pip install ipympl, then "
                           "restart the kernel); pad.add_stroke(points) draws a stroke from code", problem=True)
        self.refresh()

    # ------------------------------------------------------------------ what the buttons do
    def add_stroke(self, points):
        """Draw a stroke from code, as if drawn with the mouse (see :meth:`SketchState.add_stroke`).

        Parameters
        ----------
        points : complex array_like of shape (n,), or real of shape (n, 2)
            Pad units (0 to 10).

        Returns
        -------
        Outcome
        """
        return self._act(self.state.add_stroke, points)

    def set_mode(self, mode):
        """Switch to ``mode`` ("closed" or "partial") as the toggle does; the current stroke is synthesised in it.

        Parameters
        ----------
        mode : str

        Returns
        -------
        Outcome or None
        """
        outcome = self._act(self.state.set_mode, mode)
        self._held_set(self.mode, mode)
        return outcome

    def send_to_explorer(self):
        """Show the classroom explorer in place of the pad, with the linkage found (or move its sliders there).

        The explorer shows the linkage in normal form (crank length 1, ground along x), with
        theta_c taken into (-pi, pi] (the same angle); its sliders then tweak it. A length
        beyond the sliders' 15 crank lengths raises that slider's top (``widen``), so that the
        explorer shows the linkage found. "back to the pad" (:meth:`back_to_pad`) shows the
        pad again; sending again moves the sliders back to the linkage.

        Returns
        -------
        Explorer or None
            None (with a message) when there is no linkage yet.
        """
        from .explorer import explore

        result = self.state.result
        if result is None:
            self.state.say("no linkage to send yet: draw a stroke and let it be synthesised", problem=True)
            self.refresh()
            return None
        fourbar = result.fourbar
        values = {**dict(zip(PARAMETER_NAMES, fourbar.params.tolist())), "branch": fourbar.branch, "crank_angle": 0}
        values["theta_c"] = math.remainder(values["theta_c"], 2 * math.pi)   # the same angle, within the slider
        if self.explorer is None:
            start = [values[name] for name in PARAMETER_NAMES]
            self.explorer = explore(start, branch=values["branch"], widen=True,
                                    projector=self.projector, backend="none" if self.backend == "none" else None)
            self.explorer_box.children = (self.explorer.ui,)
        else:
            self.explorer.set(widen=True, **values)
        self.ui.children = self._head + (self.explorer_view,)
        self.state.say("in the explorer, shown in place of the pad (“back to the pad” returns): this linkage in "
                       "normal form (crank length 1), for its sliders to tweak")
        self.refresh()
        return self.explorer

    def back_to_pad(self):
        """Show the pad again in place of the explorer (as the "back to the pad" button does)."""
        self.ui.children = self._head + (self.pad_box,)

    # ------------------------------------------------------------------ events
    def _on_press(self, event):
        if event.button != 1 or event.inaxes is not self.view.ax:
            return
        self.state.press(event.xdata, event.ydata)
        self.view.show_drawing(self.state.drawing)
        self._redraw()

    def _on_move(self, event):
        if self.state.drawing is None or event.inaxes is not self.view.ax:
            return
        self.state.move(event.xdata, event.ydata)
        self.view.show_drawing(self.state.drawing)
        self._redraw()

    def _on_release(self, event):
        if self.state.drawing is not None:
            inside = event.inaxes is self.view.ax
            self._act(self.state.release, *((event.xdata, event.ydata) if inside else ()))

    def _on_leave(self, event):
        if self.state.drawing is not None:
            self._act(self.state.release)

    def _on_mode(self, change):
        if not self._holding:
            self._act(self.state.set_mode, change["new"])

    def _on_crank(self, change):
        self.view.show_pose(math.radians(change["new"]))
        self._redraw()

    def _act(self, action, *args):
        """Run a state change that may synthesise, saying so first, then show the new state."""
        self.status.value = "<i>synthesising…</i>"
        try:
            return action(*args)
        finally:
            self.refresh()

    def _held_set(self, widget, value):
        self._holding = True
        try:
            widget.value = value
        finally:
            self._holding = False

    @property
    def linkage_text(self):
        """The line under the pad, as text: the linkage found, or that it is hidden; "" without one."""
        state = self.state
        if state.result is not None and not self.reveal.value:
            return "linkage: hidden (tick “show the linkage”)"
        return f"linkage: {state.linkage_text}" if state.linkage_text else ""

    # ------------------------------------------------------------------ drawing
    def refresh(self):
        """Show the state: figure, message, linkage line, mode toggle."""
        state = self.state
        self._held_set(self.mode, state.mode)
        self.view.show(state, crank_angle=math.radians(self.crank.value), reveal=self.reveal.value,
                       whole=self.whole.value)
        colour = "#c0392b" if state.problem else "inherit"
        message = state.message
        if self.view.beyond and not self.whole.value:
            message += " (the linkage reaches beyond the pad: tick “zoom out to all of the linkage”)"
        # lines of text at 1.3 times their size (the widgets' line is 28 px): the column stays in view
        self.status.value = f'<div style="color:{colour}; {_LINES}">{html.escape(message)}</div>'
        text = self.linkage_text
        self.linkage_line.value = f'<div style="{_LINES}">{html.escape(text)}</div>' if text else ""
        self._redraw()

    def _redraw(self):
        if self.backend == "ipympl":
            self.view.figure.canvas.draw_idle()
        elif self.backend == "image":
            self.image.value = self.view.png()

    def png(self):
        """The pad's figure as PNG bytes.

        Returns
        -------
        bytes
        """
        return self.view.png()

    def close(self):
        """Close every widget of the pad (and of the explorer it opened)."""
        if self.explorer is not None:
            self.explorer.close()
        for connection in self._connections:
            self.view.figure.canvas.mpl_disconnect(connection)
        close_widgets(self.ui, self.pad_box, self.explorer_view, self.image, self.play_link, *self._head)

    def _repr_mimebundle_(self, **kwargs):
        return self.ui._repr_mimebundle_(**kwargs)

    def __repr__(self):
        return f"SketchPad(mode={self.state.mode!r}, strokes={len(self.state.strokes)}, backend={self.backend!r})"


def _layout(widgets, pad, picture):
    """The pad's root widget, the pad's view (the canvas beside its controls) and the explorer's view.

    The controls are a column beside the canvas, so that the pad and its buttons fit a
    projector's 720 px; on a narrow notebook the column wraps under the canvas. Above them,
    ``pad._head`` (the probe, the projector's style); the root box has the projector's class
    in projector mode.
    """
    b, size = pad.buttons, (lambda pixels: px(pixels, projector=pad.projector))
    row = widgets.Layout(flex_flow="row wrap", align_items="center")
    controls = widgets.VBox([
        pad.mode,
        widgets.HBox([b["undo"], b["clear"]], layout=row),
        pad.reveal, pad.whole,
        widgets.HBox([pad.play, pad.crank], layout=row),
        b["explorer"], pad.status, pad.linkage_line,
        widgets.HBox([b["save_points"], pad.points_file], layout=row),
        widgets.HBox([b["save_linkage"], pad.linkage_file], layout=row),
    ], layout=widgets.Layout(flex=f"1 1 {pad._controls_least}px", min_width=f"{pad._controls_least}px",
                             max_width=size(CONTROLS_MOST), padding="0 0 0 8px"))
    pad_box = widgets.HBox([picture, controls], layout=widgets.Layout(flex_flow="row wrap", width="100%"))
    explorer_view = widgets.VBox([b["back"], pad.explorer_box], layout=widgets.Layout(width="100%"))
    root = widgets.VBox(pad._head + (pad_box,), layout=widgets.Layout(width="100%"))
    if pad.projector:
        root.add_class(PROJECTOR_CLASS)
    return root, pad_box, explorer_view


def sketch(mode="closed", *, backend=None, synthesize=None, projector=False, **options):
    """The drawing pad: press, drag and release to draw a curve; its crank-rocker is found and drawn.

    Parameters
    ----------
    mode : {"closed", "partial"}, default "closed"
        How a stroke is synthesised; the pad's toggle switches it.
    backend : {None, "ipympl", "image", "none"}
        Detected by default (:func:`~linkage_lab.classroom.backend.detect_backend` with
        ``mouse=True``): ``"ipympl"`` in a kernel with ipympl installed (the mouse draws;
        pyplot's own backend is left as it is), ``"image"`` in a kernel without it (a picture;
        strokes from code), ``"none"`` outside a kernel.
    synthesize : callable, optional
        :func:`linkage_lab.synthesize` by default (see :class:`SketchState`).
    projector : bool, default False
        A larger presentation: the pad at 115 dpi instead of 90 (its text at 19 px instead of
        15), the widgets' text at 18 px instead of 13, and the explorer it opens in projector
        mode.
    **options
        Passed on to every synthesis (``seed``, ``method``, ...).

    Returns
    -------
    SketchPad

    Examples
    --------
    >>> import numpy as np
    >>> pad = sketch(backend="none")
    >>> outcome = pad.add_stroke([5, 5.01, 5.02])     # three points: a message, not a traceback
    >>> outcome.result is None, pad.state.strokes
    (True, [])
    >>> pad.state.message.split(";")[0], "color:#c0392b" in pad.status.value     # said in red
    ('only 3 points: a stroke needs at least 8', True)
    >>> pad.close()
    """
    return SketchPad(mode=mode, backend=backend, synthesize=synthesize, projector=projector, **options)
