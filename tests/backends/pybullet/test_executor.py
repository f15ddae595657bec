"""The PyBullet executor on hand-built programs: accuracy, concurrency, syncs, grippers,
collisions, run-time errors and recording (real PyBullet, DIRECT)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from PIL import Image

from rdsl.backends.errors import RunError
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.pybullet.executor import Simulated, execute, simulate
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import dumps, loads
from rdsl.ir import program as ir
from rdsl.ir.transformation import mirror_y
from rdsl.robots.model import RobotModel
from tests.backends.programs import (
    Builder,
    assert_accurate,
    assert_dependencies_respected,
    critical_path,
    cv,
    jv,
)

PICK = (0.40, 0.20, 0.10, 180.0, 0.0, 90.0)
ABOVE = (0.40, 0.20, 0.22, 180.0, 0.0, 90.0)
ARMS = ("left_arm", "right_arm", "left_gripper", "right_gripper")


def two_arm_program(model: RobotModel) -> ir.Program:
    """Both arms pick at once (the right one mirrored), grippers close after a sync, then
    both arms retreat and the left gripper opens again."""
    b = Builder(model)
    return b.program(
        b.state("left_gripper", "open", 2), b.state("right_gripper", "open", 3),
        b.move("left_arm", cv(*ABOVE), 4), b.move("left_arm", cv(*PICK), 5),
        b.transform(mirror_y(), b.move("right_arm", cv(*ABOVE), 7),
                    b.move("right_arm", cv(*PICK), 8), line=6),
        b.sync(*ARMS, line=9),
        b.state("left_gripper", "close", 10), b.state("right_gripper", "close", 11),
        b.sync(*ARMS, line=12),
        b.move("left_arm", cv(*ABOVE), 13), b.state("right_arm", "ready", 14),
        b.state("left_gripper", "open", 15))


def plan_and_simulate(program: ir.Program, model: RobotModel,
                      options: RunOptions | None = None) -> Simulated:
    options = options or RunOptions()
    planner = model_planner_for(model)
    plan = run_trace(program, planner, options.max_time, start_joints=planner.start)
    return simulate(program, model, plan.trace, planner, options)


@pytest.fixture(scope="module")
def two_arms(yumi: RobotModel) -> Simulated:
    return plan_and_simulate(two_arm_program(yumi), yumi)


def test_every_reached_pose_is_within_a_millimetre_and_half_a_degree(
        two_arms: Simulated) -> None:
    trace = two_arms.result.trace
    assert trace.time_model == "physics"
    assert assert_accurate(trace) == 5
    assert all(m.reached_pose is not None for m in trace.motions if m.component in
               ("left_arm", "right_arm"))


def test_the_two_arms_move_at_the_same_time(two_arms: Simulated) -> None:
    motions = two_arms.result.trace.motions
    left = [m for m in motions if m.component == "left_arm"]
    right = [m for m in motions if m.component == "right_arm"]
    overlap = min(left[1].end, right[1].end) - max(left[0].start, right[0].start)
    assert left[0].start == right[0].start == 0.0
    assert overlap > 0.5 * (left[1].end - left[0].start)


def test_the_measured_makespan_is_within_five_percent_of_the_critical_path(
        two_arms: Simulated) -> None:
    trace = two_arms.result.trace
    path = critical_path(trace)
    assert path > 1.0
    assert abs(trace.makespan - path) <= 0.05 * path
    assert trace.makespan >= path - 1e-9  # settling only adds time


def test_sync_barriers_hold_in_measured_times(two_arms: Simulated) -> None:
    trace = two_arms.result.trace
    assert_dependencies_respected(trace)
    by_line = {m.line: m for m in trace.motions}
    first, second = trace.syncs
    before = [by_line[n] for n in (5, 8, 2, 3)]
    assert first.time == pytest.approx(max(m.end for m in before))
    assert by_line[10].start >= first.time and by_line[11].start >= first.time
    assert by_line[13].start >= second.time >= max(by_line[10].end, by_line[11].end)
    # the grippers' first motions did not wait for the arms
    assert by_line[2].start == 0.0 and by_line[2].end < by_line[5].end


def test_gripper_states_are_driven_with_their_mimic_fingers(two_arms: Simulated) -> None:
    joints = two_arms.final_joints
    assert joints["gripper_l_joint"] == pytest.approx(0.025, abs=1e-4)
    assert joints["gripper_l_joint_m"] == pytest.approx(0.025, abs=1e-4)
    assert joints["gripper_r_joint"] == pytest.approx(0.0, abs=1e-4)
    assert joints["gripper_r_joint_m"] == pytest.approx(0.0, abs=1e-4)
    grippers = [m for m in two_arms.result.trace.motions if m.component == "left_gripper"]
    assert len(grippers) == 3 and all(m.end - m.start > 0.2 for m in grippers)


def test_the_trace_keeps_the_plan_and_round_trips(two_arms: Simulated) -> None:
    trace = two_arms.result.trace
    assert loads(dumps(trace)) == trace
    for m in trace.motions:
        assert m.end - m.start >= (m.planned_end - m.planned_start) - 1e-9
        assert m.target_joints is not None


def crossing_program(model: RobotModel) -> ir.Program:
    """From home, each arm swings joint 1 toward the other arm: they collide."""
    b = Builder(model)
    return b.program(b.move("left_arm", jv(-80, -130, 135, 30, 0, 40, 0), 3),
                     b.move("right_arm", jv(80, -130, -135, 30, 0, 40, 0), 4))


def test_colliding_arms_are_reported_and_the_run_goes_on_under_warn(yumi: RobotModel) -> None:
    result = get_backend("pybullet").run(crossing_program(yumi), yumi,
                                         RunOptions(on_collision="warn"))
    collisions = [e for e in result.trace.events if e.kind == "collision"]
    between = [e for e in collisions if e.links is not None and
               {e.links[0][-1], e.links[1][-1]} == {"l", "r"}]
    assert between, collisions
    first = between[0]
    assert first.line in (3, 4) and 0.0 < first.time < result.trace.makespan
    assert any(w.code == "collision" and w.span.line == first.line for w in result.warnings)
    assert len(result.trace.motions) == 2  # both motions ran to their end


def test_a_collision_stops_the_run_by_default_naming_both_arms_links_and_lines(
        yumi: RobotModel) -> None:
    assert RunOptions().on_collision == "stop"
    with pytest.raises(RunError) as caught:
        execute(crossing_program(yumi), yumi, RunOptions())
    error = caught.value
    diagnostic = error.diagnostic
    assert diagnostic.code == "collision" and diagnostic.span.line == 3  # the first issued
    assert error.trace is not None and error.trace.time_model == "physics"
    stop = [e for e in error.trace.events if e.kind == "collision"][-1]
    assert error.trace.makespan == pytest.approx(stop.time)
    assert stop.links is not None
    left = next(link for link in stop.links if link.endswith("_l"))
    right = next(link for link in stop.links if link.endswith("_r"))
    assert diagnostic.message == (
        f"collision at t = {stop.time:.3f} s between left_arm (link {left}, moving: line 3) "
        f"and right_arm (link {right}, moving: line 4)")
    assert diagnostic.notes == ("right_arm moves here: line 4:5",)


def body_then_resting_arm_program(model: RobotModel) -> ir.Program:
    """The right arm swings into the body and stays there; after a sync the left arm swings
    into the resting right arm (and the body)."""
    b = Builder(model)
    return b.program(b.move("right_arm", jv(80, -130, -135, 30, 0, 40, 0), 3),
                     b.sync("left_arm", "right_arm", line=4),
                     b.move("left_arm", jv(-80, -130, 135, 30, 0, 40, 0), 5))


def test_a_collision_with_the_base_names_the_base_as_a_fixed_part(yumi: RobotModel) -> None:
    with pytest.raises(RunError) as caught:
        execute(body_then_resting_arm_program(yumi), yumi, RunOptions())
    diagnostic = caught.value.diagnostic
    assert diagnostic.span.line == 3
    assert diagnostic.message.endswith(
        "and yumi_body (a fixed part of the robot: no component moves it)")
    assert "between right_arm (link yumi_link_" in diagnostic.message
    assert "_r, moving: line 3)" in diagnostic.message


def test_a_resting_arm_that_is_hit_is_named_with_the_line_that_put_it_there(
        yumi: RobotModel) -> None:
    result = execute(body_then_resting_arm_program(yumi), yumi,
                     RunOptions(on_collision="warn"))
    later = [e for e in result.trace.events if e.kind == "collision" and e.line == 5
             and e.links is not None and "yumi_body" not in e.links]
    assert later
    assert all(e.message is not None and "left_arm (link " in e.message
               and ", moving: line 5) and right_arm (link " in e.message
               and ", at rest after line 3)" in e.message for e in later), later
    warned = {(w.span.line, w.message) for w in result.warnings}
    assert all((e.line, e.message) in warned for e in later)


def test_an_unreachable_pose_stops_the_run_after_simulating_what_came_before(
        yumi: RobotModel) -> None:
    b = Builder(yumi)
    program = b.program(b.state("left_gripper", "open", 2),
                        b.move("left_arm", cv(0.2, 0.9, 0.1, 180, 0, 90), 3))
    with pytest.raises(RunError) as caught:
        execute(program, yumi, RunOptions())
    assert caught.value.diagnostic.code == "unreachable-pose"
    assert caught.value.diagnostic.span.line == 3
    assert "[0.2, 0.9, 0.1, 180, 0, 90]" in caught.value.diagnostic.message
    trace = caught.value.trace
    assert trace is not None and trace.time_model == "physics"
    assert [m.line for m in trace.motions] == [2] and trace.motions[0].end > 0.2


def test_recording_writes_an_animated_gif(yumi: RobotModel, tmp_path: Path) -> None:
    b = Builder(yumi)
    program = b.program(b.state("left_gripper", "open", 2),
                        b.move("left_arm", cv(*ABOVE), 3))
    gif = tmp_path / "run.gif"
    result = execute(program, yumi, RunOptions(record=gif))
    with Image.open(gif) as image:
        frames = int(getattr(image, "n_frames", 1))
        assert image.size == (640, 480)  # the default --record-size
    expected = math.floor(result.trace.makespan / 0.1) + 1
    assert frames >= 5 and abs(frames - expected) <= 2


def test_the_panda_picks_accurately(panda: RobotModel) -> None:
    b = Builder(panda)
    program = b.program(b.state("panda_hand", "open", 1),
                        b.move("panda_arm", cv(0.5, -0.2, 0.25, 180, 0, 45), 2),
                        b.move("panda_arm", cv(0.5, -0.2, 0.12, 180, 0, 45), 3),
                        b.sync("panda_arm", "panda_hand", line=4),
                        b.state("panda_hand", "close", 5),
                        b.move("panda_arm_hand", cv(0.45, 0.25, 0.2, 180, 0, 45), 6))
    done = plan_and_simulate(program, panda)
    assert assert_accurate(done.result.trace) == 3
    assert done.final_joints["panda_finger_joint2"] == pytest.approx(0.0, abs=1e-4)
    assert_dependencies_respected(done.result.trace)


def test_a_repeat_forever_ends_at_the_time_limit(yumi: RobotModel) -> None:
    b = Builder(yumi)
    loop = ir.Repeat(None, (b.state("left_gripper", "open", 3),
                            b.state("left_gripper", "close", 4)), ir.Loc(2, 1))
    result = execute(b.program(loop), yumi, RunOptions(max_time=2.0))
    motions = result.trace.motions
    assert 3 <= len(motions) <= 5
    assert all(m.planned_start < 2.0 for m in motions)
    assert any(e.kind == "time-limit" for e in result.trace.events)


def test_an_unwritable_recording_is_a_run_error_naming_the_path(yumi: RobotModel,
                                                                tmp_path: Path) -> None:
    b = Builder(yumi)
    target = tmp_path / "no such folder" / "run.gif"
    with pytest.raises(RunError) as caught:
        execute(b.program(b.state("left_gripper", "open", 2)), yumi, RunOptions(record=target))
    assert caught.value.diagnostic.code == "cannot-write"
    assert str(target) in caught.value.diagnostic.message
    assert caught.value.trace is not None and len(caught.value.trace.motions) == 1


def test_gui_without_a_display_is_a_diagnostic_not_a_dead_process(
        yumi: RobotModel, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    b = Builder(yumi)
    with pytest.raises(RunError) as caught:
        execute(b.program(b.state("left_gripper", "open", 2)), yumi, RunOptions(gui=True))
    assert caught.value.diagnostic.code == "simulator"
    assert "DISPLAY" in caught.value.diagnostic.message


def test_an_arm_without_motions_stays_exactly_at_the_start(yumi: RobotModel) -> None:
    b = Builder(yumi)
    done = plan_and_simulate(b.program(b.move("left_arm", cv(*ABOVE), 2),
                                       b.move("left_arm", cv(*PICK), 3)), yumi)
    start = yumi.start_configuration()
    assert all(done.final_joints[j] == start[j] for j in yumi.groups["right_arm"].joints)
    assert assert_accurate(done.result.trace) == 2
