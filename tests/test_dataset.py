"""Tests of linkage_lab.synthesis.dataset: training sets, atlases, their cache; and the held-out targets of
linkage_lab.teaching.evaluation."""

import errno
import json
import os
import tempfile
import warnings

import numpy as np
import pytest
from scipy import optimize

from linkage_lab import (
    FourBar,
    LinkageLabError,
    coupler_curve,
    crank_turns_fully,
    fourier_descriptors,
    is_crank_rocker,
    rms_point_error,
)
from linkage_lab import cache as disk_cache  # the fixture `cache` is a directory
from linkage_lab.curves import is_simple_curve, rms_radius
from linkage_lab.descriptors import turning_number
from linkage_lab.synthesis import dataset
from linkage_lab.synthesis.sampling import sample_crank_rockers
from linkage_lab.teaching.evaluation import heldout_targets


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty, private cache directory for one test."""
    monkeypatch.setenv("LINKAGE_LAB_CACHE", str(tmp_path))
    return tmp_path


@pytest.fixture(scope="module")
def small():
    return dataset.build_dataset(400, seed=11, cache=False)


# --- build_dataset: contents --------------------------------------------------------------

def test_dataset_shapes_and_counts(small):
    X, Y = small
    assert X.shape == (len(small), 22)
    assert Y.shape == (len(small), 5)
    assert small.n_sampled == 400
    assert len(small) + small.n_excluded == 400
    assert 0 < small.n_excluded < 400 // 2   # some figure-eights/loops exist, but not most
    assert np.isfinite(X).all() and np.isfinite(Y).all()


def test_dataset_m_sets_the_width():
    X, Y = dataset.build_dataset(60, m=5, seed=3, cache=False)
    assert X.shape[1] == 10 and Y.shape[1] == 5


def test_every_dataset_row_is_a_crank_rocker_within_the_papers_ranges(small):
    _, Y = small
    for row in Y:
        assert is_crank_rocker(FourBar.from_params(row))
    assert crank_turns_fully(Y).all()
    assert (Y[:, :4] >= 1).all() and (Y[:, :4] <= 5).all()          # Eq 2
    assert (Y[:, 4] >= 0).all() and (Y[:, 4] <= 2 * np.pi).all()


def test_dataset_rows_are_descriptors_of_their_linkages(small):
    """Independent recomputation, one linkage at a time through the public API."""
    X, Y = small
    for i in (0, 1, len(Y) // 2, len(Y) - 1):
        curve = coupler_curve(FourBar.from_params(Y[i]), n_points=360)
        np.testing.assert_allclose(X[i], fourier_descriptors(curve), rtol=0, atol=1e-12)
        assert abs(turning_number(curve)) == 1


def test_excluded_linkages_are_exactly_the_non_simple_ones():
    """Re-draw the same linkages from the same seed and classify each one separately."""
    n = 150
    ds = dataset.build_dataset(n, seed=5, cache=False)
    params = sample_crank_rockers(n, seed=np.random.default_rng(5))
    simple = np.array([abs(turning_number(coupler_curve(FourBar.from_params(p)))) == 1 for p in params])
    np.testing.assert_array_equal(ds.Y, params[simple])
    assert ds.n_excluded == int((~simple).sum())


def test_dataset_is_deterministic_by_seed():
    a = dataset.build_dataset(120, seed=4, cache=False)
    b = dataset.build_dataset(120, seed=4, cache=False)
    c = dataset.build_dataset(120, seed=5, cache=False)
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.Y, b.Y)
    assert a.n_excluded == b.n_excluded
    assert not np.array_equal(a.Y[:10], c.Y[:10])


def test_atlas_uses_the_wider_atlas_ranges():
    atlas = dataset.build_atlas(300, seed=1, cache=False, chunk_size=128)
    X, Y = atlas
    assert X.shape == (len(atlas), 22) and Y.shape == (len(atlas), 5)
    assert len(atlas) + atlas.n_excluded == 300
    assert crank_turns_fully(Y).all()
    lo, hi = dataset.ATLAS_RANGES["r5_range"]
    assert (Y[:, 3] >= lo).all() and (Y[:, 3] <= hi).all()
    assert Y[:, :3].max() > 5          # beyond the paper's Eq 2 box
    assert Y[:, 3].min() < 1


def test_empty_dataset():
    ds = dataset.build_dataset(0, seed=0, cache=False)
    assert ds.X.shape == (0, 22) and ds.Y.shape == (0, 5) and ds.n_excluded == 0


# --- linkage_descriptors ---------------------------------------------------------------------

def test_linkage_descriptors_threads_and_chunks_agree():
    params = sample_crank_rockers(230, seed=2)
    params[::7, 1] = 0.3                     # some rows that do not assemble
    one, mask1 = dataset.linkage_descriptors(params, n_jobs=1)
    two, mask2 = dataset.linkage_descriptors(params, n_jobs=2, chunk_size=37)
    ser, mask3 = dataset.linkage_descriptors(params, n_jobs=1, chunk_size=50)
    big, mask4 = dataset.linkage_descriptors(params, n_jobs=2, chunk_size=10_000)
    for d, m in ((two, mask2), (ser, mask3), (big, mask4)):
        np.testing.assert_array_equal(d, one)       # NaN rows compare equal too
        np.testing.assert_array_equal(m, mask1)
    assert not mask1[::7].any()
    assert np.isnan(one[~mask1]).all() and np.isfinite(one[mask1]).all()
    assert one.shape == (230, 22)


def test_linkage_descriptors_do_not_depend_on_the_number_of_threads():
    params = sample_crank_rockers(300, seed=9)
    one, mask1 = dataset.linkage_descriptors(params, n_jobs=1, chunk_size=40)
    three, mask3 = dataset.linkage_descriptors(params, n_jobs=3, chunk_size=40)
    default, mask_default = dataset.linkage_descriptors(params, chunk_size=40)
    for d, m in ((three, mask3), (default, mask_default)):
        np.testing.assert_array_equal(d, one)
        np.testing.assert_array_equal(m, mask1)
    assert 0 < mask1.sum() < 300


def test_linkage_descriptors_use_every_available_core_by_default(monkeypatch):
    workers = []

    class Recording(dataset.ThreadPoolExecutor):
        def __init__(self, max_workers):
            workers.append(max_workers)
            super().__init__(max_workers)

    monkeypatch.setattr(dataset, "ThreadPoolExecutor", Recording)
    monkeypatch.setattr(dataset, "_available_cores", lambda: 5)
    dataset.linkage_descriptors(sample_crank_rockers(20, seed=1), chunk_size=4)
    dataset.linkage_descriptors(sample_crank_rockers(20, seed=1), n_jobs=2, chunk_size=4)
    assert workers == [5, 2]


def test_available_cores_is_this_processs_share_of_the_machine():
    cores = dataset._available_cores()
    assert 1 <= cores <= os.cpu_count()
    if hasattr(os, "sched_getaffinity"):
        assert cores == len(os.sched_getaffinity(0))


@pytest.mark.parametrize("n_jobs", [0, -1, 2.5, "2"])
def test_linkage_descriptors_refuse_a_bad_number_of_threads(n_jobs):
    with pytest.raises(LinkageLabError, match=r"n_jobs \(the number of threads\) must be"):
        dataset.linkage_descriptors(sample_crank_rockers(3, seed=1), n_jobs=n_jobs)


def test_linkage_descriptors_of_no_linkages():
    d, mask = dataset.linkage_descriptors(np.empty((0, 5)), m=4)
    assert d.shape == (0, 8) and mask.shape == (0,)


# --- the cache ---------------------------------------------------------------------------------

def test_cache_dir_follows_the_environment(cache):
    assert disk_cache.cache_dir() == cache


def test_cache_dir_is_created(tmp_path, monkeypatch):
    target = tmp_path / "a" / "b"
    monkeypatch.setenv("LINKAGE_LAB_CACHE", str(target))
    assert disk_cache.cache_dir() == target and target.is_dir()


def test_cache_hit_returns_equal_arrays_without_recomputing(cache, monkeypatch):
    first = dataset.build_dataset(150, seed=3)
    files = list(cache.glob("dataset-*.npz"))
    assert len(files) == 1

    def no_recomputation(*args, **kwargs):
        raise AssertionError("the cached dataset was recomputed")

    monkeypatch.setattr(dataset, "linkage_descriptors", no_recomputation)
    second = dataset.build_dataset(150, seed=3)
    np.testing.assert_array_equal(second.X, first.X)
    np.testing.assert_array_equal(second.Y, first.Y)
    assert (second.n_sampled, second.n_excluded) == (first.n_sampled, first.n_excluded)
    # and a computation is really what the patch would catch
    with pytest.raises(AssertionError, match="recomputed"):
        dataset.build_dataset(151, seed=3)


def test_cache_false_neither_reads_nor_writes(cache):
    dataset.build_dataset(80, seed=1, cache=False)
    assert list(cache.iterdir()) == []


def test_cache_key_changes_with_every_argument(cache, monkeypatch):
    dataset.build_dataset(80, seed=1)
    dataset.build_dataset(81, seed=1)
    dataset.build_dataset(80, seed=2)
    dataset.build_dataset(80, seed=1, m=6)
    dataset.build_dataset(80, seed=1, n_points=200)
    dataset.build_atlas(80, seed=1)
    dataset.build_atlas(80, seed=1, ranges={**dataset.ATLAS_RANGES, "r5_range": (1.0, 2.0)})
    assert len(list(cache.glob("*.npz"))) == 7
    monkeypatch.setattr(disk_cache, "__version__", "999.0")
    dataset.build_dataset(80, seed=1)
    assert len(list(cache.glob("*.npz"))) == 8


def test_cached_and_fresh_builds_agree(cache):
    cached = dataset.build_dataset(90, seed=8)
    again = dataset.build_dataset(90, seed=8)
    fresh = dataset.build_dataset(90, seed=8, cache=False)
    np.testing.assert_array_equal(again.X, fresh.X)
    np.testing.assert_array_equal(cached.Y, fresh.Y)


def test_corrupt_cache_is_rebuilt_with_a_warning(cache):
    original = dataset.build_dataset(100, seed=6)
    (path,) = cache.glob("dataset-*.npz")
    path.write_bytes(b"this is not an npz file")
    with pytest.warns(RuntimeWarning, match="corrupt"):
        rebuilt = dataset.build_dataset(100, seed=6)
    np.testing.assert_array_equal(rebuilt.X, original.X)
    np.testing.assert_array_equal(rebuilt.Y, original.Y)
    with np.load(path) as data:                      # the file was rewritten and is valid
        np.testing.assert_array_equal(data["Y"], original.Y)


def test_truncated_cache_is_rebuilt_with_a_warning(cache):
    original = dataset.build_atlas(100, seed=6)
    (path,) = cache.glob("atlas-*.npz")
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.warns(RuntimeWarning, match=str(path.name)):
        rebuilt = dataset.build_atlas(100, seed=6)
    np.testing.assert_array_equal(rebuilt.X, original.X)


def rewrite_npz(path, **changes):
    """Rewrite a cached npz with some arrays replaced (None removes one)."""
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    arrays.update(changes)
    with open(path, "wb") as fh:
        np.savez(fh, **{k: v for k, v in arrays.items() if v is not None})


def test_cache_file_with_other_arrays_is_rebuilt_with_a_warning(cache):
    original = dataset.build_dataset(100, seed=6)
    (path,) = cache.glob("dataset-*.npz")
    with open(path, "wb") as fh:
        np.savez(fh, A=np.zeros(3))                   # a valid npz, but not ours: no X, Y, ...
    with pytest.warns(RuntimeWarning, match=r"does not hold what was asked for \(no X, Y, n_sampled"):
        rebuilt = dataset.build_dataset(100, seed=6)
    np.testing.assert_array_equal(rebuilt.X, original.X)
    with np.load(path) as data:
        assert set(data.files) == set(dataset.CACHE_ARRAYS)


def test_cache_file_without_its_key_is_rebuilt_with_a_warning(cache):
    dataset.build_dataset(100, seed=6)
    (path,) = cache.glob("dataset-*.npz")
    rewrite_npz(path, key=None)                        # the layout before CACHE_FORMAT 2
    with pytest.warns(RuntimeWarning, match="no key"):
        dataset.build_dataset(100, seed=6)


@pytest.mark.parametrize("keep_counts", [True, False])
def test_truncated_but_valid_atlas_is_rebuilt_with_a_warning(cache, keep_counts):
    """Three rows of a 300-linkage atlas, in a readable file: used silently before (and the
    synthesis error rose from 0.05% to 9%); the shape or the counts give it away."""
    original = dataset.build_atlas(300, seed=6)
    (path,) = cache.glob("atlas-*.npz")
    counts = {} if keep_counts else {"n_sampled": np.array(3), "n_excluded": np.array(0)}
    rewrite_npz(path, X=original.X[:3], Y=original.Y[:3], **counts)
    match = "X has shape \\(3, 22\\), not" if keep_counts else "3 linkages sampled and 0 excluded, for n = 300"
    with pytest.warns(RuntimeWarning, match=match):
        rebuilt = dataset.build_atlas(300, seed=6)
    assert len(rebuilt) == len(original) > 3
    np.testing.assert_array_equal(rebuilt.Y, original.Y)


def test_cache_file_of_other_settings_is_rebuilt_with_a_warning(cache):
    """A file copied over another's name: the settings stored in it do not match."""
    dataset.build_dataset(100, seed=6)
    (path6,) = cache.glob("dataset-*.npz")
    seven = dataset.build_dataset(100, seed=7)
    (path7,) = set(cache.glob("dataset-*.npz")) - {path6}
    path6.write_bytes(path7.read_bytes())
    with pytest.warns(RuntimeWarning, match="built with other settings: seed differ"):
        six = dataset.build_dataset(100, seed=6)
    assert not np.array_equal(six.Y, seven.Y)
    np.testing.assert_array_equal(six.Y, dataset.build_dataset(100, seed=6, cache=False).Y)


def test_cache_file_with_nan_is_rebuilt_with_a_warning(cache):
    original = dataset.build_dataset(100, seed=6)
    (path,) = cache.glob("dataset-*.npz")
    rewrite_npz(path, Y=np.where(np.arange(5) == 2, np.nan, original.Y))
    with pytest.warns(RuntimeWarning, match="Y holds NaN"):
        rebuilt = dataset.build_dataset(100, seed=6)
    np.testing.assert_array_equal(rebuilt.Y, original.Y)


def test_cache_file_with_the_stored_key_is_read_without_a_warning(cache):
    dataset.build_dataset(100, seed=6)
    (path,) = cache.glob("dataset-*.npz")
    with np.load(path) as data:
        stored = json.loads(str(data["key"]))
    assert stored["seed"] == 6 and stored["n"] == 100 and stored["format"] == dataset.CACHE_FORMAT
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dataset.build_dataset(100, seed=6)


# --- a cache directory that cannot be used -------------------------------------------------------

@pytest.fixture
def temporary(tmp_path, monkeypatch):
    """The system's temporary directory, redirected into the test's own."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    disk_cache._fresh_temporary_cache_dir.cache_clear()
    yield tmp
    disk_cache._fresh_temporary_cache_dir.cache_clear()


def fallback_name():
    return f"linkage_lab-{os.getuid() if hasattr(os, 'getuid') else __import__('getpass').getuser()}"


def builds_with_one_warning(configured):
    """Build a dataset and an atlas with the cache on, twice each; return the one warning."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        first = dataset.build_dataset(60, seed=1)
        dataset.build_atlas(60, seed=1)
        second = dataset.build_dataset(60, seed=1)
        disk_cache.cache_dir()
    np.testing.assert_array_equal(first.X, second.X)
    messages = [str(w.message) for w in caught]
    assert len(messages) == 1, messages
    assert caught[0].category is RuntimeWarning
    assert str(configured) in messages[0] and "LINKAGE_LAB_CACHE" in messages[0]
    return messages[0]


def test_cache_under_a_regular_file_falls_back_to_a_temporary_directory(tmp_path, monkeypatch, temporary):
    (tmp_path / "a-file").write_text("not a directory")
    configured = tmp_path / "a-file" / "cache"
    monkeypatch.setenv("LINKAGE_LAB_CACHE", str(configured))
    message = builds_with_one_warning(configured)
    assert "Not a directory" in message
    fallback = temporary / fallback_name()
    assert disk_cache.cache_dir() == fallback and str(fallback) in message
    assert len(list(fallback.glob("*.npz"))) == 2                    # the cache works there
    assert (fallback.stat().st_mode & 0o777) == 0o700


def test_read_only_cache_falls_back_to_a_temporary_directory(cache, monkeypatch, temporary):
    """A read-only file system for the cache only."""
    refuse_writes_in(cache, monkeypatch, errno.EROFS)
    message = builds_with_one_warning(cache)
    assert "Read-only file system" in message
    assert disk_cache.cache_dir() == temporary / fallback_name()
    assert list(cache.glob("*.npz")) == []                           # nothing written there


def refuse_writes_in(cache, monkeypatch, error_number):
    """Make writing into ``cache`` fail with ``error_number`` (simulated: root may write anywhere)."""
    real = tempfile.NamedTemporaryFile

    def refusing(*args, dir=None, **kwargs):
        if dir is not None and os.path.samefile(dir, cache):
            raise OSError(error_number, os.strerror(error_number))
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "NamedTemporaryFile", refusing)


def test_cache_without_write_permission_falls_back_to_a_temporary_directory(cache, monkeypatch, temporary):
    refuse_writes_in(cache, monkeypatch, errno.EACCES)
    assert "Permission denied" in builds_with_one_warning(cache)
    assert list(cache.glob("*.npz")) == []


def test_a_shared_temporary_fallback_is_not_trusted(tmp_path, monkeypatch, temporary):
    """``<tmp>/linkage_lab-<uid>`` that others may write to is not read from."""
    (tmp_path / "a-file").write_text("")
    monkeypatch.setenv("LINKAGE_LAB_CACHE", str(tmp_path / "a-file"))
    shared = temporary / fallback_name()
    shared.mkdir()
    shared.chmod(0o777)
    with pytest.warns(RuntimeWarning, match="LINKAGE_LAB_CACHE"):
        chosen = disk_cache.cache_dir()
    assert chosen != shared and chosen.parent == temporary
    assert (chosen.stat().st_mode & 0o777) == 0o700
    assert disk_cache.cache_dir() == chosen                           # the same one from now on


def test_write_atomic_and_cache_dir_keep_their_signatures(cache):
    """dataset.py and network.py use both."""
    target = disk_cache.cache_dir() / "blob.bin"
    disk_cache.write_atomic(target, lambda fh: fh.write(b"ok"))
    assert target.read_bytes() == b"ok"


def test_write_leaves_no_temporary_files(cache):
    dataset.build_dataset(70, seed=2)
    dataset.build_atlas(70, seed=2)
    names = sorted(p.name for p in cache.iterdir())
    assert len(names) == 2 and all(n.endswith(".npz") for n in names), names


def test_failed_write_leaves_neither_file_nor_temporary(cache, monkeypatch):
    def disk_full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np.lib.format, "write_array", disk_full)
    with pytest.raises(OSError, match="No space"):
        dataset.build_dataset(60, seed=2)
    assert list(cache.iterdir()) == []


# --- held-out targets ------------------------------------------------------------------------

def _distance_to_coupler_curve(placed, z, n_grid=4096):
    """Distance from z to the placed linkage's coupler curve: nearest grid angle, then a
    Gauss-Newton solve of P(t) = z for the crank angle t (quadratic convergence near the curve)."""
    t = 2 * np.pi * np.arange(n_grid) / n_grid
    t0 = t[np.argmin(np.abs(placed.coupler_curve(angles=t) - z))]

    def gap(s):
        d = placed.coupler_curve(angles=s)[0] - z
        return [d.real, d.imag]

    fit = optimize.least_squares(gap, [t0], xtol=1e-15, ftol=1e-15, gtol=1e-15)
    return float(np.hypot(*fit.fun))


@pytest.fixture(scope="module")
def targets():
    return heldout_targets(12, seed=31)


def test_heldout_points_lie_on_the_generating_linkage(targets):
    for points, placed in targets:
        scale = rms_radius(points)
        exact = [_distance_to_coupler_curve(placed, z) for z in points[:: max(1, len(points) // 10)]]
        assert max(exact) < 1e-9 * scale
        dense = placed.coupler_curve(n_points=20_000)     # chord sagitta ~1e-7 of the radius
        assert rms_point_error(points, dense) < 1e-6 * scale
        # the check can fail: the curve of a slightly different linkage misses the points
        other = type(placed)(placed.O2, placed.O4, placed.r2, placed.r3 * 1.001, placed.r4,
                             placed.r5, placed.theta_c, branch=placed.branch)
        assert rms_point_error(points, other.coupler_curve(n_points=20_000)) > 1e-5 * scale


def test_heldout_counts_simple_curves_and_crank_rockers(targets):
    assert len(targets) == 12
    for points, placed in targets:
        assert np.iscomplexobj(points) and points.ndim == 1
        assert 40 <= len(points) <= 200
        assert is_crank_rocker(placed)
        dense = placed.coupler_curve(n_points=720)
        assert abs(turning_number(dense)) == 1 and is_simple_curve(dense)
        fb = placed.to_fourbar()                          # the paper's Eq 2 box
        assert np.all((fb.params[:4] >= 1 - 1e-9) & (fb.params[:4] <= 5 + 1e-9))
    assert len({len(p) for p, _ in targets}) > 3           # irregular counts
    assert {placed.branch for _, placed in targets} == {-1, 1}   # mirrored at random


def test_heldout_targets_are_deterministic_and_respect_points_range():
    a = heldout_targets(3, seed=5, points_range=(10, 12))
    b = heldout_targets(3, seed=5, points_range=(10, 12))
    c = heldout_targets(3, seed=6, points_range=(10, 12))
    for (pa, la), (pb, lb) in zip(a, b):
        np.testing.assert_array_equal(pa, pb)
        assert la == lb
        assert 10 <= len(pa) <= 12
    assert a[0][1] != c[0][1]


def test_heldout_targets_are_unseen_linkages(targets):
    """Different seeds from training: no target linkage is in a training set of the default seed."""
    _, Y = dataset.build_dataset(500, seed=0, cache=False)
    for _, placed in targets:
        p = placed.to_fourbar().params
        assert np.min(np.abs(Y[:, :4] - p[:4]).max(axis=1)) > 1e-6
