"""Agent processes at 20 Hz in real time: CPU, memory, loop jitter, missed deadlines, latency.

Run: ``.venv/bin/python benchmarks/bench_agents.py [--fleets 6 20 50] [--seconds 15] [--secure]
[--routers K]``

``--secure``: every session with the fleet's mutual TLS and access-control rules, as ``utm run``
flies them (docs/protocol.md, "Security"); by default plain TCP, to compare.

For each fleet size N, a router session opened here stands in for the manager (with
``--routers K``: K router processes, ``python -m utm.fleet.run.router``, run apart as
``utm run --routers K`` runs them, and the session here and every agent are their clients) and
N agent processes (``python -m agents.agent``) fly one wide tube side by side, 2 m apart with
r_d = 3 m, so that each hears its neighbours as in a dense fleet. Their clock starts once all
are up; after ``--seconds`` of flight each gets SIGTERM and prints its loop statistics. CPU time
and resident memory are read from /proc. The baseline, measured in this process in the same
run, is one call of the control law (``fleet_commands`` with M = 1 and 8 neighbours): the
agent's step costs that plus state decoding, publication and bookkeeping.

A fleet is sustained when fewer than 1 % of its control steps miss their deadline.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import zenoh

from utm.control import ControlParams, fleet_commands
from utm.fleet.run import processes
from utm.fleet.run.runner import router_endpoints, router_name
from utm.fleet.wire import credentials
from utm.fleet.wire import protocol as proto
from utm.fleet.wire.zenoh_config import Security, session_config

ROOT = Path(__file__).resolve().parent.parent
TICKS = os.sysconf("SC_CLK_TCK")
PAGE = os.sysconf("SC_PAGE_SIZE")
R_S, R_A, R_D, V_MAX, SPACING = 0.5, 1.0, 3.0, 1.0, 2.0


def cpu_seconds(pid: int) -> float:
    """utime + stime of a process, s (/proc/<pid>/stat fields 14 and 15)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS


def rss_mb(pid: int) -> float:
    """Resident set size, MB (/proc/<pid>/statm)."""
    return int(Path(f"/proc/{pid}/statm").read_text().split()[1]) * PAGE / 1e6


def law_baseline(repeats: int = 2000) -> float:
    """Seconds per call of fleet_commands for one UAV with 8 neighbours (the law alone)."""
    params = ControlParams.for_scale(r_s=R_S, r_a=R_A, v_max=V_MAX)
    xi = np.array([[10.0, 0.0]])
    ring = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    xi_j = xi + 1.2 * np.stack([np.cos(ring), np.sin(ring)], axis=1)
    args = (xi, [V_MAX], [[0.0, 0.0]], [[1000.0, 0.0]], [20.0], np.zeros(8, int), xi_j, params)
    fleet_commands(*args, period=0.05)
    begin = time.perf_counter()
    for _ in range(repeats):
        fleet_commands(*args, period=0.05)
    return (time.perf_counter() - begin) / repeats


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def run_fleet(
    n: int,
    seconds: float,
    rate_hz: float,
    mode: str = "peer",
    lease: float = 1.0,
    secure: bool = False,
    routers: int = 0,
) -> dict[str, float | int]:
    """Fly n agents for ``seconds`` of wall time; the fleet's figures.

    ``routers`` > 0: that many router processes apart, agents their clients (``mode`` unused).
    """
    with tempfile.TemporaryDirectory(prefix="bench-credentials-") as tmp:
        security = None
        extra: list[str] = []
        if secure:
            names = {router_name(i): [] for i in range(routers)}
            credentials.create_fleet(Path(tmp), "bench", [f"u{i}" for i in range(n)], routers=names)
            security = Security.load(Path(tmp), credentials.MANAGER, "bench")
            extra = ["--credentials", tmp]
        return _run_fleet(n, seconds, rate_hz, mode, lease, security, extra, routers)


def _start_routers(endpoints: list[str], extra: list[str]) -> list[processes.Child]:
    """Router processes on ``endpoints``, linked as a mesh, each waited for."""
    children = []
    for i, endpoint in enumerate(endpoints):
        args = ["--name", router_name(i), "--listen", endpoint, "--fleet", "bench", *extra]
        for other in endpoints[:i] + endpoints[i + 1 :]:
            args += ["--connect", other]
        children.append(processes.spawn(router_name(i), "utm.fleet.run.router", args, ready=True))
    for child in children:
        processes.wait_ready(child, 20.0)
    return children


def _run_fleet(
    n: int,
    seconds: float,
    rate_hz: float,
    mode: str,
    lease: float,
    security: Security | None,
    extra: list[str],
    n_routers: int = 0,
) -> dict[str, float | int]:
    scheme = "tls" if security is not None else "tcp"
    endpoint = f"{scheme}/127.0.0.1:{free_port()}"
    # The routers take the free port and the next ones (one taken fails the run loudly).
    endpoints = router_endpoints(endpoint, n_routers)
    routers = _start_routers(endpoints, extra) if n_routers else []
    if n_routers:
        conf = session_config("client", connect=endpoints, security=security)
    else:
        conf = session_config("router", listen=[endpoint], security=security)
    rows = max(1, int(np.ceil(np.sqrt(n))))
    tube = proto.TubeSpec("wide", "A", "B", (0.0, 0.0), (1000.0, 0.0), rows * SPACING + 5.0)
    route = proto.encode(proto.RouteReply((tube,))).decode()
    # Started one after the other, each waited for until ready (it imports numpy, scipy and
    # zenoh): 50 imports at once would measure the start-up storm, not the steady state.
    startup = 5.0 + 1.5 * n
    epoch = time.time() + startup
    procs: list[subprocess.Popen[str]] = []
    with zenoh.open(conf) as router:
        ready: set[str] = set()
        router.declare_subscriber(
            proto.event_wildcard("bench"),
            lambda s: ready.add(proto.Event.decode(s.payload.to_bytes()).uav),
        )
        try:
            for i in range(n):
                x = 10.0 + SPACING * (i // rows)
                y = SPACING * (i % rows - (rows - 1) / 2)
                connect = ["--connect", endpoint, "--mode", mode]
                if n_routers:  # each agent starts at another router, as utm run does
                    order = endpoints[i % n_routers :] + endpoints[: i % n_routers]
                    connect = [a for e in order for a in ("--connect", e)] + ["--mode", "client"]
                cmd = [sys.executable, "-m", "agents.agent", f"u{i}", "--fleet", "bench",
                       *connect, "--start", f"{x},{y}", "--route-json", route,
                       "--v-max", str(V_MAX), "--r-s", str(R_S), "--r-a", str(R_A),
                       "--r-d", str(R_D), "--rate-hz", str(rate_hz), "--epoch", str(epoch),
                       "--lease", str(lease), "--print-stats",
                       *extra]  # fmt: skip
                procs.append(subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True))
                deadline = min(epoch, time.time() + 20.0)
                while f"u{i}" not in ready and time.time() < deadline:
                    time.sleep(0.02)
            while time.time() < epoch:
                time.sleep(0.05)
            late = n - len(ready)
            time.sleep(1.0)  # let every loop settle before measuring CPU
            cpu0 = [cpu_seconds(p.pid) for p in procs]
            router_cpu0 = [cpu_seconds(r.pid) for r in routers]
            wall0 = time.time()
            time.sleep(seconds)
            cpu = [
                (cpu_seconds(p.pid) - c) / (time.time() - wall0)
                for p, c in zip(procs, cpu0, strict=True)
            ]
            router_cpu = [
                (cpu_seconds(r.pid) - c) / (time.time() - wall0)
                for r, c in zip(routers, router_cpu0, strict=True)
            ]
            rss = [rss_mb(p.pid) for p in procs]
            stopped = time.time()
            for p in procs:
                p.send_signal(signal.SIGTERM)
            stats = []
            stop_s = []
            hung = 0
            for p in procs:
                try:
                    out, _ = p.communicate(timeout=10)
                except subprocess.TimeoutExpired:
                    hung += 1
                    p.send_signal(signal.SIGUSR1)  # its stacks, on stderr (docs/agents.md)
                    time.sleep(1.0)
                    continue
                stop_s.append(time.time() - stopped)
                lines = [line for line in out.splitlines() if line.startswith("{")]
                if lines:
                    stats.append(json.loads(lines[-1]))
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
                    p.wait()
            processes.stop(routers)
    if not stats:
        raise SystemExit(f"no agent of the fleet of {n} reported its statistics")
    hard = sum(bool(s.get("hard_exit")) for s in stats)
    steps = sum(s["steps"] + s["skipped_steps"] for s in stats)
    missed = sum(s["missed_deadlines"] for s in stats)

    def values(key: str) -> list[float]:
        return [s[key] for s in stats if s[key] is not None]

    return {
        "n_agents": n,
        "not_ready_at_epoch": late,
        "reported": len(stats),
        "hung": hung,
        "hard_exits": hard,
        "all_exited_s": max(stop_s, default=float("nan")),
        "missed_pct": 100.0 * missed / steps if steps else float("nan"),
        "worst_agent_missed_pct": 100.0 * max(s["missed_fraction"] for s in stats),
        "jitter_p50_ms": float(np.median(values("jitter_p50_ms"))),
        "jitter_p99_ms": float(np.median(values("jitter_p99_ms"))),
        "work_p50_ms": float(np.median(values("work_p50_ms"))),
        "latency_p50_ms": float(np.median(values("latency_p50_ms"))),
        "latency_p99_ms": float(np.median(values("latency_p99_ms"))),
        "neighbours_mean": float(np.mean([s["max_neighbours"] for s in stats])),
        "cpu_pct_per_agent": 100.0 * float(np.mean(cpu)),
        "cpu_pct_total": 100.0 * float(np.sum(cpu)),
        "cpu_pct_routers": 100.0 * float(np.sum(router_cpu)),
        "rss_mb_per_agent": float(np.mean(rss)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fleets", type=int, nargs="+", default=[6, 20, 50])
    ap.add_argument("--seconds", type=float, default=15.0, help="measured flight per fleet, s")
    ap.add_argument("--rate-hz", type=float, default=20.0)
    ap.add_argument("--mode", choices=("peer", "client"), default="peer", help="agents' Zenoh mode")
    ap.add_argument("--lease", type=float, default=1.0, help="agents' Zenoh lease, s")
    ap.add_argument(
        "--secure", action="store_true", help="mutual TLS and the fleet's ACL (as utm run)"
    )
    ap.add_argument(
        "--routers", type=int, default=0, help="router processes apart, agents their clients"
    )
    args = ap.parse_args()
    base = law_baseline()
    print(f"baseline: fleet_commands, 1 UAV + 8 neighbours: {base * 1e3:.3f} ms per call")
    print(
        f"cores: {os.cpu_count()}, rate {args.rate_hz:g} Hz, real time, {args.seconds:g} s each, "
        f"agents as {args.mode}s, lease {args.lease:g} s, "
        + ("mutual TLS + ACL" if args.secure else "plain TCP")
    )
    header = (
        f"{'N':>4} {'missed%':>8} {'worst%':>7} {'jit50':>6} {'jit99':>6} {'work50':>7} "
        f"{'x law':>6} {'lat50':>6} {'lat99':>6} {'nbrs':>5} {'cpu%/ag':>8} {'cpu%':>6} "
        f"{'MB/ag':>6} {'exit':>6}"
    )
    print(header + "   (ms, medians over agents; exit: s from SIGTERM to the last exit)")
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    sustained = 0
    for n in args.fleets:
        r = run_fleet(
            n, args.seconds, args.rate_hz, args.mode, args.lease, args.secure, args.routers
        )
        print(
            f"{n:>4} {r['missed_pct']:>8.2f} {r['worst_agent_missed_pct']:>7.2f} "
            f"{r['jitter_p50_ms']:>6.2f} {r['jitter_p99_ms']:>6.2f} {r['work_p50_ms']:>7.2f} "
            f"{r['work_p50_ms'] / (base * 1e3):>6.1f} {r['latency_p50_ms']:>6.2f} "
            f"{r['latency_p99_ms']:>6.2f} {r['neighbours_mean']:>5.1f} "
            f"{r['cpu_pct_per_agent']:>8.1f} {r['cpu_pct_total']:>6.0f} "
            f"{r['rss_mb_per_agent']:>6.1f} "
            f"{r['all_exited_s']:>6.2f}"
            + (f"  ({r['not_ready_at_epoch']} late at t = 0)" if r["not_ready_at_epoch"] else "")
            + (f"  ({r['hung']} did not exit)" if r["hung"] else "")
            + (f"  ({r['hard_exits']} ended by the watchdog)" if r["hard_exits"] else "")
        )
        if r["missed_pct"] < 1.0 and r["reported"] == n:
            sustained = max(sustained, n)
    print(f"largest fleet sustained (< 1 % missed deadlines): {sustained or 'none of those tried'}")


if __name__ == "__main__":
    main()
