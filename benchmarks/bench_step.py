"""Time the simulator's control step at 40, 1,000 and 10,000 flying UAVs over a city.

The step is what ``utm.sim`` runs for the flying UAVs every control period: neighbour search
(k-d tree on filtered positions within r_a + r_s, limited to positions within r_d), the law
(``utm.control.fleet_commands`` with the discrete-time remedy) and the exact vehicle step.
Beside it, measured in the same run on the same states, a plain all-pairs NumPy version of
the same step: the neighbour search done on the full N x N distance table, the same law and
vehicle step. The all-pairs version is skipped where its tables would exceed ``--max-gb``.

UAVs are spread uniformly over the bands of ``airspaces/city_grid.yaml`` (each flying the
tube it is in, at a random fraction of its v_max along it), with r_s = 2 m, r_a = 5 m,
v_max 8 to 15 m/s, l = 5 1/s, h = 0.05 s: a dense city (10,000 UAVs leave about 58 m^2 each).

Run (one core)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_step.py
"""

from __future__ import annotations

import argparse
import os
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from utm.airspace import load_airspace
from utm.control import ControlParams, fleet_commands
from utm.control.vehicle import step as vehicle_step
from utm.sim.neighbours import neighbour_pairs
from utm.sim.step import control_step

ROOT = Path(__file__).resolve().parent.parent
H = 0.05
R_S, R_A, L_GAIN, V_TOP = 2.0, 5.0, 5.0, 15.0

State = tuple[np.ndarray, ...]


def fleet(n: int, seed: int = 0) -> State:
    """``n`` flying UAVs over the city: p, v, l, v_max, p_t1, p_t2, r_t."""
    a = load_airspace(ROOT / "airspaces" / "city_grid.yaml")
    tubes = list(a.tubes.values())
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, len(tubes), n)
    start = np.array([t.start for t in tubes])[pick]
    d = np.array([t.direction for t in tubes])[pick]
    nrm = np.array([t.normal for t in tubes])[pick]
    length = np.array([t.length for t in tubes])[pick]
    r_t = np.array([t.half_width for t in tubes])[pick]
    x = rng.uniform(0, length)
    y = rng.uniform(-0.8, 0.8, n) * (r_t - R_S)
    p = start + x[:, None] * d + y[:, None] * nrm
    v_max = rng.uniform(8.0, V_TOP, n)
    v = rng.uniform(0.0, 1.0, n)[:, None] * v_max[:, None] * d
    gain = np.full(n, L_GAIN)
    ends = np.array([t.end for t in tubes])[pick]
    return p, v, gain, v_max, start, ends, r_t


def all_pairs_step(
    p: np.ndarray, v: np.ndarray, gain: np.ndarray, v_max: np.ndarray,
    p_t1: np.ndarray, p_t2: np.ndarray, r_t: np.ndarray,
    params: ControlParams, r_d: float, h: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """The same step with the neighbour search on the full N x N distance tables."""
    xi = p + v / gain[:, None]
    dxi = np.hypot(xi[:, None, 0] - xi[None, :, 0], xi[:, None, 1] - xi[None, :, 1])
    dp = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1])
    near = (dxi <= params.r_a + params.r_s) & (dp <= r_d)
    np.fill_diagonal(near, False)
    pair_i, pair_j = np.nonzero(near)
    v_c, area = fleet_commands(xi, v_max, p_t1, p_t2, r_t, pair_i, xi[pair_j], params, period=h)
    p_new, v_new = vehicle_step(p, v, v_c, gain, h)
    return p_new, v_new, area


def time_steps(step: Callable[..., tuple[np.ndarray, ...]], state: State, params: ControlParams,
               r_d: float, budget_s: float) -> tuple[float, float]:  # fmt: skip
    """Median and minimum wall time of one step (s), stepping the fleet forward.

    On a shared machine the median carries other processes' load; the minimum is the best
    estimate of the step's own cost.
    """
    p, v, gain, v_max, p1, p2, r_t = state
    times = []
    t_end = time.perf_counter() + budget_s
    while len(times) < 5 or (time.perf_counter() < t_end and len(times) < 200):
        t0 = time.perf_counter()
        p, v, _ = step(p, v, gain, v_max, p1, p2, r_t, params, r_d, H)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), float(np.min(times))


def peak_bytes(step: Callable[..., tuple[np.ndarray, ...]], state: State, params: ControlParams,
               r_d: float) -> int:  # fmt: skip
    """Peak memory allocated during one step (tracemalloc; NumPy reports its buffers)."""
    p, v, gain, v_max, p1, p2, r_t = state
    tracemalloc.start()
    tracemalloc.reset_peak()
    step(p, v, gain, v_max, p1, p2, r_t, params, r_d, H)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return int(peak)


def _search_only(
    p: np.ndarray, v: np.ndarray, gain: np.ndarray, *_: object
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Only the neighbour search of the step (its share of the time); the state stays."""
    xi = p + v / gain[:, None]
    pair_i, _ = neighbour_pairs(xi, p, R_A + R_S, R_S + R_A + 2 * V_TOP / L_GAIN)
    return p, v, pair_i


def main() -> None:
    """Run the benchmark and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[40, 1000, 10000])
    ap.add_argument("--budget", type=float, default=3.0, help="seconds of timing per case")
    ap.add_argument("--max-gb", type=float, default=2.0, help="skip all-pairs above this")
    args = ap.parse_args()
    params = ControlParams.for_scale(R_S, R_A, V_TOP)
    r_d = R_S + R_A + 2 * V_TOP / L_GAIN
    print(f"control step, city_grid, r_s={R_S} r_a={R_A} r_d={r_d} h={H}; one core")
    head = (f"{'N':>6} {'nbrs/UAV':>8} | {'kd ms/step':>10} {'best ms':>7} {'search ms':>9} "
            f"{'us/UAV':>7} "
            f"{'peak MB':>8} | "
            f"{'all-pairs ms':>12} {'us/UAV':>7} {'peak MB':>8} | {'speed-up':>8}")  # fmt: skip
    print(head)
    print("-" * len(head))
    for n in args.sizes:
        state = fleet(n)
        xi = state[0] + state[1] / state[2][:, None]
        nbrs = len(neighbour_pairs(xi, state[0], R_A + R_S, r_d)[0]) / n
        kd_med, kd_best = time_steps(control_step, state, params, r_d, args.budget)
        nb_med, _ = time_steps(_search_only, state, params, r_d, args.budget / 3)
        kd_peak = peak_bytes(control_step, state, params, r_d)
        # Three float64 and two bool N x N tables live at once in the all-pairs search.
        dense_gb = n * n * (3 * 8 + 2) / 1e9
        if dense_gb <= args.max_gb:
            ref = control_step(*state, params, r_d, H)
            alt = all_pairs_step(*state, params, r_d, H)
            assert np.allclose(ref[0], alt[0], atol=1e-9), "all-pairs step disagrees"
            ap_med, _ = time_steps(all_pairs_step, state, params, r_d, args.budget)
            ap_peak = peak_bytes(all_pairs_step, state, params, r_d)
            right = (f"{ap_med * 1e3:12.2f} {ap_med / n * 1e6:7.2f} {ap_peak / 1e6:8.1f} | "
                     f"{ap_med / kd_med:7.1f}x")  # fmt: skip
        else:
            right = f"{'skipped: ~' + format(dense_gb, '.1f') + ' GB of tables':>30} | {'':>8}"
        print(f"{n:6d} {nbrs:8.2f} | {kd_med * 1e3:10.2f} {kd_best * 1e3:7.2f} {nb_med * 1e3:9.2f} "
              f"{kd_med / n * 1e6:7.2f} "
              f"{kd_peak / 1e6:8.1f} | {right}")  # fmt: skip


if __name__ == "__main__":
    main()
