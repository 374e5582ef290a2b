"""Time ``utm validate`` on a city-sized airspace: seconds and peak memory, new against old.

A Manhattan grid of one-way streets (``utm.generate.grid_airspace``) with 4 waypoints on every
block, so that each block is an airway of 5 straight tubes, as an imported street network's
polylines are, is written to a temporary directory at two sizes:

- ``--tubes`` (default 250,000): validated by this tree's ``utm validate``;
- ``--compare-tubes`` (default 20,000): read by ``load_airspace`` (the validation without the
  command line's start-up) in this tree and in the baseline (the tree before the city-scale
  work, taken from git with ``git archive``), for the ratio; and validated by ``utm
  validate`` in this tree and in the tree before pass-through nodes stopped being junctions
  (``--validate-baseline``), whose junction clusters swallowed the grid.

Each run is a fresh ``python -c`` process (``utm validate FILE``, or ``load_airspace(FILE)``);
its wall time is measured around it, its CPU time (user + system) taken from the kernel when
it ends (the machine is shared: wall time grows with the load, CPU time much less), and it
reports its own peak resident memory (VmHWM). The grids are written by another child, so
that this process stays small. The load average is printed with the results.

Run::

    .venv/bin/python benchmarks/bench_validate.py                 # 250k, and 20k old vs new
    .venv/bin/python benchmarks/bench_validate.py --tubes 50000 --compare-tubes 5000
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

from utm.generate.grid import grid_airspace
from utm.generate.output import write_generated_airspace

ROOT = Path(__file__).resolve().parent.parent
WAYPOINTS = 4  # per block: 5 tubes an airway
TARGET_SECONDS, TARGET_MB = 30.0, 1024.0

# Each child reports its own peak resident memory as VmHWM (the high-water mark of its own
# address space). Not ru_maxrss: Linux carries that across fork and exec, so a child would
# report the parent's size if the parent were larger.
_PEAK = """
def _peak():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            sys.stderr.write("\\nVmHWM_KB " + line.split()[1] + "\\n")
import atexit
atexit.register(_peak)
"""
_CHILD = (
    "import sys\n"
    + _PEAK
    + """
sys.argv = ["utm", "validate", sys.argv[1]]
from utm.cli import main
try:
    main()
except SystemExit as e:
    sys.exit(e.code)
"""
)
# The same file read by load_airspace alone, without the command line's imports (Typer,
# Rich, Matplotlib, Zenoh: about 100 MB before any file is read) nor the junction warnings.
_CHILD_LOAD = (
    "import sys\n"
    + _PEAK
    + """
from utm.airspace import load_airspace
load_airspace(sys.argv[1])
"""
)
_WRITE = """
import sys
sys.path.insert(0, sys.argv[1])
from bench_validate import write_grid
from pathlib import Path
path, n = write_grid(int(sys.argv[2]), Path(sys.argv[3]))
print(path, n)
"""


def grid_for(tubes: int) -> tuple[int, int]:
    """Rows and columns of a square grid with about ``tubes`` tubes (5 per block)."""
    # A rows x rows grid has 2 rows (rows - 1) blocks.
    blocks = tubes / (WAYPOINTS + 1)
    rows = max(2, round((1 + math.sqrt(1 + 2 * blocks)) / 2))
    return rows, rows


def write_grid(tubes: int, directory: Path) -> tuple[Path, int]:
    """A grid airspace of about ``tubes`` tubes in ``directory``; its path and tube count."""
    rows, cols = grid_for(tubes)
    airspace = grid_airspace(rows, cols, 100.0, 8.0, max_speed=12.0, waypoints=WAYPOINTS)
    path = directory / f"grid_{len(airspace.tubes)}.yaml"
    write_generated_airspace(airspace, path)
    return path, len(airspace.tubes)


def baseline_tree(rev: str, directory: Path) -> Path:
    """The ``utm`` package as it was at ``rev``, unpacked under ``directory``."""
    archive = directory / "baseline.tar"
    with archive.open("wb") as f:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev, "utm"], stdout=f, check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(directory / "baseline", filter="data")
    return directory / "baseline"


def validate(path: Path, source: Path, code: str = _CHILD) -> dict[str, float | int]:
    """Run ``utm validate path`` (or ``code``) with the package at ``source``: wall and CPU
    seconds, peak MB, and the number of lines it wrote to stderr (warnings)."""
    env = dict(os.environ, PYTHONPATH=str(source))
    # stderr to a file, not a pipe: thousands of problems would fill a pipe and hang the wait.
    with tempfile.TemporaryFile() as stderr:
        start = time.perf_counter()
        child = subprocess.Popen(
            [sys.executable, "-c", code, str(path)],
            env=env,
            cwd=source,
            stdout=subprocess.DEVNULL,
            stderr=stderr,
        )
        _, status, usage = os.wait4(child.pid, 0)
        seconds = time.perf_counter() - start
        stderr.seek(0)
        errors = stderr.read().decode(errors="replace")
    exit_code = os.waitstatus_to_exitcode(status)
    if exit_code != 0:
        raise SystemExit(f"utm validate {path} failed ({exit_code}):\n{errors[-2000:]}")
    lines = errors.splitlines()
    peaks = [line.split()[1] for line in lines if line.startswith("VmHWM_KB ")]
    return {
        "seconds": round(seconds, 2),
        "cpu_seconds": round(usage.ru_utime + usage.ru_stime, 2),
        "peak_mb": round(int(peaks[-1]) / 1024, 1),
        # The kernel's figure, as a check (it can only be higher: the fork starts the child
        # at this small process's size).
        "peak_mb_rusage": round(usage.ru_maxrss / 1024, 1),
        "warnings": sum(": warning: " in line for line in lines),
    }


def write_grid_apart(tubes: int, directory: Path) -> tuple[Path, int]:
    """:func:`write_grid` in a child process, so that this process stays small."""
    done = subprocess.run(
        [sys.executable, "-c", _WRITE, str(Path(__file__).parent), str(tubes), str(directory)],
        capture_output=True,
        text=True,
        check=True,
    )
    path, n = done.stdout.split()
    return Path(path), int(n)


def added_by(needle: str, path: str) -> str:
    """The parent of the oldest commit that added ``needle`` to ``path``."""
    found = subprocess.run(
        ["git", "-C", str(ROOT), "log", "--format=%H", "-S", needle, "--", path],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    if not found:
        raise SystemExit(f"cannot find the commit that added {needle!r} to {path}; give it")
    return found[-1] + "~1"


def first_city_scale_commit() -> str:
    """The parent of the commit that added the libyaml composer: the tree before this work."""
    added = subprocess.run(
        [
            "git",
            "-C",
            str(ROOT),
            "log",
            "--format=%H",
            "--diff-filter=A",
            "--",
            "utm/yamlcompose.py",
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    if not added:
        raise SystemExit("cannot find the commit that added utm/yamlcompose.py; give --baseline")
    return added[-1] + "~1"


def main() -> None:
    """Parse the options, run the validations, print a table and one JSON line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tubes", type=int, default=250_000)
    parser.add_argument("--compare-tubes", type=int, default=20_000)
    parser.add_argument("--baseline", help="git revision of the old tree (default: see doc)")
    parser.add_argument(
        "--validate-baseline",
        help="git revision whose utm validate the new one is compared with at --compare-tubes "
        "(default: the tree before pass-through nodes stopped being junctions)",
    )
    args = parser.parse_args()
    results: dict[str, object] = {}
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp)
        small, n_small = write_grid_apart(args.compare_tubes, directory)
        old_source = baseline_tree(args.baseline or first_city_scale_commit(), directory)
        # load_airspace alone: the command line's start-up (about 2 s and 100 MB here, the same
        # for both trees) would hide the ratio at this size.
        new_small = validate(small, ROOT, _CHILD_LOAD)
        old_small = validate(small, old_source, _CHILD_LOAD)
        ratio = old_small["seconds"] / new_small["seconds"]
        memory_ratio = old_small["peak_mb"] / new_small["peak_mb"]
        print(
            f"{n_small:>8} tubes  old load_airspace {old_small['seconds']:7.2f} s "
            f"{old_small['peak_mb']:7.0f} MB"
        )
        print(
            f"{n_small:>8} tubes  new load_airspace {new_small['seconds']:7.2f} s "
            f"{new_small['peak_mb']:7.0f} MB"
        )
        print(f"{'':>8}        ratio {ratio:6.1f} x time, {memory_ratio:.1f} x memory")
        results["compare"] = {
            "tubes": n_small,
            "old": old_small,
            "new": new_small,
            "time_ratio": round(ratio, 1),
            "memory_ratio": round(memory_ratio, 2),
        }
        junction_rev = args.validate_baseline or added_by(
            "def _pass_through(", "utm/airspace/junctions.py"
        )
        (directory / "junctions").mkdir()
        junction_source = baseline_tree(junction_rev, directory / "junctions")
        old_check = validate(small, junction_source)
        new_check = validate(small, ROOT)
        for label, r in (("old", old_check), ("new", new_check)):
            print(
                f"{n_small:>8} tubes  {label} utm validate {r['seconds']:7.2f} s "
                f"({r['cpu_seconds']:.2f} s CPU) {r['peak_mb']:7.0f} MB, "
                f"{r['warnings']} junction warnings"
            )
        check_ratio = old_check["cpu_seconds"] / new_check["cpu_seconds"]
        print(f"{'':>8}        ratio {check_ratio:6.1f} x CPU time ({junction_rev})")
        results["compare_validate"] = {
            "tubes": n_small,
            "baseline": junction_rev,
            "old": old_check,
            "new": new_check,
            "cpu_ratio": round(check_ratio, 1),
        }
        if args.tubes > 0:
            big, n_big = write_grid_apart(args.tubes, directory)
            size_mb = big.stat().st_size / 2**20
            new_big = validate(big, ROOT)
            load_only = validate(big, ROOT, _CHILD_LOAD)
            ok = new_big["seconds"] <= TARGET_SECONDS and new_big["peak_mb"] <= TARGET_MB
            ok_cpu = new_big["cpu_seconds"] <= TARGET_SECONDS and new_big["peak_mb"] <= TARGET_MB
            print(
                f"{n_big:>8} tubes  new utm validate {new_big['seconds']:7.2f} s "
                f"({new_big['cpu_seconds']:.2f} s CPU) {new_big['peak_mb']:7.0f} MB, "
                f"{new_big['warnings']} junction warnings"
                f"  ({size_mb:.0f} MB file; target <= {TARGET_SECONDS:g} s, <= 1 GB: "
                f"{'met' if ok else 'NOT met'}; in CPU time: {'met' if ok_cpu else 'NOT met'})"
            )
            print(
                f"{'':>8}        load_airspace alone {load_only['seconds']:7.2f} s "
                f"({load_only['cpu_seconds']:.2f} s CPU) {load_only['peak_mb']:7.0f} MB"
            )
            results["city"] = {
                "tubes": n_big,
                "file_mb": round(size_mb, 1),
                **new_big,
                "met": ok,
                "met_in_cpu_time": ok_cpu,
                "load_airspace_only": load_only,
            }
    results["load_average"] = [round(v, 2) for v in os.getloadavg()]
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(json.dumps(results))


if __name__ == "__main__":
    main()
