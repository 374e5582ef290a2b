"""A video of a recorded run: the city motion figure's map and junction zoom, frame by frame.

``animate(view, out)`` writes ``out`` as an MP4 (through ffmpeg, which must be on PATH) or a
GIF (through Pillow, which comes with Matplotlib), chosen by the file's suffix. The video
shows ``speed`` simulated seconds per second at ``fps`` frames per second; each video frame
draws the recorded frame nearest its time. UAVs are dots coloured by state as in
``utm.report.city_figures`` (waiting at their starts with their number, flying, slow,
stalled), the title gives the clock and the counts.
"""

from __future__ import annotations

import contextlib
import math
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib import rcParams
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.text import Text
from numpy.typing import NDArray
from PIL import Image

from utm.errors import UTMError
from utm.report.city_figures import (
    ACTIVITY_COLOURS,
    BAND_COLOUR,
    Activity,
    CityView,
    Snapshot,
    figure_size,
    map_and_zoom,
    snapshot_title,
    state_legend_handles,
)

FORMATS = (".mp4", ".gif")
TARGET_SECONDS = 30.0
"""The automatic ``speed`` makes the video about this long (a round number of times real time)."""
DEFAULT_FPS = {".mp4": 25.0, ".gif": 10.0}
DEFAULT_DPI = {".mp4": 110, ".gif": 80}
MAX_FRAMES = 3000
"""Most frames of a video (a GIF holds all its frames in memory until it is written)."""
FFMPEG_MISSING = (
    "writing an MP4 needs ffmpeg, which is not on PATH (Debian/Ubuntu: apt-get install ffmpeg); "
    "or write a GIF instead: --out FILE.gif"
)


def ffmpeg_available() -> bool:
    """Whether Matplotlib can find the ffmpeg program it writes MP4 files through."""
    return shutil.which(str(rcParams["animation.ffmpeg_path"])) is not None


def nice_speed(span_s: float, target_s: float = TARGET_SECONDS) -> float:
    """The round speed-up (1, 2 or 5 x 10^k, at least 1) that shows ``span_s`` of simulated
    time in about ``target_s`` of video, never longer than twice that."""
    raw = max(span_s / target_s, 1.0)
    k = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 5, 10):
        if m * k >= raw / 1.5:
            return float(m * k)
    return float(10 * k)


@dataclass(frozen=True)
class VideoPlan:
    """What a video will show: recorded frame of each video frame, fps and speed."""

    frames: NDArray[np.intp]
    fps: float
    speed: float

    @property
    def seconds(self) -> float:
        """Length of the video, s."""
        return len(self.frames) / self.fps


def plan_video(t: NDArray[np.float64], fps: float, speed: float | None) -> VideoPlan:
    """Video frames every ``speed / fps`` simulated seconds from the first record to the last.

    Raises
    ------
    UTMError
        fps or speed not positive, or more than ``MAX_FRAMES`` frames (the error says which
        speed would fit).
    """
    if not fps > 0 or (speed is not None and not speed > 0):
        raise UTMError("--fps and --speed must be positive")
    span = float(t[-1] - t[0]) if t.size else 0.0
    if speed is None:
        speed = nice_speed(span)
    step = speed / fps
    n = math.floor(span / step) + 1
    if n > MAX_FRAMES:
        need = span * fps / (MAX_FRAMES - 1)
        raise UTMError(
            f"{n} frames at --speed {speed:g} and --fps {fps:g}: at most {MAX_FRAMES}; "
            f"use --speed {math.ceil(need):d} or more, or a lower --fps"
        )
    wanted = t[0] + step * np.arange(n)
    k = np.clip(np.searchsorted(t, wanted), 1, max(1, t.size - 1))
    nearer_left = (wanted - t[k - 1]) <= (t[np.minimum(k, t.size - 1)] - wanted)
    frames = np.where(nearer_left, k - 1, k) if t.size > 1 else np.zeros(n, dtype=np.intp)
    if frames[-1] != t.size - 1:
        frames = np.append(frames, t.size - 1)  # always end on the final state
    return VideoPlan(frames.astype(np.intp), float(fps), float(speed))


class _GifFrames:
    """GIF frames kept at one byte per pixel, on the first frame's palette (a few hundred RGB
    frames of a large figure would take gigabytes), written by Pillow at the end."""

    def __init__(self, path: Path, fps: float) -> None:
        self.path, self.fps = path, fps
        self.frames: list[Image.Image] = []
        self.palette: Image.Image | None = None

    def add(self, rgba: NDArray[np.uint8], size: tuple[int, int]) -> None:
        frame = Image.frombuffer("RGBA", size, rgba, "raw", "RGBA", 0, 1).convert("RGB")
        if self.palette is None:
            self.palette = _palette(frame)
        self.frames.append(frame.quantize(palette=self.palette, dither=Image.Dither.NONE))

    def close(self) -> None:
        if self.frames:
            self.frames[0].save(
                self.path, save_all=True, append_images=self.frames[1:],
                duration=round(1000 / self.fps), loop=0, optimize=False,
            )  # fmt: skip


def _palette(frame: Image.Image) -> Image.Image:
    """A palette for every frame: the first frame's colours and, whether it shows them or
    not, every state's colour and its blends with the white and band backgrounds."""
    swatches = []
    for colour in ACTIVITY_COLOURS.values():
        rgb = np.array(to_rgb(colour))
        for base in (np.ones(3), np.array(to_rgb(BAND_COLOUR)) * 0.1 + 0.9):
            for a in (1.0, 0.85, 0.6, 0.3):
                swatches.append(a * rgb + (1 - a) * base)
    strip = np.repeat(np.round(255 * np.array(swatches)).astype(np.uint8)[None], 24, axis=0)
    strip = np.repeat(strip, 24, axis=1)
    width = max(frame.width, strip.shape[1])
    sheet = Image.new("RGB", (width, frame.height + strip.shape[0]), "white")
    sheet.paste(frame, (0, 0))
    sheet.paste(Image.fromarray(strip), (0, frame.height))
    return sheet.quantize(colors=128, method=Image.Quantize.MEDIANCUT)


class _Ffmpeg:
    """Raw RGBA frames piped to ffmpeg, encoded as H.264 (yuv420p: plays everywhere)."""

    def __init__(self, path: Path, fps: float, size: tuple[int, int]) -> None:
        self.path = path
        w, h = size
        command = [
            str(rcParams["animation.ffmpeg_path"]), "-y", "-loglevel", "error",
            "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{w}x{h}", "-r", f"{fps:g}", "-i", "-",
            "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
            str(path),
        ]  # fmt: skip
        self.log = tempfile.TemporaryFile()  # noqa: SIM115 (closed in close())
        self.proc = subprocess.Popen(command, stdin=subprocess.PIPE, stderr=self.log)

    def add(self, rgba: NDArray[np.uint8], size: tuple[int, int]) -> None:
        assert self.proc.stdin is not None
        try:
            self.proc.stdin.write(rgba.tobytes())
        except BrokenPipeError:
            self.close()

    def close(self) -> None:
        if self.proc.stdin is not None and not self.proc.stdin.closed:
            with contextlib.suppress(BrokenPipeError):
                self.proc.stdin.close()
        code = self.proc.wait()
        self.log.seek(0)
        text = self.log.read().decode(errors="replace").strip()
        self.log.close()
        if code != 0:
            raise UTMError(f"ffmpeg could not write {self.path} (exit {code}): {text}")


def animate(
    view: CityView,
    out: str | Path,
    *,
    fps: float | None = None,
    speed: float | None = None,
    dpi: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> VideoPlan:
    """Write the video of ``view`` to ``out`` (``.mp4`` or ``.gif``); returns what it shows.

    The still part of the picture (tubes, axes, legend) is drawn once; each frame redraws
    only the UAVs and the title over it. ``progress(done, total)`` is called after every
    frame.

    Raises
    ------
    UTMError
        Another suffix, ffmpeg missing for an MP4 (or failing), bad fps/speed, the file
        cannot be written.
    """
    path = Path(out)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise UTMError(f"{path}: the video must be a .mp4 or a .gif file")
    if suffix == ".mp4" and not ffmpeg_available():
        raise UTMError(FFMPEG_MISSING)
    fps = DEFAULT_FPS[suffix] if fps is None else fps
    plan = plan_video(view.traj.t, fps, speed)
    fig, snap, title = _video_figure(view, dpi or DEFAULT_DPI[suffix])
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    size = canvas.get_width_height()
    total = len(plan.frames)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        sink: _GifFrames | _Ffmpeg = (
            _GifFrames(path, fps) if suffix == ".gif" else _Ffmpeg(path, fps, size)
        )
        try:
            for n, k in enumerate(plan.frames):
                counts = snap.show(int(k))
                t = float(view.traj.t[k])
                title.set_text(
                    snapshot_title(t, counts, view.traj.n_uav) + f"   (x{plan.speed:g} real time)"
                )
                canvas.restore_region(background)
                for artist in [*snap.artists(), title]:
                    fig.draw_artist(artist)
                sink.add(np.asarray(canvas.buffer_rgba()), size)
                if progress is not None:
                    progress(n + 1, total)
        finally:
            sink.close()
    except OSError as e:
        raise UTMError(f"cannot write {path}: {e.strerror or e}") from e
    return plan


def _video_figure(view: CityView, dpi: int) -> tuple[Figure, Snapshot, Text]:
    """One map beside its junction zoom, the state legend under them, laid out once (a
    layout recomputed every frame would make the picture jump)."""
    panel = 6.0
    w, h = figure_size(view, 1, 1, panel)
    fig = Figure(figsize=(w, h + 1.2), dpi=dpi, layout="constrained")
    (ax, zoom) = map_and_zoom(fig, 1, 1)[0]
    snap = Snapshot(ax, view, zoom, size=panel, animated=True)
    snap.show(0)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    fig.legend(
        handles=state_legend_handles(), loc="outside lower center", ncol=2, fontsize=8,
        frameon=False,
    )  # fmt: skip
    # The longest title the video will show, so the layout leaves room for every one.
    n = view.traj.n_uav
    widest = {s: n for s in Activity}
    title = fig.suptitle(
        snapshot_title(float(view.traj.t[-1]), widest, n) + "   (x1000 real time)", fontsize=10
    )
    FigureCanvasAgg(fig).draw()
    fig.set_layout_engine("none")
    title.set_animated(True)
    return fig, snap, title
