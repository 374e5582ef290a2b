"""``utm import streets``: a synthetic city-sized street graph (thousands of edges, written
as GeoJSON, OSMnx GraphML and CSV) becomes an airspace that validates."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
import pytest
from typer.testing import CliRunner

from tests.street_files import street_lines, write_csv, write_geojson, write_graphml
from utm.airspace import load_airspace
from utm.airspace.checks import crossing_pairs
from utm.cli import app
from utm.errors import InputError
from utm.generate.streetfiles import read_street_file, utm_crs
from utm.generate.streets import streets_to_airspace

runner = CliRunner()


@pytest.fixture(scope="module")
def lines() -> list[tuple[str, str, np.ndarray, bool]]:
    return street_lines(seed=1, size=2600.0, block=80.0)


WRITERS = {"geojson": write_geojson, "graphml": write_graphml, "csv": write_csv}


@pytest.mark.parametrize("kind", sorted(WRITERS))
def test_import_validates(tmp_path: Path, lines: list, kind: str) -> None:
    assert len(lines) > 3000
    source = tmp_path / f"streets.{kind}"
    WRITERS[kind](source, lines)
    out = tmp_path / "city.yaml"
    result = runner.invoke(app, ["import", "streets", str(source), "--out", str(out)])
    assert result.exit_code == 0, result.output
    text = " ".join(result.stdout.split())
    assert "EPSG:32633" in text
    assert "merged" in text and "strongly connected component" in text and "valid" in text
    assert "junctions (r_s 2, r_a 5 m):" in text and "arms shorter than their stop line" in text
    a = load_airspace(out)
    assert nx.is_strongly_connected(a.graph)
    assert len(a.tubes) > 3000
    assert not crossing_pairs(list(a.tubes.values()))
    assert max(t.half_width for t in a.tubes.values()) <= 8.0
    assert min(t.half_width for t in a.tubes.values()) >= 3.0
    assert a.origin is not None and abs(a.origin.lat - 52.52) < 0.1


def test_formats_read_the_same_streets(tmp_path: Path, lines: list) -> None:
    graphs = {}
    for kind, write in WRITERS.items():
        write(tmp_path / f"s.{kind}", lines)
        graphs[kind] = read_street_file(tmp_path / f"s.{kind}").graph
    nodes = {k: g.number_of_nodes() for k, g in graphs.items()}
    edges = {k: g.number_of_edges() for k, g in graphs.items()}
    assert len(set(nodes.values())) == 1, nodes
    assert edges["graphml"] == edges["csv"]
    # GeoJSON also splits lines where they share an interior vertex: a street or two more.
    assert 0 <= edges["geojson"] - edges["csv"] <= 0.001 * edges["csv"], edges


def test_narrow_streets_are_narrowed_and_still_valid(tmp_path: Path, lines: list) -> None:
    source = tmp_path / "s.geojson"
    write_geojson(source, lines[:1500])
    out = tmp_path / "wide.yaml"
    result = runner.invoke(
        app, ["import", "streets", str(source), "--out", str(out), "--half-width", "20",
              "--merge", "8"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    a = load_airspace(out)
    widths = [t.half_width for t in a.tubes.values()]
    assert min(widths) < 20.0 == max(widths)


def test_bad_street_file_is_a_problem(tmp_path: Path) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(InputError, match="missing column"):
        read_street_file(bad)
    result = runner.invoke(app, ["import", "streets", str(bad), "--out", str(tmp_path / "x.yaml")])
    assert result.exit_code == 1
    assert "missing column" in result.output


def test_utm_zone() -> None:
    assert utm_crs(13.4, 52.5) == "EPSG:32633"
    assert utm_crs(-58.4, -34.6) == "EPSG:32721"


def _graph(edges: list[tuple[str, str, list[tuple[float, float]]]]) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    for u, v, pts in edges:
        for node, p in ((u, pts[0]), (v, pts[-1])):
            g.add_node(node, x=p[0], y=p[1])
        g.add_edge(u, v, points=np.array(pts, dtype=float))
    return g


def test_two_close_streets_lose_one_not_both() -> None:
    # A square loop, and a second loop whose bottom runs 3 m above the first one's.
    square = [(0.0, 0.0), (200.0, 0.0), (200.0, 200.0), (0.0, 200.0)]
    edges = [(f"a{k}", f"a{(k + 1) % 4}", [square[k], square[(k + 1) % 4]]) for k in range(4)]
    edges += [("a0", "b0", [(0.0, 0.0), (40.0, 3.0)]), ("b0", "b1", [(40.0, 3.0), (160.0, 3.0)])]
    edges += [("b1", "a1", [(160.0, 3.0), (200.0, 0.0)])]
    a, report = streets_to_airspace(
        _graph(edges), name="t", half_width=8.0, min_half_width=3.0, merge_distance=4.0
    )
    assert report.too_narrow == 1
    assert not crossing_pairs(list(a.tubes.values()))
    assert nx.is_strongly_connected(a.graph)
