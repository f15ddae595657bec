"""Part B on the real YuMi: getters under transformations, tools, `follows`, moveRelative, the
world (grasp, hand-over, carried objects, locate) and setSpeed (docs/language.md B3-B6)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.backends.errors import RunError
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.trace.robot_state import RobotState
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.poses import cvector_to_matrix, matrix_to_cvector
from rdsl.robots.model import RobotModel
from tests.backends.partb_builders import (
    Robot,
    box,
    follows,
    getter,
    locate,
    print_,
    run,
    setter,
    together,
)
from tests.backends.trace_builders import const_t, cv, declare, jv, num, sync, var

LEFT_TARGET = (0.35, 0.2, 0.25, 180, 0, 90)
RIGHT_TARGET = (0.35, -0.2, 0.25, 180, 0, -90)


def close_pose(a: tuple[float, ...], b: tuple[float, ...], mm: float = 0.2,
               deg: float = 0.2) -> bool:
    ma, mb = cvector_to_matrix(a), cvector_to_matrix(b)
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(ma[:3, :3].T @ mb[:3, :3])
                                                       - 1) / 2))))
    return bool(np.linalg.norm(ma[:3, 3] - mb[:3, 3]) * 1000 <= mm and angle <= deg)


def tcp(yumi: RobotModel, component: str, joints: tuple[float, ...] | None) -> tuple[float, ...]:
    assert joints is not None
    names = yumi.groups[component].joints
    return matrix_to_cvector(RobotState(yumi, None).tcp(component, dict(zip(names, joints,
                                                                            strict=True)), None))


def printed_pose(line: str) -> tuple[float, ...]:
    """The CVector of a printed line `[t s] [x, y, z, r, p, y]`."""
    inner = line.split("] [", 1)[1].rstrip("]\n")
    return tuple(float(v) for v in inner.split(", "))


def test_get_position_reads_where_the_arm_arrived(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     declare("p", "CVector", getter("left_arm", "getPosition", 2), 2),
                     print_(var("p", "CVector", 2), line=3))
    ran = run(prog, yumi)
    assert ran.printed.startswith("[1.000 s] [")
    assert close_pose(printed_pose(ran.printed), LEFT_TARGET)
    assert ran.result.trace.events[0].time == 1.0


@settings(max_examples=8, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from([tf.mirror_y(), tf.rotate_z(30.0), tf.translate((0.02, -0.01, 0.03)),
                        tf.rotate_x(180.0) << tf.mirror_z(), tf.scale(1.2)]))
def test_move_to_get_position_never_moves(yumi: RobotModel, t: tf.Transformation) -> None:
    """B6: `C.moveTo(C.getPosition())` never moves, under any transformation."""
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     ir.Transform(const_t(t), (R.move("left_arm", getter("left_arm",
                                                                          "getPosition", 3),
                                                      3),), ir.Loc(2, 1)))
    first, second = run(prog, yumi).result.trace.motions
    assert first.target_joints is not None and second.target_joints is not None
    assert np.allclose(first.target_joints, second.target_joints, atol=1e-3)


def test_a_tool_offset_moves_the_tcp_and_get_position_reads_it(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(setter("left_arm", "setTool", cv(0, 0, 0.05, 0, 0, 0), line=1),
                     R.move("left_arm", cv(*LEFT_TARGET), 2),
                     print_(getter("left_arm", "getPosition", 3), line=3))
    ran = run(prog, yumi)
    (m,) = ran.result.trace.motions
    flange = tcp(yumi, "left_arm", m.target_joints)
    # pointing down (roll 180): the flange is 5 cm above the tool's point
    assert close_pose(flange, (0.35, 0.2, 0.30, 180, 0, 90), mm=0.5)
    assert close_pose(printed_pose(ran.printed), LEFT_TARGET)


def test_move_relative_is_a_step_in_the_tool_frame(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("left_arm", cv(0, 0, 0.05, 0, 0, 0), 2, kind="moveRelative"))
    _, rel = run(prog, yumi).result.trace.motions
    assert rel.kind == "moveRelative"
    # the tool's z points down: 5 cm along it is 5 cm lower in the base frame
    assert close_pose(tcp(yumi, "left_arm", rel.target_joints), (0.35, 0.2, 0.20, 180, 0, 90))


def test_move_relative_under_mirror_stays_mirrored(yumi: RobotModel) -> None:
    R = Robot(yumi)
    step = R.move("right_arm", cv(0.03, 0.02, 0.0, 0, 0, 0), 3, kind="moveRelative")
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("left_arm", cv(0.03, 0.02, 0.0, 0, 0, 0), 2, kind="moveRelative"),
                     ir.Transform(const_t(tf.mirror_y()),
                                  (R.move("right_arm", cv(*LEFT_TARGET), 3), step),
                                  ir.Loc(3, 1)))
    motions = run(prog, yumi).result.trace.motions
    left = tcp(yumi, "left_arm", motions[1].target_joints)
    right = tcp(yumi, "right_arm", motions[3].target_joints)
    mirrored = matrix_to_cvector(tf.apply_pose(tf.mirror_y(), cvector_to_matrix(left)))
    assert close_pose(right, mirrored, mm=0.5, deg=0.5)


def test_follows_derives_a_motion_that_keeps_the_offset(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("right_arm", cv(*RIGHT_TARGET), 2),
                     follows("right_arm", "left_arm",
                             R.move("left_arm", cv(0.38, 0.2, 0.28, 180, 0, 90), 4), line=3))
    trace = run(prog, yumi).result.trace
    master, follower = trace.motions[2], trace.motions[3]
    assert (follower.kind, follower.master, follower.component) == ("follow", master.id,
                                                                    "right_arm")
    assert (follower.start, follower.end) == (master.start, master.end) == (1.0, 2.0)
    moved = tcp(yumi, "right_arm", follower.target_joints)
    assert close_pose(moved, (0.38, -0.2, 0.28, 180, 0, -90), mm=0.5, deg=0.5)
    assert [s.time for s in trace.syncs] == [1.0, 2.0]


def test_moving_the_follower_inside_follows_is_an_error(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("right_arm", cv(*RIGHT_TARGET), 2),
                     follows("right_arm", "left_arm",
                             R.move("both_arms", jv(*[0] * 14), 4), line=3))
    with pytest.raises(RunError) as info:
        run(prog, yumi)
    d = info.value.diagnostic
    assert (d.code, d.span.line) == ("follower-moved", 4)
    assert "which follows left_arm in the block at line 3" in d.message


def test_set_speed_scales_model_durations(yumi: RobotModel) -> None:
    R = Robot(yumi)
    target = cv(*LEFT_TARGET)
    plain = run(R.program(R.move("left_arm", target, 1)), yumi,
                model_planner_for(yumi)).result.trace.motions[0]
    slow = run(R.program(setter("left_arm", "setSpeed", num(0.5), line=1),
                         R.move("left_arm", target, 2)), yumi,
               model_planner_for(yumi)).result.trace.motions[0]
    # half the velocity limits (not the acceleration and jerk limits): slower, at most twice
    assert plain.end - plain.start < slow.end - slow.start <= 2 * (plain.end - plain.start)


GRIP = (0.35, 0.2, 0.25)


def pick_program(R: Robot) -> ir.Program:
    lego = box("lego", (*GRIP, 0, 0, 0), (0.03, 0.03, 0.03), line=1)
    return R.program(
        R.state("left_gripper", "open", 2),
        R.move("left_arm", cv(*LEFT_TARGET), 3),
        sync("left_arm", "left_gripper", line=3),
        R.state("left_gripper", "close", 4),
        sync("left_arm", "left_gripper", line=4),
        R.move("left_arm", cv(0.35, 0.25, 0.30, 180, 0, 90), 5),
        print_(getter("left_gripper", "holding", 6), line=6),
        sync("left_arm", "left_gripper", line=6),
        R.state("left_gripper", "open", 7),
        sync("left_arm", "left_gripper", line=7),
        R.move("left_arm", cv(*LEFT_TARGET), 8),
        print_(getter("left_gripper", "holding", 9), line=9),
        print_(locate("lego", 10), line=10),
        objects=(lego,))


def test_a_closing_gripper_grasps_and_the_object_moves_with_the_tcp(yumi: RobotModel) -> None:
    ran = run(pick_program(Robot(yumi)), yumi)
    trace = ran.result.trace
    kinds = [(e.kind, e.time, e.component, e.object) for e in trace.events
             if e.kind in ("grasp", "release")]
    close = trace.motions[2]
    open_again = trace.motions[4]
    assert kinds == [("grasp", close.end, "left_gripper", "lego"),
                     ("release", open_again.start, "left_gripper", "lego")]
    (lego,) = trace.objects
    assert lego.name == "lego" and lego.initial_pose[:3] == GRIP
    assert np.allclose(lego.final_pose[:3], (0.35, 0.25, 0.30), atol=5e-4)
    assert ran.printed.splitlines()[:2] == ["[2.000 s] true", "[4.000 s] false"]
    assert "locate" in [e.kind for e in trace.events]


def test_locate_reads_the_pose_in_the_current_frame(yumi: RobotModel) -> None:
    R = Robot(yumi)
    lego = box("lego", (0.4, 0.1, 0.05, 0, 0, 30), (0.03, 0.03, 0.03), line=1)
    prog = R.program(print_(locate("lego", 2), line=2),
                     ir.Transform(const_t(tf.mirror_y()), (print_(locate("lego", 4), line=4),),
                                  ir.Loc(3, 1)),
                     objects=(lego,))
    lines = run(prog, yumi).printed.splitlines()
    assert lines == ["[0.000 s] [0.4, 0.1, 0.05, 0, 0, 30]",
                     "[0.000 s] [0.4, -0.1, 0.05, 0, 0, -30]"]


def test_hand_over_attaches_to_the_first_holder_then_the_receiver(yumi: RobotModel) -> None:
    R = Robot(yumi)
    lego = box("lego", (0.35, 0.0, 0.25, 0, 0, 0), (0.04, 0.04, 0.04), line=1)
    give = (0.35, 0.01, 0.25, 180, 0, 90)
    take = (0.35, -0.01, 0.25, 180, 0, -90)
    prog = R.program(
        R.state("left_gripper", "open", 2), R.state("right_gripper", "open", 3),
        R.move("left_arm", cv(*give), 4), R.move("right_arm", cv(*take), 5),
        sync("left_arm", "right_arm", "left_gripper", "right_gripper", line=6),
        R.state("left_gripper", "close", 7),
        sync("left_gripper", "right_gripper", line=8),
        R.state("right_gripper", "close", 9),
        sync("left_gripper", "right_gripper", line=10),
        R.state("left_gripper", "open", 11),
        sync("left_gripper", "right_arm", line=12),
        R.move("right_arm", cv(0.35, -0.2, 0.25, 180, 0, -90), 13),
        objects=(lego,))
    trace = run(prog, yumi).result.trace
    world = [(e.kind, e.component, e.message) for e in trace.events]
    assert world == [("grasp", "left_gripper", None), ("grasp", "right_gripper", None),
                     ("release", "left_gripper", "now held by right_gripper")]
    (obj,) = trace.objects
    assert np.allclose(obj.final_pose[:3], (0.35, -0.19, 0.25), atol=1e-3)


def test_a_gripper_closing_outside_every_object_grasps_nothing(yumi: RobotModel) -> None:
    R = Robot(yumi)
    far = box("far", (0.6, 0.0, 0.0, 0, 0, 0), (0.02, 0.02, 0.02), line=1)
    table = box("table", (*GRIP, 0, 0, 0), (0.3, 0.3, 0.3), fixed=True, line=1)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 2),
                     R.state("left_gripper", "close", 3), objects=(far, table))
    trace = run(prog, yumi).result.trace
    assert [e.kind for e in trace.events] == []  # `table` holds the TCP but is fixed
    assert [o.final_pose for o in trace.objects] == [o.initial_pose for o in trace.objects]


def test_grippers_closing_together_on_one_object_grasp_in_program_order(
        yumi: RobotModel) -> None:
    R = Robot(yumi)
    lego = box("lego", (0.35, 0.0, 0.25, 0, 0, 0), (0.04, 0.04, 0.04), line=1)
    prog = R.program(
        R.move("left_arm", cv(0.35, 0.01, 0.25, 180, 0, 90), 2),
        R.move("right_arm", cv(0.35, -0.01, 0.25, 180, 0, -90), 3),
        sync("left_arm", "right_arm", "left_gripper", "right_gripper", line=4),
        together(("right_gripper", "left_gripper"), R.state("left_gripper", "close", 6),
                 R.state("right_gripper", "close", 7), line=5),
        objects=(lego,))
    trace = run(prog, yumi).result.trace
    grasps = [(e.component, e.time) for e in trace.events if e.kind == "grasp"]
    assert grasps == [("left_gripper", 2.0), ("right_gripper", 2.0)]


def test_the_panda_hand_grasps_and_the_arm_hand_group_carries(panda: RobotModel) -> None:
    R = Robot(panda)
    above = (0.45, 0.0, 0.30, 180, 0, 0)
    cube = box("cube", (*above[:3], 0, 0, 0), (0.03, 0.03, 0.03), line=1)
    prog = R.program(
        R.state("panda_hand", "open", 2), R.move("panda_arm", cv(*above), 3),
        sync("panda_arm", "panda_hand", line=4), R.state("panda_hand", "close", 5),
        R.move("panda_arm_hand", cv(0.45, 0.1, 0.35, 180, 0, 0), 6),
        print_(getter("panda_hand", "holding", 7), line=7),
        objects=(cube,))
    ran = run(prog, panda)
    trace = ran.result.trace
    assert [(e.kind, e.component, e.object) for e in trace.events][:1] == [
        ("grasp", "panda_hand", "cube")]
    assert np.allclose(trace.objects[0].final_pose[:3], (0.45, 0.1, 0.35), atol=1e-3)
    assert ran.printed.endswith("] true\n")


def test_get_joints_is_in_degrees_and_metres(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_gripper", jv(0.012), 1),
                     R.move("left_arm", jv(10, -20, 30, 0, 0, 0, 0), 2),
                     print_(getter("left_gripper", "getJoints", 3), line=3),
                     print_(getter("left_arm", "getJoints", 4), line=4))
    assert run(prog, yumi).printed == ("[1.000 s] <0.012>\n"
                                       "[1.000 s] <10, -20, 30, 0, 0, 0, 0>\n")
