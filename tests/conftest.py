"""Shared fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def root() -> Path:
    """The repository root (where airspaces/ and scenarios/ live)."""
    return ROOT


FLEET_SOURCES = ("agents.agent", "utm.fleet.manager", "utm.fleet.router")
"""Modules whose functions or classes in a test module make it a fleet test."""


def _is_fleet_module(module: object) -> bool:
    """Whether a test module works with real fleet parts: it imports zenoh, the agent, the
    manager or the routers, or checks for processes left behind (it starts some)."""
    names = vars(module)
    if "zenoh" in names or "wait_no_descendants" in names:
        return True
    for value in names.values():
        source = getattr(value, "__module__", None) or getattr(value, "__name__", "")
        if isinstance(source, str) and source.startswith(FLEET_SOURCES):
            return True
    return False


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark every test of a fleet module ``fleet`` (``pytest -m "not fleet"``: unit tests only)."""
    seen: dict[object, bool] = {}
    for item in items:
        module = getattr(item, "module", None)
        if module is None:
            continue
        if module not in seen:
            seen[module] = _is_fleet_module(module)
        if seen[module]:
            item.add_marker(pytest.mark.fleet)


def pytest_sessionstart(session: pytest.Session) -> None:
    """Compile the law's numba kernels once, before any test starts agent processes.

    The kernels are cached on disk (``cache=True``): in a fresh checkout the first process to
    call them compiles them (about 3 s of CPU). Doing it here keeps that out of tests that
    start several agents at once and time them.
    """
    from utm.control.kernel import warm_up

    warm_up()
