"""One command line for a router: ``utm router``, which ``python -m utm.fleet.run.router`` (how
``utm run`` starts its routers) runs alone (issue 11: the router had a second, argparse command
line), and light to start (a restarted router is a failover's downtime)."""

from __future__ import annotations

import subprocess
import sys

import typer

from utm.cli.router_commands import router, run_router


def test_the_module_runs_utm_router_with_its_checks() -> None:
    # Usage errors (2) as `utm router` gives them: plain TCP needs --insecure, TLS a certificate.
    assert run_router(["--listen", "tcp/127.0.0.1:7447"]) == 2
    assert run_router(["--listen", "tls/127.0.0.1:7447"]) == 2
    assert run_router(["--listen", "tcp/127.0.0.1:nope", "--insecure"]) == 2
    assert run_router(["--help"]) == 0


def test_the_runners_options_are_hidden_options_of_utm_router() -> None:
    alone = typer.Typer()
    alone.command()(router)
    options = {p.name: p for p in typer.main.get_command(alone).params}
    for name in ("ready_fd", "exit_with_parent"):
        assert getattr(options[name], "hidden", False), name
    assert {"listen", "connect", "name", "fleet", "credentials_dir", "insecure"} <= set(options)


def test_a_router_process_loads_no_simulator_or_figures() -> None:
    code = (
        "import sys, utm.fleet.run.router, utm.cli.router_commands; "
        "print(sorted(m for m in ('utm.sim', 'matplotlib', 'utm.cli.fleet_commands', "
        "'utm.report') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
