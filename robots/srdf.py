"""A reader for the SRDF (MoveIt's Semantic Robot Description Format).

No SRDF library exists on PyPI, so this is the project's own. It reads every element rdsl
uses into plain data that keeps its source line; resolving names against the URDF (which
joints a group has, in which order) is `rdsl.robots.resolve`'s job.

Elements: `group` (with `joint`, `link`, `chain`, `group` children), `group_state`,
`end_effector`, `disable_collisions`, `virtual_joint`, `passive_joint`. Unknown elements are
ignored, as MoveIt does. Diagnostic codes are listed in `rdsl.robots.errors`.
"""

from __future__ import annotations

import math
from pathlib import Path

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.robots.errors import RobotLoadError, robot_error
from rdsl.robots.xmltree import XmlElement, parse_xml_file


@attrs.frozen
class Where:
    """A position in a file (1-based)."""

    file: str
    line: int
    col: int


@attrs.frozen
class SrdfName:
    """A name an SRDF element refers to, with where the reference is."""

    name: str
    where: Where


@attrs.frozen
class SrdfGroup:
    name: str
    joints: tuple[SrdfName, ...]
    links: tuple[SrdfName, ...]
    chains: tuple[tuple[SrdfName, SrdfName], ...]
    subgroups: tuple[SrdfName, ...]
    where: Where


@attrs.frozen
class SrdfStateValue:
    joint: str
    value: float
    where: Where


@attrs.frozen
class SrdfGroupState:
    name: str
    group: str
    values: tuple[SrdfStateValue, ...]
    where: Where


@attrs.frozen
class SrdfEndEffector:
    name: str
    parent_link: str
    group: str
    parent_group: str | None
    where: Where


@attrs.frozen
class SrdfDisabledPair:
    link1: str
    link2: str
    reason: str
    where: Where


@attrs.frozen
class SrdfVirtualJoint:
    name: str
    type: str
    parent_frame: str
    child_link: str
    where: Where


@attrs.frozen
class SrdfDocument:
    """Everything an SRDF file says, in document order, each item with its position."""

    name: str
    file: str
    groups: tuple[SrdfGroup, ...]
    group_states: tuple[SrdfGroupState, ...]
    end_effectors: tuple[SrdfEndEffector, ...]
    disabled_collisions: tuple[SrdfDisabledPair, ...]
    virtual_joints: tuple[SrdfVirtualJoint, ...]
    passive_joints: tuple[SrdfName, ...]


class _Reader:
    """Collects diagnostics while reading; one instance per file."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.diagnostics: list[Diagnostic] = []

    def where(self, element: XmlElement) -> Where:
        return Where(self.file, element.line, element.col)

    def fail(self, element: XmlElement, message: str, code: str = "robot-srdf") -> None:
        self.diagnostics.append(robot_error(self.file, element.line, element.col, code, message))

    def attr(self, element: XmlElement, key: str) -> str:
        """A required attribute; a diagnostic and "" when it is missing or empty."""
        value = element.attrib.get(key, "").strip()
        if not value:
            self.fail(element, f"<{element.tag}> needs a non-empty '{key}' attribute")
        return value

    def number(self, element: XmlElement, key: str) -> float:
        text = self.attr(element, key)
        if not text:
            return 0.0
        try:
            value = float(text.split()[0])
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            self.fail(element, f"'{key}' of <{element.tag}> is not a finite number: {text!r}")
            return 0.0
        return value

    def name(self, element: XmlElement, key: str = "name") -> SrdfName:
        return SrdfName(self.attr(element, key), self.where(element))


def read_srdf(path: Path) -> SrdfDocument:
    """Read an SRDF file; any problem raises `RobotLoadError` with all diagnostics found."""
    _, root = parse_xml_file(path)
    return srdf_from_tree(root, str(path))


def srdf_from_tree(root: XmlElement, file: str) -> SrdfDocument:
    """The SRDF content of a parsed tree (exposed for tests that build XML in memory)."""
    r = _Reader(file)
    if root.tag != "robot":
        r.fail(root, f"the root element of an SRDF must be <robot>, not <{root.tag}>")
        raise RobotLoadError(r.diagnostics)
    groups = tuple(_group(r, e) for e in root.iter("group"))
    states = tuple(_state(r, e) for e in root.iter("group_state"))
    effectors = tuple(
        SrdfEndEffector(
            r.attr(e, "name"),
            r.attr(e, "parent_link"),
            r.attr(e, "group"),
            e.attrib.get("parent_group", "").strip() or None,
            r.where(e),
        )
        for e in root.iter("end_effector")
    )
    disabled = tuple(
        SrdfDisabledPair(
            r.attr(e, "link1"), r.attr(e, "link2"), e.attrib.get("reason", ""), r.where(e)
        )
        for e in root.iter("disable_collisions")
    )
    virtual = tuple(
        SrdfVirtualJoint(
            r.attr(e, "name"),
            r.attr(e, "type"),
            r.attr(e, "parent_frame"),
            r.attr(e, "child_link"),
            r.where(e),
        )
        for e in root.iter("virtual_joint")
    )
    passive = tuple(r.name(e) for e in root.iter("passive_joint"))
    if not groups:
        r.fail(root, "the SRDF declares no <group>: the robot would have no components")
    _check_unique(r, [(g.name, g.where) for g in groups], "group")
    _check_unique(r, [(f"{s.group}.{s.name}", s.where) for s in states], "group_state")
    if r.diagnostics:
        raise RobotLoadError(r.diagnostics)
    return SrdfDocument(
        root.attrib.get("name", ""), file, groups, states, effectors, disabled, virtual, passive
    )


def _group(r: _Reader, e: XmlElement) -> SrdfGroup:
    chains = tuple((r.name(c, "base_link"), r.name(c, "tip_link")) for c in e.iter("chain"))
    return SrdfGroup(
        r.attr(e, "name"),
        tuple(r.name(j) for j in e.iter("joint")),
        tuple(r.name(k) for k in e.iter("link")),
        chains,
        tuple(r.name(g) for g in e.iter("group")),
        r.where(e),
    )


def _state(r: _Reader, e: XmlElement) -> SrdfGroupState:
    values = tuple(SrdfStateValue(r.attr(j, "name"), r.number(j, "value"), r.where(j))
                   for j in e.iter("joint"))
    return SrdfGroupState(r.attr(e, "name"), r.attr(e, "group"), values, r.where(e))


def _check_unique(r: _Reader, items: list[tuple[str, Where]], what: str) -> None:
    seen: dict[str, Where] = {}
    for name, where in items:
        if name in seen:
            first = seen[name]
            r.diagnostics.append(
                robot_error(
                    where.file, where.line, where.col, "robot-srdf",
                    f"duplicate {what} {name!r} (first declared on line {first.line})",
                )
            )
        else:
            seen[name] = where
