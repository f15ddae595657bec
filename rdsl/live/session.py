"""The state of one `rdsl live` session, shared by the page, the API and the watcher: the
jogged robot, and the latest evaluation of the file with its playback."""

from __future__ import annotations

import threading
from collections.abc import Callable
from pathlib import Path

from rdsl.backends.registry import RunOptions
from rdsl.live.jogging import JoggedRobot
from rdsl.live.playback import Playback
from rdsl.live.snapshot import Snapshot, evaluate
from rdsl.robots.model import RobotModel

SnapshotListener = Callable[[Snapshot, Playback | None], None]


class LiveSession:
    """The watched file, the robot and what was last made of them. `reload()` evaluates the
    file again (a new `version`) and tells the listeners; it is called by the watcher thread
    and serialised, so versions are in order."""

    def __init__(self, path: Path, model: RobotModel, backend: str = "trace",
                 options: RunOptions | None = None) -> None:
        self.path = path
        self.model = model
        self.backend = backend
        self.options = options or RunOptions()
        self.robot = JoggedRobot(model)
        self.carrier = {e.group: e.parent_group for e in model.end_effectors
                        if e.parent_group is not None}
        self._reload_lock = threading.Lock()
        self._snapshot: Snapshot | None = None
        self._playback: Playback | None = None
        self._listeners: list[SnapshotListener] = []

    @property
    def snapshot(self) -> Snapshot:
        """The latest evaluation (the first is made by `reload` at start-up)."""
        assert self._snapshot is not None, "reload() first"
        return self._snapshot

    @property
    def playback(self) -> Playback | None:
        return self._playback

    def on_reload(self, listener: SnapshotListener) -> None:
        self._listeners.append(listener)

    def reload(self) -> Snapshot:
        """Check and run the file again; the new snapshot."""
        with self._reload_lock:
            previous = self._snapshot
            version = 1 if previous is None else previous.version + 1
            snapshot = evaluate(self.path, self.model, self.backend, self.options, version,
                                previous)
            playback = None
            if snapshot.trace is not None:
                start = self.model.start_configuration(self.options.start_state)
                playback = Playback(snapshot.trace, start, self.robot.tcp_matrix, self.carrier)
            self._snapshot, self._playback = snapshot, playback
        for listener in self._listeners:
            listener(snapshot, playback)
        return snapshot
