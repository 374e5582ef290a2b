"""The Typer application and the one place where errors become text and exit codes.

Exit codes scripts can rely on: 0 success, 1 invalid input or a failed run, 2 wrong usage
(Typer's own), 130 interrupted.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import ParamSpec, TypeVar

import typer
from rich.console import Console
from rich.markup import escape

from utm.errors import InputError, UTMError

app = typer.Typer(
    name="utm",
    help="UAV traffic manager: virtual tubes, routing, fast-time simulation, Zenoh agents.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

out = Console(soft_wrap=True)  # a long line stays one line when piped to a script
err = Console(stderr=True, soft_wrap=True)

EXIT_INVALID = 1

P = ParamSpec("P")
R = TypeVar("R")


def report_errors(command: Callable[P, R]) -> Callable[P, R]:
    """Turn a UTMError raised by ``command`` into a message on stderr and exit code 1."""

    @functools.wraps(command)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return command(*args, **kwargs)
        except InputError as e:
            for problem in e.problems:
                err.print(
                    f"[red]error:[/red] {escape(str(problem))}", highlight=False, soft_wrap=True
                )
            n = len(e.problems)
            err.print(f"{n} problem{'s' if n != 1 else ''} found", highlight=False, soft_wrap=True)
            raise typer.Exit(EXIT_INVALID) from None
        except UTMError as e:
            err.print(f"[red]error:[/red] {escape(str(e))}", highlight=False, soft_wrap=True)
            raise typer.Exit(EXIT_INVALID) from None
        except KeyboardInterrupt:
            err.print("interrupted")
            raise typer.Exit(130) from None

    return wrapper


def run_alone(
    command: Callable[..., None], name: str, prog: str, argv: Sequence[str] | None
) -> int:
    """``utm NAME`` (``command``) on ``argv`` as its own program ``prog``, the way ``utm run``
    starts its managers and routers; the exit code (2: wrong usage)."""
    alone = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
    alone.command(name=name)(command)
    try:
        typer.main.get_command(alone).main(
            args=list(argv) if argv is not None else None, prog_name=prog
        )
    except SystemExit as done:
        return done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
    return 0
