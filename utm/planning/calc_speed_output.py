"""What ``utm calc-speed`` leaves behind: ``calc_speed.json``, ``calc_speed.png`` and a table."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from utm.errors import UTMError
from utm.planning.calc_speed import LAW
from utm.planning.calc_speed_figure import plot_calc_speed

JSON_NAME = "calc_speed.json"
FIGURE_NAME = "calc_speed.png"


def write_outputs(result: dict[str, Any], out_dir: str | Path) -> tuple[Path, Path]:
    """Write the result document and its figure into ``out_dir`` (created if needed)."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        json_path = out / JSON_NAME
        json_path.write_text(json.dumps(result, indent=2) + "\n")
        figure_path = out / FIGURE_NAME
        plot_calc_speed(result, figure_path)
    except OSError as e:
        raise UTMError(f"cannot write the results to {out}: {e.strerror or e}") from e
    return json_path, figure_path


SHORT = {LAW: "law", "planner_centralised": "RH central", "planner_sequential": "RH per-UAV"}


def table_rows(result: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Column headers and one row per setting.

    Mean wall time per step in ms for each method with its CPU time in brackets (the
    standard deviations are in the JSON), each planner's ratio to the law (wall time), the
    trials in which UAV 1 passed (all methods together), and the smallest filtered
    separation of any method.
    """
    methods: list[str] = result["methods"]
    headers = ["N", "r_s m"]
    for m in methods:
        headers.append(f"{SHORT.get(m, m)} ms (cpu)")
        if m != LAW:
            headers.append("x law")
    headers += ["passed", "min sep m"]
    rows = []
    for row in result["settings"]:
        stats = row["methods"]
        law = stats[LAW]["mean_step_s"]
        cells = [str(row["n_uav"]), f"{row['r_s']:g}"]
        for m in methods:
            wall, cpu = 1e3 * stats[m]["mean_step_s"], 1e3 * stats[m]["mean_step_cpu_s"]
            cells.append(f"{wall:.2f} ({cpu:.2f})")
            if m != LAW:
                cells.append(f"{stats[m]['mean_step_s'] / law:.1f}")
        passed = sum(stats[m]["passed"] for m in methods)
        cells.append(f"{passed}/{sum(stats[m]['trials'] for m in methods)}")
        seps = [s for m in methods if (s := stats[m]["min_filtered_separation_m"]) is not None]
        cells.append(f"{min(seps):.2f}" if seps else "-")
        rows.append(cells)
    return headers, rows
