"""Checks of the options several commands share: ``--out`` paths and ``--seed``.

A bad value is a usage error (exit 2, Click's ``Invalid value for '--out': ...``), found
before any work starts, not an exception after a long run.
"""

from __future__ import annotations

import os
from enum import StrEnum
from pathlib import Path

import typer

SEED_MIN = 0
"""NumPy seeds are non-negative integers."""


class RoutingChoice(StrEnum):
    """How origin/destination missions are routed (``utm sim``, ``utm generate demand``)."""

    shortest = "shortest"
    capacity = "capacity"


def _blocking_ancestor(path: Path) -> Path | None:
    """The nearest existing ancestor of ``path`` if it is not a directory (mkdir would fail)."""
    for parent in path.absolute().parents:
        if parent.exists():
            return None if parent.is_dir() else parent
    return None


def _text(value: str | os.PathLike[str]) -> str:
    # Click passes the command line's string, and a default as given (a Path).
    return os.fspath(value)


def output_directory(value: str | os.PathLike[str]) -> Path:
    """``--out DIR``: not empty, not an existing file, not under a file.

    Raises
    ------
    typer.BadParameter
        The value cannot name a directory the command could create or write into.
    """
    text = _text(value)
    if not text.strip():
        # Path("") is ".", which would write the report into the current directory.
        raise typer.BadParameter("must name a directory, got an empty path")
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise typer.BadParameter(f"{text} exists and is not a directory")
    blocking = _blocking_ancestor(path)
    if blocking is not None:
        raise typer.BadParameter(f"{text}: {blocking} is not a directory")
    return path


def output_file(value: str | os.PathLike[str]) -> Path:
    """``--out FILE``: not empty, not an existing directory, not under a file.

    An existing file is overwritten (a figure drawn again).

    Raises
    ------
    typer.BadParameter
        The value cannot name a file the command could write.
    """
    text = _text(value)
    if not text.strip():
        raise typer.BadParameter("must name a file, got an empty path")
    path = Path(text)
    if path.is_dir():
        raise typer.BadParameter(f"{text} is a directory, not a file")
    blocking = _blocking_ancestor(path)
    if blocking is not None:
        raise typer.BadParameter(f"{text}: {blocking} is not a directory")
    return path
