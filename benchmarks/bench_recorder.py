"""The trajectory recorder at city scale: time per frame kept, time to hand the frames over,
peak memory; this tree against an older one, side by side.

The frames are those of ``utm sim`` on a large fleet: ``--uavs`` UAVs, a fifth of them flying
(the others are written as NaN), ``--frames`` frames kept (under the recorder's cap, so no
halving). Each tree runs in a fresh process (rounds alternate, medians); times are CPU time,
peak memory is the process's maximum resident set.

Run::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_recorder.py --baseline 9011b3a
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
from bench_city import baseline_tree

ROOT = Path(__file__).resolve().parent.parent

RUN = textwrap.dedent(
    """
    import json, resource, sys, time
    import numpy as np
    from utm.report.trajectories import TrajectoryRecorder
    n, frames = int(sys.argv[1]), int(sys.argv[2])
    rng = np.random.default_rng(0)
    p = rng.normal(size=(n, 2))
    status = (rng.random(n) < 0.2).astype(np.int8)
    leg, area = np.zeros(n, np.int64), np.zeros(n, np.int8)
    rec = TrajectoryRecorder(1)
    c0 = time.process_time()
    for k in range(frames):
        rec.keep(k * 0.1, p, p, p, leg, area, status)
    c1 = time.process_time()
    out = rec.arrays()
    c2 = time.process_time()
    assert out["p"].shape == (frames, n, 2)
    print(json.dumps({"keep_ms": (c1 - c0) / frames * 1e3, "arrays_ms": (c2 - c1) * 1e3,
                      "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
    """
)


def run(tree: Path, n: int, frames: int) -> dict[str, float]:
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=str(tree))
    out = subprocess.run([sys.executable, "-c", RUN, str(n), str(frames)], check=True,
                         capture_output=True, text=True, env=env, cwd=tree)  # fmt: skip
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="git revision to compare against")
    ap.add_argument("--uavs", type=int, default=5000)
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this tree": ROOT, args.baseline: baseline_tree(args.baseline, Path(tmp))}
        runs: dict[str, list[dict[str, float]]] = {k: [] for k in trees}
        for _ in range(args.rounds):
            for name, tree in trees.items():
                runs[name].append(run(tree, args.uavs, args.frames))
    print(f"recorder, {args.uavs} UAVs (a fifth flying), {args.frames} frames; "
          f"medians of {args.rounds} alternating rounds, CPU time")  # fmt: skip
    print(f"{'utm':>12} | keep ms/frame | arrays ms | peak MB")
    med = {k: {m: float(np.median([r[m] for r in v])) for m in v[0]} for k, v in runs.items()}
    for name, m in med.items():
        print(f"{name:>12} | {m['keep_ms']:13.3f} | {m['arrays_ms']:9.1f} | {m['peak_mb']:7.0f}")
    new, old = med["this tree"], med[args.baseline]
    print(f"this tree / {args.baseline}: keep {new['keep_ms'] / old['keep_ms']:.2f}x the time, "
          f"peak memory {new['peak_mb'] / old['peak_mb']:.2f}x")  # fmt: skip


if __name__ == "__main__":
    main()
