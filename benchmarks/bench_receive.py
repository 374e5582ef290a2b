"""A host's and the manager's per-record receive work, old code against new, side by side.

Run: ``.venv/bin/python benchmarks/bench_receive.py [--base REV] [--batch 200] [--rounds 20]
[--repeats 200]``

Every record a host or the manager receives in a batch goes through
``SenderBudget.take_each`` (its UAV's budget) and, kept, ``StateRecords.states`` (a
:class:`State` object for the neighbour table and the checks); about 20,000 records a second
for each process at 1,000 UAVs. Both are timed on the same batch (``--batch`` records of
distinct UAVs) with the module at git revision ``--base`` (``git_baseline.module_at``) and
with this tree's, alternating in ``--rounds`` rounds of ``--repeats`` calls: CPU time
(``time.thread_time``) per record, the median round of each, and new / old.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from git_baseline import module_at  # this script's directory is on sys.path

from utm.fleet.wire import plausibility, protocol

BASE = "51efb9e"


def batch(n: int) -> np.ndarray:
    rng = np.random.default_rng(1)
    rec = np.zeros(n, protocol.RECORD)
    rec["uav"] = [f"uav{i}".encode() for i in range(n)]
    rec["tube"] = [f"vp-{i % 80}_n-{i % 37}".encode() for i in range(n)]
    rec["area"] = b"tube"
    for f in ("p", "v", "xi", "v_c"):
        rec[f] = rng.uniform(0.0, 2000.0, (n, 2))
    rec["t"], rec["wall"], rec["l"], rec["v_max"] = 10.0, 1.8e9, 5.0, 10.0
    rec["seq"], rec["leg"] = np.arange(n), 1
    return rec


def per_record(call: Callable[[], Any], repeats: int, n: int) -> float:
    """CPU µs per record of ``repeats`` calls."""
    begin = time.thread_time()
    for _ in range(repeats):
        call()
    return (time.thread_time() - begin) / repeats / n * 1e6


def main() -> None:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base", default=BASE, help=f"git revision of the old code ({BASE})")
    ap.add_argument("--batch", type=int, default=protocol.MAX_BATCH)
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=200)
    args = ap.parse_args()
    old_proto = module_at(args.base, "utm/fleet/wire/protocol.py", "protocol_base")
    old_plaus = module_at(args.base, "utm/fleet/wire/plausibility.py", "plausibility_base")
    rec = batch(args.batch)
    n = len(rec)
    senders = list(map(bytes.decode, rec["uav"].tolist()))
    old_records, new_records = old_proto.StateRecords("h", rec), protocol.StateRecords("h", rec)
    assert list(map(repr, old_records.states())) == list(map(repr, new_records.states()))
    wall = [100.0]

    def budget_call(module: Any) -> Callable[[], Any]:
        budget = module.SenderBudget.for_states(20.0, 1.0)

        def call() -> Any:
            wall[0] += 0.05  # a step later: every sender has its token back
            return budget.take_each(senders, wall[0])

        return call

    cases = {
        "StateRecords.states": (old_records.states, new_records.states),
        "SenderBudget.take_each": (budget_call(old_plaus), budget_call(plausibility)),
    }
    print(f"base {args.base}, batch {n}, {args.rounds} rounds of {args.repeats} calls, "
          "CPU us per record (median round)")  # fmt: skip
    for label, (old, new) in cases.items():
        olds, news = [], []
        for _ in range(args.rounds):
            olds.append(per_record(old, args.repeats, n))
            news.append(per_record(new, args.repeats, n))
        o, w = statistics.median(olds), statistics.median(news)
        print(f"  {label:<24} old {o:6.2f}  new {w:6.2f}  new/old {w / o:5.2f}")


if __name__ == "__main__":
    main()
