"""Short builders of Part B lowered programs (docs/language.md Part B) for the back ends' tests.

Until lowering produces the Part B IR, tests build it by hand. `Robot(model)` makes motions
with the real joint lists of a robot model; the module-level helpers make expressions and
statements. `run(prog, ...)` runs a program on the trace back end and returns the result and
what it printed.
"""

from __future__ import annotations

import io
from typing import Literal, cast

import attrs

from rdsl.backends.planning.planner import MotionPlanner, unit_planner_for
from rdsl.backends.result import RunResult
from rdsl.backends.trace import run_trace
from rdsl.ir import program as ir
from rdsl.ir.program import CompareOp, GetterKind, Loc, MotionKind, SetterKind, TypeName
from rdsl.ir.vectors import ComponentValue, ObjectValue
from rdsl.robots.model import RobotModel
from tests.backends.trace_builders import COMPONENT_JOINTS, COMPONENTS, FILE, at


def true(line: int = 1) -> ir.Const:
    return ir.Const(True, "bool", at(line))


def false(line: int = 1) -> ir.Const:
    return ir.Const(False, "bool", at(line))


def text(value: str, line: int = 1) -> ir.Const:
    return ir.Const(value, "string", at(line))


def comp(name: str, line: int = 1) -> ir.Const:
    return ir.Const(ComponentValue(name), "Component", at(line))


def obj(name: str, line: int = 1) -> ir.Const:
    return ir.Const(ObjectValue(name), "Object", at(line))


def compare(op: CompareOp, left: ir.Expr, right: ir.Expr, line: int = 1) -> ir.Compare:
    return ir.Compare(op, left, right, at(line))


def logic(op: Literal["&&", "||"], left: ir.Expr, right: ir.Expr, line: int = 1) -> ir.Logic:
    return ir.Logic(op, left, right, at(line))


def not_(operand: ir.Expr, line: int = 1) -> ir.Not:
    return ir.Not(operand, at(line))


def field(target: ir.Expr, name: ir.CVectorField, line: int = 1) -> ir.Field:
    return ir.Field(target, name, at(line))


_GETTER_TYPES: dict[str, TypeName] = {"getPosition": "CVector", "getJoints": "JVector",
                                      "contact": "bool", "holding": "bool"}


def getter(component: str, kind: GetterKind, line: int = 1, col: int = 1) -> ir.Getter:
    return ir.Getter(component, kind, Loc(line, col), _GETTER_TYPES[kind])


def locate(name: str, line: int = 1) -> ir.Locate:
    return ir.Locate(obj(name, line), at(line))


def print_(*arguments: ir.Expr, line: int = 1) -> ir.Print:
    return ir.Print(tuple(arguments), at(line))


def if_(condition: ir.Expr, then: tuple[ir.Stmt, ...], orelse: tuple[ir.Stmt, ...] = (),
        line: int = 1, elifs: tuple[tuple[ir.Expr, tuple[ir.Stmt, ...]], ...] = ()) -> ir.If:
    return ir.If(((condition, then), *elifs), orelse, at(line))


def while_(condition: ir.Expr, *body: ir.Stmt, line: int = 1) -> ir.While:
    return ir.While(condition, tuple(body), at(line))


def follows(follower: str, master: str, *body: ir.Stmt, line: int = 1) -> ir.Follows:
    return ir.Follows(follower, master, tuple(body), at(line))


def together(components: tuple[str, ...], *body: ir.Stmt, line: int = 1) -> ir.Together:
    return ir.Together(components, tuple(body), at(line))


def setter(component: str, kind: SetterKind, value: ir.Expr, line: int = 1) -> ir.Setter:
    return ir.Setter(component, kind, value, at(line))


def sync_after(components: tuple[str, ...], after: tuple[str, ...] | None,
               line: int = 1) -> ir.Sync:
    return ir.Sync(components, at(line), after)


def dispatch(receiver: ir.Expr, cases: dict[str, tuple[ir.Stmt, ...]],
             line: int = 1) -> ir.Dispatch:
    return ir.Dispatch(receiver, tuple(cases.items()), at(line))


def box(name: str, pose: tuple[float, ...], size: tuple[float, float, float],
        fixed: bool = False, line: int = 1) -> ir.ObjectDecl:
    six = cast(tuple[float, float, float, float, float, float], tuple(map(float, pose)))
    return ir.ObjectDecl(f"{name}@{line}", name, "box", fixed, six, tuple(map(float, size)),
                         at(line))


@attrs.frozen
class Robot:
    """Motions with the joints of a real robot model (default: the YuMi-like test joints)."""

    model: RobotModel | None = None

    def joints(self, component: str) -> tuple[str, ...]:
        if self.model is None:
            return COMPONENT_JOINTS[component]
        return self.model.groups[component].joints

    def move(self, component: str, target: ir.Expr, line: int, kind: MotionKind = "moveTo",
             vias: tuple[ir.Expr, ...] = (), force: ir.Expr | None = None,
             col: int = 1) -> ir.Motion:
        return ir.Motion(component, kind, target, None, self.joints(component), Loc(line, col),
                         vias, force)

    def state(self, component: str, name: str, line: int) -> ir.Motion:
        return ir.Motion(component, "state", None, name, self.joints(component), at(line))

    def program(self, *body: ir.Stmt, objects: tuple[ir.ObjectDecl, ...] = (),
                functions: tuple[ir.Function, ...] = ()) -> ir.Program:
        if self.model is None:
            components, joints = COMPONENTS, COMPONENT_JOINTS
        else:
            components = tuple(self.model.groups)
            joints = {n: g.joints for n, g in self.model.groups.items()}
        return ir.Program(FILE, "yumi", components, joints, {f.id: f for f in functions},
                          tuple(body), objects)


@attrs.frozen
class Ran:
    result: RunResult
    printed: str


def run(prog: ir.Program, model: RobotModel | None = None,
        planner: MotionPlanner | None = None, max_time: float | None = None) -> Ran:
    """Run on the trace back end (the `unit` time model of `model` unless `planner` is
    given), from the model's start state; what `print` wrote is `printed`."""
    out = io.StringIO()
    if planner is None:
        assert model is not None
        planner = unit_planner_for(model)
    start = None if model is None else model.start_configuration()
    result = run_trace(prog, planner, max_time, start_joints=start, robot=model, stdout=out)
    return Ran(result, out.getvalue())
