"""The ``utm`` command line. Each group of commands lives in its own module and registers on ``app``."""

from __future__ import annotations

from utm.cli.app import app

# Importing the modules registers their commands on ``app``.
from utm.cli import airspace_commands as _airspace_commands  # noqa: F401, E402
from utm.cli import sim_commands as _sim_commands  # noqa: F401, E402
from utm.cli import fleet_commands as _fleet_commands  # noqa: F401, E402
from utm.cli import planning_commands as _planning_commands  # noqa: F401, E402


def main() -> None:
    """Entry point of the ``utm`` console script."""
    app()
