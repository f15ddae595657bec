"""The time models: IK for Cartesian targets (both), ruckig durations (`model`), clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.planning.planner import PlanningError, PlanRequest, unit_planner_for
from rdsl.backends.planning.trajectory import rest_to_rest_duration
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.trace import run_trace
from rdsl.ir.poses import angular_distance, cvector_to_matrix
from rdsl.ir.transformation import mirror_y
from rdsl.ir.vectors import CVectorValue, JVectorValue
from rdsl.robots.limits import joint_limits
from rdsl.robots.model import RobotModel
from tests.backends.programs import Builder, cv, jv

PICK = (0.40, 0.20, 0.10, 180.0, 0.0, 90.0)


def request(model: RobotModel, component: str, target: CVectorValue | JVectorValue | None,
            state: str | None = None) -> PlanRequest:
    joints = model.groups[component].joints
    start = model.start_configuration()
    return PlanRequest(component, "state" if state else "moveTo", joints,
                       tuple(start[j] for j in joints), target, state)


def test_a_cartesian_target_is_solved_within_a_tenth_of_a_millimetre(yumi: RobotModel) -> None:
    planner = model_planner_for(yumi)
    planned = planner.plan(request(yumi, "left_arm", CVectorValue(PICK)))
    assert planned.target_joints is not None
    reached = planner.kinematics("left_arm").fk(planned.target_joints)
    target = cvector_to_matrix(PICK)
    assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) < 1e-4
    assert angular_distance(reached[:3, :3], target[:3, :3]) < np.radians(0.1)
    assert planned.target_pose == pytest.approx((0.40, 0.20, 0.10, np.pi, 0.0, np.pi / 2))
    start = yumi.start_configuration()
    joints = yumi.groups["left_arm"].joints
    assert planned.duration == pytest.approx(rest_to_rest_duration(
        joint_limits(yumi), joints, [start[j] for j in joints], planned.target_joints))
    again = model_planner_for(yumi).plan(request(yumi, "left_arm", CVectorValue(PICK)))
    assert again.target_joints == planned.target_joints  # deterministic


def test_an_unreachable_pose_is_an_error_that_names_it(yumi: RobotModel) -> None:
    with pytest.raises(PlanningError) as caught:
        model_planner_for(yumi).plan(request(yumi, "left_arm",
                                             CVectorValue((1.5, 0.2, 0.1, 180, 0, 90))))
    assert caught.value.code == "unreachable-pose"
    assert "[1.5, 0.2, 0.1, 180, 0, 90]" in caught.value.message
    assert "left_arm" in caught.value.message


def test_joint_targets_and_states(yumi: RobotModel) -> None:
    planner = model_planner_for(yumi)
    opened = planner.plan(request(yumi, "left_gripper", None, "open"))
    assert opened.target_joints == (0.025,) and opened.duration > 0.1
    home = (0.0, -130.0, 135.0, 30.0, 0.0, 40.0, 0.0)
    stay = planner.plan(request(yumi, "left_arm", JVectorValue(home)))
    assert stay.duration < 0.05  # the SRDF stores home rounded to 4 decimals of a radian
    with pytest.raises(PlanningError) as caught:
        planner.plan(request(yumi, "left_arm", JVectorValue((0, 90, 0, 0, 0, 0, 0))))
    assert caught.value.code == "joint-limit"


def test_the_trace_back_end_runs_the_model_time_model(yumi: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.move("left_arm", cv(*PICK), 3),
                        b.transform(mirror_y(), b.move("right_arm", cv(*PICK), 5), line=4),
                        b.state("left_gripper", "open", 6))
    result = get_backend("trace").run(program, yumi, RunOptions(time_model="model"))
    left, right, gripper = result.trace.motions
    assert result.trace.time_model == "model"
    assert left.start == right.start == gripper.start == 0.0
    assert left.end == pytest.approx(right.end, rel=0.05)  # mirror images take about as long
    assert right.target_pose is not None and right.target_pose[1] == pytest.approx(-0.20)


def test_an_unreachable_target_stops_the_planned_run_at_its_line(yumi: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.move("left_arm", jv(0, -130, 135, 30, 0, 40, 0), 2),
                        b.move("left_arm", cv(0.9, 0.9, 0.9, 0, 0, 0), 7))
    with pytest.raises(RunError) as caught:
        run_trace(program, model_planner_for(yumi), start_joints=yumi.start_configuration())
    assert caught.value.diagnostic.span.line == 7
    assert caught.value.diagnostic.code == "unreachable-pose"


# --- the `unit` time model solves the same IK ------------------------------------------------


def test_the_unit_time_model_solves_ik_like_the_model_time_model(yumi: RobotModel,
                                                                  panda: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.move("left_arm", cv(*PICK), 3),
                        b.transform(mirror_y(), b.move("right_arm", cv(*PICK), 5), line=4),
                        b.move("left_arm", cv(0.35, 0.25, 0.3, 180, 0, 45), 6),
                        b.state("left_gripper", "open", 7))
    start = yumi.start_configuration()
    unit = run_trace(program, unit_planner_for(yumi), start_joints=start).trace
    model = run_trace(program, model_planner_for(yumi), start_joints=start).trace
    assert [m.target_joints for m in unit.motions] == [m.target_joints for m in model.motions]
    assert all(m.target_joints is not None for m in unit.motions)
    assert [m.end - m.start for m in unit.motions] == [1.0, 1.0, 1.0, 1.0]  # exactly 1 s
    # the Panda's hand keeps its value while panda_arm_hand moves (the rest rule)
    p = Builder(panda)
    hand = p.program(p.move("panda_arm_hand", cv(0.5, 0.1, 0.4, 180, 0, 0), 2))
    start = panda.start_configuration()
    (moved,) = run_trace(hand, unit_planner_for(panda), start_joints=start).trace.motions
    assert moved.target_joints is not None
    assert moved.target_joints[-1] == start["panda_finger_joint1"]


def test_an_unreachable_pose_fails_under_the_unit_time_model_too(yumi: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.move("left_arm", cv(*PICK), 2),
                        b.move("left_arm", cv(0.7, 0.2, 0.4, 180, 0, 90), 7))  # inside the sphere
    start = yumi.start_configuration()
    errors = []
    for planner in (unit_planner_for(yumi), model_planner_for(yumi)):
        with pytest.raises(RunError) as caught:
            run_trace(program, planner, start_joints=start)
        errors.append(caught.value)
    unit, model = errors
    assert unit.diagnostic.code == "unreachable-pose" and unit.diagnostic.span.line == 7
    assert unit.diagnostic.message == model.diagnostic.message
    assert "is not reachable by left_arm: the closest configuration found is" in \
        unit.diagnostic.message
    # the trace so far is kept, with the first motion's joint targets
    assert unit.trace is not None and len(unit.trace.motions) == 1
    assert unit.trace.motions[0].target_joints is not None


def test_the_unit_time_model_pulls_toward_the_chosen_start_state(yumi: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.move("left_arm", cv(*PICK), 2))
    for state in ("home", "ready"):
        start = yumi.start_configuration(state)
        unit = run_trace(program, unit_planner_for(yumi, state), start_joints=start).trace
        model = run_trace(program, model_planner_for(yumi, state), start_joints=start).trace
        assert unit.motions[0].target_joints == model.motions[0].target_joints
    result = get_backend("trace").run(program, yumi, RunOptions(time_model="unit",
                                                                start_state="ready"))
    assert result.trace.motions[0].target_joints == model.motions[0].target_joints
