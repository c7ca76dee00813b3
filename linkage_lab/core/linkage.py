"""The one linkage type: a four-bar, in normal form or placed in a user's frame.

One linkage type, :class:`Linkage`: a four-bar given by the eight numbers of docs/conventions.md's placed
form (O2, O4, r2, r3, r4, r5, theta_c, branch), from which everything is computed. A
:class:`FourBar` is a linkage in the paper's normal frame (O2 = 0, O4 = r1, r2 = 1); a
:class:`PlacedFourBar` is one moved into a user's units and frame by a
:class:`~linkage_lab.core.similarity.Similarity`, as four-bar-rs composes a normal form with a
placement: ``fourbar.moved(similarity)`` places a linkage (the one way to), and
``placed.to_fourbar()`` and ``placed.placement`` take it apart again. Every function of the core
takes either form; the joints themselves are solved by :mod:`linkage_lab.core.joints`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import KW_ONLY, dataclass

import numpy as np

from ..errors import LinkageError, NotALinkageError, UnassemblableError
from .checks import check_angle, check_angles, check_point, check_positive, describe_value, is_real_number
from .joints import _describe_ranges, _ranges_of, coupler_points, crank_angles
from .similarity import Similarity

#: The identity similarity (immutable), the default of :meth:`Linkage.moved`.
_IDENTITY = Similarity()

__all__ = ["PARAMETER_NAMES", "Linkage", "FourBar", "PlacedFourBar", "check_linkage"]


#: The paper's five variables, in its order (r2 = 1): ground, coupler, rocker, and where the
#: tracer point P sits on the coupler.
PARAMETER_NAMES = ("r1", "r3", "r4", "r5", "theta_c")


def _check_branch(branch):
    if not is_real_number(branch) or branch not in (-1, 1):
        raise LinkageError(f"branch must be -1 (the paper's Eq. 5) or +1, got {describe_value(branch)}")
    return int(branch)


class Linkage:
    """A four-bar in the plane: what :class:`FourBar` and :class:`PlacedFourBar` have in common.

    A linkage is its normal form (a FourBar, r2 = 1) moved by a similarity, its
    :attr:`placement`; a FourBar is the linkage at the identity placement (when r2 = 1). A
    subclass gives the eight numbers of the placed form of docs/conventions.md as attributes, ``O2``, ``O4``
    (complex), ``r2``, ``r3``, ``r4``, ``r5``, ``theta_c`` and ``branch``; everything else is
    computed from them in the same way for both forms.
    """

    @property
    def placed_numbers(self):
        """(O2, O4, r2, r3, r4, r5, theta_c, branch): the placed form, as
        :func:`~linkage_lab.core.joints.coupler_points` takes it."""
        return (self.O2, self.O4, self.r2, self.r3, self.r4, self.r5, self.theta_c, self.branch)

    @property
    def ground_length(self):
        """|O4 - O2|."""
        return abs(self.O4 - self.O2)

    @property
    def ground_angle(self):
        """arg(O4 - O2) in radians."""
        return float(np.angle(self.O4 - self.O2))

    @property
    def link_lengths(self):
        """[ground, crank, coupler, rocker]: ``[|O4 - O2|, r2, r3, r4]``, as
        :func:`~linkage_lab.core.grashof.grashof_type` takes them."""
        return [self.ground_length, self.r2, self.r3, self.r4]

    @property
    def placement(self):
        """Similarity: what moves :meth:`to_fourbar` onto this linkage.

        A placed four-bar is never mirrored with respect to its own normal form, so this is
        ``Similarity(offset=O2, rotation=ground_angle, scale=r2)``.
        """
        return Similarity(offset=self.O2, rotation=self.ground_angle, scale=self.r2)

    def to_fourbar(self):
        """The normal form: the FourBar (O2 = 0, O4 = r1, r2 = 1) of the same shape.

        Returns
        -------
        FourBar
        """
        s = self.r2
        return FourBar(self.ground_length / s, self.r3 / s, self.r4 / s, self.r5 / s,
                       self.theta_c, r2=1.0, branch=self.branch)

    def moved(self, similarity=_IDENTITY):
        """This linkage moved by a similarity: the one way a linkage is placed.

        The pivots go where the similarity sends them, the lengths are multiplied by its scale,
        and a mirror flips the branch and the sign of theta_c (docs/conventions.md).

        Parameters
        ----------
        similarity : Similarity, default the identity
            With the identity, the same linkage as a PlacedFourBar.

        Returns
        -------
        PlacedFourBar

        Examples
        --------
        >>> from linkage_lab import Similarity
        >>> placed = FourBar(3, 3, 2.5, 1, 5).moved(Similarity(offset=10 + 5j, rotation=0.5, scale=2.0))
        >>> placed.r2, placed.to_fourbar().r1
        (2.0, 3.0)
        """
        s = similarity
        return PlacedFourBar(s(self.O2), s(self.O4), s.scale * self.r2, s.scale * self.r3,
                             s.scale * self.r4, s.scale * self.r5,
                             -self.theta_c if s.mirror else self.theta_c,
                             branch=-self.branch if s.mirror else self.branch)

    def coupler_curve(self, *, n_points=360, angles=None):
        """The coupler curve (path of P) over one full crank turn, or at given crank angles.

        Parameters
        ----------
        n_points : int, default 360
            Equally spaced crank angles ``2 pi k / n_points`` (ignored when ``angles`` is given).
        angles : array_like, optional
            Absolute crank angles (of A - O2 from the x axis), in radians.

        Returns
        -------
        curve : complex ndarray of shape (n_points,), or of the shape of ``angles``

        Raises
        ------
        UnassemblableError
            If the linkage does not close at every crank angle; over a full turn the message
            names the ranges.
        """
        if angles is not None:
            P = coupler_points(*self.placed_numbers, check_angles("angles", angles))
            if np.isnan(P).any():
                raise UnassemblableError(f"the linkage {self} cannot be assembled at some of the given crank angles")
            return P
        t = crank_angles(n_points)
        P = coupler_points(*self.placed_numbers, t)
        bad = np.isnan(P)
        if bad.any():
            raise UnassemblableError(
                f"the linkage {self} cannot be assembled for crank angles "
                f"{_describe_ranges(_ranges_of(bad, t))}; its crank does not turn fully. "
                "Choose lengths that satisfy Grashof's condition with the crank shortest "
                "(see grashof_type), or use joint_positions to draw the part that exists."
            )
        return P

    def to_dict(self):
        """The JSON-ready dict of docs/conventions.md: O2 and O4 as [x, y] lists, lengths, theta_c, branch.

        Returns
        -------
        dict
            Keys ``O2``, ``O4``, ``r2``, ``r3``, ``r4``, ``r5``, ``theta_c``, ``branch``; read
            back by :meth:`PlacedFourBar.from_dict`.
        """
        return {
            "O2": [self.O2.real, self.O2.imag],
            "O4": [self.O4.real, self.O4.imag],
            "r2": self.r2,
            "r3": self.r3,
            "r4": self.r4,
            "r5": self.r5,
            "theta_c": self.theta_c,
            "branch": self.branch,
        }


def check_linkage(linkage, name="linkage"):
    """``linkage`` itself, if it is a :class:`Linkage` (a FourBar or a PlacedFourBar).

    Parameters
    ----------
    linkage : object
    name : str, default "linkage"
        The argument's name, for the message.

    Returns
    -------
    Linkage

    Raises
    ------
    NotALinkageError
        For anything else, such as the five numbers of :meth:`FourBar.from_params` (a
        LinkageError and a TypeError), naming the argument and what to pass.
    """
    if not isinstance(linkage, Linkage):
        hint = "; make one with FourBar.from_params" if np.ndim(linkage) == 1 and np.size(linkage) == 5 else ""
        raise NotALinkageError(f"{name} must be a FourBar or PlacedFourBar, got {describe_value(linkage)}{hint}")
    return linkage


@dataclass(frozen=True)
class FourBar(Linkage):
    """A four-bar in the paper's normalised frame: O2 = 0, O4 = r1, crank length r2.

    Parameters
    ----------
    r1, r3, r4 : float
        Ground, coupler and rocker lengths (positive, finite).
    r5 : float
        Distance from the crank pin A to the tracer point P.
    theta_c : float
        Angle of AP measured from the direction A->B, in radians.
    r2 : float, default 1.0
        Crank length; the paper fixes it at 1.
    branch : {-1, 1}, default -1
        Assembly: -1 is the paper's Eq. 5, ``arg(r4) = arg(r7) - psi``.

    Examples
    --------
    >>> from linkage_lab import PAPER_EXAMPLES
    >>> fb = FourBar(3, 3, 2.5, 1, 5)
    >>> fb.params.tolist(), fb == PAPER_EXAMPLES["example 2"]
    ([3.0, 3.0, 2.5, 1.0, 5.0], True)
    >>> from linkage_lab import grashof_type
    >>> grashof_type(fb).name
    'crank-rocker'
    """

    r1: float
    r3: float
    r4: float
    r5: float
    theta_c: float
    _: KW_ONLY
    r2: float = 1.0
    branch: int = -1

    def __post_init__(self):
        for name in ("r1", "r2", "r3", "r4", "r5"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name), error=LinkageError))
        object.__setattr__(self, "theta_c", check_angle("theta_c", self.theta_c, error=LinkageError))
        object.__setattr__(self, "branch", _check_branch(self.branch))

    @property
    def params(self):
        """ndarray of shape (5,): the paper's variables, in the order of :data:`PARAMETER_NAMES`."""
        return np.array([getattr(self, name) for name in PARAMETER_NAMES])

    @classmethod
    def from_params(cls, params, *, branch=-1, r2=1.0):
        """Build a FourBar from ``(r1, r3, r4, r5, theta_c)``.

        Parameters
        ----------
        params : array_like of 5 numbers
            ``(r1, r3, r4, r5, theta_c)``, in any shape that holds five (such as (1, 5)).
        branch : {-1, 1}, default -1
        r2 : float, default 1.0

        Returns
        -------
        FourBar

        Raises
        ------
        LinkageError
            Unless ``params`` holds five real numbers (text such as ``"2.5"`` is refused too).
        """
        def refusal():
            return LinkageError(f"params must be the five numbers (r1, r3, r4, r5, theta_c), got {params!r}")

        try:
            values = np.asarray(params)
        except ValueError:  # numpy >= 1.24 refuses ragged nested lists
            raise refusal() from None
        if values.dtype.kind not in "iuf":
            raise refusal()
        params = values.astype(float).ravel()
        if params.shape != (5,):
            raise LinkageError(
                f"params must hold the five numbers (r1, r3, r4, r5, theta_c), got shape {params.shape}"
            )
        return cls(*params.tolist(), r2=r2, branch=branch)

    @property
    def O2(self):
        """The crank's ground pivot: the origin."""
        return 0j

    @property
    def O4(self):
        """The rocker's ground pivot: ``r1`` on the real axis."""
        return complex(self.r1)

    def mirrored(self):
        """The mirror image (about the ground line): branch and the sign of theta_c flip.

        Returns
        -------
        FourBar
        """
        return FourBar(self.r1, self.r3, self.r4, self.r5, -self.theta_c, r2=self.r2, branch=-self.branch)

    def placed(self, *, translation=0.0, rotation=0.0, scale=1.0, mirror=False):
        """This linkage moved into a user's frame: ``moved(Similarity(translation, rotation, scale, mirror))``.

        Parameters
        ----------
        translation : complex, default 0
            Where O2 goes (the similarity's offset).
        rotation : float, default 0
        scale : float, default 1
        mirror : bool, default False

        Returns
        -------
        PlacedFourBar
        """
        return self.moved(Similarity(translation, rotation, scale, mirror))


@dataclass(frozen=True)
class PlacedFourBar(Linkage):
    """A four-bar in the user's units and frame (the placed form of docs/conventions.md).

    For every crank angle t: ``A = O2 + r2 exp(i t)``; B is on circle(A, r3) and
    circle(O4, r4) with ``arg(B - O4) = arg(A - O4) + branch * psi``; and
    ``P = A + r5 exp(i (arg(B - A) + theta_c))``.

    Parameters
    ----------
    O2, O4 : complex
        Ground pivots of the crank and the rocker.
    r2, r3, r4, r5 : float
    theta_c : float
    branch : {-1, 1}

    Examples
    --------
    >>> from linkage_lab import Similarity
    >>> placed = FourBar(3, 3, 2.5, 1, 5).moved(Similarity(offset=10 + 5j, rotation=0.5, scale=2.0))
    >>> PlacedFourBar.from_dict(placed.to_dict()) == placed
    True
    """

    O2: complex
    O4: complex
    r2: float
    r3: float
    r4: float
    r5: float
    theta_c: float
    _: KW_ONLY
    branch: int = -1

    def __post_init__(self):
        for name in ("O2", "O4"):
            object.__setattr__(self, name, check_point(name, getattr(self, name), error=LinkageError))
        for name in ("r2", "r3", "r4", "r5"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name), error=LinkageError))
        if self.O2 == self.O4:
            raise LinkageError(f"the ground pivots O2 and O4 coincide at {self.O2}; "
                               "the ground link must have length > 0")
        object.__setattr__(self, "theta_c", check_angle("theta_c", self.theta_c, error=LinkageError))
        object.__setattr__(self, "branch", _check_branch(self.branch))

    @classmethod
    def from_dict(cls, d):
        """Inverse of :meth:`~Linkage.to_dict`.

        Parameters
        ----------
        d : mapping
            the placed four-bar of docs/conventions.md: ``O2`` and ``O4`` as ``[x, y]``, ``r2``..``r5``,
            ``theta_c`` and (optionally, default -1) ``branch``.

        Returns
        -------
        PlacedFourBar

        Raises
        ------
        LinkageError
            Naming a missing or bad key.
        """
        if not isinstance(d, Mapping):
            raise LinkageError(f"a placed four-bar must be a dict with keys O2, O4, r2, r3, r4, r5, "
                               f"theta_c and branch, got {d!r}")
        try:
            O2, O4 = (_pair_as_point(name, d[name]) for name in ("O2", "O4"))
            return cls(O2, O4, d["r2"], d["r3"], d["r4"], d["r5"], d["theta_c"], branch=d.get("branch", -1))
        except KeyError as exc:
            raise LinkageError(f"a placed four-bar needs the key {exc.args[0]!r}") from None


def _pair_as_point(name, value):
    """``[x, y]`` as the complex number x + iy, or LinkageError naming the key."""
    try:
        x, y = (float(c) for c in value)
    except (TypeError, ValueError):
        raise LinkageError(f"{name} must be a pair [x, y] of numbers, got {value!r}") from None
    return check_point(name, complex(x, y), error=LinkageError)
