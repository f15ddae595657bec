"""Pausing Python's cyclic garbage collector while a tree is built or attributed.

Building a tree (and attributing it) allocates many long-lived objects (nodes, memo entries)
and no cyclic garbage: the collector would only walk the growing tree again and again (a
third of the time of parsing a large file, up to half of checking a large program).
Reference counting still frees everything else meanwhile.

    with collector_paused(tenure_after=True):
        tree = build()
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator


def tenure() -> None:
    """Move every object the cyclic collector tracks into its oldest generation without
    scanning them (`gc.freeze()`, then `gc.unfreeze()`). A freshly built tree survives; left
    in the youngest generation it would be scanned once there and once more in the middle
    one on its way (10-15% of checking a 100,000-line program, more than linearly in its
    size). Objects in the oldest generation are collected by its collections as usual, so
    nothing is kept longer than by any long-lived object. Skipped when the process has frozen
    objects itself (`gc.freeze` is its own, and `unfreeze` would undo it)."""
    if gc.get_freeze_count() == 0:
        gc.freeze()
        gc.unfreeze()


@contextlib.contextmanager
def collector_paused(tenure_after: bool = False) -> Iterator[None]:
    """Disable the cyclic collector inside the block, and enable it again afterwards if it
    was enabled before. `tenure_after`: on the way out (an exception included), first
    `tenure` what the block built."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if tenure_after:
            tenure()
        if was_enabled:
            gc.enable()
