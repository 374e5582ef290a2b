"""The whole ``utm sim`` loop per step, split by part, against an older utm side by side.

What a step of ``utm.sim.simulate`` costs around the control law (the junction rule, the
metrics, arrivals, departures, the trajectory recorder), measured on ``bench_bluesky.py``'s
fleets (N UAVs in the air over a generated city): each part's CPU time per step, from
wrappers around the functions the loop calls, and the loop's total (set-up subtracted, as in
``bench_bluesky.py``). Each tree runs in a fresh process, rounds alternate, medians.

The split is by function, so it follows the code: a part a tree does not have (or names
differently) is shown as ``-``.

Run::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_loop.py --baseline 3816838
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_bluesky import fleet
from bench_city import baseline_tree

ROOT = Path(__file__).resolve().parent.parent

# (label, module, attribute path): the functions the loop calls, wrapped by name.
PARTS = [
    ("junction rule", "utm.sim.junction_rule", "JunctionRule.walls"),
    ("control step", "utm.sim.engine", "control_step"),
    ("metrics", "utm.report.metrics", "MetricsAccumulator.update_rows"),
    ("arrivals", "utm.sim.engine", "arrived"),
    ("departures", "utm.sim.engine", "_depart"),
    ("recorder", "utm.report.trajectories", "TrajectoryRecorder.keep"),
]

RUN = textwrap.dedent(
    """
    import collections, importlib, json, sys, time
    from utm.scenario import load_scenario
    from utm.sim import simulate
    parts = json.loads(sys.argv[3])
    spent = collections.Counter()

    def wrap(label, module, path):
        owner = importlib.import_module(module)
        *outer, name = path.split(".")
        for o in outer:
            owner = getattr(owner, o, None)
        if owner is None or not hasattr(owner, name):
            return
        f = getattr(owner, name)
        def timed(*a, **k):
            c = time.process_time()
            try:
                return f(*a, **k)
            finally:
                spent[label] += time.process_time() - c
        setattr(owner, name, timed)

    for label, module, path in parts:
        wrap(label, module, path)
    sc = load_scenario(sys.argv[1])
    steps = int(sys.argv[2])
    simulate(sc, max_steps=1)  # compiled kernels loaded
    c0 = time.process_time()
    simulate(sc, max_steps=0)  # the set-up alone
    c1 = time.process_time()
    spent.clear()
    simulate(sc, max_steps=steps)
    loop = time.process_time() - c1 - (c1 - c0)
    out = {k: v / steps * 1e3 for k, v in spent.items()}
    out["loop"] = loop / steps * 1e3
    print(json.dumps(out))
    """
)


def run(tree: Path, scenario: Path, steps: int) -> dict[str, float]:
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", PYTHONPATH=str(tree))
    out = subprocess.run(
        [sys.executable, "-c", RUN, str(scenario), str(steps), json.dumps(PARTS)],
        check=True, capture_output=True, text=True, env=env, cwd=tree,
    )  # fmt: skip
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="git revision to compare against")
    ap.add_argument("--sizes", type=int, nargs="+", default=[200, 1000])
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--work", type=Path, help="keep the generated fleets here")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        trees = {"this tree": ROOT, args.baseline: baseline_tree(args.baseline, Path(tmp))}
        labels = [p[0] for p in PARTS] + ["loop"]
        print(f"utm sim loop, CPU ms per step, {args.steps} steps, medians of {args.rounds} "
              f"alternating rounds")  # fmt: skip
        print(f"{'UAVs':>5} {'utm':>10} | " + " | ".join(f"{k:>13}" for k in labels))
        for n in args.sizes:
            scenario, _ = fleet(n, work)
            runs: dict[str, list[dict[str, float]]] = {k: [] for k in trees}
            for _ in range(args.rounds):
                for name, tree in trees.items():
                    runs[name].append(run(tree, scenario, args.steps))
            med = {
                name: {k: float(np.median([r[k] for r in rs if k in r])) if rs[0].get(k) is
                       not None else None for k in labels}
                for name, rs in runs.items()
            }  # fmt: skip
            for name, m in med.items():
                cells = ["-" if m[k] is None else f"{m[k]:.3f}" for k in labels]
                print(f"{n:5d} {name:>10} | " + " | ".join(f"{c:>13}" for c in cells))
            new, old = med["this tree"]["loop"], med[args.baseline]["loop"]
            assert new is not None and old is not None
            print(f"{n:5d} loop: this tree / {args.baseline} = {new / old:.2f}x", flush=True)


if __name__ == "__main__":
    main()
