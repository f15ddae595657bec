"""The editor's side of `rdsl live`: ask a running live session for a component's pose, for
the code actions "Insert current pose of `C`" and "Insert current joints of `C`".

The session's HTTP API (docs/live.md, issue 14) is at a URL such as
`http://127.0.0.1:8081/api`, which `rdsl live` prints as its `api:` line; the editor gives it
as the setting `rdsl.liveApi` or `rdsl lsp --live-api URL`. Two requests are used:

    GET {api}                  {"components": [...], "chains": [...], ...}: the session is up
    GET {api}/pose/<component> {"cvector": [x, y, z, roll, pitch, yaw] | null,
                                "jvector": [...], "text": "[...]", "joints_text": "<...>"}

(`cvector` in metres and degrees, `jvector` in degrees and metres, `text` the CVector literal,
or the JVector literal for a component without a TCP; `joints_text`, when given, the
JVector literal.) Every failure (no session, a refused or malformed answer, a URL that is not
http) is a `LiveProblem` with a message for the user, never an exception: the server then
offers no live action, or says why the chosen one cannot be inserted.
"""

from __future__ import annotations

import json
import math
import urllib.error
import urllib.request
from collections.abc import Sequence
from typing import Any
from urllib.parse import quote, urlsplit

import attrs

TIMEOUT = 1.0
"""Seconds to wait for the session (a local server answers in milliseconds; a session busy
running a program on save still answers its API from another thread)."""

MAX_ANSWER = 1 << 20
"""Bytes read at most from an answer (a pose is a few hundred)."""


@attrs.frozen
class LiveProblem:
    """Why the live session could not be asked (a message for the user)."""

    message: str


@attrs.frozen
class Session:
    """What a live session offers: its components, and those that are chains (have a TCP:
    a pose, not only joints)."""

    api: str
    components: tuple[str, ...]
    chains: tuple[str, ...]


@attrs.frozen
class Pose:
    """A component's current pose as program literals: `cvector` (None for a component
    without a TCP) and `jvector`."""

    component: str
    cvector: str | None
    jvector: str


def _number(value: float) -> str:
    """A number as a literal: at most four decimals, no trailing zeros, no `-0`."""
    text = f"{round(value, 4):.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _numbers(value: object, length: int | None) -> tuple[float, ...] | None:
    if not isinstance(value, list) or (length is not None and len(value) != length):
        return None
    if not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
               for v in value):
        return None
    return tuple(float(v) for v in value)


def checked_api(url: str | None) -> str | LiveProblem | None:
    """The API URL without a trailing slash; None when none is set; a problem when it is
    not an http(s) URL (a `file:` URL must not be read)."""
    if url is None or not url.strip():
        return None
    url = url.strip().rstrip("/")
    parts = urlsplit(url)
    if parts.scheme not in ("http", "https") or not parts.netloc:
        return LiveProblem(f"the live API must be an http URL such as "
                           f"http://127.0.0.1:8081/api (the `api:` line of `rdsl live`), "
                           f"not {url!r}")
    return url


def _get(url: str, timeout: float) -> Any:
    """The JSON answer of GET `url`, or a LiveProblem."""
    request = urllib.request.Request(url, headers={"Accept": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=timeout) as answer:  # noqa: S310 - http(s) only (checked_api)
            body = answer.read(MAX_ANSWER)
    except urllib.error.HTTPError as exc:
        detail = ""
        try:
            detail = str(json.loads(exc.read(MAX_ANSWER)).get("error", ""))
        except Exception:  # noqa: BLE001 - the error's body is only a detail
            detail = ""
        return LiveProblem(f"the rdsl live session refused GET {url}: {exc.code}"
                           + (f" ({detail})" if detail else ""))
    except (urllib.error.URLError, OSError, ValueError) as exc:
        reason = getattr(exc, "reason", exc)
        return LiveProblem(f"no rdsl live session answers at {url} ({reason}); start one with "
                           "`rdsl live FILE` and set rdsl.liveApi to its `api:` URL")
    try:
        return json.loads(body)
    except ValueError:
        return LiveProblem(f"the answer of GET {url} is not JSON: is it an rdsl live API?")


def session(api: str, timeout: float = TIMEOUT) -> Session | LiveProblem:
    """What the session at `api` offers (GET {api})."""
    found = _get(api, timeout)
    if isinstance(found, LiveProblem):
        return found
    components = found.get("components") if isinstance(found, dict) else None
    chains = found.get("chains", []) if isinstance(found, dict) else None
    if not isinstance(components, list) or not isinstance(chains, list) or \
            not all(isinstance(c, str) for c in [*components, *chains]):
        return LiveProblem(f"the answer of GET {api} lists no components: is it an rdsl "
                           "live API?")
    return Session(api, tuple(components), tuple(chains))


def pose(api: str, component: str, timeout: float = TIMEOUT) -> Pose | LiveProblem:
    """The current pose of `component` in the session at `api` (GET {api}/pose/<component>)."""
    url = f"{api}/pose/{quote(component, safe='')}"
    found = _get(url, timeout)
    if isinstance(found, LiveProblem):
        return found
    if not isinstance(found, dict):
        return LiveProblem(f"the answer of GET {url} is not a pose")
    joints = _numbers(found.get("jvector"), None)
    cvector = found.get("cvector")
    numbers = None if cvector is None else _numbers(cvector, 6)
    if joints is None or (cvector is not None and numbers is None):
        return LiveProblem(f"the answer of GET {url} is not a pose (it needs \"jvector\", a "
                           "list of numbers, and \"cvector\", six numbers or null)")
    text, joints_text = found.get("text"), found.get("joints_text")
    if numbers is None:
        pose_text = None
    elif isinstance(text, str) and text.startswith("["):
        pose_text = text
    else:
        pose_text = literal(numbers, "[", "]")
    if not (isinstance(joints_text, str) and joints_text.startswith("<")):
        joints_text = text if isinstance(text, str) and text.startswith("<") else \
            literal(joints, "<", ">")
    return Pose(component, pose_text, joints_text)


def literal(values: Sequence[float], opening: str, closing: str) -> str:
    """`[0.3, 0.1, 0.2, 180, 0, 90]` or `<0, -130, 135>` from numbers in program units."""
    return opening + ", ".join(_number(v) for v in values) + closing
