"""Does a second thread pay? SciPy's k-d tree queries with ``workers=1`` and ``workers=2``.

The step and the metrics spend most of their k-d tree time in ``cKDTree.query`` (nearest
distances, k = 2) and ``query_pairs`` (neighbours; it has no ``workers`` option). ``query``
and ``query_ball_point`` release the GIL and split the query points over threads. Measured
side by side (interleaved, medians of rounds) on the fleets of ``bench_step.py``.

Run::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_parallel.py
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_step import fleet


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    print(f"{'N':>7} | {'query k=2, 1 thread ms':>22} {'2 threads ms':>12} {'ratio':>6} | "
          f"{'ball r=7, 1 thread ms':>21} {'2 threads ms':>12} {'ratio':>6}")  # fmt: skip
    for n in args.sizes:
        xi = fleet(n, "density")[0]
        tree = cKDTree(xi, balanced_tree=False, compact_nodes=False)
        t: dict[tuple[str, int], list[float]] = {}
        for _ in range(args.rounds):
            for w in (1, 2):
                t0 = time.perf_counter()
                tree.query(xi, k=2, workers=w)
                t.setdefault(("q", w), []).append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                tree.query_ball_point(xi, 7.0, workers=w, return_sorted=False)
                t.setdefault(("b", w), []).append(time.perf_counter() - t0)
        m = {k: float(np.median(v)) * 1e3 for k, v in t.items()}
        q1, q2, b1, b2 = m[("q", 1)], m[("q", 2)], m[("b", 1)], m[("b", 2)]
        print(f"{n:7d} | {q1:22.2f} {q2:12.2f} {q1 / q2:6.2f} | "
              f"{b1:21.2f} {b2:12.2f} {b1 / b2:6.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
