"""From source to trace, Part B rules found wanting by tests. A gripper grasps only where
its chain's TCP is *when the closing motion ends* (B5): a chain still on its way (no `sync`
before the close) is not yet at the object, so nothing is grasped; with the sync the same
program grasps and carries. And A8: a global is read before it has a value when its
declaration has not run, even after a call assigned it."""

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


def test_a_global_read_before_its_declaration_runs_is_an_error_even_if_assigned(
        tmp_path: Path, yumi: RobotModel) -> None:
    """A8: a global read by a function called before the global's declaration runs is an
    error; an earlier call that assigned it does not give it a value (the static check
    reports the same program at the call)."""
    from rdsl.backends.errors import RunError  # noqa: PLC0415
    from rdsl.backends.trace.runner import run_trace as run  # noqa: PLC0415

    source = "float g = 1\nvoid put()\n    g = 3\nvoid get()\n    float r = g\n"
    for order in ("put()\nget()\n", "get()\n"):
        path = tmp_path / "prog.rdsl"
        path.write_text(order + source, encoding="utf-8")
        check, _ = compile_program(path, yumi)
        assert "read-before-assignment" in {d.code for d in check.diagnostics}
    from rdsl.analysis.lowering import lower  # noqa: PLC0415
    from rdsl.api import check_source  # noqa: PLC0415

    checked = check_source("put()\nrepeat (1)\n    get()\n" + source, yumi)
    assert checked.compilation is not None and not checked.diagnostics
    try:
        run(lower(checked.compilation), model_planner_for(yumi), robot=yumi)
    except RunError as err:
        assert err.diagnostic.code == "read-before-assignment"
        assert "'g'" in err.diagnostic.message
    else:
        raise AssertionError("the read of g before its declaration ran was not an error")
