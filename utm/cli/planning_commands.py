"""``utm calc-speed``: the paper's calculation-speed comparison, law against planner."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from utm.cli.app import app, err, out, report_errors
from utm.cli.options import output_directory
from utm.planning.calc_speed import Setting, run_comparison, total_trials
from utm.planning.calc_speed_output import table_rows, write_outputs
from utm.planning.sweep_file import load_calc_speed
from utm.shipped import shipped_file


@app.command("calc-speed")
@report_errors
def calc_speed(
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            parser=output_directory,
            help="Directory for calc_speed.json and .png.",
        ),
    ],
    scenario: Annotated[
        Path | None,
        typer.Argument(
            help="Sweep definition (YAML, docs/calc-speed.md); default: the shipped "
            "scenarios/calc_speed.yaml.",
            show_default=False,
        ),
    ] = None,
    trials: Annotated[
        int | None,
        typer.Option(min=1, help="Trials per setting (default: the file's).", show_default=False),
    ] = None,
    quick: Annotated[
        bool, typer.Option("--quick", help="Run the file's small 'quick' sweep (for CI).")
    ] = False,
) -> None:
    """Time the paper's law against the receding-horizon planner as N and r_s grow."""
    config = load_calc_speed(scenario or shipped_file("scenarios", "calc_speed.yaml"))
    total = total_trials(config, quick=quick, trials=trials)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn())
    with Progress(*columns, TimeElapsedColumn(), console=err, transient=True) as progress:
        task = progress.add_task("calc-speed", total=total)

        def advance(setting: Setting, method: str, trial: int) -> None:
            label = f"N={setting.n_uav} r_s={setting.r_s:g} {method} trial {trial + 1}"
            progress.update(task, advance=1, description=label)

        result = run_comparison(config, quick=quick, trials=trials, on_trial=advance)
    json_path, figure_path = write_outputs(result, out_dir)
    headers, rows = table_rows(result)
    table = Table(*headers, title=f"{config.name}: controller time per control step")
    for row in rows:
        table.add_row(*row)
    out.print(table)
    out.print(f"wrote {json_path} and {figure_path}")
