"""Roberts-Chebyshev cognates: three different four-bars that trace the same coupler curve.

With complex vectors, write the original as ``a = A - O2`` (crank), ``b = B - A`` (coupler),
``c = B - O4`` (rocker) and the tracer point ``P = A + w b`` with ``w = (r5 / r3) exp(i theta_c)``.
Substituting the loop ``O2 + a + b = O4 + c`` into P gives the two other ways of reaching P:

* the third ground pivot ``O7 = O2 + w (O4 - O2)`` (triangle O2 O4 O7 similar to A B P);
* cognate 2 (pivots O2, O7): ``P = O2 + w b + a``, a link ``O2 A2 = w b``, a coupler with
  ``A2 P = a`` and ``A2 C = w a``, a rocker ``O7 C = w c``;
* cognate 3 (pivots O7, O4): ``P = O7 + (1 - w) a + w c``, a link ``O7 C3 = (1 - w) a`` that
  turns with the original crank, a coupler with ``C3 P = w c`` and ``C3 B3 = -(1 - w) c``, a
  rocker ``O4 B3 = -(1 - w) b``.

Cognate 3's input link turns with the original crank, so a crank-rocker's cognate 3 is a
crank-rocker too; cognate 2's ground links turn with the original coupler and rocker (which
only rock), so it is a double-rocker whose coupler turns fully. Driven by its rocking input
link, cognate 2 passes through toggle positions where it changes assembly branch; its
``branch`` is the one it has at the original's crank angle 0.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import UnassemblableError
from .checks import check_angle
from .linkage import PlacedFourBar, check_linkage
from .motion import joint_positions

__all__ = ["cognates", "third_cognate", "cognate_crank_offsets", "cognates_at"]


def _branch_of(O4, A, B):
    """The placed form's branch: the sign of the turn from A - O4 to B - O4 (broadcasts)."""
    return np.where(((B - O4) * np.conj(A - O4)).imag > 0, 1, -1)


def _ratio(r3, r5, theta_c):
    """w = (P - A) / (B - A) = (r5 / r3) exp(i theta_c): where the tracer point sits on the coupler."""
    return r5 / r3 * np.exp(1j * theta_c)


def third_cognate(O2, O4, r2, r3, r4, r5, theta_c, A, B):
    """Cognate 3 (pivots O7, O4), the crank-rocker cognate, of linkages at one of their positions.

    Vectorised: the arguments are placed numbers, as :func:`~linkage_lab.core.joints.coupler_points`
    takes them, and they broadcast, so one call builds the cognates of many linkages.

    Parameters
    ----------
    O2, O4 : complex or array_like of complex
        The original's ground pivots.
    r2, r3, r4, r5, theta_c : float or array_like
        The original's lengths and tracer angle.
    A, B : complex or array_like of complex
        The original's crank and coupler pins at one position (:func:`cognates` takes crank
        angle 0), which decide the cognate's branch.

    Returns
    -------
    tuple of (O2, O4, r2, r3, r4, r5, theta_c, branch)
        Cognate 3's placed numbers: its crank's pivot is O7 and its branch the one it has
        there; NaN (and branch -1) where B is NaN.
    """
    w = _ratio(r3, r5, theta_c)
    O7 = O2 + w * (O4 - O2)
    C3 = O7 + (1 - w) * (A - O2)      # its crank pin: its crank (1 - w) a turns with the original's a
    B3 = C3 - (1 - w) * (B - O4)      # its coupler pin
    k = abs(1 - w)
    return O7, O4, k * r2, k * r4, k * r3, abs(w) * r4, np.angle(-w / (1 - w)), _branch_of(O4, C3, B3)


def cognates(linkage):
    """The three Roberts-Chebyshev cognates (the original first) in the original's frame.

    Parameters
    ----------
    linkage : FourBar or PlacedFourBar
        Must assemble at crank angle 0 of its own placed form (any crank-rocker does).

    Returns
    -------
    list of PlacedFourBar
        ``[original, cognate 2 (pivots O2, O7), cognate 3 (pivots O7, O4)]``. All three trace
        the same coupler curve over the original's motion; use
        :func:`~linkage_lab.core.grashof.grashof_type` to see which can be driven by a
        full-turning crank. See :func:`cognate_crank_offsets` for how their input angles follow
        the original's.

    Examples
    --------
    >>> from linkage_lab import PAPER_EXAMPLES, grashof_type
    >>> [grashof_type(c).name for c in cognates(PAPER_EXAMPLES["example 2"])]
    ['crank-rocker', 'double-rocker', 'crank-rocker']
    """
    original = check_linkage(linkage).moved()
    pos = joint_positions(original, angles=[0.0])
    A, B = pos.A[0], pos.B[0]
    if np.isnan(B):
        raise UnassemblableError(f"the linkage {original} does not assemble at crank angle 0; "
                                 "its cognates are built from that position")
    *numbers, branch = third_cognate(*original.placed_numbers[:7], A, B)
    third = PlacedFourBar(*numbers, branch=branch)
    O2, O7 = original.O2, third.O2
    w = _ratio(original.r3, original.r5, original.theta_c)
    a, b = A - O2, B - A
    # cognate 2: crank pin A2 = O2 + w b, coupler pin C = A2 + w a, tracer P = A2 + a
    A2, C2 = O2 + w * b, O2 + w * b + w * a
    second = PlacedFourBar(O2, O7, abs(w) * original.r3, abs(w) * original.r2, abs(w) * original.r4,
                           original.r2, float(np.angle(1 / w)), branch=_branch_of(O7, A2, C2))
    return [original, second, third]


def cognate_crank_offsets(linkage):
    """How the cognates' input angles follow the original crank angle t.

    Parameters
    ----------
    linkage : FourBar or PlacedFourBar

    Returns
    -------
    offset3 : float
        Cognate 3's crank angle is ``t + offset3`` (its crank is ``(1 - w) a``).

    Notes
    -----
    Cognate 2's input link is ``w b = P - A``, parallel to A->P on the original coupler, so
    its angle is not a fixed offset of t; its positions follow from the original's joints.
    """
    linkage = check_linkage(linkage)
    return float(np.angle(1 - _ratio(linkage.r3, linkage.r5, linkage.theta_c)))


def cognates_at(linkage, crank_angle):
    """The three cognates posed so that their tracer points coincide when the original's crank is at ``crank_angle``.

    Parameters
    ----------
    linkage : FourBar or PlacedFourBar
        The original.
    crank_angle : float
        The original's crank angle t, in radians (finite).

    Returns
    -------
    list of (linkage, float)
        ``[(original, t), (cognate 2, its input angle), (cognate 3, t + offset3)]``: each
        cognate with the input angle to draw it at. Cognate 2's input link is ``P - A``, so its
        angle is ``arg(P - A)``, and it can pass its toggle positions, so its assembly branch is
        the one (of the two) that puts its tracer point on the original's.

    See Also
    --------
    cognates, cognate_crank_offsets

    Examples
    --------
    >>> from linkage_lab import PAPER_EXAMPLES, joint_positions
    >>> posed = cognates_at(PAPER_EXAMPLES["example 2"], 1.0)
    >>> P = [joint_positions(c, angles=[t]).P[0] for c, t in posed]
    >>> bool(abs(P[1] - P[0]) < 1e-9 and abs(P[2] - P[0]) < 1e-9)
    True
    """
    crank_angle = check_angle("crank_angle", crank_angle)
    family = cognates(linkage)
    original = joint_positions(family[0], angles=[crank_angle])
    angle_2 = float(np.angle(original.P[0] - original.A[0]))
    both = [dataclasses.replace(family[1], branch=b) for b in (-1, 1)]
    gaps = [abs(joint_positions(c, angles=[angle_2]).P[0] - original.P[0]) for c in both]
    return [(family[0], float(crank_angle)), (both[int(np.nanargmin(gaps))], angle_2),
            (family[2], float(crank_angle) + cognate_crank_offsets(linkage))]
