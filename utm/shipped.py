"""Where the shipped airspaces and scenarios are: in a source checkout, or installed with utm.

A wheel installs them as data files under ``<prefix>/share/utm/`` (see ``pyproject.toml``),
keeping the layout so that a scenario's relative path to its airspace still holds.
"""

from __future__ import annotations

import sys
from pathlib import Path

from utm.errors import UTMError

_CHECKOUT = Path(__file__).resolve().parents[1]
_INSTALLED = Path(sys.prefix) / "share" / "utm"


def shipped_file(folder: str, name: str) -> Path:
    """The path of a shipped file such as ``shipped_file("scenarios", "three_tubes.yaml")``."""
    candidates = [_CHECKOUT / folder / name, _INSTALLED / folder / name]
    for path in candidates:
        if path.is_file():
            return path
    looked = ", ".join(str(p) for p in candidates)
    raise UTMError(f"the shipped file {folder}/{name} is missing (looked in {looked})")
