"""Hosts at city scale: ``utm run --uavs-per-process K`` in real time at 20 Hz.

Run: ``.venv/bin/python benchmarks/bench_hosts.py [--fleets 100 300 1000] [--uavs-per-process
50 [K ...]] [--routers 0] [--seconds 90] [--full 100] [--partition region] [--cell-size 44]
[--trees DIR ...] [--rounds 1] [--warm-cache] [--startup-s 30] [--out DIR]``; ``--read RUN
[--every-s 60]`` flies nothing and prints where the hosts of the run in RUN (any ``utm run``
directory) missed their deadlines: per span of their loops, and their slowest steps, each with
its three longest parts.

For each fleet size N, a city scenario is generated on the shipped Voronoi city
(``utm generate demand airspaces/cities/city_voronoi.yaml --uavs N --seed 1 --poisson N/60``:
N missions departing over about a minute, so that about N fly at once by its end) and flown by
``utm run`` at speed-up 1 with hosts of K UAVs (mutual TLS and the fleet's rules, as by
default; state cells of ``--cell-size`` m, 4 r_d by default), for ``--seconds`` of scenario
time (``--time-limit``). Every wall second the CPU time and resident memory of every process
of the run are read from /proc. Each host prints
its loop statistics at exit (missed deadlines, latency of the states it heard from other
processes). Reported per size:

- missed-deadline fraction over every host's control steps (a step misses when its work ends
  after the next one is due, or it is skipped), and the worst host's;
- CPU, % of one core over the flight (hosts, manager, everything), and memory (RSS summed);
- state latency p50 (median of the hosts' medians) and p99 (worst host's);
- CPU of the manager and of ``--routers`` routers (% of one core over the run's wall time),
  and the states the log misses (``states_missing_outside_outages`` of ``utm run``);
- the load average (``uptime``) before and after: the machine is shared.

With ``--full N``: that fleet is also flown to its end (no time limit) and compared with
``utm sim`` on the same file: completed, separation and tube violations.

A size is sustained when fewer than 1 % of the steps miss their deadline.

**Start-up.** Each run starts as a first run after a checkout does: on an empty numba cache of
its own (``NUMBA_CACHE_DIR`` in the run's directory; ``--warm-cache``: the user's), since the
lead's fleet flights fly fresh worktrees. The missed-deadline fraction is also given over the
first ``--startup-s`` (30) scenario seconds of each host's loop and over the rest (the hosts'
``missed_by_window``), with ``late_start_max_s`` of the report (how long after its departure
the latest UAV was ready). Flight 2 of stop 18 missed 17-25 % of its steps there and 0.2 % after
t = 350 s; a 100-s run on a warm cache showed none of it.

**Which code flies.** ``--trees DIR [DIR ...]`` flies each fleet with the code of each tree in
turn (``--rounds`` times, alternating: an A/B side by side at the same load); default: this
checkout. Every process of a run imports that tree: it runs in DIR with DIR first on
``PYTHONPATH`` (``python -m`` puts the working directory first on ``sys.path``; run elsewhere,
hosts and manager imported the working directory's tree whatever ``PYTHONPATH`` said).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from utm.fleet.run.processes import descendants

ROOT = Path(__file__).resolve().parent.parent
CITY = ROOT / "airspaces" / "cities" / "city_voronoi.yaml"
UTM_MAIN = "import sys; from utm.cli import main; sys.argv[0] = 'utm'; sys.exit(main())"
"""``utm`` as the tree on ``sys.path`` has it (not the console script's installed copy)."""
STARTUP_S = 30.0
PERIOD = 0.05
"""The control period of the generated cities (the scenario default: 20 Hz), s."""
TICKS = os.sysconf("SC_CLK_TCK")
PAGE = os.sysconf("SC_PAGE_SIZE")


def _proc(pid: int) -> tuple[str, float, float] | None:
    """(command, CPU s, RSS MB) of a process, None if it is gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        rss = int(Path(f"/proc/{pid}/statm").read_text().split()[1]) * PAGE / 1e6
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except (OSError, IndexError, ValueError):
        return None
    return cmd, (int(fields[11]) + int(fields[12])) / TICKS, rss


def _role(cmd: str) -> str:
    if "agents.host" in cmd:
        return "hosts"
    if "utm.fleet.manager" in cmd:
        return "manager"
    if "utm.fleet.run.router" in cmd:
        return "router"
    return "other"


def uptime() -> str:
    """The load averages over 1, 5 and 15 minutes."""
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def utm_command(tree: Path, *args: str) -> tuple[list[str], dict[str, str]]:
    """A ``utm`` command line run on ``tree``'s code, and its environment (run it in
    ``tree``: its processes' ``python -m`` import the working directory first)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tree), *filter(None, [env.get("PYTHONPATH")])])
    return [sys.executable, "-c", UTM_MAIN, *args], env


def tree_commit(tree: Path) -> str:
    """The tree's commit, ``+`` if it has uncommitted changes to tracked files."""
    head = subprocess.run(["git", "-C", str(tree), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    dirty = subprocess.run(["git", "-C", str(tree), "diff", "--quiet", "HEAD"]).returncode
    return (head or "?") + ("+" if dirty else "")


def generate(n: int, directory: Path) -> Path:
    path = directory / f"city_{n}.yaml"
    command, env = utm_command(
        ROOT, "generate", "demand", str(CITY), "--uavs", str(n), "--seed", "1",
        "--poisson", repr(n / 60.0), "--out", str(path),
    )  # fmt: skip
    subprocess.run(command, check=True, capture_output=True, cwd=ROOT, env=env)
    return path


def startup_split(stats: list[dict[str, Any]], startup_s: float, period: float) -> dict[str, Any]:
    """Missed deadlines over the first ``startup_s`` of each host's loop and over the rest,
    from the hosts' ``missed_by_window`` (None where a host has none: an older tree)."""
    due = {"start": 0, "after": 0}
    missed = {"start": 0, "after": 0}
    for s in stats:
        windows = (s.get("missed_by_window") or {}).get("windows")
        if not windows:
            return {"startup_missed": None, "after_startup_missed": None}
        first = windows[0][0]
        for step, n_due, n_missed in windows:
            part = "start" if (step - first) * period < startup_s else "after"
            due[part] += n_due
            missed[part] += n_missed
    return {
        "startup_missed": missed["start"] / due["start"] if due["start"] else None,
        "after_startup_missed": missed["after"] / due["after"] if due["after"] else None,
    }


def host_stats(run: Path) -> list[dict[str, Any]]:
    """Each host's loop statistics, the line it printed at exit (``--print-stats``)."""
    stats = []
    for log in sorted((run / "logs").glob("host-*.log")):
        lines = [x for x in log.read_text().splitlines() if x.startswith('{"host"')]
        if lines:
            stats.append(json.loads(lines[-1]))
    return stats


def read_run(run: Path, every_s: float, startup_s: float) -> None:
    """Print where a run's hosts missed their deadlines (a ``utm run`` directory, e.g. a
    full flight's): missed per ``every_s`` of each host's loop, the start-up split, and its
    slowest steps with the time of each part."""
    stats = host_stats(run)
    if not stats:
        raise SystemExit(f"{run}: no host statistics in logs/host-*.log")
    split = startup_split(stats, startup_s, PERIOD)

    def pct(x: float | None) -> str:
        return "n/a" if x is None else f"{100 * x:.2f} %"

    start, after = pct(split["startup_missed"]), pct(split["after_startup_missed"])
    print(f"{run}: missed over the first {startup_s:g} s of the loops {start}, after {after}")
    per = max(1, round(every_s / PERIOD))
    for s in stats:
        got = s.get("missed_by_window") or {}
        due = s["steps"] + s["skipped_steps"]
        print(f"{s['host']}: missed {s['missed_deadlines']} of {due} "
              f"({100 * s['missed_fraction']:.2f} %)")  # fmt: skip
        spans: dict[int, list[int]] = {}
        for step, n_due, n_missed in got.get("windows", []):
            span = spans.setdefault(step // per, [0, 0])
            span[0] += n_due
            span[1] += n_missed
        if not spans:
            print("  (no missed_by_window: a tree before 7297785)")
        print("  " + ", ".join(
            f"{k * per * PERIOD:.0f}-{(k + 1) * per * PERIOD:.0f} s {100 * m / d:.1f} %"
            for k, (d, m) in sorted(spans.items()) if d
        ))  # fmt: skip
        for step, work, late, parts in got.get("slowest_steps", []):
            top = sorted(parts.items(), key=lambda x: -x[1])[:3]
            print(f"  step {step} (t = {step * PERIOD:.2f} s): work {work} ms, began "
                  f"{late} ms late; " + ", ".join(f"{n} {ms} ms" for n, ms in top))  # fmt: skip


def fly(
    scenario: Path,
    out: Path,
    options: argparse.Namespace,
    seconds: float | None,
    k: int,
    tree: Path = ROOT,
) -> dict[str, Any]:
    """One ``utm run`` of ``tree``'s code with hosts of ``k`` UAVs, sampled from /proc; the
    figures of the run."""
    args = ["run", str(scenario), "--out", str(out),
            "--uavs-per-process", str(k), "--partition", options.partition,
            "--no-figures", "--listen", f"tls/127.0.0.1:{options.port}"]  # fmt: skip
    if options.routers:
        args += ["--routers", str(options.routers)]
    if options.cell_size:
        args += ["--cell-size", repr(options.cell_size)]
    if seconds is not None:
        args += ["--time-limit", repr(seconds)]
    command, env = utm_command(tree, *args)
    if not options.warm_cache:  # a first run after a checkout: nothing compiled yet
        env["NUMBA_CACHE_DIR"] = str(out.parent / f"{out.name}.numba")
        shutil.rmtree(env["NUMBA_CACHE_DIR"], ignore_errors=True)
    load_before = uptime()
    began = time.time()
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             cwd=tree, env=env)  # fmt: skip
    cpu: dict[int, tuple[str, float]] = {}
    first: dict[int, float] = {}
    rss_peak = {"hosts": 0.0, "manager": 0.0, "all": 0.0}
    flying_since: float | None = None
    while child.poll() is None:
        rss = {"hosts": 0.0, "manager": 0.0, "all": 0.0}
        for pid in [child.pid, *descendants(child.pid)]:
            got = _proc(pid)
            if got is None:
                continue
            cmd, seconds_cpu, mb = got
            role = _role(cmd)
            first.setdefault(pid, seconds_cpu)
            cpu[pid] = (role, seconds_cpu)
            rss["all"] += mb
            if role in rss:
                rss[role] += mb
            if role == "hosts" and flying_since is None:
                flying_since = time.time()
        for key, value in rss.items():
            rss_peak[key] = max(rss_peak[key], value)
        time.sleep(1.0)
    wall = time.time() - began
    output = child.stdout.read().decode() if child.stdout else ""
    load_after = uptime()
    span = max(1e-9, time.time() - (flying_since or began))
    used: dict[str, float] = {"hosts": 0.0, "manager": 0.0, "router": 0.0, "all": 0.0}
    for pid, (role, seconds_cpu) in cpu.items():
        spent = seconds_cpu - (first[pid] if role == "hosts" else 0.0)
        used["all"] += seconds_cpu
        if role in used:
            used[role] += spent if role == "hosts" else seconds_cpu
    stats = host_stats(out)
    steps = sum(s["steps"] + s["skipped_steps"] for s in stats)
    missed = sum(s["missed_deadlines"] for s in stats)
    p50 = [s["latency_p50_ms"] for s in stats if s["latency_p50_ms"] is not None]
    p99 = [s["latency_p99_ms"] for s in stats if s["latency_p99_ms"] is not None]
    metrics = (
        json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").is_file() else {}
    )
    period = PERIOD
    return {
        "tree": str(tree),
        "commit": tree_commit(tree),
        "cache": "warm" if options.warm_cache else "cold",
        "hosts": len(stats),
        "steps": steps,
        "missed_fraction": missed / steps if steps else None,
        **startup_split(stats, options.startup_s, period),
        "late_start_max_s": metrics.get("late_start_max_s"),
        "worst_host_missed": max((s["missed_fraction"] for s in stats), default=None),
        "latency_p50_ms": float(np.median(p50)) if p50 else None,
        "latency_p99_ms": max(p99) if p99 else None,
        "cpu_hosts_pct": 100.0 * used["hosts"] / span,
        "cpu_manager_s": used["manager"],
        "cpu_manager_pct": 100.0 * used["manager"] / max(wall, 1e-9),
        "cpu_router_pct": 100.0 * used["router"] / max(wall, 1e-9),
        "states_logged": metrics.get("states_logged"),
        "states_missing": metrics.get("states_missing_outside_outages"),
        "deadline_miss_fraction": metrics.get("deadline_miss_fraction"),
        "rss_hosts_mb": rss_peak["hosts"],
        "rss_manager_mb": rss_peak["manager"],
        "rss_all_mb": rss_peak["all"],
        "wall_s": wall,
        "flight_wall_s": span,
        "completed": metrics.get("completed"),
        "n_uav": metrics.get("n_uav"),
        "separation_violations": metrics.get("separation_violations"),
        "tube_violations": metrics.get("tube_violations"),
        "min_filtered_separation_m": metrics.get("min_filtered_separation_m"),
        "n_lost": metrics.get("n_lost"),
        "load_before": load_before,
        "load_after": load_after,
        "exit_code": child.returncode,
        "output_tail": output.strip().splitlines()[-6:],
    }


def sim(scenario: Path, out: Path) -> dict[str, Any]:
    command, env = utm_command(ROOT, "sim", str(scenario), "--out", str(out), "--no-figures")
    subprocess.run(command, check=True, capture_output=True, cwd=ROOT, env=env)
    m = json.loads((out / "metrics.json").read_text())
    keys = ("completed", "n_uav", "all_completed", "t_all_completed_s",
            "separation_violations", "tube_violations", "min_filtered_separation_m")  # fmt: skip
    return {k: m.get(k) for k in keys}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fleets", type=int, nargs="+", default=[100, 300, 1000])
    ap.add_argument("--uavs-per-process", type=int, nargs="+", default=[50],
                    help="host sizes K (each fleet is flown with each)")  # fmt: skip
    ap.add_argument("--routers", type=int, default=0, help="utm run --routers (0: the manager)")
    ap.add_argument("--partition", choices=("index", "region"), default="region")
    ap.add_argument("--seconds", type=float, default=90.0, help="scenario time flown per size")
    ap.add_argument("--full", type=int, nargs="*", default=[], help="sizes flown to the end")
    ap.add_argument("--cell-size", type=float, default=44.0, help="utm run --cell-size, m (0: r_d)")
    ap.add_argument("--port", type=int, default=17601, help="the manager's TLS port")
    ap.add_argument("--out", type=Path, help="keep the runs here (default: a temporary dir)")
    ap.add_argument("--trees", type=Path, nargs="+", default=[ROOT],
                    help="fly the code of each checkout in turn (default: this one)")  # fmt: skip
    ap.add_argument("--rounds", type=int, default=1, help="times each tree flies each size")
    ap.add_argument("--warm-cache", action="store_true",
                    help="the user's numba cache (default: an empty one per run)")  # fmt: skip
    ap.add_argument("--startup-s", type=float, default=STARTUP_S,
                    help=f"the start-up window of each host's loop, s ({STARTUP_S:g})")  # fmt: skip
    ap.add_argument("--read", type=Path, metavar="RUN",
                    help="fly nothing: where the hosts of run RUN missed deadlines")  # fmt: skip
    ap.add_argument("--every-s", type=float, default=60.0, help="--read's span, s (60)")
    args = ap.parse_args()
    if args.read is not None:
        read_run(args.read, args.every_s, args.startup_s)
        return
    trees = [t.resolve() for t in args.trees]
    for tree in trees:
        if not (tree / "agents" / "host.py").is_file():
            ap.error(f"--trees: {tree} is not a checkout of this project (no agents/host.py)")
    base = args.out or Path(tempfile.mkdtemp(prefix="bench-hosts-"))
    base.mkdir(parents=True, exist_ok=True)

    def name(i: int, r: int) -> str:
        return (f"_t{i}" if len(trees) > 1 else "") + (f"_r{r}" if args.rounds > 1 else "")

    rows = []
    for n in args.fleets:
        scenario = generate(n, base)
        for k in args.uavs_per_process:
            for r in range(args.rounds):
                for i, tree in enumerate(trees):
                    row = {"n": n, "k": k, "seconds": args.seconds, "cell_size": args.cell_size,
                           "routers": args.routers}  # fmt: skip
                    out = base / f"run_{n}_{k}{name(i, r)}"
                    row.update(fly(scenario, out, args, args.seconds, k, tree))
                    print(json.dumps(row), flush=True)
                    rows.append(row)
    for n in args.full:
        scenario = generate(n, base)
        k = args.uavs_per_process[0]
        for i, tree in enumerate(trees):
            row = {"n": n, "k": k, "seconds": None, "full": True, "routers": args.routers}
            row.update(fly(scenario, base / f"full_{n}{name(i, 0)}", args, None, k, tree))
            row["sim"] = sim(scenario, base / f"sim_{n}")
            print(json.dumps(row), flush=True)
            rows.append(row)
    (base / "bench_hosts.json").write_text(json.dumps(rows, indent=2) + "\n")
    print_table(rows, args.startup_s)
    print(f"runs in {base}")


def print_table(rows: list[dict[str, Any]], startup_s: float) -> None:
    print(f"\n{'N':>5} {'K':>3} {'commit':>9} {'cache':>5} {'missed':>8} {'worst':>7} "
          f"{'start':>7} {'after':>7} {'late s':>6} {'lat p50':>8} {'lat p99':>8} "
          f"{'CPU hosts':>9} {'mgr':>5} {'rtr':>5} {'RSS MB':>7} {'done':>9} {'viol':>5} "
          f"{'missing':>8}  load")  # fmt: skip
    nan = float("nan")

    def pct(x: float | None) -> str:
        return "    n/a" if x is None else f"{100 * x:>6.2f}%"

    for r in rows:
        if not r["hosts"]:
            print(f"{r['n']:>5} {r['k']:>3} did not fly: {' '.join(r['output_tail'][-1:])}")
            continue
        print(
            f"{r['n']:>5} {r['k']:>3} {r['commit']:>9} {r['cache']:>5} "
            f"{pct(r['missed_fraction'])} {pct(r['worst_host_missed'])} "
            f"{pct(r['startup_missed'])} {pct(r['after_startup_missed'])} "
            f"{r['late_start_max_s'] if r['late_start_max_s'] is not None else nan:>6.2f} "
            f"{r['latency_p50_ms'] or nan:>8.2f} {r['latency_p99_ms'] or nan:>8.2f} "
            f"{r['cpu_hosts_pct']:>8.0f}% {r['cpu_manager_pct']:>4.0f}% "
            f"{r['cpu_router_pct']:>4.0f}% "
            f"{r['rss_all_mb']:>7.0f} "
            f"{r['completed']}/{r['n_uav']:<4} {r['separation_violations']}+{r['tube_violations']}"
            f" {r['states_missing']}/{r['states_logged']}"
            f"  {r['load_before']} -> {r['load_after']}"
        )  # fmt: skip
    print(f"start: missed over the first {startup_s:g} s of each host's loop; after: the rest; "
          "late s: late_start_max_s")  # fmt: skip


if __name__ == "__main__":
    main()
