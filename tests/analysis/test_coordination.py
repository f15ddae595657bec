"""The static checks of follows, together and member lists (analysis/coordination.py) and
the static effects of blocks they rest on (analysis/motions.py).

Until the Part B analyses are complete (analysis/part_b_pending.py), `rdsl check` reports
only `part-b-not-yet` for Part B programs: these tests read the attributes, and the problems
of the codes under test, on the analysed tree."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import motions
from rdsl.analysis.diagnostics import problems
from rdsl.ast_spec.rdsl_nodes import Block, Follows, Together
from rdsl.ast_spec.source import Diagnostic
from tests.analysis.helpers import analysed

CODES = {"follower-moved", "follows-itself", "follows-not-chain", "follows-shared-joints",
         "together-motion-count", "getter-in-together", "duplicate-member",
         "together-shared-joints",
         "abstract-receiver"}
HEAD = ("CVector l = [0.4, 0.2, 0.25, 180, 0, 90]\n"
        "CVector r = [0.4, -0.2, 0.25, 180, 0, 90]\n"
        "left_arm is Arm\nright_arm is Arm\n"
        "void Arm.twice()\n    Arm.home()\n    Arm.home()\n")
FIRST = HEAD.count("\n") + 1
"""The line of the first statement after HEAD."""


def reported(source: str, robot: str = "yumi") -> list[Diagnostic]:
    root = analysed(source, robot)
    return sorted((d for d in problems(root) if d.code in CODES),
                  key=lambda d: (d.span.line, d.span.col))


def codes_at(source: str, robot: str = "yumi") -> list[tuple[int, str]]:
    return [(d.span.line, d.code) for d in reported(source, robot)]


def block_of(source: str, kind: type[Follows] | type[Together]) -> Block:
    root = analysed(source)
    (stmt,) = [n for n in root.program.walk() if isinstance(n, kind)]
    return stmt.body


# ---------------------------------------------------------------- follows


def test_a_follower_moved_in_its_block_is_reported_at_the_call_in_the_block() -> None:
    source = HEAD + "left_arm follows right_arm\n    right_arm.moveTo(r)\n    left_arm.twice()\n"
    (d,) = reported(source)
    assert (d.code, d.span.line) == ("follower-moved", FIRST + 2)
    assert d.message == ("this moves 'left_arm' inside 'left_arm follows right_arm' (through "
                         "'Arm.home(...)' at line 6)")
    assert "move right_arm" in d.notes[0]


def test_the_masters_motions_and_other_components_are_allowed() -> None:
    source = HEAD + ("left_arm follows right_arm\n    right_arm.moveTo(r)\n"
                     "    right_arm.twice()\n    left_gripper.open()\n    right_gripper.close()\n")
    assert reported(source) == []


@pytest.mark.parametrize(("follower", "master", "code"), [
    ("right_arm", "right_arm", "follows-itself"),
    ("left_gripper", "right_arm", "follows-not-chain"),
    ("left_arm", "both_arms", "follows-not-chain"),
])
def test_the_members_of_follows_are_two_different_chains(follower: str, master: str,
                                                         code: str) -> None:
    source = HEAD + f"{follower} follows {master}\n    {master}.home()\n"
    assert codes_at(source) == [(FIRST, code)]


def test_two_chains_sharing_joints_cannot_follow_each_other() -> None:
    (d,) = reported("panda_arm_hand follows panda_arm\n    panda_arm.ready()\n", "panda")
    assert d.code == "follows-shared-joints"
    assert d.message == "'panda_arm_hand' cannot follow 'panda_arm': they share joints"


def test_a_variable_receiver_is_left_to_the_run_time() -> None:
    source = HEAD + ("void Arm.lead(Arm other)\n    Arm follows other\n        other.home()\n"
                     "        Arm.home()\n")
    assert [c for _, c in codes_at(source)] == []


def test_a_variable_of_a_concrete_component_type_is_known() -> None:
    source = HEAD + ("left_arm mine = left_arm\nArm any = left_arm\nmine follows right_arm\n"
                     "    mine.home()\n    any.home()\n")
    assert codes_at(source) == [(FIRST + 3, "follower-moved")]


# ---------------------------------------------------------------- together


@pytest.mark.parametrize(("body", "message"), [
    ("    left_arm.moveTo(l)\n    right_arm.moveTo(r)\n    left_arm.home()\n",
     "together: left_arm issues 2 motions in the block, right_arm 1 motion"),
    ("    repeat (3)\n        left_arm.home()\n    right_arm.twice()\n",
     "together: left_arm issues 3 motions in the block, right_arm 2 motions"),
    ("    left_arm.home()\n",
     "together: left_arm issues 1 motion in the block, right_arm 0 motions"),
])
def test_statically_different_motion_counts(body: str, message: str) -> None:
    (d,) = reported(HEAD + "together [left_arm right_arm]\n" + body)
    assert (d.code, d.span.line, d.message) == ("together-motion-count", FIRST, message)


@pytest.mark.parametrize("body", [
    "    left_arm.twice()\n    repeat (2)\n        right_arm.home()\n",
    "    repeat (n)\n        left_arm.home()\n    right_arm.home()\n",     # n: run time
    "    while n > 5\n        left_arm.home()\n    right_arm.home()\n",
    "    if n > 2\n        left_arm.home()\n    right_arm.home()\n",
    "    if n > 2\n        left_arm.home()\n        right_arm.home()\n    else\n"
    "        right_arm.home()\n        left_arm.home()\n",
])
def test_equal_or_run_time_counts_are_not_reported(body: str) -> None:
    source = HEAD + "int n = 2\nn = 3\ntogether [left_arm right_arm]\n" + body
    assert codes_at(source) == []


def test_motion_counts_are_static_only_where_every_run_agrees() -> None:
    source = HEAD + ("int n = 2\nn = 3\ntogether [left_arm right_arm]\n"
                     "    repeat (2)\n        left_arm.twice()\n"
                     "    if n > 1\n        right_arm.home()\n")
    counts = motions.motion_counts(block_of(source, Together))
    assert counts.of("left_arm") == 4
    assert counts.of("right_arm") is None
    assert counts.of("left_gripper") == 0


def test_a_getter_in_a_together_block_is_an_error_also_through_a_call() -> None:
    source = HEAD + ("CVector p\nbool c\nvoid look()\n    c = left_arm.contact()\n"
                     "together [left_arm right_arm]\n    left_arm.home()\n"
                     "    right_arm.home()\n    p = left_arm.getPosition()\n    look()\n")
    effects = motions.effects(block_of(source, Together))
    assert [(e.kind, e.call.name) for e in effects] == [
        ("motion", "home"), ("motion", "home"), ("getter", "getPosition"),
        ("getter", "contact")]
    found = [(d.span.line - FIRST, d.message) for d in reported(source)]
    assert found == [
        (7, "'getPosition' inside a together block would wait for a step of together "
            "[left_arm right_arm] that is not complete"),
        (8, "'contact' inside a together block (through 'left_arm.contact(...)' at line "
            f"{FIRST + 3}) would wait for a step of together [left_arm right_arm] that is not "
            "complete")]


def test_a_motion_on_a_component_value_makes_the_counts_a_run_time_matter() -> None:
    source = HEAD + ("void Arm.pair(Arm other)\n    together [Arm other]\n        Arm.home()\n"
                     "        other.home()\n        other.home()\n"
                     "together [left_arm right_arm]\n    left_arm.home()\n"
                     "    right_arm.pair(left_arm)\n")
    assert codes_at(source) == []
    (_, top) = [n for n in analysed(source).program.walk() if isinstance(n, Together)]
    assert motions.motion_counts(top.body).of("left_arm") is None


def test_duplicate_members() -> None:
    source = HEAD + "together [left_arm right_arm left_arm]\n    left_arm.home()\n" \
        "    right_arm.home()\nsync [left_arm left_arm] after [right_arm right_arm]\n"
    found = [(d.span.line, d.code, d.severity.value) for d in reported(source)]
    assert found == [(FIRST, "duplicate-member", "error"),
                     (FIRST + 3, "duplicate-member", "warning"),
                     (FIRST + 3, "duplicate-member", "warning")]


def test_an_abstract_member_at_top_level_names_no_component() -> None:
    source = HEAD + "together [Arm right_arm]\n    right_arm.home()\n" \
        "void Arm.lead()\n    Arm follows right_arm\n        right_arm.home()\n"
    assert codes_at(source) == [(FIRST, "abstract-receiver")]


def test_deep_nesting_in_blocks_is_checked_without_overflow() -> None:
    depth = 300
    nested = "".join("    " * (i + 1) + "repeat (1)\n" for i in range(depth))
    inner = "    " * (depth + 1) + "left_arm.home()\n"
    source = ("together [left_arm right_arm]\n" + nested + inner + "    right_arm.home()\n"
              "left_arm follows right_arm\n" + nested + inner)
    assert codes_at(source) == [(2 * depth + 5, "follower-moved")]
    (together,) = [n for n in analysed(source).program.walk() if isinstance(n, Together)]
    assert motions.motion_counts(together.body).of("left_arm") is None  # beyond MAX_DEPTH


def test_components_sharing_joints_cannot_be_listed_in_one_together() -> None:
    source = "together [left_arm both_arms]\n    left_arm.home()\n    both_arms.home()\n"
    (d,) = reported(source)
    assert (d.code, d.span.col) == ("together-shared-joints", 20)
    assert d.message == "'both_arms' and 'left_arm' share joints: they cannot move together"


# ---------------------------------------------------------------- property: counts are sound

ARMS = ("left_arm", "right_arm")
leaf = st.one_of(st.tuples(st.just("m"), st.sampled_from(ARMS)),
                 st.tuples(st.just("call"), st.integers(0, 1)))
ops = st.recursive(leaf, lambda inner: st.one_of(
    st.tuples(st.just("repeat"), st.integers(0, 2), st.lists(inner, max_size=3)),
    st.tuples(st.just("if"), st.lists(inner, max_size=3),
              st.one_of(st.none(), st.lists(inner, max_size=3))),
    st.tuples(st.just("while"), st.lists(inner, max_size=2))), max_leaves=8)


def emit(items: list[Any], depth: int, lines: list[str]) -> None:
    pad = "    " * depth
    lines.append(f"{pad}sync [left_arm]")  # a block is never empty
    for item in items:
        if item[0] == "m":
            lines.append(f"{pad}{item[1]}.home()")
        elif item[0] == "call":
            lines.append(f"{pad}f{item[1]}()")
        elif item[0] == "repeat":
            lines.append(f"{pad}repeat ({item[1]})")
            emit(item[2], depth + 1, lines)
        elif item[0] == "while":
            lines.append(f"{pad}while b")
            emit(item[1], depth + 1, lines)
        else:
            lines.append(f"{pad}if b")
            emit(item[1], depth + 1, lines)
            if item[2] is not None:
                lines.append(f"{pad}else")
                emit(item[2], depth + 1, lines)


Run = tuple[int, int]
"""Motions of (left_arm, right_arm) in one execution."""


def runs(items: list[Any], bodies: list[list[Any]]) -> set[Run]:
    """Every pair of counts some execution gives (a while runs 0, 1 or 2 times)."""
    ends: set[Run] = {(0, 0)}
    for item in items:
        if item[0] == "m":
            step = {(1, 0) if item[1] == "left_arm" else (0, 1)}
        elif item[0] == "call":
            step = runs(bodies[item[1]], bodies[:0])
        elif item[0] == "repeat":
            step = {(0, 0)}
            for _ in range(item[1]):
                step = {(a + c, b + d) for a, b in step for c, d in runs(item[2], bodies)}
        elif item[0] == "while":
            once = runs(item[1], bodies)
            step = {(0, 0)} | once | {(a + c, b + d) for a, b in once for c, d in once}
        else:
            step = runs(item[1], bodies) | (
                runs(item[2], bodies) if item[2] is not None else {(0, 0)})
        ends = {(a + c, b + d) for a, b in ends for c, d in step}
    return ends


function_bodies = st.lists(st.tuples(st.just("m"), st.sampled_from(ARMS)), max_size=3)


@settings(max_examples=80, deadline=None)
@given(st.lists(ops, max_size=4), st.lists(function_bodies, min_size=2, max_size=2))
def test_a_static_motion_count_is_the_count_of_every_execution(
        items: list[Any], bodies: list[list[Any]]) -> None:
    lines = ["bool b = true", "b = false"]
    for index, body in enumerate(bodies):
        lines.append(f"void f{index}()")
        emit(body, 1, lines)
    lines.append("together [left_arm right_arm]")
    emit(items, 1, lines)
    source = "\n".join(lines) + "\n"
    (together,) = [n for n in analysed(source).program.walk() if isinstance(n, Together)]
    counts = motions.motion_counts(together.body)
    executions = runs(items, bodies)
    for index, arm in enumerate(ARMS):
        static = counts.of(arm)
        if static is not None:
            assert {run[index] for run in executions} == {static}, source
    reported_mismatch = any(d.code == "together-motion-count" for d in reported(source))
    left, right = counts.of("left_arm"), counts.of("right_arm")
    assert reported_mismatch == (left is not None and right is not None and left != right)
