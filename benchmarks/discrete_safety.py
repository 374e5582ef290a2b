"""Discrete-time safety of the law on the paper's 40-UAV scenario (specification §6, §7).

Runs the general controller all-pairs (no spatial index: this is the reference loop) with the
exact vehicle step, at h = 0.05 s with and without the remedy and at h = 0.01 s without, and
prints, after recovery, the minimum filtered separation and tube-edge distance, and the time at
which every UAV has passed.

"After recovery" starts at the first instant at which every initial conflict is resolved: every
pair of flying UAVs more than 2 r_s apart and every UAV in the tube or its extension less than
r_t - r_s off the centreline. The tube-edge distance r_t - e is taken over UAVs in the tube
(0 < x <= L). In the extension it is taken only once the UAV has come inside r_t - r_s since
entering the band: the paper's LR2T helper tube brings every UAV from a Ready area into the
extension at e = r_t, a tube-edge conflict by design that the law then resolves (Remark 4).

Usage: ``python benchmarks/discrete_safety.py [--seed 7] [--t-max 600]``

``--paper-table`` instead flies ``scenarios/paper_40_uavs.yaml`` (or ``--scenario``) with the
simulator itself (``utm.sim.simulate``, the accounting of ``metrics.json``), with the remedied
law and the law as printed at h = 0.05 s and h = 0.01 s, and prints README's table of the
paper's 40-UAV results beside ours: ``python benchmarks/discrete_safety.py --paper-table``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

from utm.control import ControlParams, arrived, fleet_commands
from utm.control.geometry import to_tube_frame
from utm.control.vehicle import step
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.step import Law

PAPER_40 = Path(__file__).resolve().parent.parent / "scenarios" / "paper_40_uavs.yaml"
TABLE_CASES: tuple[tuple[float, Law], ...] = (
    (0.05, "remedied"),
    (0.05, "printed"),
    (0.01, "remedied"),
    (0.01, "printed"),
)

P_T1 = np.array([0.0, 0.0])
P_T2 = np.array([500.0, 0.0])
R_T = 150.0
R_D = 80.0
L_GAIN = 5.0


def paper_params() -> ControlParams:
    """Section VI-A: r_s = 20, r_a = 30 m, eps = 1e-6, k = 1, r_b = r_a, r_sr = r_rt = 1e4."""
    return ControlParams(
        r_s=20.0, r_a=30.0, k1=1.0, k2=1.0, k3=1.0, eps_m=1e-6, eps_t=1e-6, eps_s=1e-6,
        r_b=30.0, r_sr=1e4, r_rt=1e4, eps_0=1.0,
    )  # fmt: skip


def initial_positions(seed: int, params: ControlParams) -> np.ndarray:
    """UAVs 1-3 as in Section VI-A; the other 37 drawn "everywhere" around the tube.

    Drawn uniformly in x in [-600, 480], y in [-450, 450] m, rejected when closer than 2 r_s to
    another UAV, in the conflict bands beside the tube edge (r_t - r_s < |y| < r_t + r_s,
    which would be extra initial conflicts) or already past the finishing line in the band.
    """
    rng = np.random.default_rng(seed)
    p = [np.array([0.0, 149.9]), np.array([-500.0, -0.1]), np.array([-500.0, 0.1])]
    while len(p) < 40:
        q = np.array([rng.uniform(-600.0, 480.0), rng.uniform(-450.0, 450.0)])
        near_edge = R_T - params.r_s - 1.0 < abs(q[1]) < R_T + params.r_s + 1.0
        if near_edge or min(np.linalg.norm(q - o) for o in p) <= 2 * params.r_s:
            continue
        p.append(q)
    return np.array(p)


def run(seed: int, h: float, remedy: bool, t_max: float) -> dict[str, float]:
    params = paper_params()
    p = initial_positions(seed, params)
    n = len(p)
    v = np.zeros_like(p)
    v_max = 5.0 + np.arange(1, n + 1) / 4.0
    flying = np.ones(n, dtype=bool)
    band_ok = np.zeros(n, dtype=bool)  # inside r_t - r_s since entering the band
    t, t_rec, t_done = 0.0, float("nan"), float("nan")
    sep_after = edge_tube_after = edge_band_after = np.inf
    sep_min = edge_min = np.inf
    wall = time.perf_counter()
    while t < t_max and flying.any():
        idx = np.flatnonzero(flying)
        xi = p[idx] + v[idx] / L_GAIN
        diff = xi[:, None, :] - xi[None, :, :]
        dist = np.linalg.norm(diff, axis=-1)
        pdist = np.linalg.norm(p[idx][:, None, :] - p[idx][None, :, :], axis=-1)
        np.fill_diagonal(dist, np.inf)
        q = to_tube_frame(xi, P_T1, P_T2)
        e = np.abs(q[:, 1])
        in_band = e <= R_T
        in_tube = in_band & (q[:, 0] > 0) & (q[:, 0] <= 500.0)
        band_ok[idx] = in_band & (band_ok[idx] | (e < R_T - params.r_s))
        sep = dist.min() if len(idx) > 1 else np.inf
        edges = R_T - e[in_band]
        sep_min = min(sep_min, sep)
        edge_min = min(edge_min, edges.min(initial=np.inf))
        if np.isnan(t_rec) and sep > 2 * params.r_s and np.all(e[in_band] < R_T - params.r_s):
            t_rec = t
        if not np.isnan(t_rec):
            sep_after = min(sep_after, sep)
            edge_tube_after = min(edge_tube_after, (R_T - e[in_tube]).min(initial=np.inf))
            ok = band_ok[idx]
            edge_band_after = min(edge_band_after, (R_T - e[ok]).min(initial=np.inf))
        # Neighbours: within r_a + r_s (filtered) and detected (positions within r_d).
        pi, pj = np.nonzero((dist <= params.r_a + params.r_s) & (pdist <= R_D))
        v_c, _ = fleet_commands(
            xi, v_max[idx], P_T1, P_T2, np.full(len(idx), R_T), pi, xi[pj], params,
            period=h if remedy else None,
        )  # fmt: skip
        p[idx], v[idx] = step(p[idx], v[idx], v_c, L_GAIN, h)
        t += h
        done = arrived(p[idx], P_T1, P_T2, R_T, params.eps_0)
        flying[idx[done]] = False
        if not flying.any():
            t_done = t
    return {
        "t_recovered_s": t_rec,
        "min_sep_m": sep_min,
        "min_sep_after_m": sep_after,
        "min_edge_m": edge_min,
        "min_edge_tube_after_m": edge_tube_after,
        "min_edge_band_after_m": edge_band_after,
        "t_all_passed_s": t_done,
        "left_flying": float(flying.sum()),
        "wall_s": time.perf_counter() - wall,
    }


def _metres(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.2f} m"


def paper_table(scenario: Path, seed: int | None) -> str:
    """README's table: the paper's 40-UAV claims beside ``utm sim`` with both laws, both h.

    Parameters
    ----------
    scenario : Path
        The 40-UAV scenario file.
    seed : int or None
        Seed of its drawn starts (None: the file's).

    Returns
    -------
    str
        A Markdown table.
    """
    runs: list[dict[str, Any]] = []
    for h, law in TABLE_CASES:
        sc = load_scenario(scenario, seed=seed).with_overrides(period=h)
        runs.append(simulate(sc, law=law).metrics)
    r_s = runs[0]["safety_radius_m"]
    phys = runs[0]["physical_separation_bound_m"]

    def done(m: dict[str, Any]) -> str:
        when = m["t_all_completed_s"]
        text = f"{m['completed']}/{m['n_uav']}"
        return text + (f" at {when:.2f} s" if when is not None else f" ({m['end_reason']})")

    rows: list[tuple[str, str, Any]] = [
        ("completed", "all pass at about 239 s", done),
        (
            f"min filtered separation after recovery (bound 2 r_s = {2 * r_s:g} m)",
            f"always > {2 * r_s:g} m",
            lambda m: _metres(m["min_filtered_separation_after_recovery_m"]),
        ),
        ("separation violations", "none", lambda m: str(m["separation_violations"])),
        (
            "min physical separation after recovery (bound per pair 2 r_s - r_v,i - r_v,j, "
            f"at least {phys:.2f} m)",
            "> 2 r_s - r_v,i - r_v,j (Proposition 1)",
            lambda m: _metres(m["min_separation_after_recovery_m"]),
        ),
        (
            "physical separation violations",
            "none",
            lambda m: str(m["physical_separation_violations"]),
        ),
        (
            f"min tube-edge distance after recovery (bound r_s = {r_s:g} m)",
            f"always > {r_s:g} m",
            lambda m: _metres(m["min_tube_edge_distance_after_recovery_m"]),
        ),
        ("tube violations", "none", lambda m: str(m["tube_violations"])),
        ("unrecovered UAVs", "none", lambda m: str(len(m["unrecovered_uavs"]))),
    ]
    heads = [f"{law}, h = {h:g} s" for h, law in TABLE_CASES]
    lines = [
        "| | paper (continuous time) | " + " | ".join(heads) + " |",
        "|---|---|" + "---|" * len(heads),
    ]
    for label, paper, cell in rows:
        lines.append(f"| {label} | {paper} | " + " | ".join(cell(m) for m in runs) + " |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--seed",
        type=int,
        default=None,
        help="seed of the drawn starts (default 7; --paper-table: the file's)",
    )
    parser.add_argument("--t-max", type=float, default=600.0, help="time limit (s)")
    parser.add_argument(
        "--paper-table", action="store_true", help="README's table, from utm.sim (see above)"
    )
    parser.add_argument("--scenario", type=Path, default=PAPER_40, help="for --paper-table")
    args = parser.parse_args()
    if args.paper_table:
        print(paper_table(args.scenario, args.seed))
        return
    if args.seed is None:
        args.seed = 7
    print(f"paper 40-UAV scenario, seed {args.seed}; bound 2 r_s = 40 m, r_s = 20 m")
    header = (
        f"{'case':<22}{'t_rec':>7}{'sep_after':>11}{'edge_tube':>11}{'edge_band':>11}"
        f"{'t_passed':>10}{'left':>6}{'wall':>7}"
    )
    print(header)
    for label, h, remedy in (
        ("h=0.05 s, remedy", 0.05, True),
        ("h=0.05 s, no remedy", 0.05, False),
        ("h=0.01 s, no remedy", 0.01, False),
    ):
        r = run(args.seed, h, remedy, args.t_max)
        print(
            f"{label:<22}{r['t_recovered_s']:>7.2f}{r['min_sep_after_m']:>11.4f}"
            f"{r['min_edge_tube_after_m']:>11.4f}{r['min_edge_band_after_m']:>11.4f}"
            f"{r['t_all_passed_s']:>10.2f}{r['left_flying']:>6.0f}{r['wall_s']:>7.1f}"
        )
    print(
        "columns: t_rec = recovery instant (s); sep_after = min filtered separation after it (m);"
        "\nedge_tube / edge_band = min r_t - e after it in the tube / in the band after entry (m);"
        "\nt_passed = time all 40 passed (s); left = UAVs still flying at the limit; wall (s)"
    )


if __name__ == "__main__":
    main()
