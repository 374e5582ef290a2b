"""Throughput versus demand: shortest paths against capacity-aware routing, and where each
network saturates.

Networks (each built with the code behind the CLI commands printed at the start):

- **grid**: ``utm generate grid --rows 5 --cols 5 --spacing 200 --half-width 20`` (one-way
  streets alternating in direction, 9 vertiports), demand ``utm generate demand grid.yaml
  --poisson RATE --uavs RATE*WINDOW --seed S`` (r_s 2 m, r_a 5 m, v_max 10 m/s);
- **city** (``--networks city``): ``utm generate city --seed 1 --size 1000`` and the same demand;
- **gallery**: each junction of ``airspaces/junctions/`` with the streams of its
  ``scenarios/junctions/`` file (each stream's origin and destination, its r_s, r_a and
  vehicle), missions drawn uniformly over the streams with Poisson departures at RATE.

Each demand level is flown by ``utm.sim.simulate`` as ``utm sim`` does (remedied law, junction
rule) once per routing (``--routings``), side by side: ``shortest`` (the file's shortest
paths), ``capacity`` (``utm sim --routing capacity``, ``utm.routing.replan.replan_capacity``),
``reroute`` (``utm sim --routing capacity --reroute``: also re-routed in flight,
``utm.routing.inflight``), ``reroute-delay`` (the same with the observed delays,
``ReroutePolicy(observed_delay=True)``) and ``shortest-reroute`` (``utm sim --reroute``). The
gallery flies shortest and capacity only. Where capacity-aware routing plans the very same
routes (a gallery junction has one way per stream), the run is flown once and says so.

Per run: missions completed; **completions per hour** = completed / (last completion - first
departure); the **free-flow** rate, the same with every mission arriving at departure + its
free-flight time on its shortest path at v_max; **trip** = completion - departure (the wait
for a clear start included) and **delay** = trip - free-flight time of the shortest path (so a
detour counts as delay), mean and p95; violations (separation, tube, physical separation) and
stalled UAVs from metrics.json. A network's **saturation point** is the lowest demand at which
a demand step adds less than half the completions per hour it adds in free flow
(more demand buys delay, not completions), or a mission is left unfinished.

Run (7 min at load 3-5, 22 min at load 10-16 on 2 shared cores; load average printed)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/throughput_study.py
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/throughput_study.py --networks grid \\
        --rates 2 8 --window 60          # a quick look
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/throughput_study.py --networks grid \\
        --rates 24 --routings shortest capacity reroute reroute-delay shortest-reroute

Writes ``--out`` (default docs/figures/throughput/): ``throughput.json`` (every run),
``throughput.md`` (the tables) and ``throughput.png`` (completions per hour and mean delay
against demand).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from utm.airspace import load_airspace  # noqa: E402
from utm.generate import city_airspace, grid_airspace  # noqa: E402
from utm.generate.demand import DemandParams, demand_document  # noqa: E402
from utm.generate.output import write_generated_airspace  # noqa: E402
from utm.routing import route  # noqa: E402
from utm.routing.inflight import ReroutePolicy  # noqa: E402
from utm.routing.replan import replan_capacity  # noqa: E402
from utm.scenario import Scenario, load_scenario  # noqa: E402
from utm.sim import simulate  # noqa: E402

MARGINAL = 0.5
"""Saturated where a demand step adds less than this share of the completions it would add in
free flow."""
GRID_RATES = (2.0, 4.0, 8.0, 12.0, 16.0, 24.0)
GALLERY_RATES = (0.5, 1.0, 2.0, 4.0)
GALLERY = ("acute_merge", "five_arm", "plus", "t_head_on", "two_close", "u_turn", "y_merge")
ROUTINGS: dict[str, tuple[bool, ReroutePolicy | None]] = {
    # name: (capacity-aware plan before departure, in-flight re-routing policy)
    "shortest": (False, None),
    "capacity": (True, None),
    "reroute": (True, ReroutePolicy()),  # utm sim --routing capacity --reroute
    "reroute-delay": (True, ReroutePolicy(observed_delay=True)),
    "shortest-reroute": (False, ReroutePolicy()),  # utm sim --reroute
}
LABELS = {
    "shortest": "shortest paths",
    "capacity": "capacity-aware",
    "reroute": "capacity-aware + re-routing in flight",
    "reroute-delay": "capacity-aware + re-routing, observed delays",
    "shortest-reroute": "shortest + re-routing in flight",
}


@dataclass(frozen=True)
class Network:
    """A network and how to make a scenario of ``n`` missions at ``rate`` per s on it."""

    name: str
    kind: str  # "generated" or "gallery"
    rates: tuple[float, ...]
    airspace_file: Path
    command: str


def load_average() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def generated_networks(
    work: Path, which: Sequence[str], rates: Sequence[float] | None
) -> list[Network]:
    nets = []
    if "grid" in which:
        path = work / "grid.yaml"
        write_generated_airspace(grid_airspace(5, 5, 200.0, 20.0, name="grid"), path)
        cmd = "utm generate grid --rows 5 --cols 5 --spacing 200 --half-width 20 --out grid.yaml"
        nets.append(Network("grid", "generated", tuple(rates or GRID_RATES), path, cmd))
    if "city" in which:
        path = work / "city.yaml"
        a, _report = city_airspace(1, 1000.0, name="city")
        write_generated_airspace(a, path)
        cmd = "utm generate city --seed 1 --size 1000 --out city.yaml"
        nets.append(Network("city", "generated", tuple(rates or GRID_RATES), path, cmd))
    return nets


def generated_scenario(net: Network, work: Path, rate: float, n: int, seed: int) -> Path:
    out = work / f"{net.name}_{rate:g}_{seed}.yaml"
    params = DemandParams(uavs=n, seed=seed, poisson_rate=rate)
    doc = demand_document(load_airspace(net.airspace_file), net.airspace_file, out, params)
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def gallery_scenario(name: str, work: Path, rate: float, n: int, seed: int) -> Path:
    """The junction's own streams (origin, destination) with ``n`` Poisson departures."""
    source = load_scenario(ROOT / "scenarios" / "junctions" / f"{name}.yaml")
    a = source.airspace
    streams = sorted(
        {(a.tube(u.route[0]).from_node, a.tube(u.route[-1]).to_node) for u in source.uavs}
    )
    rng = np.random.default_rng(seed)
    times = np.cumsum(rng.exponential(1.0 / rate, size=n))
    picks = rng.integers(len(streams), size=n)
    v_max = max(u.v_max for u in source.uavs)
    longest = max(sum(t.length for t in route(a, o, d)) / v_max for o, d in streams)
    p = source.params
    doc: dict[str, Any] = {
        "name": f"{name}_{rate:g}",
        "airspace": str((ROOT / "airspaces" / "junctions" / f"{name}.yaml").resolve()),
        "seed": seed,
        "time_limit": math.ceil(float(times[-1]) + 3 * longest + 60),
        "control": {"r_s": p.r_s, "r_a": p.r_a},
        "vehicle": {"l": source.uavs[0].l, "v_max": v_max},
        "uavs": [
            {
                "name": f"uav{k + 1}",
                "start": [a.nodes[streams[s][0]].x, a.nodes[streams[s][0]].y],
                "route": {"origin": streams[s][0], "destination": streams[s][1]},
                "departure": round(float(t), 3),
            }
            for k, (s, t) in enumerate(zip(picks, times, strict=True))
        ],
    }
    out = work / f"{name}_{rate:g}_{seed}.yaml"
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def free_flight(sc: Scenario) -> np.ndarray:
    """Each mission's free-flight time on its shortest path at its v_max, s."""
    a = sc.airspace
    cache: dict[tuple[str, str], list[Any]] = {}
    out = []
    for u in sc.uavs:
        od = u.od or (a.tube(u.route[0]).from_node, a.tube(u.route[-1]).to_node)
        if od not in cache:
            cache[od] = route(a, *od)
        v = u.v_max
        out.append(sum(t.length / min(v, t.max_speed or math.inf) for t in cache[od]))
    return np.asarray(out, dtype=float)


def fly(sc: Scenario, free: np.ndarray, reroute: ReroutePolicy | None = None) -> dict[str, Any]:
    started = time.perf_counter()
    m = simulate(sc, reroute=reroute).metrics
    rerouting = m.get("rerouting")
    wall = time.perf_counter() - started
    done = np.array([math.nan if c is None else c for c in m["completion_times_s"]], dtype=float)
    dep = np.array([u.departure for u in sc.uavs], dtype=float)
    ok = ~np.isnan(done)
    trip, delay = done - dep, done - dep - free
    first = float(dep.min())
    served = float(ok.sum()) * 3600.0 / (float(np.nanmax(done)) - first) if ok.any() else 0.0
    free_served = len(dep) * 3600.0 / (float((dep + free).max()) - first)
    return {
        "completed": int(ok.sum()),
        "end_reason": m["end_reason"],
        "last_completion_s": float(np.nanmax(done)) if ok.any() else None,
        "completions_per_h": served,
        "free_flow_per_h": free_served,
        "efficiency": served / free_served,
        "mean_trip_s": float(np.nanmean(trip)) if ok.any() else None,
        "p95_trip_s": float(np.nanpercentile(trip, 95)) if ok.any() else None,
        "mean_delay_s": float(np.nanmean(delay)) if ok.any() else None,
        "p95_delay_s": float(np.nanpercentile(delay, 95)) if ok.any() else None,
        "mean_free_s": float(free.mean()),
        "separation_violations": m["separation_violations"],
        "tube_violations": m["tube_violations"],
        "physical_separation_violations": m["physical_separation_violations"],
        "stalled": len(m["stalled_uavs"])
        if isinstance(m["stalled_uavs"], list)
        else m["stalled_uavs"],
        "reroutes": 0 if rerouting is None else rerouting["reroutes"],
        "uavs_rerouted": 0 if rerouting is None else rerouting["uavs_rerouted"],
        "wall_s": wall,
    }


def run_level(
    network: str, path: Path, rate: float, seed: int, routings: Sequence[str]
) -> list[dict[str, Any]]:
    sc = load_scenario(path)
    free = free_flight(sc)
    rows: list[dict[str, Any]] = []
    planned = replan_capacity(sc) if any(ROUTINGS[r][0] for r in routings) else None
    changed = (
        0
        if planned is None
        else sum(a.route != b.route for a, b in zip(sc.uavs, planned.uavs, strict=True))
    )
    for routing in routings:
        base = {
            "network": network,
            "rate_per_s": rate,
            "demand_per_h": rate * 3600.0,
            "n": sc.n_uav,
            "seed": seed,
            "routing": routing,
            "routes_changed": changed,
        }
        if routing == "capacity" and changed == 0 and rows and rows[0]["routing"] == "shortest":
            rows.append({**base, **rows[0], **base, "same_routes_as": "shortest"})
            continue
        capacity, reroute = ROUTINGS[routing]
        flown = planned if capacity else sc
        assert flown is not None
        row = {**base, **fly(flown, free, reroute)}
        rows.append(row)
        print(
            f"  {network:12s} {rate:5g}/s n={sc.n_uav:5d} {routing:8s} "
            f"{row['completed']}/{sc.n_uav} {row['completions_per_h']:7.0f}/h "
            f"(free {row['free_flow_per_h']:6.0f}/h) trip {_s(row['mean_trip_s'])} s "
            f"delay mean {_s(row['mean_delay_s'])} p95 {_s(row['p95_delay_s'])} s "
            f"{row['end_reason']} re-routes {row['reroutes']} "
            f"viol {row['separation_violations']}/{row['tube_violations']}/"
            f"{row['physical_separation_violations']} changed {changed} "
            f"wall {row['wall_s']:.0f} s load {load_average()}",
            flush=True,
        )
    return rows


def _s(x: float | None) -> str:
    return "-" if x is None else f"{x:.1f}"


def saturation(rows: list[dict[str, Any]], network: str, routing: str) -> float | None:
    """The lowest demand (per h) at which the network stops keeping up: a mission left
    unfinished, or the completions per hour gained from the level below are less than
    ``MARGINAL`` of the free-flow rate gained (extra demand buys delay, not completions)."""
    rs = sorted(
        (r for r in rows if r["network"] == network and r["routing"] == routing),
        key=lambda r: r["rate_per_s"],
    )
    for below, r in zip([None, *rs], rs, strict=False):
        if r["completed"] < r["n"]:
            return float(r["demand_per_h"])
        if below is not None:
            gained = r["completions_per_h"] - below["completions_per_h"]
            if gained < MARGINAL * (r["free_flow_per_h"] - below["free_flow_per_h"]):
                return float(r["demand_per_h"])
    return None


def tables(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| network | demand /h | missions | routing | completed | completions /h | free-flow /h "
        "| mean trip s | mean delay s | p95 delay s | violations | routes changed | re-routes |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        same = " (same routes)" if r.get("same_routes_as") else ""
        viol = (
            r["separation_violations"] + r["tube_violations"] + r["physical_separation_violations"]
        )
        lines.append(
            f"| {r['network']} | {r['demand_per_h']:,.0f} | {r['n']} | {r['routing']}{same} | "
            f"{r['completed']} ({r['end_reason']}) | {r['completions_per_h']:,.0f} | "
            f"{r['free_flow_per_h']:,.0f} | "
            f"{_s(r['mean_trip_s'])} | {_s(r['mean_delay_s'])} | {_s(r['p95_delay_s'])} | {viol} | "
            f"{r['routes_changed']} | {r.get('reroutes', 0)} |"
        )
    routings = list(dict.fromkeys(r["routing"] for r in rows))
    lines += [
        "",
        "| network | " + " | ".join(f"saturation point, {x} (demand /h)" for x in routings) + " |",
        "|---|" + "---|" * len(routings),
    ]
    for net in dict.fromkeys(r["network"] for r in rows):
        cells = []
        for routing in routings:
            flown = [r for r in rows if r["network"] == net and r["routing"] == routing]
            if len(flown) < 2:  # one demand level says nothing of where a network saturates
                cells.append("one level" if flown else "-")
                continue
            s = saturation(rows, net, routing)
            top = max(r["demand_per_h"] for r in flown)
            cells.append(f"{s:,.0f}" if s is not None else f"> {top:,.0f}")
        lines.append(f"| {net} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def figure(rows: list[dict[str, Any]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    generated = [n for n in dict.fromkeys(r["network"] for r in rows) if n in ("grid", "city")]
    gallery = [n for n in dict.fromkeys(r["network"] for r in rows) if n not in generated]
    ncols = len(generated) + (1 if gallery else 0)
    fig, axes = plt.subplots(2, ncols, figsize=(5.2 * ncols, 8), squeeze=False)
    for c, net in enumerate(generated):
        present = dict.fromkeys(r["routing"] for r in rows if r["network"] == net)
        for k, routing in enumerate(present):
            marker, colour, label = "osD^v"[k % 5], f"C{k}", LABELS.get(routing, routing)
            rs = sorted(
                (r for r in rows if r["network"] == net and r["routing"] == routing),
                key=lambda r: r["rate_per_s"],
            )
            x = [r["demand_per_h"] for r in rs]
            axes[0][c].plot(x, [r["completions_per_h"] for r in rs], marker + "-", color=colour,
                            label=label)  # fmt: skip
            axes[1][c].plot(x, [r["mean_delay_s"] for r in rs], marker + "-", color=colour,
                            label=f"{label}, mean")  # fmt: skip
            axes[1][c].plot(x, [r["p95_delay_s"] for r in rs], marker + ":", color=colour,
                            alpha=0.6, label=f"{label}, p95")  # fmt: skip
            if routing == "shortest":
                free = [r["free_flow_per_h"] for r in rs]
                axes[0][c].plot(x, free, "k--", lw=1, label="free flow")
        axes[0][c].set_title(f"{net}: completions per hour")
        axes[1][c].set_title(f"{net}: delay against free flow")
    if gallery:
        c = ncols - 1
        for net in gallery:
            rs = sorted(
                (r for r in rows if r["network"] == net and r["routing"] == "shortest"),
                key=lambda r: r["rate_per_s"],
            )
            x = [r["demand_per_h"] for r in rs]
            line = axes[0][c].plot(x, [r["completions_per_h"] for r in rs], "o-", label=net)[0]
            axes[0][c].plot(
                x, [r["free_flow_per_h"] for r in rs], "--", color=line.get_color(), lw=0.8
            )
            axes[1][c].plot(
                x, [r["mean_delay_s"] for r in rs], "o-", color=line.get_color(), label=net
            )
        axes[0][c].set_title("junction gallery: completions per hour\n(dashed: free flow)")
        axes[1][c].set_title("junction gallery: mean delay (completed missions)")
    for ax in axes[0]:
        ax.set_xlabel("demand (missions per hour)")
        ax.set_ylabel("completions per hour")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("demand (missions per hour)")
        ax.set_ylabel("delay (s)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--networks", nargs="+", default=["grid", "gallery"], choices=["grid", "city", "gallery"]
    )
    ap.add_argument(
        "--rates", nargs="+", type=float, help="departures per s (default: per network)"
    )
    ap.add_argument("--gallery-rates", nargs="+", type=float, default=list(GALLERY_RATES))
    ap.add_argument(
        "--window", type=float, default=90.0, help="departure window, s (missions = rate x window)"
    )
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--routings",
        nargs="+",
        default=["shortest", "capacity"],
        choices=list(ROUTINGS),
        help="shortest, capacity (utm sim --routing capacity), reroute (... --reroute), "
        "reroute-delay (re-routing with observed delays), shortest-reroute (utm sim --reroute)",
    )
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "throughput")
    ap.add_argument(
        "--replot", action="store_true", help="redraw tables and figure from --out's JSON"
    )
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.replot:
        saved = json.loads((args.out / "throughput.json").read_text())["rows"]
        (args.out / "throughput.md").write_text(tables(saved) + "\n")
        figure(saved, args.out / "throughput.png")
        return 0
    started = time.perf_counter()
    print(f"load average at start: {load_average()}", flush=True)
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="utm-throughput-") as tmp:
        work = Path(tmp)
        for net in generated_networks(work, args.networks, args.rates):
            print(
                f"{net.name}: {net.command}; demand: utm generate demand {net.airspace_file.name} "
                f"--poisson RATE --uavs RATE*{args.window:g} --seed {args.seed}",
                flush=True,
            )
            for rate in net.rates:
                n = max(2, round(rate * args.window))
                path = generated_scenario(net, work, rate, n, args.seed)
                rows += run_level(net.name, path, rate, args.seed, args.routings)
        if "gallery" in args.networks:
            print(
                "gallery: the streams of scenarios/junctions/*.yaml, Poisson departures", flush=True
            )
            for name in GALLERY:
                for rate in args.gallery_rates:
                    n = max(2, round(rate * args.window))
                    path = gallery_scenario(name, work, rate, n, args.seed)
                    rows += run_level(name, path, rate, args.seed, ("shortest", "capacity"))
    total = time.perf_counter() - started
    result = {
        "rows": rows,
        "window_s": args.window,
        "seed": args.seed,
        "wall_s": total,
        "load_average_end": load_average(),
        "command": " ".join(sys.argv),
    }
    (args.out / "throughput.json").write_text(json.dumps(result, indent=1))
    md = tables(rows)
    (args.out / "throughput.md").write_text(md + "\n")
    figure(rows, args.out / "throughput.png")
    print(md)
    print(
        f"wrote {args.out}/throughput.{{json,md,png}}; {total:.0f} s wall, "
        f"load average at end {load_average()}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
