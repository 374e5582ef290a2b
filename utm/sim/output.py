"""Writing a simulation's report: metrics.json, the trajectory files and the figures."""

from __future__ import annotations

from pathlib import Path

from utm.report.figures import write_figures
from utm.report.metrics import write_metrics
from utm.sim.engine import SimResult


def write_report(result: SimResult, directory: str | Path, *, figures: bool = True) -> list[Path]:
    """Write ``metrics.json``, ``trajectories.npz``, ``routes.json`` and (optionally) the
    figures ``motion.png``, ``distance.png``, ``speed.png`` into ``directory``.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(directory)
    written = [write_metrics(result.metrics, out)]
    written.extend(result.trajectories.save(out))
    if figures:
        written.extend(write_figures(result.trajectories, result.scenario.airspace, out))
    return written
