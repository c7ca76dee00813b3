"""Tests of ``python -m linkage_lab prepare`` and of a prepared cache shared read-only (issue 18).

The parts are made small here (a few hundred linkages, the same builders), so that every test
runs in seconds; the full build is measured by benchmarks/bench_first_call.py, and the image
build of binder/ by the last test (which .ci/run runs once).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from linkage_lab import __main__ as cli
from linkage_lab.synthesis import prepare as prep
from linkage_lab.synthesis.dataset import build_progress

ROOT = Path(__file__).parents[1]

#: The child's definition of small parts, so that every process (and user) builds the same files.
SMALL_PARTS = """
from linkage_lab.synthesis import prepare as prep
from linkage_lab.synthesis.atlas import crossing_atlas, default_atlas, partial_atlas
from linkage_lab.synthesis.dataset import build_dataset
prep.PARTS = (
    prep.Part("a training set", "tests", lambda: build_dataset(60, seed=1), 1),
    prep.Part("a descriptor atlas", "tests", lambda: default_atlas.__wrapped__(300, seed=1), 1),
    prep.Part("a crossing atlas", "tests", lambda: crossing_atlas.__wrapped__(200, seed=1), 1),
    prep.Part("a partial atlas", "tests", lambda: partial_atlas.__wrapped__(20, seed=1), 1),
)
"""


@pytest.fixture
def small_parts(monkeypatch):
    namespace = {}
    exec(SMALL_PARTS, namespace)           # noqa: S102 (the same parts as the children's)
    monkeypatch.setattr(prep, "PARTS", namespace["prep"].PARTS)
    return prep.PARTS


def child(code, env, prefix=()):
    """Run ``code`` (after SMALL_PARTS) in a fresh interpreter with ``env``, after the command
    ``prefix`` (``runuser -u nobody --``, say); its completed process."""
    command = [*prefix, sys.executable, "-W", "error::RuntimeWarning", "-c", SMALL_PARTS + code]
    return subprocess.run(command, capture_output=True, text=True, env={**os.environ, **env, "PYTHONPATH": str(ROOT)},
                          cwd=ROOT, check=False, timeout=300)


USE_ALL_PARTS = "for part in prep.PARTS:\n    part.build()\nprint('used')\n"


def snapshot(folder):
    """Every entry under ``folder``: its name, size, mtime and mode."""
    return sorted((str(p.relative_to(folder)), p.stat().st_size, p.stat().st_mtime_ns, p.stat().st_mode)
                  for p in [folder, *folder.rglob("*")])


@pytest.fixture
def shared(tmp_path_factory):
    """A cache prepared with the small parts, then made read-only (as binder/postBuild does)."""
    folder = Path(tempfile.mkdtemp(prefix="linkage-lab-shared-"))
    folder.chmod(0o755)
    done = child(f"prep.prepare({str(folder)!r}, progress=False)", {})
    assert done.returncode == 0, done.stderr
    yield folder
    make_writable(folder)
    shutil.rmtree(folder)


def read_only(folder):
    for path in [*folder.rglob("*"), folder]:
        path.chmod(path.stat().st_mode & ~0o222)


def make_writable(folder):
    for path in [folder, *folder.rglob("*")]:
        path.chmod(path.stat().st_mode | 0o200)


# --- prepare and --check -----------------------------------------------------------------------------

def test_prepare_builds_every_part_and_check_then_finds_them_all(tmp_path, small_parts, capsys):
    folder, statuses = prep.prepare(tmp_path / "cache", progress=False)
    assert folder == tmp_path / "cache"
    assert [s.part for s in statuses] == list(small_parts) and all(s.files and not s.missing for s in statuses)
    names = sorted(p.name for p in folder.iterdir())
    assert names == sorted({f.name for s in statuses for f in s.files})       # no temporary files left
    assert all(p.stat().st_mode & 0o044 == 0o044 for p in folder.iterdir())  # others may read them
    assert cli.main(["prepare", "--check", "--cache", str(folder)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(small_parts) and all(line.startswith("ok") for line in lines)


def test_prepare_builds_in_worker_processes_in_order_each_after_what_it_needs(tmp_path, monkeypatch):
    order = tmp_path / "order"

    def part(name, seconds, needs=()):
        def build():
            with order.open("a") as fh:
                fh.write(name + "\n")
        return prep.Part(name, "tests", build, seconds, needs)

    monkeypatch.setattr(prep, "_available_cores", lambda: 1)              # one worker: one part at a time
    monkeypatch.setattr(prep, "PARTS", (part("needs last", 9, ("last",)), part("first", 1), part("last", 5)))
    folder, statuses = prep.prepare(tmp_path / "cache", progress=False)
    assert order.read_text().split("\n")[:-1] == ["first", "last", "needs last"]
    assert [s.part.name for s in statuses] == ["needs last", "first", "last"]    # reported in PARTS' order
    assert all(s.pid and s.pid != os.getpid() and s.peak_mb > 0 for s in statuses)
    last = prep.describe(statuses, folder)[-1]
    assert last.startswith("peak memory ") and "1 worker(s)" in last
    assert float(last.split()[2]) >= max(s.peak_mb for s in statuses)


def test_prepare_builds_in_one_thread_where_it_does_not_fork(tmp_path, small_parts, monkeypatch):
    monkeypatch.setattr(prep.sys, "platform", "win32")
    folder, statuses = prep.prepare(tmp_path / "cache", progress=False)
    assert all(s.files and s.pid == os.getpid() for s in statuses)
    assert "its 0 worker(s)" in prep.describe(statuses, folder)[-1]
    assert prep.summed_peak_mb(statuses) == pytest.approx(prep._peak_mb())       # this process, counted once


def test_check_of_an_empty_cache_lists_what_is_missing_and_creates_nothing(tmp_path, small_parts, capsys):
    folder = tmp_path / "not-yet"
    assert cli.main(["prepare", "--check", "--cache", str(folder)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(small_parts) and all(line.startswith("missing") and ".npz" in line for line in lines)
    assert not folder.exists()


def test_check_names_the_one_part_missing(tmp_path, small_parts, capsys):
    folder, statuses = prep.prepare(tmp_path, progress=False)
    statuses[2].files[0].unlink()
    assert cli.main(["prepare", "--check", "--cache", str(folder)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ["ok", "ok", "missing", "ok"]
    assert statuses[2].files[0].name in lines[2]


@pytest.mark.parametrize("how", ["under a file", "read-only"])
def test_prepare_into_a_folder_that_cannot_be_written_is_one_line_naming_it(tmp_path, small_parts, capsys, how):
    if how == "under a file":
        (tmp_path / "a-file").write_text("")
        folder = tmp_path / "a-file" / "cache"
    else:
        folder = tmp_path / "locked"
        folder.mkdir()
        folder.chmod(0o555)
    assert cli.main(["prepare", "--cache", str(folder)]) == 1
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and str(folder) in err and err.startswith("error:")
    if how == "read-only":
        assert list(folder.iterdir()) == []


def test_two_prepare_runs_at_once_leave_one_good_cache(tmp_path):
    folder = tmp_path / "cache"
    code = f"prep.prepare({str(folder)!r}, progress=False)"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    runs = [subprocess.Popen([sys.executable, "-c", SMALL_PARTS + code], env=env, cwd=ROOT, stderr=subprocess.PIPE,
                             text=True) for _ in range(2)]
    assert [run.wait(timeout=300) for run in runs] == [0, 0], [run.stderr.read() for run in runs]
    assert not [p for p in folder.iterdir() if p.suffix != ".npz"]          # no temporary files
    done = child(f"import json\nprint(json.dumps([bool(s.missing) for s in prep.check_prepared({str(folder)!r})]))",
                 {})
    assert done.returncode == 0 and json.loads(done.stdout) == [False] * 4, done.stderr


# --- a shared, read-only cache -------------------------------------------------------------------------

def test_a_read_only_prepared_cache_is_used_as_it_is(shared, tmp_path):
    read_only(shared)
    before = snapshot(shared)
    personal = tmp_path / "personal"
    done = child(USE_ALL_PARTS, {"LINKAGE_LAB_CACHE": os.pathsep.join([str(shared), str(personal)])})
    assert done.returncode == 0 and done.stderr == "", done.stderr              # no warnings (they are errors)
    assert snapshot(shared) == before
    assert not personal.exists() or list(personal.iterdir()) == []


def test_a_read_only_cache_alone_is_used_as_it_is(shared):
    read_only(shared)
    before = snapshot(shared)
    done = child(USE_ALL_PARTS, {"LINKAGE_LAB_CACHE": str(shared)})
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert snapshot(shared) == before


def test_a_part_missing_from_the_shared_cache_is_built_into_the_personal_one_with_one_warning(shared, tmp_path):
    missing = sorted(shared.glob("partial-atlas-*"))[0]
    missing.unlink()
    read_only(shared)
    before = snapshot(shared)
    personal = tmp_path / "personal"
    found = child_warnings(shared, personal)
    assert len(found) == 1 and missing.name in found[0] and str(shared) in found[0] and str(personal) in found[0]
    assert [p.name for p in personal.iterdir()] == [missing.name]
    assert snapshot(shared) == before
    assert child_warnings(shared, personal) == []                                # found in the personal part now


def child_warnings(shared, personal, first=""):
    """The RuntimeWarnings of a child that runs ``first`` then uses every part with ``SHARED:PERSONAL``."""
    code = (first + "import json, warnings\nwith warnings.catch_warnings(record=True) as caught:\n"
            "    warnings.simplefilter('always')\n    for part in prep.PARTS:\n        part.build()\n"
            "print(json.dumps([str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]))")
    done = child(code, {"LINKAGE_LAB_CACHE": os.pathsep.join([str(shared), str(personal)])})
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_corrupt_file_in_the_shared_cache_is_left_there_and_rebuilt_into_the_personal_one(shared, tmp_path):
    broken = sorted(shared.glob("crossing-atlas-*"))[0]
    broken.write_bytes(broken.read_bytes()[: broken.stat().st_size // 2])         # truncated
    read_only(shared)
    before = snapshot(shared)
    personal = tmp_path / "personal"
    found = child_warnings(shared, personal)
    assert len(found) == 1 and str(broken) in found[0] and "corrupt" in found[0] and "personal" in found[0]
    assert snapshot(shared) == before and [p.name for p in personal.iterdir()] == [broken.name]


def test_a_cache_prepared_by_another_version_is_not_used(shared, tmp_path):
    read_only(shared)
    personal = tmp_path / "personal"
    found = child_warnings(shared, personal, "import linkage_lab.cache as c\nc.__version__ = '0.0.1-other'\n")
    assert len(found) == 5 and all("another version of linkage_lab" in w for w in found)   # one per file
    assert len(list(personal.iterdir())) == 5


#: Ways to run a process that cannot write what root made read-only: as the user nobody, or as
#: root without any capability (without CAP_DAC_OVERRIDE, root obeys the files' modes).
OTHER_USERS = {"nobody": (["runuser", "-u", "nobody", "--"], "nobody"),
               "root without capabilities": (["setpriv", "--bounding-set=-all", "--inh-caps=-all", "--"], None)}


def another_user(shared):
    """A command prefix that runs a process which reads ``shared`` but cannot write it, and the
    owner its home must have (None: root); skips only where no way of :data:`OTHER_USERS` works.

    Each way is probed: the process must import linkage_lab and fail to create a file in
    ``shared`` (made read-only first for root without capabilities, who owns it)."""
    if os.geteuid() != 0:
        pytest.skip("needs root, to run a process as another user or without root's capabilities")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    probe = (f"import os, linkage_lab\ntry:\n    open(os.path.join({str(shared)!r}, 'probe'), 'x').close()\n"
             "except PermissionError:\n    print('cannot write')\nelse:\n    print('wrote')\n")
    reasons = []
    for way, (prefix, owner) in OTHER_USERS.items():
        if shutil.which(prefix[0]) is None:
            reasons.append(f"no {prefix[0]}")
            continue
        if owner is None:
            read_only(shared)
        done = subprocess.run([*prefix, sys.executable, "-c", probe], capture_output=True, text=True, env=env,
                              cwd=ROOT, check=False)
        if done.returncode == 0 and done.stdout.strip() == "cannot write":
            return prefix, owner
        (shared / "probe").unlink(missing_ok=True)
        reasons.append(f"{way}: {(done.stdout + done.stderr).strip()[-200:]}")
    pytest.skip("no process here that reads the cache but cannot write it: " + "; ".join(reasons))


def test_another_user_reads_the_prepared_cache_and_writes_only_their_own(shared, tmp_path):
    """As a student on a hub: another account (or root without its capabilities), the shared
    cache not theirs to write (root prepared it)."""
    prefix, owner = another_user(shared)
    before = snapshot(shared)
    home = Path(tempfile.mkdtemp(prefix="linkage-lab-student-"))
    try:
        if owner is not None:
            shutil.chown(home, owner)
        done = child(USE_ALL_PARTS, {"LINKAGE_LAB_CACHE": os.pathsep.join([str(shared), str(home / "cache")]),
                                     "HOME": str(home)}, prefix=prefix)
        assert done.returncode == 0 and done.stderr == "", done.stderr
        assert snapshot(shared) == before and not (home / "cache").exists()
    finally:
        shutil.rmtree(home)


# --- a cold start says what it is doing ---------------------------------------------------------------

def test_a_cold_build_says_what_it_builds_how_long_and_how_to_do_it_ahead():
    with build_progress(10, "the partial atlas", 25, enabled=False) as bar:
        words = bar.desc
    assert "the partial atlas" in words and "25 s" in words and "python -m linkage_lab prepare" in words


# --- binder/ --------------------------------------------------------------------------------------------

def test_binders_requirements_are_the_pinned_environment():
    lines = [line for line in (ROOT / "binder" / "requirements.txt").read_text().splitlines()
             if line and not line.startswith("#")]
    assert lines == ["-r ../environment.txt"]
    assert os.access(ROOT / "binder" / "postBuild", os.X_OK) and os.access(ROOT / "binder" / "start", os.X_OK)


def test_binders_start_puts_the_prepared_cache_first(tmp_path):
    done = subprocess.run(["bash", str(ROOT / "binder" / "start"), "bash", "-c", "echo $LINKAGE_LAB_CACHE"],
                          env={**os.environ, "NB_PYTHON_PREFIX": "/srv/env", "HOME": str(tmp_path)},
                          capture_output=True, text=True, check=True)
    assert done.stdout.strip() == os.pathsep.join(["/srv/env/share/linkage_lab", f"{tmp_path}/.cache/linkage_lab"])


@pytest.mark.skipif(os.environ.get("LINKAGE_LAB_IMAGE_TEST") != "1",
                    reason="the image build runs the full prepare (about a minute, more on a busy machine); "
                           ".ci/run runs it once with LINKAGE_LAB_IMAGE_TEST=1")
def test_the_image_build_gives_a_warm_read_only_cache(tmp_path):
    """binder/ as repo2docker uses it: a fresh venv, the package installed, postBuild, then notebook 17's pad."""
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    # the pinned requirements, already installed here, stand in for downloading them again ...
    here = str(Path(np.__file__).parents[1])
    Path(site, "pinned-requirements.pth").write_text(here + "\n")
    pins = [line for line in (ROOT / "environment.txt").read_text().splitlines() if "==" in line]
    versions = subprocess.run([str(python), "-c", "import importlib.metadata as m, sys; print('\\n'.join("
                               "f'{p.split(\"==\")[0]}=={m.version(p.split(\"==\")[0])}' for p in sys.argv[1:]))",
                               *pins], capture_output=True, text=True, check=True).stdout.split()
    assert versions == pins                                          # ... and they are the pinned versions
    repo = tmp_path / "repo"
    shutil.copytree(ROOT, repo, ignore=shutil.ignore_patterns(".git", ".ci", "*.pyc", "__pycache__", "build"))
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--no-deps", str(repo)],
                   check=True, cwd=tmp_path)
    env = {**os.environ, "PATH": f"{venv / 'bin'}{os.pathsep}{os.environ['PATH']}", "NB_PYTHON_PREFIX": str(venv),
           "HOME": str(tmp_path / "home")}
    env.pop("LINKAGE_LAB_CACHE", None)
    env.pop("PYTHONPATH", None)
    subprocess.run(["bash", str(repo / "binder" / "postBuild")], cwd=repo, env=env, check=True, timeout=1200)
    shared = venv / "share" / "linkage_lab"
    before = snapshot(shared)
    pad = ("import warnings, numpy as np\nwarnings.simplefilter('error')\nimport linkage_lab as ll\n"
           "assert 'site-packages' in ll.__file__\n"
           "t = np.linspace(0, 2.2, 30)\nstroke = np.column_stack([np.cos(t) * 3, np.sin(t) * 2])\n"
           "ll.synthesize(stroke, mode='partial')\n"
           "s = np.linspace(0, 2 * np.pi, 40, endpoint=False)\n"
           "ll.synthesize(np.column_stack([2 * np.cos(s) + 0.3 * np.cos(2 * s), np.sin(s)]))\nprint('ok')")
    done = subprocess.run(["bash", str(repo / "binder" / "start"), str(python), "-c", pad], cwd=tmp_path, env=env,
                          capture_output=True, text=True, check=False, timeout=600)
    assert done.returncode == 0 and done.stdout.strip() == "ok" and done.stderr == "", done.stderr
    assert snapshot(shared) == before
    assert np.all([not os.access(p, os.W_OK) or p.stat().st_mode & 0o222 == 0 for p in shared.iterdir()])
