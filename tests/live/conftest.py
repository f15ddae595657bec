"""One real `rdsl live` session for the tests of this folder: a subprocess on free ports,
serving a small program in a temporary folder, stopped by SIGINT (Ctrl-C) after the last test."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import attrs
import pytest

PROGRAM = """\
Object block = box([0.35, 0.15, 0.02, 0, 0, 0], 0.04, 0.04, 0.04)
Object table = fixedBox([0.35, 0, -0.02, 0, 0, 0], 0.5, 0.7, 0.04)
left_arm.moveTo(<10, -120, 130, 30, 0, 40, 0>)
right_arm.moveTo(<-10, -120, -130, 30, 0, 40, 0>)
"""
START_SECONDS = 90.0


@attrs.frozen
class Answer:
    status: int
    body: dict


@attrs.define
class LiveServer:
    process: subprocess.Popen[str]
    file: Path
    page: str
    api: str
    stderr: Path

    def request(self, method: str, path: str, body: object = None, *, raw: bytes | None = None,
                headers: dict[str, str] | None = None) -> Answer:
        """`method /api<path>` with a JSON `body` (or `raw` bytes); the status and JSON."""
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        request = urllib.request.Request(self.api + path, data=data, method=method,
                                         headers=headers or {})
        if data is not None:
            request.add_header("Content-Type", "application/json")
        try:
            with urllib.request.urlopen(request, timeout=30) as answer:
                return Answer(answer.status, json.loads(answer.read()))
        except urllib.error.HTTPError as error:
            return Answer(error.code, json.loads(error.read()))

    def get(self, path: str, **kwargs: object) -> Answer:
        return self.request("GET", path, **kwargs)  # type: ignore[arg-type]

    def post(self, path: str, body: object = None, **kwargs: object) -> Answer:
        return self.request("POST", path, body, **kwargs)  # type: ignore[arg-type]

    def wait_for_version(self, version: int, timeout: float = 30.0) -> dict:
        """The state once the session has evaluated the file `version` times."""
        deadline = time.monotonic() + timeout
        while True:
            state = self.get("/state").body
            if state["version"] >= version or time.monotonic() > deadline:
                return state
            time.sleep(0.1)


def start_live(tmp: Path, *args: str) -> LiveServer:
    """Start `rdsl live` on a program in `tmp` and wait for its `page:` and `api:` lines."""
    file = tmp / "cell.rdsl"
    file.write_text(PROGRAM)
    stderr = tmp / "live.stderr"
    process = subprocess.Popen(
        [sys.executable, "-m", "rdsl", "live", str(file), "--no-browser", "--port", "0", *args],
        stdout=subprocess.PIPE, stderr=stderr.open("w"), text=True)
    found: dict[str, str] = {}

    def read() -> None:
        assert process.stdout is not None
        for line in process.stdout:
            key, _, value = line.strip().partition(": ")
            if key in ("page", "api"):
                found[key] = value

    threading.Thread(target=read, daemon=True).start()
    deadline = time.monotonic() + START_SECONDS
    while len(found) < 2:
        if process.poll() is not None or time.monotonic() > deadline:
            process.kill()
            raise AssertionError(f"rdsl live did not start: {stderr.read_text()}")
        time.sleep(0.1)
    return LiveServer(process, file, found["page"], found["api"], stderr)


def stop_live(server: LiveServer) -> str:
    """SIGINT, as Ctrl-C stops it; the exit code must be 0. Its stderr."""
    server.process.send_signal(signal.SIGINT)
    assert server.process.wait(timeout=30) == 0
    return server.stderr.read_text()


@pytest.fixture(scope="session")
def live(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    server = start_live(tmp_path_factory.mktemp("live"))
    yield server
    err = stop_live(server)
    assert "Traceback" not in err, err
    assert "rdsl live: stopped" in err
