"""The ``utm`` command line; each group of commands registers on ``app`` in its own module."""

from __future__ import annotations

# Importing the modules registers their commands on ``app``.
from utm.cli import airspace_commands as _airspace_commands  # noqa: F401
from utm.cli import fleet_commands as _fleet_commands  # noqa: F401
from utm.cli import generate_commands as _generate_commands  # noqa: F401
from utm.cli import import_commands as _import_commands  # noqa: F401
from utm.cli import planning_commands as _planning_commands  # noqa: F401
from utm.cli import report_commands as _report_commands  # noqa: F401
from utm.cli import sim_commands as _sim_commands  # noqa: F401
from utm.cli.app import app


def main() -> None:
    """Entry point of the ``utm`` console script."""
    app()
