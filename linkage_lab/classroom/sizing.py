"""How the classroom's views fit the notebook: canvases that follow its width, and the projector's larger widgets.

**Following the width.** ipympl's canvas (0.10) keeps the pixel size of its figure: its
front end never looks at the width of the notebook, and the only way it changes size is its
resize handle, which sends the new size to the kernel (``Canvas.handle_resize``: the figure
gets that size at its dpi, and the canvas follows). A :func:`width_probe` is a widget of no
height, as wide as the output it sits in, that tells the kernel its width and the height of
the visible notebook whenever they change (a ``ResizeObserver`` in the browser, through
anywidget); :class:`FollowWidth` turns what it says into that same resize: the canvas gets
the size :func:`fitted_size` computes, and the mouse keeps landing where it points, since the
figure and the canvas have the same size again. Without anywidget there is no probe and the
canvases keep their size.

**The projector.** :func:`projector_style` is one HTML widget holding a ``<style>`` that
enlarges the widget text of every element inside a box with the class
:data:`PROJECTOR_CLASS`: it sets ipywidgets' own CSS variables (``--jp-widgets-font-size``,
``--jp-widgets-inline-height``), so slider descriptions and readouts, buttons, toggles, text
boxes and status lines all grow together; :func:`px` scales the fixed widths of the layouts
by the same factor (:func:`scaled`), so that nothing is cut.

Examples
--------
>>> fitted_size(800, 560, aspect=0.96, reserve=320, least=300, margin=40)
(480, 460)
>>> fitted_size(800, 400, aspect=0.96, reserve=320, least=300, margin=40)  # a low window: the height decides
(375, 360)
>>> px(100), px(100, projector=True)
('100px', '138px')
"""

from __future__ import annotations

import importlib.util

__all__ = ["PROJECTOR_CLASS", "TEXT_PX", "PROJECTOR_TEXT_PX", "scaled", "px", "projector_style", "fitted_size",
           "width_probe", "FollowWidth"]

#: The class of a box whose widgets get the projector's text (see :func:`projector_style`).
PROJECTOR_CLASS = "linkage-lab-projector"
#: The widgets' text (px): JupyterLab's default, and the projector's.
TEXT_PX, PROJECTOR_TEXT_PX = 13, 18
#: The widgets' line height (px), default and the projector's.
LINE_PX, PROJECTOR_LINE_PX = 28, 38

#: The probe's front end: its width, and the height of the notebook's visible area (the
#: scrolling panel it is in, else the window), sent whenever either changes.
_PROBE_ESM = """
function render({ model, el }) {
  el.style.height = "0px";
  const panel = () => el.closest(".jp-WindowedPanel-outer") || el.closest(".jp-Notebook");
  const report = () => {
    const width = Math.floor(el.getBoundingClientRect().width);
    const area = panel();
    const height = Math.floor(area ? area.clientHeight : window.innerHeight);
    if (width > 0 && (width !== model.get("width") || height !== model.get("height"))) {
      model.set({ width, height });
      model.save_changes();
    }
  };
  const observer = new ResizeObserver(report);
  observer.observe(el);
  requestAnimationFrame(() => { const area = panel(); if (area) observer.observe(area); report(); });
  return () => observer.disconnect();
}
export default { render };
"""


def scaled(size, *, projector=False):
    """``size`` pixels, scaled by the projector's text factor when ``projector``, rounded.

    Parameters
    ----------
    size : float
        Pixels at the default text size.
    projector : bool, default False

    Returns
    -------
    int
    """
    return round(size * (PROJECTOR_TEXT_PX / TEXT_PX if projector else 1))


def px(size, *, projector=False):
    """:func:`scaled` as a CSS length.

    Parameters
    ----------
    size : float
    projector : bool, default False

    Returns
    -------
    str
    """
    return f"{scaled(size, projector=projector)}px"


def projector_style(widgets):
    """The HTML widget whose ``<style>`` enlarges the widgets in any box of class :data:`PROJECTOR_CLASS`.

    Parameters
    ----------
    widgets : module
        ipywidgets.

    Returns
    -------
    ipywidgets.HTML
        Of no size; put it in the box (``box.add_class(PROJECTOR_CLASS)``).
    """
    scope = f".{PROJECTOR_CLASS}"
    css = (f"{scope} {{ --jp-widgets-font-size: {PROJECTOR_TEXT_PX}px; "
           f"--jp-widgets-inline-height: {PROJECTOR_LINE_PX}px; "
           f"--jp-widgets-inline-label-width: {px(80, projector=True)}; "
           f"--jp-widgets-slider-handle-size: 22px; }}\n"
           f"{scope} .widget-html-content, {scope} .widget-label, {scope} label "
           f"{{ font-size: {PROJECTOR_TEXT_PX}px; }}")
    return widgets.HTML(value=f"<style>{css}</style>", layout=widgets.Layout(height="0px", margin="0"))


def fitted_size(width, height=None, *, aspect, reserve=0, least=200, most=None, margin=40):
    """The size (px) of a canvas beside ``reserve`` px of controls in an output ``width`` px wide.

    The canvas takes the width the controls leave (all of it if that is less than ``least``:
    the controls then wrap under it), keeps its ``aspect`` (height over width) and stays
    within the visible height less ``margin``, and within ``most`` px wide.

    Parameters
    ----------
    width : float
        The output's width, px.
    height : float, optional
        The visible notebook's height, px; no limit when None.
    aspect : float
        Height over width.
    reserve : float, default 0
        What the controls beside the canvas take, px.
    least : float, default 200
        The narrowest canvas beside the controls, px; never narrower than this either, unless
        the output is.
    most : float, optional
        The widest canvas, px.
    margin : float, default 40
        Kept free of the visible height, px.

    Returns
    -------
    (int, int)
    """
    room = width - reserve if width - reserve >= least else width
    if height is not None:
        room = min(room, (height - margin) / aspect)
    if most is not None:
        room = min(room, most)
    room = max(room, min(least, width))
    return int(room), int(room * aspect)


def width_probe(widgets):
    """A widget of no height, as wide as its box, whose ``width`` and ``height`` traits the browser sets.

    ``height`` is that of the notebook's visible area. None without anywidget.

    Parameters
    ----------
    widgets : module
        ipywidgets.

    Returns
    -------
    anywidget.AnyWidget or None
    """
    if importlib.util.find_spec("anywidget") is None:
        return None
    return _probe_class()(layout=widgets.Layout(width="100%", height="0px", margin="0"))


def _probe_class():
    """The probe's class (made once: anywidget registers its front end per class)."""
    global _PROBE
    if _PROBE is None:
        import anywidget
        import traitlets

        class WidthProbe(anywidget.AnyWidget):
            """Its box's width and the visible notebook's height, px, as the browser measures them."""

            _esm = _PROBE_ESM
            width = traitlets.Int(0).tag(sync=True)
            height = traitlets.Int(0).tag(sync=True)

        _PROBE = WidthProbe
    return _PROBE


_PROBE = None


class FollowWidth:
    """Keep an ipympl canvas at the size :func:`fitted_size` gives for what a probe measures.

    ``scale=False`` (the pad): the figure gets more or fewer pixels at its dpi, its text keeps
    its size. ``scale=True`` (the explorer, whose layout is made for its figure's shape): the
    whole picture is scaled, its dpi with it, as the explorer's PNG is scaled by the browser.

    Parameters
    ----------
    probe : WidthProbe
    figure : matplotlib Figure
        On an ipympl canvas.
    scale : bool, default False
    in_view : bool, default True
        Keep the canvas's height within the visible notebook's.
    **fit
        Passed to :func:`fitted_size` (``reserve``, ``least``, ``most``, ``margin``); the
        aspect is the figure's.

    Attributes
    ----------
    size : (int, int) or None
        The canvas's size (px) as last set; None until the probe has measured.
    """

    def __init__(self, probe, figure, *, scale=False, in_view=True, **fit):
        self.probe, self.figure, self.scale, self.in_view, self.fit = probe, figure, scale, in_view, fit
        width, height = figure.get_size_inches()
        self.inches, self.aspect = (width, height), height / width
        self.size = None
        probe.observe(self._measured, names=["width", "height"])

    def _measured(self, change=None):
        if self.probe.width <= 0:
            return
        height = self.probe.height if self.in_view and self.probe.height > 0 else None
        size = fitted_size(self.probe.width, height, aspect=self.aspect, **self.fit)
        if self.size is not None and max(abs(a - b) for a, b in zip(size, self.size)) < 2:
            return
        self.size = size
        canvas, figure = self.figure.canvas, self.figure
        if self.scale:         # the dpi that gives the figure this width at its size in inches
            figure._original_dpi = size[0] / self.inches[0]
            figure._set_dpi(canvas.device_pixel_ratio * figure._original_dpi, forward=False)
            size = (self.inches[0] * figure._original_dpi, self.inches[1] * figure._original_dpi)
        canvas.handle_resize({"width": size[0], "height": size[1]})
