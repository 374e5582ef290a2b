"""The manager's close while Zenoh's threads still publish its status.

Under load a 1,000-UAV run's manager.log ended in ``RuntimeError: Already borrowed`` at
``self._publisher.undeclare()``: a liveliness callback (``_on_alive`` publishes the status at
once) was inside the publisher's ``put`` when ``close`` undeclared it. The publisher here
behaves as the binding's borrow check does: undeclaring it during a put raises.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

from tests.fleet_support import free_port, write_scenario
from utm.fleet.manager.service import Manager, ManagerConfig
from utm.scenario import load_scenario


class _Borrowed:
    """A status publisher whose put takes a while and whose undeclare, during a put, raises
    as a PyO3 object borrowed by another thread does."""

    def __init__(self, real: object) -> None:
        self.real = real
        self.in_put = threading.Event()  # a put has begun
        self.borrowed = 0  # puts under way
        self.lock = threading.Lock()
        self.puts = 0
        self.undeclared = False

    def put(self, payload: bytes) -> None:
        if self.undeclared:
            raise RuntimeError("put on an undeclared publisher")
        with self.lock:
            self.borrowed += 1
        self.in_put.set()
        time.sleep(0.02)
        with self.lock:
            self.borrowed -= 1
            self.puts += 1

    def undeclare(self) -> None:
        if self.borrowed:
            raise RuntimeError("Already borrowed")
        self.undeclared = True
        self.real.undeclare()  # type: ignore[attr-defined]


def test_close_waits_for_a_status_put_of_another_thread(tmp_path: Path) -> None:
    scenario = write_scenario(tmp_path)
    config = ManagerConfig(
        scenario=scenario, log=tmp_path / "fleet.sqlite", listen=f"tcp/127.0.0.1:{free_port()}"
    )
    manager = Manager(config, load_scenario(scenario))
    manager.open()
    fake = _Borrowed(manager._publisher)
    manager._publisher = fake  # type: ignore[assignment]
    errors: list[BaseException] = []
    done = threading.Event()

    def callbacks() -> None:  # as _on_alive on Zenoh's thread: the status, again and again
        try:
            while not done.is_set():
                manager.publish_status()
        except BaseException as error:  # reported by the test below
            errors.append(error)

    thread = threading.Thread(target=callbacks)
    thread.start()
    try:
        assert fake.in_put.wait(5.0)  # close comes while a put is under way
        manager.close()
    finally:
        done.set()
        thread.join(5.0)
    assert not errors, errors
    assert fake.undeclared and fake.puts >= 2
    manager.publish_status()  # after close: nothing to publish on, no error
