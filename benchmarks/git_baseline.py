"""A module as it was at an earlier git revision, loaded beside this tree's, for benchmarks that
time old against new code side by side in one process (bench_manager_batch.py, bench_pilot.py)."""

from __future__ import annotations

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
