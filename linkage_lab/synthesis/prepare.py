"""Everything the notebooks and :func:`~.pipeline.synthesize` cache, built ahead of time.

``python -m linkage_lab prepare [--cache DIR] [--check]`` runs :func:`prepare`: the training and
test sets, the three atlases (with their search arrays) and the networks the notebooks train,
each written atomically into the cache (see :mod:`linkage_lab.cache`), so that a class's first
synthesis of each kind reads memory-mapped files instead of building them. The parts are built
in as many worker processes as there are cores (two at most, forked; on systems other than
Linux, in one thread), in the order of :data:`PARTS`, each once the parts it needs are built:
the networks' training (one core) starts beside the partial atlas (the longest), and the other
atlases (all cores) keep both busy to the end. A hub prepares the cache once in its image and
makes it read-only; students put it first on their search path,
``LINKAGE_LAB_CACHE=/srv/linkage_lab:~/.cache/linkage_lab``.
"""

from __future__ import annotations

import multiprocessing
import os
import resource
import sys
import time
import warnings
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, ThreadPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from ..cache import NotCached, watch, writable_cache_dir
from .atlas import crossing_atlas, default_atlas, partial_atlas
from .dataset import _available_cores, build_dataset, quiet_builds
from .network import paper_network

__all__ = ["PARTS", "Part", "PartStatus", "prepare", "check_prepared", "describe", "summed_peak_mb"]


@dataclass(frozen=True)
class Part:
    """One thing the cache holds: what it is, who uses it, how to build it, about how long it takes.

    Attributes
    ----------
    name : str
    used_by : str
    build : callable
        Builds it through the cache (or reads it, when the cache holds it).
    seconds : float
        About how long it takes to build on two cores (the progress bar's weight).
    needs : tuple of str, default ()
        The names of parts it reads (built before it starts, so that nothing is built twice).
    """

    name: str
    used_by: str
    build: callable
    seconds: float
    needs: tuple = ()


def _networks():
    """The networks that notebooks 12 and 18 train: 500, 1,000 and 2,000 linkages; (64, 64) on 5,000.

    Trained with one BLAS thread: their matrices are small, so more threads only wait on each
    other (and on the atlas built beside them); the weights are the same to the bit.
    """
    from threadpoolctl import threadpool_limits  # scikit-learn's own dependency

    with threadpool_limits(1):
        return [paper_network(n) for n in (500, 1000, 2000)] + [paper_network(5000, hidden_layer_sizes=(64, 64))]


#: What ``prepare`` builds, in the order it starts them (``__wrapped__``: past the per-process
#: memory caches, to the files).
PARTS = (
    Part("the training set (5,000 linkages)", "synthesize(method='paper'), notebooks 06, 10, 12, 18",
         lambda: build_dataset(5000, seed=0), 1),
    Part("the test sets (1,000 and 300 linkages)", "notebooks 06, 12, 18",
         lambda: (build_dataset(1000, seed=1), build_dataset(300, seed=77)), 1),
    Part("the trained networks (500, 1,000, 2,000 linkages; 64 x 64)", "notebooks 12, 18", _networks, 15,
         needs=("the training set (5,000 linkages)",)),
    Part("the partial atlas (20,000 linkages x 72 sub-arcs)", 'synthesize(mode="partial")',
         partial_atlas.__wrapped__, 25),
    Part("the descriptor atlas (200,000 linkages)", "synthesize of a simple closed curve",
         default_atlas.__wrapped__, 20),
    Part("the crossing atlas (150,000 linkages)", "synthesize of a self-crossing curve",
         crossing_atlas.__wrapped__, 20),
)


@dataclass
class PartStatus:
    """What the cache holds of one :class:`Part`.

    Attributes
    ----------
    part : Part
    files : list of pathlib.Path
        Its files found (or built).
    missing : str or None
        The first of its files that is not there (``check``), or None.
    seconds : float
        How long building (or finding) it took.
    peak_mb : float
        The peak memory (maximum resident set) of the process that built it, by then (``prepare``).
    pid : int
        That process's id (``prepare``), or 0.
    cpu_seconds : float
        The processor time (user + system, all its threads) that process spent on it (``prepare``).
    """

    part: Part
    files: list = field(default_factory=list)
    missing: str | None = None
    seconds: float = 0.0
    peak_mb: float = 0.0
    pid: int = 0
    cpu_seconds: float = 0.0


def summed_peak_mb(statuses):
    """The peak memory of ``prepare``: this process's and each of its workers', summed.

    An upper bound of the memory all of them held at once (each process's peak counts, and the
    pages a forked worker shares with this process count in both).

    Parameters
    ----------
    statuses : list of PartStatus
        From :func:`prepare`.

    Returns
    -------
    float
        MB.
    """
    workers = {}
    for status in statuses:
        if status.pid != os.getpid():      # a worker process (a thread's peak is this process's)
            workers[status.pid] = max(workers.get(status.pid, 0.0), status.peak_mb)
    return _peak_mb() + sum(workers.values())


@contextmanager
def _cache_at(folder):
    """``LINKAGE_LAB_CACHE`` set to ``folder`` within the block (None: as it is)."""
    if folder is None:
        yield
        return
    before = os.environ.get("LINKAGE_LAB_CACHE")
    os.environ["LINKAGE_LAB_CACHE"] = str(folder)
    try:
        yield
    finally:
        if before is None:
            del os.environ["LINKAGE_LAB_CACHE"]
        else:
            os.environ["LINKAGE_LAB_CACHE"] = before


def _peak_mb():
    """This process's peak resident memory so far, in MB."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _cpu_seconds():
    """This process's processor time so far (user + system, all threads)."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _build_part(index):
    """Build ``PARTS[index]`` (in a worker): its files, seconds, the worker's id, peak memory and
    processor seconds, and the warnings it gave (``(message, category)``, for the parent to give again)."""
    start, cpu = time.perf_counter(), _cpu_seconds()
    with quiet_builds(), watch() as used, warnings.catch_warnings(record=True) as given:
        warnings.simplefilter("always")
        PARTS[index].build()
    return (sorted(set(used)), time.perf_counter() - start, os.getpid(), _peak_mb(), _cpu_seconds() - cpu,
            [(str(w.message), w.category) for w in given])


def _next_part(waiting, done):
    """Of the parts ``waiting`` (indexes of PARTS, in order), the first whose ``needs`` are all ``done``, or None."""
    return next((i for i in waiting if all(name in done for name in PARTS[i].needs)), None)


def _workers():
    """The pool ``prepare`` builds in: on Linux, one forked process per core (two at most; a forked
    worker sees this process's PARTS, as a test sets them); elsewhere, where forking is not safe or
    not there, one thread of this process."""
    if sys.platform.startswith("linux"):
        workers = max(1, min(2, _available_cores(), len(PARTS)))
        return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork")), workers
    return ThreadPoolExecutor(1), 1


def prepare(cache=None, progress=True):
    """Build every part of :data:`PARTS` that the cache lacks (about a minute on two cores).

    The parts are built in worker processes (one per core, two at most; on systems other than
    Linux, in one thread), in the order of :data:`PARTS`, each once the parts it ``needs`` are built.

    Parameters
    ----------
    cache : str or pathlib.Path, optional
        The folder to build into (created if missing); default: the first writable location of
        ``LINKAGE_LAB_CACHE`` (parts found earlier on that search path are not built again).
    progress : bool, default True
        One progress bar that names the parts being built.

    Returns
    -------
    folder : pathlib.Path
        Where new files went.
    statuses : list of PartStatus
        In the order of :data:`PARTS`.

    Raises
    ------
    LinkageError
        If the folder cannot be written (before any work).
    """
    from tqdm.auto import tqdm

    with _cache_at(cache):
        folder = writable_cache_dir()
        statuses, waiting, running = {}, list(range(len(PARTS))), {}
        total = sum(part.seconds for part in PARTS)
        pool, workers = _workers()
        with tqdm(total=total, disable=not progress, unit="s", bar_format="{desc} {bar} [{elapsed}]") as bar, pool:
            while waiting or running:
                built = {PARTS[i].name for i in statuses}
                while len(running) < workers and (index := _next_part(waiting, built)) is not None:
                    waiting.remove(index)
                    running[pool.submit(_build_part, index)] = index
                bar.set_description_str("building " + ", ".join(PARTS[i].name for i in sorted(running.values())))
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    index = running.pop(future)
                    files, seconds, pid, peak, cpu, given = future.result()
                    for message, category in given:
                        warnings.warn(message, category, stacklevel=2)
                    statuses[index] = PartStatus(PARTS[index], files, None, seconds, peak, pid, cpu)
                    bar.update(PARTS[index].seconds)
    return folder, [statuses[i] for i in range(len(PARTS))]


def check_prepared(cache=None):
    """What the cache holds of each part of :data:`PARTS`, without building, writing or warning.

    Parameters
    ----------
    cache : str or pathlib.Path, optional
        The folder to look in; default: the search path of ``LINKAGE_LAB_CACHE``.

    Returns
    -------
    list of PartStatus
        ``missing`` names the first file a part lacks (None: it is all there).
    """
    statuses = []
    with _cache_at(cache):
        for part in PARTS:
            start = time.perf_counter()
            with watch(build=False) as used:
                try:
                    part.build()
                    missing = None
                except NotCached as exc:
                    missing = exc.name
            statuses.append(PartStatus(part, sorted(set(used)), missing, time.perf_counter() - start))
    return statuses


def describe(statuses, folder=None):
    """Lines that say, per part, whether the cache holds it and where (for the command line).

    Parameters
    ----------
    statuses : list of PartStatus
    folder : pathlib.Path, optional
        Where new files went (``prepare``).

    Returns
    -------
    list of str
    """
    lines = [] if folder is None else [f"prepared {Path(folder)}"]
    workers = {status.pid for status in statuses if status.pid} - {os.getpid()}
    for status in statuses:
        if status.missing:
            lines.append(f"missing  {status.part.name}: no {status.missing} (used by {status.part.used_by})")
        else:
            places = sorted({str(path.parent) for path in status.files})
            size = sum(path.stat().st_size for path in status.files if path.exists()) / 1e6
            lines.append(f"ok       {status.part.name}: {len(status.files)} file(s), {size:.0f} MB in "
                         f"{', '.join(places)} ({status.seconds:.1f} s"
                         + (f", {status.cpu_seconds:.1f} CPU s)" if status.pid else ")"))
    if any(status.pid for status in statuses):
        lines.append(f"peak memory {summed_peak_mb(statuses):.0f} MB (this process and its {len(workers)} "
                     "worker(s), each one's peak, summed)")
    return lines
