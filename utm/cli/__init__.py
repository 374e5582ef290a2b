"""The ``utm`` command line; each group of commands registers on ``app`` in its own module.

``from utm.cli import app`` (and :func:`main`, the console script) gives the application with
every command: the command modules are imported when ``app`` is first asked for, not when
this package is. A process that runs one command alone imports only its module: an agent
(``python -m agents.agent``, one per UAV of a fleet) runs ``utm.cli.agent_commands`` and would
otherwise import the simulator, the figures and the rest, about 1 s and 60 MB more each.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from utm.cli import app as _app_module

if TYPE_CHECKING:  # what ``from utm.cli import app`` gives (by __getattr__ below)
    from utm.cli.app import app

# Importing the submodule made ``app`` the module here; the name is the Typer application,
# resolved (commands registered) by __getattr__ on first use.
globals().pop("app", None)

COMMAND_MODULES = (
    "airspace_commands",
    "fleet_commands",
    "agent_commands",
    "generate_commands",
    "import_commands",
    "planning_commands",
    "report_commands",
    "router_commands",
    "sim_commands",
)
"""Modules of utm.cli whose import registers their commands on the application."""


def _full_app() -> Any:
    for name in COMMAND_MODULES:
        importlib.import_module(f"utm.cli.{name}")
    globals()["app"] = _app_module.app
    return _app_module.app


def __getattr__(name: str) -> Any:
    if name == "app":
        return _full_app()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def main() -> None:
    """Entry point of the ``utm`` console script."""
    _full_app()()


__all__ = ["app", "main"]
