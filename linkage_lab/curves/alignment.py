"""Laying one curve onto another: the Procrustes core, the best similarity, the paper's
superposition, and the shape distance that follows from them."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy import optimize

from ..core.checks import check_flag, check_size
from ..core.similarity import Similarity
from ..errors import CurveError
from .distances import distances_to_curve, rms_point_error
from .input import as_curve, as_points
from .measures import _unit_sized, principal_moments, rms_radius
from .resampling import resample_by_arc_length

__all__ = ["ProcrustesFit", "procrustes", "best_similarity", "align", "superpose", "shape_distance", "ALIGN_BYTES"]

#: Working memory of :func:`shape_distance` and :func:`best_similarity` per sample, in bytes
#: (measured: about 350).
ALIGN_BYTES = 500


class ProcrustesFit(NamedTuple):
    """The least-squares similarity of corresponding samples (:func:`procrustes`)."""

    #: Sum of squared gaps after the fit, relative to the reference's sum of squares about its mean.
    gap: float
    #: ``scale * exp(i rotation)`` of the similarity.
    factor: complex
    #: Where the origin goes.
    offset: complex
    #: Whether the samples were mirrored (``conj``) first.
    mirror: bool
    #: Whether the samples were taken in the reverse order.
    backwards: bool


def procrustes(samples, reference, *, mirror=False, reverse=False):
    """The similarity that lays samples onto corresponding reference samples best (complex Procrustes).

    ``reference[j] ~ offset + factor * s[j]``, with ``s`` the samples (mirrored and reversed as
    the result says), in the least-squares sense: ``factor = <s0, r0> / <s0, s0>`` for the samples
    ``s0`` and the reference ``r0`` about their means.

    Parameters
    ----------
    samples, reference : complex ndarray of shape (n,)
        Corresponding points (``samples[j]`` goes to ``reference[j]``).
    mirror : bool, default False
        Also try the mirror image ``conj(samples)``.
    reverse : bool, default False
        Also try the samples in the reverse order, ``samples[::-1]``.

    Returns
    -------
    ProcrustesFit
        ``(gap, factor, offset, mirror, backwards)`` of the best of the variants tried (the
        first of equals, in the order: as given, backwards, mirrored, mirrored backwards).
        ``gap`` is ``sum |r0 - factor s0|**2 / sum |r0|**2``: 0 for a perfect fit, 1 for none.

    Raises
    ------
    CurveError
        If either holds NaN or inf or is not points, if they differ in length, or if the
        samples or the reference are all one point (no similarity is then determined).

    See Also
    --------
    best_similarity : curves that do not correspond point by point.

    Examples
    --------
    >>> square = np.array([0, 1, 1 + 1j, 1j])
    >>> fit = procrustes(square, 5 + 2j * np.conj(square), mirror=True)
    >>> round(fit.gap, 12), complex(np.round(fit.factor, 12)), complex(np.round(fit.offset, 12)), fit.mirror
    (0.0, 2j, (5+0j), True)
    """
    samples, reference = _corresponding(samples, reference)
    r0 = reference - reference.mean()
    norm_r = np.vdot(r0, r0).real
    best = None
    for flip in (False, True) if mirror else (False,):
        for backwards in (False, True) if reverse else (False,):
            c = np.conj(samples) if flip else samples
            c = c[::-1] if backwards else c
            c0 = c - c.mean()
            factor = np.vdot(c0, r0) / np.vdot(c0, c0).real
            gap = float(np.sum(np.abs(r0 - factor * c0) ** 2) / norm_r)
            if best is None or gap < best.gap:
                best = ProcrustesFit(gap, complex(factor), complex(reference.mean() - factor * c.mean()),
                                     flip, backwards)
    return best


def _corresponding(samples, reference):
    """:func:`procrustes`'s two point sets, checked: finite, of one length, neither all one point."""
    samples = as_points(samples, "points", min_points=2)
    reference = as_points(reference, "points", min_points=2)
    if samples.size != reference.size:
        raise CurveError(f"procrustes needs corresponding points: got {samples.size} samples and "
                         f"{reference.size} reference points")
    for name, z in (("samples", samples), ("reference", reference)):
        if np.all(z == z[0]):
            raise CurveError(f"procrustes: the {name} are all one point, which fixes no similarity")
    return samples, reference


def best_similarity(curve, reference, mirror=True, n_points=256):
    """The similarity that best lays ``curve`` onto ``reference`` (complex Procrustes).

    Both are resampled by arc length to ``n_points`` points. Over every cyclic shift, both
    directions and (if ``mirror``) the mirror image, the least-squares similarity is found
    with one FFT cross-correlation each; the best shift is then refined to a fraction of a
    sample, so that the answer does not depend on where the samples happen to fall.

    Parameters
    ----------
    curve, reference : complex (n,) or real (n, 2)
    mirror : bool, default True
        Allow the mirror image.
    n_points : int, default 256

    Returns
    -------
    similarity : Similarity
    residual : float
        RMS gap between corresponding samples, relative to the reference's RMS radius.
    """
    z = as_curve(curve)
    n_points = check_size("n_points", n_points, 4, bytes_each=ALIGN_BYTES)
    mirror = check_flag("mirror", mirror)
    r = resample_by_arc_length(reference, n_points)
    r0 = r - r.mean()
    candidates = []
    for flip in (False, True) if mirror else (False,):
        for variant in ((np.conj(z) if flip else z), (np.conj(z) if flip else z)[::-1]):
            c0 = resample_by_arc_length(variant, n_points)
            c0 = c0 - c0.mean()
            # corr[k] = sum_j conj(c0[j]) r0[j + k]: r0 shifted by k against c0
            corr = np.fft.ifft(np.conj(np.fft.fft(c0)) * np.fft.fft(r0))
            k = int(np.argmax(np.abs(corr)))
            norm = np.vdot(c0, c0).real
            gap = 1 - np.abs(corr[k]) ** 2 / (norm * np.vdot(r0, r0).real)
            # what being up to half a sample off can cost: a quarter of one step's energy
            half_step = np.sum(np.abs(np.roll(c0, -1) - c0) ** 2) / (4 * norm)
            candidates.append((gap, half_step, flip, variant, k))
    # A variant can beat the best integer-shift fit after the sub-sample refinement only if
    # its integer-shift gap is within the half-sample cost of it (nearly symmetric shapes):
    # refine all of those and keep the best refined fit.
    best_integer_gap = min(c[0] for c in candidates)
    best = None
    for gap, half_step, flip, variant, k in candidates:
        if gap > best_integer_gap + 2 * half_step:
            continue

        def gap_at(u, variant=variant, k=k):
            return procrustes(resample_by_arc_length(variant, n_points, start=-(k + u) / n_points), r).gap

        u = optimize.minimize_scalar(gap_at, bounds=(-1, 1), method="bounded",
                                     options={"xatol": 1e-5}).x
        u = u if gap_at(u) < gap_at(0.0) else 0.0
        shifted = resample_by_arc_length(variant, n_points, start=-(k + u) / n_points)
        refined, factor, offset, _, _ = procrustes(shifted, r)
        if best is None or refined < best[0]:
            best = (refined, factor, offset, flip)
    gap, factor, offset, flip = best
    return Similarity.from_factor(complex(factor), complex(offset), mirror=flip), float(np.sqrt(max(gap, 0.0)))


def _wire_moments(z):
    """Length-weighted centroid and complex second moment of a closed polygon (as a uniform wire),
    and its length (:func:`principal_moments` of the sides' midpoints, weighted by their lengths)."""
    side = np.abs(np.roll(z, -1) - z)
    centre, moment, _ = principal_moments((z + np.roll(z, -1)) / 2, side)
    return centre, moment, side.sum()


def align(curve, reference, *, mirror=True):
    """``curve`` moved by the similarity that lays it best onto ``reference`` (see :func:`best_similarity`).

    Parameters
    ----------
    curve, reference : complex ndarray of shape (n,) or real ndarray of shape (n, 2)
        Closed curves; they need not have the same number of points.
    mirror : bool, default True
        Allow the mirror image.

    Returns
    -------
    complex ndarray of shape (n,)
        Every point of ``curve``, moved (shifted, turned, scaled, perhaps mirrored).

    See Also
    --------
    best_similarity, superpose, shape_distance

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    >>> ellipse = 2 * np.cos(t) + 1j * np.sin(t)
    >>> moved = 5 + 3j + 0.5j * ellipse
    >>> bool(np.max(np.abs(align(moved, ellipse) - ellipse)) < 1e-9)
    True
    """
    similarity, _ = best_similarity(curve, reference, mirror=mirror)
    return similarity(as_curve(curve))


def superpose(curve, reference, mirror=False):
    """Lay ``curve`` over ``reference`` the way the paper does (after Buskiewicz et al. 2009).

    Translate so that the centroids coincide, rotate so that the principal axes match, scale
    so that the lengths (perimeters) match. The axes fix the rotation only up to 180 degrees;
    the better of the two fits (smaller RMS gap, see :func:`distances_to_curve`) is taken.

    Parameters
    ----------
    curve, reference : complex (n,) or real (n, 2)
    mirror : bool or "best", default False
        True lays the mirror image of ``curve``; "best" tries both and keeps the better fit
        (the paper's "flipping the four-bar", section 4).

    Returns
    -------
    complex ndarray
        The transformed ``curve``.
    """
    z = as_curve(curve)
    ref = as_curve(reference)
    c_r, m_r, len_r = _wire_moments(ref)
    fits = []
    for flip in (False, True) if mirror == "best" else (bool(mirror),):
        base = np.conj(z) if flip else z
        c_z, m_z, len_z = _wire_moments(base)
        rotation = np.exp(0.5j * (np.angle(m_r) - np.angle(m_z)))
        for turn in (rotation, -rotation):
            placed = c_r + turn * (base - c_z) * (len_r / len_z)
            gap = np.sqrt(np.mean(distances_to_curve(placed, ref) ** 2))
            fits.append((gap, placed))
    return min(fits, key=lambda f: f[0])[1]


def shape_distance(curve, reference, mirror=True, n_points=256):
    """How different two shapes are, 0 for the same shape.

    The RMS gap from ``curve`` to ``reference`` after the best similarity, start point and
    direction (and mirror image, if ``mirror``), relative to the reference's RMS radius.
    The similarity comes from :func:`best_similarity`; the gap is then measured from each
    transformed point to the nearest point of the reference polygon, so sampling offsets
    along the curve do not count as difference.

    Parameters
    ----------
    curve : complex array_like of shape (n,) or real of shape (n, 2)
        A closed curve (as for :func:`as_curve`).
    reference : complex array_like of shape (m,) or real of shape (m, 2)
        The closed curve it is compared with.
    mirror : bool, default True
        Whether a mirror image counts as the same shape.
    n_points : int, default 256
        Points both curves are resampled to for :func:`best_similarity`.

    Returns
    -------
    float
        The RMS gap relative to the reference's RMS radius.

    See Also
    --------
    best_similarity, rms_point_error

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    >>> ellipse = 2 * np.cos(t) + 1j * np.sin(t)
    >>> float(round(shape_distance(5 + 3j * ellipse[::-1], ellipse), 6))
    0.0
    """
    # the distance is free of either curve's scale: compute it at unit size (1e300 squared overflows)
    z, _ = _unit_sized(as_curve(curve))
    ref, _ = _unit_sized(as_curve(reference))
    n_points = check_size("n_points", n_points, 4, bytes_each=ALIGN_BYTES)
    similarity, _ = best_similarity(z, ref, mirror=mirror, n_points=n_points)
    dense = resample_by_arc_length(z, max(4 * n_points, len(z)))
    gap = rms_point_error(similarity(dense), ref)
    return gap / rms_radius(resample_by_arc_length(ref, n_points))
