"""A module as it was at an earlier git revision, loaded beside this tree's, for benchmarks that
time old against new code side by side in one process (bench_manager_batch.py, bench_pilot.py)."""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent


def module_at(base: str, path: str, name: str) -> ModuleType:
    """The module at ``path`` (from the repository's root) as it was at git revision ``base``,
    loaded as ``name``; its imports are this tree's modules."""
    source = subprocess.run(
        ["git", "-C", str(ROOT), "show", f"{base}:{path}"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    spec = importlib.util.spec_from_loader(name, loader=None)
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    exec(compile(source, f"{base}:{path}", "exec"), module.__dict__)
    return module


def host_bench_arguments(description: str, base: str, old: str) -> argparse.ArgumentParser:
    """The arguments every host benchmark shares: the old code's revision (``old`` names
    what it times), the scenario, the generated city's size, the host timed, where to start."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--base", default=base, help=f"git revision of the {old} ({base})")
    ap.add_argument("--scenario", type=Path, help="a scenario (default: a generated city)")
    ap.add_argument("--uavs", type=int, default=1000, help="UAVs of the generated city")
    ap.add_argument("--host", type=int, default=500, help="UAVs of the host timed")
    ap.add_argument("--at", type=float, default=300.0, help="scenario s to fly to first")
    return ap
