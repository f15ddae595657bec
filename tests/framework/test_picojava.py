"""PicoJava, the second language built with the framework: name and type analysis.

Checked against hand-worked programs and, on generated programs, against the framework-free
oracle of the benchmark (bench/picojava_tree.py), so the figures the benchmark prints are
for a correct analysis.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from examples.picojava import (
    DescriptionError,
    build_tree,
    decl,
    errors,
    id_uses,
    is_subtype_of,
    nodes,
    superclass_decl,
    type_errors,
    type_of,
)
from examples.picojava.name_analysis import has_cycle_on_superclass_chain
from rdsl.ast_spec.codegen import check_generated

REPO = Path(__file__).resolve().parents[2]
PICOJAVA = REPO / "examples" / "picojava"


def _bench_tree_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("picojava_tree_for_tests",
                                                  REPO / "bench" / "picojava_tree.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def uses_named(program: nodes.Program, name: str) -> list[nodes.IdUse]:
    return [u for u in id_uses(program) if u.name == name]


def decl_named(program: nodes.Program, name: str) -> list[nodes.Decl]:
    return [d for d in program.walk() if isinstance(d, nodes.Decl) and d.name == name]


SAMPLE: list[Any] = ["Program", [
    ["VarDecl", "early", ["Use", "A"]],          # A is declared later: unknown here
    ["ClassDecl", "A", None, [
        ["VarDecl", "x", ["Use", "boolean"]],
    ]],
    ["ClassDecl", "B", "A", [
        ["VarDecl", "y", ["Use", "boolean"]],
        ["VarDecl", "other", ["Use", "A"]],
        ["AssignStmt", ["Use", "x"], ["Use", "y"]],            # x inherited from A
        ["AssignStmt", ["Dot", ["Use", "other"], "x"], ["Use", "z"]],
        ["WhileStmt", ["Use", "y"], ["AssignStmt", ["Use", "y"], ["BooleanLiteral", "true"]]],
    ]],
    ["ClassDecl", "C", None, [["VarDecl", "inner", ["Use", "B"]]]],
    ["VarDecl", "c", ["Use", "C"]],
    ["AssignStmt", ["Dot", ["Dot", ["Use", "c"], "inner"], "x"], ["Dot", ["Use", "c"], "nothing"]],
]]


def test_checked_in_nodes_are_generated_from_the_grammar() -> None:
    assert check_generated(PICOJAVA / "picojava.ast", PICOJAVA / "nodes.py")


def test_uses_resolve_through_blocks_classes_superclasses_and_dots() -> None:
    program = build_tree(SAMPLE)
    a_class, b_class, c_class = (decl_named(program, n)[0] for n in "ABC")
    x_field, = decl_named(program, "x")
    inner_field, = decl_named(program, "inner")
    early, superclass_use, other_type = uses_named(program, "A")
    assert decl(early) is None                       # declare before use
    assert decl(superclass_use) is a_class and decl(other_type) is a_class
    assert superclass_decl(b_class) is a_class and superclass_decl(a_class) is None
    assert isinstance(b_class, nodes.ClassDecl) and isinstance(c_class, nodes.ClassDecl)
    xs = uses_named(program, "x")
    assert len(xs) == 3 and all(decl(u) is x_field for u in xs)  # inherited and dotted
    assert [decl(u) for u in uses_named(program, "inner")] == [inner_field]
    boolean = decl(uses_named(program, "boolean")[0])
    assert isinstance(boolean, nodes.PrimitiveDecl) and boolean.parent is not None
    assert boolean.root() is program                 # the NTA hangs under the program
    assert all(decl(u) is boolean for u in uses_named(program, "boolean"))
    assert not has_cycle_on_superclass_chain(b_class)


def test_unknown_names_are_collected_in_tree_order() -> None:
    program = build_tree(SAMPLE)
    messages = [d.message for d in errors(program)]
    assert messages == ["cannot find symbol A", "cannot find symbol z",
                        "cannot find symbol nothing"]
    assert all(d.code == "unknown-name" and d.severity.value == "error" for d in errors(program))
    assert errors(program) is errors(program)        # memoised


def test_dotted_member_of_a_boolean_is_unknown() -> None:
    program = build_tree(["Program", [["VarDecl", "f", ["Use", "boolean"]],
                                      ["AssignStmt", ["Dot", ["Use", "f"], "x"], ["Use", "f"]]]])
    assert [d.message for d in errors(program)] == ["cannot find symbol x"]


def test_types_of_uses_and_type_errors() -> None:
    program = build_tree(["Program", [
        ["ClassDecl", "A", None, []],
        ["ClassDecl", "B", "A", []],
        ["VarDecl", "a", ["Use", "A"]],
        ["VarDecl", "b", ["Use", "B"]],
        ["VarDecl", "f", ["Use", "boolean"]],
        ["AssignStmt", ["Use", "a"], ["Use", "b"]],                 # fine: B <: A
        ["AssignStmt", ["Use", "b"], ["Use", "a"]],                 # A is not a B
        ["AssignStmt", ["Use", "f"], ["BooleanLiteral", "true"]],
        ["WhileStmt", ["Use", "a"], ["AssignStmt", ["Use", "f"], ["Use", "f"]]],
    ]])
    a_class, b_class = decl_named(program, "A")[0], decl_named(program, "B")[0]
    a_use, b_use = uses_named(program, "a")[0], uses_named(program, "b")[0]
    assert type_of(a_use) is a_class and type_of(b_use) is b_class
    messages = [d.message for d in type_errors(program)]
    assert messages == ["cannot assign a A to a B", "a while condition must be boolean, not A"]
    assert errors(program) == []
    assert is_subtype_of(b_class, a_class) and not is_subtype_of(a_class, b_class)
    boolean = decl(uses_named(program, "boolean")[0])
    assert isinstance(boolean, nodes.PrimitiveDecl)
    assert is_subtype_of(boolean, boolean) and not is_subtype_of(b_class, boolean)


@pytest.mark.parametrize("seed", [1, 7, 2026])
def test_generated_programs_agree_with_the_benchmark_oracle(seed: int) -> None:
    bench = _bench_tree_module()
    spec = bench.generate(min_uses=1500, seed=seed, classes_per_group=8)
    expected = bench.resolve(spec)
    program = build_tree(spec)
    uses = id_uses(program)
    resolved = sum(1 for u in uses if decl(u) is not None)
    assert (len(uses), resolved, len(errors(program))) == (
        expected.uses, expected.resolved, expected.errors)


names = st.sampled_from(["a", "b", "c", "boolean"])


@st.composite
def programs(draw: st.DrawFn, depth: int = 0) -> list[Any]:
    stmts: list[Any] = []
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(["var", "assign", "class"] if depth < 2 else ["var", "assign"]))
        if kind == "var":
            stmts.append(["VarDecl", draw(names), ["Use", draw(names)]])
        elif kind == "assign":
            stmts.append(["AssignStmt", ["Use", draw(names)], ["Use", draw(names)]])
        else:
            body = draw(programs(depth + 1))[1]
            stmts.append(["ClassDecl", draw(names), draw(st.none() | names), body])
    return ["Program", stmts]


@settings(max_examples=60, deadline=None)
@given(programs())
def test_random_programs_agree_with_the_oracle(spec: list[Any]) -> None:
    bench = _bench_tree_module()
    expected = bench.resolve(spec)
    program = build_tree(spec)
    uses = id_uses(program)
    assert (len(uses), sum(1 for u in uses if decl(u) is not None)) == (
        expected.uses, expected.resolved)


@pytest.mark.parametrize("bad, where", [
    (["Program"], "program"),
    (["Program", [["VarDecl", "x"]]], "program[0]"),
    (["Program", [["AssignStmt", ["Use", 3], ["Use", "y"]]]], "program[0].variable"),
    (["Program", [["ClassDecl", "A", None, [["Oops"]]]]], "program[0].body[0]"),
])
def test_a_malformed_description_names_the_bad_part(bad: list[Any], where: str) -> None:
    with pytest.raises(DescriptionError) as caught:
        build_tree(bad)
    assert str(caught.value).startswith(where + ":")


def test_importable_with_examples_on_sys_path() -> None:
    code = ("import picojava; p = picojava.build_tree(['Program', [['VarDecl', 'v', "
            "['Use', 'nope']]]]); print(len(picojava.errors(p)))")
    result = subprocess.run([sys.executable, "-c", code], cwd=REPO / "examples",
                            capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "1"
