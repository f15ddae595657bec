"""Definite assignment (docs/language.md A8): reads before a value, decided statically over
structured statements (`repeat (n)` and `while` may run zero times, an `if` assigns what all
its branches do); a global read by a function is decided at a top-level call outside
conditions and loops, else left to the run time; brute-force path oracles, and a run of the
trace back end for the calls."""

from __future__ import annotations

import itertools

import attrs
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import definite_assignment
from rdsl.ast_spec.rdsl_nodes import Repeat, VarUse
from tests.analysis.helpers import analysed, checked


def unassigned_lines(source: str) -> list[int]:
    _, diagnostics = checked(source)
    assert all(d.code == "read-before-assignment" for d in diagnostics), diagnostics
    return [d.span.line for d in diagnostics]


def test_a_read_before_any_assignment_is_an_error_with_the_declaration_line() -> None:
    _, diagnostics = checked("float x\nfloat y = x + 1\nx = 2\nfloat z = x\n")
    (d,) = diagnostics
    assert (d.code, d.span.line, d.span.col) == ("read-before-assignment", 2, 11)
    assert d.message == "variable 'x' is read before it has a value"
    assert "line 1" in d.notes[0]


def test_the_value_assigned_is_read_before_the_assignment_happens() -> None:
    assert unassigned_lines("float x\nx = x + 1\n") == [2]


@pytest.mark.parametrize(("count", "reported"), [
    ("0", [6]), ("1", []), ("3", []), ("2 - 1", []), ("1 - 1", [6]), ("n", [6]), ("", []),
])
def test_a_repeat_counts_only_when_its_body_surely_runs(count: str,
                                                        reported: list[int]) -> None:
    header = f"repeat ({count})" if count else "repeat"
    source = (f"int n = 2\nn = 3\nfloat x\n{header}\n    x = 1\n"
              "float y = x\n")
    assert unassigned_lines(source) == reported  # line 6: the read after the repeat


def test_body_surely_runs_reads_the_folded_count() -> None:
    root, _ = checked("int n = 2\nrepeat (n)\n    left_arm.home()\nrepeat (n - 2)\n"
                      "    left_arm.home()\n")
    first, second = [s for s in root.walk() if isinstance(s, Repeat)]
    assert definite_assignment.body_surely_runs(first)
    assert not definite_assignment.body_surely_runs(second)


def test_a_transformed_block_runs_once() -> None:
    assert unassigned_lines("float x\nMirrorY\n    x = 1\nfloat y = x\n") == []
    assert unassigned_lines("float x\ntransform RotateZ 90\n    float w = x\n") == [3]


def test_reads_inside_blocks_see_the_assignments_before_them() -> None:
    assert unassigned_lines("float x\nrepeat (2)\n    float a = x\n    x = 1\n"
                            "    float b = x\n") == [3]


def test_function_bodies_are_analysed_on_their_own() -> None:
    source = ("float g(float p)\n"
              "    float local\n"
              "    float early = local\n"    # 3: reported
              "    local = p\n"
              "    return local + p\n")
    assert unassigned_lines(source) == [3]


def test_a_global_read_in_a_function_called_in_a_loop_is_left_to_the_run_time() -> None:
    root, diagnostics = checked("float g\nvoid f()\n    float r = g\nrepeat (1)\n    f()\n"
                                "g = 1\n")
    assert diagnostics == []
    (use,) = [u for u in root.walk() if isinstance(u, VarUse) and u.name == "g"
              and u.span is not None and u.span.line == 3]
    assert not definite_assignment.read_before_value(use)
    assert definite_assignment.checked_at_run_time(use)


def early_reads(source: str) -> list[tuple[int, str]]:
    """(line, message) of the static `read-before-assignment` errors at calls."""
    _, diagnostics = checked(source)
    assert all(d.code == "read-before-assignment" for d in diagnostics), diagnostics
    return [(d.span.line, d.message) for d in diagnostics if d.message.startswith("call ")]


def test_a_top_level_call_that_reads_an_unassigned_global_is_a_static_error() -> None:
    source = ("float g\nvoid f()\n    float r = g\nf()\ng = 1\n")
    _, diagnostics = checked(source)
    (d,) = diagnostics
    assert (d.code, d.span.line, d.span.col) == ("read-before-assignment", 4, 1)
    assert d.message == "call 'f(...)' reads global variable 'g' before it has a value"
    assert d.notes == ("'g' is declared without an initialiser at line 1 and nothing before "
                       "this call assigns it; 'f' reads it at line 3",)


def test_a_call_before_the_declaration_of_a_global_it_reads_is_a_static_error() -> None:
    source = ("go()\nCVector home = [0.4, 0.2, 0.25, 180, 0, 90]\nvoid go()\n"
              "    left_arm.moveTo(home)\n")
    _, diagnostics = checked(source)
    (d,) = diagnostics
    assert d.span.line == 1 and "declared at line 2, after this call" in d.notes[0]


def test_reads_through_calls_count_and_the_callees_assignments_too() -> None:
    reader = "void show()\n    float r = g\nvoid via()\n    show()\n"
    assert early_reads("float g\n" + reader + "via()\n") == [
        (6, "call 'via(...)' reads global variable 'g' before it has a value")]
    setter = "void set()\n    g = 2\nvoid both()\n    set()\n    show()\n"
    assert early_reads("float g\n" + reader + setter + "both()\n") == []
    assert early_reads("float g\n" + reader + setter + "set()\nvia()\n") == []


def test_only_reads_that_surely_happen_count() -> None:
    guarded = "float g\nint n = 1\nn = 2\nvoid f()\n    repeat (n)\n        float r = g\nf()\n"
    assert early_reads(guarded) == []
    looped = "float g\nvoid f()\n    repeat (2)\n        float r = g\nf()\n"
    assert [line for line, _ in early_reads(looped)] == [5]


def test_calls_on_concrete_receivers_are_followed_and_recursion_ends() -> None:
    source = ("CVector p\nvoid left_arm.go()\n    left_arm.moveTo(p)\n    left_arm.go()\n"
              "left_arm.go()\n")
    assert [line for line, _ in early_reads(source)] == [5]


def test_read_before_value_marks_exactly_the_reported_uses() -> None:
    root, _ = checked("float x\nfloat a = x\nx = 1\nfloat b = x\n")
    flagged = [u.span.line for u in root.walk() if isinstance(u, VarUse) and u.span
               and definite_assignment.read_before_value(u)]
    assert flagged == [2]


def test_deep_nesting_is_walked_without_recursion() -> None:
    depth = 150
    lines = ["float x"]
    for level in range(depth):
        lines.append("    " * level + "repeat (1)")
    lines.append("    " * depth + "x = 1")
    lines.append("float y = x")
    assert unassigned_lines("\n".join(lines) + "\n") == []


# ---------------------------------------------------------------- property: every path


@attrs.frozen
class Step:
    kind: str      # "assign" | "read" | "repeat"
    name: str = ""
    count: str = ""  # "0", "1" or "n" (unknown)
    body: tuple[Step, ...] = ()
    line: int = 0


def build(ops: list[tuple[str, str]]) -> tuple[str, list[Step]]:
    """Program text (two variables declared without initialiser, `n` unknown) and its
    statement tree with line numbers."""
    lines = ["float x", "float y", "int n = 1", "n = 2"]
    stack: list[list[Step]] = [[]]
    pending: list[tuple[str, int]] = []  # (count, line) of open repeats
    for kind, arg in ops:
        indent = "    " * (len(stack) - 1)
        if kind == "open":
            lines.append(f"{indent}repeat ({arg})")
            pending.append((arg, len(lines)))
            stack.append([])
            lines.append(f"{indent}    sync [left_arm]")  # a block is never empty
        elif kind == "close":
            if len(stack) > 1:
                body = stack.pop()
                count, line = pending.pop()
                stack[-1].append(Step("repeat", count=count, body=tuple(body), line=line))
        elif kind == "assign":
            lines.append(f"{indent}{arg} = 1")
            stack[-1].append(Step("assign", arg, line=len(lines)))
        else:
            lines.append(f"{indent}left_arm.moveTo(<{arg}, 0, 0, 0, 0, 0, 0>)")
            stack[-1].append(Step("read", arg, line=len(lines)))
    while len(stack) > 1:
        body = stack.pop()
        count, line = pending.pop()
        stack[-1].append(Step("repeat", count=count, body=tuple(body), line=line))
    return "\n".join(lines) + "\n", stack[0]


def repeats(steps: tuple[Step, ...] | list[Step]) -> list[Step]:
    found = []
    for s in steps:
        if s.kind == "repeat":
            found.append(s)
            found.extend(repeats(s.body))
    return found


def run(steps: tuple[Step, ...] | list[Step], runs: dict[int, int], assigned: set[str],
        found: set[int]) -> None:
    """One execution: `runs` says how often each chosen repeat runs (others once)."""
    for s in steps:
        if s.kind == "assign":
            assigned.add(s.name)
        elif s.kind == "read" and s.name not in assigned:
            found.add(s.line)
        elif s.kind == "repeat" and runs.get(id(s), 1):
            run(s.body, runs, assigned, found)


def unassigned_on_some_path(program: list[Step]) -> set[int]:
    """Lines of reads that some execution reaches with the variable unassigned: every
    repeat with count 1 runs once; with count 0 or unknown it runs zero times or once
    (more iterations assign nothing new)."""
    choices = [s for s in repeats(program) if s.count != "1"]
    found: set[int] = set()
    for picks in itertools.product((0, 1), repeat=len(choices)):
        runs = {id(s): p for s, p in zip(choices, picks, strict=True)}
        run(program, runs, set(), found)
    return found


program_ops = st.lists(st.one_of(
    st.tuples(st.just("assign"), st.sampled_from(["x", "y"])),
    st.tuples(st.just("read"), st.sampled_from(["x", "y"])),
    st.tuples(st.just("open"), st.sampled_from(["0", "1", "n"])),
    st.tuples(st.just("close"), st.just("")),
), max_size=14)


@settings(max_examples=80, deadline=None)
@given(program_ops)
def test_the_analysis_agrees_with_enumerating_every_path(ops: list[tuple[str, str]]) -> None:
    source, program = build(ops)
    assert set(unassigned_lines(source)) == unassigned_on_some_path(program)


def test_checked_at_run_time_marks_globals_read_in_functions_only() -> None:
    root, _ = checked("float g = 1\nfloat h(float p)\n    float local = p + g\n"
                      "    return local\nfloat top = g\n")
    marked = {(u.name, u.span.line) for u in root.walk() if isinstance(u, VarUse)
              and u.span is not None and definite_assignment.checked_at_run_time(u)}
    assert marked == {("g", 3)}


# ---------------------------------------------------------------- Part B: if and while
# Until the Part B analyses are complete (analysis/part_b_pending.py), `rdsl check` reports
# only `part-b-not-yet` for these programs: the attribute is tested on the analysed tree.


def unassigned_in_part_b(source: str) -> list[int]:
    root = analysed(source)
    return [u.span.line for u in definite_assignment.unassigned_reads(root.program)
            if u.span is not None]


CONDITION = "bool b = true\nb = false\n"


def test_after_an_if_a_variable_is_assigned_only_when_every_branch_and_an_else_assign() -> None:
    assert unassigned_in_part_b(CONDITION + "float x\nif b\n    x = 1\nfloat y = x\n") == [6]
    assert unassigned_in_part_b(
        CONDITION + "float x\nif b\n    x = 1\nelse\n    x = 2\nfloat y = x\n") == []
    assert unassigned_in_part_b(
        CONDITION + "float x\nif b\n    x = 1\nelse if b\n    x = 2\nfloat y = x\n") == [8]
    assert unassigned_in_part_b(
        CONDITION + "float x\nif b\n    x = 1\nelse if b\n    x = 2\nelse\n    x = 3\n"
        "float y = x\n") == []
    assert unassigned_in_part_b(
        CONDITION + "float x\nif b\n    x = 1\nelse\n    float z = x\n") == [7]


def test_a_while_body_may_not_run() -> None:
    assert unassigned_in_part_b(CONDITION + "float x\nwhile b\n    x = 1\nfloat y = x\n") == [6]
    assert unassigned_in_part_b(CONDITION + "float x\nwhile x > 1\n    x = 1\n") == [4]
    assert unassigned_in_part_b("float x\nwhile true\n    x = 1\nfloat y = x\n") == []


def test_follows_and_together_blocks_run_once() -> None:
    assert unassigned_in_part_b("float x\nleft_arm follows right_arm\n    x = 1\n"
                                "float y = x\n") == []
    assert unassigned_in_part_b("float x\ntogether [left_arm right_arm]\n    x = 1\n"
                                "float y = x\n") == []


@attrs.frozen
class Branching:
    kind: str                   # "assign" | "read" | "if" | "while"
    name: str = ""
    then: tuple[Branching, ...] = ()
    otherwise: tuple[Branching, ...] | None = None  # an else part (if only)
    line: int = 0


def branching_program(shape: list[object]) -> tuple[str, list[Branching]]:
    """Program text and tree for a nested list shape: ("a", name), ("r", name),
    ("if", then, else_or_None), ("while", body)."""
    lines = CONDITION.splitlines() + ["float x", "float y"]

    def emit(items: list[object], depth: int) -> list[Branching]:
        out: list[Branching] = []
        indent = "    " * depth
        for item in items:
            assert isinstance(item, tuple)
            if item[0] == "a":
                lines.append(f"{indent}{item[1]} = 1")
                out.append(Branching("assign", item[1], line=len(lines)))
            elif item[0] == "r":
                lines.append(f"{indent}float v{len(lines)} = {item[1]}")
                out.append(Branching("read", item[1], line=len(lines)))
            elif item[0] == "while":
                lines.append(f"{indent}while b")
                lines.append(f"{indent}    sync [left_arm]")
                out.append(Branching("while", then=tuple(emit(item[1], depth + 1))))
            else:
                lines.append(f"{indent}if b")
                lines.append(f"{indent}    sync [left_arm]")
                then = tuple(emit(item[1], depth + 1))
                otherwise = None
                if item[2] is not None:
                    lines.append(f"{indent}else")
                    lines.append(f"{indent}    sync [left_arm]")
                    otherwise = tuple(emit(item[2], depth + 1))
                out.append(Branching("if", then=then, otherwise=otherwise))
        return out

    tree = emit(shape, 0)
    return "\n".join(lines) + "\n", tree


def reads_on_some_path(steps: tuple[Branching, ...] | list[Branching],
                       assigned: frozenset[str]) -> tuple[set[frozenset[str]], set[int]]:
    """Every set of assigned names a path can end with, and the lines of reads some path
    reaches unassigned (a while runs zero times or once: more assigns nothing new)."""
    ends, found = {assigned}, set()
    for s in steps:
        after: set[frozenset[str]] = set()
        for state in ends:
            if s.kind == "assign":
                after.add(state | {s.name})
            elif s.kind == "read":
                if s.name not in state:
                    found.add(s.line)
                after.add(state)
            else:
                branches = [s.then] + ([s.otherwise] if s.otherwise is not None else [()])
                for branch in branches:
                    sub_ends, sub_found = reads_on_some_path(branch, state)
                    after |= sub_ends
                    found |= sub_found
        ends = after
    return ends, found


names = st.sampled_from(["x", "y"])
shapes = st.recursive(
    st.one_of(st.tuples(st.just("a"), names), st.tuples(st.just("r"), names)),
    lambda inner: st.one_of(
        st.tuples(st.just("if"), st.lists(inner, max_size=3),
                  st.one_of(st.none(), st.lists(inner, max_size=3))),
        st.tuples(st.just("while"), st.lists(inner, max_size=3))),
    max_leaves=10)


@settings(max_examples=60, deadline=None)
@given(st.lists(shapes, max_size=5))
def test_if_and_while_agree_with_enumerating_every_path(shape: list[object]) -> None:
    source, tree = branching_program(shape)
    assert set(unassigned_in_part_b(source)) == reads_on_some_path(tree, frozenset())[1]


# ---------------------------------------------------------------- property: calls are sound

GLOBALS = ("g0", "g1", "g2")
body_ops = st.lists(st.one_of(
    st.tuples(st.just("read"), st.sampled_from(GLOBALS)),
    st.tuples(st.just("assign"), st.sampled_from(GLOBALS)),
    st.tuples(st.just("call"), st.integers(0, 3)),
    st.tuples(st.just("repeat"), st.sampled_from(["0", "1"]),
              st.tuples(st.sampled_from(["read", "assign"]), st.sampled_from(GLOBALS))),
), max_size=4)
top_ops = st.lists(st.one_of(
    st.tuples(st.just("declare"), st.sampled_from(GLOBALS), st.booleans()),
    st.tuples(st.just("assign"), st.sampled_from(GLOBALS)),
    st.tuples(st.just("call"), st.integers(0, 3)),
    st.tuples(st.just("repeat"), st.sampled_from(["0", "1"]), st.integers(0, 3)),
), max_size=8)


def calls_program(top: list[tuple[object, ...]], bodies: list[list[tuple[object, ...]]]) -> str:
    """Globals declared (once each, with or without a value) among top-level calls and
    assignments; functions f0..f3 after them, each calling only later ones (no recursion)."""
    lines: list[str] = []
    declared: set[object] = set()
    for op in top:
        if op[0] == "declare" and op[1] not in declared:
            declared.add(op[1])
            lines.append(f"float {op[1]} = 1" if op[2] else f"float {op[1]}")
        elif op[0] == "assign" and op[1] in declared:
            lines.append(f"{op[1]} = 2")
        elif op[0] == "call":
            lines.append(f"f{op[1]}()")
        elif op[0] == "repeat":
            lines.append(f"repeat ({op[1]})\n    f{op[2]}()")
    lines.extend(f"float {g} = 1" for g in GLOBALS if g not in declared)
    for index, body in enumerate(bodies):
        lines.append(f"void f{index}()")
        lines.append("    left_gripper.open()")
        for op in body:
            if op[0] == "read":
                lines.append(f"    float r{len(lines)} = {op[1]}")
            elif op[0] == "assign":
                lines.append(f"    {op[1]} = 3")
            elif op[0] == "call" and isinstance(op[1], int) and op[1] > index:
                lines.append(f"    f{op[1]}()")
            elif op[0] == "repeat" and isinstance(op[2], tuple):
                inner = (f"float r{len(lines)} = {op[2][1]}" if op[2][0] == "read"
                         else f"{op[2][1]} = 3")
                lines.append(f"    repeat ({op[1]})\n        {inner}")
    return "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None)
@given(top_ops, st.lists(body_ops, min_size=4, max_size=4))
def test_a_static_error_at_a_call_is_never_a_program_that_runs(
        top: list[tuple[object, ...]], bodies: list[list[tuple[object, ...]]]) -> None:
    """Whenever a call is reported statically, running the program anyway (the trace back
    end, lowering despite the error) fails reading a global before it has a value."""
    from rdsl.analysis.lowering import lower
    from rdsl.backends.errors import RunError
    from rdsl.backends.registry import RunOptions, get_backend
    from tests.robot_models import model

    source = calls_program(top, bodies)
    root, diagnostics = checked(source)
    assert {d.code for d in diagnostics} <= {"read-before-assignment"}, source
    if not any(d.message.startswith("call ") for d in diagnostics):
        return
    try:
        get_backend("trace").run(lower(root), model("yumi"), RunOptions())
    except RunError as err:
        assert err.diagnostic.code == "read-before-assignment", source
    else:
        raise AssertionError(f"reported statically, but runs:\n{source}")
