"""``utm router``: a Zenoh router of the fleet in its own process (docs/deployment.md).

Its own module, light to import: ``utm run`` starts its routers as ``python -m
utm.fleet.run.router``, which runs this command alone (:func:`run_router`) without loading the
rest of the command line (the simulator, figures: about 2 s more at start, and a restarted
router is a failover's downtime).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated

import typer

from utm.cli.app import app, out, report_errors, run_alone
from utm.cli.endpoint_options import (
    ExitWithParentOption,
    InsecureOption,
    ReadyFdOption,
    check_endpoints,
    check_secure,
)
from utm.fleet.run.router import DEFAULT_ROUTER, RouterConfig
from utm.fleet.run.router import serve as serve_router
from utm.stop_signals import StopSignals


@app.command()
@report_errors
def router(
    listen: Annotated[
        list[str],
        typer.Option(
            help="Endpoint to listen on (repeatable): tls/HOST:PORT, or tcp/127.0.0.1:PORT "
            "with --insecure.",
            callback=check_endpoints,
        ),
    ],
    connect: Annotated[
        list[str] | None,
        typer.Option(
            help="Another router's endpoint to link to (repeatable; retried until it answers).",
            callback=check_endpoints,
        ),
    ] = None,
    name: Annotated[
        str, typer.Option(help="This router's name: the CN of its certificate.")
    ] = DEFAULT_ROUTER,
    fleet: Annotated[str, typer.Option(help="Fleet name, the key prefix utm/<fleet>/.")] = "utm",
    credentials_dir: Annotated[
        Path | None,
        typer.Option(
            "--credentials",
            help="Directory with ca.pem, fleet.json and NAME.pem, NAME.key (utm credentials).",
        ),
    ] = None,
    insecure: InsecureOption = False,
    exit_with_parent: ExitWithParentOption = None,
    ready_fd: ReadyFdOption = None,
) -> None:
    """Run a Zenoh router of the fleet apart from the manager (docs/deployment.md).

    Agents (``--mode client``) and the manager (``utm serve --connect``) are its clients;
    routers given each other's endpoints with --connect form a mesh. It enforces the fleet's
    access-control rules on everything it receives.
    """
    check_secure([*listen, *(connect or [])], insecure, "--listen/--connect")
    if not insecure and credentials_dir is None:
        raise typer.BadParameter(
            "a router of a secure fleet needs its certificate (or --insecure on loopback)",
            param_hint="--credentials",
        )
    stop = StopSignals(exit_with_parent)  # before the session: no signal finds it unhandled
    config = RouterConfig(
        name=name,
        listen=tuple(listen),
        connect=tuple(connect or ()),
        fleet=fleet,
        credentials=None if insecure else credentials_dir,
    )

    def stopped(timeout: float) -> bool:
        return stop.wait(timeout)

    out.print(f"router {name} on {', '.join(listen)}, fleet {fleet!r} (Ctrl-C to stop)")
    serve_router(config, stopped, ready_fd=ready_fd)


def run_router(argv: Sequence[str] | None = None) -> int:
    """``utm router`` alone: ``python -m utm.fleet.run.router`` (what ``utm run`` starts)."""
    return run_alone(router, "router", "python -m utm.fleet.run.router", argv)
