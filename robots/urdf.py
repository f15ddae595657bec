"""URDF reading: positions, structure and joint data, from the XML alone.

The file is parsed once safely (`rdsl.robots.xmltree`, defusedxml, positions kept); the tree
is checked so that every problem gets a diagnostic with a line (links, joints, parents and
children, numbers, limits, a single root, no cycles); only then are the joint values read
from the same checked elements, as yourdfpy reads them (`_joint_values`; a test compares the
two on every robot the tests know). yourdfpy is not imported: it pulls in trimesh and scipy
(0.6 s), and a check needs only joint names, kinds, limits and mimics. The result lists
joints in tree order (depth first from the root link, children in document order), which is
the order pinocchio uses too.

Diagnostic codes are listed in `rdsl.robots.errors`.
"""

from __future__ import annotations

import math
from pathlib import Path

import attrs

from rdsl.ast_spec.source import Diagnostic, has_errors
from rdsl.robots.errors import RobotLoadError, robot_error, robot_warning
from rdsl.robots.model import Joint
from rdsl.robots.srdf import Where
from rdsl.robots.xmltree import XmlElement, parse_xml_file

JOINT_TYPES = frozenset({"revolute", "continuous", "prismatic", "fixed", "floating", "planar"})
_LIMITED = frozenset({"revolute", "prismatic"})


@attrs.frozen
class UrdfDocument:
    """A checked URDF: its root link, joints in tree order, links, and where each is."""

    name: str
    file: str
    text: str
    root_link: str
    joints: dict[str, Joint]
    links: tuple[str, ...]
    joint_where: dict[str, Where]
    link_where: dict[str, Where]
    warnings: tuple[Diagnostic, ...] = ()
    """What is read as urdfdom and MoveIt read it rather than refused: a mimic of a joint
    the URDF lacks (the joint is an ordinary one), a `<limit>` without lower or upper (0)."""


def read_urdf(path: Path) -> UrdfDocument:
    """Read and check a URDF file; any problem raises `RobotLoadError` with diagnostics."""
    data, root = parse_xml_file(path)
    file = str(path)
    problems: list[Diagnostic] = []
    links, joints = _check_tree(root, file, problems)
    if has_errors(problems):
        raise RobotLoadError(problems)
    root_link = _root_link(root, links, joints, file, problems)
    if has_errors(problems):
        raise RobotLoadError(problems)
    order = _tree_order(root_link, joints)
    values = {name: _joint_values(name, joints[name]) for name in order}
    for name, joint in values.items():  # MoveIt: "cannot mimic unknown joint": not a mimic
        if joint.mimic is not None and joint.mimic not in joints:
            values[name] = attrs.evolve(joint, mimic=None, mimic_multiplier=1.0,
                                        mimic_offset=0.0)
    where = lambda e: Where(file, e.line, e.col)  # noqa: E731
    return UrdfDocument(
        name=root.attrib.get("name", ""),
        file=file,
        text=data.decode("utf-8", errors="replace"),
        root_link=root_link,
        joints=values,
        links=tuple(links),
        joint_where={n: where(e) for n, e in joints.items()},
        link_where={n: where(e) for n, e in links.items()},
        warnings=tuple(problems),
    )


def _err(problems: list[Diagnostic], file: str, e: XmlElement, code: str, message: str) -> None:
    problems.append(robot_error(file, e.line, e.col, code, message))


def _check_numbers(
    e: XmlElement, key: str, count: int, file: str, problems: list[Diagnostic]
) -> bool:
    """Whether attribute `key` (if present) holds `count` finite numbers; else a diagnostic."""
    text = e.attrib.get(key)
    if text is None:
        return True
    parts = text.split()
    try:
        ok = len(parts) == count and all(math.isfinite(float(p)) for p in parts)
    except ValueError:
        ok = False
    if not ok:
        what = "a finite number" if count == 1 else f"{count} finite numbers"
        _err(problems, file, e, "robot-urdf", f"'{key}' of <{e.tag}> must be {what}: {text!r}")
    return ok


def _check_tree(
    root: XmlElement, file: str, problems: list[Diagnostic]
) -> tuple[dict[str, XmlElement], dict[str, XmlElement]]:
    if root.tag != "robot":
        message = f"the root element must be <robot>, not <{root.tag}>"
        _err(problems, file, root, "robot-urdf", message)
        return {}, {}
    links: dict[str, XmlElement] = {}
    for e in root.iter("link"):
        name = e.attrib.get("name", "").strip()
        if not name:
            _err(problems, file, e, "robot-urdf", "<link> needs a non-empty 'name' attribute")
        elif name in links:
            _err(problems, file, e, "robot-urdf", f"duplicate link {name!r}")
        else:
            links[name] = e
    joints: dict[str, XmlElement] = {}
    for e in root.iter("joint"):
        name = e.attrib.get("name", "").strip()
        if not name:
            _err(problems, file, e, "robot-urdf", "<joint> needs a non-empty 'name' attribute")
            continue
        if name in joints:
            _err(problems, file, e, "robot-urdf", f"duplicate joint {name!r}")
            continue
        joints[name] = e
        _check_joint(name, e, links, file, problems)
    for name, e in joints.items():
        mimic = e.first("mimic")
        if mimic is not None and mimic.attrib.get("joint", "").strip() not in joints:
            target = mimic.attrib.get("joint", "")
            problems.append(robot_warning(
                file, mimic.line, mimic.col, "robot-unknown-mimic",
                f"joint {name!r} mimics {target!r}, which is not a joint of this URDF; it is "
                "read as an ordinary joint, as MoveIt reads it"))
    return links, joints


def _check_joint(
    name: str, e: XmlElement, links: dict[str, XmlElement], file: str, problems: list[Diagnostic]
) -> None:
    kind = e.attrib.get("type", "")
    if kind not in JOINT_TYPES:
        _err(problems, file, e, "robot-urdf",
             f"joint {name!r} has type {kind!r}; expected one of {', '.join(sorted(JOINT_TYPES))}")
    for tag in ("parent", "child"):
        ref = e.first(tag)
        link = ref.attrib.get("link", "").strip() if ref is not None else ""
        if ref is None or not link:
            _err(problems, file, e, "robot-urdf", f"joint {name!r} needs <{tag} link=\"...\"/>")
        elif link not in links:
            _err(problems, file, ref, "robot-urdf",
                 f"joint {name!r}: {tag} link {link!r} is not a link of this URDF")
    for tag, keys in (("origin", ("xyz", "rpy")), ("axis", ("xyz",))):
        for sub in e.iter(tag):
            for key in keys:
                _check_numbers(sub, key, 3, file, problems)
    limit = e.first("limit")
    if limit is not None:
        for key in ("lower", "upper", "velocity", "effort"):
            _check_numbers(limit, key, 1, file, problems)
    for mimic in e.iter("mimic"):
        for key in ("multiplier", "offset"):
            _check_numbers(mimic, key, 1, file, problems)
    if kind in _LIMITED:
        missing = ["<limit>"] if limit is None else [
            k for k in ("lower", "upper", "velocity") if k not in limit.attrib
        ]
        if limit is not None and missing and "velocity" not in missing:
            # urdfdom reads a missing lower or upper as 0, and MoveIt takes it so
            problems.append(robot_warning(
                file, limit.line, limit.col, "robot-default-limits",
                f"{kind} joint {name!r} lacks {' and '.join(missing)}; taken as 0, as urdfdom "
                "and MoveIt take it"))
        elif missing or limit is None:
            _err(problems, file, limit or e, "robot-missing-limits",
                 f"{kind} joint {name!r} lacks {', '.join(missing)}; rdsl needs lower, upper "
                 "and velocity limits for every revolute and prismatic joint")
        else:
            lower = _number(limit.attrib.get("lower", "0"))
            upper = _number(limit.attrib.get("upper", "0"))
            if lower is not None and upper is not None and lower > upper:
                _err(problems, file, limit, "robot-urdf",
                     f"joint {name!r}: lower limit {lower:g} > upper limit {upper:g}")


def _number(text: str) -> float | None:
    """The value of a one-number attribute, or None if it is not a finite number."""
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def _root_link(
    root: XmlElement,
    links: dict[str, XmlElement],
    joints: dict[str, XmlElement],
    file: str,
    problems: list[Diagnostic],
) -> str:
    parent_of: dict[str, str] = {}
    for name, e in joints.items():
        child = _ref(e, "child")
        if child in parent_of:
            _err(problems, file, e, "robot-urdf",
                 f"link {child!r} is the child of two joints ({parent_of[child]!r} and {name!r})")
        parent_of[child] = name
    roots = [n for n in links if n not in parent_of]
    if len(roots) != 1:
        found = ", ".join(roots) if roots else "none (the joints form a cycle)"
        _err(problems, file, root, "robot-urdf",
             f"a URDF must have exactly one root link; found {found}")
        return ""
    reached = set(_tree_order_links(roots[0], joints))
    for name, e in joints.items():
        if _ref(e, "child") not in reached:
            _err(problems, file, e, "robot-urdf",
                 f"joint {name!r} is part of a cycle, not of the tree under {roots[0]!r}")
    return roots[0]


def _ref(e: XmlElement, tag: str) -> str:
    ref = e.first(tag)
    return ref.attrib.get("link", "").strip() if ref is not None else ""


def _children(joints: dict[str, XmlElement]) -> dict[str, list[str]]:
    below: dict[str, list[str]] = {}
    for name, e in joints.items():
        below.setdefault(_ref(e, "parent"), []).append(name)
    return below


def _tree_order_links(root_link: str, joints: dict[str, XmlElement]) -> list[str]:
    below = _children(joints)
    order, stack = [], [root_link]
    while stack:
        link = stack.pop()
        order.append(link)
        stack.extend(reversed([_ref(joints[j], "child") for j in below.get(link, [])]))
    return order


def _tree_order(root_link: str, elements: dict[str, XmlElement]) -> list[str]:
    """Joint names depth first from the root link, siblings in document order."""
    below = _children(elements)
    order: list[str] = []
    stack = list(reversed(below.get(root_link, [])))
    while stack:
        joint = stack.pop()
        order.append(joint)
        stack.extend(reversed(below.get(_ref(elements[joint], "child"), [])))
    return order


def _joint_values(name: str, e: XmlElement) -> Joint:
    """The values of a checked `<joint>` element, read as yourdfpy reads them: limits of a
    revolute or prismatic joint from `<limit>`; a continuous joint is unbounded; any other
    kind has bounds 0; velocity and effort are unbounded where not given; a mimic's
    multiplier and offset default to 1 and 0."""
    kind = e.attrib["type"]
    limit = e.first("limit")
    limits = limit.attrib if limit is not None else {}
    if kind == "continuous":
        lower, upper = -math.inf, math.inf
    elif kind in _LIMITED and limit is not None:
        # urdfdom reads a missing lower or upper as 0 (a robot-default-limits warning)
        lower, upper = _float_or(limits.get("lower"), 0.0), _float_or(limits.get("upper"), 0.0)
    else:
        lower, upper = 0.0, 0.0
    mimic = e.first("mimic")
    mimics = mimic.attrib if mimic is not None else {}
    return Joint(
        name=name,
        type=kind,
        parent_link=_ref(e, "parent"),
        child_link=_ref(e, "child"),
        lower=lower,
        upper=upper,
        velocity=_float_or(limits.get("velocity"), math.inf),
        effort=_float_or(limits.get("effort"), math.inf),
        mimic=mimics.get("joint", "").strip() if mimic is not None else None,
        mimic_multiplier=_float_or(mimics.get("multiplier"), 1.0),
        mimic_offset=_float_or(mimics.get("offset"), 0.0),
    )


def _float_or(text: str | None, default: float) -> float:
    """A checked one-number attribute's value, or `default` where it is absent."""
    return default if text is None else float(text)
