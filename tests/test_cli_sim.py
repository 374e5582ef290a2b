"""``utm sim`` as a user runs it: the summary, --law, Ctrl-C, and the usage errors of --out and
--seed for every command that has them (exit 2, a clear message, no traceback, no work)."""

from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.fleet_support import wait_no_descendants
from utm.cli import app

ROOT = Path(__file__).resolve().parent.parent
CASES = Path(__file__).parent / "sim_cases"
HEAD_ON = str(CASES / "head_on_gridlock.yaml")
UTM = str(Path(sys.executable).with_name("utm"))

runner = CliRunner()


def _flat(text: str) -> str:
    """Output with Rich's line wrapping and box drawing undone."""
    return " ".join(text.replace("│", " ").split())


def test_summary_says_how_the_run_ended(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["sim", HEAD_ON, "--out", str(out), "--no-figures", "--no-junction-rule"]
    )
    assert result.exit_code == 0, result.output
    text = _flat(result.stdout)
    assert "0/2 completed; ended: gridlock" in text
    assert "law remedied" in text
    assert "violations: separation 0, tube 0, physical separation 0" in text
    assert "unrecovered 0, stalled 2, not completed 2" in text
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "gridlock" and m["law"] == "remedied"


def test_law_printed_is_recorded(tmp_path: Path) -> None:
    out = tmp_path / "out"
    # The gain of for_scale without a period (0.225): its stand-off, 0.15 m, is thinner than
    # one step at 10 m/s, so the printed law overshoots. The period-aware default (3.6, a
    # 0.6 m stand-off) happens to stop this pair in time even without the remedy.
    scenario = tmp_path / "head_on.yaml"
    scenario.write_text(
        Path(HEAD_ON)
        .read_text()
        .replace("head_on_airspace.yaml", str(CASES / "head_on_airspace.yaml"))
        .replace("control: {r_s: 5, r_a: 10}", "control: {r_s: 5, r_a: 10, k2: 0.225}")
    )
    args = [
        "sim",
        str(scenario),
        "--out",
        str(out),
        "--no-figures",
        "--law",
        "printed",
        "--no-junction-rule",
    ]
    result = runner.invoke(app, [*args, "--time-limit", "30"])
    assert result.exit_code == 0, result.output
    m = json.loads((out / "metrics.json").read_text())
    assert m["law"] == "printed" and m["end_reason"] == "time_limit"
    assert m["separation_violations"] > 0  # the head-on pair overshoots 2 r_s at h = 0.05 s
    bad = runner.invoke(app, ["sim", HEAD_ON, "--out", str(out), "--law", "paper"])
    assert bad.exit_code == 2
    assert "Invalid value for '--law'" in _flat(bad.output)


@pytest.mark.parametrize("seed", ["-1", "-99999999999999999999", "x", "1.5"])
def test_sim_bad_seed_is_a_usage_error(tmp_path: Path, seed: str) -> None:
    result = runner.invoke(app, ["sim", HEAD_ON, "--out", str(tmp_path / "o"), "--seed", seed])
    assert result.exit_code == 2, result.output
    assert "Invalid value for '--seed'" in _flat(result.output)
    assert "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


def _out_commands(tmp_path: Path) -> dict[str, list[str]]:
    """Every command with --out, its other arguments valid."""
    return {
        "sim": ["sim", HEAD_ON],
        "run": ["run", str(ROOT / "scenarios" / "three_tubes.yaml")],
        "demo": ["demo"],
        "calc-speed": ["calc-speed", "--quick"],
        "show": ["show", str(ROOT / "airspaces" / "three_tubes.yaml")],
    }


@pytest.mark.parametrize("command", ["sim", "run", "demo", "calc-speed", "show"])
def test_out_empty_or_a_file_is_a_usage_error(tmp_path: Path, command: str) -> None:
    args = _out_commands(tmp_path)[command]
    a_file = tmp_path / "a_file"
    a_file.write_text("keep me\n")
    cases = ["", str(a_file / "below")]
    if command != "show":  # show writes a file: an existing one is redrawn
        cases.append(str(a_file))
    else:
        cases.append(str(tmp_path))  # ...but a directory is no image
    for value in cases:
        result = runner.invoke(app, [*args, "--out", value])
        assert result.exit_code == 2, (value, result.output)
        assert "Invalid value for '--out'" in _flat(result.output), result.output
        assert "Traceback" not in result.output
    assert a_file.read_text() == "keep me\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def _read_until(proc: subprocess.Popen[bytes], marker: bytes, timeout: float) -> bytes:
    assert proc.stdout is not None
    seen = b""
    deadline = time.monotonic() + timeout
    while marker not in seen:
        left = deadline - time.monotonic()
        assert left > 0, f"no {marker!r} within {timeout} s: {seen[-500:]!r}"
        ready, _, _ = select.select([proc.stdout], [], [], left)
        if ready:
            chunk = os.read(proc.stdout.fileno(), 65536)
            assert chunk, f"utm sim ended early: {seen[-500:]!r}"
            seen += chunk
    return seen


def test_ctrl_c_writes_the_report_of_what_was_flown_and_exits_130(tmp_path: Path) -> None:
    # One UAV due in 1e8 s and a 1e9 s limit: the loop would run for days. The progress bar
    # (forced on, as on a terminal) shows "completed" once the loop has started; SIGINT then.
    scenario = tmp_path / "wait.yaml"
    scenario.write_text(
        f"airspace: {CASES / 'head_on_airspace.yaml'}\ntime_limit: 1.0e9\n"
        "control: {r_s: 5, r_a: 10}\nvehicle: {l: 5, v_max: 10}\n"
        "uavs:\n  - {start: [150, 0], route: [WC]}\n"
        "  - {start: [20, 0], route: [WC], departure: 1.0e8}\n"
    )
    out = tmp_path / "out"
    env = {**os.environ, "FORCE_COLOR": "1", "COLUMNS": "200"}
    proc = subprocess.Popen(
        [UTM, "sim", str(scenario), "--out", str(out), "--no-figures"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
    )
    try:
        _read_until(proc, b"completed", timeout=60.0)
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60.0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, stderr.decode()
    assert b"Traceback" not in stderr
    assert b"interrupted at t = " in stderr
    assert b"ended: interrupted" in stdout
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "interrupted"
    assert m["completion_times_s"][0] is not None  # the first UAV flew its tube
    assert m["not_completed"] == ["uav2"]
    assert (out / "trajectories.npz").is_file() and (out / "routes.json").is_file()
    assert wait_no_descendants() == []
