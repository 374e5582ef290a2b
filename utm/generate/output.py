"""Writing generated files: the airspace layout of ``utm.airspace.dump``, through libyaml."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from utm.airspace.dump import airspace_document
from utm.airspace.model import Airspace
from utm.errors import UTMError

# libyaml's emitter when PyYAML has it: a city-sized file is written ~10x faster.
_Dumper: Any = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def write_yaml(document: Any, path: str | Path, header: str = "") -> None:
    """Write plain data as YAML (flow style for the innermost mappings, one per line).

    Raises
    ------
    UTMError
        If the file cannot be written.
    """
    text = yaml.dump(
        document,
        Dumper=_Dumper,
        sort_keys=False,
        allow_unicode=True,
        default_flow_style=None,
        width=1_000_000,
    )
    try:
        Path(path).write_text(header + text, encoding="utf-8")
    except OSError as e:
        raise UTMError(f"cannot write {path}: {e.strerror or e}") from e


def write_generated_airspace(airspace: Airspace, path: str | Path, header: str = "") -> None:
    """Write ``airspace`` to ``path`` in the airspace format (loads back equal)."""
    write_yaml(airspace_document(airspace), path, header)
