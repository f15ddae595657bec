"""Incremental re-analysis of edits that add, remove or lengthen lines (`rdsl.lsp.splice`,
`rdsl.lsp.cutoff`): the changed top-level statements are re-parsed and spliced into the
tree, the spans after them move, and re-evaluation with cut-off recomputes only what the
splice changed. Whatever path an edit takes, the diagnostics (codes, messages, spans,
notes) are those of a fresh `rdsl check` of the edited text, and a spliced tree is the tree
a fresh parse gives, spans included."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from rdsl.api import check_source, resolve_robot
from rdsl.aspects.incremental import LONG_LIST
from rdsl.ast_spec.node import Node
from rdsl.lsp import settings as settings_
from rdsl.lsp import splice
from rdsl.lsp.documents import Analysis, analyse_document
from rdsl.syntax.parse import parse_program

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "bench"))
from check_bench import generate  # noqa: E402

URI = "file:///tmp/splice.rdsl"
FILE = "/tmp/splice.rdsl"

TROUBLE = """CVector far = [0.9, 0.9, 0.9, 180, 0, 90]
left_arm.moveTo(far)
int count = 3
repeat (count)
    left_arm.moveTo([0.3, 0.1, 0.2, 180, 0, 90])
"""

# Lines an edit inserts: statements that declare, shadow, call, break; bodies; comments.
INSERTED = [
    "",
    "// a comment",
    "int extra_a = 3",
    "float clearance = 3 mm",
    "CVector far = [0.3, 0.1, 0.2, 180, 0, 90]",
    "left_arm.moveTo(home_pose)",
    "left_arm.moveTo(nowhere)",
    "left_arm.moveTo(far)",
    "count = count + 1",
    "    left_arm.moveTo(home_pose)",
    "void Arm.extra_f(CVector p)\n    Arm.moveTo(p)",
    "float reach_0(CVector p, float extra)\n    return 1",
    "repeat (2)\n    right_arm.moveTo(home_pose + lift)",
    "left_arm.approach_0(pick_0, place_0)",
    "/* a comment\n   of two lines */",
    "/* unclosed",
    "x = [1,",
    "sync [left_arm, right_arm]",
]


def fresh(text: str) -> list[object]:
    return list(check_source(text, resolve_robot("yumi"), FILE).diagnostics)


def analyse(text: str, previous: Analysis | None = None) -> Analysis:
    found = analyse_document(URI, text, None, settings_.Settings(), previous)
    assert found.fault is None, found.fault  # the incremental path never fails
    return found


@pytest.fixture(scope="module")
def base() -> str:
    text = generate(250, 3) + "\n" + TROUBLE
    assert len(parse_program(text, FILE).program.stmt_list) >= LONG_LIST + 16  # type: ignore[union-attr]
    return text


def _layout(root: Node) -> list[tuple[object, ...]]:
    """Every node's class, tokens and span, in preorder: two trees are the same parse."""
    return [(type(n).__name__, *(getattr(n, t) for t in type(n)._token_attrs), n.span)
            for n in root.walk()]


def _edit(lines: list[str], kind: int, at: int, pick: int) -> list[str]:
    """Insert a line (or two), delete one, replace one, duplicate one, join two lines, or
    lengthen one (`at` chooses the line, `pick` what to insert)."""
    i = 1 + at % (len(lines) - 1)  # never line 1 (it may name the robot)
    new = INSERTED[pick % len(INSERTED)].split("\n")
    if kind == 0:
        return lines[:i] + new + lines[i:]
    if kind == 1:
        return lines[:i] + lines[i + 1:]
    if kind == 2:
        return lines[:i] + new + lines[i + 1:]
    if kind == 3:
        return lines[:i] + [lines[i]] + lines[i:]
    if kind == 4 and i + 1 < len(lines):
        return lines[:i] + [lines[i] + " " + lines[i + 1].lstrip()] + lines[i + 2:]
    return lines[:i] + [lines[i] + "  // longer"] + lines[i + 1:]


EDITS = st.lists(st.tuples(st.integers(0, 5), st.integers(0, 10_000), st.integers(0, 100)),
                 min_size=1, max_size=4)


@settings(max_examples=50, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(edits=EDITS)
def test_line_edits_give_the_diagnostics_of_a_fresh_check(
        base: str, edits: list[tuple[int, int, int]]) -> None:
    analysis = analyse(base)
    lines = base.split("\n")
    for kind, at, pick in edits:
        lines = _edit(lines, kind, at, pick)
        text = "\n".join(lines)
        previous, analysis = analysis, analyse(text, analysis)
        event("spliced" if analysis.root is not None and analysis.root is previous.root
              else "checked afresh")
        assert list(analysis.diagnostics) == fresh(text)
        if analysis.root is not None:
            assert _layout(analysis.root.program) == \
                _layout(parse_program(text, FILE).program)  # type: ignore[arg-type]


def _insert(text: str, before: str, new: str) -> str:
    lines = text.split("\n")
    at = lines.index(before)
    return "\n".join(lines[:at] + new.split("\n") + lines[at:])


@pytest.mark.parametrize("before, new", [
    ("left_arm.moveTo(far)", "int extra_a = 3"),  # a statement that changes nothing
    ("left_arm.moveTo(far)", ""),  # only moves what follows
    ("left_arm.moveTo(far)", "CVector far = [0.3, 0.1, 0.2, 180, 0, 90]"),  # shadows
    ("int count = 3", "left_arm.moveTo(nowhere)"),  # a new problem
    ("int count = 3", "void Arm.extra_f(CVector p)\n    Arm.moveTo(p)"),  # a function
])
def test_an_inserted_line_is_spliced(base: str, before: str, new: str) -> None:
    first = analyse(base)
    text = _insert(base, before, new)
    second = analyse(text, first)
    assert second.root is first.root  # spliced, not parsed again
    assert list(second.diagnostics) == fresh(text)
    assert _layout(second.root.program) == _layout(parse_program(text, FILE).program)  # type: ignore[union-attr,arg-type]
    back = analyse(base, second)  # and the edit undone
    assert back.root is first.root
    assert list(back.diagnostics) == list(first.diagnostics) == fresh(base)


def test_a_declaration_splice_leaves_the_whole_program_analyses_memoised(base: str) -> None:
    """The whole-program analyses are combined from memoised per-statement parts (issue 14):
    after a declaration is spliced in, their combinations come out equal, so what reads
    them keeps its memoised value (the same object, not a recomputed equal one), while the
    new statement's own part is computed."""
    from rdsl.analysis import components, global_effects, reach  # noqa: PLC0415
    from rdsl.aspects import resumed  # noqa: PLC0415

    first = analyse(base)
    root = first.root
    assert root is not None and first.recorder is not None
    with resumed(first.recorder):
        effects, contexts = global_effects.global_effects(root), reach.function_contexts(root)
        functions = components.declarations(root).functions
    assert effects  # the base program's top level calls functions that read globals
    text = _insert(base, "left_arm.moveTo(far)", "int extra_a = 3")
    second = analyse(text, first)
    assert second.root is root
    assert list(second.diagnostics) == fresh(text)
    with resumed(first.recorder):
        assert global_effects.global_effects(root) is effects
        assert reach.function_contexts(root) is contexts
        assert components.declarations(root).functions == functions
        new = next(s for s in root.program.stmt_list if getattr(s, "name", None) == "extra_a")
        assert reach.statement_user_calls(new) == ()  # type: ignore[arg-type]


def test_a_deleted_declaration_makes_its_uses_unknown(base: str) -> None:
    first = analyse(base)
    text = base.replace("CVector far = [0.9, 0.9, 0.9, 180, 0, 90]\n", "")
    second = analyse(text, first)
    assert second.root is first.root
    assert "unknown-variable" in [d.code for d in second.diagnostics]
    assert list(second.diagnostics) == fresh(text)


def test_the_window_holds_whole_statements(base: str) -> None:
    root = analyse(base).root
    assert root is not None
    lines = base.split("\n")
    at = lines.index("int count = 3")
    edit = splice.plan(root, lines, lines[:at] + ["int extra_a = 3"] + lines[at:])
    assert edit is not None and edit.delta == 1 and edit.first == edit.stop
    assert [type(s).__name__ for s in edit.statements] == ["VarDecl"]
    joined = lines[:at] + [lines[at] + " + 1"] + lines[at + 1:]  # a longer statement
    edit = splice.plan(root, lines, joined)
    assert edit is not None and edit.stop - edit.first == 1 and edit.delta == 0
    assert splice.plan(root, lines, ["// robot: panda"] + lines[1:]) is None
    assert splice.plan(root, lines, lines[:at] + ["/* unclosed"] + lines[at:]) is None
