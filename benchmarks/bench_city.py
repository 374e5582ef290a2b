"""A 5,000-UAV city run with staggered departures: real-time factor, against an older utm.

The city is ``utm generate city --size 3000 --seed 1`` (966 nodes, 1,880 one- and two-way
tubes), the demand ``utm generate demand --uavs 5000 --poisson 10 --seed 1`` (Poisson
departures at 10/s from 183 vertiports, r_s = 2 m, r_a = 5 m, v_max 10 m/s, h = 0.05 s).
``utm.sim.simulate`` flies it as ``utm sim`` does (remedied law, junction rule, metrics every
step), in a fresh process per run; the real-time factor is simulated time over the wall time
of the loop (``metrics.json``'s ``wall_s``); peak memory is the process's maximum resident
set. The CPU time of the loop (``time.process_time``, the set-up timed alone and subtracted)
is reported too: on a shared machine the wall clock also counts waiting for a core.

Side by side in the same run (alternating, medians over rounds): the same scenario over the
first ``--window`` simulated seconds with this tree and with the tree of ``--baseline``
(default: the commit before issue 10's work, extracted with ``git archive``), then the whole
run with this tree alone (``--full``).

Run::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_city.py
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_city.py --window 100 --rounds 1 --no-full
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

ROOT = Path(__file__).resolve().parent.parent
BASELINE = "b3d3a36"
CLI = "import sys; from utm.cli import main; sys.exit(main())"

RUN = textwrap.dedent(
    """
    import json, resource, sys, time
    from utm.scenario import load_scenario
    from utm.sim import simulate
    sc = load_scenario(sys.argv[1])
    limit = float(sys.argv[2])
    if limit > 0:
        sc = sc.with_overrides(time_limit=limit)
    c0 = time.process_time()
    simulate(sc, max_steps=0)  # the set-up alone, subtracted from the CPU time below
    c1 = time.process_time()
    r = simulate(sc)
    cpu = time.process_time() - c1 - (c1 - c0)
    m = r.metrics
    print(json.dumps({
        "sim_s": r.t_end, "wall_s": m["wall_s"], "cpu_s": cpu, "completed": m["completed"],
        "end_reason": m["end_reason"], "max_flying": float(r.series["n_flying"].max()),
        "violations": m["separation_violations"] + m["tube_violations"]
        + m["physical_separation_violations"],
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }))
    """
)


def generate(work: Path) -> Path:
    """The city and its 5,000-mission demand (generated once into ``work``)."""
    air, demand = work / "city3k.yaml", work / "d5000.yaml"
    if not demand.exists():
        for args in (
            ["generate", "city", "--out", str(air), "--size", "3000", "--seed", "1"],
            ["generate", "demand", str(air), "--out", str(demand), "--uavs", "5000",
             "--poisson", "10", "--seed", "1"],
        ):  # fmt: skip
            subprocess.run([sys.executable, "-c", CLI, *args], check=True, capture_output=True)
    return demand


def baseline_tree(rev: str, work: Path) -> Path:
    """``utm/`` of commit ``rev``, extracted into ``work/base-REV``."""
    dest = work / f"base-{rev}"
    if not (dest / "utm").exists():
        dest.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "archive", rev, "utm"], cwd=ROOT, check=True,
                                 capture_output=True).stdout  # fmt: skip
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return dest


def run(tree: Path, scenario: Path, limit: float) -> dict[str, float]:
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", PYTHONPATH=str(tree))
    out = subprocess.run([sys.executable, "-c", RUN, str(scenario), str(limit)], check=True,
                         capture_output=True, text=True, env=env, cwd=tree)  # fmt: skip
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--window", type=float, default=200.0, help="simulated s of the A/B runs")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--baseline", default=BASELINE, help="git revision to compare against")
    ap.add_argument("--no-full", dest="full", action="store_false", help="skip the whole run")
    ap.add_argument("--work", type=Path, help="keep the generated files here")
    args = ap.parse_args()
    work = args.work or Path(tempfile.mkdtemp(prefix="bench_city_"))
    work.mkdir(parents=True, exist_ok=True)
    scenario = generate(work)
    base = baseline_tree(args.baseline, work)
    print(f"5,000-UAV city demand (Poisson 10/s), h = 0.05 s, one core per process; first "
          f"{args.window:g} s, medians of {args.rounds} alternating rounds")  # fmt: skip
    rows: dict[str, list[dict[str, float]]] = {"this tree": [], args.baseline: []}
    for _ in range(args.rounds):
        rows["this tree"].append(run(ROOT, scenario, args.window))
        rows[args.baseline].append(run(base, scenario, args.window))
    head = (f"{'utm':>10} | {'sim s':>6} {'wall s':>7} {'x RT':>6} {'CPU s':>7} {'x RT CPU':>8} "
            f"{'max flying':>10} {'completed':>9} {'peak MB':>8}")  # fmt: skip
    print(head)
    print("-" * len(head))
    med: dict[str, float] = {}
    for name, rs in rows.items():
        rt = [r["sim_s"] / r["wall_s"] for r in rs]
        k = int(np.argsort(rt)[len(rt) // 2])
        r = rs[k]
        med[name] = rt[k]
        print(f"{name:>10} | {r['sim_s']:6.0f} {r['wall_s']:7.1f} {rt[k]:6.1f} "
              f"{r['cpu_s']:7.1f} {r['sim_s'] / r['cpu_s']:8.1f} "
              f"{r['max_flying']:10.0f} {r['completed']:9.0f} {r['peak_mb']:8.0f}")  # fmt: skip
    print(f"this tree / {args.baseline}: {med['this tree'] / med[args.baseline]:.2f}x real-time")
    if args.full:
        r = run(ROOT, scenario, 0.0)
        print(f"whole run, this tree: {r['sim_s']:.0f} s simulated in {r['wall_s']:.1f} s = "
              f"{r['sim_s'] / r['wall_s']:.1f}x real time ({r['cpu_s']:.1f} s CPU = "
              f"{r['sim_s'] / r['cpu_s']:.1f}x); end {r['end_reason']}, "
              f"{r['completed']:.0f} completed, up to {r['max_flying']:.0f} flying, "
              f"{r['violations']:.0f} violations, peak {r['peak_mb']:.0f} MB")  # fmt: skip


if __name__ == "__main__":
    main()
