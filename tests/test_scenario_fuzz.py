"""Whatever the text, the scenario loader answers with a Scenario or a ScenarioError."""

from __future__ import annotations

import contextlib
import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from utm.errors import ScenarioError
from utm.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
BASE = (
    f"airspace: {ROOT / 'airspaces' / 'three_tubes.yaml'}\n"
    "seed: 3\nperiod: 0.05\ntime_limit: 20\nrecord_rate_hz: 5\n"
    "control: {r_s: 0.16, r_a: 0.4, k1: 0.5}\n"
    "vehicle: {l: 5, v_max: 0.2}\n"
    "uavs:\n"
    "  - {name: a, start: [0.1, -1.5], route: [CA, AB], departure: 2, velocity: [0, 0]}\n"
    "  - {start: [-2, -1.5], route: {origin: A, destination: C}}\n"
    "  - count: 2\n"
    "    start: {around_tubes: 0.3, min_spacing: 0.4, edge_clearance: 0.1}\n"
    "    v_max: [0.1, 0.2]\n"
    "    route: {loop: [AB, BC, CA], laps: 1}\n"
)
VALUES = list(re.finditer(r"(?<=[:\[,{] )[^,\]\}\n\[\{]+", BASE))
JUNK = st.sampled_from(
    ["-1", "0", "abc", "[]", "{}", "[1, 2, 3]", "null", "1e400", "true", "'7'", "!!binary x",
     "[a, b]", "{x: 1}", "nan", "AB", "3.5", "-0.0", "*anchor", "&a 1"]
)  # fmt: skip


@settings(
    max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(which=st.integers(0, len(VALUES) - 1), junk=JUNK)
def test_any_corrupted_value_gives_a_scenario_error(tmp_path: Path, which: int, junk: str) -> None:
    m = VALUES[which]
    f = tmp_path / "fuzz.yaml"
    f.write_text(BASE[: m.start()] + junk + BASE[m.end() :])
    try:
        load_scenario(f)
    except ScenarioError as e:
        assert e.problems and all(p.file == str(f) for p in e.problems)


@settings(
    max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=st.text(max_size=200))
def test_arbitrary_text_gives_a_scenario_error(tmp_path: Path, text: str) -> None:
    f = tmp_path / "any.yaml"
    f.write_text(text, encoding="utf-8", errors="surrogatepass")
    with contextlib.suppress(ScenarioError):
        load_scenario(f)


def test_the_fuzz_base_is_valid(tmp_path: Path) -> None:
    f = tmp_path / "base.yaml"
    f.write_text(BASE)
    assert load_scenario(f).n_uav == 4
    assert len(VALUES) > 20
