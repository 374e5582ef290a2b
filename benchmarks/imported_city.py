"""1,000 random missions on an imported street graph (issue 8): completion, violations, time lost.

The pipeline a user would run, each step its own ``utm`` command in a fresh process:

1. ``python -m tests.street_files DIR`` writes the synthetic 7,403-street city (GeoJSON, 60 %
   two-way streets, with the flaws of real street data);
2. ``utm import streets DIR/streets.geojson --out DIR/city.yaml`` (two-way streets become parted
   lanes);
3. ``utm generate demand DIR/city.yaml --uavs N --seed S --poisson RATE --out DIR/demand.yaml``;
4. ``utm sim DIR/demand.yaml --out DIR/run --no-figures`` (timed: wall and CPU of the child).

It then reads the run's own accounting (metrics.json: completed, separation / tube / physical
violations, stalled and unrecovered UAVs) and the **time lost** of every completed UAV: its
completion time minus its departure minus its free-flight time (route length over its
``v_max``, or the tube's speed limit where lower). Free flight is a lower bound on flying
alone (no acceleration, no corner slowing), so the time lost is an upper bound on what the
traffic costs; it includes any wait at the vertiport for a clear start.

``--from DIR`` reuses a directory where steps 1-4 already ran (or ran by hand) and only reports.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from utm.scenario import Scenario

ROOT = Path(__file__).resolve().parent.parent


def _run(args: list[str], cwd: Path) -> tuple[float, float]:
    """Run a command; (wall s, CPU s of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(args, cwd=cwd, check=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return time.perf_counter() - t0, cpu


def _utm(*args: str) -> list[str]:
    return [sys.executable, "-c", "import sys; from utm.cli import main; sys.exit(main())", *args]


def flown(directory: Path, scenario: Scenario) -> Scenario:
    """``scenario`` with the routes the run flew (``routes.json``: detours and re-routes)."""
    from dataclasses import replace

    doc = json.loads((directory / "run" / "routes.json").read_text())
    routes = {u["name"]: tuple(u["route"]) for u in doc["uavs"]}
    uavs = tuple(replace(u, route=routes.get(u.name, u.route)) for u in scenario.uavs)
    return replace(scenario, uavs=uavs)


def report(directory: Path, scenario: Scenario) -> dict[str, float | int | str]:
    """The run's figures: the metrics' own accounting and the time lost against free flight
    (of the route flown)."""
    metrics = json.loads((directory / "run" / "metrics.json").read_text())
    tubes = scenario.airspace.tubes
    lost = []
    for uav, done in zip(scenario.uavs, metrics["completion_times_s"], strict=True):
        if done is None:
            continue
        free = sum(
            tubes[t].length / min(uav.v_max, tubes[t].max_speed or math.inf) for t in uav.route
        )
        lost.append(done - uav.departure - free)
    detours = metrics.get("detours", {})
    lost_s = np.array(lost)
    return {
        "uavs": metrics["n_uav"],
        "completed": metrics["completed"],
        "end_reason": metrics["end_reason"],
        "t_all_completed_s": metrics["t_all_completed_s"],
        "separation_violations": metrics["separation_violations"],
        "tube_violations": metrics["tube_violations"],
        "physical_separation_violations": metrics["physical_separation_violations"],
        "stalled": len(metrics["stalled_uavs"]),
        "unrecovered": len(metrics["unrecovered_uavs"]),
        "tubes": len(tubes),
        "lost_mean_s": float(lost_s.mean()) if lost else math.nan,
        "lost_median_s": float(np.median(lost_s)) if lost else math.nan,
        "lost_max_s": float(lost_s.max()) if lost else math.nan,
        "sim_wall_s": metrics["wall_s"],
        "detours": detours.get("detours", 0),
        "uavs_detoured": detours.get("uavs_detoured", 0),
    }


def junction_figures(directory: Path, scenario: Scenario) -> dict[str, float | int | str]:
    """The compiled junctions (clusters, largest, arms too short for a hold) and, for a run
    that did not complete, where its last flying UAVs are as the junction rule sees them."""
    from utm.sim.junction_rule import JunctionRule

    rule = JunctionRule.for_scenario(scenario)
    g = rule.geometry
    sizes = [len(c) for c in g.cluster_nodes]
    out: dict[str, float | int | str] = {
        "clusters": g.n_clusters,
        "largest_cluster_nodes": max(sizes, default=0),
        "most_arms": int(g.cluster_n_arms.max()) if g.n_clusters else 0,
        "arms_too_short_to_hold": sum("shorter than" in w.message for w in g.warnings),
    }
    z = np.load(directory / "run" / "trajectories.npz")
    flying = np.flatnonzero(z["status"][-1] == 1)
    if flying.size == 0:
        return out
    xi, leg = z["xi"][-1][flying], z["leg"][-1][flying].astype(np.int64)
    w = rule.walls(float(z["t"][-1]), flying, leg, xi)
    k = np.minimum(leg, rule.leg_arm.shape[1] - 1)
    interior = rule.leg_interior[flying, k] >= 0
    on_exit = rule.leg_on_exit[flying, k] >= 0
    out["end_holding"] = int(w.hold.sum())
    out["end_candidates_going"] = int((w.candidate & ~w.hold).sum())
    out["end_committed"] = int(w.committed.sum())
    out["end_interior"] = int(interior.sum())
    rest = ~(w.candidate | w.committed | interior)
    out["end_queued_on_exits"] = int((rest & on_exit).sum())
    out["end_elsewhere"] = int((rest & ~on_exit).sum())
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", type=Path, default=Path("imported_city"), help="work directory")
    ap.add_argument("--from", dest="reuse", type=Path, help="report on a finished directory")
    ap.add_argument("--uavs", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--poisson", type=float, default=1.0, help="departures per second")
    ap.add_argument("--half-width", type=float, default=8.0, help="utm import's --half-width")
    args = ap.parse_args()
    directory = args.reuse or args.dir
    if args.reuse is None:
        directory.mkdir(parents=True, exist_ok=True)
        d = directory.resolve()
        _run([sys.executable, "-m", "tests.street_files", str(d)], ROOT)
        streets = str(d / "streets.geojson")
        _run(_utm("import", "streets", streets, "--out", str(d / "city.yaml"),
                  "--half-width", str(args.half_width)), d)  # fmt: skip
        _run(
            _utm("generate", "demand", str(d / "city.yaml"), "--uavs", str(args.uavs),
                 "--seed", str(args.seed), "--poisson", str(args.poisson),
                 "--out", str(d / "demand.yaml")),
            d,
        )  # fmt: skip
        wall, cpu = _run(_utm("sim", str(d / "demand.yaml"), "--out", str(d / "run"),
                              "--no-figures"), d)  # fmt: skip
        print(f"utm sim: {wall:.0f} s wall, {cpu:.0f} s CPU; load average {os.getloadavg()}")
    from utm.scenario import load_scenario

    scenario = flown(directory, load_scenario(directory / "demand.yaml"))  # routes: minutes
    figures = {**report(directory, scenario), **junction_figures(directory, scenario)}
    for key, value in figures.items():
        print(f"{key}: {value:.1f}" if isinstance(value, float) else f"{key}: {value}")


if __name__ == "__main__":
    main()
