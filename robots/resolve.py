"""Resolve an SRDF against its URDF into a `RobotModel` (docs/language.md A4, A6, A7).

Group semantics follow MoveIt: a `<joint>` adds that joint; a `<link>` adds the link and
the joint whose child it is; a `<chain>` adds every joint on the path from base to tip; a
`<group>` adds the subgroup. Only actuated joints (revolute, continuous, prismatic; not a
mimic, not an SRDF passive joint) are a group's `joints`. Their order (the JVector order):
for a group with subgroups, the subgroups' joints in the order the subgroups are listed,
then the group's own further joints; otherwise URDF tree order, which is base to tip along a
chain. Every name is checked; all problems are reported together.

As in MoveIt (srdfdom and moveit_core's RobotModel):
- the SRDF's own `virtual_joint`s are joints too: a group, a `passive_joint` and a
  group_state may name one. rdsl never moves the robot's base (the URDF root link is the
  fixed base frame), so a virtual joint is never actuated: a group of it alone (the PR2's
  `base`) is a component that cannot move (its `other_joints` say why), and a state's
  value for it is ignored, as is a state's value for a passive or mimic joint of the group
  (MoveIt sets those; rdsl derives a mimic from its joint and never moves a passive one);
- a group without `<chain>` and subgroups whose joints (those it lists and the parents of
  the links it lists) all lie on one path from the root, with at least one actuated joint,
  is a chain from the parent link of its first joint to the child link of its last one
  (MoveIt's JointModelGroup computes `isChain()` so): it offers `moveTo(CVector)`;
- an element that names something the URDF or the SRDF lacks is skipped with a warning, as
  srdfdom skips it (`SKIPPED`): a group's `<joint>`, `<link>` or `<chain>` (the rest of the
  group stays), a group containing an undeclared or skipped group (the whole group, as
  srdfdom drops groups with "unsatisfied subgroups"), a group_state of such a group, a
  state's value for a joint the URDF lacks or that is no actuated joint of the group
  (moveit_core skips those), an end_effector, a disable_collisions pair, a passive or a
  virtual joint. A chain whose tip is not below its base is skipped too (MoveIt would join
  two branches through their common ancestor; an rdsl chain runs from a link down to a
  link below it). The model keeps the warnings (`RobotModel.warnings`); a program that
  names a skipped group gets the usual unknown-component error at its use.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.robots.errors import RobotLoadError, robot_error, robot_warning
from rdsl.robots.model import EndEffector, Group, Joint, RobotModel, VirtualJoint
from rdsl.robots.srdf import SrdfDocument, SrdfGroup, SrdfName, SrdfStateValue, Where
from rdsl.robots.urdf import UrdfDocument

VIRTUAL_JOINT_TYPES = frozenset({"fixed", "floating", "planar"})
"""The virtual joint types srdfdom accepts."""
SKIPPED = "; it is skipped, as MoveIt skips it"
STATE_BOUNDS_TOLERANCE = 0.05
"""Radians or metres: a group state this close outside a joint's limits is clamped with a
warning (MoveIt's default `start_state_max_bounds_error`); farther is an error."""
"""The tail of every warning about a skipped element."""
PINOCCHIO_ROOT_JOINT = "root_joint"
"""The joint pinocchio adds for a free-flyer base; SRDFs written for pinocchio name it."""


@attrs.frozen
class _Parts:
    """What one group contributes before states and TCP are attached."""

    joints: tuple[str, ...]
    links: tuple[str, ...]
    chains: tuple[tuple[str, str], ...]
    subgroups: tuple[str, ...]
    other_joints: tuple[str, ...]
    """The group's joints that are not actuated (fixed, mimic, passive, virtual)."""


class _Resolver:
    def __init__(self, urdf: UrdfDocument, srdf: SrdfDocument) -> None:
        self.urdf = urdf
        self.srdf = srdf
        self.problems: list[Diagnostic] = []
        self.warnings: list[Diagnostic] = [*urdf.warnings, *srdf.warnings]
        self.parent_joint = {j.child_link: j.name for j in urdf.joints.values()}
        self.joint_rank = {name: i for i, name in enumerate(urdf.joints)}
        self.link_rank = {urdf.root_link: -1} | {
            j.child_link: i for i, j in enumerate(urdf.joints.values())
        }
        self.virtual = {v.name: v for v in srdf.virtual_joints
                        if self.link(SrdfName(v.child_link, v.where),
                                     f"virtual_joint {v.name!r}")}
        self.passive = {p.name for p in srdf.passive_joints
                        if self.joint(p, "passive_joint", virtual=True)}
        self.declared = {g.name: g for g in srdf.groups}
        self.done: dict[str, _Parts | None] = {}
        """Resolved groups; None for a group that is skipped (an unsatisfied subgroup)."""
        self.skipped_groups: dict[str, str] = {}
        """Skipped group -> `FILE:LINE: why`."""
        self.active: list[str] = []
        self.broken: set[str] = set()
        """Groups with a problem of their own or in a subgroup; their states are not checked,
        so that one misspelt name gives one diagnostic, not a cascade."""

    def fail(self, where: Where, code: str, message: str) -> None:
        self.problems.append(robot_error(where.file, where.line, where.col, code, message))

    def skip(self, where: Where, code: str, message: str, tail: str = SKIPPED) -> None:
        """A warning that the element at `where` is skipped (`message` says why)."""
        self.warnings.append(
            robot_warning(where.file, where.line, where.col, code, message + tail))

    def link(self, ref: SrdfName, context: str) -> bool:
        """Whether `ref` names a URDF link; else a warning that the element is skipped."""
        if ref.name and ref.name not in self.urdf.links:
            self.skip(ref.where, "robot-unknown-link",
                      f"{context} names link {ref.name!r}, which the URDF does not have"
                      + _suggest(ref.name, self.urdf.links))
            return False
        return bool(ref.name)

    def joint(self, ref: SrdfName, context: str, virtual: bool = False) -> bool:
        """Whether `ref` names a URDF joint (or, with `virtual`, a virtual joint of the
        SRDF); else a warning that the element is skipped."""
        if virtual and ref.name in self.virtual and ref.name not in self.urdf.joints:
            return True
        if ref.name and ref.name not in self.urdf.joints:
            hint = _suggest(ref.name, self.urdf.joints)
            if ref.name == PINOCCHIO_ROOT_JOINT:
                hint = (f"; {PINOCCHIO_ROOT_JOINT!r} is the name pinocchio gives the free-flyer "
                        "joint it adds to a floating base: a MoveIt SRDF declares it as a "
                        "<virtual_joint>")
            self.skip(ref.where, "robot-unknown-joint",
                      f"{context} names joint {ref.name!r}, which the URDF does not have"
                      + hint)
            return False
        return bool(ref.name)

    def actuated(self, joint: Joint) -> bool:
        return joint.is_actuated and joint.name not in self.passive

    def chain_joints(self, base: SrdfName, tip: SrdfName, group: str) -> list[str] | None:
        """Joints from base to tip, or None (with a warning: the chain is skipped) if tip
        is not below base."""
        path: list[str] = []
        link = tip.name
        while link != base.name:
            joint = self.parent_joint.get(link)
            if joint is None:
                self.skip(tip.where, "robot-not-a-chain",
                          f"group {group!r}: chain tip {tip.name!r} is not below base "
                          f"{base.name!r} in the URDF tree",
                          "; it is skipped: an rdsl chain runs from a link down to a link "
                          "below it (MoveIt would join the two branches through their common "
                          "ancestor)")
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
        parts = self._group_parts(g) if self._subgroups_known(g) else None
        if len(self.problems) > before or any(s.name in self.broken for s in g.subgroups):
            self.broken.add(name)
        self.active.pop()
        self.done[name] = parts
        return parts

    def _subgroups_known(self, g: SrdfGroup) -> bool:
        """Whether every subgroup of `g` is declared and not skipped itself; else a warning
        that `g` is skipped (srdfdom keeps only groups whose subgroups are all known)."""
        for ref in g.subgroups:
            if ref.name not in self.declared:
                why = (f"contains group {ref.name!r}, which the SRDF does not declare"
                       + _suggest(ref.name, self.declared))
            elif ref.name not in self.active and self.group(ref.name, ref.where) is None \
                    and ref.name not in self.broken:
                why = (f"contains group {ref.name!r}, which is skipped "
                       f"(line {self.declared[ref.name].where.line})")
            else:
                continue
            self.skip(ref.where, "robot-unknown-group", f"group {g.name!r} {why}")
            self.skipped_groups[g.name] = (f"{ref.where.file}:{ref.where.line}: group "
                                           f"{g.name!r} {why}")
            return False
        return True

    def _group_parts(self, g: SrdfGroup) -> _Parts:
        context = f"group {g.name!r}"
        all_joints: set[str] = set()
        own_links: set[str] = set()
        chains: list[tuple[str, str]] = []
        virtual: list[str] = []
        for ref in g.joints:
            if ref.name in self.virtual and ref.name not in self.urdf.joints:
                virtual.append(ref.name)  # MoveIt adds its child link, rdsl never moves it
                if self.virtual[ref.name].child_link in self.urdf.links:
                    own_links.add(self.virtual[ref.name].child_link)
            elif self.joint(ref, context):
                all_joints.add(ref.name)
        for ref in g.links:
            if self.link(ref, context):
                own_links.add(ref.name)
                if ref.name in self.parent_joint:
                    all_joints.add(self.parent_joint[ref.name])
        own_chains: list[tuple[str, str]] = []
        for base, tip in g.chains:
            chain = f"the chain of group {g.name!r}"
            if self.link(base, chain) & self.link(tip, chain):
                path = self.chain_joints(base, tip, g.name)
                if path is not None:
                    all_joints.update(path)
                    own_chains.append((base.name, tip.name))
        if not own_chains and not g.subgroups:  # none listed, or every one skipped
            serial = self.serial_chain(all_joints)
            if serial is not None:
                own_chains.append(serial)
        own_links.update(self.urdf.joints[j].child_link for j in all_joints)
        joints: list[str] = []
        links: list[str] = []
        subgroups: list[str] = []
        others: list[str] = []
        for ref in g.subgroups:  # all declared (`_subgroups_known`)
            sub = self.group(ref.name, ref.where)
            if sub is None:
                continue
            subgroups.append(ref.name)
            joints.extend(j for j in sub.joints if j not in joints)
            others.extend(j for j in sub.other_joints if j not in others)
            links.extend(k for k in sub.links if k not in links)
            chains.extend(c for c in sub.chains if c not in chains)
        ordered = sorted(all_joints, key=self.joint_rank.__getitem__)
        joints.extend(j for j in ordered if self.actuated(self.urdf.joints[j]) and j not in joints)
        links.extend(k for k in sorted(own_links, key=self.link_rank.__getitem__) if k not in links)
        chains.extend(c for c in own_chains if c not in chains)
        others.extend(j for j in [*virtual, *ordered]
                      if j not in joints and j not in others
                      and (j in self.virtual or not self.actuated(self.urdf.joints[j])))
        return _Parts(tuple(joints), tuple(links), tuple(chains), tuple(subgroups),
                      tuple(others))

    def serial_chain(self, joints: set[str]) -> tuple[str, str] | None:
        """(base, tip) if these URDF joints lie on one path from the root and one of them
        is actuated (MoveIt's `isChain()`); else None. Base: the parent link of the first
        joint; tip: the child link of the last."""
        ordered = sorted(joints, key=self.joint_rank.__getitem__)
        if not any(self.actuated(self.urdf.joints[j]) for j in ordered):
            return None
        for upper, lower in zip(ordered, ordered[1:], strict=False):
            if upper not in self.ancestors(lower):
                return None
        return (self.urdf.joints[ordered[0]].parent_link, self.urdf.joints[ordered[-1]].child_link)

    def ancestors(self, joint: str) -> set[str]:
        """The joints on the path from the root to `joint`'s parent link."""
        found: set[str] = set()
        above = self.parent_joint.get(self.urdf.joints[joint].parent_link)
        while above is not None and above not in found:
            found.add(above)
            above = self.parent_joint.get(self.urdf.joints[above].parent_link)
        return found

    def states(self, parts: dict[str, _Parts]) -> dict[str, dict[str, dict[str, float]]]:
        result: dict[str, dict[str, dict[str, float]]] = {name: {} for name in parts}
        for state in self.srdf.group_states:
            if state.group not in self.declared:
                self.skip(state.where, "robot-unknown-group",
                          f"group_state {state.name!r} is for group {state.group!r}, which the "
                          "SRDF does not declare" + _suggest(state.group, self.declared))
                continue
            if state.group not in parts:
                if state.group not in self.broken:
                    self.skip(state.where, "robot-unknown-group",
                              f"group_state {state.name!r} is for group {state.group!r}, "
                              f"which is skipped (line {self.declared[state.group].where.line})")
                continue
            if state.group in self.broken:
                continue
            wanted = parts[state.group].joints
            ignored = {j for j in parts[state.group].other_joints
                       if j in self.passive or j in self.virtual
                       or (j in self.urdf.joints and self.urdf.joints[j].mimic is not None)}
            values: dict[str, float] = {}
            label = f"group_state {state.name!r} of {state.group!r}"
            others: list[SrdfStateValue] = []
            for v in state.values:
                if not self.joint(SrdfName(v.joint, v.where), label, virtual=True):
                    continue
                if v.joint in ignored:
                    continue  # a passive, virtual or mimic joint of the group: not set by rdsl
                if v.joint not in wanted:  # moveit_core's RobotModel skips such a value
                    others.append(v)
                    continue
                j = self.urdf.joints[v.joint]
                value = v.value
                if not j.lower - 1e-9 <= value <= j.upper + 1e-9:
                    limits = f"[{j.lower:g}, {j.upper:g}]"
                    excess = max(j.lower - value, value - j.upper)
                    if excess > STATE_BOUNDS_TOLERANCE:
                        self.fail(v.where, "robot-state-limits",
                                  f"{label}: {v.joint} = {value:g} is outside its limits "
                                  f"{limits}")
                    else:  # as MoveIt's start_state_max_bounds_error lets it
                        value = min(max(value, j.lower), j.upper)
                        self.skip(v.where, "robot-state-clamped",
                                  f"{label}: {v.joint} = {v.value:g} lies {excess:g} outside "
                                  f"its limits {limits}; it is clamped to {value:g}, as MoveIt "
                                  f"clamps a start state within {STATE_BOUNDS_TOLERANCE:g}", "")
                values[v.joint] = value
            if others:  # one warning per state, not one per value
                names = ", ".join(v.joint for v in others)
                self.skip(others[0].where, "robot-state-other-joint",
                          f"{label} sets {names}, which {'is' if len(others) == 1 else 'are'} "
                          f"no actuated joint of that group (its joints: "
                          f"{', '.join(wanted) or 'none'})",
                          "; the value is skipped, as MoveIt skips it" if len(others) == 1
                          else "; the values are skipped, as MoveIt skips them")
            missing = [j for j in wanted if j not in values and j not in _named(state.values)]
            if missing:
                self.fail(state.where, "robot-state-joint",
                          f"group_state {state.name!r} of {state.group!r} leaves "
                          f"{', '.join(missing)} unset; a state sets every joint of its group")
            result[state.group][state.name] = {j: values[j] for j in wanted if j in values}
        return result

    def effectors(self, parts: dict[str, _Parts]) -> tuple[EndEffector, ...]:
        """The end effectors whose parent link and groups exist; the others are skipped."""
        found: list[EndEffector] = []
        for e in self.srdf.end_effectors:
            context = f"end_effector {e.name!r}"
            if not self.link(SrdfName(e.parent_link, e.where), context):
                continue
            missing = next((g for g in (e.group, e.parent_group)
                            if g is not None and g not in parts), None)
            if missing is None:
                found.append(EndEffector(e.name, e.parent_link, e.group, e.parent_group))
            elif missing not in self.declared:
                self.skip(e.where, "robot-unknown-group",
                          f"{context} names group {missing!r}, which the SRDF does not "
                          "declare" + _suggest(missing, self.declared))
            elif missing not in self.broken:
                self.skip(e.where, "robot-unknown-group",
                          f"{context} names group {missing!r}, which is skipped "
                          f"(line {self.declared[missing].where.line})")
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
    effectors = r.effectors(parts)
    for v in srdf.virtual_joints:
        if v.name not in r.virtual:
            continue  # skipped: its child link is not in the URDF
        if v.type not in VIRTUAL_JOINT_TYPES:
            r.fail(v.where, "robot-srdf",
                   f"virtual_joint {v.name!r} has type {v.type!r}; MoveIt knows "
                   + ", ".join(sorted(VIRTUAL_JOINT_TYPES)))
        if v.name in urdf.joints:
            r.fail(v.where, "robot-srdf",
                   f"virtual_joint {v.name!r} has the name of a joint of the URDF")
    disabled: set[frozenset[str]] = set()
    for d in srdf.disabled_collisions:
        a = r.link(SrdfName(d.link1, d.where), "disable_collisions")
        b = a and r.link(SrdfName(d.link2, d.where), "disable_collisions")
        if a and b:
            disabled.add(frozenset((d.link1, d.link2)))
    kept_states = [s.name for s in srdf.group_states
                   if s.group in states and s.name in states[s.group]]
    start = _start_state(kept_states, default_start_state)
    if start and start not in kept_states:
        message = (f"the start state {start!r} is not a group_state"
                   + _suggest(start, set(kept_states)))
        r.problems.append(robot_error(srdf.file, 1, 1, "robot-unknown-state", message))
    if r.problems:
        raise RobotLoadError([*r.problems, *r.warnings])
    groups: dict[str, Group] = {}
    for name, p in parts.items():
        tcp = next((e.parent_link for e in effectors if e.parent_group == name), None)
        if tcp is None and len(p.chains) == 1:
            tcp = p.chains[0][1]
        groups[name] = Group(name, p.joints, p.links, p.chains, p.subgroups, tcp,
                             len(p.chains) == 1, states[name], p.other_joints)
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
                             for v in srdf.virtual_joints if v.name in r.virtual),
        passive_joints=frozenset(r.passive),
        default_start_state=start,
        warnings=tuple(sorted(r.warnings, key=lambda d: d.sort_key)),
        skipped_groups=dict(r.skipped_groups),
    )


def _start_state(states: list[str], wanted: str | None) -> str:
    """The start state: `wanted`, else `home` if a group has it, else the first state."""
    if wanted is not None:
        return wanted
    if "home" in states:
        return "home"
    return states[0] if states else ""
