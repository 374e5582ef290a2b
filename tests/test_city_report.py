"""City reports: states of every UAV frame by frame, the city figures, the distance plot's
scale, and ``utm animate`` (GIF tested; MP4 when ffmpeg is on PATH, and its clear error when
it is not)."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from matplotlib import rcParams
from PIL import Image
from typer.testing import CliRunner

from utm.airspace import load_airspace
from utm.cli import app
from utm.cli.report_commands import find_airspace
from utm.errors import UTMError
from utm.generate import grid_airspace
from utm.generate.demand import DemandParams, demand_document
from utm.generate.output import write_generated_airspace
from utm.report.animate import MAX_FRAMES, animate, nice_speed, plan_video
from utm.report.city_figures import (
    CITY_SCALE_UAVS,
    Activity,
    CityView,
    city_view,
    snapshot_frames,
)
from utm.report.figures import LOG_SPAN, distance_figure, write_figures
from utm.report.trajectories import load_trajectories
from utm.scenario import load_scenario
from utm.sim import simulate
from utm.sim.output import write_report

runner = CliRunner()
N_CITY = 1000


@pytest.fixture(scope="module")
def city_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """1,000 generated missions on a 4 x 4 grid, flown for 60 s: UAVs waiting, flying,
    slow and completed at once."""
    d = tmp_path_factory.mktemp("city")
    grid = d / "grid.yaml"
    write_generated_airspace(grid_airspace(4, 4, 250.0, 20.0, vertiport_every=1), grid)
    scenario = d / "demand.yaml"
    doc = demand_document(
        load_airspace(grid), grid, scenario, DemandParams(uavs=N_CITY, seed=3, poisson_rate=8.0)
    )
    doc["time_limit"] = 60.0
    scenario.write_text(yaml.safe_dump(doc))
    result = simulate(load_scenario(scenario))
    write_report(result, d / "run")
    return d / "run"


@pytest.fixture(scope="module")
def city(city_run: Path) -> CityView:
    traj = load_trajectories(city_run)
    return city_view(traj, load_airspace(find_airspace(city_run, traj.airspace)))


def test_city_run_writes_the_city_figures(city_run: Path) -> None:
    for name in ("motion", "distance", "speed", "density", "throughput"):
        with Image.open(city_run / f"{name}.png") as im:
            assert im.width > 600 and im.height > 300, name


def test_states_follow_the_record(city: CityView) -> None:
    traj, st = city.traj, city.states
    assert traj.n_uav == N_CITY >= CITY_SCALE_UAVS
    assert np.array_equal(st == Activity.WAITING, traj.status == 0)
    assert np.array_equal(st == Activity.COMPLETED, traj.status == 2)
    assert np.array_equal(
        np.isin(st, [Activity.FLYING, Activity.SLOW, Activity.STALLED]), traj.status == 1
    )
    end = city.counts(len(traj.t) - 1)
    assert sum(end.values()) == N_CITY
    # A run cut at 60 s of 1,000 missions at 8/s: some of each.
    assert end[Activity.WAITING] > 0 and end[Activity.COMPLETED] > 0 and end[Activity.FLYING] > 0
    assert (st == Activity.SLOW).any()
    speed = np.hypot(traj.v[..., 0], traj.v[..., 1])
    assert (speed[st == Activity.SLOW] < 0.25 * 10.0).all()


def test_waiting_uavs_are_drawn_at_their_starts(city: CityView) -> None:
    traj = city.traj
    flew = (traj.status == 1).any(axis=0)
    first = np.argmax(traj.status == 1, axis=0)
    i = np.flatnonzero(flew)
    assert np.allclose(city.starts[i], traj.p[first[i], i], atol=1e-3)
    # One that never flew stands at the start of its first tube (its origin vertiport).
    j = int(np.flatnonzero(~flew)[0])
    tube = city.airspace.tube(traj.uavs[j].route[0])
    assert np.allclose(city.starts[j], tube.start)


def test_busiest_junction_is_where_the_uavs_are(city: CityView) -> None:
    j = city.junction
    assert j is not None and j.uav_seconds > 0
    xi = np.asarray(city.traj.xi, dtype=float).reshape(-1, 2)
    xi = xi[np.isfinite(xi).all(axis=1)]
    near = {
        v: int((np.hypot(*(xi - city.airspace.nodes[v].position).T) <= j.radius).sum())
        for v in city.airspace.nodes
    }
    # Counted on a subsample of the frames: within a few per cent of the best node.
    assert near[j.node] >= 0.9 * max(near.values())


def test_snapshots_skip_the_empty_sky(city: CityView) -> None:
    frames = snapshot_frames(city)
    assert frames == sorted(set(frames)) and 2 <= len(frames) <= 6
    assert frames[-1] == len(city.traj.t) - 1  # not all completed: the end is shown


def test_stalled_uavs_of_a_gridlock(tmp_path: Path, root: Path) -> None:
    sc = load_scenario(root / "tests/sim_cases/plus_gridlock.yaml")
    result = simulate(sc, junctions=False)
    assert result.end_reason == "gridlock"
    view = city_view(result.trajectories, sc.airspace)
    last = view.states[-1]
    names = {result.trajectories.uavs[i].name for i in np.flatnonzero(last == Activity.STALLED)}
    assert names == set(result.metrics["stalled_uavs"]) and names
    assert view.junction is not None
    centre = np.asarray(view.junction.centre)
    held = np.asarray(result.trajectories.xi[-1], dtype=float)[last == Activity.STALLED]
    assert np.median(np.hypot(*(held - centre).T)) < 5 * view.junction.radius


def _series(top: float, n: int = 50) -> dict[str, np.ndarray]:
    t = np.linspace(0.0, 100.0, n)
    sep = np.full(n, 6.0)
    sep[-3:] = top
    return {
        "t": t,
        "min_separation": sep - 1,
        "min_filtered_separation": sep,
        "min_filtered_separation_after_recovery": sep,
        "min_separation_after_recovery": sep - 1,
        "min_tube_edge_distance": np.full(n, 3.0),
        "min_tube_edge_distance_after_recovery": np.r_[np.full(n - 1, 3.0), -1.0],
        "n_flying": np.full(n, 10.0),
    }


def test_distance_scale_not_set_by_the_last_uavs(city: CityView) -> None:
    bound = 2 * city.traj.r_s
    far = distance_figure(city.traj, city.airspace, _series(LOG_SPAN * bound * 10))
    assert far.axes[0].get_yscale() == "log"
    lo, hi = far.axes[0].get_ylim()
    assert lo < bound < 6.0 < hi  # the bound and the busy part are both on the scale
    near = distance_figure(city.traj, city.airspace, _series(3 * bound))
    assert near.axes[0].get_yscale() == "linear"
    # A UAV outside its band after recovery is on the scale, not cut at 0.
    assert near.axes[1].get_ylim()[0] < -1.0


def test_nice_speed_and_plan() -> None:
    assert nice_speed(10.0) == 1.0
    assert nice_speed(862.6) == 20.0
    assert nice_speed(3000.0) == 100.0
    t = np.arange(0.0, 100.05, 0.1)
    plan = plan_video(t, 10.0, 50.0)
    assert plan.frames[0] == 0 and plan.frames[-1] == len(t) - 1
    assert np.allclose(np.diff(t[plan.frames]), 5.0)
    with pytest.raises(UTMError, match="--speed"):
        plan_video(np.arange(0.0, 1e5, 1.0), 25.0, 1.0)
    assert MAX_FRAMES >= 1000


def test_animate_gif(city: CityView, tmp_path: Path) -> None:
    out = tmp_path / "city.gif"
    seen: list[int] = []
    plan = animate(city, out, speed=10.0, progress=lambda k, n: seen.append(k))
    assert seen == list(range(1, len(plan.frames) + 1))
    with Image.open(out) as im:
        n_frames = int(getattr(im, "n_frames", 1))
        # 60 s at 10x real time and 10 fps: a recorded frame every simulated second.
        assert n_frames == len(plan.frames) == 61
        assert im.info["duration"] == 100
        im.seek(n_frames - 1)
        pixels = np.asarray(im.convert("RGB")).reshape(-1, 3).astype(int)
    # Flying (blue) and slow (orange) dots keep their colours on the GIF's palette.
    for colour in ((0x1F, 0x77, 0xB4), (0xFF, 0x8C, 0x00)):
        assert (np.abs(pixels - colour).max(axis=1) < 24).sum() > 20, colour


def test_mp4_without_ffmpeg_says_what_to_do(
    city: CityView, city_run: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(rcParams, "animation.ffmpeg_path", str(tmp_path / "no-ffmpeg"))
    with pytest.raises(UTMError, match=r"apt-get install ffmpeg.*\.gif"):
        animate(city, tmp_path / "a.mp4")
    result = runner.invoke(app, ["animate", str(city_run), "--out", str(tmp_path / "a.mp4")])
    assert result.exit_code == 1 and "ffmpeg" in result.output
    # Without ffmpeg the default is a GIF in the run directory, and it says so.
    result = runner.invoke(app, ["animate", str(city_run), "--speed", "20"])
    assert result.exit_code == 0, result.output
    assert "writing a GIF" in result.output
    assert (city_run / "animation.gif").is_file()


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg is not installed")
def test_cli_animate_mp4(city_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "city.mp4"
    result = runner.invoke(app, ["animate", str(city_run), "--out", str(out), "--speed", "20"])
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 10_000 and out.read_bytes()[4:8] == b"ftyp"


def test_cli_animate_usage_errors(city_run: Path, tmp_path: Path) -> None:
    for args in (["--out", str(tmp_path / "a.avi")], ["--fps", "0"], ["--speed", "-1"]):
        result = runner.invoke(app, ["animate", str(city_run), *args])
        assert result.exit_code == 2, args
    result = runner.invoke(app, ["animate", str(tmp_path)])
    assert result.exit_code == 1 and "not a readable trajectory record" in result.output


def test_airspace_found_next_to_the_record(city_run: Path, tmp_path: Path) -> None:
    meta = json.loads((city_run / "routes.json").read_text())
    assert find_airspace(city_run, meta["airspace"]).is_file()
    moved = tmp_path / "run"
    shutil.copytree(city_run, moved)
    (moved / "routes.json").write_text(json.dumps({**meta, "airspace": "nowhere/grid.yaml"}))
    with pytest.raises(UTMError, match="--airspace"):
        find_airspace(moved, "nowhere/grid.yaml")
    grid = str(city_run.parent / "grid.yaml")
    result = runner.invoke(
        app, ["animate", str(moved), "--airspace", grid, "--out", str(tmp_path / "a.gif"),
              "--speed", "30"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output


def test_small_runs_keep_the_paper_figures(tmp_path: Path, root: Path) -> None:
    sc = load_scenario(root / "scenarios/three_tubes.yaml")
    written = write_report(simulate(sc, max_steps=200), tmp_path)
    names = {p.name for p in written}
    assert "motion.png" in names and "density.png" not in names


def test_city_figures_of_a_record_nobody_flew(city: CityView, tmp_path: Path) -> None:
    traj = city.traj
    k = slice(0, 3)
    nan = np.full_like(traj.p[k], np.nan)
    idle = dataclasses.replace(
        traj, t=traj.t[k], p=nan, v=nan, xi=nan, leg=np.full_like(traj.leg[k], -1),
        area=np.full_like(traj.area[k], -1), status=np.zeros_like(traj.status[k]),
    )  # fmt: skip
    names = {p.name for p in write_figures(idle, city.airspace, tmp_path)}
    assert {"motion.png", "density.png", "throughput.png", "speed.png"} <= names
