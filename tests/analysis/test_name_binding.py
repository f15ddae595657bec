"""Name binding (docs/language.md A8): scopes, the nearest earlier declaration, duplicates, and
unknown variables with "did you mean"; a hypothesis oracle for nested scopes."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import name_binding, placement
from rdsl.api import check_source
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import FuncDecl, Param, VarDecl, VarUse
from rdsl.ast_spec.source import Diagnostic
from tests.analysis.helpers import checked
from tests.robot_models import model


def uses(root: Node, name: str) -> list[VarUse]:
    return [n for n in root.walk() if isinstance(n, VarUse) and n.name == name]


def line_of(node: Node | None) -> int | None:
    return None if node is None or node.span is None else node.span.line


def codes(diagnostics: list[Diagnostic]) -> list[str]:
    return [d.code for d in diagnostics]


def test_a_use_refers_to_the_nearest_earlier_declaration_in_enclosing_scopes() -> None:
    root, diagnostics = checked(
        "float v = 1\n"          # 1
        "repeat (2)\n"           # 2
        "    float w = v\n"      # 3: the global
        "    float v = 2\n"      # 4: shadows the global in this block
        "    w = v\n"            # 5: the local of line 4
        "float u = v\n")         # 6: the global again
    assert not diagnostics
    assert [line_of(name_binding.decl(u)) for u in uses(root, "v")] == [1, 4, 1]


def test_a_declaration_is_visible_only_from_the_next_statement_on() -> None:
    root, diagnostics = checked("float x = 1\nrepeat (1)\n    float x = x + 1\n")
    assert not diagnostics
    (use,) = uses(root, "x")
    assert line_of(name_binding.decl(use)) == 1  # the initialiser sees the outer x


def test_parameters_are_a_scope_around_the_body() -> None:
    root, diagnostics = checked(
        "float f(float p)\n"     # 1
        "    float q = p\n"      # 2: the parameter
        "    float p = 2\n"      # 3: a local shadowing it (allowed)
        "    return p + q\n")    # 4: the local
    assert not diagnostics
    first, second = uses(root, "p")
    assert isinstance(name_binding.decl(first), Param)
    assert isinstance(name_binding.decl(second), VarDecl)
    assert line_of(name_binding.decl(second)) == 3


def test_a_function_sees_the_globals_declared_before_it_only() -> None:
    root, diagnostics = checked(
        "CVector early = [0.4, 0.2, 0.25, 180, 0, 90]\n"
        "void f()\n"
        "    left_arm.moveTo(early)\n"
        "    left_arm.moveTo(late)\n"
        "CVector late = early\n")
    (unknown,) = [d for d in diagnostics if d.code == "unknown-variable"]
    assert unknown.span.line == 4 and "'late'" in unknown.message
    assert any("after this function" in note for note in unknown.notes)
    (early_use,) = [u for u in uses(root, "early")
                    if isinstance(placement.enclosing_function(u), FuncDecl)]
    assert line_of(name_binding.decl(early_use)) == 1


def test_unknown_variable_suggests_a_close_visible_name() -> None:
    _, diagnostics = checked("CVector target = [0.4, 0.2, 0.25, 180, 0, 90]\n"
                             "left_arm.moveTo(targt)\n")
    (d,) = diagnostics
    assert d.code == "unknown-variable"
    assert d.message == "unknown variable 'targt'; did you mean 'target'?"
    assert (d.span.line, d.span.col, d.span.end_col) == (2, 17, 22)  # the name itself


def test_a_name_declared_later_in_the_scope_gets_a_note() -> None:
    _, diagnostics = checked("float y = z\nfloat z = 1\n")
    (d,) = diagnostics
    assert d.code == "unknown-variable" and "declared at line 2" in d.notes[0]


def test_a_name_from_a_finished_block_is_unknown() -> None:
    _, diagnostics = checked("repeat (2)\n    float inner = 1\nfloat outer = inner\n")
    assert codes(diagnostics) == ["unknown-variable"]


def test_an_assignment_target_is_bound_like_a_read() -> None:
    root, diagnostics = checked("float a = 1\na = 2\nb = 3\n")
    assert codes(diagnostics) == ["unknown-variable"]
    (a,) = uses(root, "a")
    declaration = name_binding.decl(a)
    assert isinstance(declaration, VarDecl)
    assert name_binding.is_assigned(declaration)


def test_duplicates_in_one_scope_are_errors_in_different_scopes_not() -> None:
    _, diagnostics = checked(
        "float a = 1\n"
        "float a = 2\n"                      # duplicate
        "repeat (1)\n"
        "    float a = 3\n"                  # fine: inner scope
        "void f(float a, float b, int b)\n"  # duplicate parameter
        "    float a = 1\n")                 # fine: body scope
    assert [(d.code, d.span.line) for d in diagnostics] == [
        ("duplicate-variable", 2), ("duplicate-variable", 5)]
    assert "line 1" in diagnostics[0].notes[0]


def test_assignments_collects_every_write_of_a_variable() -> None:
    root, _ = checked("float a = 1\nfloat b = 2\na = 3\nrepeat (2)\n    a = b\n")
    a, b = (n for n in root.walk() if isinstance(n, VarDecl))
    assert len(name_binding.assignments(a)) == 2
    assert name_binding.assignments(b) == []
    assert not name_binding.is_assigned(b)


# ---------------------------------------------------------------- property: an oracle

Op = tuple[str, str]  # ("decl" | "use" | "open" | "close", name)
NAMES = ("a", "b", "c")

ops = st.lists(st.one_of(
    st.tuples(st.just("decl"), st.sampled_from(NAMES)),
    st.tuples(st.just("use"), st.sampled_from(NAMES)),
    st.tuples(st.just("open"), st.just("")),
    st.tuples(st.just("close"), st.just("")),
), max_size=30)


def render(program: list[Op]) -> tuple[str, dict[int, int | None], set[int]]:
    """Program text; for each use line the line of the declaration it must bind to (the
    oracle: a stack of scopes; the nearest earlier declaration, even a duplicate); and the
    lines of duplicate declarations."""
    lines: list[str] = []
    scopes: list[dict[str, int]] = [{}]
    expected: dict[int, int | None] = {}
    duplicates: set[int] = set()
    for kind, name in program:
        indent = "    " * (len(scopes) - 1)
        line = len(lines) + 1
        if kind == "open":
            lines.append(f"{indent}repeat (1)")
            lines.append(f"{indent}    float pad{line} = 0")  # a block is never empty
            scopes.append({f"pad{line}": line + 1})
        elif kind == "close" and len(scopes) > 1:
            scopes.pop()
        elif kind == "decl":
            lines.append(f"{indent}float {name} = 1")
            if name in scopes[-1]:
                duplicates.add(line)
            scopes[-1][name] = line  # a use binds the nearest one, a duplicate too
        elif kind == "use":
            lines.append(f"{indent}left_arm.moveTo(<{name}, 0, 0, 0, 0, 0, 0>)")
            expected[line] = next((s[name] for s in reversed(scopes) if name in s), None)
    return "\n".join(lines) + "\n", expected, duplicates


@settings(max_examples=60, deadline=None)
@given(ops)
def test_binding_agrees_with_a_scope_stack_oracle(program: list[Op]) -> None:
    source, expected, duplicates = render(program)
    result = check_source(source, model("yumi"), "p.rdsl")
    root = result.compilation
    assert root is not None
    found = {u.span.line: line_of(name_binding.decl(u)) for u in root.walk()
             if isinstance(u, VarUse) and u.span is not None}
    assert found == expected
    reported = {d.span.line for d in result.diagnostics if d.code == "duplicate-variable"}
    assert reported == duplicates
    unknown = {d.span.line for d in result.diagnostics if d.code == "unknown-variable"}
    assert unknown == {line for line, target in expected.items() if target is None}


def test_a_component_name_in_an_expression_is_a_component_value() -> None:
    _, diagnostics = checked("left_arm.moveTo(right_arm)\n")
    (d,) = diagnostics
    assert d.code == "no-matching-overload"
    assert d.message == "no 'moveTo' on left_arm takes (right_arm)"


def test_prelude_directions_are_visible_and_shadowed_by_declarations() -> None:
    root, diagnostics = checked("CVector a = [0.4, 0.2, 0.3, 180, 0, 90] + 5 cm * down\n"
                                "float up = 1\nfloat b = up + 1\n")
    assert diagnostics == []
    uses = {u.span.line: u for u in root.walk() if isinstance(u, VarUse) and u.span}
    assert name_binding.decl(uses[1]) is None and name_binding.names_prelude(uses[1])
    assert name_binding.decl(uses[3]) is not None and not name_binding.names_prelude(uses[3])


def test_unknown_names_suggest_directions_and_components() -> None:
    _, diagnostics = checked("CVector a = dwn\nArm o = rigt_arm\nleft_arm is Arm\n")
    assert [d.message for d in diagnostics if d.code == "unknown-variable"] == [
        "unknown variable 'dwn'; did you mean 'down'?",
        "unknown variable 'rigt_arm'; did you mean 'right_arm'?"]
