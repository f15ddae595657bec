"""The HTTP API of `rdsl live` (docs/live.md), for editors and tests, on its own port.

    GET  /api                      what is here: the endpoints and the components
    GET  /api/pose/<component>     the jogged pose (also `/api/pose?component=<component>`)
    POST /api/jog                  {"component", "pose": [6 numbers]} or {"component", "joints"}
    GET  /api/state                {"version", "diagnostics", "trace"}

Answers are JSON. A malformed or wrongly typed request is 400, an unknown component or path
404, a body over `MAX_BODY_BYTES` 413, a jog the robot cannot do 422 (`{"error": message}`
each); no request stops the server. Against DNS rebinding (a web page whose host name
resolves to 127.0.0.1), a request whose `Host` is not this server's own address, or whose
`Origin` (sent by browsers) is not this server's or the page's, is refused with 403. The API
reads and jogs only: it never writes the user's file (the editor inserts the text).
"""

from __future__ import annotations

import json
import math
import socket
import threading
from collections.abc import Iterable
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any
from urllib.parse import parse_qs, unquote, urlsplit

from rdsl.live.jogging import JogRefused, UnknownComponent
from rdsl.live.session import LiveSession

MAX_BODY_BYTES = 64 * 1024
"""Larger request bodies are refused with 413 (a jog is a few hundred bytes)."""

LOCAL_NAMES = ("127.0.0.1", "localhost", "[::1]")


class ApiProblem(Exception):
    """A request refused with `status` and a message (the JSON `error`)."""

    def __init__(self, status: HTTPStatus, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


class ApiServer(ThreadingHTTPServer):
    """The API's server: one thread per request, daemon threads (Ctrl-C need not wait)."""

    daemon_threads = True

    def __init__(self, session: LiveSession, host: str, port: int,
                 allowed_hosts: Iterable[str] = (), page_origins: Iterable[str] = ()) -> None:
        if ":" in host:  # an IPv6 address (`--host ::1`)
            self.address_family = socket.AF_INET6
        super().__init__((host, port), ApiHandler)
        self.session = session
        names = {*LOCAL_NAMES, *(f"[{h}]" if ":" in h else h for h in allowed_hosts)}
        self.allowed_hosts = {f"{n}:{self.port}" for n in names}
        self.allowed_origins = {f"http://{h}" for h in self.allowed_hosts} | set(page_origins)
        self._thread: threading.Thread | None = None

    @property
    def port(self) -> int:
        return int(self.server_address[1])

    def start(self) -> None:
        self._thread = threading.Thread(target=self.serve_forever, name="rdsl-live-api",
                                        daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self.shutdown()
        self.server_close()


def origins_of(hosts: Iterable[str], port: int) -> set[str]:
    """The `Origin` values of a page served at `hosts` on `port`."""
    return {f"http://{h}:{port}" for h in hosts}


class ApiHandler(BaseHTTPRequestHandler):
    server: ApiServer
    server_version = "rdsl-live"
    protocol_version = "HTTP/1.1"

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - the base's name
        """Quiet: the terminal shows the page's and API's addresses, not every request."""

    def do_GET(self) -> None:
        self._answer(self._get)

    def do_POST(self) -> None:
        self._answer(self._post)

    def do_PUT(self) -> None:
        self._answer(self._not_allowed)

    do_DELETE = do_PATCH = do_PUT

    # --- dispatch ---------------------------------------------------------------------

    def _answer(self, route: Any) -> None:
        try:
            self._check_origin()
            status, body = route()
        except ApiProblem as problem:
            status, body = problem.status, {"error": problem.message}
        except UnknownComponent as exc:
            status, body = HTTPStatus.NOT_FOUND, {"error": exc.message}
        except JogRefused as exc:
            status, body = HTTPStatus.UNPROCESSABLE_ENTITY, {"error": str(exc)}
        self._send(status, body)

    def _send(self, status: HTTPStatus, body: object) -> None:
        data = json.dumps(body).encode("utf-8")
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.send_header("Cache-Control", "no-store")
        if status >= 400:
            self.close_connection = True  # an unread body may be left on the connection
            self.send_header("Connection", "close")
        self.end_headers()
        self.wfile.write(data)

    def _check_origin(self) -> None:
        host = (self.headers.get("Host") or "").strip().lower()
        if host not in self.server.allowed_hosts:
            raise ApiProblem(HTTPStatus.FORBIDDEN, f"refused: Host {host!r} is not this "
                             "server's address (rdsl live answers only local requests)")
        origin = self.headers.get("Origin")
        if origin is not None and origin.strip().lower() not in self.server.allowed_origins:
            raise ApiProblem(HTTPStatus.FORBIDDEN, f"refused: Origin {origin!r} is not this "
                             "server's or its page's")

    def _path(self) -> tuple[list[str], dict[str, list[str]]]:
        parts = urlsplit(self.path)
        segments = [unquote(s) for s in parts.path.split("/") if s]
        if segments[:1] != ["api"]:
            raise ApiProblem(HTTPStatus.NOT_FOUND, f"no such path {parts.path!r}; the API is "
                             "under /api")
        return segments[1:], parse_qs(parts.query)

    def _not_allowed(self) -> tuple[HTTPStatus, object]:
        self._path()
        raise ApiProblem(HTTPStatus.METHOD_NOT_ALLOWED, f"{self.command} is not served here")

    # --- GET --------------------------------------------------------------------------

    def _get(self) -> tuple[HTTPStatus, object]:
        session = self.server.session
        segments, query = self._path()
        if not segments:
            return HTTPStatus.OK, {
                "endpoints": ["GET /api/pose/<component>", "POST /api/jog", "GET /api/state"],
                "robot": session.model.name, "components": list(session.robot.components),
                "chains": list(session.robot.chains), "file": str(session.path)}
        if segments == ["state"]:
            return HTTPStatus.OK, session.snapshot.state_json()
        if segments[0] == "pose" and len(segments) <= 2:
            if len(segments) == 2:
                component = segments[1]
            else:
                given = query.get("component")
                if not given or len(given) != 1:
                    raise ApiProblem(HTTPStatus.BAD_REQUEST, "say which component: "
                                     "/api/pose/<component>")
                component = given[0]
            return HTTPStatus.OK, session.robot.pose(component).to_json()
        raise ApiProblem(HTTPStatus.NOT_FOUND, f"no such path {self.path!r}")

    # --- POST -------------------------------------------------------------------------

    def _post(self) -> tuple[HTTPStatus, object]:
        segments, _ = self._path()
        if segments != ["jog"]:
            if segments in (["state"], ["pose"]) or segments[:1] == ["pose"] or not segments:
                raise ApiProblem(HTTPStatus.METHOD_NOT_ALLOWED, "POST is only for /api/jog")
            raise ApiProblem(HTTPStatus.NOT_FOUND, f"no such path {self.path!r}")
        request = self._json_body()
        robot = self.server.session.robot
        component = request.get("component")
        if not isinstance(component, str):
            raise ApiProblem(HTTPStatus.BAD_REQUEST, "\"component\" must be a string")
        has_pose, has_joints = "pose" in request, "joints" in request
        if has_pose == has_joints:
            raise ApiProblem(HTTPStatus.BAD_REQUEST,
                             "give exactly one of \"pose\" (a CVector) and \"joints\" (a JVector)")
        if component not in robot.components:
            raise UnknownComponent(component, robot.components)
        if has_pose:
            pose = _numbers(request["pose"], "pose", 6)
            return HTTPStatus.OK, robot.jog_pose(component, pose).to_json()
        joints = _numbers(request["joints"], "joints", None)
        return HTTPStatus.OK, robot.jog_joints(component, joints).to_json()

    def _json_body(self) -> dict[str, Any]:
        length_text = self.headers.get("Content-Length")
        if length_text is None or not length_text.strip().isdigit():
            raise ApiProblem(HTTPStatus.BAD_REQUEST, "a JSON body with a Content-Length "
                             "is needed")
        length = int(length_text)
        if length > MAX_BODY_BYTES:
            raise ApiProblem(HTTPStatus.REQUEST_ENTITY_TOO_LARGE,
                             f"the body is {length:,} bytes; at most {MAX_BODY_BYTES:,}")
        raw = self.rfile.read(length)
        try:
            request = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ApiProblem(HTTPStatus.BAD_REQUEST, f"the body is not JSON: {exc}") from None
        if not isinstance(request, dict):
            raise ApiProblem(HTTPStatus.BAD_REQUEST, "the body must be a JSON object")
        return request


def _numbers(value: object, key: str, count: int | None) -> list[float]:
    """A JSON list of finite numbers (of `count` of them, if given), or 400."""
    if (not isinstance(value, list) or (count is not None and len(value) != count)
            or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
            or not all(math.isfinite(v) for v in value)):
        wanted = f"{count} numbers" if count is not None else "a list of numbers"
        raise ApiProblem(HTTPStatus.BAD_REQUEST, f"\"{key}\" must be {wanted}")
    return [float(v) for v in value]
