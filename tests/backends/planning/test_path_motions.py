"""Part B motions through the planners (B3, B4): both time models, the YuMi and the Panda."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.motions import relative_end
from rdsl.backends.planning.planner import (
    PlannedMotion,
    PlanningError,
    PlanRequest,
    RequestKind,
    unit_planner_for,
)
from rdsl.backends.world.objects import WorldObject
from rdsl.ir.poses import Matrix, angular_distance, cvector_to_matrix, matrix_to_cvector
from rdsl.ir.transformation import (
    Transformation,
    apply_cvector,
    apply_pose,
    mirror_x,
    mirror_y,
    rotate_z,
    translate,
)
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.limits import approach_speed, cartesian_speed_limit
from rdsl.robots.model import RobotModel

PICK = (0.40, 0.20, 0.10, 180.0, 0.0, 90.0)
PANDA_PICK = (0.40, 0.0, 0.40, 180.0, 0.0, 0.0)


@pytest.fixture(scope="module")
def planner(yumi: RobotModel) -> ModelPlanner:
    return model_planner_for(yumi)


def at(planner: ModelPlanner, component: str, pose: Sequence[float]) -> tuple[float, ...]:
    """The joints of `component` with its TCP at `pose` (a moveTo from the start state)."""
    joints = planner.model.groups[component].joints
    start = planner.model.start_configuration()
    planned = planner.plan(PlanRequest(component, "moveTo", joints,
                                       tuple(start[j] for j in joints), CVectorValue(pose)))
    assert planned.target_joints is not None
    return planned.target_joints


def make_request(planner: ModelPlanner, component: str, kind: RequestKind,
            start: tuple[float, ...], target: Sequence[float] | None, **fields: object
            ) -> PlanRequest:
    joints = planner.model.groups[component].joints
    value = None if target is None else CVectorValue(tuple(target))  # type: ignore[arg-type]
    return PlanRequest(component, kind, joints, start, value, **fields)  # type: ignore[arg-type]


def fk(planner: ModelPlanner, component: str, q: Sequence[float]) -> Matrix:
    return planner.kinematics(component).fk(q)


def on_segment(point: Matrix, a: Matrix, b: Matrix) -> float:
    """The distance (m) of a point from the segment a-b."""
    d = b - a
    t = min(1.0, max(0.0, float((point - a) @ d / (d @ d))))
    return float(np.linalg.norm(point - (a + t * d)))


@pytest.mark.parametrize(("robot", "component", "start", "end"), [
    ("yumi", "left_arm", PICK, (0.45, 0.25, 0.15, 180.0, 0.0, 120.0)),
    ("panda", "panda_arm", PANDA_PICK, (0.50, 0.10, 0.30, 180.0, 20.0, 30.0)),
])
def test_move_linear_stays_within_1_mm_of_the_straight_line(
        request: pytest.FixtureRequest, robot: str,
        component: str, start: tuple[float, ...], end: tuple[float, ...]) -> None:
    model = request.getfixturevalue(robot)
    planner = model_planner_for(model)
    begin = at(planner, component, start)
    planned = planner.plan(make_request(planner, component, "moveLinear", begin, end))
    assert planned.joint_path is not None and planned.tcp_path is not None
    a, b = cvector_to_matrix(start)[:3, 3], cvector_to_matrix(end)[:3, 3]
    for q in planned.joint_path:
        assert on_segment(fk(planner, component, q)[:3, 3], a, b) < 1e-3
    final = fk(planner, component, planned.joint_path[-1])
    assert np.linalg.norm(final[:3, 3] - b) < 1e-3
    assert planned.target_joints == planned.joint_path[-1] and planned.fraction == 1.0
    assert planned.target_pose == pytest.approx(
        (*end[:3], *(math.radians(v) for v in end[3:])), abs=1e-9)
    length = float(np.linalg.norm(b - a))
    assert planned.duration >= length / cartesian_speed_limit(model)
    slow = planner.plan(make_request(planner, component, "moveLinear", begin, end, speed=0.25))
    assert slow.duration > planned.duration
    unit = unit_planner_for(model).plan(make_request(planner, component, "moveLinear", begin, end))
    assert unit.duration == 1.0 and unit.target_joints == planned.target_joints


def test_an_infeasible_straight_path_says_how_much_was_feasible(planner: ModelPlanner) -> None:
    begin = at(planner, "left_arm", PICK)
    with pytest.raises(PlanningError) as caught:
        planner.plan(make_request(planner, "left_arm", "moveLinear", begin,
                              (0.40, 0.20, 0.90, 180.0, 0.0, 90.0)))
    assert caught.value.code == "path-infeasible"
    message = caught.value.message
    assert message.startswith("moveLinear of left_arm: inverse kinematics follows only ")
    percent = int(message.split("only ")[1].split("%")[0])
    assert 0 < percent < 100
    assert "of the straight path" in message


def test_move_arc_follows_the_circle_and_refuses_collinear_points(planner: ModelPlanner) -> None:
    begin = at(planner, "left_arm", PICK)
    end = (0.40, 0.30, 0.10, 180.0, 0.0, 90.0)
    via = CVectorValue((0.45, 0.25, 0.10, 0.0, 0.0, 0.0))
    planned = planner.plan(make_request(planner, "left_arm", "moveArc", begin, end, vias=(via,)))
    assert planned.joint_path is not None
    centre, radius = np.array([0.40, 0.25, 0.10]), 0.05
    distances = [float(np.linalg.norm(fk(planner, "left_arm", q)[:3, 3] - centre))
                 for q in planned.joint_path]
    assert max(abs(d - radius) for d in distances) < 1e-3
    passes = min(float(np.linalg.norm(fk(planner, "left_arm", q)[:3, 3] - np.array(
        via.values[:3]))) for q in planned.joint_path)
    assert passes < 3e-3  # samples 3.5 mm apart around the via
    with pytest.raises(PlanningError) as caught:
        planner.plan(make_request(planner, "left_arm", "moveArc", begin, end,
                              vias=(CVectorValue((0.40, 0.25, 0.10, 0, 0, 0)),)))
    assert caught.value.code == "arc-collinear"
    assert "moveArc of left_arm" in caught.value.message
    assert "[0.4, 0.25, 0.1]" in caught.value.message


def test_move_via_passes_each_via_within_1_mm(planner: ModelPlanner) -> None:
    begin = at(planner, "left_arm", PICK)
    vias = ((0.45, 0.30, 0.20, 180.0, 0.0, 90.0), (0.35, 0.35, 0.15, 180.0, 0.0, 60.0))
    end = (0.40, 0.25, 0.10, 180.0, 0.0, 90.0)
    planned = planner.plan(make_request(planner, "left_arm", "moveVia", begin, end,
                                    vias=tuple(CVectorValue(v) for v in vias)))
    assert planned.joint_path is not None and planned.tcp_path is not None
    for via in vias:
        target = cvector_to_matrix(via)
        best = min(planned.tcp_path, key=lambda p: float(np.linalg.norm(p[:3, 3] -
                                                                        target[:3, 3])))
        assert np.linalg.norm(best[:3, 3] - target[:3, 3]) < 1e-3
        assert angular_distance(best[:3, :3], target[:3, :3]) < math.radians(1)
    assert len(planned.via_poses) == 2
    assert planned.via_poses[1][:3] == pytest.approx(vias[1][:3])
    for p, q in zip(planned.joint_path, planned.joint_path[1:], strict=False):
        assert np.abs(np.subtract(q, p)).max() <= math.radians(2) + 1e-12  # smooth, no stop
    direct = planner.plan(make_request(planner, "left_arm", "moveTo", begin, end))
    assert planned.duration > direct.duration  # the detour takes longer
    with pytest.raises(PlanningError) as caught:
        planner.plan(make_request(planner, "left_arm", "moveVia", begin, end,
                              vias=(CVectorValue((1.5, 0.2, 0.1, 180, 0, 90)),)))
    assert caught.value.code == "unreachable-pose" and "via 1" in caught.value.message


def test_a_follower_keeps_its_pose_relative_to_the_master(planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", PICK)
    right = at(planner, "right_arm", (0.40, -0.20, 0.10, 180.0, 0.0, 90.0))
    master = planner.plan(make_request(planner, "left_arm", "moveLinear", left,
                                   (0.45, 0.20, 0.15, 180.0, 0.0, 90.0)))
    assert master.tcp_path is not None
    x = np.linalg.inv(fk(planner, "left_arm", left)) @ fk(planner, "right_arm", right)
    follow = planner.plan(make_request(
        planner, "right_arm", "follow", right, None, master_path=master.tcp_path, offset=x,
        master_duration=master.duration))
    assert follow.joint_path is not None and len(follow.joint_path) == len(master.tcp_path)
    for m, q in zip(master.tcp_path, follow.joint_path, strict=True):
        s = fk(planner, "right_arm", q)
        wanted = m @ x
        assert np.linalg.norm(s[:3, 3] - wanted[:3, 3]) < 1e-3
        assert angular_distance(s[:3, :3], wanted[:3, :3]) < math.radians(0.5)
    assert follow.duration >= master.duration
    alone = planner.plan(make_request(planner, "right_arm", "follow", right, None,
                                  master_path=master.tcp_path, offset=x, master_duration=0.0))
    assert 0.0 < alone.duration <= follow.duration  # the follower's own minimum
    far = attrs_offset(x, 0.6)
    with pytest.raises(PlanningError) as caught:
        planner.plan(make_request(planner, "right_arm", "follow", right, None,
                              master_path=master.tcp_path, offset=far))
    assert caught.value.code == "follow-infeasible"


def attrs_offset(x: Matrix, dz: float) -> Matrix:
    """The offset x moved `dz` metres further along the master's z axis."""
    moved = x.copy()
    moved[2, 3] += dz
    return moved


transformations = st.sampled_from([
    mirror_y(), mirror_x() << rotate_z(30), translate((0.1, 0.0, 0.05, 0, 0, 0)) << mirror_y(),
    rotate_z(-45)])
small = st.floats(-0.05, 0.05)
turn = st.floats(-30.0, 30.0)


@settings(max_examples=80, deadline=None)
@given(st.tuples(small, small, small, turn, turn, turn), transformations)
def test_move_relative_under_a_transformation_is_the_transformed_move(
        d: tuple[float, ...], e: Transformation) -> None:
    """E(E⁻¹(T)·d) from E(P) is E(P·d): a mirrored program's relative moves stay mirrored."""
    p = cvector_to_matrix(PICK)
    plain = relative_end(p, CVectorValue(d), None)  # type: ignore[arg-type]
    mapped = relative_end(apply_pose(e, p), CVectorValue(d), e)  # type: ignore[arg-type]
    np.testing.assert_allclose(mapped, apply_pose(e, plain), atol=1e-9)


def test_mirrored_move_relative_of_the_two_yumi_arms(planner: ModelPlanner) -> None:
    d = (0.02, -0.03, 0.05, 0.0, 10.0, 20.0)
    left = at(planner, "left_arm", PICK)
    right = at(planner, "right_arm", apply_cvector(mirror_y(), CVectorValue(PICK)).values)
    a = planner.plan(make_request(planner, "left_arm", "moveRelative", left, d))
    b = planner.plan(make_request(planner, "right_arm", "moveRelative", right, d,
                              transformation=mirror_y()))
    assert a.target_pose is not None and b.target_pose is not None
    mirrored = apply_pose(mirror_y(), cvector_to_matrix(matrix_to_cvector(
        fk(planner, "left_arm", a.joint_path[-1]))))  # type: ignore[index]
    reached = fk(planner, "right_arm", b.joint_path[-1])  # type: ignore[index]
    assert np.linalg.norm(reached[:3, 3] - mirrored[:3, 3]) < 1e-3
    assert angular_distance(reached[:3, :3], mirrored[:3, :3]) < math.radians(1)
    assert a.duration == pytest.approx(b.duration, rel=0.1)


def test_move_relative_out_of_the_workspace(planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", PICK)
    with pytest.raises(PlanningError) as caught:
        planner.plan(make_request(planner, "left_arm", "moveRelative", left,
                              (0.0, 0.0, -0.9, 0.0, 0.0, 0.0)))
    assert caught.value.code == "outside-workspace"
    assert "moveRelative of left_arm leaves the workspace" in caught.value.message


def table(top: float) -> WorldObject:
    """A fixed 0.4 x 0.6 x 0.05 m box whose top face is at z = `top`."""
    return WorldObject("table", "box", (0.4, 0.6, 0.05), True,
                       cvector_to_matrix((0.4, 0.2, top - 0.025, 0.0, 0.0, 10.0)))


def test_contact_move_stops_at_the_box_face(planner: ModelPlanner, yumi: RobotModel) -> None:
    left = at(planner, "left_arm", PICK)
    down = (0.40, 0.20, -0.10, 180.0, 0.0, 90.0)
    planned = planner.plan(make_request(planner, "left_arm", "contactMove", left, down,
                                    obstacles=(table(0.03),)))
    hit = planned.contact
    assert hit is not None and hit.object == "table" and hit.by == "tcp"
    assert hit.point[2] == pytest.approx(0.03, abs=1e-5)
    assert planned.target_pose is not None and planned.target_pose[2] == pytest.approx(
        0.03, abs=1e-5)
    assert hit.fraction == pytest.approx(0.07 / 0.20, abs=1e-5 / 0.20)
    reached = fk(planner, "left_arm", planned.joint_path[-1])  # type: ignore[index]
    assert reached[2, 3] == pytest.approx(0.03, abs=1e-4)  # the IK's tolerance
    assert planned.duration >= 0.07 / approach_speed(yumi)
    missed = planner.plan(make_request(planner, "left_arm", "contactMove", left, down,
                                   obstacles=(table(-0.2),)))
    assert missed.contact is None and missed.target_pose is not None
    assert missed.target_pose[2] == pytest.approx(-0.10)
    unit = unit_planner_for(yumi).plan(make_request(planner, "left_arm", "contactMove", left, down,
                                                obstacles=(table(0.03),)))
    assert unit.duration == 1.0 and unit.contact is not None  # stopping early: still 1 s


def test_contact_move_with_a_held_box_stops_when_the_box_touches(
        planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", PICK)
    cube = WorldObject("cube", "box", (0.04, 0.04, 0.04), False, np.eye(4))
    below = cvector_to_matrix((0.0, 0.0, 0.03, 0.0, 0.0, 0.0))  # 3 cm along the TCP's z
    planned = planner.plan(make_request(planner, "left_arm", "contactMove", left,
                                    (0.40, 0.20, -0.10, 180.0, 0.0, 90.0),
                                    obstacles=(table(0.0), cube), held=((cube, below),)))
    assert planned.contact is not None and planned.contact.by == "cube"
    # the TCP points down, so the cube hangs 3 cm under it: its bottom is 5 cm under the TCP
    assert planned.target_pose is not None
    assert planned.target_pose[2] == pytest.approx(0.05, abs=1e-5)


def test_set_tool_moves_the_tcp(planner: ModelPlanner) -> None:
    tool = CVectorValue((0.0, 0.0, 0.05, 0.0, 0.0, 0.0))
    joints = planner.model.groups["left_arm"].joints
    start = planner.model.start_configuration()
    planned = planner.plan(PlanRequest("left_arm", "moveTo", joints,
                                       tuple(start[j] for j in joints), CVectorValue(PICK),
                                       tool=tool))
    assert planned.target_joints is not None and planned.tcp_path is not None
    flange = fk(planner, "left_arm", planned.target_joints)
    tcp = flange @ cvector_to_matrix(tool.values)
    np.testing.assert_allclose(tcp[:3, 3], PICK[:3], atol=1e-4)
    np.testing.assert_allclose(planned.tcp_path[-1], tcp, atol=1e-12)
    line = planner.plan(make_request(planner, "left_arm", "moveLinear", planned.target_joints,
                                 (0.45, 0.20, 0.10, 180.0, 0.0, 90.0), tool=tool))
    assert line.joint_path is not None
    end = fk(planner, "left_arm", line.joint_path[-1]) @ cvector_to_matrix(tool.values)
    np.testing.assert_allclose(end[:3, 3], (0.45, 0.20, 0.10), atol=1e-3)


def test_joint_motions_carry_their_sampled_paths(planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", PICK)
    planned: PlannedMotion = planner.plan(make_request(planner, "left_arm", "moveTo", left,
                                                   (0.45, 0.10, 0.20, 180.0, 0.0, 60.0)))
    assert planned.joint_path is not None and planned.tcp_path is not None
    assert planned.joint_path[0] == pytest.approx(left)
    assert planned.joint_path[-1] == planned.target_joints
    for a, b in zip(planned.tcp_path, planned.tcp_path[1:], strict=False):
        assert np.linalg.norm(b[:3, 3] - a[:3, 3]) <= 5e-3 + 1e-12
        assert angular_distance(a[:3, :3], b[:3, :3]) <= math.radians(2) + 1e-9
    gripper = planner.plan(PlanRequest("left_gripper", "state", ("gripper_l_joint",), (0.0,),
                                       None, "open"))
    assert gripper.tcp_path is None and gripper.joint_path is not None


def test_without_kinematics_the_unit_planner_still_answers_path_motions() -> None:
    from rdsl.backends.planning.planner import UnitPlanner

    planner = UnitPlanner()
    joints = ("j1", "j2")
    target = CVectorValue((0.4, 0.2, 0.1, 180.0, 0.0, 90.0))
    for kind in ("moveLinear", "moveArc", "contactMove", "moveVia"):
        planned = planner.plan(PlanRequest("arm", kind, joints, (0.0, 0.0), target))  # type: ignore[arg-type]
        assert planned.duration == 1.0 and planned.target_joints is None
        assert planned.target_pose == pytest.approx((0.4, 0.2, 0.1, math.pi, 0.0, math.pi / 2))
    relative = planner.plan(PlanRequest("arm", "moveRelative", joints, (0.0, 0.0), target))
    assert relative.target_pose is None and relative.duration == 1.0


def test_a_speed_factor_outside_its_range_is_refused(planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", PICK)
    with pytest.raises(PlanningError) as caught:
        planner.plan(make_request(planner, "left_arm", "moveLinear", left,
                                  (0.45, 0.20, 0.10, 180.0, 0.0, 90.0), speed=0.0))
    assert "speed factor of left_arm is 0" in caught.value.message


def test_planners_give_the_tcp_pose_of_a_chain(planner: ModelPlanner, yumi: RobotModel) -> None:
    from rdsl.backends.planning.planner import UnitPlanner

    left = at(planner, "left_arm", PICK)
    tool = CVectorValue((0.0, 0.0, 0.05, 0.0, 0.0, 0.0))
    pose = planner.tcp_pose("left_arm", left, tool)
    assert pose is not None
    np.testing.assert_allclose(pose, fk(planner, "left_arm", left) @ cvector_to_matrix(
        tool.values), atol=1e-12)
    unit = unit_planner_for(yumi).tcp_pose("left_arm", left)
    assert unit is not None and np.linalg.norm(unit[:3, 3] - np.array(PICK[:3])) < 1e-4
    assert planner.tcp_pose("left_gripper", (0.0,)) is None
    assert UnitPlanner().tcp_pose("left_arm", left) is None
