"""A reader for the SRDF (MoveIt's Semantic Robot Description Format).

No SRDF library exists on PyPI, so this is the project's own. It reads every element rdsl
uses into plain data that keeps its source line; resolving names against the URDF (which
joints a group has, in which order) is `rdsl.robots.resolve`'s job.

Elements: `group` (with `joint`, `link`, `chain`, `group` children), `group_state`,
`end_effector`, `disable_collisions`, `virtual_joint`, `passive_joint`. Unknown elements are
ignored, as MoveIt does; an element without an attribute it needs is skipped with a
warning, as srdfdom skips it. Diagnostic codes are listed in `rdsl.robots.errors`.
"""

from __future__ import annotations

import math
from pathlib import Path

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.robots.errors import RobotLoadError, robot_error, robot_warning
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
    warnings: tuple[Diagnostic, ...] = ()
    """Elements skipped while reading (a missing attribute; no group at all)."""


class _Reader:
    """Collects diagnostics while reading; one instance per file.

    An element without an attribute it needs (a `<group_state>` without `group`, a group's
    `<joint>` without `name`) is skipped with a `robot-missing-attribute` warning, as
    srdfdom skips it; what is structurally wrong beyond that (the root element, duplicates,
    a value that is no number) is an error.
    """

    def __init__(self, file: str) -> None:
        self.file = file
        self.diagnostics: list[Diagnostic] = []
        self.warnings: list[Diagnostic] = []

    def where(self, element: XmlElement) -> Where:
        return Where(self.file, element.line, element.col)

    def fail(self, element: XmlElement, message: str, code: str = "robot-srdf") -> None:
        self.diagnostics.append(robot_error(self.file, element.line, element.col, code, message))

    def has(self, element: XmlElement, *keys: str, within: str = "") -> bool:
        """Whether every attribute `keys` is there and non-empty; else a warning that the
        element is skipped (`within`: what the element belongs to, for the message)."""
        missing = [k for k in keys if not element.attrib.get(k, "").strip()]
        if missing:
            where = f" in {within}" if within else ""
            self.warnings.append(robot_warning(
                self.file, element.line, element.col, "robot-missing-attribute",
                f"<{element.tag}>{where} has no {' or '.join(repr(k) for k in missing)} "
                "attribute; it is skipped, as MoveIt skips it"))
        return not missing

    def text(self, element: XmlElement, key: str) -> str:
        return element.attrib.get(key, "").strip()

    def number(self, element: XmlElement, key: str) -> float:
        text = self.text(element, key)
        try:
            value = float(text.split()[0])
        except (ValueError, IndexError):
            value = math.nan
        if not math.isfinite(value):
            self.fail(element, f"'{key}' of <{element.tag}> is not a finite number: {text!r}")
            return 0.0
        return value

    def name(self, element: XmlElement, key: str = "name") -> SrdfName:
        return SrdfName(self.text(element, key), self.where(element))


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
    groups = tuple(_group(r, e) for e in root.iter("group") if r.has(e, "name"))
    states = tuple(_state(r, e) for e in root.iter("group_state") if r.has(e, "name", "group"))
    effectors = tuple(
        SrdfEndEffector(
            r.text(e, "name"),
            r.text(e, "parent_link"),
            r.text(e, "group"),
            r.text(e, "parent_group") or None,
            r.where(e),
        )
        for e in root.iter("end_effector") if r.has(e, "name", "parent_link", "group")
    )
    disabled = tuple(
        SrdfDisabledPair(
            r.text(e, "link1"), r.text(e, "link2"), e.attrib.get("reason", ""), r.where(e)
        )
        for e in root.iter("disable_collisions") if r.has(e, "link1", "link2")
    )
    virtual = tuple(
        SrdfVirtualJoint(
            r.text(e, "name"),
            r.text(e, "type"),
            r.text(e, "parent_frame"),
            r.text(e, "child_link"),
            r.where(e),
        )
        for e in root.iter("virtual_joint")
        if r.has(e, "name", "type", "parent_frame", "child_link")
    )
    passive = tuple(r.name(e) for e in root.iter("passive_joint") if r.has(e, "name"))
    if not groups:  # MoveIt loads such a robot (the UR SRDFs list only collision pairs)
        r.warnings.append(robot_warning(
            file, root.line, root.col, "robot-no-groups",
            "the SRDF declares no <group>: the robot has no components a program can move"))
    _check_unique(r, [(g.name, g.where) for g in groups], "group")
    _check_unique(r, [(f"{s.group}.{s.name}", s.where) for s in states], "group_state")
    if r.diagnostics:
        raise RobotLoadError([*r.diagnostics, *r.warnings])
    return SrdfDocument(
        root.attrib.get("name", ""), file, groups, states, effectors, disabled, virtual, passive,
        tuple(r.warnings),
    )


def _group(r: _Reader, e: XmlElement) -> SrdfGroup:
    within = f"group {r.text(e, 'name')!r}"
    chains = tuple((r.name(c, "base_link"), r.name(c, "tip_link")) for c in e.iter("chain")
                   if r.has(c, "base_link", "tip_link", within=within))
    return SrdfGroup(
        r.text(e, "name"),
        tuple(r.name(j) for j in e.iter("joint") if r.has(j, "name", within=within)),
        tuple(r.name(k) for k in e.iter("link") if r.has(k, "name", within=within)),
        chains,
        tuple(r.name(g) for g in e.iter("group") if r.has(g, "name", within=within)),
        r.where(e),
    )


def _state(r: _Reader, e: XmlElement) -> SrdfGroupState:
    within = f"group_state {r.text(e, 'name')!r}"
    values = tuple(SrdfStateValue(r.text(j, "name"), r.number(j, "value"), r.where(j))
                   for j in e.iter("joint") if r.has(j, "name", "value", within=within))
    return SrdfGroupState(r.text(e, "name"), r.text(e, "group"), values, r.where(e))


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
