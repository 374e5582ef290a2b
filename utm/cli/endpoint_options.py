"""Options of the commands that open fleet sessions (``utm serve``, ``utm router``, ``utm run``):
the endpoints they take and the --insecure switch, with their checks. Light to import: a
router process started alone (``python -m utm.fleet.run.router``) reads them."""

from __future__ import annotations

from typing import Annotated

import typer

from utm.errors import FleetError
from utm.fleet.wire.zenoh_config import is_loopback, split_endpoint

InsecureOption = Annotated[
    bool,
    typer.Option(
        "--insecure",
        help="Plain TCP on loopback without certificates or access control (anyone on this "
        "host can join the fleet): only to compare with the default mutual TLS.",
    ),
]


def check_endpoints(values: list[str] | None) -> list[str] | None:
    """Typer callback: each endpoint well formed (a usage error if not)."""
    for value in values or ():
        try:
            split_endpoint(value)
        except FleetError as error:
            raise typer.BadParameter(str(error)) from None
    return values


def check_secure(endpoints: list[str], insecure: bool, what: str) -> None:
    """A usage error unless every endpoint is ``tls/`` (or ``tcp/`` loopback with insecure)."""
    for endpoint in endpoints:
        kind, host, _port = split_endpoint(endpoint)
        if insecure and (kind != "tcp" or not is_loopback(host)):
            raise typer.BadParameter(
                f"--insecure takes only tcp/ loopback endpoints, not {endpoint}",
                param_hint=what,
            )
        if not insecure and kind != "tls":
            raise typer.BadParameter(
                f"{endpoint}: the fleet's sessions are mutual TLS, use tls/HOST:PORT",
                param_hint=what,
            )


ExitWithParentOption = Annotated[
    int | None,
    typer.Option(
        metavar="PID",
        hidden=True,
        help="Stop when process PID (the runner that started this one) is no longer the parent.",
    ),
]
"""A process the runner starts (manager, router) stops with the runner."""

ReadyFdOption = Annotated[
    int | None, typer.Option(hidden=True, help="Pipe told 'ready' once listening (runner).")
]
"""The runner's pipe, told 'ready' once the process listens."""
