"""The on-disk cache of everything expensive: training sets, atlases, trained networks.

One mechanism for all of them, so that a notebook never depends on another having run:

* :func:`cache_dirs` is where files are looked for: ``$LINKAGE_LAB_CACHE``, a search path
  (``SHARED:PERSONAL``, :data:`os.pathsep`-separated), or ``~/.cache/linkage_lab``. A read takes
  the first location that holds a good file; one not writable (a class's prepared cache) is only read;
* :func:`cache_dir` is where new files go: the first writable location (or a private temporary
  directory, with one warning, if none can be used);
* :func:`cache_file` names a file by a hash of its settings and the package version;
* :func:`write_atomic` writes it under a temporary name and renames it into place (readable by
  all whom the umask allows, so that a prepared cache can be shared);
* :func:`load` reads it back, or removes it with a warning (to be rebuilt) if corrupt or not as asked;
* :func:`cached` does all of that for one file: the first good one on the search path, or
  built (with one warning naming the shared location that lacks it) into :func:`cache_dir`;
* :func:`cached_arrays` does it for named arrays (every atlas and data set): stored
  uncompressed in one ``.npz``, read back memory-mapped (:func:`read_arrays` with ``mmap=True``,
  so that processes share the pages), and checked against the settings that built them;
* :func:`watch` records the files used (for ``python -m linkage_lab prepare``), and can turn
  building off (for ``prepare --check``).
"""

from __future__ import annotations

import contextlib
import contextvars
import getpass
import hashlib
import json
import os
import stat
import tempfile
import warnings
import zipfile
import zlib
from functools import lru_cache
from pathlib import Path

import numpy as np

from ._version import __version__
from .errors import LinkageError, LinkageLabError

__all__ = ["cache_dirs", "cache_dir", "writable_cache_dir", "cache_file", "write_atomic", "load", "write_arrays",
           "read_arrays", "cached", "cached_arrays", "shape_problem", "watch", "NotCached"]

#: Cache directories found unusable in this process, so that each is warned about once.
_WARNED_UNUSABLE = set()
#: Files missing from, or unusable in, a read-only location, so that each is warned about once.
_WARNED_SHARED = set()
#: What happens to an unusable file in a location that is only read, for its warning.
_SHARED_INSTEAD = "it cannot be written there, so it is built into the personal cache instead"
#: Set by :func:`watch`: (the list of files used, whether building is allowed).
_WATCH = contextvars.ContextVar("linkage_lab_cache_watch", default=None)


class NotCached(LinkageLabError):
    """What :func:`cached` raises within ``watch(build=False)`` for a file that would be built.

    Attributes
    ----------
    name : str
        The file's name.
    """

    def __init__(self, name):
        super().__init__(f"{name} is not in the cache")
        self.name = name


@contextlib.contextmanager
def watch(build=True):
    """Within this block, :func:`cached` records the files it reads or writes; and, with
    ``build=False``, raises :class:`NotCached` instead of building (nothing is then written,
    removed or warned about).

    Parameters
    ----------
    build : bool, default True

    Yields
    ------
    list of pathlib.Path
        The files read or written, in order.
    """
    used = []
    token = _WATCH.set((used, build))
    try:
        yield used
    finally:
        _WATCH.reset(token)


def cache_dirs():
    """Where cached files are looked for, in order: the locations of ``$LINKAGE_LAB_CACHE``, or the default.

    ``LINKAGE_LAB_CACHE`` may name several directories separated by :data:`os.pathsep`
    (``/srv/class-cache:~/.cache/linkage_lab``): a class's prepared, read-only cache first, then
    a personal one. ``~`` is expanded; empty entries are skipped.

    Returns
    -------
    list of pathlib.Path

    Examples
    --------
    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"LINKAGE_LAB_CACHE": os.pathsep.join(["/srv/a", "", "/b"])}):
    ...     [str(p) for p in cache_dirs()]
    ['/srv/a', '/b']
    """
    configured = os.environ.get("LINKAGE_LAB_CACHE", "")
    locations = [Path(part).expanduser() for part in configured.split(os.pathsep) if part]
    return locations or [Path.home() / ".cache" / "linkage_lab"]


def cache_dir():
    """Where new cached files go: the first writable location of :func:`cache_dirs`.

    That directory is created if missing. A location whose permissions allow no one to write
    (``chmod a-w``, a class's prepared cache) is not written to even by root. If none can be
    used (read-only, under a regular file, not permitted), a private directory
    ``linkage_lab-<uid>`` under the system's temporary directory is used instead, with one
    warning that names the locations and ``LINKAGE_LAB_CACHE``.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    LinkageError
        If neither a configured directory nor a temporary one can be written.
    """
    locations = cache_dirs()
    writable, problems = _first_writable(locations)
    if writable is not None:
        return writable
    configured = bool(os.environ.get("LINKAGE_LAB_CACHE"))
    try:
        fallback = _temporary_cache_dir()
    except OSError as exc:
        raise LinkageError(f"no usable cache directory: {', '.join(problems)}, nor a temporary one "
                           f"({exc}); set LINKAGE_LAB_CACHE to a writable directory") from None
    if (tuple(locations), fallback) not in _WARNED_UNUSABLE:
        _WARNED_UNUSABLE.add((tuple(locations), fallback))
        source = "set by LINKAGE_LAB_CACHE" if configured else "the default; LINKAGE_LAB_CACHE is not set"
        what = "the cache directory" if len(problems) == 1 else "no cache directory of"
        warnings.warn(f"{what} {', '.join(problems)} cannot be written ({source}); caching in "
                      f"{fallback} instead. Set LINKAGE_LAB_CACHE to a writable directory to keep the "
                      "cache elsewhere", RuntimeWarning, stacklevel=2)
    return fallback


def writable_cache_dir():
    """The first location of :func:`cache_dirs` that can be written (created if missing), with no fallback.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    LinkageError
        One line naming every location and why it cannot be written.
    """
    writable, problems = _first_writable(cache_dirs())
    if writable is not None:
        return writable
    raise LinkageError(f"cannot write the cache folder {', '.join(problems)}; give one you may write to with "
                       "--cache DIR (or LINKAGE_LAB_CACHE)")


def _first_writable(locations):
    """The first of ``locations`` that can be written (or None), and why each before it cannot."""
    problems = []
    for location in locations:
        problem = _unusable(location)
        if problem is None:
            return location, problems
        problems.append(f"{location} ({problem})")
    return None, problems


def _read_only(path):
    """Whether the existing directory ``path`` is one no one may write to (its mode has no write bit)."""
    try:
        return path.is_dir() and not path.stat().st_mode & 0o222
    except OSError:
        return False


def _unusable(path, create=True):
    """Why files cannot be written in the directory ``path`` (creating it; if not ``create``, a
    missing one is usable if its nearest existing parent may be written), or None if they can."""
    if _read_only(path):
        return "read-only: no one may write there"
    if not create and not os.path.lexists(path):
        parent = next(p for p in path.parents if os.path.lexists(p))
        return None if parent.is_dir() and os.access(parent, os.W_OK | os.X_OK) else "cannot be created"
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".probe-"):
            return None
    except OSError as exc:
        return exc.strerror or str(exc)


def _temporary_cache_dir():
    """``<tmp>/linkage_lab-<uid>``, or a fresh private directory if that one is not ours alone
    (what is cached is read back and trusted: a directory others can write to must not be)."""
    uid = os.getuid() if hasattr(os, "getuid") else getpass.getuser()
    path = Path(tempfile.gettempdir()) / f"linkage_lab-{uid}"
    with contextlib.suppress(OSError):
        path.mkdir(mode=0o700, exist_ok=True)
    return path if _is_private_dir(path) and _unusable(path) is None else _fresh_temporary_cache_dir()


def _is_private_dir(path):
    """Whether ``path`` is a directory (not a link) of this user's that no one else may write to."""
    try:
        info = path.lstat()
    except OSError:
        return False
    mine = not hasattr(os, "getuid") or info.st_uid == os.getuid()
    return stat.S_ISDIR(info.st_mode) and mine and not info.st_mode & 0o022


@lru_cache(maxsize=1)
def _fresh_temporary_cache_dir():
    """A new private temporary directory, the same one for the rest of the process."""
    return Path(tempfile.mkdtemp(prefix="linkage_lab-"))


def cache_file(prefix, settings):
    """The file where :func:`cached` writes ``settings``' contents, and its key: what the file holds, as JSON.

    Parameters
    ----------
    prefix : str
        The start of the file's name, saying what kind of thing it holds (``"atlas"``).
    settings : dict
        Everything that defines the contents (plain values; others are written by ``str``).
        The package version is added to it.

    Returns
    -------
    path : pathlib.Path
        ``<cache_dir()>/<prefix>-<the key's hash>.npz``; reads look for the same name in every
        location of :func:`cache_dirs`.
    key : str
        ``settings`` and ``"version"``, as JSON with sorted keys: equal settings give equal keys.

    Examples
    --------
    >>> path, key = cache_file("example", {"n": 3, "seed": 0})
    >>> path.name.startswith("example-"), sorted(json.loads(key))
    (True, ['n', 'seed', 'version'])
    """
    name, key = _file_name(prefix, settings)
    return cache_dir() / name, key


def _file_name(prefix, settings):
    """``<prefix>-<the key's hash>.npz`` and the key (see :func:`cache_file`)."""
    key = json.dumps({"version": __version__, **settings}, sort_keys=True, default=str)
    return f"{prefix}-{hashlib.sha256(key.encode()).hexdigest()[:16]}.npz", key


def write_atomic(path, write):
    """Write a file by ``write(file_object)`` to a temporary name, then rename it into place.

    Readers never see half a file, and a failed write leaves nothing behind; two processes that
    write the same file at once leave one of the two whole files. The file gets the permissions
    the umask allows (as :func:`open` gives), not :func:`tempfile.mkstemp`'s private ones.

    Parameters
    ----------
    path : str or pathlib.Path
    write : callable
        Called with the file object, opened for writing bytes.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.chmod(tmp, 0o666 & ~_umask())      # mkstemp makes it private; a shared cache must be readable
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@lru_cache(maxsize=1)
def _umask():
    """This process's umask (read by setting it, so once)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: Where each array's data starts in a file of :func:`write_arrays`: a multiple of this many bytes,
#: so that a memory-mapped array is aligned (numpy hands unaligned arrays to slow loops, not BLAS).
ALIGNMENT = 64
#: The zip extra field that pads a member's local header to :data:`ALIGNMENT` (an unregistered id).
_PADDING_ID = 0x6C6C


def write_arrays(fh, arrays):
    """Write named arrays as an uncompressed ``.npz`` whose array data are aligned in the file.

    :func:`numpy.savez` writes members wherever they fall, so a memory-mapped array may start
    at an odd byte; here each member's local header is padded (a zip extra field) so that its
    data start at a multiple of :data:`ALIGNMENT` bytes. ``numpy.load`` reads the file as usual.

    Parameters
    ----------
    fh : file object
        Opened for writing bytes, seekable, at its start.
    arrays : dict of str to array_like
        No object arrays.
    """
    with zipfile.ZipFile(fh, "w", zipfile.ZIP_STORED) as archive:
        for name, array in arrays.items():
            array = np.asanyarray(array)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            large = array.nbytes > zipfile.ZIP64_LIMIT // 2       # zipfile's own test, with room for the header
            # the member's data follow a 30-byte header, its name, the padding field (4 + pad
            # bytes) and for a large member the 20-byte zip64 field; the .npy header is itself a
            # multiple of 64 bytes long
            header = fh.tell() + 30 + len(info.filename.encode()) + 4 + (20 if large else 0)
            pad = -header % ALIGNMENT
            info.extra = _PADDING_ID.to_bytes(2, "little") + pad.to_bytes(2, "little") + bytes(pad)
            with archive.open(info, "w", force_zip64=large) as member:
                np.lib.format.write_array(member, array, allow_pickle=False)


def read_arrays(path, *, mmap=False):
    """All arrays of an ``.npz`` file, as a dict (no pickles).

    Parameters
    ----------
    path : str or pathlib.Path
    mmap : bool, default False
        False: read at once, the file closed. True: the arrays of an uncompressed file
        (:func:`numpy.savez`) are memory-mapped read-only, so that every process that reads
        the file shares its pages, after each member's CRC is checked (as reading it would);
        0-d arrays are read.

    Returns
    -------
    dict of str to ndarray

    Raises
    ------
    OSError, ValueError, zipfile.BadZipFile
        For a file that is not a whole ``.npz`` of plain arrays (a CRC that does not match,
        a compressed member when ``mmap``, an object array).
    """
    if not mmap:
        with np.load(path) as data:
            return {name: data[name] for name in data.files}
    arrays = {}
    with zipfile.ZipFile(path) as archive, open(path, "rb") as fh:
        for info in archive.infolist():
            if info.compress_type != zipfile.ZIP_STORED:
                raise ValueError(f"{info.filename} is compressed, so it cannot be memory-mapped")
            fh.seek(info.header_offset + 26)
            name_length, extra_length = np.frombuffer(fh.read(4), dtype="<u2")
            start = info.header_offset + 30 + int(name_length) + int(extra_length)
            raw = np.memmap(path, dtype=np.uint8, mode="r", offset=start, shape=(info.file_size,)) \
                if info.file_size else np.empty(0, np.uint8)
            if zlib.crc32(raw) != info.CRC:
                raise ValueError(f"{info.filename} does not match its CRC")
            fh.seek(start)
            version = np.lib.format.read_magic(fh)
            shape, fortran, dtype = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                                     else np.lib.format.read_array_header_2_0)(fh)
            if dtype.hasobject:
                raise ValueError(f"{info.filename} holds Python objects")
            name = info.filename.removesuffix(".npy")
            if not shape or 0 in shape:
                fh.seek(start)
                arrays[name] = np.lib.format.read_array(fh, allow_pickle=False)
            else:
                arrays[name] = np.memmap(path, dtype=dtype, mode="r", offset=fh.tell(), shape=shape,
                                         order="F" if fortran else "C")
    return arrays


def shape_problem(arrays, expected):
    """What is wrong with the shapes and dtypes of named arrays, or None.

    Parameters
    ----------
    arrays : dict of str to ndarray
    expected : dict of str to (tuple, str)
        Each name's shape and dtype (``"float64"``, ``"int32"``, ...).

    Returns
    -------
    str or None

    Examples
    --------
    >>> shape_problem({"a": np.zeros((3, 2))}, {"a": ((3, 2), "float64")}) is None
    True
    >>> shape_problem({"a": np.zeros((3, 7), np.float32)}, {"a": ((3, 2), "float32")})
    'a has shape (3, 7), not (3, 2)'
    """
    for name, (shape, dtype) in expected.items():
        array = arrays[name]
        if array.shape != tuple(shape):
            return f"{name} has shape {array.shape}, not {tuple(shape)}"
        if array.dtype != np.dtype(dtype):
            return f"{name} has dtype {array.dtype}, not {np.dtype(dtype)}"
    return None


def cached(prefix, settings, build, read, write, mismatch=None, *, stacklevel=4):
    """The contents of the cached file of ``settings``: the first good one on the search path, or built.

    Each location of :func:`cache_dirs` is tried in order; a file there that ``read`` fails on or
    in which ``mismatch`` finds a problem is skipped with one warning naming it (and removed, so
    that it is rebuilt, where it can be written: see :func:`load`). If no location holds a good
    one, ``build()`` makes the contents and ``write`` stores them atomically in :func:`cache_dir`;
    when a location before that one (a shared, read-only cache) lacks the file, one warning
    names both, so that the instructor who prepared it can add it.

    Parameters
    ----------
    prefix : str
        The start of the file's name.
    settings : dict
        Everything that defines the contents (the key: see :func:`cache_file`).
    build : callable
        ``build()`` returns the contents.
    read : callable
        ``read(path)`` returns the contents of a file; any exception means it is corrupt.
    write : callable
        ``write(file_object, contents, key)`` stores them.
    mismatch : callable, optional
        ``mismatch(contents, key)`` says why the contents read are not what ``settings`` ask
        for, or returns None.
    stacklevel : int, default 4
        Of the warnings: 4 when a public function calls this directly.

    Returns
    -------
    object
        As read, or as built.

    Raises
    ------
    LinkageLabError
        If a location holds a directory or another non-file under the file's name (before any work).
    NotCached
        Within ``watch(build=False)``, instead of building.
    """
    name, key = _file_name(prefix, settings)
    used, may_build = _WATCH.get() or ([], True)
    looking = None if may_build else used
    check = None if mismatch is None else (lambda contents: mismatch(contents, key))
    tried = []
    for location in _read_locations(looking is None):
        path = location / name
        if not os.path.lexists(path):
            continue
        contents = load(path, read, check, stacklevel=stacklevel + 1, quiet=looking is not None,
                        remove=lambda loc=location: looking is None and _unusable(loc) is None, instead=_SHARED_INSTEAD)
        if contents is not None:
            used.append(path)
            return contents
        tried.append(location)
    if looking is not None:
        raise NotCached(name)
    target, locations = cache_dir(), cache_dirs()
    # a shared location before the personal one lacks it (with no personal location at all,
    # cache_dir() has just warned that it falls back to a temporary one)
    before = locations[:locations.index(target)] if target in locations else []
    missing = [loc for loc in before if loc not in tried and loc.is_dir()]
    if missing and (name, target) not in _WARNED_SHARED:
        _WARNED_SHARED.add((name, target))
        others = sorted(p.name for loc in missing for p in _listing(loc) if p.name.startswith(prefix + "-"))
        hint = (f" (it holds {', '.join(others)}: built by another version of linkage_lab or with other "
                "settings)" if others else "")
        warnings.warn(f"the shared cache {', '.join(map(str, missing))} has no {name}{hint}; building it into "
                      f"{target}. Run `python -m linkage_lab prepare --cache {missing[0]}` where it can be "
                      "written to add it there", RuntimeWarning, stacklevel=stacklevel)
    contents = build()
    write_atomic(target / name, lambda fh: write(fh, contents, key))
    used.append(target / name)
    return contents


def _read_locations(may_fall_back):
    """The locations to read from: :func:`cache_dirs`, then the temporary fallback if in use
    (found without creating anything: a personal location stays absent until a file is written)."""
    locations = cache_dirs()
    if may_fall_back and all(_unusable(loc, create=False) is not None for loc in locations):
        with contextlib.suppress(OSError):      # cache_dir() says so, and warns, when it writes
            locations.append(_temporary_cache_dir())
    return locations


def _listing(location):
    """The entries of a directory, or none if it cannot be listed."""
    try:
        return list(location.iterdir())
    except OSError:
        return []


def cached_arrays(prefix, settings, build, names, check=None, *, stacklevel=4):
    """Named arrays built by ``build()``, cached in one uncompressed ``.npz`` and read back memory-mapped.

    The file (:func:`cached`: the search path, shared read-only locations, atomic writes) also
    stores its key. A file that is corrupt, lacks one of ``names``, holds other settings, fails
    ``check``, or holds NaN or infinite floats is skipped with one warning naming it (removed
    where it can be written) and rebuilt.

    Parameters
    ----------
    prefix : str
        The start of the file's name.
    settings : dict
        Everything that defines the contents (the key; the package version is added).
    build : callable
        ``build()`` returns a dict holding at least ``names``.
    names : sequence of str
        The arrays a good file holds (besides ``key``).
    check : callable, optional
        ``check(arrays, settings)`` says what is wrong with arrays of the right names and key
        (shapes, counts, index ranges: see :func:`shape_problem`), or returns None.
    stacklevel : int, default 4
        Of the warning (see :func:`load`): 4 when a public function calls this directly.

    Returns
    -------
    dict of str to ndarray
        ``names``: memory-mapped read-only when read from the file, in memory when just built.

    Raises
    ------
    LinkageLabError
        If the cache file's name is taken by a directory or another non-file (before any work).
    NotCached
        Within ``watch(build=False)``, instead of building.
    """
    def mismatch(data, key):
        missing = [name for name in (*names, "key") if name not in data]
        if missing:
            return f"no {', '.join(missing)} in it"
        wanted = json.loads(key)
        try:
            stored = json.loads(str(data["key"]))
        except ValueError:
            stored = {}
        if stored != wanted:
            differ = sorted(k for k in wanted.keys() | stored.keys() if stored.get(k) != wanted.get(k))
            return f"built with other settings: {', '.join(differ)} differ"
        problem = None if check is None else check(data, wanted)
        if problem:
            return problem
        for name in names:
            if data[name].dtype.kind in "fc" and not np.isfinite(data[name]).all():
                return f"{name} holds NaN or infinite values"
        unaligned = [name for name in names if not data[name].flags.aligned]
        if unaligned:
            return f"{', '.join(unaligned)} not aligned in the file (an older layout, slow to read)"
        return None

    def write(fh, arrays, key):
        write_arrays(fh, {"key": np.array(key), **{name: arrays[name] for name in names}})

    arrays = cached(prefix, settings, build, lambda p: read_arrays(p, mmap=True), write, mismatch,
                    stacklevel=stacklevel + 1)
    return {name: arrays[name] for name in names}


def load(path, read, mismatch=None, *, stacklevel=4, remove=True, quiet=False, instead=""):
    """What ``read(path)`` gives for a cached file; None if there is none to use.

    A file that ``read`` fails on (corrupt, truncated, of another kind), or in which
    ``mismatch`` finds a problem, is removed with a warning that names it and the problem, so
    that the caller rebuilds it (or, where it is only read, left with one such warning).

    Parameters
    ----------
    path : pathlib.Path
    read : callable
        ``read(path)`` returns the contents; any exception means the file is corrupt.
    mismatch : callable, optional
        ``mismatch(contents)`` says why they are not what was asked for, or returns None if
        they are.
    stacklevel : int, default 4
        Of the warning: by default the caller of the public function whose helper calls this.
    remove : bool or callable, default True
        Remove a file that cannot be used (False: leave it, in a location that is only read);
        a callable is asked only then.
    quiet : bool, default False
        Do not warn.
    instead : str, default ""
        What happens instead of rebuilding the file in place, for the warning when it is not removed.

    Returns
    -------
    object or None
        None if the file does not exist or cannot be used.

    Raises
    ------
    LinkageLabError
        If ``path`` is a directory or another non-file (which a rebuild could not replace).
    """
    if not path.exists():
        return None
    if not path.is_file():
        raise LinkageLabError(f"the cache file {path} is a directory or another non-file; remove it, or set "
                              "LINKAGE_LAB_CACHE to another directory")
    try:
        contents = read(path)
        problem = None if mismatch is None else mismatch(contents)
        if problem is None:
            return contents
        problem = f"does not hold what was asked for ({problem})"
    except Exception as exc:  # any unreadable file: rebuild rather than fail
        problem = f"is corrupt ({exc})"
    remove = remove() if callable(remove) else remove
    if not quiet and (path, problem) not in _WARNED_SHARED:
        if not remove:
            _WARNED_SHARED.add((path, problem))
        warnings.warn(f"the cache file {path} {problem}; {'rebuilding it' if remove else instead}", RuntimeWarning,
                      stacklevel=stacklevel)
    if remove:
        with contextlib.suppress(OSError):   # replaced by the rebuild anyway
            path.unlink(missing_ok=True)
    return None
