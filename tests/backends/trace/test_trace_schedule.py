"""Exact schedules under the `unit` time model for every rule of docs/language.md A9."""

from __future__ import annotations

from rdsl.backends.trace import run_trace
from rdsl.backends.trace.runner import DEFAULT_FOREVER_LIMIT
from rdsl.backends.trace_format import Trace
from tests.backends.trace_builders import (
    cv,
    jv,
    move,
    num,
    program,
    repeat,
    state,
    sync,
    unit_planner,
)

HOME = jv(0, -130, 135, 30, 0, 40, 0)  # the left arm's home, joint order 1, 2, 7, 3, 4, 5, 6
A = cv(0.4, 0.2, 0.25, 180, 0, 90)
B = cv(0.4, -0.2, 0.25, 180, 0, -90)


def times(trace: Trace) -> list[tuple[str, float, float, tuple[int, ...]]]:
    """(component, start, end, after) per motion, in issue order."""
    return [(m.component, m.start, m.end, m.after) for m in trace.motions]


def test_independent_components_move_in_parallel() -> None:
    trace = run_trace(program(move("left_arm", A, 1), move("right_arm", B, 2),
                              state("left_gripper", "open", 3)), unit_planner()).trace
    assert times(trace) == [("left_arm", 0.0, 1.0, ()), ("right_arm", 0.0, 1.0, ()),
                            ("left_gripper", 0.0, 1.0, ())]
    assert trace.makespan == 1.0
    assert trace.time_model == "unit" and trace.robot == "yumi"


def test_one_component_is_sequential_in_program_order() -> None:
    trace = run_trace(program(move("left_arm", A, 1), move("left_arm", HOME, 2),
                              move("right_arm", B, 3), move("left_arm", A, 4)),
                      unit_planner()).trace
    assert times(trace) == [("left_arm", 0.0, 1.0, ()), ("left_arm", 1.0, 2.0, (0,)),
                            ("right_arm", 0.0, 1.0, ()), ("left_arm", 2.0, 3.0, (1,))]
    assert trace.makespan == 3.0


def test_group_sharing_joints_waits_for_its_subgroups_and_they_for_it() -> None:
    both = jv(*([0] * 14))
    trace = run_trace(program(
        move("left_arm", A, 1),            # 0: 0-1
        move("left_arm", A, 2),            # 1: 1-2
        move("right_arm", B, 3),           # 2: 0-1
        move("both_arms", both, 4),        # 3: waits for 1 and 2: 2-3
        move("right_arm", B, 5),           # 4: waits for 3: 3-4
        state("left_gripper", "close", 6),  # 5: no shared joints: 0-1
    ), unit_planner()).trace
    assert times(trace) == [
        ("left_arm", 0.0, 1.0, ()), ("left_arm", 1.0, 2.0, (0,)), ("right_arm", 0.0, 1.0, ()),
        ("both_arms", 2.0, 3.0, (1, 2)), ("right_arm", 3.0, 4.0, (3,)),
        ("left_gripper", 0.0, 1.0, ()),
    ]


def test_sync_holds_the_named_components_only() -> None:
    trace = run_trace(program(
        move("left_arm", A, 1),                    # 0: 0-1
        move("left_arm", A, 2),                    # 1: 1-2
        move("right_arm", B, 3),                   # 2: 0-1
        sync("left_arm", "right_arm", line=4),     # releases at 2
        move("right_arm", B, 5),                   # 3: waits for 2 and the barrier (1): 2-3
        state("left_gripper", "open", 6),          # 4: not held: 0-1
        state("left_gripper", "close", 7),         # 5: 1-2
    ), unit_planner()).trace
    assert times(trace) == [
        ("left_arm", 0.0, 1.0, ()), ("left_arm", 1.0, 2.0, (0,)), ("right_arm", 0.0, 1.0, ()),
        ("right_arm", 2.0, 3.0, (1, 2)), ("left_gripper", 0.0, 1.0, ()),
        ("left_gripper", 1.0, 2.0, (4,)),
    ]
    assert [(s.line, s.components, s.time) for s in trace.syncs] == [
        (4, ("left_arm", "right_arm"), 2.0)]


def test_sync_with_a_gripper_orders_close_after_arrival() -> None:
    # the docs/language.md example: the grippers close only once both arms arrived
    trace = run_trace(program(
        state("left_gripper", "open", 1), state("right_gripper", "open", 2),   # 0, 1: 0-1
        move("left_arm", A, 3), move("left_arm", A, 4),                        # 2, 3: 0-2
        move("right_arm", B, 5),                                               # 4: 0-1
        sync("left_arm", "left_gripper", "right_arm", "right_gripper", line=6),
        state("left_gripper", "close", 7), state("right_gripper", "close", 8),  # 5, 6: 2-3
        sync("left_arm", "left_gripper", "right_arm", "right_gripper", line=9),
        move("right_arm", B, 10),                                              # 7: 3-4
    ), unit_planner()).trace
    assert times(trace)[5:] == [
        ("left_gripper", 2.0, 3.0, (0, 1, 3, 4)), ("right_gripper", 2.0, 3.0, (0, 1, 3, 4)),
        ("right_arm", 3.0, 4.0, (3, 4, 5, 6)),
    ]
    assert [s.time for s in trace.syncs] == [2.0, 3.0]


def test_sync_before_any_motion_releases_at_zero_and_holds_nothing() -> None:
    trace = run_trace(program(sync("left_arm", line=1), move("left_arm", A, 2)),
                      unit_planner()).trace
    assert times(trace) == [("left_arm", 0.0, 1.0, ())]
    assert trace.syncs[0].time == 0.0


def test_barrier_is_consumed_by_the_next_motion() -> None:
    trace = run_trace(program(
        move("right_arm", B, 1), move("right_arm", B, 2), move("right_arm", B, 3),  # 0-3
        sync("left_arm", "right_arm", line=4),
        move("left_arm", A, 5),   # 3: waits for right's last: 3-4
        move("left_arm", A, 6),   # 4: only its predecessor: 4-5
    ), unit_planner()).trace
    assert times(trace)[3:] == [("left_arm", 3.0, 4.0, (2,)), ("left_arm", 4.0, 5.0, (3,))]


def test_repeat_runs_its_block_n_times() -> None:
    trace = run_trace(program(
        repeat(num(3), move("left_arm", A, 2), move("right_arm", HOME, 3), line=1),
        move("both_arms", jv(*([0] * 14)), 4),
    ), unit_planner()).trace
    assert [m.line for m in trace.motions] == [2, 3] * 3 + [4]
    assert [(m.start, m.end) for m in trace.motions if m.component == "left_arm"] == [
        (0.0, 1.0), (1.0, 2.0), (2.0, 3.0)]
    assert [m.start for m in trace.motions if m.component == "right_arm"] == [0.0, 1.0, 2.0]
    assert times(trace)[-1] == ("both_arms", 3.0, 4.0, (4, 5))


def test_repeat_zero_times_runs_nothing() -> None:
    trace = run_trace(program(repeat(num(0), move("left_arm", A, 2), line=1)),
                      unit_planner()).trace
    assert trace.motions == () and trace.makespan == 0.0


def test_repeat_forever_is_cut_at_the_time_limit() -> None:
    trace = run_trace(program(
        move("right_arm", B, 1),
        repeat(None, move("left_arm", A, 3), move("left_arm", HOME, 4), line=2),
    ), unit_planner(), max_time=5.0).trace
    left = [m for m in trace.motions if m.component == "left_arm"]
    assert [m.start for m in left] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert [m.line for m in left] == [3, 4, 3, 4, 3]
    assert [(e.kind, e.time, e.line) for e in trace.events] == [("time-limit", 5.0, 4)]


def test_max_time_cuts_a_finite_program_too() -> None:
    trace = run_trace(program(*(move("left_arm", A, i) for i in range(1, 6))), unit_planner(),
                      max_time=2.5).trace
    assert [m.start for m in trace.motions] == [0.0, 1.0, 2.0]
    assert trace.events[0].kind == "time-limit" and trace.events[0].line == 4


def test_unit_planner_targets_in_si() -> None:
    trace = run_trace(program(move("left_arm", jv(90, -90, 0, 0, 45, 0, 160), 1),
                              state("left_gripper", "open", 2), state("left_arm", "home", 3)),
                      unit_planner()).trace
    jmove, gripper, unknown_state = trace.motions
    assert jmove.target_joints is not None and jmove.target_pose is None
    assert [round(v, 12) for v in jmove.target_joints] == [
        1.570796326795, -1.570796326795, 0.0, 0.0, 0.785398163397, 0.0, 2.792526803191]
    assert gripper.target_joints == (0.025,)
    assert unknown_state.target_joints is None and unknown_state.kind == "state"


def test_time_limit_inside_an_earlier_loop_does_not_cut_later_free_components() -> None:
    # left_arm is far past the limit before the loop; the loop's right_arm motions still run
    prog = program(*(move("left_arm", A, i) for i in range(1, 5)),
                   repeat(num(3), move("right_arm", B, 6), line=5))
    trace = run_trace(prog, unit_planner(), max_time=2.0).trace
    assert [(m.component, m.start) for m in trace.motions] == [
        ("left_arm", 0.0), ("left_arm", 1.0), ("right_arm", 0.0), ("right_arm", 1.0)]


def test_repeat_forever_of_one_component_keeps_the_others_running() -> None:
    # forever: left_arm moves twice per iteration, right_arm once: both are run up to the limit
    prog = program(repeat(None, move("left_arm", A, 2), move("left_arm", A, 3),
                          move("right_arm", B, 4), line=1))
    trace = run_trace(prog, unit_planner(), max_time=4.0).trace
    assert [m.start for m in trace.motions if m.component == "left_arm"] == [0, 1, 2, 3]
    assert [m.start for m in trace.motions if m.component == "right_arm"] == [0, 1, 2, 3]


def test_repeat_forever_without_max_time_uses_the_default_limit() -> None:
    trace = run_trace(program(repeat(None, move("left_arm", A, 2), line=1)), unit_planner()
                      ).trace
    assert len(trace.motions) == DEFAULT_FOREVER_LIMIT
    assert trace.events[0].kind == "time-limit" and trace.events[0].time == DEFAULT_FOREVER_LIMIT


def test_a_huge_counted_repeat_is_cut_at_the_time_limit_too() -> None:
    prog = program(repeat(num(10**12), move("left_arm", A, 2), line=1),
                   move("right_arm", B, 3))
    trace = run_trace(prog, unit_planner(), max_time=3.0).trace
    assert [m.start for m in trace.motions] == [0.0, 1.0, 2.0]
    assert trace.events[0].kind == "time-limit"


def test_a_short_counted_repeat_past_the_limit_does_not_stop_later_statements() -> None:
    prog = program(move("left_arm", A, 1), repeat(num(5), move("left_arm", A, 3), line=2),
                   move("right_arm", B, 4))
    trace = run_trace(prog, unit_planner(), max_time=1.0).trace
    assert [(m.component, m.start) for m in trace.motions] == [("left_arm", 0.0),
                                                               ("right_arm", 0.0)]
