"""Part B in the trace interpreter without kinematics: values, control flow, print, syncs,
`together`, setters and the program clock (docs/language.md B2, B4, B6, B7)."""

from __future__ import annotations

import io

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rdsl.backends.errors import RunError
from rdsl.backends.trace import run_trace
from rdsl.backends.trace.printing import format_value, normalise_angle
from rdsl.ir import program as ir
from rdsl.ir.vectors import ComponentValue, CVectorValue, JVectorValue
from tests.backends.partb_builders import (
    Robot,
    comp,
    compare,
    dispatch,
    false,
    field,
    getter,
    if_,
    logic,
    not_,
    print_,
    setter,
    sync_after,
    text,
    together,
    true,
    while_,
)
from tests.backends.trace_builders import (
    assign,
    binary,
    call,
    cv,
    declare,
    function,
    jv,
    num,
    unit_planner,
    var,
)

R = Robot()
ARM0 = jv(*[0] * 7)
ARM1 = jv(*[10] * 7)


def run(prog: ir.Program, max_time: float | None = None) -> tuple[object, str]:
    out = io.StringIO()
    result = run_trace(prog, unit_planner(), max_time, stdout=out)
    return result, out.getvalue()


def printed(*args: ir.Expr) -> str:
    _, out = run(R.program(print_(*args, line=3)))
    return out


def test_print_formats_every_kind_of_value_as_b7_says() -> None:
    out = printed(text("n="), num(42), text(" f="), num(0.1), text(" "), num(-0.0),
                  text(" "), true(), text(" "), comp("left_arm"), text(" "),
                  cv(0.4, -0.0, 1e-7, 190, -180, 360), text(" "), jv(10, -0.0, 400))
    assert out == ("[0.000 s] n=42 f=0.1 0 true left_arm [0.4, 0, 1e-07, -170, 180, 0] "
                   "<10, 0, 400>\n")


def test_print_event_carries_the_text_and_the_clock() -> None:
    result, out = run(R.program(R.move("left_arm", ARM1, 2),
                                print_(getter("left_arm", "contact", 3), line=3),
                                print_(text("x"), line=4)))
    events = [(e.kind, e.time, e.text, e.line) for e in result.trace.events]  # type: ignore
    assert events == [("print", 1.0, "false", 3), ("print", 1.0, "x", 4)]
    assert out == "[1.000 s] false\n[1.000 s] x\n"


@given(st.floats(min_value=-1e6, max_value=1e6))
def test_normalised_angles_lie_in_the_half_open_interval(angle: float) -> None:
    a = normalise_angle(angle)
    assert -180.0 < a <= 180.0
    assert abs((a - angle) / 360.0 - round((a - angle) / 360.0)) < 1e-6


def test_angles_near_minus_180_print_as_180() -> None:
    assert normalise_angle(-180.0 + 1e-10) == 180.0
    assert normalise_angle(-180.0 + 1e-6) != 180.0
    assert format_value(CVectorValue((0, 0, 0, -180, 540, -0.0))) == "[0, 0, 0, 180, 180, 0]"
    # %g rounds -179.9999996 to -180: printed as 180, the same direction, so the printed
    # text stays in (-180, 180] too
    assert format_value(CVectorValue((0, 0, 0, -179.9999996, 0, 0))) == "[0, 0, 0, 180, 0, 0]"
    assert format_value(CVectorValue((0, 0, 0, -179.99, 0, 0))) == "[0, 0, 0, -179.99, 0, 0]"
    assert format_value(JVectorValue((1.5,))) == "<1.5>"
    assert format_value(ComponentValue("right_gripper")) == "right_gripper"


@pytest.mark.parametrize(("expr", "expected"), [
    (compare("==", num(1), num(1.0)), "true"),
    (compare("<", num(2), num(2.5)), "true"),
    (compare(">=", num(2), num(3)), "false"),
    (compare("!=", comp("left_arm"), comp("right_arm")), "true"),
    (compare("==", true(), not_(false())), "true"),
    (logic("&&", false(), compare("==", binary("/", num(1), num(0), "float"), num(1))),
     "false"),
    (logic("||", true(), compare("==", binary("/", num(1), num(0), "float"), num(1))),
     "true"),
    (field(cv(0.1, 0.2, 0.3, 10, 20, 30), "pitch"), "20"),
    (field(cv(0.1, 0.2, 0.3, 10, 20, 30), "y"), "0.2"),
])
def test_bool_and_field_expressions(expr: ir.Expr, expected: str) -> None:
    assert printed(expr) == f"[0.000 s] {expected}\n"


def test_the_right_operand_runs_when_the_left_does_not_decide() -> None:
    with pytest.raises(RunError) as info:
        printed(logic("&&", true(), compare("==", binary("/", num(1), num(0), "float"),
                                            num(1))))
    assert info.value.diagnostic.code == "division-by-zero"


def test_a_condition_must_be_a_bool() -> None:
    with pytest.raises(RunError) as info:
        run(R.program(if_(num(1, line=5), (), line=5)))
    assert info.value.diagnostic.code == "type-mismatch"
    assert "the condition of if must be a bool, got 1" in info.value.diagnostic.message


def test_if_runs_the_first_branch_that_holds() -> None:
    def branch(line: int) -> tuple[ir.Stmt, ...]:
        return (R.move("left_arm", ARM1, line),)

    prog = R.program(if_(false(), branch(2), branch(6), line=1,
                         elifs=((compare("<", num(1), num(2)), branch(4)),
                                (true(), branch(5)))))
    result, _ = run(prog)
    assert [m.line for m in result.trace.motions] == [4]  # type: ignore[attr-defined]


def test_while_counts_and_issues_a_motion_per_iteration() -> None:
    i = var("i", "int", 1)
    prog = R.program(declare("i", "int", num(0), 1),
                     while_(compare("<", i, num(3)), R.move("left_arm", ARM1, 3),
                            assign("i", 1, binary("+", i, num(1), "int")), line=2))
    result, _ = run(prog)
    assert [(m.start, m.end) for m in result.trace.motions] == [  # type: ignore
        (0.0, 1.0), (1.0, 2.0), (2.0, 3.0)]


def test_a_while_without_motions_ends_as_an_idle_loop() -> None:
    result, _ = run(R.program(while_(true(), declare("x", "int", num(1), 3), line=2),
                              R.move("left_arm", ARM1, 5)))
    trace = result.trace  # type: ignore[attr-defined]
    assert [e.kind for e in trace.events] == ["idle-loop"]
    assert "stopped a while that issued no motion in 10000 iterations" in trace.events[0].message
    assert trace.motions == ()


def test_dispatch_on_a_component_value_runs_its_case() -> None:
    arm = var("arm", "Component", 1)
    cases = {c: (R.move(c, ARM1, 10 if c == "left_arm" else 20),) for c in ("left_arm",
                                                                             "right_arm")}
    prog = R.program(declare("arm", "Component", comp("right_arm"), 1),
                     dispatch(arm, cases, line=2),
                     assign("arm", 1, comp("left_arm")), dispatch(arm, cases, line=4))
    result, _ = run(prog)
    assert [m.component for m in result.trace.motions] == [  # type: ignore[attr-defined]
        "right_arm", "left_arm"]


def test_one_way_sync_holds_only_the_listed_components() -> None:
    prog = R.program(R.move("right_arm", ARM1, 1), R.move("right_arm", ARM0, 2),
                     sync_after(("left_arm",), ("right_arm",), line=3),
                     R.move("left_arm", ARM1, 4), R.move("right_arm", ARM1, 5))
    result, _ = run(prog)
    trace = result.trace  # type: ignore[attr-defined]
    left, right = trace.motions[2], trace.motions[3]
    assert (left.component, left.start, left.after) == ("left_arm", 2.0, (1,))
    assert (right.component, right.start) == ("right_arm", 2.0)  # after its own, not held
    assert trace.syncs[0].after == ("right_arm",)


def test_together_steps_start_and_end_together() -> None:
    prog = R.program(
        R.move("left_arm", ARM1, 1), R.move("left_arm", ARM0, 2),  # left is 2 s behind
        together(("left_arm", "right_arm"),
                 R.move("left_arm", ARM1, 4), R.move("right_arm", ARM1, 5),
                 R.move("right_arm", ARM0, 6), R.move("left_arm", ARM0, 7), line=3))
    result, _ = run(prog)
    trace = result.trace  # type: ignore[attr-defined]
    steps = [(m.line, m.step, m.start, m.end) for m in trace.motions[2:]]
    assert sorted(steps) == [(4, 1, 2.0, 3.0), (5, 1, 2.0, 3.0), (6, 2, 3.0, 4.0),
                             (7, 2, 3.0, 4.0)]
    assert [s.time for s in trace.syncs] == [2.0, 4.0]


def test_together_counts_must_match_at_run_time() -> None:
    prog = R.program(together(("left_arm", "right_arm"), R.move("left_arm", ARM1, 4),
                              line=3))
    with pytest.raises(RunError) as info:
        run(prog)
    d = info.value.diagnostic
    assert (d.code, d.span.line) == ("together-count", 3)
    assert "left_arm 1, right_arm 0" in d.message


def test_a_getter_inside_together_is_an_error() -> None:
    prog = R.program(together(("left_arm", "right_arm"),
                              print_(getter("left_arm", "contact", 4), line=4), line=3))
    with pytest.raises(RunError) as info:
        run(prog)
    d = info.value.diagnostic
    assert (d.code, d.span.line) == ("getter-in-together", 4)


def test_a_getter_sets_the_clock_and_later_motions_start_after_it() -> None:
    prog = R.program(R.move("left_arm", ARM1, 1), R.move("left_arm", ARM0, 2),
                     declare("j", "JVector", getter("left_arm", "getJoints", 3), 3),
                     R.move("right_arm", ARM1, 4), print_(var("j", "JVector", 3), line=5))
    result, out = run(prog)
    trace = result.trace  # type: ignore[attr-defined]
    assert trace.motions[2].start == 2.0
    assert out == "[2.000 s] <0, 0, 0, 0, 0, 0, 0>\n"


def test_a_getter_of_another_component_does_not_wait() -> None:
    prog = R.program(R.move("left_arm", ARM1, 1),
                     print_(getter("right_arm", "getJoints", 2), line=2))
    with pytest.raises(RunError):  # right_arm never moved: its joints are not known
        run(prog)
    prog = R.program(R.move("right_arm", ARM1, 1), R.move("left_arm", ARM1, 2),
                     R.move("left_arm", ARM0, 3),
                     print_(getter("right_arm", "contact", 4), line=4))
    _, out = run(prog)
    assert out == "[1.000 s] false\n"


def test_setter_arguments_out_of_range_are_run_time_errors() -> None:
    with pytest.raises(RunError) as info:
        run(R.program(setter("left_arm", "setSpeed", num(1.5, line=2), line=2)))
    assert info.value.diagnostic.code == "setter-range"
    with pytest.raises(RunError) as info:
        run(R.program(setter("left_arm", "setMaxForce", num(0, line=2), line=2)))
    assert info.value.diagnostic.code == "setter-range"


def test_set_speed_does_not_change_unit_durations() -> None:
    result, _ = run(R.program(setter("left_arm", "setSpeed", num(0.5), line=1),
                              R.move("left_arm", ARM1, 2)))
    assert result.trace.motions[0].end == 1.0  # type: ignore[attr-defined]


def test_a_while_forever_with_motions_is_cut_at_the_default_limit() -> None:
    result, _ = run(R.program(while_(true(), R.move("left_arm", ARM1, 3),
                                     R.move("left_arm", ARM0, 4), line=2),
                              R.move("right_arm", ARM1, 6)))
    trace = result.trace  # type: ignore[attr-defined]
    assert len(trace.motions) == 60 and trace.motions[-1].end == 60.0
    assert [e.kind for e in trace.events] == ["time-limit"]


def test_a_while_waiting_on_a_getter_without_motions_is_idle() -> None:
    prog = R.program(R.move("left_arm", ARM1, 1),
                     while_(not_(getter("left_arm", "contact", 2)), line=2))
    result, _ = run(prog)
    trace = result.trace  # type: ignore[attr-defined]
    # stopped as a `repeat` forever without motions is: at the (default) time limit
    assert [(e.kind, e.time) for e in trace.events] == [("idle-loop", 60.0)]


def test_a_run_time_error_in_a_function_names_the_call_also_for_runner_errors() -> None:
    f = function("f", None, (), "void",
                 together(("left_arm", "right_arm"), R.move("left_arm", ARM1, 3), line=2),
                 line=1)
    with pytest.raises(RunError) as info:
        run(R.program(call("f", line=7), functions=(f,)))
    d = info.value.diagnostic
    assert (d.code, d.span.line) == ("together-count", 2)
    assert d.notes == ("in f, called at line 7:1",)


OPS = {"==": lambda a, b: a == b, "!=": lambda a, b: a != b, "<": lambda a, b: a < b,
       "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b}
NUMBERS = st.integers(-2**63, 2**63 - 1) | st.floats(-1e300, 1e300)


@given(st.sampled_from(sorted(OPS)), NUMBERS, NUMBERS)
def test_comparisons_of_numbers_agree_with_widening(op: str, a: float, b: float) -> None:
    expected = OPS[op](a, b) if isinstance(a, int) and isinstance(b, int) else OPS[op](
        float(a), float(b))
    got = printed(compare(op, num(a), num(b)))  # type: ignore[arg-type]
    assert got == f"[0.000 s] {'true' if expected else 'false'}\n"


def test_a_dispatch_value_evaluates_the_receiver_once_and_picks_its_case() -> None:
    arm = var("arm", "Component", 1)
    value = ir.DispatchValue(arm, (("left_arm", num(1)), ("right_arm", num(2))), "int",
                             ir.Loc(2, 1))
    prog = R.program(declare("arm", "Component", comp("right_arm"), 1),
                     print_(value, text(" "), compare("==", arm, comp("right_arm")), line=2))
    _, out = run(prog)
    assert out == "[0.000 s] 2 true\n"


@given(st.lists(st.integers(0, 3), min_size=3, max_size=3), st.integers(0, 4))
def test_together_steps_are_simultaneous_and_in_order(delays: list[int], steps: int) -> None:
    """Whatever each component did before, step k of a together block starts and ends at
    one time for all, after step k - 1 (B4)."""
    names = ("left_arm", "right_arm", "left_gripper")
    target = {"left_arm": ARM1, "right_arm": ARM1, "left_gripper": jv(0.01)}
    before = [R.move(c, target[c], 1) for c, n in zip(names, delays, strict=True)
              for _ in range(n)]
    inside = [R.move(c, target[c], 10 + k) for k in range(steps) for c in reversed(names)]
    result, _ = run(R.program(*before, together(names, *inside, line=5)))
    motions = [m for m in result.trace.motions if m.step is not None]  # type: ignore
    assert len(motions) == 3 * steps
    ends = []
    for k in range(1, steps + 1):
        members = [m for m in motions if m.step == k]
        assert sorted(m.component for m in members) == sorted(names)
        assert len({(m.start, m.end) for m in members}) == 1
        ends.append(members[0].end)
        assert members[0].start >= (max(delays) if k == 1 else ends[-2])
    assert ends == sorted(ends)
