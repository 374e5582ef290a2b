"""The fixed-rate loop's switch interval (``agents.clock.LOOP_SWITCH_INTERVAL``) against
Python's default, on a host's pattern of work, side by side in one process.

Run: ``.venv/bin/python benchmarks/bench_switch.py [--rounds 6] [--steps 200] [--step-ms 15]
[--callbacks-per-s 100] [--callback-ms 1.5] [--threads 2] [--releases 6]``

A host's control loop (``agents.clock.fixed_rate`` at 20 Hz) does about ``--step-ms`` of
Python work a step and lets the GIL go ``--releases`` times in it (each call into Zenoh: a
put, a query, an event flush), while ``--threads`` Zenoh receive threads run its callbacks
(states heard, about ``--callback-ms`` of Python each, ``--callbacks-per-s`` in all). Here
the same pattern runs with plain threads: the callbacks wait in ``time.sleep`` (outside the
GIL, as in Rust) and the loop's releases are ``time.sleep(0)``. For each interval in turn
(alternating ``--rounds`` times, so the machine's load falls on both), the steps' wall time
(p50, p99), the missed deadlines (a step ending after the next is due) and the callbacks'
delay (from when one was due to when it ran; what a state's latency adds) are reported.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
import time

from agents.clock import LOOP_SWITCH_INTERVAL, Clock, fixed_rate
from agents.statistics import LoopStats

DEFAULT_INTERVAL = 0.005
"""Python's default switch interval, s."""


def spin(seconds: float) -> None:
    """Python work (holding the GIL) for about ``seconds`` of CPU."""
    end = time.thread_time() + seconds
    x = 0
    while time.thread_time() < end:
        for i in range(200):
            x += i * i


def one_round(interval: float, args: argparse.Namespace) -> dict[str, float]:
    stop = threading.Event()
    delays: list[float] = []
    every = args.threads / args.callbacks_per_s  # each thread's period

    def callbacks(offset: float) -> None:
        due = time.time() + offset
        while not stop.is_set():
            wait = due - time.time()
            if wait > 0:
                time.sleep(wait)  # outside the GIL, as a Zenoh thread waits in Rust
            delays.append(time.time() - due)
            spin(args.callback_ms / 1e3)
            due += every

    threads = [
        threading.Thread(target=callbacks, args=(k * every / args.threads,), daemon=True)
        for k in range(args.threads)
    ]
    for t in threads:
        t.start()
    work = args.step_ms / 1e3 / (args.releases + 1)

    def step(k: int, t: float) -> bool:
        for _ in range(args.releases):
            spin(work)
            time.sleep(0)  # a call into Zenoh lets the GIL go
        spin(work)
        return k >= args.steps

    stats = LoopStats()
    clock = Clock(epoch=time.time() + 0.2, speedup=1.0, period=0.05)
    previous = sys.getswitchinterval()
    sys.setswitchinterval(interval)
    try:
        # fixed_rate sets LOOP_SWITCH_INTERVAL itself: run its loop with this interval.
        import agents.clock as loop

        saved = loop.LOOP_SWITCH_INTERVAL
        loop.LOOP_SWITCH_INTERVAL = interval
        try:
            fixed_rate(clock, threading.Event(), stats, 1e9, step)
        finally:
            loop.LOOP_SWITCH_INTERVAL = saved
    finally:
        sys.setswitchinterval(previous)
        stop.set()
        for t in threads:
            t.join()
    work_ms = sorted(w * 1e3 for w in stats.work)
    due = stats.steps + stats.skipped
    delay_ms = sorted(d * 1e3 for d in delays)
    return {
        "step_p50_ms": work_ms[len(work_ms) // 2],
        "step_p99_ms": work_ms[int(0.99 * (len(work_ms) - 1))],
        "missed": (stats.missed + stats.skipped) / due if due else 0.0,
        "callback_delay_p50_ms": delay_ms[len(delay_ms) // 2],
        "callback_delay_p99_ms": delay_ms[int(0.99 * (len(delay_ms) - 1))],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--steps", type=int, default=200, help="loop steps a round (20 Hz)")
    ap.add_argument("--step-ms", type=float, default=15.0)
    ap.add_argument("--releases", type=int, default=6)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--callbacks-per-s", type=float, default=100.0)
    ap.add_argument("--callback-ms", type=float, default=1.5)
    args = ap.parse_args()
    arms = {f"{DEFAULT_INTERVAL * 1e3:g} ms (default)": DEFAULT_INTERVAL,
            f"{LOOP_SWITCH_INTERVAL * 1e3:g} ms (the loop's)": LOOP_SWITCH_INTERVAL}  # fmt: skip
    got: dict[str, list[dict[str, float]]] = {name: [] for name in arms}
    for _ in range(args.rounds):
        for name, interval in arms.items():
            got[name].append(one_round(interval, args))
    print(f"{args.rounds} rounds of {args.steps} steps; step {args.step_ms:g} ms CPU with "
          f"{args.releases} releases; {args.threads} threads, {args.callbacks_per_s:g} "
          f"callbacks/s of {args.callback_ms:g} ms; medians over rounds")  # fmt: skip
    keys = list(next(iter(got.values()))[0])
    print(f"{'switch interval':<22}" + "".join(f"{k:>23}" for k in keys))
    for name, rows in got.items():
        cells = {k: statistics.median(r[k] for r in rows) for k in keys}
        shown = [f"{100 * c:>22.2f}%" if k == "missed" else f"{c:>23.2f}" for k, c in cells.items()]
        print(f"{name:<22}" + "".join(shown))


if __name__ == "__main__":
    main()
