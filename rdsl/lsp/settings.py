"""Which robot a document is checked against: its first-line comment, else the settings.

A document that starts with `// robot: panda` is checked against that robot of the library;
otherwise the client's settings decide (`rdsl.robot`, or `rdsl.urdf` with `rdsl.srdf`),
and without them the YuMi, as `rdsl check` does. A choice that cannot be loaded (an unknown
name, one of urdf/srdf without the other, a broken file) is a `RobotProblem`: the server
reports it as a diagnostic on the document and logs it, and never stops.

Loading a robot takes a second or more (URDF, SRDF, kinematics), so models are cached by
their choice for the life of the server process.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import attrs

from rdsl.api import InputError, resolve_robot
from rdsl.ast_spec.source import Diagnostic, Span, error
from rdsl.robots.model import RobotModel

ROBOT_COMMENT = re.compile(r"\s*//\s*robot\s*:\s*(\S+)\s*$")
"""`// robot: panda` on the first line of a document."""


@attrs.frozen
class Settings:
    """The client's `rdsl` settings (all optional)."""

    robot: str | None = None
    urdf: str | None = None
    srdf: str | None = None
    live_api: str | None = None
    """`rdsl.liveApi`: the HTTP API of a running `rdsl live` (`rdsl.lsp.live`)."""


@attrs.frozen
class RobotChoice:
    """One way to name a robot: a library name, or a URDF + SRDF pair (paths as given)."""

    robot: str = "yumi"
    urdf: str | None = None
    srdf: str | None = None


@attrs.frozen
class RobotProblem:
    """A robot choice that cannot be loaded: the diagnostics saying why."""

    diagnostics: tuple[Diagnostic, ...]


def _text(value: object) -> str | None:
    return value if isinstance(value, str) and value.strip() else None


def settings_from(value: object) -> Settings:
    """Settings from what a client sends: `{"rdsl": {...}}` or the inner mapping itself
    (initialization options, `workspace/didChangeConfiguration`); anything else is ignored,
    and a setting of the wrong type counts as not given."""
    if not isinstance(value, Mapping):
        return Settings()
    inner: Any = value.get("rdsl", value)
    if not isinstance(inner, Mapping):
        return Settings()
    return Settings(_text(inner.get("robot")), _text(inner.get("urdf")),
                    _text(inner.get("srdf")), _text(inner.get("liveApi")))


def comment_robot(text: str) -> tuple[str, int] | None:
    """The robot named by a `// robot: NAME` first line, with the column NAME starts at."""
    first = text.split("\n", 1)[0]
    match = ROBOT_COMMENT.match(first)
    return (match.group(1), match.start(1) + 1) if match else None


def choose(text: str, settings: Settings) -> RobotChoice:
    """The robot for a document: the first-line comment, the settings, or the YuMi."""
    named = comment_robot(text)
    if named is not None:
        return RobotChoice(named[0])
    if settings.urdf is not None or settings.srdf is not None:
        return RobotChoice(settings.robot or "yumi", settings.urdf, settings.srdf)
    return RobotChoice(settings.robot or "yumi")


@functools.lru_cache(maxsize=8)
def load(choice: RobotChoice) -> RobotModel | RobotProblem:
    """The model of a choice, or the problem loading it (cached: loading is slow)."""
    try:
        if (choice.urdf is None) != (choice.srdf is None):
            raise InputError([error(Span.point("<settings>", 1, 1), "usage",
                                    "the settings rdsl.urdf and rdsl.srdf must be given "
                                    "together")])
        urdf = None if choice.urdf is None else Path(choice.urdf).expanduser()
        srdf = None if choice.srdf is None else Path(choice.srdf).expanduser()
        return resolve_robot(choice.robot, urdf, srdf)
    except InputError as exc:
        return RobotProblem(tuple(exc.diagnostics))
