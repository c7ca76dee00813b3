"""Tests of linkage_lab.cache: file names from settings, atomic writes, validated loads, the version.

The cache directory's fallbacks, and the datasets and networks built through the cache, are
tested in tests/test_dataset.py and tests/test_network.py.
"""

import importlib.metadata
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import tomllib
from hypothesis import given
from hypothesis import strategies as st

import linkage_lab
from linkage_lab import cache

settings_values = st.dictionaries(st.text("abcdefgh_", min_size=1, max_size=6),
                                  st.one_of(st.integers(), st.text(max_size=5)),
                                  max_size=5)


@pytest.fixture
def directory(tmp_path, monkeypatch):
    """An empty, private cache directory for one test."""
    monkeypatch.setenv("LINKAGE_LAB_CACHE", str(tmp_path))
    return tmp_path


# --- the version ------------------------------------------------------------------------------------

def test_the_version_is_pyprojects_as_installed():
    with open(Path(__file__).parents[1] / "pyproject.toml", "rb") as fh:
        declared = tomllib.load(fh)["project"]["version"]
    assert linkage_lab.__version__ == importlib.metadata.version("linkage_lab") == declared
    assert cache.__version__ is linkage_lab.__version__


# --- cache_file ---------------------------------------------------------------------------------------

def test_cache_file_by_hand(directory):
    path, key = cache.cache_file("atlas", {"seed": 3, "n": 10})
    assert path.parent == directory and path.suffix == ".npz" and path.name.startswith("atlas-")
    assert len(path.stem) == len("atlas-") + 16
    assert key == json.dumps({"n": 10, "seed": 3, "version": linkage_lab.__version__})


@given(settings_values, settings_values)
def test_equal_settings_name_the_same_file_and_others_another(first, second):
    path, key = cache.cache_file("kind", first)
    again, same_key = cache.cache_file("kind", dict(reversed(list(first.items()))))
    assert (again, same_key) == (path, key)                  # the order of the settings does not matter
    assert json.loads(key) == {"version": linkage_lab.__version__, **first}
    other, other_key = cache.cache_file("kind", second)
    assert (other == path) == (other_key == key) == (second == first)


def test_cache_file_changes_with_the_prefix_and_the_version(directory, monkeypatch):
    path, _ = cache.cache_file("dataset", {"n": 1})
    assert cache.cache_file("atlas", {"n": 1})[0].name != path.name
    monkeypatch.setattr(cache, "__version__", "999.0")
    assert cache.cache_file("dataset", {"n": 1})[0] != path


def test_cache_file_writes_values_that_are_not_json_by_str(directory):
    _, key = cache.cache_file("kind", {"where": Path("/a/b")})
    assert json.loads(key)["where"] == "/a/b"


# --- write_atomic --------------------------------------------------------------------------------------

def test_a_failed_write_keeps_the_previous_file_and_leaves_no_temporary(directory):
    target = directory / "blob.bin"
    cache.write_atomic(target, lambda fh: fh.write(b"first"))

    def half_then_fail(fh):
        fh.write(b"half")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space"):
        cache.write_atomic(target, half_then_fail)
    assert target.read_bytes() == b"first"
    assert [p.name for p in directory.iterdir()] == ["blob.bin"]


# --- load ------------------------------------------------------------------------------------------------

def saved(directory, **arrays):
    path = directory / "thing.npz"
    cache.write_atomic(path, lambda fh: np.savez(fh, **arrays))
    return path


def test_load_of_a_missing_file_is_none_without_a_warning(directory):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert cache.load(directory / "absent.npz", cache.read_arrays) is None


def test_load_returns_what_read_gives_when_nothing_is_wrong(directory):
    path = saved(directory, X=np.arange(3.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        arrays = cache.load(path, cache.read_arrays, mismatch=lambda a: None)
    assert set(arrays) == {"X"}
    np.testing.assert_array_equal(arrays["X"], [0.0, 1.0, 2.0])
    assert path.exists()


def test_a_corrupt_file_is_removed_with_a_warning_naming_it(directory):
    path = directory / "thing.npz"
    path.write_bytes(b"this is not an npz file")
    with pytest.warns(RuntimeWarning, match=rf"the cache file {path} is corrupt \(.+\); rebuilding it"):
        assert cache.load(path, cache.read_arrays) is None
    assert not path.exists()


def test_a_file_of_other_contents_is_removed_with_a_warning_saying_why(directory):
    path = saved(directory, X=np.zeros(3))

    def mismatch(arrays):
        return None if "Y" in arrays else "no Y in it"

    with pytest.warns(RuntimeWarning, match=r"does not hold what was asked for \(no Y in it\); rebuilding"):
        assert cache.load(path, cache.read_arrays, mismatch) is None
    assert not path.exists()


def test_a_read_that_raises_counts_as_corrupt(directory):
    path = saved(directory, X=np.zeros(3))

    def needs_y(path):
        return cache.read_arrays(path)["Y"]

    with pytest.warns(RuntimeWarning, match="is corrupt"):
        assert cache.load(path, needs_y) is None


def test_the_warning_points_at_the_caller_of_the_building_function(directory):
    """stacklevel: load <- the builder's helper <- the public function <- its caller (here)."""
    path = directory / "thing.npz"
    path.write_bytes(b"garbage")

    def helper():
        return cache.load(path, cache.read_arrays)

    def public_function():
        return helper()

    with pytest.warns(RuntimeWarning) as caught:
        public_function()
    assert caught[0].filename == __file__


# --- cached arrays: uncompressed, memory-mapped, checked -----------------------------------------------

def test_read_arrays_memory_maps_an_uncompressed_file_read_only(directory):
    path = directory / "arrays.npz"
    with open(path, "wb") as fh:
        np.savez(fh, a=np.arange(12.0).reshape(3, 4), b=np.arange(5, dtype=np.int32), n=np.array(7), key=np.array("k"))
    mapped = cache.read_arrays(path, mmap=True)
    plain = cache.read_arrays(path)
    assert set(mapped) == set(plain) == {"a", "b", "n", "key"}
    for name in plain:
        np.testing.assert_array_equal(mapped[name], plain[name])
        assert mapped[name].dtype == plain[name].dtype
    assert isinstance(mapped["a"], np.memmap) and not mapped["a"].flags.writeable
    assert int(mapped["n"]) == 7 and str(mapped["key"]) == "k"


def test_read_arrays_refuses_to_map_a_compressed_file_or_one_whose_bytes_changed(directory):
    path = directory / "arrays.npz"
    np.savez_compressed(path, a=np.arange(1000.0))
    with pytest.raises(ValueError, match="compressed"):
        cache.read_arrays(path, mmap=True)
    np.savez(path, a=np.arange(1000.0))
    raw = bytearray(path.read_bytes())
    raw[len(raw) // 2] ^= 0x40
    path.write_bytes(bytes(raw))
    with pytest.raises(ValueError, match="CRC"):
        cache.read_arrays(path, mmap=True)


def test_cached_arrays_checks_what_the_settings_imply(directory):
    def build():
        return {"x": np.zeros((4, 2))}

    def check(arrays, settings):
        return cache.shape_problem(arrays, {"x": ((settings["n"], 2), "float64")})

    first = cache.cached_arrays("thing", {"n": 4}, build, ("x",), check)
    (path,) = directory.glob("thing-*.npz")
    again = cache.cached_arrays("thing", {"n": 4}, lambda: pytest.fail("rebuilt"), ("x",), check)
    np.testing.assert_array_equal(again["x"], first["x"])
    with np.load(path) as data:
        key = data["key"]
    np.savez(path, x=np.zeros((3, 2)), key=key)           # the right key, too few rows
    with pytest.warns(RuntimeWarning, match=r"x has shape \(3, 2\), not \(4, 2\)") as caught:
        rebuilt = cache.cached_arrays("thing", {"n": 4}, build, ("x",), check)
    assert len(caught) == 1 and path.name in str(caught[0].message) and rebuilt["x"].shape == (4, 2)


@pytest.mark.parametrize("names", [("a",), ("key", "features", "norms"), ("x" * 37, "yy", "z" * 200)])
def test_write_arrays_aligns_every_array_in_the_file(directory, names):
    path = directory / "arrays.npz"
    rng = np.random.default_rng(len(names))
    arrays = {name: rng.normal(size=(7 + 3 * i, 3)).astype(dtype)
              for i, (name, dtype) in enumerate(zip(names, ["float64", "float32", "complex128"]))}
    with open(path, "wb") as fh:
        cache.write_arrays(fh, arrays)
    mapped = cache.read_arrays(path, mmap=True)
    with np.load(path) as data:                        # an ordinary .npz to numpy
        assert sorted(data.files) == sorted(names)
        for name in names:
            np.testing.assert_array_equal(data[name], arrays[name])
            np.testing.assert_array_equal(mapped[name], arrays[name])
            assert mapped[name].ctypes.data % cache.ALIGNMENT == 0 and mapped[name].flags.aligned


def test_cached_arrays_rebuilds_a_file_whose_arrays_are_not_aligned(directory):
    def build():
        return {"x": np.arange(40.0).reshape(20, 2)}

    cache.cached_arrays("thing", {"n": 4}, build, ("x",))
    (path,) = directory.glob("thing-*.npz")
    with np.load(path) as data:
        key = data["key"]
    for pad in range(8):                              # as numpy writes it, x lands where it falls: on an odd byte
        with open(path, "wb") as fh:
            np.savez(fh, key=key, pad=np.zeros(pad, np.uint8), x=build()["x"])
        if not cache.read_arrays(path, mmap=True)["x"].flags.aligned:
            break
    assert not cache.read_arrays(path, mmap=True)["x"].flags.aligned
    with pytest.warns(RuntimeWarning, match="x not aligned in the file") as caught:
        rebuilt = cache.cached_arrays("thing", {"n": 4}, build, ("x",))
    assert len(caught) == 1 and path.name in str(caught[0].message)
    np.testing.assert_array_equal(rebuilt["x"], build()["x"])
    assert cache.read_arrays(path, mmap=True)["x"].flags.aligned


def test_a_directory_in_place_of_a_cache_file_is_one_clear_error(directory):
    path = directory / "thing.npz"
    path.mkdir()
    with pytest.raises(linkage_lab.LinkageLabError, match="is a directory"):
        cache.load(path, cache.read_arrays)
