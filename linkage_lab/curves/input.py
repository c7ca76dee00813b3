"""User input as points: the one converter (:func:`as_points`), and curves read from CSV text.

Points are complex arrays ``x + 1j*y``; every function also takes an ``(n, 2)`` real array of
x, y columns. :func:`as_points` is the one place where user input becomes points, for closed
curves, open paths and plain sets of points; :func:`as_curve` and :func:`as_curve_batch` only
set its options.
"""

from __future__ import annotations

import csv
import os
import re
from pathlib import Path

import numpy as np

from ..core.checks import check_choice, check_count, check_flag, describe_value
from ..core.magnitudes import largest_coordinate, rescaling_exponent, times_power_of_two
from ..errors import CurveError

__all__ = ["KINDS", "as_points", "as_curve", "as_curve_batch", "count_distinct_points", "SEPARATORS",
           "parse_curve_csv", "load_curve_csv"]

#: What :func:`as_points` reads the points as: the noun its messages use, how ``min_points``
#: counts them, and the forms of input it accepts.
KINDS = {
    "curve": "a closed curve (a repeated closing point is dropped; distinct points are counted)",
    "path": "an open path (every point kept; points that differ from the one before are counted)",
    "points": "a set of points (every point kept and counted; a real (n,) array lies on the x axis)",
}
_NOUNS = {"curve": ("curve", "the curve holds"), "path": ("path", "the path holds"),
          "points": ("set of points", "the points hold")}


def _forms(kind, batch):
    """The shapes ``kind`` accepts, in words."""
    forms = "(n,) complex or (n, 2) real (x, y columns)"
    if kind == "points":
        forms = "(n,) complex or (n, 2) real (x, y columns), or (n,) real (points on the x axis)"
    return forms + (", or a batch of shape (N, n) complex or (N, n, 2) real" if batch else "")


def as_points(points, kind="curve", *, batch=False, min_points=0, finite=True):
    """User input as complex points: the one converter, for curves, paths and sets of points.

    Parameters
    ----------
    points : array_like
        Complex of shape (n,), or real of shape (n, 2) (x, y columns); with ``batch``, also
        complex (N, n) or real (N, n, 2). For ``kind="points"``, real (n,) is points on the x axis.
    kind : {"curve", "path", "points"}, default "curve"
        What the points are (see :data:`KINDS`): a closed curve, whose repeated closing point (the
        last equal to the first, in every row of a batch) is dropped; an open path; or a set of
        points, both of which keep every point.
    batch : bool, default False
        Accept several curves of the same length at once and also return whether one was given.
    min_points : int, default 0
        The fewest points accepted. For one curve, counted as ``kind`` says: distinct points
        (:func:`count_distinct_points`) of a curve, points that differ from the one before along
        a path, all the points of a set. For a batch, the length of its rows.
    finite : bool, default True
        Refuse NaN or infinite coordinates. Checked for one curve only: the rows of a batch are
        taken as they are (batch functions return NaN rows).

    Returns
    -------
    z : complex ndarray of shape (n,), or (N, n) with ``batch``
    single : bool
        Only with ``batch``: whether one curve was given (then N = 1).

    Raises
    ------
    CurveError
        A shape or type that is not one of the above, or a batch where one curve is expected
        (naming the shape, the type or the batch's size); NaN or inf (naming the first such
        point); or fewer than ``min_points`` points (naming how many there are).

    See Also
    --------
    as_curve, as_curve_batch : the options for closed curves.

    Examples
    --------
    >>> as_points([[0, 0], [1, 0], [1, 1], [0, 0]])                   # a curve: closing point dropped
    array([0.+0.j, 1.+0.j, 1.+1.j])
    >>> as_points([[0, 0], [1, 0], [1, 1], [0, 0]], "path")
    array([0.+0.j, 1.+0.j, 1.+1.j, 0.+0.j])
    >>> as_points([0, 2.5], "points")
    array([0. +0.j, 2.5+0.j])
    """
    noun, holds = _NOUNS[check_choice("kind", kind, sorted(KINDS), error=CurveError)]
    min_points = check_count("min_points", min_points, 0)
    batch, finite = check_flag("batch", batch), check_flag("finite", finite)
    if points is None or isinstance(points, (str, bytes, dict, set, frozenset)) or not (
            isinstance(points, np.ndarray) or hasattr(points, "__len__") or hasattr(points, "__array__")):
        # a generator or an iterator has no length: numpy would make it one object
        hint = "; make it a list first, e.g. list(points)" if hasattr(points, "__next__") else ""
        raise CurveError(f"a {noun} must be a numeric array of shape {_forms(kind, batch)}, a list of "
                         f"[x, y] pairs or of complex numbers; got {describe_value(points)}{hint}")
    try:
        arr = np.asarray(points)
    except ValueError:  # numpy >= 1.24 refuses ragged nested lists
        arr = np.asarray(None)
    if arr.dtype == object:
        raise CurveError(f"a {noun} must be a numeric array of shape {_forms(kind, batch)}, not a ragged list "
                         f"(its rows hold different numbers of values{_ragged_row(points)})")
    if arr.dtype.kind not in "biufc":
        raise CurveError(f"a {noun} must hold numbers, in shape {_forms(kind, batch)}: got an array of "
                         f"{arr.dtype} of shape {arr.shape}")
    if np.iscomplexobj(arr) or (kind == "points" and arr.ndim == 1):
        z, rows = arr.astype(complex), arr.ndim == 2
        if arr.ndim not in (1, 2):
            raise CurveError(f"complex points must have shape {_forms(kind, batch)}, got {arr.shape}")
    else:
        if arr.ndim not in (2, 3) or arr.shape[-1] != 2:
            raise CurveError(f"real points must have shape {_forms(kind, batch)}, got {arr.shape}")
        arr = arr.astype(float)
        z, rows = arr[..., 0] + 1j * arr[..., 1], arr.ndim == 3
    if rows and not batch:
        raise CurveError(f"expected one {noun}, got a batch of {z.shape[0]}")
    single = not rows
    z = z.reshape(1, -1) if single else z
    if kind == "curve" and z.shape[1] > 1 and np.all(z[:, 0] == z[:, -1]):
        z = z[:, :-1]
    if single:
        _check_values(z[0], kind, min_points, finite, holds)
    elif z.shape[1] < min_points:
        raise CurveError(f"each {noun} of the batch needs at least {min_points} points, got {z.shape[1]}")
    return (z, single) if batch else z[0]


def _ragged_row(points):
    """``": row k has j values, row 0 has i"`` for the first row of a ragged list unlike row 0, or ""."""
    try:
        lengths = [len(row) if hasattr(row, "__len__") else 1 for row in points]
    except TypeError:
        return ""
    differ = [k for k, length in enumerate(lengths) if length != lengths[0]]
    return f": row {differ[0]} has {lengths[differ[0]]}, row 0 has {lengths[0]}" if differ else ""


def _check_values(z, kind, min_points, finite, holds):
    """The value checks of one curve: finite, and at least ``min_points`` counted as ``kind`` says."""
    if finite:
        bad = np.flatnonzero(~np.isfinite(z))
        if bad.size:
            raise CurveError(f"{holds} NaN or infinite coordinates at point {int(bad[0])}")
    if min_points <= 0:
        return
    if kind == "points":
        if z.size < min_points:
            raise CurveError(f"at least {min_points} point{'' if min_points == 1 else 's'} "
                             f"{'is' if min_points == 1 else 'are'} needed, got {z.size}")
        return
    if kind == "curve":
        keys = _distinct_keys(z)
        if np.unique(keys[:4 * min_points]).size >= min_points:   # the first few points settle most curves
            return
        count = int(np.unique(keys).size)
        repeats = " (repeated points count once)" if count < z.size else ""
    else:
        count = int(np.count_nonzero(np.append(True, np.diff(z) != 0))) if z.size else 0
        repeats = " (a point repeating the one before counts once)" if count < z.size else ""
    if count < min_points:
        noun = _NOUNS[kind][0]
        raise CurveError(f"the {noun} needs at least {min_points} distinct points, got {count} distinct "
                         f"point{'' if count == 1 else 's'}{repeats}: give more points along the {noun}")


def as_curve_batch(curves):
    """Curves as a complex array of shape (N, n) and whether a single curve was given.

    Accepts complex (n,) or (N, n), and real (n, 2) or (N, n, 2). A repeated closing point
    (last equal to first) is dropped. The values are not checked (:func:`as_points` with
    ``kind="curve", batch=True, finite=False``).

    Parameters
    ----------
    curves : array_like, complex of shape (n,) or (N, n), or real of shape (n, 2) or (N, n, 2)

    Returns
    -------
    z : complex ndarray of shape (N, n)
        N = 1 for a single curve.
    single : bool
        Whether a single curve was given.

    See Also
    --------
    as_curve : one curve, checked.
    """
    return as_points(curves, "curve", batch=True, finite=False)


def as_curve(points, min_points=4):
    """One curve as a complex array of shape (n,), checked (:func:`as_points` with ``kind="curve"``).

    Parameters
    ----------
    points : array_like, complex of shape (n,) or real of shape (n, 2)
        A repeated closing point (last equal to first) is dropped.
    min_points : int, default 4
        The fewest distinct points accepted.

    Returns
    -------
    curve : complex ndarray of shape (n,)

    Raises
    ------
    CurveError
        If it is not one curve, holds NaN or inf, or has fewer than ``min_points`` distinct
        points (see :func:`count_distinct_points`).

    See Also
    --------
    as_curve_batch : several curves at once.

    Examples
    --------
    >>> as_curve([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]])
    array([0.+0.j, 1.+0.j, 1.+1.j, 0.+1.j])
    """
    return as_points(points, "curve", min_points=min_points)


def count_distinct_points(z):
    """How many of the points ``z`` (complex, finite) are distinct, free of units.

    Points count as one when they agree to 12 decimals of the curve's extent (its largest
    coordinate from the centroid), so the answer is the same for a curve 1e-300 or 1e300 across.

    Parameters
    ----------
    z : complex ndarray of shape (n,)
        Finite points.

    Returns
    -------
    int

    Examples
    --------
    >>> count_distinct_points(np.array([0, 1, 1 + 1e-14, 1j]) * 1e-300)
    3
    """
    return int(np.unique(_distinct_keys(z)).size)


def _distinct_keys(z):
    """The points ``z`` rounded to 12 decimals of their extent, as :func:`count_distinct_points`
    compares them (equal keys, one point)."""
    if z.size == 0:
        return z
    centred = times_power_of_two(z, -rescaling_exponent(largest_coordinate(z)))  # a sum that cannot overflow
    centred = centred - centred.mean()
    extent = largest_coordinate(centred)
    if extent == 0:
        return np.zeros(1, dtype=complex)
    return np.round(centred / extent, 12)


#: Cell separators, looked for in this order in the first line that holds a point.
SEPARATORS = {";": "a semicolon", "\t": "a tab", ",": "a comma", " ": "spaces"}


def _separator_of(line):
    """The separator a line uses: the first of ``SEPARATORS`` found in it (spaces otherwise)."""
    return next(sep for sep in SEPARATORS if sep in line or sep == " ")


def _cells(line, separator):
    """A line's cells: a semicolon or comma splits as in CSV (quotes allowed), a tab or spaces
    split on runs of white space; empty cells at the end (a trailing separator) are dropped."""
    if separator in ";,":
        cells = next(csv.reader([line], delimiter=separator))
    else:
        cells = line.split()
    cells = [c.strip() for c in cells]
    while len(cells) > 2 and not cells[-1]:
        cells.pop()
    return cells


def _number(cell):
    """A cell as a float; a comma in a cell without a point is a decimal comma ("1,5" is 1.5).
    An underscore is refused (``float`` would read "1_00" as 100)."""
    if "_" in cell:
        raise ValueError(f"digit separator in {cell!r}")
    if "," in cell and "." not in cell:
        cell = cell.replace(",", ".")
    return float(cell)


def _point_of(line, separator):
    """The (x, y) a line holds, or None if it is not exactly two numbers."""
    try:
        cells = _cells(line, separator)
        return (_number(cells[0]), _number(cells[1])) if len(cells) == 2 else None
    except (ValueError, csv.Error):    # csv.Error: a cell longer than csv's field limit (131072)
        return None


def _is_header(line):
    """A header is a line with no number in it: no digit, and not cells such as 'nan,inf'."""
    return not re.search(r"\d", line) and _point_of(line, _separator_of(line)) is None


def parse_curve_csv(text, source="<text>", min_points=4):
    r"""Parse lines of two numbers, x and y; ``#`` comments, blank lines and one header line are allowed.

    The numbers are separated by a comma, a semicolon, a tab or spaces: the first line with a
    point decides (looked for in the order semicolon, tab, comma, spaces), and every other line
    must use the same. With a semicolon or a tab, a decimal comma is understood (``1,5;2,0``
    is the point (1.5, 2.0)); ``1,5 2,0`` is refused (a comma is looked for before spaces).
    The header, if any, comes before the first point and is a line with no number in it
    (``x,y``); any other line that is not two numbers is an error, so that no point is dropped
    without a word. A byte-order mark at the start is ignored.

    Parameters
    ----------
    text : str
    source : str, default "<text>"
        Named in error messages (the file name).
    min_points : int, default 4
        Fewest distinct points accepted (:func:`as_curve`); synthesis needs 8.

    Returns
    -------
    curve : complex ndarray of shape (n,)

    Raises
    ------
    CurveError
        Naming the line (1-based) that is neither a header nor two numbers, and the separator
        expected; or for too few points.

    Examples
    --------
    >>> parse_curve_csv("x;y\n0;0\n1,5;0\n1,5;1\n0;1\n")
    array([0. +0.j, 1.5+0.j, 1.5+1.j, 0. +1.j])
    """
    points, separator, first, header_seen = [], None, 0, False
    for number, line in enumerate(text.removeprefix("\ufeff").splitlines(), start=1):
        stripped = line.strip()
        if not stripped.strip(",;") or stripped.startswith("#"):
            continue
        if not points and not header_seen and _is_header(stripped):
            header_seen = True
            continue
        if separator is None:
            separator, first = _separator_of(stripped), number
        point = _point_of(stripped, separator)
        if point is None:
            raise CurveError(_not_a_point(source, number, stripped, separator, first))
        if not (np.isfinite(point[0]) and np.isfinite(point[1])):
            raise CurveError(f"{source}, line {number}: coordinates must be finite, got {_shown(stripped)}")
        points.append(point)
    if not points:
        raise CurveError(f"{source}: no x,y points found")
    try:
        return as_curve(np.array(points), min_points=min_points)
    except CurveError as exc:
        raise CurveError(f"{source}: {exc}") from None


def _not_a_point(source, number, line, separator, first):
    """The message for a line that is not two numbers: what was expected, and a hint if one fits."""
    expected = f"expected two numbers separated by {SEPARATORS[separator]}"
    if number != first:
        expected += f" (as on line {first}, the first point)"
    found = _separator_of(line)
    if number != first and found != separator:
        hint = f", which uses {SEPARATORS[found]}"
    elif _is_header(line):
        hint = "; one header line is allowed, before the first point"
    elif number == first and re.search("[a-zA-Z]", line):
        hint = "; a header line must hold no number"
    elif separator == "," and re.search(r"\d\s+\d", line):
        hint = "; with decimal commas, separate x and y by a semicolon or a tab"
    elif re.search(r"\d_\d", line):
        hint = "; write numbers without '_' digit separators"
    else:
        hint = ""
    return f"{source}, line {number}: {expected}, got {_shown(line)}{hint}"


def _shown(line, limit=80):
    """``repr(line)`` for a message, cut to about ``limit`` characters with an ellipsis."""
    return repr(line) if len(line) <= limit else f"{line[:limit]!r}... ({len(line)} characters)"


def load_curve_csv(path, min_points=4):
    """Read a curve from a text file of x, y lines (see :func:`parse_curve_csv`).

    The file may be UTF-8 (with or without a byte-order mark), UTF-16 with a byte-order mark, or
    Latin-1 (read as such when it is not UTF-8); a file with control characters is refused.

    Parameters
    ----------
    path : str or pathlib.Path
    min_points : int, default 4
        The fewest distinct points accepted (as for :func:`as_curve`).

    Returns
    -------
    curve : complex ndarray of shape (n,)

    See Also
    --------
    parse_curve_csv : the same from text.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise CurveError(f"path must be a file name (a str or a pathlib.Path), got {describe_value(path)}")
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise CurveError(f"cannot read {path}: {exc.strerror}") from None
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        text = data.decode("utf-16", errors="replace")   # the BOM says which byte order
    else:
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError:
            text = data.decode("latin-1")                  # Windows' 'ANSI' files; any byte decodes
    if "\x00" in text:
        raise CurveError(f"{path} is not a text file (it holds NUL bytes): save it as UTF-8 "
                         "(UTF-16 is read only with a byte-order mark)")
    if re.search(r"[\x01-\x08\x0e-\x1f]", text):
        raise CurveError(f"{path} is not a text file (it holds control characters); save it as UTF-8 text")
    return parse_curve_csv(text, source=str(path), min_points=min_points)
