"""The first ``synthesize`` of each kind in a fresh process, and the memory kernels hold (issue 18).

Every measurement runs in fresh ``python -c`` processes that use linkage_lab's public API only
(``import linkage_lab as ll; ll.synthesize(...)``); this script itself never imports linkage_lab.
Three kinds of target, as a class draws them:

* a simple closed curve: ``ll.preset_curve("kidney")``;
* a self-crossing curve: ``data/crossing_target.csv``, the first of linkage_lab's held-out
  crossing targets (43 points; the file says how it was made);
* an open path, ``mode="partial"``: ``data/open_arc.csv``, the first held-out open arc (44 points).

0. **Prepare**: ``python -m linkage_lab prepare --cache EMPTY`` into a new empty folder: wall
   time, CPU time (user + system, its worker processes' included: ``os.wait4``) and the peak RSS
   of it and its workers, each one's summed (the line ``prepare`` prints). The folder is then
   made read-only (``chmod a-w``, as binder/postBuild does) and is the warm cache of what follows,
   as ``LINKAGE_LAB_CACHE=PREPARED:PERSONAL`` with an empty personal part (as on a hub); the
   script checks that nothing was written to either.
1. **First call**: for each kind, ``--repeats`` processes (default 3) that each import linkage_lab
   and time their first ``synthesize`` of that kind alone: the median (and every run), the time of
   ``import linkage_lab`` before it, and the process's peak RSS (``resource.getrusage``).
   *Warm* reads the prepared cache; *cold* (``--cold``, minutes) gives each process a new empty
   ``LINKAGE_LAB_CACHE``.
2. **One kernel**: one process runs all three kinds (warm), then reports its PSS
   (``/proc/self/smaps_rollup``) and peak RSS.
3. **Four kernels**: four such processes at once; when all four have run the three kinds, each
   reads its own PSS while the others are still alive (they wait on files in a temporary folder),
   and the table gives the sum and its ratio to one kernel.

With ``--baseline DIR`` (another linkage_lab, for example an export of main: ``git archive main
linkage_lab | tar -x -C DIR``), each warm first call is also timed with the linkage_lab in DIR,
process by process in alternation with this one (``PYTHONPATH=DIR``; its own empty personal
cache), so that both are timed under the same load: the table gets its median and the ratio.
Children run with ``python -P`` (the working folder not on the path), so that ``PYTHONPATH``
decides which linkage_lab they import.

Targets (issue 18): prepare at most 60 s and 1 GB peak; each first call at most 1 s warm; one
kernel at most 450 MB; four kernels at most 2.5 times one.

Run: ``python benchmarks/bench_first_call.py [--repeats 3] [--cold] [--baseline DIR]`` from the
repository's root.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

DATA = Path(__file__).parent / "data"
#: kind -> (its row in the tables, its points: a preset's name or a file of DATA, keyword arguments of synthesize)
KINDS = {
    "simple": ('simple closed curve (preset "kidney")', "kidney", {}),
    "crossing": ("self-crossing curve (held-out target)", "crossing_target.csv", {}),
    "partial": ('open path, `mode="partial"` (held-out arc)', "open_arc.csv", {"mode": "partial"}),
}
FIRST_CALL_S, ONE_KERNEL_MB, FOUR_KERNELS_RATIO, PREPARE_S, PREPARE_MB = 1.0, 450.0, 2.5, 60.0, 1024.0

CHILD = r"""
import json, os, resource, sys, time
import numpy as np

job = json.loads(sys.argv[1])

def wait_for(path):
    while not os.path.exists(path):
        time.sleep(0.05)

start = time.perf_counter()
import linkage_lab as ll
out = {"import_s": time.perf_counter() - start, "seconds": {}, "package": os.path.dirname(ll.__file__)}
for kind, source, kwargs in job["kinds"]:
    if source.endswith(".csv"):
        target = np.loadtxt(os.path.join(job["data"], source), delimiter=",")
    else:
        target = ll.preset_curve(source)
    start = time.perf_counter()
    ll.synthesize(target, **kwargs)
    out["seconds"][kind] = time.perf_counter() - start
out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
if job["barrier"]:
    open(job["barrier"] + f".ready{os.getpid()}", "w").close()
    wait_for(job["barrier"] + ".measure")
with open("/proc/self/smaps_rollup") as rollup:
    out["pss_mb"] = next(int(line.split()[1]) for line in rollup if line.startswith("Pss:")) / 1024
print(json.dumps(out), flush=True)
if job["barrier"]:
    wait_for(job["barrier"] + ".release")
"""


def job(kinds, barrier=None):
    """The child's argument: which kinds to run, in order, and the barrier's file prefix (or None)."""
    return json.dumps({"kinds": [(kind, *KINDS[kind][1:]) for kind in kinds], "data": str(DATA),
                       "barrier": barrier})


def environment(cache, package=None):
    """This environment, with ``LINKAGE_LAB_CACHE`` set to ``cache`` (None: as it is) and, if
    ``package`` names a folder, its linkage_lab first on the path."""
    env = dict(os.environ)
    if cache is not None:
        env["LINKAGE_LAB_CACHE"] = str(cache)
    if package is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(package), *filter(None, [env.get("PYTHONPATH")])])
    return env


def prepare(folder):
    """``python -m linkage_lab prepare --cache folder`` in a fresh process: wall s, CPU s (its
    workers' included), and the peak RSS MB of it and its worker processes, each one's summed
    (the ``peak memory`` line it prints; ``os.wait4`` gives the largest single one only)."""
    start = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out:
        child = subprocess.Popen([sys.executable, "-m", "linkage_lab", "prepare", "--cache", str(folder)],
                                 stdout=out, stderr=subprocess.DEVNULL, text=True)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
        if os.waitstatus_to_exitcode(status):
            raise SystemExit(f"prepare failed: exit code {os.waitstatus_to_exitcode(status)}")
        out.seek(0)
        summed = [line.split()[2] for line in out if line.startswith("peak memory ")]
    return wall, usage.ru_utime + usage.ru_stime, float(summed[0]) if summed else usage.ru_maxrss / 1024


def listing(folder):
    """Names, sizes and modification times of the files in ``folder`` (to check that nothing changed)."""
    return sorted((p.name, p.stat().st_size, p.stat().st_mtime_ns) for p in Path(folder).iterdir())


def run(kinds, cache=None, package=None):
    """One fresh process that runs ``kinds`` in turn (with the linkage_lab in ``package``, if
    given); its report (a dict)."""
    done = subprocess.run([sys.executable, "-P", "-c", CHILD, job(kinds)], capture_output=True, text=True,
                          env=environment(cache, package), check=False)
    if done.returncode:
        raise SystemExit(f"the child failed:\n{done.stderr}")
    report = json.loads(done.stdout.strip().splitlines()[-1])
    if package is not None and Path(report["package"]).resolve() != (Path(package) / "linkage_lab").resolve():
        raise SystemExit(f"the baseline child imported {report['package']}, not the linkage_lab in {package}")
    return report


def first_calls(kind, repeats, cache=None, baseline=None):
    """``repeats`` fresh processes, each timing its first synthesis of ``kind``; their reports,
    and as many of the linkage_lab in ``baseline`` (a folder and its cache), one after each.

    ``cache`` None: each process gets a new empty cache (cold)."""
    reports, before = [], []
    for _ in range(repeats):
        if cache is None:
            with tempfile.TemporaryDirectory(prefix="linkage-lab-cold-") as empty:
                reports.append(run([kind], cache=empty))
        else:
            reports.append(run([kind], cache=cache))
        if baseline is not None:
            before.append(run([kind], cache=baseline[1], package=baseline[0]))
    return (reports, before) if baseline is not None else reports


def four_kernels(cache, n=4):
    """``n`` processes at once, each running all three kinds; their reports, PSS read while all are alive."""
    with tempfile.TemporaryDirectory(prefix="linkage-lab-barrier-") as folder:
        barrier = os.path.join(folder, "barrier")
        errors = [open(os.path.join(folder, f"stderr{k}"), "w+") for k in range(n)]
        children = [subprocess.Popen([sys.executable, "-P", "-c", CHILD, job(KINDS, barrier)], stdout=subprocess.PIPE,
                                     stderr=error, text=True, env=environment(cache)) for error in errors]
        while sum(name.startswith("barrier.ready") for name in os.listdir(folder)) < n:
            for child, error in zip(children, errors):
                if child.poll() is not None:
                    error.seek(0)
                    raise SystemExit(f"a child of the four-kernel run failed:\n{error.read()}")
            time.sleep(0.1)
        Path(barrier + ".measure").touch()
        reports = [json.loads(child.stdout.readline()) for child in children]
        Path(barrier + ".release").touch()
        for child, error in zip(children, errors):
            child.wait()
            error.close()
    return reports


def seconds_cell(reports, kind):
    times = [r["seconds"][kind] for r in reports]
    return f"{np.median(times):.2f} ({', '.join(f'{t:.2f}' for t in times)})"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3, help="fresh processes per kind and cache (median)")
    parser.add_argument("--cold", action="store_true", help="also time each kind from an empty cache (minutes)")
    parser.add_argument("--baseline", help="a folder holding another linkage_lab, timed alternately with this one")
    args = parser.parse_args()
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {os.cpu_count()} CPUs\n")
    with tempfile.TemporaryDirectory(prefix="linkage-lab-prepared-") as prepared, \
            tempfile.TemporaryDirectory(prefix="linkage-lab-personal-") as personal, \
            tempfile.TemporaryDirectory(prefix="linkage-lab-baseline-personal-") as baseline_personal:
        wall, cpu, peak = prepare(prepared)
        for path in [*Path(prepared).iterdir(), Path(prepared)]:
            path.chmod(path.stat().st_mode & ~0o222)
        before = listing(prepared)
        cache = os.pathsep.join([prepared, personal])
        baseline = None if args.baseline is None else (args.baseline, os.pathsep.join([prepared, baseline_personal]))
        try:
            tables(args, cache, wall, cpu, peak, baseline)
        finally:
            for path in [Path(prepared), *Path(prepared).iterdir()]:
                path.chmod(path.stat().st_mode | 0o200)
        untouched = listing(prepared) == before and not listing(personal)
        print(f"\nthe prepared cache and the personal one were {'left as they were' if untouched else 'CHANGED'}")
        if baseline is not None and listing(baseline_personal):
            written = ", ".join(name for name, _, _ in listing(baseline_personal))
            print(f"the baseline wrote into its personal cache: {written}")
    print(f"load average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


def tables(args, cache, prepare_wall, prepare_cpu, prepare_peak, baseline=None):
    """Time the first calls, warm (``cache``; with ``baseline``, also that linkage_lab, alternately)
    and cold, and measure the kernels' memory; print the tables."""
    print("| `python -m linkage_lab prepare` into an empty folder | wall s | CPU s (user + system) | "
          "peak RSS MB (processes summed) |\n"
          f"|---|---:|---:|---:|\n| all parts | {prepare_wall:.1f} | {prepare_cpu:.1f} | {prepare_peak:.0f} |\n")
    warm = {kind: first_calls(kind, args.repeats, cache, baseline) for kind in KINDS}
    before = None
    if baseline is not None:
        before = {kind: warm[kind][1] for kind in KINDS}
        warm = {kind: warm[kind][0] for kind in KINDS}
    cold = {kind: first_calls(kind, args.repeats) for kind in KINDS} if args.cold else None

    header = "| first `synthesize` in a fresh process | warm: median s (each run) | warm peak RSS MB"
    rule = "|---|---:|---:"
    if before:
        header += " | baseline, warm: median s (each run) | ratio"
        rule += "|---:|---:"
    if cold:
        header += " | cold: median s (each run) | cold peak RSS MB"
        rule += "|---:|---:"
    print(header + " | `import linkage_lab` s |\n" + rule + "|---:|")
    for kind, (label, _, _) in KINDS.items():
        row = f"| {label} | {seconds_cell(warm[kind], kind)} | {max(r['peak_rss_mb'] for r in warm[kind]):.0f}"
        if before:
            ratio = np.median([r["seconds"][kind] for r in warm[kind]]) / np.median(
                [r["seconds"][kind] for r in before[kind]])
            row += f" | {seconds_cell(before[kind], kind)} | {ratio:.2f}"
        if cold:
            row += f" | {seconds_cell(cold[kind], kind)} | {max(r['peak_rss_mb'] for r in cold[kind]):.0f}"
        print(row + f" | {np.median([r['import_s'] for r in warm[kind]]):.2f} |")

    one = run(list(KINDS), cache)
    four = four_kernels(cache)
    summed = sum(r["pss_mb"] for r in four)
    print("\n| after all three kinds (warm) | PSS MB | peak RSS MB |\n|---|---:|---:|")
    print(f"| one kernel | {one['pss_mb']:.0f} | {one['peak_rss_mb']:.0f} |")
    print(f"| four kernels at once, summed | {summed:.0f} ({summed / one['pss_mb']:.2f} x one) | "
          f"{sum(r['peak_rss_mb'] for r in four):.0f} |")

    slowest = max(np.median([r["seconds"][kind] for r in warm[kind]]) for kind in KINDS)
    print("\ntargets (issue 18):")
    for what, value, limit in [("prepare, wall s", prepare_wall, PREPARE_S),
                               ("prepare, peak RSS MB", prepare_peak, PREPARE_MB),
                               ("slowest warm first call, median s", slowest, FIRST_CALL_S),
                               ("one kernel's PSS, MB", one["pss_mb"], ONE_KERNEL_MB),
                               ("four kernels' PSS / one kernel's", summed / one["pss_mb"], FOUR_KERNELS_RATIO)]:
        print(f"  {what}: {value:.3g} (at most {limit:g}) -> {'met' if value <= limit else 'NOT met'}")


if __name__ == "__main__":
    main()
