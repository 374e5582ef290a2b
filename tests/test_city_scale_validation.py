"""The city-scale validation path gives exactly what the plain one gave: the libyaml
composer the same node graph as PyYAML's, the vectorised crossing check the same pairs as
checking every pair of bands."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
import yaml

from utm import yamlcompose
from utm.airspace.checks import crossing_pairs
from utm.airspace.model import Tube

ROOT = Path(__file__).resolve().parent.parent


def _same(a: yaml.Node, b: yaml.Node) -> bool:
    kinds = (yaml.ScalarNode, yaml.SequenceNode, yaml.MappingNode)
    if [isinstance(a, k) for k in kinds] != [isinstance(b, k) for k in kinds] or a.tag != b.tag:
        return False
    if (a.start_mark.line, a.start_mark.column) != (b.start_mark.line, b.start_mark.column):
        return False
    if isinstance(a, yaml.ScalarNode):
        return bool(a.value == b.value and a.style == b.style)
    if isinstance(a, yaml.MappingNode):
        return len(a.value) == len(b.value) and all(
            _same(k1, k2) and _same(v1, v2)
            for (k1, v1), (k2, v2) in zip(a.value, b.value, strict=True)
        )
    return len(a.value) == len(b.value) and all(
        _same(x, y) for x, y in zip(a.value, b.value, strict=True)
    )


@pytest.mark.parametrize(
    "path", sorted([*ROOT.glob("airspaces/*.yaml"), *ROOT.glob("scenarios/*.yaml")])
)
def test_fast_composer_matches_pyyaml(path: Path) -> None:
    text = path.read_text()
    fast = yamlcompose.compose(text, yaml.SafeLoader, 100)
    assert fast is not None
    assert _same(fast, yaml.compose(text, Loader=yaml.SafeLoader))


@pytest.mark.parametrize(
    "text",
    ["a: 1", "- x\n- 'y'\n- \"z\"\n- |\n  t\n", "{a: 1.0e999, b: yes, c: ~}", "a: &x 1\nb: *x",
     "1", "[[[[1]]]]", "a: !!str 5"],
)  # fmt: skip
def test_fast_composer_matches_pyyaml_on_odd_values(text: str) -> None:
    fast = yamlcompose.compose(text, yaml.SafeLoader, 100)
    assert fast is not None
    assert _same(fast, yaml.compose(text, Loader=yaml.SafeLoader))


def test_deep_or_broken_text_falls_back_to_pyyaml() -> None:
    with pytest.raises(yaml.YAMLError):
        yamlcompose.compose("a: [1, 2", yaml.SafeLoader, 100)
    node = yamlcompose.compose("[[[1]]]", yaml.SafeLoader, 2)  # too deep: PyYAML composes it
    assert node is not None and not isinstance(node, yamlcompose.SequenceNode)


def _reference(tubes: list[Tube]) -> list[tuple[str, str]]:
    """Every pair of bands, one by one (the check as it was written first)."""
    out = []
    for a, b in itertools.combinations(tubes, 2):
        if {a.from_node, a.to_node} & {b.from_node, b.to_node}:
            continue
        overlap = a.polygon.intersection(b.polygon).area
        if overlap > 1e-9 * min(a.polygon.area, b.polygon.area):
            out.append((a.id, b.id))
    return out


@pytest.mark.parametrize("seed", range(5))
def test_crossing_pairs_match_every_pair_check(seed: int) -> None:
    rng = np.random.default_rng(seed)
    points = rng.uniform(0, 300, size=(40, 2))
    tubes = []
    for k in range(120):
        i, j = rng.choice(40, size=2, replace=False)
        tubes.append(
            Tube(f"t{k}", f"n{i}", f"n{j}", tuple(points[i]), tuple(points[j]),
                 float(rng.uniform(1, 15)))
        )  # fmt: skip
    # Bands exactly touching along an edge: not a crossing.
    tubes.append(Tube("p1", "a", "b", (0.0, 400.0), (100.0, 400.0), 5.0))
    tubes.append(Tube("p2", "c", "d", (0.0, 410.0), (100.0, 410.0), 5.0))
    got = [(a.id, b.id) for a, b in crossing_pairs(tubes)]
    assert got == _reference(tubes)
    assert got  # the random network does cross
