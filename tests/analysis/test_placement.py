"""Statement placement (docs/language.md A7, thesis 3.2.1): declarations and `is` at top level
only; `return` only last in a non-void function, which must end with one."""

from __future__ import annotations

import pytest

from rdsl.analysis import placement, predefined
from rdsl.ast_spec.rdsl_nodes import FuncDecl, IsStmt, VarUse
from tests.analysis.helpers import checked

A = "CVector a = [0.4, 0.2, 0.25, 180, 0, 90]\n"


def found(source: str) -> list[tuple[str, int]]:
    return [(d.code, d.span.line) for d in checked(source)[1]]


def test_enclosing_function_is_the_declaration_around_a_node() -> None:
    root, diagnostics = checked(A + "float f(float p)\n    repeat (2)\n        float q = p\n"
                                "    return p\nfloat top = 1\n")
    assert not diagnostics
    (use_in_repeat, use_in_return) = [n for n in root.walk() if isinstance(n, VarUse)]
    (func,) = [n for n in root.walk() if isinstance(n, FuncDecl)]
    assert placement.enclosing_function(use_in_repeat) is func
    assert placement.enclosing_function(use_in_return) is func
    top = root.program.stmt_list[2]
    assert placement.enclosing_function(top) is None
    assert placement.is_top_level(top) and placement.is_top_level(func)


@pytest.mark.parametrize("block", ["repeat (2)", "repeat", "MirrorY", "transform RotateZ 90"])
def test_functions_and_is_are_rejected_inside_every_kind_of_block(block: str) -> None:
    source = A + f"{block}\n    void g()\n        left_arm.moveTo(a)\n    left_arm is Arm\n"
    assert found(source) == [("function-not-top-level", 3), ("is-not-top-level", 5)]


def test_functions_and_is_at_top_level_are_accepted() -> None:
    root, diagnostics = checked(A + "left_arm is Arm\nvoid Arm.g()\n    Arm.moveTo(a)\n"
                                "left_arm.g()\n")
    assert not diagnostics
    assert all(placement.is_top_level(s) for s in root.walk() if isinstance(s, IsStmt))


@pytest.mark.parametrize(("source", "expected"), [
    ("return 1\n", [("misplaced-return", 1)]),
    ("repeat (1)\n    return 1\n", [("misplaced-return", 2)]),
    ("void f()\n    return 1\n", [("return-in-void", 2)]),
    ("float f()\n    return 1\n    left_arm.home()\n",
     [("missing-return", 1), ("misplaced-return", 2)]),
    ("float f()\n    repeat (1)\n        return 1\n    return 2\n", [("misplaced-return", 3)]),
    ("float f()\n    MirrorX\n        return 1\n", [("missing-return", 1),
                                                    ("misplaced-return", 3)]),
    ("CVector f()\n    left_arm.home()\n", [("missing-return", 1)]),
    ("float f()\n    return 1\n", []),
    ("void f()\n    left_arm.home()\n", []),
])
def test_return_rules(source: str, expected: list[tuple[str, int]]) -> None:
    assert found(source) == expected


def test_messages_name_the_function() -> None:
    _, diagnostics = checked("void noisy()\n    return 1\nint quiet()\n    left_arm.home()\n")
    assert [d.message for d in diagnostics] == [
        "void function 'noisy' returns a value",
        "int function 'quiet' does not end with a return statement",
    ]


def test_predefined_functions_have_empty_bodies_and_need_no_return() -> None:
    root, diagnostics = checked("float l = length([0.4, 0.2, 0.25, 180, 0, 90])\n")
    assert not diagnostics
    functions = list(predefined.predefined(root))
    non_void = [f for f in functions if not placement.is_void(f)]
    assert non_void, "length(CVector) is a float function"
    assert all(len(f.body.stmt_list) == 0 for f in non_void)
    assert all(placement.enclosing_function(f.body) is f for f in functions)


def test_predefined_functions_are_not_nested_declarations() -> None:
    root, _ = checked("left_arm.home()\n")
    functions = list(predefined.predefined(root))
    assert functions and not any(placement._nested(f) for f in functions)
    assert not any(placement._missing_return(f) for f in functions)
