"""One helper for stop signals (issue 11): utm.stop_signals.StopSignals, and no signal handler
anywhere in the project that sets an Event (the pattern that hung one agent in 50)."""

from __future__ import annotations

import ast
import os
import signal
import threading
from pathlib import Path

from utm.stop_signals import StopSignals

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted([*(ROOT / "utm").rglob("*.py"), *(ROOT / "agents").rglob("*.py")])


def test_a_signal_is_a_request_and_the_previous_handlers_come_back() -> None:
    before = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)}
    first: list[int] = []
    with StopSignals(on_signal=first.append) as stop:
        assert not stop.requested
        event = stop.as_event(poll=60.0)  # the parent is not watched: a signal wakes it
        signal.raise_signal(signal.SIGTERM)
        signal.raise_signal(signal.SIGINT)
        assert stop.requested and stop.signal == signal.SIGINT
        assert event.wait(10.0)  # set by the helper thread, woken by the handler's byte
        assert first == [signal.SIGTERM]  # on_signal at the first signal only
        assert stop.wait(0.0)
    assert {s: signal.getsignal(s) for s in before} == before
    assert stop.requested  # a request stays one


def test_only_the_signals_asked_for_are_taken() -> None:
    before = signal.getsignal(signal.SIGTERM)
    with StopSignals(signals=(signal.SIGINT,)) as stop:
        assert signal.getsignal(signal.SIGTERM) is before
        assert signal.getsignal(signal.SIGINT) == stop._handle
    assert not stop.wait(0.01)


def test_outside_the_main_thread_nothing_is_installed() -> None:
    before = signal.getsignal(signal.SIGINT)
    made: list[StopSignals] = []
    worker = threading.Thread(target=lambda: made.append(StopSignals()))
    worker.start()
    worker.join()
    assert signal.getsignal(signal.SIGINT) is before and not made[0].requested


def test_a_parent_gone_is_a_request() -> None:
    assert StopSignals(exit_with_parent=os.getppid(), signals=()).requested is False
    gone = StopSignals(exit_with_parent=os.getppid() + 1_000_000, signals=())
    assert gone.requested and gone.as_event(poll=0.01).wait(10.0)


def _handlers(tree: ast.Module) -> list[tuple[str, ast.AST]]:
    """(how it is installed, the handler expression) of every ``signal.signal(sig, h)`` and
    every ``on_signal=h`` (a StopSignals hook, run in the handler) in a module."""
    found: list[tuple[str, ast.AST]] = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        if ast.unparse(func) == "signal.signal" and len(node.args) == 2:
            found.append((ast.unparse(node.args[0]), node.args[1]))
        found += [("on_signal", k.value) for k in node.keywords if k.arg == "on_signal"]
    return found


def _functions(tree: ast.Module) -> dict[str, list[ast.FunctionDef]]:
    out: dict[str, list[ast.FunctionDef]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, []).append(node)
    return out


def test_no_signal_handler_sets_an_event_and_stop_signals_have_one_helper() -> None:
    takes_stop: list[str] = []
    sets: list[str] = []
    for path in SOURCES:
        tree = ast.parse(path.read_text(), str(path))
        functions = _functions(tree)
        name = str(path.relative_to(ROOT))
        for how, handler in _handlers(tree):
            if "SIGTERM" in how or "SIGINT" in how or how == "signum":
                takes_stop.append(name)
            if isinstance(handler, ast.Lambda):
                bodies: list[ast.AST] = [handler.body]
            elif isinstance(handler, ast.Name | ast.Attribute):
                key = handler.id if isinstance(handler, ast.Name) else handler.attr
                bodies = list(functions.get(key, []))
            else:
                bodies = []
            for body in bodies:
                for call in ast.walk(body):
                    if (
                        isinstance(call, ast.Call)
                        and isinstance(call.func, ast.Attribute)
                        and call.func.attr == "set"
                    ):
                        sets.append(f"{name}: {ast.unparse(call)}")
    assert sets == []
    # SIGTERM and SIGINT are taken in one place: every other stop goes through it.
    assert set(takes_stop) == {"utm/stop_signals.py"}
