"""Joint targets fit the component they are given to (docs/language.md A4).

A JVector given to `C.moveTo` lists one value per joint of C, in C's JVector order
(`Group.joints`): it must have exactly that many values (`jvector-length`), and every value
that is known statically must lie within that joint's URDF limits (`joint-limit`). Values are
in user units: degrees for revolute joints, metres for prismatic ones; the message shows the
limit in the same units.

A component whose SRDF group has no actuated joint (only fixed, mimic, passive or virtual
ones: the PR2's `base`, made of its virtual joint) cannot move: every motion of it
(`moveTo`, a named state) is `component-cannot-move`, naming its joints and why none moves.

Checked when the JVector is known here: a JVector literal written as the argument (its length
always; each element whose value `constants.const_value` knows), or any argument whose whole
value is known (a variable with a known value). A call `X.moveTo(j)` on an abstract X inside a
function on X is checked against every concrete member of X, and the message names it.
"""

from __future__ import annotations

import math

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import robot as robot_
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import Call, Expr, JVectorLit, PredefinedFunc
from rdsl.ast_spec.source import Diagnostic, error
from rdsl.ir.vectors import JVectorValue
from rdsl.robots.model import Joint, RobotModel

aspect = Aspect(__name__)

TOLERANCE = {"deg": 0.005, "m": 0.00005}
"""How far a value may lie outside a limit, per unit: half the precision limits are shown
with (0.01 deg, 0.1 mm). URDF limits are radians rounded from degrees (2.15548 rad is
123.4995 deg): a target written as the limit the message shows, -123.5, is accepted."""


@attrs.frozen
class JointTarget:
    """What is statically known of a JVector argument: its length and, per element, the
    value (None: not known) and the node to report it at."""

    length: int
    values: tuple[float | None, ...]
    nodes: tuple[Expr, ...]


def known_target(arg: Expr) -> JointTarget | None:
    """The statically known part of a JVector argument, or None when nothing is known."""
    if isinstance(arg, JVectorLit):
        elements = tuple(arg.element_list)
        values = tuple(_number(constants_.value_of(x)) for x in elements)
        return JointTarget(len(elements), values, elements)
    value = constants_.const_value(arg)
    if isinstance(value, JVectorValue):
        return JointTarget(len(value.values), tuple(value.values), (arg,) * len(value.values))
    return None


def _number(value: object) -> float | None:
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    return None


def user_limits(joint: Joint) -> tuple[float, float]:
    """A joint's (lower, upper) limit in user units: degrees (revolute), metres (prismatic);
    infinite for a continuous joint."""
    if joint.type == "prismatic":
        return (joint.lower, joint.upper)
    return (math.degrees(joint.lower), math.degrees(joint.upper))


def _unit(joint: Joint) -> str:
    return "m" if joint.type == "prismatic" else "deg"


def _format(value: float, unit: str) -> str:
    """Degrees to 0.01 (limits are radians in the URDF), metres to 0.1 mm, no trailing 0s."""
    text = f"{value:.2f}" if unit == "deg" else f"{value:.4f}"
    text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def moved_components(call: Call) -> tuple[str, ...]:
    """The concrete components whose joints a `moveTo(JVector)` call sets: its receiver, or
    every member of the abstract receiver; () when the call is not one."""
    target = function_lookup_.resolve(call)
    if not isinstance(target, PredefinedFunc) or target.kind != predefined_.MOVE_JOINTS:
        return ()
    if call.receiver is None:
        return ()
    component = components_.component_of(call.receiver)
    if component is None:
        return ()
    if component.is_concrete:
        return (component.name,)
    return components_.concrete_members(components_.compilation_of(call), component.name)


def target_problems(model: RobotModel, component: str, target: JointTarget, at: Expr,
                    abstract: str | None) -> list[Diagnostic]:
    """The problems of one known joint target for one concrete component (pure)."""
    joints = [model.joints[j] for j in model.groups[component].joints]
    on = component if abstract is None else f"{component} (a member of {abstract})"
    assert at.span is not None
    if not joints:
        return []  # `component-cannot-move` says it, at the call
    if target.length != len(joints):
        names = ", ".join(j.name for j in joints)
        return [error(at.span, "jvector-length",
                      f"{on} has {len(joints)} joint{'s' if len(joints) != 1 else ''}, but "
                      f"the JVector has {target.length} value"
                      f"{'s' if target.length != 1 else ''}",
                      f"the joints of {component}, in order: {names}")]
    problems = []
    for index, (joint, value, node) in enumerate(zip(joints, target.values, target.nodes,
                                                     strict=True), start=1):
        if value is None:
            continue
        lower, upper = user_limits(joint)
        unit = _unit(joint)
        if lower - TOLERANCE[unit] <= value <= upper + TOLERANCE[unit]:
            continue
        assert node.span is not None
        problems.append(error(
            node.span, "joint-limit",
            f"joint {index} of {on} ({joint.name}) is {_format(value, unit)} {unit}, outside "
            f"its limits [{_format(lower, unit)}, {_format(upper, unit)}] {unit}"))
    return problems


@aspect.syn(Call)
def joint_target_problems(call: Call) -> tuple[Diagnostic, ...]:
    """The problems of a `moveTo(JVector)` call's known argument, for each moved component
    (a tuple: memoised for every call, and most have none; `()` costs no object)."""
    moved = moved_components(call)
    if not moved or len(call.arg_list) != 1:
        return ()
    arg = call.arg_list[0]
    target = known_target(arg)
    if target is None:
        return ()
    model = robot_.robot_model(call)
    component = components_.component_of(call.receiver) if call.receiver else None
    abstract = component.name if component is not None and not component.is_concrete else None
    return tuple(problem for c in moved
                 for problem in target_problems(model, c, target, arg, abstract))


@aspect.contribute("problems", on=Call, each=True)
def _joint_targets(call: Call) -> tuple[Diagnostic, ...]:
    return joint_target_problems(call)


_MOTIONS = frozenset({predefined_.MOVE_JOINTS, predefined_.MOVE_POSE, predefined_.STATE})


def cannot_move_message(model: RobotModel, component: str, abstract: str | None) -> str:
    """Why `component` cannot move: its group has no actuated joint (names each joint)."""
    group = model.groups[component]
    on = component if abstract is None else f"{component} (a member of {abstract})"
    why = "; ".join(f"{j} is {model.why_not_actuated(j)}" for j in group.other_joints)
    return (f"{on} cannot move: its SRDF group has no actuated joint"
            + (f" ({why})" if why else " (it has no joints)"))


@aspect.syn(Call)
def cannot_move_problems(call: Call) -> tuple[Diagnostic, ...]:
    """`component-cannot-move` for a predefined motion of a component without actuated
    joints: the group that declares it, or each concrete member of an abstract receiver."""
    target = function_lookup_.resolve(call)
    if not isinstance(target, PredefinedFunc) or target.kind not in _MOTIONS:
        return ()
    if call.receiver is None or target.receiver is None:
        return ()
    component = components_.component_of(call.receiver)
    if component is None:
        return ()
    model = robot_.robot_model(call)
    if component.is_concrete:
        moved: tuple[str, ...] = (target.receiver.name,)
        abstract = None
    else:
        moved = components_.concrete_members(components_.compilation_of(call), component.name)
        abstract = component.name
    stuck = [c for c in moved if c in model.groups and not model.groups[c].can_move]
    if not stuck:  # the span is read only for a problem (an edit that moves it re-reads it)
        return ()
    span = call.span
    assert span is not None
    return tuple(error(span, "component-cannot-move", cannot_move_message(model, c, abstract))
                 for c in stuck)


@aspect.contribute("problems", on=Call, each=True)
def _cannot_move(call: Call) -> tuple[Diagnostic, ...]:
    return cannot_move_problems(call)
