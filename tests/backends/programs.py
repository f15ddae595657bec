"""Lowered programs built by hand for the PyBullet and planning tests, from a real robot
model's groups.

Values are in the language's user units (metres, degrees), as lowering produces them.
"""

from __future__ import annotations

import math

import numpy as np

from rdsl.backends.trace_format import Trace, TraceMotion
from rdsl.ir import program as ir
from rdsl.ir.poses import angular_distance, rpy_to_matrix
from rdsl.ir.program import Loc
from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import CVectorValue, JVectorValue
from rdsl.robots.model import RobotModel

FILE = "sim_test.rdsl"


def cv(*values: float, line: int = 1) -> ir.Const:
    return ir.Const(CVectorValue(tuple(float(v) for v in values)), "CVector", Loc(line, 1))


def jv(*values: float, line: int = 1) -> ir.Const:
    return ir.Const(JVectorValue(tuple(float(v) for v in values)), "JVector", Loc(line, 1))


class Builder:
    """Motions and syncs of one robot's components (joints taken from the model)."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model

    def move(self, component: str, target: ir.Expr, line: int) -> ir.Motion:
        return ir.Motion(component, "moveTo", target, None, self.model.groups[component].joints,
                         Loc(line, 5))

    def state(self, component: str, name: str, line: int) -> ir.Motion:
        return ir.Motion(component, "state", None, name, self.model.groups[component].joints,
                         Loc(line, 5))

    @staticmethod
    def sync(*components: str, line: int) -> ir.Sync:
        return ir.Sync(tuple(components), Loc(line, 1))

    @staticmethod
    def transform(value: Transformation, *body: ir.Stmt, line: int) -> ir.Transform:
        return ir.Transform(ir.Const(value, "Transformation", Loc(line, 1)), tuple(body),
                            Loc(line, 1))

    def program(self, *body: ir.Stmt) -> ir.Program:
        joints = {name: group.joints for name, group in self.model.groups.items()}
        return ir.Program(FILE, self.model.name, tuple(self.model.groups), joints, {},
                          tuple(body))


def pose_errors(motion: TraceMotion) -> tuple[float, float]:
    """(position error in metres, orientation error in radians) of reached vs target pose."""
    assert motion.target_pose is not None and motion.reached_pose is not None
    target, reached = np.array(motion.target_pose), np.array(motion.reached_pose)
    position = float(np.linalg.norm(target[:3] - reached[:3]))
    angle = angular_distance(rpy_to_matrix(*target[3:]), rpy_to_matrix(*reached[3:]))
    return position, angle


def assert_accurate(trace: Trace) -> int:
    """Every reached pose within 1 mm and 0.5 degree of its target; the number checked."""
    checked = 0
    for motion in trace.motions:
        if motion.target_pose is None:
            continue
        position, angle = pose_errors(motion)
        assert position < 1e-3, (motion.id, motion.line, position)
        assert angle < math.radians(0.5), (motion.id, motion.line, math.degrees(angle))
        checked += 1
    return checked


def critical_path(trace: Trace) -> float:
    """The longest chain of planned durations along the `after` dependencies."""
    finish: dict[int, float] = {}
    for m in sorted(trace.motions, key=lambda m: m.id):
        ready = max((finish[a] for a in m.after if a in finish), default=0.0)
        finish[m.id] = ready + (m.planned_end - m.planned_start)
    return max(finish.values(), default=0.0)


def assert_dependencies_respected(trace: Trace) -> None:
    """No motion starts in simulation before every motion it waits for has ended."""
    by_id = {m.id: m for m in trace.motions}
    for m in trace.motions:
        for a in m.after:
            assert m.start >= by_id[a].end - 1e-9, (m.id, a)
