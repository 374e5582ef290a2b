"""``utm validate``, ``utm show`` and ``utm route`` through Typer's CliRunner: exit codes
0 / 1 / 2, the messages a user reads, and never a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from utm.cli import app

ROOT = Path(__file__).resolve().parent.parent
AIRSPACES = ROOT / "airspaces"
CASES = Path(__file__).parent / "airspace_cases"

runner = CliRunner()


def _flat(text: str) -> str:
    """Output with Rich's line wrapping undone."""
    return " ".join(text.split())


def test_help_lists_the_commands() -> None:
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    for command in ("validate", "show", "route"):
        assert command in result.stdout


def test_validate_shipped_airspaces() -> None:
    paths = sorted(str(p) for p in AIRSPACES.glob("*.yaml"))
    result = runner.invoke(app, ["validate", *paths])
    assert result.exit_code == 0, result.output
    assert result.stdout.count("ok: ") == len(paths)
    assert "three_tubes: 3 nodes, 3 tubes" in result.stdout


def test_validate_reports_every_problem_of_every_file() -> None:
    good = str(AIRSPACES / "three_tubes.yaml")
    many, crossing = str(CASES / "many_problems.yaml"), str(CASES / "crossing.yaml")
    result = runner.invoke(app, ["validate", many, good, crossing])
    assert result.exit_code == 1
    err = _flat(result.stderr)
    assert f"error: {many}:11:24: nodes[1].y: must be a number, got a string" in err
    assert f"error: {many}:17:27: tubes[2].to: unknown node 'Q'" in err
    assert f"error: {crossing}:15:5: tubes[1]: band of tube 'CD' crosses" in err
    assert "6 problems found" in err
    assert f"ok: {good}" in result.stdout
    assert "Traceback" not in result.output


@pytest.mark.parametrize("path", sorted(CASES.glob("*.yaml")), ids=lambda p: p.stem)
def test_validate_broken_file_exits_1_without_traceback(path: Path) -> None:
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1
    assert f"error: {path}:" in result.stderr
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_validate_missing_file() -> None:
    result = runner.invoke(app, ["validate", "no/such/file.yaml"])
    assert result.exit_code == 1
    assert "no/such/file.yaml: cannot read the file: No such file or directory" in result.stderr


def test_validate_without_files_is_wrong_usage() -> None:
    result = runner.invoke(app, ["validate"])
    assert result.exit_code == 2


def test_route_table_across_several_tubes() -> None:
    result = runner.invoke(
        app, ["route", str(AIRSPACES / "city_grid.yaml"), "--from", "a1", "--to", "c3"]
    )
    assert result.exit_code == 0, result.output
    out = result.stdout
    # a1 -> b1 -> b2 -> b3 -> c3: 4 blocks of 300 m at 15 m/s.
    for tube in ("a1-b1", "b1-b2", "b2-b3", "b3-c3"):
        assert tube in out
    assert "4 tubes" in out and "1200.00" in out and "80.0" in out


def test_route_json_is_one_object() -> None:
    path = str(AIRSPACES / "three_tubes.yaml")
    result = runner.invoke(app, ["route", path, "--from", "A", "--to", "A", "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert set(summary) == {"origin", "destination", "tubes", "length_m", "min_time_s"}
    assert [t["id"] for t in summary["tubes"]] == ["AB", "BC", "CA"]
    assert set(summary["tubes"][0]) == {"id", "from", "to", "length_m"}
    assert summary["min_time_s"] == pytest.approx(summary["length_m"] / 0.2)


def test_route_json_min_time_null_without_speed_limit() -> None:
    path = str(AIRSPACES / "single_tube.yaml")
    result = runner.invoke(app, ["route", path, "--from", "start", "--to", "end", "--json"])
    assert result.exit_code == 0
    summary = json.loads(result.stdout)
    assert summary["min_time_s"] is None and summary["length_m"] == 500.0


def test_route_by_time() -> None:
    path = str(AIRSPACES / "three_tubes.yaml")
    result = runner.invoke(
        app, ["route", path, "--from", "B", "--to", "A", "--weight", "time", "--json"]
    )
    assert result.exit_code == 0
    assert [t["id"] for t in json.loads(result.stdout)["tubes"]] == ["BC", "CA"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--from", "end", "--to", "start"], "error: no route from node 'end' to node 'start'"),
        (["--from", "start", "--to", "middle"], "error: unknown node 'middle' (known: end, start)"),
        (["--from", "start", "--to", "end", "--weight", "time"], "has no max_speed"),
    ],
)
def test_route_failures_exit_1(args: list[str], message: str) -> None:
    result = runner.invoke(app, ["route", str(AIRSPACES / "single_tube.yaml"), *args])
    assert result.exit_code == 1
    assert message in _flat(result.stderr)
    assert result.stdout == ""
    assert "Traceback" not in result.output


def test_route_of_an_invalid_airspace_exits_1() -> None:
    result = runner.invoke(
        app, ["route", str(CASES / "unknown_node.yaml"), "--from", "A", "--to", "B"]
    )
    assert result.exit_code == 1
    assert "unknown node 'b'; did you mean 'B'?" in _flat(result.stderr)


@pytest.mark.parametrize(
    "args",
    [
        ["route", "airspaces/three_tubes.yaml", "--from", "A"],
        ["route", "airspaces/three_tubes.yaml", "--from", "A", "--to", "B", "--weight", "speed"],
        ["show", "airspaces/three_tubes.yaml"],
        ["route", "--bogus"],
    ],
)
def test_wrong_usage_exits_2(args: list[str]) -> None:
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert "Traceback" not in result.output


def test_show_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "figs" / "grid.png"
    result = runner.invoke(app, ["show", str(AIRSPACES / "city_grid.yaml"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert f"wrote {out}" in _flat(result.stdout)


def test_show_unknown_format_exits_1(tmp_path: Path) -> None:
    out = tmp_path / "grid.nope"
    result = runner.invoke(app, ["show", str(AIRSPACES / "city_grid.yaml"), "--out", str(out)])
    assert result.exit_code == 1
    assert "cannot write" in _flat(result.stderr)
    assert "Traceback" not in result.output


def test_user_text_in_a_problem_is_not_rich_markup(tmp_path: Path) -> None:
    path = tmp_path / "markup.yaml"
    path.write_text('nodes: []\ntubes: []\n"[/x]": 1\n', encoding="utf-8")
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1
    assert "unknown key '[/x]'" in result.stderr
