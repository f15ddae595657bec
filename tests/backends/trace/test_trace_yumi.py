"""The trace back end against the project's real YuMi model (robots/yumi): joint kinds,
limits and SRDF states come from the URDF/SRDF through `unit_planner_for`."""

from __future__ import annotations

import math
from typing import Literal

import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.planning.planner import joint_specs, unit_planner_for
from rdsl.backends.trace import run_trace
from rdsl.ir import program as ir
from rdsl.ir.program import Loc
from rdsl.robots.model import RobotModel
from tests.backends.trace_builders import FILE, jv


def lowered(model: RobotModel, *body: ir.Stmt) -> ir.Program:
    joints = {name: group.joints for name, group in model.groups.items()}
    return ir.Program(FILE, "yumi", tuple(model.groups), joints, {}, tuple(body))


def motion(model: RobotModel, component: str, line: int, target: ir.Expr | None = None,
           state: str | None = None) -> ir.Motion:
    kind: Literal["moveTo", "state"] = "state" if state else "moveTo"
    return ir.Motion(component, kind, target, state, model.groups[component].joints,
                     Loc(line, 1))


def test_states_and_joint_targets_from_the_real_model(yumi: RobotModel) -> None:
    prog = lowered(yumi, motion(yumi, "left_arm", 1, state="ready"),
                   motion(yumi, "left_gripper", 2, state="open"),
                   motion(yumi, "both_arms", 3, target=jv(*[0] * 14)))
    trace = run_trace(prog, unit_planner_for(yumi), start_joints=yumi.start_configuration()
                      ).trace
    ready, gripper, both = trace.motions
    expected = yumi.groups["left_arm"].states["ready"]
    assert ready.target_joints == tuple(expected[j] for j in yumi.groups["left_arm"].joints)
    assert gripper.target_joints == tuple(yumi.groups["left_gripper"].states["open"].values())
    assert (both.start, both.after) == (1.0, (0,))


def test_real_limits_are_enforced(yumi: RobotModel) -> None:
    specs = joint_specs(yumi)
    j2 = specs["yumi_joint_2_l"]
    assert j2.kind == "revolute" and j2.upper is not None
    too_far = math.degrees(j2.upper) + 1.0
    prog = lowered(yumi, motion(yumi, "left_arm", 4, target=jv(0, too_far, 0, 0, 0, 0, 0)))
    with pytest.raises(RunError) as info:
        run_trace(prog, unit_planner_for(yumi))
    assert info.value.diagnostic.code == "joint-limit"
    assert f"joint 2 of left_arm (yumi_joint_2_l) is {too_far:g} deg, outside its limits" \
        in info.value.diagnostic.message
