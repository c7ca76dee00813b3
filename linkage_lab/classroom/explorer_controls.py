"""The classroom explorer's widgets: sliders, buttons, their layout, and the fine mode of the sliders.

The layout wraps instead of squeezing: every slider and button keeps its width, so that its
readout and its label show in full, and a row that does not fit the notebook's width goes on
to the next line (at 1280 x 720 beside JupyterLab's file browser the three columns of sliders
become two rows).

A slider's drag resolution is its range over the width of its track: over the lengths' 0.1 to
15 crank lengths and a track about 150 px wide, a pixel is 0.1 crank lengths, too coarse to
stop on a value. The **fine** toggle narrows each slider of a length or of theta_c to
:data:`FINE_HALF_WIDTH` either side of its value (about 0.007 per pixel); when a slider reaches
an end of its window the window moves to centre on the value again, and switching fine off
gives back the whole range. Typing a value in the readout, and the arrow keys (one step of
0.0001), work in both modes; in fine mode a typed value beyond the window stops at its end,
which then re-centres.

Examples
--------
>>> fine_window(3.0, (0.1, 15.0))
(2.5, 3.5)
>>> fine_window(0.2, (0.1, 15.0))
(0.1, 1.1)
"""

from __future__ import annotations

import math

from .explorer_state import CONTROL_RANGES, LENGTH_LIMITS, THETA_C_LIMITS
from .sizing import PROJECTOR_CLASS, px

__all__ = ["STEP", "FINE_HALF_WIDTH", "FINE_CONTROLS", "fine_window", "make_controls", "make_buttons",
           "make_layout", "widened_limits", "FineMode"]

#: The sliders step by 0.0001 from limits with four decimals: the browser snaps a slider's
#: value to that grid when it draws the slider, and sends it back, so the grid must hold the
#: paper's four-decimal numbers (a step of 0.01 would turn example 1's r1 = 2.9587 into 2.96
#: the moment the explorer is displayed).
STEP = 0.0001
#: Half the width of a slider's window in fine mode (crank lengths, or radians for theta_c).
FINE_HALF_WIDTH = 0.5
#: The sliders the fine mode narrows.
FINE_CONTROLS = ("r1", "r3", "r4", "r5", "theta_c")
#: Widths of a slider (its description, its track and its readout) and of its description, px
#: at the default text size (scaled with the projector's text, :func:`~linkage_lab.classroom.sizing.px`).
SLIDER_WIDTH, DESCRIPTION_WIDTH = 340, 96


def fine_window(value, limits, half=FINE_HALF_WIDTH):
    """The window ``(low, high)`` of a slider in fine mode: ``2 * half`` wide around ``value``, within ``limits``.

    Parameters
    ----------
    value : float
    limits : (float, float)
        The slider's whole range.
    half : float, default FINE_HALF_WIDTH

    Returns
    -------
    (float, float)
        Rounded to the slider's four decimals.
    """
    low, high = limits
    start = min(max(value - half, low), max(high - 2 * half, low))
    return round(start, 4), round(min(start + 2 * half, high), 4)


def widened_limits(values):
    """The sliders' limits, a length's top raised (to a whole number) where ``values`` reach beyond it.

    Parameters
    ----------
    values : dict
        Control values by name.

    Returns
    -------
    dict of str to (float, float)
        For each of :data:`FINE_CONTROLS`.
    """
    limits = {name: (LENGTH_LIMITS if name != "theta_c" else THETA_C_LIMITS) for name in FINE_CONTROLS}
    for name in ("r1", "r3", "r4", "r5"):
        if name in values and values[name] > limits[name][1]:
            limits[name] = (limits[name][0], float(math.ceil(values[name])))
    return limits


def make_controls(widgets, values, limits, projector=False):
    """The sliders and the branch toggle, keyed by the control names, set to ``values`` within ``limits``.

    Parameters
    ----------
    widgets : module
        ipywidgets.
    values : dict
        Control values by name.
    limits : dict of str to (float, float)
        The range of each of :data:`FINE_CONTROLS` (:func:`widened_limits`).
    projector : bool, default False
        Widths for the projector's larger text.

    Returns
    -------
    dict of str to ipywidgets widget
    """
    style = {"description_width": px(DESCRIPTION_WIDTH, projector=projector)}

    def layout():       # a slider keeps its width: the row wraps rather than squeezing its readout
        return widgets.Layout(width=px(SLIDER_WIDTH, projector=projector), flex="0 0 auto")

    def slider(name, label):
        low, high = limits[name]
        return widgets.FloatSlider(value=values[name], min=low, max=high, step=STEP, description=label,
                                   readout_format=".4f", continuous_update=True, style=style, layout=layout())

    low, high, _ = CONTROL_RANGES["crank_angle"]
    return {
        "r1": slider("r1", "r1 ground"),
        "r3": slider("r3", "r3 coupler"),
        "r4": slider("r4", "r4 rocker"),
        "r5": slider("r5", "r5 = |AP|"),
        "theta_c": slider("theta_c", "θc (rad)"),
        "crank_angle": widgets.IntSlider(value=int(values["crank_angle"]), min=low, max=high, step=1,
                                         description="crank θ2 (°)", style=style, layout=layout()),
        "branch": widgets.ToggleButtons(options=[("−1 (Eq. 5)", -1), ("+1", 1)], value=int(values["branch"]),
                                        description="branch",
                                        style={**style, "button_width": px(104, projector=projector)},
                                        layout=widgets.Layout(flex="0 0 auto")),
    }


def make_buttons(widgets):
    """The "random", "reset" and "ask" buttons.

    Parameters
    ----------
    widgets : module
        ipywidgets.

    Returns
    -------
    dict of str to ipywidgets.Button
    """
    def button(description, icon, tooltip, **kwargs):
        return widgets.Button(description=description, icon=icon, tooltip=tooltip,
                              layout=widgets.Layout(width="auto", flex="0 0 auto"), **kwargs)

    return {
        "random": button("random crank-rocker", "random", "the next of a seeded series of random crank-rockers"),
        "reset": button("reset", "undo", "back to the start"),
        "ask": button("Ask the network", "question", "the paper's network proposes a four-bar for this "
                      "curve's shape", button_style="info"),
    }


def make_layout(widgets, explorer, figure_widget, head=(), projector=False):
    """The explorer's root widget: the controls in rows that wrap, a row of buttons, the figure, full width.

    Parameters
    ----------
    widgets : module
        ipywidgets.
    explorer : Explorer
        Its controls, play, fine toggle, preset menu, buttons and status.
    figure_widget : ipywidgets widget
        The picture (an Image, or ipympl's canvas).
    head : sequence of ipywidgets widgets, default ()
        Widgets of no height put first (the width probe, the projector's style).
    projector : bool, default False
        Give the root box the projector's class (:data:`~linkage_lab.classroom.sizing.PROJECTOR_CLASS`).

    Returns
    -------
    ipywidgets.VBox
    """
    c = explorer.controls
    column = widgets.Layout(flex="0 0 auto")
    wrap = widgets.Layout(flex_flow="row wrap", align_items="center", width="100%")
    sliders = widgets.VBox([c["r1"], c["r3"], c["r4"]], layout=column)
    more = widgets.VBox([c["r5"], c["theta_c"], c["branch"]], layout=column)
    crank = widgets.VBox([widgets.HBox([explorer.play, explorer.fine.toggle]), c["crank_angle"], explorer.preset_menu],
                         layout=column)
    actions = widgets.HBox(list(explorer.buttons.values()) + [explorer.status], layout=wrap)
    root = widgets.VBox([*head, widgets.HBox([sliders, more, crank], layout=wrap), actions, figure_widget],
                        layout=widgets.Layout(width="100%"))
    if projector:
        root.add_class(PROJECTOR_CLASS)
    return root


class FineMode:
    """The fine mode of the explorer's sliders: windows around their values (see the module docstring).

    Parameters
    ----------
    widgets : module
        ipywidgets.
    controls : dict
        The explorer's controls.
    limits : dict of str to (float, float)
        Each fine control's whole range.

    Attributes
    ----------
    toggle : ipywidgets.ToggleButton
        On: fine.
    limits : dict
    """

    def __init__(self, widgets, controls, limits):
        self.controls = controls
        self.limits = dict(limits)
        self.toggle = widgets.ToggleButton(value=False, description="fine ±0.5", icon="crosshairs",
                                           tooltip="narrow the sliders of the five numbers to ±0.5 around their "
                                                   "values, to stop on a value by dragging",
                                           layout=widgets.Layout(width="auto", flex="0 0 auto"))
        self.toggle.observe(lambda change: self.apply(), names="value")

    @property
    def on(self):
        """Whether the sliders are in fine mode."""
        return self.toggle.value

    def widen(self, limits):
        """Take new whole ranges (a length's top raised) and apply them.

        Parameters
        ----------
        limits : dict of str to (float, float)
        """
        self.limits.update(limits)
        self.apply()

    def apply(self, names=FINE_CONTROLS, fine=None):
        """Set the windows of ``names``: around their values in fine mode (or if ``fine``), else the whole ranges.

        Parameters
        ----------
        names : sequence of str, default FINE_CONTROLS
        fine : bool, optional
            Windows (True) or whole ranges (False) whatever the toggle says; by default as it says.
        """
        fine = self.on if fine is None else fine
        for name in names:
            control = self.controls[name]
            low, high = fine_window(control.value, self.limits[name]) if fine else self.limits[name]
            value = control.value
            # widen first so that the value is never outside (a slider clips it)
            control.min, control.max = min(low, control.min), max(high, control.max)
            control.max, control.min = high, low
            control.value = min(max(value, low), high)

    def follow(self, name):
        """Re-centre the window of ``name`` when its value has reached an end of it (fine mode only).

        Parameters
        ----------
        name : str
        """
        if not self.on or name not in FINE_CONTROLS:
            return
        control, (low, high) = self.controls[name], self.limits[name]
        at_end = control.value <= control.min + STEP and control.min > low
        at_end |= control.value >= control.max - STEP and control.max < high
        if at_end:
            self.apply([name])
