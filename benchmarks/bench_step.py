"""Time one control step of the simulator at 1k to 100k flying UAVs, by stage, against a floor.

The step is what ``utm.sim`` runs for the flying UAVs every control period
(``utm.sim.step.control_step``): neighbour search (k-d tree on filtered positions within
r_a + r_s, limited to positions within r_d), the law (``utm.control.fleet_commands`` with the
discrete-time remedy) and the exact vehicle step. Measured in the same run, side by side
(rounds interleaved, medians over rounds):

- **the step by stage**: the same calls ``fleet_commands`` makes, one at a time (neighbour
  search, the compiled law ``kernel`` (areas, active tubes, pair terms, tube law), remedy,
  vehicle);
  their sum is checked to give the step's commands bit for bit;
- **a bare-NumPy floor** written here: on the same k-d pairs, the least a law of this shape
  must do (one offset and distance per pair, one push per pair, two ``bincount`` sums, one
  lateral term and one saturation per UAV, the vehicle update), none of the paper's smooth
  barrier functions, areas or remedy. ``law / floor`` is how far the law is from it;
- **the step before issue 10** (``old/new``): the same search, then the law as it was
  (``tests/test_control_fused.py`` keeps it as the reference the new one is tested against);
- **the step of a baseline commit** (``--baseline REV``, ``base/new``): that commit's
  ``utm.sim.step.control_step`` on the same fleet, in a child process right after each case.

Two layouts of UAVs spread over the bands of ``airspaces/city_grid.yaml`` (each flying the
tube it is in, at a random fraction of its v_max along it; r_s = 2 m, r_a = 5 m, v_max 8 to
15 m/s, l = 5 1/s, h = 0.05 s):

- ``density``: constant density, N / 1000 copies of the 900 m city side by side (1,000 UAVs
  per copy, about 810 m^2 each);
- ``area``: fixed area, all N in one city (10,000 UAVs leave 81 m^2 each, 100,000 UAVs 8 m^2:
  denser than any real city, a stress test of the pair terms).

Peak memory is what ``tracemalloc`` sees NumPy allocate during one step (the fleet's own
arrays excluded), per UAV.

Run (one core)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step.py
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step.py --sizes 1000 10000 --rounds 5
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step.py --clock cpu  # on a loaded machine
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step.py --baseline 62abb03  # + that commit
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from utm.airspace import load_airspace
from utm.control import ControlParams
from utm.control.vehicle import step as vehicle_step
from utm.sim.neighbour_pairs import mutual_pairs
from utm.sim.step import control_step

ROOT = Path(__file__).resolve().parent.parent
H = 0.05
R_S, R_A, L_GAIN, V_TOP = 2.0, 5.0, 5.0, 15.0
R_D = R_S + R_A + 2 * V_TOP / L_GAIN
TILE = 1000.0  # m between copies of the 900 m city (constant density)

State = tuple[np.ndarray, ...]

# The clock of every timing: wall (perf_counter) or this process's CPU time (--clock cpu, which
# leaves out the time spent waiting for a core on a machine shared with other jobs).
now = time.perf_counter


def fleet(n: int, layout: str, seed: int = 0) -> State:
    """``n`` flying UAVs: p, v, l, v_max, p_t1, p_t2, r_t."""
    a = load_airspace(ROOT / "airspaces" / "city_grid.yaml")
    tubes = list(a.tubes.values())
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, len(tubes), n)
    start = np.array([t.start for t in tubes])[pick]
    ends = np.array([t.end for t in tubes])[pick]
    if layout == "density":
        copies = max(1, round(n / 1000))
        side = int(np.ceil(np.sqrt(copies)))
        k = rng.integers(0, copies, n)
        shift = np.stack([k % side, k // side], axis=1) * TILE
        start, ends = start + shift, ends + shift
    d = np.array([t.direction for t in tubes])[pick]
    nrm = np.array([t.normal for t in tubes])[pick]
    length = np.array([t.length for t in tubes])[pick]
    r_t = np.array([t.half_width for t in tubes])[pick]
    x = rng.uniform(0, length)
    y = rng.uniform(-0.8, 0.8, n) * (r_t - R_S)
    p = start + x[:, None] * d + y[:, None] * nrm
    v_max = rng.uniform(8.0, V_TOP, n)
    v = rng.uniform(0.0, 1.0, n)[:, None] * v_max[:, None] * d
    return p, v, np.full(n, L_GAIN), v_max, start, ends, r_t


def staged(state: State, params: ControlParams, clock: dict[str, float]) -> tuple[np.ndarray, ...]:
    """The step as ``fleet_commands`` computes it, stage by stage, adding each to ``clock``."""
    from utm.control.remedy import check_period, factor_of
    from utm.control.tube import law_terms

    p, v, gain, v_max, p1, p2, r_t = state
    marks = [now()]

    def lap(name: str) -> None:
        marks.append(now())
        clock[name] = clock.get(name, 0.0) + marks[-1] - marks[-2]

    xi = p + v / gain[:, None]
    a, b = mutual_pairs(xi, p, params.r_a + params.r_s, R_D)
    lap("search")
    none = np.zeros(0, np.intp)
    geometry, area, terms, width = law_terms(
        xi, v_max, p1, p2, r_t, a, b, none, np.zeros((0, 2)), params
    )
    lap("kernel")
    check_period(H, v_max, width, params)
    v_c = terms.v_c * factor_of(terms.v_c, geometry, terms.e, terms.n_t, width, params, H)[:, None]
    lap("remedy")
    p_new, v_new = vehicle_step(p, v, v_c, gain, H)
    lap("vehicle")
    return p_new, v_new, area


def floor_step(state: State, params: ControlParams, clock: dict[str, float]) -> None:
    """Bare NumPy: the least a pairwise law of this shape computes, on the same k-d pairs."""
    p, v, gain, v_max, p1, p2, _ = state
    xi = p + v / gain[:, None]
    a, b = mutual_pairs(xi, p, params.r_a + params.r_s, R_D)
    t0 = now()
    m = len(xi)
    wx, wy = xi[a, 0] - xi[b, 0], xi[a, 1] - xi[b, 1]
    d2 = wx * wx + wy * wy
    g = 1.0 / np.maximum(d2, 1e-12)  # one gain per pair
    owner = np.concatenate([a, b])
    ax = np.bincount(owner, np.concatenate([wx * g, -wx * g]), minlength=m)
    ay = np.bincount(owner, np.concatenate([wy * g, -wy * g]), minlength=m)
    dx, dy = p2[:, 0] - p1[:, 0], p2[:, 1] - p1[:, 1]
    inv = 1.0 / np.sqrt(dx * dx + dy * dy)
    ux, uy = dx * inv, dy * inv
    rx, ry = xi[:, 0] - p2[:, 0], xi[:, 1] - p2[:, 1]
    along = rx * ux + ry * uy
    lat = -rx * uy + ry * ux
    cx = params.k1 * along * ux - ax - lat * uy
    cy = params.k1 * along * uy - ay + lat * ux
    norm = np.sqrt(cx * cx + cy * cy)
    k = np.where(norm > v_max, v_max / np.maximum(norm, 1e-300), 1.0)
    v_c = -np.stack([cx * k, cy * k], axis=1)
    decay = np.exp(-gain * H)[:, None]
    lag = v - v_c
    _ = p + v_c * H + lag * (1.0 - decay) / gain[:, None], v_c + lag * decay
    clock["floor"] = clock.get("floor", 0.0) + now() - t0


def old_step(state: State, params: ControlParams, clock: dict[str, float]) -> None:
    """The step as it was before issue 10 (tests/test_control_fused.py keeps that law)."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from tests.test_control_fused import _reference_commands

    p, v, gain, v_max, p1, p2, r_t = state
    t0 = now()
    xi = p + v / gain[:, None]
    a, b = mutual_pairs(xi, p, params.r_a + params.r_s, R_D)
    pair_i, pair_j = np.concatenate([a, b]), np.concatenate([b, a])
    v_c, _ = _reference_commands(xi, v_max, p1, p2, r_t, pair_i, xi[pair_j], params, H)
    vehicle_step(p, v, v_c, gain, H)
    clock["old"] = clock.get("old", 0.0) + now() - t0


def full_step(state: State, params: ControlParams, clock: dict[str, float]) -> None:
    t0 = now()
    control_step(*state, params, R_D, H)
    clock["step"] = clock.get("step", 0.0) + now() - t0


def peak_bytes(fn: Callable[[], object]) -> int:
    tracemalloc.start()
    tracemalloc.reset_peak()
    fn()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return int(peak)


STAGES = ("search", "kernel", "remedy", "vehicle")


def measure(n: int, layout: str, params: ControlParams, rounds: int, reps: int) -> dict[str, float]:
    """Medians over ``rounds`` of the mean of ``reps`` calls each, interleaved; seconds."""
    state = fleet(n, layout)
    ref = control_step(*state, params, R_D, H)
    got = staged(state, params, {})
    for r, g in zip(ref, got, strict=True):
        np.testing.assert_array_equal(r, g)  # the staged step is the step, bit for bit
    samples: dict[str, list[float]] = {}
    for _ in range(rounds):
        for fn in (full_step, staged, floor_step, old_step):
            clock: dict[str, float] = {}
            for _ in range(reps):
                fn(state, params, clock)
            for k, v in clock.items():
                samples.setdefault(k, []).append(v / reps)
    out = {k: float(np.median(v)) for k, v in samples.items()}
    out["law"] = out["step"] - out["search"]  # law + remedy + vehicle, as the floor
    xi = state[0] + state[1] / state[2][:, None]
    out["pairs/UAV"] = 2 * len(mutual_pairs(xi, state[0], R_A + R_S, R_D)[0]) / n
    out["peak B/UAV"] = peak_bytes(lambda: control_step(*state, params, R_D, H)) / n
    return out


# The step of another tree (``--baseline``): this file's fleet, that tree's control_step.
BASELINE_RUN = textwrap.dedent(
    """
    import importlib.util, json, sys, time
    import numpy as np
    spec = importlib.util.spec_from_file_location("bench_step", sys.argv[1])
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    from utm.control import ControlParams
    from utm.sim.step import control_step
    n, layout, rounds, reps = int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
    now = time.process_time if sys.argv[6] == "cpu" else time.perf_counter
    params = ControlParams.for_scale(bench.R_S, bench.R_A, bench.V_TOP)
    state = bench.fleet(n, layout)
    control_step(*state, params, bench.R_D, bench.H)
    times = []
    for _ in range(rounds):
        t0 = now()
        for _ in range(reps):
            control_step(*state, params, bench.R_D, bench.H)
        times.append((now() - t0) / reps)
    print(json.dumps({"step": float(np.median(times))}))
    """
)


def baseline_tree(rev: str) -> Path:
    """``utm/`` and the airspaces of commit ``rev``, extracted into a temporary directory."""
    dest = Path(tempfile.mkdtemp(prefix=f"bench_step_{rev}_"))
    archive = subprocess.run(["git", "archive", rev, "utm", "airspaces"], cwd=ROOT, check=True,
                             capture_output=True).stdout  # fmt: skip
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return dest


def baseline_step(tree: Path, n: int, layout: str, rounds: int, reps: int, clock: str) -> float:
    """Median time (s) of one control step of ``tree``'s simulator on this file's fleet."""
    env = dict(os.environ, PYTHONPATH=str(tree), OMP_NUM_THREADS="1")
    out = subprocess.run(
        [sys.executable, "-c", BASELINE_RUN, __file__, str(n), layout, str(rounds), str(reps),
         clock], check=True, capture_output=True, text=True, env=env, cwd=tree,
    )  # fmt: skip
    return float(json.loads(out.stdout.strip().splitlines()[-1])["step"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 20000, 100000])
    ap.add_argument("--layouts", nargs="+", default=["density", "area"])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--budget", type=float, default=0.4, help="s of calls per case per round")
    ap.add_argument("--clock", choices=["wall", "cpu"], default="wall",
                    help="perf_counter (wall) or process_time (this process's CPU)")  # fmt: skip
    ap.add_argument("--baseline", help="git revision whose step to time after each case")
    args = ap.parse_args()
    base = baseline_tree(args.baseline) if args.baseline else None
    global now
    now = time.process_time if args.clock == "cpu" else time.perf_counter
    params = ControlParams.for_scale(R_S, R_A, V_TOP)
    print(f"one control step, city_grid, r_s={R_S} r_a={R_A} r_d={R_D} h={H}; "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}; medians of {args.rounds} "
          f"interleaved rounds; {args.clock} clock")  # fmt: skip
    cols = list(STAGES)
    head = (f"{'layout':>7} {'N':>7} {'pairs/UAV':>9} | {'step ms':>8} {'us/UAV':>6} | "
            + " ".join(f"{c[:9]:>9}" for c in cols)
            + f" | {'law+veh':>7} {'floor ms':>8} {'law/floor':>9} | {'old/new':>7}"
            + f" | {'peak B/UAV':>10}"
            + (f" | {args.baseline + ' ms':>12} {'base/new':>8}" if base else ""))  # fmt: skip
    print(head)
    print("-" * len(head))
    per_uav: dict[tuple[str, int], float] = {}
    for layout in args.layouts:
        for n in args.sizes:
            reps = max(1, int(args.budget / max(n * 1.5e-6, 1e-4)))
            r = measure(n, layout, params, args.rounds, reps)
            per_uav[(layout, n)] = r["step"] / n
            extra = ""
            if base is not None:
                old = baseline_step(base, n, layout, args.rounds, reps, args.clock)
                extra = f" | {old * 1e3:12.2f} {old / r['step']:8.2f}"
            print(f"{layout:>7} {n:7d} {r['pairs/UAV']:9.2f} | {r['step'] * 1e3:8.2f} "
                  f"{r['step'] / n * 1e6:6.2f} | "
                  + " ".join(f"{r[c] * 1e3:9.3f}" for c in cols)
                  + f" | {r['law'] * 1e3:7.2f} {r['floor'] * 1e3:8.2f} "
                  f"{r['law'] / r['floor']:9.2f} | {r['old'] / r['step']:7.2f} | "
                  f"{r['peak B/UAV']:10.0f}" + extra, flush=True)  # fmt: skip
    for layout in args.layouts:
        sizes = [n for n in args.sizes if (layout, n) in per_uav]
        for hi in sizes[1:]:
            lo = sizes[0]
            print(f"{layout}: per-UAV step cost {hi} / {lo}: "
                  f"{per_uav[(layout, hi)] / per_uav[(layout, lo)]:.2f}x")  # fmt: skip


if __name__ == "__main__":
    main()
