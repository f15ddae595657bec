"""`rdsl live FILE`: start the page and the API, evaluate the file on every save, and serve
until Ctrl-C (docs/live.md).

Start-up order: the robot and the file (a bad one is a diagnostic and exit 2), the ports
(a port that is taken is exit 2, where viser alone would quietly take the next one), the
first evaluation, the page, the API; then the `page:` and `api:` lines on stdout, which a
script or test waits for, and the browser.
"""

from __future__ import annotations

import contextlib
import io
import signal
import socket
import sys
import threading
import webbrowser
from pathlib import Path
from types import FrameType

import attrs

from rdsl.backends.registry import RunOptions
from rdsl.live.session import LiveSession
from rdsl.live.snapshot import Snapshot
from rdsl.robots.model import RobotModel

DEFAULT_PORT = 8080
"""The page's port unless `--port` says otherwise; the API's is the next one."""


class LiveStartError(Exception):
    """`rdsl live` cannot start (viser missing, a port taken): the message says why (exit 2)."""


@attrs.frozen
class LiveOptions:
    """The command line of `rdsl live` after parsing."""

    file: Path
    host: str = "127.0.0.1"
    port: int = DEFAULT_PORT
    api_port: int | None = None  # None: port + 1 (a free one when port is 0)
    backend: str = "trace"
    open_browser: bool = True
    run: RunOptions = RunOptions()


def require_viser() -> None:
    """LiveStartError naming the install command when viser (the page's library) is missing."""
    try:
        import viser  # noqa: F401 - only whether it imports
    except ImportError:
        raise LiveStartError("the live page needs the viser package, which is not installed: "
                             "pip install 'rdsl[live]' (or pip install viser)") from None


def claim_port(host: str, port: int, what: str) -> int:
    """`port` if it is free on `host` (a free one if 0); LiveStartError if it is taken."""
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as probe:
        # As the servers bind: a port in TIME_WAIT (a session just stopped) is free, one
        # that something listens on is not.
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((host, port))
        except OSError as exc:
            raise LiveStartError(f"the {what} port {port} on {host} is not available "
                                 f"({exc.strerror or exc}); choose another with "
                                 f"--{'api-' if what == 'API' else ''}port") from None
        return int(probe.getsockname()[1])


def url_host(host: str) -> str:
    """The host part of a URL to a server bound to `host`: this machine's address for the
    wildcard addresses, brackets around an IPv6 address."""
    if host in ("0.0.0.0", "::", ""):
        return "127.0.0.1"
    return f"[{host}]" if ":" in host else host


def summary_line(snapshot: Snapshot) -> str:
    """One line per evaluation on stderr: `version 3: 2 errors, 1 warning; ran 4.20 s`."""
    errors = snapshot.errors
    warnings = len(snapshot.diagnostics) - errors
    parts = [f"{errors} error{'s' if errors != 1 else ''}"] if errors else ["ok"]
    if warnings:
        parts.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
    ran = ("not run" if snapshot.trace is None
           else f"ran {snapshot.trace.makespan:.2f} s of program time")
    return f"rdsl live: version {snapshot.version}: {', '.join(parts)}; {ran}"


def serve(options: LiveOptions, model: RobotModel,
          stop: threading.Event | None = None) -> int:
    """Run the session until Ctrl-C (or SIGTERM, or `stop` set); 0 when it stopped cleanly.
    Raises LiveStartError when it cannot start."""
    require_viser()
    page_port = claim_port(options.host, options.port, "page")
    api_wanted = options.api_port
    if api_wanted is None:
        api_wanted = 0 if options.port == 0 else page_port + 1
    api_port = claim_port(options.host, api_wanted, "API")

    session = LiveSession(options.file, model, options.backend, options.run)
    first = session.reload()
    print(summary_line(first), file=sys.stderr)

    import viser

    from rdsl.live.http_api import ApiServer, origins_of
    from rdsl.live.page import LivePage
    from rdsl.live.watch import SaveWatcher

    with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner of its own
        server = viser.ViserServer(host=options.host, port=page_port, verbose=False)
    if server.get_port() != page_port:  # taken between the check and viser's bind
        _quietly(server.stop)
        raise LiveStartError(f"the page port {page_port} on {options.host} was taken")
    # viser can tunnel a page to a public share URL on request: never from here.
    server.request_share_url = lambda *_, **__: None  # type: ignore[method-assign]
    page = LivePage(server, session)
    page.reloaded(first, session.playback)
    page_hosts = {url_host(options.host), "127.0.0.1", "localhost", "[::1]"}
    try:
        api = ApiServer(session, options.host, api_port,
                        allowed_hosts={options.host} - {"0.0.0.0", "::"},
                        page_origins=origins_of(page_hosts, page_port))
    except OSError as exc:
        _quietly(server.stop)
        raise LiveStartError(f"the API port {api_port} is not available ({exc})") from None
    api.start()

    def reloaded() -> None:
        print(summary_line(session.reload()), file=sys.stderr, flush=True)

    watcher = SaveWatcher(options.file, reloaded)
    watcher.start()
    shown = url_host(options.host)
    url = f"http://{shown}:{page_port}/"
    print(f"page: {url}", flush=True)
    print(f"api: http://{shown}:{api.port}/api", flush=True)
    if options.open_browser:
        webbrowser.open(url)

    stop = stop or threading.Event()
    previous = _on_terminate(stop)
    try:
        while not stop.wait(0.5):
            pass
    except KeyboardInterrupt:
        pass
    finally:
        _restore_terminate(previous)
        watcher.stop()
        page.stop()
        api.stop()
        _quietly(server.stop)
    print("rdsl live: stopped", file=sys.stderr)
    return 0


def _quietly(stop: object) -> None:
    """Stop viser without its "Server stopped" line on stdout."""
    with contextlib.redirect_stdout(io.StringIO()):
        stop()  # type: ignore[operator]


def _on_terminate(stop: threading.Event) -> object:
    """SIGTERM (a supervisor, a test) stops the session as Ctrl-C does."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def handler(signum: int, frame: FrameType | None) -> None:
        stop.set()

    return signal.signal(signal.SIGTERM, handler)


def _restore_terminate(previous: object) -> None:
    if previous is not None and threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, previous)  # type: ignore[arg-type]
