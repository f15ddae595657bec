"""Resolve an SRDF against its URDF into a `RobotModel` (docs/language.md A4, A6, A7).

Group semantics follow MoveIt: a `<joint>` adds that joint; a `<link>` adds the link and
the joint whose child it is; a `<chain>` adds every joint on the path from base to tip; a
`<group>` adds the subgroup. Only actuated joints (revolute, continuous, prismatic; not a
mimic, not an SRDF passive joint) are a group's `joints`. Their order (the JVector order):
for a group with subgroups, the subgroups' joints in the order the subgroups are listed,
then the group's own further joints; otherwise URDF tree order, which is base to tip along a
chain. Every name is checked; all problems are reported together.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.robots.errors import RobotLoadError, robot_error
from rdsl.robots.model import EndEffector, Group, Joint, RobotModel, VirtualJoint
from rdsl.robots.srdf import SrdfDocument, SrdfGroup, SrdfName, SrdfStateValue, Where
from rdsl.robots.urdf import UrdfDocument


@attrs.frozen
class _Parts:
    """What one group contributes before states and TCP are attached."""

    joints: tuple[str, ...]
    links: tuple[str, ...]
    chains: tuple[tuple[str, str], ...]
    subgroups: tuple[str, ...]


class _Resolver:
    def __init__(self, urdf: UrdfDocument, srdf: SrdfDocument) -> None:
        self.urdf = urdf
        self.srdf = srdf
        self.problems: list[Diagnostic] = []
        self.parent_joint = {j.child_link: j.name for j in urdf.joints.values()}
        self.joint_rank = {name: i for i, name in enumerate(urdf.joints)}
        self.link_rank = {urdf.root_link: -1} | {
            j.child_link: i for i, j in enumerate(urdf.joints.values())
        }
        self.passive = {p.name for p in srdf.passive_joints}
        self.declared = {g.name: g for g in srdf.groups}
        self.done: dict[str, _Parts] = {}
        self.active: list[str] = []
        self.broken: set[str] = set()
        """Groups with a problem of their own or in a subgroup; their states are not checked,
        so that one misspelt name gives one diagnostic, not a cascade."""

    def fail(self, where: Where, code: str, message: str) -> None:
        self.problems.append(robot_error(where.file, where.line, where.col, code, message))

    def link(self, ref: SrdfName, context: str) -> bool:
        if ref.name and ref.name not in self.urdf.links:
            self.fail(ref.where, "robot-unknown-link",
                      f"{context} names link {ref.name!r}, which the URDF does not have"
                      + _suggest(ref.name, self.urdf.links))
            return False
        return bool(ref.name)

    def joint(self, ref: SrdfName, context: str) -> bool:
        if ref.name and ref.name not in self.urdf.joints:
            self.fail(ref.where, "robot-unknown-joint",
                      f"{context} names joint {ref.name!r}, which the URDF does not have"
                      + _suggest(ref.name, self.urdf.joints))
            return False
        return bool(ref.name)

    def actuated(self, joint: Joint) -> bool:
        return joint.is_actuated and joint.name not in self.passive

    def chain_joints(self, base: SrdfName, tip: SrdfName, group: str) -> list[str] | None:
        """Joints from base to tip, or None (with a diagnostic) if tip is not below base."""
        path: list[str] = []
        link = tip.name
        while link != base.name:
            joint = self.parent_joint.get(link)
            if joint is None:
                self.fail(tip.where, "robot-srdf",
                          f"group {group!r}: chain tip {tip.name!r} is not below base "
                          f"{base.name!r} in the URDF tree")
                return None
            path.append(joint)
            link = self.urdf.joints[joint].parent_link
        return list(reversed(path))

    def group(self, name: str, where: Where) -> _Parts | None:
        if name in self.done:
            return self.done[name]
        if name in self.active:
            cycle = " -> ".join([*self.active[self.active.index(name):], name])
            self.fail(where, "robot-srdf", f"groups contain each other: {cycle}")
            return None
        g = self.declared[name]
        self.active.append(name)
        before = len(self.problems)
        parts = self._group_parts(g)
        if len(self.problems) > before or any(s.name in self.broken for s in g.subgroups):
            self.broken.add(name)
        self.active.pop()
        self.done[name] = parts
        return parts

    def _group_parts(self, g: SrdfGroup) -> _Parts:
        context = f"group {g.name!r}"
        all_joints: set[str] = set()
        own_links: set[str] = set()
        chains: list[tuple[str, str]] = []
        for ref in g.joints:
            if self.joint(ref, context):
                all_joints.add(ref.name)
        for ref in g.links:
            if self.link(ref, context):
                own_links.add(ref.name)
                if ref.name in self.parent_joint:
                    all_joints.add(self.parent_joint[ref.name])
        own_chains: list[tuple[str, str]] = []
        for base, tip in g.chains:
            if self.link(base, context) & self.link(tip, context):
                path = self.chain_joints(base, tip, g.name)
                if path is not None:
                    all_joints.update(path)
                    own_chains.append((base.name, tip.name))
        own_links.update(self.urdf.joints[j].child_link for j in all_joints)
        joints: list[str] = []
        links: list[str] = []
        subgroups: list[str] = []
        for ref in g.subgroups:
            if ref.name not in self.declared:
                self.fail(ref.where, "robot-unknown-group",
                          f"{context} contains group {ref.name!r}, which the SRDF does not "
                          "declare" + _suggest(ref.name, self.declared))
                continue
            sub = self.group(ref.name, ref.where)
            if sub is None:
                continue
            subgroups.append(ref.name)
            joints.extend(j for j in sub.joints if j not in joints)
            links.extend(k for k in sub.links if k not in links)
            chains.extend(c for c in sub.chains if c not in chains)
        ordered = sorted(all_joints, key=self.joint_rank.__getitem__)
        joints.extend(j for j in ordered if self.actuated(self.urdf.joints[j]) and j not in joints)
        links.extend(k for k in sorted(own_links, key=self.link_rank.__getitem__) if k not in links)
        chains.extend(c for c in own_chains if c not in chains)
        return _Parts(tuple(joints), tuple(links), tuple(chains), tuple(subgroups))

    def states(self, parts: dict[str, _Parts]) -> dict[str, dict[str, dict[str, float]]]:
        result: dict[str, dict[str, dict[str, float]]] = {name: {} for name in parts}
        for state in self.srdf.group_states:
            if state.group not in self.declared:
                self.fail(state.where, "robot-unknown-group",
                          f"group_state {state.name!r} is for group {state.group!r}, which the "
                          "SRDF does not declare" + _suggest(state.group, self.declared))
                continue
            if state.group not in parts or state.group in self.broken:
                continue
            wanted = parts[state.group].joints
            values: dict[str, float] = {}
            for v in state.values:
                label = f"group_state {state.name!r} of {state.group!r}"
                if not self.joint(SrdfName(v.joint, v.where), label):
                    continue
                if v.joint not in wanted:
                    self.fail(v.where, "robot-state-joint",
                              f"{label} sets joint {v.joint!r}, which is not an actuated joint "
                              f"of that group (its joints: {', '.join(wanted)})")
                    continue
                j = self.urdf.joints[v.joint]
                if not j.lower - 1e-9 <= v.value <= j.upper + 1e-9:
                    self.fail(v.where, "robot-state-limits",
                              f"{label}: {v.joint} = {v.value:g} is outside its limits "
                              f"[{j.lower:g}, {j.upper:g}]")
                values[v.joint] = v.value
            missing = [j for j in wanted if j not in values and j not in _named(state.values)]
            if missing:
                self.fail(state.where, "robot-state-joint",
                          f"group_state {state.name!r} of {state.group!r} leaves "
                          f"{', '.join(missing)} unset; a state sets every joint of its group")
            result[state.group][state.name] = {j: values[j] for j in wanted if j in values}
        return result

    def effectors(self) -> tuple[EndEffector, ...]:
        found: list[EndEffector] = []
        for e in self.srdf.end_effectors:
            context = f"end_effector {e.name!r}"
            ok = self.link(SrdfName(e.parent_link, e.where), context)
            for group in (e.group, e.parent_group):
                if group is not None and group not in self.declared:
                    ok = False
                    self.fail(e.where, "robot-unknown-group",
                              f"{context} names group {group!r}, which the SRDF does not "
                              "declare" + _suggest(group, self.declared))
            if ok:
                found.append(EndEffector(e.name, e.parent_link, e.group, e.parent_group))
        return tuple(found)


def _named(values: Iterable[SrdfStateValue]) -> set[str]:
    return {v.joint for v in values}


def _suggest(name: str, known: Iterable[str]) -> str:
    """A "did you mean" tail for a misspelt name, or ""."""
    close = difflib.get_close_matches(name, list(known), n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def resolve_model(
    urdf: UrdfDocument, srdf: SrdfDocument, default_start_state: str | None = None
) -> RobotModel:
    """The robot model of a checked URDF and SRDF; name problems raise `RobotLoadError`.

    `default_start_state`: the state a run starts from unless told otherwise; None picks
    `home` if some group has it, else the first group_state of the SRDF, else "".
    """
    r = _Resolver(urdf, srdf)
    parts: dict[str, _Parts] = {}
    for g in srdf.groups:
        p = r.group(g.name, g.where)
        if p is not None:
            parts[g.name] = p
    states = r.states(parts)
    effectors = r.effectors()
    for v in srdf.virtual_joints:
        r.link(SrdfName(v.child_link, v.where), f"virtual_joint {v.name!r}")
    for passive in srdf.passive_joints:
        r.joint(passive, "passive_joint")
    disabled: set[frozenset[str]] = set()
    for d in srdf.disabled_collisions:
        a = r.link(SrdfName(d.link1, d.where), "disable_collisions")
        b = r.link(SrdfName(d.link2, d.where), "disable_collisions")
        if a and b:
            disabled.add(frozenset((d.link1, d.link2)))
    start = _start_state(srdf, default_start_state)
    if start and not any(s.name == start for s in srdf.group_states):
        known = {s.name for s in srdf.group_states}
        message = f"the start state {start!r} is not a group_state" + _suggest(start, known)
        r.problems.append(robot_error(srdf.file, 1, 1, "robot-unknown-state", message))
    if r.problems:
        raise RobotLoadError(r.problems)
    groups: dict[str, Group] = {}
    for name, p in parts.items():
        tcp = next((e.parent_link for e in effectors if e.parent_group == name), None)
        if tcp is None and len(p.chains) == 1:
            tcp = p.chains[0][1]
        groups[name] = Group(name, p.joints, p.links, p.chains, p.subgroups, tcp,
                             len(p.chains) == 1, states[name])
    return RobotModel(
        name=srdf.name or urdf.name,
        urdf_path=urdf.file,
        srdf_path=srdf.file,
        base_link=urdf.root_link,
        joints=dict(urdf.joints),
        groups=groups,
        end_effectors=effectors,
        disabled_collisions=frozenset(disabled),
        virtual_joints=tuple(VirtualJoint(v.name, v.type, v.parent_frame, v.child_link)
                             for v in srdf.virtual_joints),
        passive_joints=frozenset(p.name for p in srdf.passive_joints),
        default_start_state=start,
    )


def _start_state(srdf: SrdfDocument, wanted: str | None) -> str:
    if wanted is not None:
        return wanted
    names = [s.name for s in srdf.group_states]
    if "home" in names:
        return "home"
    return names[0] if names else ""
