"""Zahn-Roskies Fourier descriptors of a closed curve's cumulative angular bend (Eqs 9-19).

A closed polygon ``V_0 .. V_{n-1}`` is turned into its length-angle form:

* Eq 9   ``dl_i = V_{i+1} - V_i``                       (the sides, cyclically)
* Eq 10  ``l_i = l_{i-1} + |dl_i|``                    (arc length up to vertex i+1)
* Eq 11  ``dphi_i = arg(dl_{i+1}) - arg(dl_i)``         (the turn at vertex i+1, in (-pi, pi])

and the periodic function ``phi*(t) = phi(L t / 2 pi) + t`` (Eq 1) is expanded in a Fourier
series ``phi*(t) = mu_0 + sum_k a_k cos(k t) + b_k sin(k t)``:

* Eq 12  ``mu_0 = -pi - (1/L) sum_i l_i dphi_i``
* Eq 13  ``a_k = -1/(k pi) sum_i dphi_i sin(2 pi k l_i / L)``
* Eq 14  ``b_k = +1/(k pi) sum_i dphi_i cos(2 pi k l_i / L)``
* Eq 15  ``A_k = sqrt(a_k**2 + b_k**2)``;  Eq 16 ``alpha_k = atan2(a_k, b_k)``
  (polar form ``a_k cos kt + b_k sin kt = A_k sin(k t + alpha_k)``)

Two choices, stated once:

* Eq 1 is periodic only when the total bend is ``-2 pi``: curves are first oriented
  **clockwise** (negative signed area), keeping V_0 as the start.
* Eq 14 uses Zahn & Roskies' **plus** sign (the integral of phi* times sin kt gives it);
  the paper prints a minus. That maps ``alpha_k`` to ``pi - alpha_k``, and after the
  normalisation of Eqs 17-19 the folded phases are identical either way.

Normalisation (Eqs 17-19, after Buskiewicz et al.): with j the first harmonic whose amplitude
is not zero and ``dalpha = alpha_j / j``, ``alpha_k <- (alpha_k - k dalpha) mod 2 pi``, then
``alpha_k <- alpha_k - pi`` if above pi, then ``alpha_k <- pi - alpha_k`` if above pi/2. The
result lies in ``[0, pi/2]`` and does not depend on the start point, direction or mirror.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.checks import check_angles, check_count, check_flag, check_numbers, check_size, describe_value
from ..core.magnitudes import rescaling_exponent
from ..curves.input import as_curve_batch
from ..curves.measures import principal_moments
from ..errors import CurveError

__all__ = [
    "FourierSeries",
    "fourier_series",
    "fourier_descriptors",
    "normalise_phases",
    "shape_embedding",
    "turning_number",
    "angular_function",
    "reconstruct_angular_function",
    "reconstruct_curve",
]

#: Curves per pass of :func:`fourier_descriptors`: a batch of this many 360-point curves keeps
#: its working arrays in the processor's cache, which makes a large batch faster in chunks.
DESCRIPTOR_CHUNK = 256
#: Amplitudes below this fraction of the largest count as zero when choosing j (Eq 17).
ZERO_HARMONIC_RTOL = 1e-8
#: A curve is flat (its points on a line) when its smaller principal second moment is below this
#: fraction of the larger (:func:`~linkage_lab.curves.measures.principal_moments`): an RMS width below 1e-6
#: of its RMS length, the test that synthesis applies to a target's points.
FLAT_MOMENT_RTOL = 1e-12


def _next(a):
    """The array shifted one step left along the last axis, cyclically (a[..., i+1])."""
    out = np.empty_like(a)
    out[..., :-1] = a[..., 1:]
    out[..., -1] = a[..., 0]
    return out


def _fill_zero_sides(dx, dy, nonzero):
    """Give each zero-length side the previous non-zero side's direction (cyclically).

    That is the same as dropping the repeated point: its turn moves to the next vertex,
    which sits at the same arc length.
    """
    n = dx.shape[-1]
    idx = np.where(nonzero, np.arange(n), -1)
    last = np.max(idx, axis=-1, keepdims=True)
    idx = np.maximum.accumulate(idx, axis=-1)
    idx = np.maximum(np.where(idx < 0, last, idx), 0)
    return np.take_along_axis(dx, idx, axis=-1), np.take_along_axis(dy, idx, axis=-1)


#: Why a curve cannot be described: the codes of :class:`_Bend`, and what each means.
USABLE, NOT_FINITE, TOO_FEW_POINTS, ON_A_LINE, NOT_SIMPLE = range(5)
_WHY_UNUSABLE = {
    NOT_FINITE: "it holds NaN or infinite coordinates",
    TOO_FEW_POINTS: "it has fewer than 4 distinct points",
    ON_A_LINE: "its points lie on a line: a closed curve needs some width",
    NOT_SIMPLE: "it is not a simple closed curve: its turning number is {turning:+.0f}, not +1 or -1 "
                "(a figure-eight has 0, a curve with a loop +-2)",
}


def _why_unusable(code, turning):
    """The message for a curve's code (not ``USABLE``) and turning number: why it cannot be described."""
    return _WHY_UNUSABLE[int(code)].format(turning=turning)


@dataclass(frozen=True)
class _Bend:
    """Length-angle form of a batch of curves (Eqs 9-11), oriented clockwise."""

    arc: np.ndarray       # (N, n) l_i, arc length at vertex i+1, in units of 2**exponent
    turns: np.ndarray     # (N, n) dphi_i, the turn at vertex i+1
    length: np.ndarray    # (N,)   L, in units of 2**exponent
    turning: np.ndarray   # (N,)   turning number of the curve as given (+1 ccw, -1 cw)
    code: np.ndarray      # (N,)   USABLE, or why not (a key of _WHY_UNUSABLE)
    exponent: np.ndarray  # (N, 1) the curve was divided by 2**exponent (0 unless huge or tiny)

    @property
    def usable(self):
        """(N,) whether each curve can be described."""
        return self.code == USABLE

    def why_unusable(self, i):
        """Why curve ``i`` cannot be described."""
        return _why_unusable(self.code[i], self.turning[i])


def _bend(z):
    """Eqs 9-11 for a batch ``z`` of shape (N, n), oriented clockwise; never raises.

    Curves beyond ``2**+-256`` in size are first divided by a power of two (exactly), so that
    products of coordinates neither overflow nor underflow.
    """
    if z.shape[1] == 0:  # no points: taken as one point at 0, which has the same reason (and sides)
        z = np.zeros((len(z), 1), dtype=complex)
    finite = np.isfinite(z).all(axis=1)
    if not finite.all():
        z = np.where(finite[:, None], z, 0)
    x, y = np.ascontiguousarray(z.real), np.ascontiguousarray(z.imag)
    largest = np.maximum(np.maximum(x.max(axis=1), -x.min(axis=1)), np.maximum(y.max(axis=1), -y.min(axis=1)))
    exponent = rescaling_exponent(largest)[:, None]
    if exponent.any():
        x, y = np.ldexp(x, -exponent), np.ldexp(y, -exponent)
    xn, yn = _next(x), _next(y)
    forward, backward = np.einsum("ij,ij->i", x, yn), np.einsum("ij,ij->i", y, xn)
    ccw = forward - backward > 0                                            # shoelace sign
    dx, dy = xn - x, yn - y                                                 # Eq 9
    if ccw.any():
        # traverse V_0, V_{n-1}, ..., V_1 instead: the sides reverse in order and sign
        dx[ccw], dy[ccw] = -dx[ccw][:, ::-1], -dy[ccw][:, ::-1]
    side = np.hypot(dx, dy)
    arc = np.cumsum(side, axis=1)                                           # Eq 10
    perimeter = arc[:, -1]
    nonzero = side > 1e-12 * perimeter[:, None]
    if not nonzero.all():
        dx, dy = _fill_zero_sides(dx, dy, nonzero)
    dxn, dyn = _next(dx), _next(dy)
    turns = np.arctan2(dx * dyn - dy * dxn, dx * dxn + dy * dyn)           # Eq 11, in (-pi, pi]
    with np.errstate(invalid="ignore"):
        winding = np.rint(turns.sum(axis=1) / (2 * np.pi))
    turning = np.where(ccw, -winding, winding) + 0.0   # + 0.0: never print a turning number -0
    code = np.full(len(z), USABLE, dtype=np.int8)
    code[nonzero.sum(axis=1) < 4] = TOO_FEW_POINTS
    # a flat curve has no area: only those with a shoelace sum of zero (to rounding) need the full test
    no_area = np.abs(forward - backward) <= 1e-6 * perimeter ** 2 + 1e-12 * (np.abs(forward) + np.abs(backward))
    flat = np.zeros(len(z), dtype=bool)
    if no_area.any():
        # flat: the smaller principal moment below FLAT_MOMENT_RTOL of the larger
        _, moment, spread = principal_moments(x[no_area] + 1j * y[no_area])
        flat[no_area] = spread - np.abs(moment) <= FLAT_MOMENT_RTOL * (spread + np.abs(moment))
    code[(code == USABLE) & flat] = ON_A_LINE
    code[(code == USABLE) & (np.abs(turning) != 1)] = NOT_SIMPLE
    code[~finite] = NOT_FINITE
    return _Bend(arc, turns, perimeter, turning, code, exponent)


def turning_number(curve):
    """Total turn of the tangent over one traversal, in whole turns.

    +1 for a simple curve traversed counter-clockwise, -1 clockwise, 0 for a figure-eight,
    +-2 for a curve with one loop (a crunode). Polygons: turns are wrapped into (-pi, pi].

    Parameters
    ----------
    curve : complex ndarray of shape (n,) or (N, n), or real (n, 2) or (N, n, 2)

    Returns
    -------
    int or ndarray of shape (N,)
        NaN (batch) or CurveError (single) for curves with NaN or too few points.

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    >>> turning_number(np.exp(1j * t)), turning_number(np.exp(-1j * t))
    (1, -1)
    >>> turning_number(np.sin(t) + 1j * np.sin(2 * t))   # a figure-eight
    0
    """
    z, single = as_curve_batch(curve)
    bend = _bend(z)
    result = np.where(np.isin(bend.code, [NOT_FINITE, TOO_FEW_POINTS]), np.nan, bend.turning)
    if single:
        if np.isnan(result[0]):
            raise CurveError(f"cannot take the turning number of this curve: {bend.why_unusable(0)}")
        return int(result[0])
    return result


@dataclass(frozen=True)
class FourierSeries:
    """Unnormalised Zahn-Roskies series of a curve, oriented clockwise (Eqs 12-16).

    Attributes
    ----------
    mu0 : ndarray of shape (...)
    a, b : ndarray of shape (..., m)
        Cosine and sine coefficients of harmonics 1..m.
    length : ndarray of shape (...)
        Perimeter L.
    """

    mu0: np.ndarray
    a: np.ndarray
    b: np.ndarray
    length: np.ndarray

    @property
    def amplitudes(self):
        """A_k, Eq 15."""
        return np.hypot(self.a, self.b)

    @property
    def phases(self):
        """alpha_k = atan2(a_k, b_k), Eq 16 (before normalisation)."""
        return np.arctan2(self.a, self.b)


def _series(bend, m):
    """Eqs 12-14 for a batch: harmonics by repeated multiplication, no loop over points."""
    N, n = bend.turns.shape
    with np.errstate(invalid="ignore", divide="ignore"):
        t = bend.arc * (2 * np.pi / bend.length[:, None])
        mu0 = -np.pi - np.einsum("ij,ij->i", bend.arc, bend.turns) / bend.length   # Eq 12
    w = np.exp(-1j * t)
    power = w.copy()
    c = np.empty((N, m), dtype=complex)
    c_parts = c.view(float).reshape(N, m, 2)         # (real, imaginary) of each c_k, in place
    turns = bend.turns[:, None, :]
    for k in range(m):  # m (about 11) vectorised passes over all curves and points
        # c_k = sum_i dphi_i exp(-i k t_i), as a batched (1, n) @ (n, 2) product
        c_parts[:, k, :] = np.matmul(turns, power.view(float).reshape(N, n, 2))[:, 0, :]
        power *= w
    k_pi = np.arange(1, m + 1) * np.pi
    # c_k = sum dphi (cos - i sin): Eq 13 a_k = Im c_k / (k pi); Eq 14 b_k = Re c_k / (k pi)
    return mu0, c.imag / k_pi, c.real / k_pi


#: Working memory per harmonic and point of a reconstruction, or per harmonic and curve of a
#: series, in bytes: sizes beyond the machine's memory are refused (:func:`.checks.check_size`).
HARMONIC_BYTES = 64


def _check_m(m, times=1):
    """``m`` as an int >= 1 whose arrays (``times`` values each) fit in memory."""
    return check_size("m (the number of harmonics)", m, 1, bytes_each=HARMONIC_BYTES, times=times,
                      error=CurveError)


def _check_kept(series, m):
    """``m`` of a reconstruction: None (all the series' harmonics) or at most as many as it has."""
    if not isinstance(series, FourierSeries):
        raise CurveError(f"series must be a FourierSeries (from fourier_series), got {describe_value(series)}")
    if np.ndim(series.a) != 1:
        raise CurveError(f"series must be the series of one curve, got a batch of {len(series.a)}")
    have = series.a.shape[-1]
    kept = have if m is None else check_count("m (the number of harmonics kept)", m, 0, error=CurveError)
    if kept > have:
        raise CurveError(f"m (the number of harmonics kept) must be at most the series' {have}, got {kept}")
    return kept


def _check_harmonics_fit(m, n_points):
    """Refuse more harmonics than ``n_points`` points carry: ``2 m < n_points``.

    With n points, harmonic n - k repeats harmonic k (exactly so for evenly spaced points:
    ``c_{n-k} = conj(c_k)``), so at most ``(n - 1) // 2`` harmonics are independent.
    """
    if 2 * m >= n_points:
        raise CurveError(
            f"m = {m} harmonics need more than {2 * m} points, and the curve has {n_points}: with n points "
            f"harmonic n - k repeats harmonic k, so at most (n - 1) // 2 = {max((n_points - 1) // 2, 0)} are "
            "independent. Pass a smaller m, or resample the curve more finely (resample_by_arc_length)")


def _raise_if_single_bad(single, bend, what):
    if single and not bend.usable[0]:
        raise CurveError(f"cannot compute {what} of this curve: {bend.why_unusable(0)}")


def fourier_series(curve, m=11):
    """The unnormalised series ``mu_0, a_k, b_k`` (Eqs 9-14) of a curve oriented clockwise.

    Parameters
    ----------
    curve : complex ndarray of shape (n,) or (N, n), or real (n, 2) or (N, n, 2)
    m : int, default 11
        Any number of harmonics: the series of a polygon is exact for every k, which the hand
        computations of a coarse polygon use. (As descriptors of the curve the polygon stands
        for, harmonics beyond n/2 repeat lower ones: :func:`fourier_descriptors` refuses them.)

    Returns
    -------
    FourierSeries
        For a batch, NaN where a curve is unusable.

    Raises
    ------
    CurveError
        For a single curve that holds NaN, has fewer than 4 distinct points, lies on a line or
        is not simple.

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    >>> s = fourier_series(np.exp(1j * t), m=3)
    >>> bool(np.allclose(s.amplitudes, 0, atol=1e-9))   # a circle bends uniformly
    True
    """
    z, single = as_curve_batch(curve)
    m = _check_m(m, times=len(z))
    bend = _bend(z)
    _raise_if_single_bad(single, bend, "the Fourier series")
    mu0, a, b = _series(bend, m)
    bad = ~bend.usable
    mu0[bad], a[bad], b[bad] = np.nan, np.nan, np.nan
    length = np.where(bad, np.nan, np.ldexp(bend.length, bend.exponent[:, 0]))
    if single:
        return FourierSeries(mu0[0], a[0], b[0], length[0])
    return FourierSeries(mu0, a, b, length)


def normalise_phases(amplitudes, phases):
    """Eqs 17-19: remove start point, direction and mirror from the phases.

    Parameters
    ----------
    amplitudes, phases : ndarray of shape (..., m)
        Real numbers of one shape; a row holding NaN gives NaN (batches of descriptors keep
        the rows of curves that could not be described).

    Returns
    -------
    ndarray of shape (..., m)
        Folded phases in ``[0, pi/2]``. The first harmonic with amplitude above
        ``ZERO_HARMONIC_RTOL`` times the largest is j, and ``alpha_j`` becomes 0.

    Raises
    ------
    CurveError
        For what is not real numbers, no harmonics, or two different shapes.

    Examples
    --------
    >>> normalise_phases([1.0, 0.5], [0.3, 0.6]).round(12).tolist()
    [0.0, 0.0]
    """
    amplitudes = check_numbers("amplitudes", amplitudes, error=CurveError)
    phases = check_numbers("phases", phases, error=CurveError)
    if amplitudes.shape != phases.shape or amplitudes.ndim == 0 or amplitudes.shape[-1] == 0:
        raise CurveError(f"amplitudes and phases must have one shape (..., m) with m >= 1, got "
                         f"{amplitudes.shape} and {phases.shape}")
    m = phases.shape[-1]
    with np.errstate(invalid="ignore"):
        nonzero = amplitudes > ZERO_HARMONIC_RTOL * np.max(amplitudes, axis=-1, keepdims=True)
    j = np.argmax(nonzero, axis=-1)[..., None]  # index of the first non-zero harmonic
    delta = np.take_along_axis(phases, j, axis=-1) / (j + 1)
    alpha = np.mod(phases - np.arange(1, m + 1) * delta, 2 * np.pi)  # Eq 17
    alpha = np.where(alpha > np.pi, alpha - np.pi, alpha)            # Eq 18
    alpha = np.where(alpha > np.pi / 2, np.pi - alpha, alpha)        # Eq 19
    return np.where(np.isnan(amplitudes).any(axis=-1, keepdims=True), np.nan, alpha)


def shape_embedding(descriptors):
    """``[A_k cos 2 alpha_k, A_k sin 2 alpha_k]`` from ``[A_1..A_m, alpha_1..alpha_m]``.

    Descriptors in which near shapes are near points, for distances between shapes
    (retrieval, the ``"shape"`` objective of refinement).

    Parameters
    ----------
    descriptors : array_like of shape (..., 2m)

    Returns
    -------
    ndarray of shape (..., 2m)

    Raises
    ------
    CurveError
        For what is not real numbers, or a last axis of odd or zero length.

    Notes
    -----
    The phases ``alpha_k`` are folded into ``[0, pi/2]`` (Eqs 17-19), which identifies ``alpha``
    with ``-alpha`` and ``alpha + pi``; and the phase of a harmonic with a tiny amplitude is
    noise. Both make plain Euclidean distance between descriptor vectors jumpy. This embedding
    is continuous across the fold of Eq 18 (``alpha -> alpha + pi``), loses nothing on folded
    phases (``2 alpha`` in ``[0, pi]`` is recovered from its cosine) and weights each phase by
    its amplitude. (Under ``alpha -> -alpha`` only the cosine part is unchanged; folded phases
    never need it.)

    Examples
    --------
    >>> shape_embedding([0.5, 0.0]).tolist()
    [0.5, 0.0]
    """
    d = check_numbers("descriptors", descriptors, error=CurveError)
    if d.ndim == 0 or d.shape[-1] == 0 or d.shape[-1] % 2:
        raise CurveError(f"descriptors must have shape (..., 2m), amplitudes then phases, got shape {d.shape}")
    m = d.shape[-1] // 2
    A, alpha = d[..., :m], d[..., m:]
    return np.concatenate([A * np.cos(2 * alpha), A * np.sin(2 * alpha)], axis=-1)


def fourier_descriptors(curves, m=11, return_mask=False):
    """Normalised Fourier descriptors ``[A_1..A_m, alpha_1..alpha_m]`` (Eqs 9-19).

    Invariant to translation, rotation, scale, start point, direction and mirror image.

    Parameters
    ----------
    curves : complex ndarray of shape (n,) or (N, n), or real (n, 2) or (N, n, 2)
        Closed curves, first point not repeated.
    m : int, default 11
        Harmonics kept: the paper uses 11, giving 22 numbers. The curves' n points must carry
        them: ``2 m < n`` (with n points, harmonic n - k repeats harmonic k, exactly so for
        evenly spaced points, so at most ``(n - 1) // 2`` are independent).
    return_mask : bool, default False
        For a batch, also return the boolean mask of usable curves.

    Returns
    -------
    descriptors : ndarray of shape (2m,) or (N, 2m)
        Batch rows are NaN for curves that hold NaN, have fewer than 4 distinct points, lie
        on a line or are not simple (turning number not +-1).
    mask : ndarray of shape (N,), only if ``return_mask``

    Raises
    ------
    CurveError
        For a single curve that cannot be described, saying why; for ``2 m >= n``.

    Examples
    --------
    >>> from linkage_lab import FourBar, coupler_curve
    >>> d = fourier_descriptors(coupler_curve(FourBar(2.9587, 3.4723, 3.5771, 3.3454, 3.3771)))
    >>> d.shape
    (22,)
    >>> bool(d[11] == 0)   # alpha_1 is the reference phase
    True
    """
    z, single = as_curve_batch(curves)
    m = _check_m(m, times=len(z))
    return_mask = check_flag("return_mask", return_mask)
    if not single:
        _check_harmonics_fit(m, z.shape[1])
    parts = [_descriptor_rows(z[start:start + DESCRIPTOR_CHUNK], m)
             for start in range(0, len(z), DESCRIPTOR_CHUNK)]
    if not parts:
        return (np.empty((0, 2 * m)), np.empty(0, dtype=bool)) if return_mask else np.empty((0, 2 * m))
    out = np.concatenate([rows for rows, _, _ in parts])
    code = np.concatenate([codes for _, codes, _ in parts])
    if single:
        if code[0] != USABLE:
            raise CurveError(f"cannot compute Fourier descriptors of this curve: "
                             f"{_why_unusable(code[0], parts[0][2][0])}")
        _check_harmonics_fit(m, z.shape[1])
        return out[0]
    return (out, code == USABLE) if return_mask else out


def _descriptor_rows(z, m):
    """Eqs 9-19 for a batch ``z`` of shape (N, n): rows NaN where unusable, the codes saying why
    (see ``_WHY_UNUSABLE``), and the turning numbers."""
    bend = _bend(z)
    _, a, b = _series(bend, m)
    amplitudes = np.hypot(a, b)
    out = np.concatenate([amplitudes, normalise_phases(amplitudes, np.arctan2(a, b))], axis=1)
    out[~bend.usable] = np.nan
    return out, bend.code, bend.turning


def angular_function(curve):
    """The staircase ``phi*(t)`` of Eq 1 for one curve, oriented clockwise.

    Parameters
    ----------
    curve : complex array_like of shape (n,) or real of shape (n, 2)
        One simple closed curve.

    Returns
    -------
    t : ndarray of shape (n,)
        Normalised arc length ``2 pi l_i / L`` of each vertex after the first (the last is 2 pi).
    phi_star : ndarray of shape (n,)
        ``phi*`` just after the turn at each of those vertices: ``t_i + sum_{j<=i} dphi_j``.
    """
    z, single = as_curve_batch(curve)
    if not single:
        raise CurveError("angular_function takes one curve, not a batch")
    bend = _bend(z)
    _raise_if_single_bad(True, bend, "the angular function")
    t = 2 * np.pi * bend.arc[0] / bend.length[0]
    return t, t + np.cumsum(bend.turns[0])


def reconstruct_angular_function(series, t, m=None):
    """``mu_0 + sum_{k<=K} a_k cos(k t) + b_k sin(k t)``, the truncated series of Eq 1.

    Parameters
    ----------
    series : FourierSeries
        Of one curve.
    t : array_like
    m : int, optional
        K, the harmonics kept (all by default).

    Returns
    -------
    ndarray of the shape of ``t``
    """
    K = _check_kept(series, m)
    t = check_angles("t", t, error=CurveError)
    check_size("t", t.size, 0, bytes_each=HARMONIC_BYTES, times=max(K, 1), error=CurveError)
    k = np.arange(1, K + 1)
    kt = np.multiply.outer(t, k)
    return series.mu0 + np.cos(kt) @ series.a[:K] + np.sin(kt) @ series.b[:K]


def reconstruct_curve(series, n_points=360, m=None, close=True):
    """A curve rebuilt from a truncated series, for seeing what the harmonics carry.

    The tangent angle is ``theta(t) = phi*(t) - t`` (taking ``theta(0) = 0``), and the curve
    is its integral ``z(t) = integral exp(i theta) dt`` over ``[0, 2 pi)``, scaled to the
    original perimeter. A truncated series does not close exactly; ``close=True`` removes the
    gap linearly. The start point and orientation (clockwise) are the series' own.

    Parameters
    ----------
    series : FourierSeries
        Of one curve.
    n_points : int, default 360
    m : int, optional
        K, the harmonics kept (all by default).
    close : bool, default True
        Remove the closing gap linearly.

    Returns
    -------
    curve : complex ndarray of shape (n_points,)
    """
    n_points = check_size("n_points", n_points, 1, bytes_each=HARMONIC_BYTES, times=max(_check_kept(series, m), 1))
    close = check_flag("close", close)
    t = 2 * np.pi * np.arange(n_points) / n_points
    theta = reconstruct_angular_function(series, t, m) - t
    step = np.exp(1j * theta) * (series.length / n_points)
    z = np.concatenate([[0], np.cumsum(step)])
    if close:
        z = z - np.linspace(0, 1, n_points + 1) * z[-1]
    return z[:-1]
