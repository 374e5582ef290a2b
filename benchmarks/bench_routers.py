"""Peer mesh against routed: the same agents at 20 Hz with the manager's router (agents peers,
linked to each other directly) and with K router processes apart (agents their clients).

Run: ``.venv/bin/python benchmarks/bench_routers.py [--fleets 6 12] [--seconds 10]
[--routers 1 2] [--insecure]``

Each fleet size is flown once per configuration, one after the other in the same run, with
``benchmarks/bench_agents.py``'s harness (one wide tube, 2 m spacing, r_d = 3 m), with the
fleet's mutual TLS and ACL as ``utm run`` (``--insecure``: plain TCP). Reported per
configuration: missed deadlines, state latency (publish to receipt, p50/p99, ms), CPU per agent
and of the routers, total CPU of the fleet (agents + routers; with peers, the manager's router
is this process and not counted, it carries only events), resident memory per agent; and
routed / peer ratios of latency and total CPU.
"""

from __future__ import annotations

import argparse
import os

from bench_agents import run_fleet  # this script's directory is on sys.path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fleets", type=int, nargs="+", default=[6, 12])
    ap.add_argument("--seconds", type=float, default=10.0, help="measured flight per run, s")
    ap.add_argument("--routers", type=int, nargs="+", default=[1, 2], help="routed set-ups")
    ap.add_argument("--rate-hz", type=float, default=20.0)
    ap.add_argument("--insecure", action="store_true", help="plain TCP instead of mutual TLS")
    args = ap.parse_args()
    secure = not args.insecure
    print(
        f"cores: {os.cpu_count()}, {args.rate_hz:g} Hz, {args.seconds:g} s per run, "
        + ("mutual TLS + ACL" if secure else "plain TCP")
        + f"; load average before: {os.getloadavg()[0]:.2f}"
    )
    print(
        f"{'N':>4} {'set-up':>10} {'missed%':>8} {'lat50':>6} {'lat99':>6} {'cpu%/ag':>8} "
        f"{'routers%':>8} {'total%':>7} {'MB/ag':>6} {'lat50 x':>8} {'cpu x':>6}"
    )
    for n in args.fleets:
        peer = run_fleet(n, args.seconds, args.rate_hz, "peer", secure=secure)
        rows = [("peers", peer)]
        for k in args.routers:
            rows.append((f"{k} router{'s' if k > 1 else ''}", run_fleet(
                n, args.seconds, args.rate_hz, "client", secure=secure, routers=k
            )))  # fmt: skip
        for name, r in rows:
            total = r["cpu_pct_total"] + r["cpu_pct_routers"]
            peer_total = peer["cpu_pct_total"] + peer["cpu_pct_routers"]
            print(
                f"{n:>4} {name:>10} {r['missed_pct']:>8.2f} {r['latency_p50_ms']:>6.2f} "
                f"{r['latency_p99_ms']:>6.2f} {r['cpu_pct_per_agent']:>8.1f} "
                f"{r['cpu_pct_routers']:>8.1f} {total:>7.0f} {r['rss_mb_per_agent']:>6.1f} "
                f"{r['latency_p50_ms'] / peer['latency_p50_ms']:>8.2f} {total / peer_total:>6.2f}"
            )
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
