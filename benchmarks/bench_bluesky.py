"""BlueSky against ``utm sim``: real-time factor at 200, 1,000 and 5,000 UAVs flying a city.

Both simulators fly the same fleet, side by side in one run (rounds interleaved, each
simulator in a fresh process, medians over rounds), and report simulated seconds per wall
second of their stepping loop (set-up excluded on both sides):

- the city: ``utm generate city`` (seed 1), 3 km side up to 1,000 UAVs (5,000 UAVs: 6.7 km,
  the same density as 1,000 in 3 km);
- the fleet: N UAVs in the air at t = 0, dart-thrown along the tubes (at least 4 r_s apart),
  each routed from its tube to a random node (``utm.routing.route``), v_max 10 m/s,
  r_s = 2 m, r_a = 5 m, l = 5 1/s;
- ``utm sim``: ``utm.sim.simulate`` of that scenario (remedied law, junction rule on,
  metrics every step), h = 0.05 s;
- BlueSky 1.1.1 (``bluesky-simulator`` from PyPI), headless (``bs.init(mode="sim",
  detached=True)``), M600 drones at the same positions, headings along their tubes, 10 m/s,
  30 m altitude, each with its route's nodes as waypoints (at most 6), DT 0.05 s,
  ``ASAS ON``, ``RESO MVP``, protected zone ``ZONER`` 2 r_s = 4 m, ``ZONEDH`` 1 ft,
  ``DTLOOK`` 5 s, ``RMETHV OFF`` (all at one altitude: horizontal resolution only).

Both real-time factors are also given per CPU second of the process (``time.process_time``
over the same loop; utm's set-up, timed alone with ``max_steps=0``, subtracted): on a machine
shared with other jobs the wall clock also counts the time a process waits for a core, the CPU
clock does not.

BlueSky is never a dependency of utm: it runs in its own virtual environment, created on
first use in ``.venv-bluesky/`` (``pip install bluesky-simulator==1.1.1``), or the one given
by ``--bluesky-python``.

Run::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_bluesky.py
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/bench_bluesky.py --sizes 200 1000 --rounds 3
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
import yaml

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv-bluesky"
R_S, R_A, V_MAX, L_GAIN, H = 2.0, 5.0, 10.0, 5.0, 0.05
DENSITY = 1000 / 3000.0**2  # UAVs per m^2 of city
LAT0, LON0 = 52.0, 4.0
M_PER_DEG_LAT = 111_320.0
M_PER_DEG_LON = M_PER_DEG_LAT * np.cos(np.radians(LAT0))


def city(size: float, out: Path) -> Path:
    """A generated city of side ``size`` m (``utm generate city``, seed 1)."""
    path = out / f"city_{int(size)}.yaml"
    if not path.exists():
        subprocess.run(
            [sys.executable, "-c", "import sys; from utm.cli import main; sys.exit(main())",
             "generate", "city", "--out", str(path), "--size", str(size), "--seed", "1"],
            check=True, capture_output=True,
        )  # fmt: skip
    return path


def fleet(n: int, out: Path, seed: int = 0) -> tuple[Path, Path]:
    """The scenario of n UAVs in the air (utm) and its BlueSky fleet file (JSON)."""
    from utm.airspace import load_airspace
    from utm.routing import route

    size = float(np.sqrt(max(n, 1000) / DENSITY))
    air_path = city(size, out)
    air = load_airspace(air_path)
    tubes = list(air.tubes.values())
    nodes = sorted({t.to_node for t in tubes})
    rng = np.random.default_rng(seed)
    lengths = np.array([t.length for t in tubes])
    placed = np.full((n, 2), np.inf)
    uavs: list[dict[str, object]] = []
    bluesky: list[dict[str, object]] = []
    tries = 0
    while len(uavs) < n and tries < 50 * n:
        tries += 1
        k = int(rng.choice(len(tubes), p=lengths / lengths.sum()))
        t = tubes[k]
        x = rng.uniform(0.1, 0.9) * t.length
        y = rng.uniform(-0.5, 0.5) * (t.half_width - R_S)
        p = np.asarray(t.start) + x * np.asarray(t.direction) + y * np.asarray(t.normal)
        gap = placed[: len(uavs)] - p
        if len(uavs) and np.min(gap[:, 0] ** 2 + gap[:, 1] ** 2) < (4 * R_S) ** 2:
            continue
        dest = nodes[int(rng.integers(len(nodes)))]
        try:
            rest = [] if dest == t.to_node else [u.id for u in route(air, t.to_node, dest)]
        except Exception:  # no route: draw again
            continue
        legs = [t.id, *rest]
        placed[len(uavs)] = p
        name = f"u{len(uavs) + 1}"
        uavs.append({"name": name, "start": [float(p[0]), float(p[1])], "route": legs})
        ends = [air.tube(i).end for i in legs][:6]
        heading = float(np.degrees(np.arctan2(t.direction[0], t.direction[1])) % 360)
        bluesky.append(
            {"id": name.upper(), "lat": LAT0 + p[1] / M_PER_DEG_LAT,
             "lon": LON0 + p[0] / M_PER_DEG_LON, "hdg": heading,
             "wpts": [[LAT0 + e[1] / M_PER_DEG_LAT, LON0 + e[0] / M_PER_DEG_LON] for e in ends]}
        )  # fmt: skip
    scenario = {
        "name": f"bluesky_{n}",
        "airspace": str(air_path),
        "seed": seed,
        "time_limit": 1e6,
        "control": {"r_s": R_S, "r_a": R_A},
        "vehicle": {"l": L_GAIN, "v_max": V_MAX},
        "uavs": uavs,
    }
    sc_path = out / f"fleet_{n}.yaml"
    sc_path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    bs_path = out / f"fleet_{n}.json"
    bs_path.write_text(json.dumps(bluesky))
    return sc_path, bs_path


UTM_RUN = textwrap.dedent(
    """
    import json, sys, time
    from utm.scenario import load_scenario
    from utm.sim import simulate
    sc = load_scenario(sys.argv[1])
    steps = int(sys.argv[2])
    simulate(sc, max_steps=1)  # JIT caches loaded, as for BlueSky's two warm-up steps
    c0 = time.process_time()
    simulate(sc, max_steps=0)  # the set-up alone (junction compile, legs): not the loop
    c1 = time.process_time()
    r = simulate(sc, max_steps=steps)
    cpu = time.process_time() - c1 - (c1 - c0)
    flying = int(r.state.flying.sum())
    print(json.dumps({"sim_s": r.t_end, "wall_s": r.metrics["wall_s"], "cpu_s": cpu,
                      "flying": flying}))
    """
)

BLUESKY_RUN = textwrap.dedent(
    """
    import contextlib, io, json, sys, time
    with contextlib.redirect_stdout(io.StringIO()):
        import bluesky as bs
        bs.init(mode="sim", detached=True)
    fleet = json.load(open(sys.argv[1]))
    steps = int(sys.argv[2])
    import numpy as np
    n = len(fleet)
    bs.traf.cre([f["id"] for f in fleet], "M600", np.array([f["lat"] for f in fleet]),
                np.array([f["lon"] for f in fleet]), np.array([f["hdg"] for f in fleet]),
                np.full(n, 30.0), np.full(n, 10.0))
    for f in fleet:
        for lat, lon in f["wpts"]:
            bs.stack.stack(f"ADDWPT {f['id']} {lat:.7f} {lon:.7f}")
    for c in ["ASAS ON", "RESO MVP", "ZONER %.8f" % (4.0 / 1852.0), "ZONEDH 1", "DTLOOK 5",
              "RMETHV OFF", "DT 0.05", "OP", "FF"]:
        bs.stack.stack(c)
    with contextlib.redirect_stdout(io.StringIO()):
        bs.sim.step()
        bs.sim.step()
        t0, c0 = time.perf_counter(), time.process_time()
        s0 = bs.sim.simt
        for _ in range(steps):
            bs.sim.step()
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(json.dumps({"sim_s": bs.sim.simt - s0, "wall_s": wall, "cpu_s": cpu,
                      "flying": bs.traf.ntraf,
                      "conflicts": len(bs.traf.cd.confpairs_unique)}))
    """
)


def bluesky_python(given: str | None) -> str:
    """The interpreter of a virtual environment with BlueSky 1.1.1 (created if needed)."""
    if given:
        return given
    py = VENV / "bin" / "python"
    if not py.exists():
        print(f"creating {VENV} with bluesky-simulator==1.1.1 ...", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", "bluesky-simulator==1.1.1"],
                       check=True)  # fmt: skip
    return str(py)


def run(cmd: list[str]) -> dict[str, float]:
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=ROOT)
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[200, 1000, 5000])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--utm-steps", type=int, default=400, help="control steps per utm round")
    ap.add_argument("--bluesky-budget", type=float, default=20.0,
                    help="about this many wall seconds per BlueSky round")  # fmt: skip
    ap.add_argument("--bluesky-python", help="python of an environment with BlueSky 1.1.1")
    ap.add_argument("--work", type=Path, help="keep the generated files here")
    args = ap.parse_args()
    bs_py = bluesky_python(args.bluesky_python)
    work = args.work or Path(tempfile.mkdtemp(prefix="bench_bluesky_"))
    work.mkdir(parents=True, exist_ok=True)
    print(f"BlueSky 1.1.1 vs utm sim, city demand, dt = h = {H} s, one core per process; "
          f"medians of {args.rounds} interleaved rounds")  # fmt: skip
    head = (f"{'UAVs':>6} | {'BlueSky x RT':>12} {'steps':>5} {'conflicts':>9} | "
            f"{'utm x RT':>9} {'steps':>5} {'flying':>6} | {'utm / BlueSky':>13} | "
            f"{'CPU: BlueSky':>12} {'utm':>7} {'utm/BS':>7}")  # fmt: skip
    print(head)
    print("-" * len(head))
    for n in args.sizes:
        sc_path, bs_path = fleet(n, work)
        # BlueSky's cost grows about as N^2 (its state-based detection is all-pairs): a probe
        # of a few steps sizes each round to the wall budget.
        probe = run([bs_py, "-c", BLUESKY_RUN, str(bs_path), "3"])
        per_step = probe["wall_s"] / 3
        bs_steps = int(np.clip(args.bluesky_budget / max(per_step, 1e-6), 10, 400))
        bs_rt, utm_rt, bs_cpu, utm_cpu, conflicts, flying = [], [], [], [], 0.0, 0.0
        for _ in range(args.rounds):
            b = run([bs_py, "-c", BLUESKY_RUN, str(bs_path), str(bs_steps)])
            u = run([sys.executable, "-c", UTM_RUN, str(sc_path), str(args.utm_steps)])
            bs_rt.append(b["sim_s"] / b["wall_s"])
            utm_rt.append(u["sim_s"] / u["wall_s"])
            # Simulated s per CPU s of the process: what the loop costs without the time it
            # waits for a core on a loaded machine.
            bs_cpu.append(b["sim_s"] / b["cpu_s"])
            utm_cpu.append(u["sim_s"] / u["cpu_s"])
            conflicts, flying = b["conflicts"], u["flying"]
        b_med, u_med = float(np.median(bs_rt)), float(np.median(utm_rt))
        bc_med, uc_med = float(np.median(bs_cpu)), float(np.median(utm_cpu))
        print(
            f"{n:6d} | {b_med:12.2f} {bs_steps:5d} {conflicts:9.0f} | {u_med:9.1f} "
            f"{args.utm_steps:5d} {flying:6.0f} | {u_med / b_med:12.1f}x | "
            f"{bc_med:12.2f} {uc_med:7.1f} {uc_med / bc_med:6.1f}x",
            flush=True,
        )


if __name__ == "__main__":
    main()
