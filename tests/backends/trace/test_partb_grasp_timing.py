"""From source to trace, Part B: a gripper grasps only where its chain's TCP is *when the
closing motion ends* (B5). A chain still on its way (no `sync` before the close) is not yet
at the object, so nothing is grasped; with the sync the same program grasps and carries."""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import Trace
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program

PICK = """\
Object brick = box([0.4 0.15 0.02 0 0 0], 0.03, 0.03, 0.04)
left_gripper.open()
left_arm.moveTo([0.4 0.15 0.12 0 180 0])
left_arm.moveLinear([0.4 0.15 0.02 0 180 0])
{sync}left_gripper.close()
sync [left_arm left_gripper]
left_arm.moveLinear([0.4 0.15 0.12 0 180 0])
"""


def run_source(tmp_path: Path, model: RobotModel, source: str) -> Trace:
    path = tmp_path / "prog.rdsl"
    path.write_text(source, encoding="utf-8")
    check, program = compile_program(path, model)
    assert program is not None, [d.message for d in check.diagnostics]
    return run_trace(program, model_planner_for(model),
                     start_joints=model.start_configuration(), robot=model).trace


def test_a_close_while_the_arm_is_still_moving_grasps_nothing(
        tmp_path: Path, yumi: RobotModel) -> None:
    trace = run_source(tmp_path, yumi, PICK.format(sync=""))
    close = next(m for m in trace.motions if m.component == "left_gripper" and m.line == 5)
    assert close.kind == "state"
    arm_down = next(m for m in trace.motions if m.line == 4)
    assert close.end < arm_down.end  # the gripper closed before the arm was down
    assert not [e for e in trace.events if e.kind == "grasp"]
    (brick,) = trace.objects
    assert brick.final_pose == brick.initial_pose


def test_the_same_pick_with_a_sync_grasps_and_carries(tmp_path: Path, yumi: RobotModel) -> None:
    trace = run_source(tmp_path, yumi, PICK.format(sync="sync [left_arm left_gripper]\n"))
    (grasp,) = [e for e in trace.events if e.kind == "grasp"]
    assert (grasp.component, grasp.object) == ("left_gripper", "brick")
    (brick,) = trace.objects
    assert abs(brick.final_pose[2] - brick.initial_pose[2] - 0.10) < 1e-3  # lifted 10 cm
