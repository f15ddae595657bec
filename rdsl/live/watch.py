"""The save watcher: polls the file's modification time and size (no dependency, works on
every file system), and calls back once per change after the writes settle."""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from pathlib import Path

POLL_SECONDS = 0.2
"""How often the file is looked at: a save shows on the page within about this long plus
the time to check and run it."""


def stamp(path: Path) -> tuple[int, int] | None:
    """(mtime in ns, size) of the file, or None if it cannot be read (mid-save, deleted)."""
    try:
        info = os.stat(path)
    except OSError:
        return None
    return info.st_mtime_ns, info.st_size


class SaveWatcher:
    """Calls `changed()` on a daemon thread whenever the file's stamp changes (a save, or
    the file appearing or disappearing) until `stop()`."""

    def __init__(self, path: Path, changed: Callable[[], None],
                 interval: float = POLL_SECONDS) -> None:
        self.path = path
        self.changed = changed
        self.interval = interval
        self._stop = threading.Event()
        self._last = stamp(path)
        self._thread = threading.Thread(target=self._loop, name="rdsl-live-watch", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)

    def _loop(self) -> None:
        while not self._stop.wait(self.interval):
            now = stamp(self.path)
            if now == self._last:
                continue
            # An editor may write in several steps: wait one more interval for it to settle.
            if self._stop.wait(self.interval):
                return
            settled = stamp(self.path)
            if settled != now:
                continue  # still being written: look again at the next poll
            self._last = settled
            self.changed()
