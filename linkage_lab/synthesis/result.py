"""What a synthesis returns: :class:`Synthesis`, the same type for every kind of target."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from ..core.grashof import grashof_type
from ..core.linkage import PARAMETER_NAMES, FourBar, PlacedFourBar

__all__ = ["Synthesis"]


@dataclass
class Synthesis:
    """What :func:`synthesize` found.

    Attributes
    ----------
    method : str
    points : complex ndarray
        The given points, in the user's frame.
    target_curve : complex ndarray
        The smooth closed curve made from them (user's frame).
    proposal : FourBar or None
        The network's proposal (normalised); None for a method without one.
    refined : FourBar or None
        The winning start after refinement on descriptors (normalised); None if not refined.
    fourbar : FourBar
        The final linkage in normal form (r2 = 1), same shape as ``placed``.
    placed : PlacedFourBar
        The final linkage in the user's units and frame.
    descriptor_error : float
        RMS difference of the 2m descriptors, result against target (NaN if the result's
        coupler curve is not simple, which only the paper's pipeline can return).
    shape_distance : float
        :func:`shape_distance` of the coupler curve to the target curve.
    rms_error : float
        RMS distance from the given points to the coupler curve, user's units.
    rms_error_relative : float
        The same divided by the points' RMS radius.
    timings : dict
        Seconds spent per stage and in total.
    n_starts : int
        Starting four-bars refined and placed (the search stops early once one is good).
    mode : str
        "closed" or "partial" (see :data:`MODES`).
    crank_interval : (float, float) or None
        Of a partial path: the crank angles (radians, user's frame) at the first and the last
        point; the coupler point passes the points in order while the crank turns from the
        first angle to the second (the way the sign of their difference says). None if closed.
    warnings : tuple of str
        What was warned about the result: a constraint (``max_size``, ``bounds``) that no fit
        found meets, no exact fit through precision points, a result far from the target, how
        far, and why that may be (see :mod:`.diagnosis`); empty for a good one.
    crank_angles : ndarray of shape (N,) or None
        The crank angle at each given point, radians in [0, 2 pi), measured counterclockwise
        from the ground line O2 -> O4: the prescribed or fitted angle of precision points and
        of an open path kept in order, else the angle of the point's nearest coupler point.
    """

    method: str
    points: np.ndarray
    target_curve: np.ndarray
    proposal: FourBar | None
    refined: FourBar
    fourbar: FourBar
    placed: PlacedFourBar
    descriptor_error: float
    shape_distance: float
    rms_error: float
    rms_error_relative: float
    timings: dict = field(default_factory=dict)
    n_starts: int = 0
    mode: str = "closed"
    crank_interval: tuple | None = None
    warnings: tuple = ()
    crank_angles: np.ndarray | None = None

    @property
    def grashof(self):
        """Grashof type of the result (a crank-rocker by construction)."""
        return grashof_type(self.placed)

    def coupler_curve(self, *, n_points=720):
        """The result's coupler curve in the user's frame.

        Parameters
        ----------
        n_points : int, default 720

        Returns
        -------
        curve : complex ndarray of shape (n_points,)
        """
        return self.placed.coupler_curve(n_points=n_points)

    def to_dict(self):
        """JSON-ready summary; ``["placed"]`` is the placed four-bar of docs/conventions.md.

        Returns
        -------
        dict
        """
        def fourbar_dict(fb):
            return None if fb is None else dict(zip(PARAMETER_NAMES, fb.params.tolist()), branch=fb.branch)
        return {
            "method": self.method,
            "placed": self.placed.to_dict(),
            "fourbar": fourbar_dict(self.fourbar),
            "proposal": fourbar_dict(self.proposal),
            "refined": fourbar_dict(self.refined),
            "grashof_type": self.grashof.name,
            "errors": {   # NaN (a non-simple result) becomes None, JSON's null
                "descriptor_error": None if np.isnan(self.descriptor_error) else self.descriptor_error,
                "shape_distance": None if np.isnan(self.shape_distance) else self.shape_distance,
                "rms_point_error": self.rms_error,
                "rms_point_error_relative": self.rms_error_relative,
            },
            "n_points": int(self.points.size),
            "n_starts": self.n_starts,
            "mode": self.mode,
            "crank_interval": None if self.crank_interval is None else [float(a) for a in self.crank_interval],
            "crank_angles": None if self.crank_angles is None else [float(a) for a in self.crank_angles],
            "timings_s": dict(self.timings),
            "warnings": list(self.warnings),
        }

    def to_json(self, *, indent=2):
        """:meth:`to_dict` as a JSON string.

        Parameters
        ----------
        indent : int or None, default 2
            As for :func:`json.dumps`.

        Returns
        -------
        str
        """
        return json.dumps(self.to_dict(), indent=indent)

    def plot(self, *, ax=None, crank_angle=0.0):
        """The given points, the target curve, the coupler curve and the linkage.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            A new figure is made when None.
        crank_angle : float, default 0.0
            Where the linkage is drawn, radians.

        Returns
        -------
        ax : matplotlib Axes
        """
        from ..plotting import draw_linkage

        ax = draw_linkage(self.placed, crank_angle=crank_angle, ax=ax, label="synthesised coupler curve")
        ax.plot(self.target_curve.real, self.target_curve.imag, ":", color="0.4", lw=1, label="target curve")
        ax.plot(self.points.real, self.points.imag, "o", ms=4, mfc="none", color="k", label="given points")
        ax.set_title(f"{self.method}: RMS point error {self.rms_error_relative:.2%} of the RMS radius")
        ax.legend(loc="best", fontsize="small")
        return ax
