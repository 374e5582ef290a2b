"""Seeded start placement: the paper's Assumption 2', capacity up front, and speed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from utm.airspace import load_airspace, parse_airspace
from utm.errors import ScenarioError
from utm.scenario import load_scenario, loader, placement
from utm.scenario.placement import StartRegion, arrives_at_start, capacity, draw_starts

ROOT = Path(__file__).resolve().parent.parent
SINGLE = ROOT / "airspaces" / "single_tube.yaml"
WIDE = parse_airspace(
    "nodes: [{id: A, x: 0, y: 0}, {id: B, x: 10000, y: 0}]\n"
    "tubes: [{id: AB, from: A, to: B, half_width: 200}]\n",
    "wide.yaml",
)


def _scenario(tmp_path: Path, uavs: str, airspace: Path = SINGLE) -> Path:
    f = tmp_path / "s.yaml"
    f.write_text(
        f"airspace: {airspace}\ntime_limit: 10\ncontrol: {{r_s: 20, r_a: 30}}\n"
        f"vehicle: {{l: 5, v_max: 10}}\nuavs:\n{uavs}"
    )
    return f


def test_paper_40_has_no_start_that_has_already_arrived() -> None:
    # Four of its seeded starts (UAVs 13, 19, 20, 25) used to lie in the band past the
    # finishing line and "complete" at 0.05 s.
    sc = load_scenario(ROOT / "scenarios" / "paper_40_uavs.yaml")
    tube = sc.airspace.tube("tube")
    assert not arrives_at_start(sc.starts(), tube, sc.params.eps_0).any()
    assert sc.n_uav == 40


def test_drawn_starts_avoid_the_arrival_zone_of_the_first_tube(tmp_path: Path) -> None:
    # A box that is mostly the band past the finishing line: every draw lands before it.
    f = _scenario(
        tmp_path,
        "  - count: 20\n"
        "    start: {x: [300, 900], y: [-140, 140], min_spacing: 45}\n"
        "    route: [tube]\n",
    )
    sc = load_scenario(f)
    frame = sc.airspace.tube("tube").frame(sc.starts())
    assert np.all(frame[:, 0] < 500 - sc.params.eps_0)
    assert np.array_equal(sc.starts(), load_scenario(f).starts())  # the seed alone decides


def test_capacity_is_refused_up_front_without_drawing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = _scenario(
        tmp_path,
        "  - count: 1000000\n"
        "    start: {x: [-550, 650], y: [-420, 420], min_spacing: 50}\n"
        "    route: [tube]\n",
    )

    # Up front: from the capacity bound alone, before a single candidate is drawn (dart
    # throwing would try MAX_ROUNDS batches of 4,000,000 points first).
    def no_draw(*_args: object, **_kwargs: object) -> None:
        raise AssertionError("starts drawn for a count the region cannot hold")

    monkeypatch.setattr(loader, "draw_starts", no_draw)
    with pytest.raises(ScenarioError, match=r"cannot place 1000000 starts 50 m apart .* at most"):
        load_scenario(f)


def test_capacity_is_an_upper_bound() -> None:
    region = StartRegion((0.0, 0.0, 1000.0, 1000.0), None, 50.0)
    most = capacity(region, load_airspace(SINGLE))
    # Hexagonal packing of the grown square is the best there is; the bound is above it.
    assert 1000**2 / (np.sqrt(3) / 2 * 50**2) < most < 1.1**2 * 1000**2 / (np.pi * 25**2) + 1
    rng = np.random.default_rng(0)
    assert draw_starts(rng, most + 1, region, load_airspace(SINGLE), np.zeros((0, 2))) is None


def test_ten_thousand_starts_in_a_large_region_are_drawn_in_a_few_batches(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # "Seconds, not minutes" (0.2 s on an idle machine; 45 s before the grid): every test
    # runs on whole batches of candidates, and a few batches hold them all.
    region = StartRegion((-1000.0, -3000.0, 11000.0, 3000.0), None, 50.0, 20.0)
    taken = np.array([[0.0, 0.0], [0.1, 0.0]])  # hand-placed, closer than min_spacing
    batches: list[int] = []
    free = placement._Occupancy.free

    def counted(self: placement._Occupancy, cand: np.ndarray) -> np.ndarray:
        batches.append(len(cand))
        return free(self, cand)

    monkeypatch.setattr(placement._Occupancy, "free", counted)
    pts = draw_starts(np.random.default_rng(1), 10_000, region, WIDE, taken)
    assert 1 <= len(batches) <= 5 and min(batches) > 1_000
    assert pts is not None and pts.shape == (10_000, 2)
    assert pdist(pts).min() >= 50
    assert np.linalg.norm(pts[:, None] - taken[None], axis=-1).min() >= 50


def test_dart_throwing_keeps_the_point_by_point_order() -> None:
    # The draw is the sequential one (each candidate against every start kept before it),
    # so a file's starts do not change with the speed-up.
    region = StartRegion((0.0, 0.0, 400.0, 300.0), None, 30.0)
    taken = np.array([[100.0, 100.0]])
    rng = np.random.default_rng(5)
    pts = draw_starts(rng, 40, region, WIDE, taken)
    assert pts is not None
    rng = np.random.default_rng(5)
    batch = max(64, 4 * 40)
    kept: list[np.ndarray] = [taken[0]]
    for _ in range(200):
        cand = np.column_stack([rng.uniform(0, 400, batch), rng.uniform(0, 300, batch)])
        for q in cand:
            if np.min(np.sum((np.asarray(kept) - q) ** 2, axis=1)) >= 30.0**2:
                kept.append(q)
            if len(kept) == 41:
                break
        if len(kept) == 41:
            break
    np.testing.assert_array_equal(pts, np.asarray(kept[1:]))


def test_a_period_below_the_minimum_is_refused_from_the_cli_too() -> None:
    from utm.errors import ParameterError
    from utm.scenario.model import MIN_PERIOD

    sc = load_scenario(ROOT / "scenarios" / "paper_40_uavs.yaml")
    with pytest.raises(ParameterError, match=r"at least 0\.0001 s"):
        sc.with_overrides(period=MIN_PERIOD / 10)
    assert sc.with_overrides(period=MIN_PERIOD).period == MIN_PERIOD
