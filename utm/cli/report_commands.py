"""``utm animate``: a video of a recorded run (``utm sim`` or ``utm run``/``utm report``)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from utm.airspace import Airspace, load_airspace
from utm.cli.app import app, out, report_errors
from utm.cli.options import output_file
from utm.errors import UTMError
from utm.report.animate import FORMATS, animate, ffmpeg_available
from utm.report.city_figures import city_view
from utm.report.trajectories import ROUTES_FILE, load_trajectories


def _video_file(value: str | Path) -> Path:
    path = output_file(value)
    if path.suffix.lower() not in FORMATS:
        raise typer.BadParameter(f"{path}: must end in .mp4 or .gif")
    return path


def _positive(value: float | None) -> float | None:
    """A typer callback: a value not finite and > 0 is a usage error (exit 2)."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"expected a finite number > 0, got {value:g}")
    return value


def find_airspace(directory: Path, recorded: str) -> Path:
    """The airspace file a record names: as written (relative to where the run was started),
    else relative to the run directory or its parent.

    Raises
    ------
    UTMError
        None of these exists.
    """
    given = Path(recorded)
    tried = [given] if given.is_absolute() else [given, directory / given, directory.parent / given]
    for path in tried:
        if path.is_file():
            return path
    raise UTMError(
        f"{directory / ROUTES_FILE} names the airspace {recorded}, which is not at "
        + ", ".join(str(p) for p in dict.fromkeys(tried))
        + "; give it with --airspace FILE"
    )


@app.command("animate")
@report_errors
def animate_run(
    directory: Annotated[
        Path, typer.Argument(help="A run directory (trajectories.npz and routes.json).")
    ],
    out_file: Annotated[
        Path | None,
        typer.Option(
            "--out",
            parser=_video_file,
            help="Video file, .mp4 (needs ffmpeg) or .gif. Default: DIR/animation.mp4 if "
            "ffmpeg is on PATH, else DIR/animation.gif.",
        ),
    ] = None,
    fps: Annotated[
        float | None,
        typer.Option(callback=_positive, help="Frames per second (default: 25 MP4, 10 GIF)."),
    ] = None,
    speed: Annotated[
        float | None,
        typer.Option(
            callback=_positive,
            help="Simulated seconds per second of video (default: a round number that makes "
            "the video about 30 s long).",
        ),
    ] = None,
    airspace: Annotated[
        Path | None,
        typer.Option(help="The airspace file, if not where routes.json says it is."),
    ] = None,
    dpi: Annotated[
        int | None, typer.Option(min=30, help="Resolution (default: 110 MP4, 80 GIF).")
    ] = None,
) -> None:
    """Make a video of a recorded run: UAVs as dots coloured by state, the busiest junction
    zoomed (MP4 through ffmpeg, or GIF)."""
    traj = load_trajectories(directory)
    if traj.t.size == 0:
        raise UTMError(f"{directory}: the record has no frames")
    space: Airspace = load_airspace(airspace or find_airspace(directory, traj.airspace))
    if out_file is None:
        name = "animation.mp4" if ffmpeg_available() else "animation.gif"
        out_file = directory / name
        if name.endswith(".gif"):
            out.print("ffmpeg is not on PATH: writing a GIF", highlight=False)
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[unit]}"),
        TimeElapsedColumn(),
    )
    with Progress(*columns, console=out, transient=True) as bar:
        replay = bar.add_task("replaying the record", total=traj.t.size, unit="recorded frames")
        view = city_view(traj, space, progress=lambda k, n: bar.update(replay, completed=k))
        bar.update(replay, visible=False)
        frames = bar.add_task(f"drawing {out_file.name}", total=None, unit="video frames")

        def drawn(k: int, n: int) -> None:
            bar.update(frames, completed=k, total=n)

        plan = animate(view, out_file, fps=fps, speed=speed, dpi=dpi, progress=drawn)
    out.print(
        f"wrote {out_file}: {len(plan.frames)} frames at {plan.fps:g} fps "
        f"({plan.seconds:.1f} s of video), x{plan.speed:g} real time, "
        f"t = {traj.t[0]:.1f} to {traj.t[-1]:.1f} s",
        highlight=False,
    )
