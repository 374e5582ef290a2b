"""The one exception tree of utm. Library code raises these; only the CLI prints them."""

from __future__ import annotations

from dataclasses import dataclass


class UTMError(Exception):
    """Base class of every error utm raises on purpose."""


@dataclass(frozen=True, slots=True)
class Problem:
    """One thing wrong with an input file.

    ``place`` is a path into the document such as ``tubes[3].half_width``; ``line`` and
    ``column`` are 1-based where YAML gives them.
    """

    file: str
    place: str
    message: str
    line: int | None = None
    column: int | None = None

    def __str__(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        place = f" {self.place}:" if self.place else ""
        return f"{where}:{place} {self.message}"


class InputError(UTMError, ValueError):
    """An input file is malformed; ``problems`` lists every problem found, not the first."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class AirspaceError(InputError):
    """An airspace file is malformed or inconsistent."""


class ScenarioError(InputError):
    """A scenario file is malformed or inconsistent."""


class NoRouteError(UTMError, LookupError):
    """No sequence of tubes leads from ``origin`` to ``destination``."""

    def __init__(self, origin: str, destination: str, reason: str = "") -> None:
        self.origin = origin
        self.destination = destination
        detail = f": {reason}" if reason else ""
        super().__init__(f"no route from node {origin!r} to node {destination!r}{detail}")


class UnknownNameError(UTMError, KeyError):
    """A node or tube id that the airspace does not have."""

    def __init__(self, kind: str, name: str, known: list[str]) -> None:
        self.kind = kind
        self.name = name
        hint = ", ".join(sorted(known)[:10])
        more = " ..." if len(known) > 10 else ""
        super().__init__(f"unknown {kind} {name!r} (known: {hint}{more})")

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


class ParameterError(UTMError, ValueError):
    """Control or vehicle parameters that the law cannot work with."""


class FleetError(UTMError, RuntimeError):
    """A fleet run could not start or went wrong (port in use, agent failed to start...)."""
