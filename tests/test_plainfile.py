"""The plain-layout fast reader gives exactly what the YAML path gives, or declines."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from utm import yamlsource
from utm.airspace import loader, parse_airspace
from utm.airspace.model import Airspace
from utm.errors import AirspaceError
from utm.gcpause import gc_paused
from utm.generate.grid import grid_airspace
from utm.generate.output import write_generated_airspace

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted((ROOT / "airspaces").rglob("*.yaml"))


def _yaml_path(text: str) -> Airspace | str:
    """What the YAML path alone gives: the airspace, or the error's text."""
    try:
        with gc_paused():
            return loader._build(yamlsource.parse(text, "f.yaml"), "f")
    except AirspaceError as e:
        return str(e)


def _loaded(text: str) -> Airspace | str:
    """What parse_airspace gives (fast path first)."""
    try:
        return parse_airspace(text, "f.yaml")
    except AirspaceError as e:
        return str(e)


def _same(a: Airspace | str, b: Airspace | str) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return (
        a == b
        and list(a.nodes) == list(b.nodes)
        and list(a.tubes) == list(b.tubes)
        and list(a.airways) == list(b.airways)
    )


def _grid_text(tmp_path: Path) -> str:
    path = tmp_path / "grid.yaml"
    write_generated_airspace(grid_airspace(3, 3, 100.0, 8.0, max_speed=12.0, waypoints=2), path)
    return path.read_text()


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_airspaces_take_the_fast_path_to_the_same_airspace(path: Path) -> None:
    text = path.read_text()
    with gc_paused():
        fast = loader._build_plain(text, str(path), "f")
    assert fast is not None
    assert _same(fast, _yaml_path(text))


def test_generated_grid_with_waypoints_takes_the_fast_path(tmp_path: Path) -> None:
    text = _grid_text(tmp_path)
    with gc_paused():
        fast = loader._build_plain(text, "f.yaml", "f")
    assert fast is not None and len(fast.airways) < len(fast.tubes)  # waypoint chains
    assert _same(fast, _yaml_path(text))


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("{id: vp-0-0,", "{id: true,"),  # YAML reads a boolean: not an id
        ("x: 0.0, y: 0.0}", "x: 010, y: 0.0}"),  # YAML 1.1 octal
        ("x: 0.0, y: 0.0}", "x: +5, y: 0.0}"),
        ("x: 0.0, y: 0.0}", "x: .inf, y: 0.0}"),
        ("x: 0.0, y: 0.0}", "x: 0.0, y: 0.0}  # a comment"),
        ("half_width: 8.0\n", "half_width: -8.0\n"),  # a problem: the YAML path words it
        ("  from: vp-0-0\n  to: n-0-1\n", "  to: n-0-1\n  from: vp-0-0\n"),
    ],
)
def test_anything_unusual_goes_to_the_yaml_path(tmp_path: Path, old: str, new: str) -> None:
    text = _grid_text(tmp_path)
    assert old in text
    changed = text.replace(old, new, 1)
    with gc_paused():
        assert loader._build_plain(changed, "f.yaml", "f") is None
    assert _same(_loaded(changed), _yaml_path(changed))


GRID_TEXT = (
    "name: g\ndefaults: {half_width: 8.0}\nnodes:\n"
    "- {id: a, x: 0.0, y: 0.0}\n- {id: b, x: 100.0, y: 0.0}\n- {id: c, x: 100.0, y: 100.0}\n"
    "tubes:\n- id: ab\n  from: a\n  to: b\n  max_speed: 12.0\n  waypoints:\n"
    "  - {x: 50.0, y: 0.0}\n- {id: bc, from: b, to: c}\n- id: ca\n  from: c\n  to: a\n"
    "  half_width: 4.0\n  waypoints:\n  - {x: 50.0, y: 60.0}\n  - {x: 20.0, y: 30.0}\n"
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_damaged_plain_files_read_as_the_yaml_path_reads_them(data: st.DataObject) -> None:
    # Delete a slice of a plain file or overwrite it with junk from the characters that
    # matter to the fast reader: either way, the same airspace or the same problems.
    text = GRID_TEXT
    assert _same(_loaded(text), _yaml_path(text))
    i = data.draw(st.integers(0, len(text) - 1))
    j = data.draw(st.integers(i, min(len(text), i + 8)))
    junk = data.draw(st.text(alphabet="-{}:, .0123456789abexy_\n#'+", max_size=6))
    changed = text[:i] + junk + text[j:]
    assert _same(_loaded(changed), _yaml_path(changed))
