"""Pausing Python's cyclic garbage collector while a big file is read into objects."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def gc_paused() -> Iterator[None]:
    """Run the body with the cyclic collector off (reference counting still frees memory).

    Reading a city-sized file makes some 10^7 long-lived objects and almost no garbage cycles;
    the collector, triggered by the allocations alone, then spends half the time re-scanning
    them. It is switched back on (if it was on) when the body ends.
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
