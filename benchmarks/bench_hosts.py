"""Hosts at city scale: ``utm run --uavs-per-process K`` in real time at 20 Hz.

Run: ``.venv/bin/python benchmarks/bench_hosts.py [--fleets 100 300 1000] [--uavs-per-process
50 [K ...]] [--routers 0] [--seconds 90] [--full 100] [--partition region] [--cell-size 44]
[--out DIR]``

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
from typing import Any

import numpy as np

from utm.fleet.run.processes import descendants

ROOT = Path(__file__).resolve().parent.parent
CITY = ROOT / "airspaces" / "cities" / "city_voronoi.yaml"
UTM = Path(sys.executable).parent / "utm"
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


def generate(n: int, directory: Path) -> Path:
    path = directory / f"city_{n}.yaml"
    subprocess.run(
        [str(UTM), "generate", "demand", str(CITY), "--uavs", str(n), "--seed", "1",
         "--poisson", repr(n / 60.0), "--out", str(path)],
        check=True, capture_output=True,
    )  # fmt: skip
    return path


def fly(
    scenario: Path, out: Path, options: argparse.Namespace, seconds: float | None, k: int
) -> dict[str, Any]:
    """One ``utm run`` with hosts of ``k`` UAVs, sampled from /proc; the figures of the run."""
    args = [str(UTM), "run", str(scenario), "--out", str(out),
            "--uavs-per-process", str(k), "--partition", options.partition,
            "--no-figures", "--listen", f"tls/127.0.0.1:{options.port}"]  # fmt: skip
    if options.routers:
        args += ["--routers", str(options.routers)]
    if options.cell_size:
        args += ["--cell-size", repr(options.cell_size)]
    if seconds is not None:
        args += ["--time-limit", repr(seconds)]
    load_before = uptime()
    began = time.time()
    child = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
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
    stats = []
    for log in sorted((out / "logs").glob("host-*.log")):
        lines = [x for x in log.read_text().splitlines() if x.startswith('{"host"')]
        if lines:
            stats.append(json.loads(lines[-1]))
    steps = sum(s["steps"] + s["skipped_steps"] for s in stats)
    missed = sum(s["missed_deadlines"] for s in stats)
    p50 = [s["latency_p50_ms"] for s in stats if s["latency_p50_ms"] is not None]
    p99 = [s["latency_p99_ms"] for s in stats if s["latency_p99_ms"] is not None]
    metrics = (
        json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").is_file() else {}
    )
    return {
        "hosts": len(stats),
        "steps": steps,
        "missed_fraction": missed / steps if steps else None,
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
    subprocess.run([str(UTM), "sim", str(scenario), "--out", str(out), "--no-figures"],
                   check=True, capture_output=True)  # fmt: skip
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
    args = ap.parse_args()
    base = args.out or Path(tempfile.mkdtemp(prefix="bench-hosts-"))
    base.mkdir(parents=True, exist_ok=True)
    rows = []
    for n in args.fleets:
        scenario = generate(n, base)
        for k in args.uavs_per_process:
            row = {"n": n, "k": k, "seconds": args.seconds, "cell_size": args.cell_size,
                   "routers": args.routers}  # fmt: skip
            row.update(fly(scenario, base / f"run_{n}_{k}", args, args.seconds, k))
            print(json.dumps(row), flush=True)
            rows.append(row)
    for n in args.full:
        scenario = generate(n, base)
        k = args.uavs_per_process[0]
        row = {"n": n, "k": k, "seconds": None, "full": True, "routers": args.routers}
        row.update(fly(scenario, base / f"full_{n}", args, None, k))
        row["sim"] = sim(scenario, base / f"sim_{n}")
        print(json.dumps(row), flush=True)
        rows.append(row)
    (base / "bench_hosts.json").write_text(json.dumps(rows, indent=2) + "\n")
    print(f"\n{'N':>5} {'K':>3} {'missed':>8} {'worst':>7} {'lat p50':>8} {'lat p99':>8} "
          f"{'CPU hosts':>9} {'mgr':>5} {'rtr':>5} {'RSS MB':>7} {'done':>9} {'viol':>5} "
          f"{'missing':>8}  load")  # fmt: skip
    nan = float("nan")
    for r in rows:
        if not r["hosts"]:
            print(f"{r['n']:>5} {r['k']:>3} did not fly: {' '.join(r['output_tail'][-1:])}")
            continue
        missed, worst = 100 * (r["missed_fraction"] or 0), 100 * (r["worst_host_missed"] or 0)
        print(
            f"{r['n']:>5} {r['k']:>3} {missed:>7.2f}% {worst:>6.2f}% "
            f"{r['latency_p50_ms'] or nan:>8.2f} {r['latency_p99_ms'] or nan:>8.2f} "
            f"{r['cpu_hosts_pct']:>8.0f}% {r['cpu_manager_pct']:>4.0f}% "
            f"{r['cpu_router_pct']:>4.0f}% "
            f"{r['rss_all_mb']:>7.0f} "
            f"{r['completed']}/{r['n_uav']:<4} {r['separation_violations']}+{r['tube_violations']}"
            f" {r['states_missing']}/{r['states_logged']}"
            f"  {r['load_before']} -> {r['load_after']}"
        )  # fmt: skip
    print(f"runs in {base}")


if __name__ == "__main__":
    main()
