"""The robot model every stage of rdsl is checked and run against: plain frozen data.

A `RobotModel` is the URDF's joints plus the SRDF's groups, resolved: each `Group` knows its
actuated joints in order, its links, its chains, its subgroups, its tool centre point and its
named states. It is built by `rdsl.robots.library` and never changes afterwards.

Units are SI throughout: radians for revolute joints, metres for prismatic joints.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import attrs

from rdsl.ast_spec.source import Diagnostic

ACTUATED_TYPES: frozenset[str] = frozenset({"revolute", "continuous", "prismatic"})
"""Joint types that a JVector sets: one value each (mimic and passive joints excluded)."""


@attrs.frozen
class Joint:
    """One URDF joint. `lower`/`upper` are -inf/+inf for continuous joints (SI units)."""

    name: str
    type: str
    parent_link: str
    child_link: str
    lower: float
    upper: float
    velocity: float
    effort: float
    mimic: str | None = None
    mimic_multiplier: float = 1.0
    mimic_offset: float = 0.0

    @property
    def is_actuated(self) -> bool:
        """A joint with one degree of freedom of its own (not fixed, not a mimic)."""
        return self.type in ACTUATED_TYPES and self.mimic is None

    def clamp(self, value: float) -> float:
        return min(max(value, self.lower), self.upper)


@attrs.frozen
class Group:
    """One SRDF group, i.e. one concrete component of the language (docs/language.md A6).

    - `joints`: actuated joints in the order a JVector lists them (A4): base to tip for a
      chain or a joint list; for a group of subgroups, the subgroups' joints in subgroup order
      followed by the group's own further joints (YuMi `both_arms`: left 7, then right 7).
    - `chains`: every (base, tip) chain of the group and of its subgroups.
    - `tcp_link`: the `parent_link` of the SRDF end effector whose `parent_group` is this
      group, else the tip of its single chain, else None (A4).
    - `is_chain`: the group is an SRDF chain or contains exactly one chain; such a group
      offers `moveTo(CVector)` (A7).
    - `states`: SRDF group_state name -> joint name -> value (SI).
    - `other_joints`: the group's joints that a JVector does not set (fixed, mimic, passive
      and the SRDF's virtual joints), in tree order. A group with `joints == ()` is a
      component that cannot move (`can_move`); these say why.
    """

    name: str
    joints: tuple[str, ...]
    links: tuple[str, ...]
    chains: tuple[tuple[str, str], ...]
    subgroups: tuple[str, ...]
    tcp_link: str | None
    is_chain: bool
    states: dict[str, dict[str, float]]
    other_joints: tuple[str, ...] = ()

    @property
    def can_move(self) -> bool:
        """Whether the group has an actuated joint (a JVector of at least one value)."""
        return bool(self.joints)


@attrs.frozen
class EndEffector:
    """An SRDF end_effector: the `group` (a gripper) attached at `parent_link`."""

    name: str
    parent_link: str
    group: str
    parent_group: str | None


@attrs.frozen
class VirtualJoint:
    """An SRDF virtual_joint connecting the robot's root link to a fixed frame."""

    name: str
    type: str
    parent_frame: str
    child_link: str


@attrs.frozen(eq=False)
class RobotModel:
    """A robot: URDF joints and SRDF groups resolved into the language's components.

    Compared and hashed by identity: a model is loaded once and shared (docs/design.md).
    """

    name: str
    urdf_path: str
    srdf_path: str
    base_link: str
    joints: dict[str, Joint]
    groups: dict[str, Group]
    end_effectors: tuple[EndEffector, ...]
    disabled_collisions: frozenset[frozenset[str]]
    virtual_joints: tuple[VirtualJoint, ...]
    passive_joints: frozenset[str]
    default_start_state: str
    warnings: tuple[Diagnostic, ...] = ()
    """The SRDF elements skipped while loading (robots/resolve.py), as warnings with their
    file and line; `rdsl check`, `run` and `build` print them before the program's own."""
    skipped_groups: dict[str, str] = attrs.field(factory=dict)
    """Group name -> why it was skipped (`FILE:LINE: message`), for the note of an
    unknown-component error on a program's use of it."""

    @property
    def actuated_joints(self) -> tuple[str, ...]:
        """Every actuated, non-passive joint, in URDF tree order (root to leaves)."""
        return tuple(
            n for n, j in self.joints.items() if j.is_actuated and n not in self.passive_joints
        )

    def group_joint_types(self, group: str) -> tuple[str, ...]:
        """The URDF types of the group's actuated joints, in JVector order."""
        return tuple(self.joints[j].type for j in self.groups[group].joints)

    def group_limits(self, group: str) -> tuple[tuple[float, float], ...]:
        """(lower, upper) of the group's actuated joints, in JVector order (SI)."""
        joints = (self.joints[j] for j in self.groups[group].joints)
        return tuple((j.lower, j.upper) for j in joints)

    def state_names(self) -> tuple[str, ...]:
        """Every group_state name of the SRDF, each once, in SRDF order."""
        seen: dict[str, None] = {}
        for group in self.groups.values():
            seen.update(dict.fromkeys(group.states))
        return tuple(seen)

    def start_configuration(self, state: str | None = None) -> dict[str, float]:
        """The value of every actuated joint at the start of a run from the named state.

        Rule: go through the groups in SRDF order; every group that has a group_state called
        `state` sets its joints to that state's values (a later group overrides an earlier
        one for a shared joint). A joint that no such group sets starts at 0 clamped into its
        limits. `state=None` means `default_start_state`. Raises KeyError if no group has
        the state, so that a misspelt `--start-state` is not silently all zeros.
        """
        name = self.default_start_state if state is None else state
        values = {j: _zero_in_limits(self.joints[j]) for j in self.actuated_joints}
        found = False
        for group in self.groups.values():
            if name in group.states:
                found = True
                values.update(
                    {j: v for j, v in group.states[name].items() if j in values}
                )
        if not found and name:
            raise KeyError(f"no group of robot {self.name!r} has a state {name!r}")
        return values

    def why_not_actuated(self, joint: str) -> str:
        """Why a joint of a group is not in its JVector, in a few words (for messages)."""
        if any(v.name == joint for v in self.virtual_joints) and joint not in self.joints:
            return "a virtual joint of the SRDF, and rdsl never moves the robot's base"
        if joint in self.passive_joints:
            return "passive"
        found = self.joints.get(joint)
        if found is None:
            return "unknown"
        if found.mimic is not None:
            return f"a mimic of {found.mimic}"
        return found.type  # fixed, floating or planar

    def joints_overlap(self, g1: str, g2: str) -> bool:
        """Whether two groups share an actuated joint (their motions never run together, A9)."""
        return not set(self.groups[g1].joints).isdisjoint(self.groups[g2].joints)

    def chain_groups(self) -> tuple[str, ...]:
        """The groups that offer `moveTo(CVector)`: chains with a tool centre point."""
        return tuple(n for n, g in self.groups.items() if g.is_chain and g.tcp_link is not None)


def _zero_in_limits(joint: Joint) -> float:
    value = joint.clamp(0.0)
    return 0.0 if math.isinf(value) else value


def freeze_states(states: Mapping[str, Mapping[str, float]]) -> dict[str, dict[str, float]]:
    """A copy of nested state mappings as plain dicts (what `Group.states` holds)."""
    return {name: dict(values) for name, values in states.items()}
