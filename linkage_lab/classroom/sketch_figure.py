"""The drawing pad's figure: a :class:`~linkage_lab.classroom.sketch_state.SketchState` drawn on one axes.

Every artist is made once and updated in place; nothing here knows about widgets.

Examples
--------
>>> from linkage_lab.classroom.backend import new_figure
>>> from linkage_lab.classroom.sketch_state import SketchState
>>> view = SketchFigure(new_figure("none", (6.4, 6.2), 90))
>>> view.show(SketchState())
>>> view.artists["message"].get_text()
'press, drag and release to draw a closed curve'
"""

from __future__ import annotations

import io
import textwrap

import numpy as np

from ..core.motion import joint_positions
from ..plotting.base import to_xy
from ..plotting.live import LiveLinkage
from .sketch_state import PAD_LIMITS

__all__ = ["SketchFigure"]

#: Crank angles on the drawn coupler curve.
CURVE_POINTS = 360
#: The data of an artist that shows nothing.
_NOWHERE = [complex(np.nan, np.nan)]
#: The axes' margins in the figure, inches (left, bottom, right, top): room for the ticks, the
#: axis labels and three lines of the message, whatever the figure's size (it follows the
#: notebook's width) and dpi (text in points keeps its room in inches).
MARGINS = (0.73, 0.59, 0.11, 0.62)
#: Font size of the pad's text, points (15 px at the pad's 90 dpi).
FONT_SIZE = 12


class SketchFigure:
    """A :class:`SketchState` drawn on one axes, every artist made once and updated in place.

    Kept strokes before the current one are light grey; the current stroke is black, with its
    points; the stroke being drawn is dark grey. The linkage is a
    :class:`linkage_lab.plotting.LiveLinkage` (its coupler curve blue); of an open path, the
    part of the coupler curve traced between the first and the last point is green.

    The view is the pad (0 to 10 pad units both ways) and stays so whatever is drawn, the mode
    or an undo: the stroke keeps the size it was drawn at, and the pad's coordinates under the
    next stroke never change. A linkage larger than the pad is drawn partly outside the view
    (:attr:`beyond` says so); ``show(..., whole=True)`` zooms out to show all of it.

    Parameters
    ----------
    figure : matplotlib Figure
        Empty; gets one axes.
    fontsize : float, default FONT_SIZE
        Of the labels, ticks and the message, points.

    Attributes
    ----------
    figure, ax
    fontsize : float
    message_width : int
        Characters per line of the message drawn above the axes (for the axes' width).
    artists : dict
        ``"old_strokes"``, ``"stroke"``, ``"drawing"``, ``"traced"``, ``"message"`` and
        ``"linkage"`` (the LiveLinkage's artists dict).
    beyond : bool
        Whether the linkage shown reaches beyond the pad's view.
    """

    def __init__(self, figure, fontsize=FONT_SIZE):
        self.figure = figure
        self.fontsize = fontsize
        self.ax = ax = figure.add_axes((0, 0, 1, 1))
        ax.set_xlim(*PAD_LIMITS)
        ax.set_ylim(*PAD_LIMITS)
        ax.set_aspect("equal", adjustable="box")
        ax.set_autoscale_on(False)
        ax.set_xlabel("x (pad units)", fontsize=fontsize)
        ax.set_ylabel("y (pad units)", fontsize=fontsize)
        ax.tick_params(labelsize=fontsize - 1)
        ax.grid(True, color="0.92")
        self.beyond = False

        def line(**style):
            return ax.plot([np.nan], [np.nan], **style)[0]

        self.live = LiveLinkage(ax, fontsize=fontsize)
        self.artists = {
            "old_strokes": line(color="0.78", lw=1.5, zorder=1, gid="old_strokes"),
            "stroke": line(color="k", lw=1.0, marker=".", ms=4, zorder=4.5, gid="stroke"),
            "drawing": line(color="0.25", lw=2.0, zorder=9, gid="drawing"),
            "traced": line(color="C2", lw=4.0, alpha=0.7, zorder=5.2, gid="traced_interval"),
            "message": ax.text(0.0, 1.015, "", transform=ax.transAxes, va="bottom", ha="left",
                               fontsize=fontsize - 1, gid="message"),
            "linkage": self.live.artists,
        }
        self._linkage = None
        self._linkage_artists = [a for key, a in self.live.artists.items() if key != "labels"]
        self._linkage_artists += list(self.live.artists["labels"].values())
        self._message = ""
        self.place()
        figure.canvas.mpl_connect("resize_event", lambda event: self.place())

    def place(self):
        """Put the axes, a square, in the figure within :data:`MARGINS`, and wrap the message to its width.

        Called again when the canvas changes size.
        """
        width, height = self.figure.get_size_inches()
        left, bottom, right, top = MARGINS
        side = max(min(width - left - right, height - bottom - top), 0.5)
        x0 = left + (width - left - right - side) / 2
        self.ax.set_position((x0 / width, bottom / height, side / width, side / height))
        # characters of the message's size (a point smaller) per line: about 0.55 of its size wide
        self.message_width = max(int(72 * side / (0.55 * (self.fontsize - 1))), 20)
        self._wrap_message()

    def _wrap_message(self):
        self.artists["message"].set_text("\n".join(textwrap.wrap(self._message, self.message_width)))

    def show(self, state, *, crank_angle=0.0, reveal=True, whole=False):
        """Draw ``state``: the strokes, the message, and the linkage at ``crank_angle`` (radians).

        Parameters
        ----------
        state : SketchState
        crank_angle : float, default 0.0
        reveal : bool, default True
            Show the linkage; False hides it (the class guesses first).
        whole : bool, default False
            Zoom out to show all of the linkage, if it reaches beyond the pad; else the view
            is the pad's.
        """
        a = self.artists
        old = [np.append(s.points, np.nan) for s in state.strokes[:-1]]
        a["old_strokes"].set_data(*to_xy(np.concatenate(old) if old else _NOWHERE))
        current = state.current
        a["stroke"].set_data(*to_xy(_NOWHERE if current is None else current.points))
        self.show_drawing(state.drawing or [])
        self._message = state.message
        self._wrap_message()
        a["message"].set_color("C3" if state.problem else "0.15")
        result = state.result
        self._linkage = None if result is None or not reveal else result.placed
        traced, linkage = _NOWHERE, []
        if self._linkage is not None:
            cycle = joint_positions(self._linkage, n_points=CURVE_POINTS)
            self.live.show_cycle(cycle)
            linkage = np.concatenate([[cycle.O2, cycle.O4], cycle.A, cycle.B, cycle.P])
            if result.crank_interval is not None:
                traced = self._linkage.coupler_curve(angles=np.linspace(*result.crank_interval, 200))
            self.show_pose(crank_angle)
        self.beyond = self._frame(linkage, whole)
        a["traced"].set_data(*to_xy(traced))
        for artist in self._linkage_artists:
            artist.set_visible(self._linkage is not None)

    def _frame(self, points, whole):
        """Set the view: the pad's limits, or (``whole``) square ones that also hold ``points`` with a margin.

        Returns whether ``points`` (the linkage) reach beyond the pad.
        """
        z = np.asarray(points, dtype=complex)
        z = z[np.isfinite(z)]
        low, high = PAD_LIMITS
        x0, x1, y0, y1 = low, high, low, high
        if z.size:
            x0, x1 = min(low, z.real.min()), max(high, z.real.max())
            y0, y1 = min(low, z.imag.min()), max(high, z.imag.max())
        beyond = (x0, x1, y0, y1) != (low, high, low, high)
        if beyond and whole:
            half = 0.52 * max(x1 - x0, y1 - y0)
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
            x0, x1, y0, y1 = cx - half, cx + half, cy - half, cy + half
        else:
            x0, x1, y0, y1 = low, high, low, high
        self.ax.set_xlim(x0, x1)
        self.ax.set_ylim(y0, y1)
        return beyond

    def show_drawing(self, points):
        """Only the stroke being drawn changes (cheap, for every mouse move).

        Parameters
        ----------
        points : sequence of complex
            Empty when no stroke is being drawn.
        """
        self.artists["drawing"].set_data(*to_xy(points if len(points) else _NOWHERE))

    def show_pose(self, crank_angle):
        """Put the links at ``crank_angle`` (radians); nothing while no linkage is shown.

        Parameters
        ----------
        crank_angle : float
        """
        if self._linkage is not None:
            here = joint_positions(self._linkage, angles=[crank_angle])
            self.live.move(here.A[0], here.B[0], here.P[0])

    def png(self):
        """The figure as PNG bytes (a full draw).

        Returns
        -------
        bytes
        """
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png")
        return buffer.getvalue()
