"""Types (docs/language.md A3, A5): the type of every kind of expression, the expected types of
every context, mismatch messages naming both types, no cascades; a hypothesis oracle for
number arithmetic. (Units, A4: test_units.py.)"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import component_types, components, constants, types, units
from rdsl.api import check_source
from rdsl.ast_spec.rdsl_nodes import Expr, VarDecl
from rdsl.ast_spec.source import Diagnostic
from tests.analysis.helpers import checked
from tests.robot_models import model

PRELUDE = ("CVector a = [0.4, 0.2, 0.25, 180, 0, 90]\n"
           "JVector q = <0, -130, 135, 30, 0, 40, 0>\n"
           "Transformation t = MirrorY\n"
           "int n = 3\n"
           "float f = 1.5\n")
PRELUDE_LINES = PRELUDE.count("\n")


def probe(expression: str, declared: str = "float") -> tuple[Expr, list[Diagnostic]]:
    """The initialiser of `declared probe = expression` after the prelude, and the
    diagnostics of the program (the prelude itself is clean)."""
    root, diagnostics = checked(PRELUDE + f"{declared} probe = {expression}\n")
    declaration = root.program.stmt_list[PRELUDE_LINES]
    assert isinstance(declaration, VarDecl) and declaration.init is not None
    return declaration.init, diagnostics


@pytest.mark.parametrize(("expression", "expected"), [
    ("1", "int"), ("1.5", "float"), (".5", "float"), ("1e-3", "float"), ("2 mm", "float"),
    ("90 deg", "float"), ("n", "int"), ("f", "float"),
    ("1 + 2", "int"), ("n * 2 - 1", "int"), ("1 + 2.0", "float"), ("n * f", "float"),
    ("3 / 2", "float"), ("n / n", "float"), ("-n", "int"), ("-(f)", "float"),
    ("a + a", "CVector"), ("a - [0, 0, 0.1, 0, 0, 0]", "CVector"), ("2 * a", "CVector"),
    ("a * 0.5", "CVector"), ("a / 2", "CVector"), ("-a", "CVector"),
    ("q + q", "JVector"), ("q * 2", "JVector"), ("f * q", "JVector"), ("q / n", "JVector"),
    ("-q", "JVector"), ("<1, 2>", "JVector"),
    ("t", "Transformation"), ("t << t", "Transformation"), ("Scale 2", "Transformation"),
    ("RotateX 30 << RotateY(-30) << RotateZ -30", "Transformation"),
    ("Translate a << MirrorX << MirrorZ", "Transformation"),
    ("length(a)", "float"), ("left_arm.moveTo(a)", "void"), ("left_arm.home()", "void"),
])
def test_type_of_every_kind_of_expression(expression: str, expected: str) -> None:
    init, _ = probe(expression)
    assert types.type_of(init) == expected


@pytest.mark.parametrize(("expression", "message"), [
    ("a + q", "operator '+' cannot be applied to CVector and JVector"),
    ("q - a", "operator '-' cannot be applied to JVector and CVector"),
    ("a * a", "operator '*' cannot be applied to CVector and CVector"),
    ("2 / a", "operator '/' cannot be applied to int and CVector"),
    ("a / q", "operator '/' cannot be applied to CVector and JVector"),
    ("t + 1", "operator '+' cannot be applied to Transformation and int"),
    ("t * 2", "operator '*' cannot be applied to Transformation and int"),
    ("-t", "operator '-' cannot be applied to Transformation"),
    ("t << a", "operator '<<' cannot be applied to Transformation and CVector"),
    ("1 << 2", "operator '<<' cannot be applied to int and int"),
    ("left_arm.home() + 1", "operator '+' cannot be applied to void and int"),
])
def test_operator_mismatches_name_both_types_and_give_error(expression: str,
                                                            message: str) -> None:
    init, diagnostics = probe(expression)
    assert types.type_of(init) == types.ERROR
    assert [(d.code, d.message) for d in diagnostics] == [("type-mismatch", message)]


@pytest.mark.parametrize("expression", [
    "(a + q) * 2 + 1", "-(a + q) << t", "unknown * 2 + a", "nowhere(1) + a",
    "[0.4, 0.2, a + q, 180, 0, 90] * 2",
])
def test_an_error_never_cascades(expression: str) -> None:
    _, diagnostics = probe(expression, "CVector")
    assert len(diagnostics) == 1, diagnostics


@pytest.mark.parametrize(("declared", "expression", "ok"), [
    ("float", "1", True), ("float", "n", True), ("int", "1.0", False), ("int", "3 / 2", False),
    ("CVector", "a", True), ("CVector", "q", False), ("JVector", "q", True),
    ("Transformation", "t", True), ("Transformation", "a", False), ("float", "a", False),
    ("float", "left_arm.home()", False), ("int", "n * n", True),
])
def test_initialiser_context_widens_int_only(declared: str, expression: str, ok: bool) -> None:
    init, diagnostics = probe(expression, declared)
    assert types.expected_types(init) == (declared,)
    if ok:
        assert not diagnostics
    else:
        (d,) = diagnostics
        found = types.type_of(init)
        assert d.code == "type-mismatch"
        assert d.message == (f"the initialiser of {declared} variable 'probe' expects "
                             f"{declared}, found {found}")


@pytest.mark.parametrize(("statement", "message"), [
    ("n = 1.5", "the assignment to int variable 'n' expects int, found float"),
    ("a = q", "the assignment to CVector variable 'a' expects CVector, found JVector"),
    ("repeat (f)\n    left_arm.home()",
     "the count of repeat expects int, found float"),
    ("transform a\n    left_arm.home()",
     "a transformed block expects Transformation, found CVector"),
    ("Transformation x = Translate 3", "Translate expects CVector, found int"),
    ("Transformation x = RotateY a", "RotateY expects a number (int or float), found CVector"),
    ("Transformation x = Scale q", "Scale expects a number (int or float), found JVector"),
    ("CVector x = [0, 0, t, 0, 0, 0]",
     "element 3 of a CVector expects a number (int or float), found Transformation"),
    ("JVector x = <1, a>", "element 2 of a JVector expects a number (int or float), found "
                           "CVector"),
    ("float g()\n    return a",
     "the return value of float function 'g' expects float, found CVector"),
])
def test_every_context_reports_a_mismatch_naming_both(statement: str, message: str) -> None:
    _, diagnostics = checked(PRELUDE + statement + "\n")
    assert [(d.code, d.message) for d in diagnostics] == [("type-mismatch", message)]


@pytest.mark.parametrize("statement", [
    "f = n", "repeat (n * 2)\n    left_arm.home()", "transform t << Scale 2\n    left_arm.home()",
    "Transformation x = Scale n << RotateX f", "float g()\n    return n",
    "repeat\n    left_arm.moveTo(a)",
])
def test_contexts_accept_their_types(statement: str) -> None:
    _, diagnostics = checked(PRELUDE + statement + "\n")
    assert diagnostics == []


def test_call_arguments_are_left_to_overload_resolution() -> None:
    root, diagnostics = checked(PRELUDE + "float g(float x)\n    return x\nfloat y = g(n)\n")
    assert not diagnostics
    call = root.program.stmt_list[PRELUDE_LINES + 1].init
    (argument,) = call.arg_list
    assert types.expected_types(argument) == ("float",)


def test_cvector_needs_six_elements() -> None:
    for elements in ("0.4, 0.2, 0.25, 180, 0", "0.4, 0.2, 0.25, 180, 0, 90, 1"):
        init, diagnostics = probe(f"[{elements}]", "CVector")
        assert types.type_of(init) == "CVector"
        assert [d.code for d in diagnostics] == ["cvector-length"]


def test_void_variables_and_parameters_are_errors() -> None:
    _, diagnostics = checked("void x = 1\nvoid g(void p)\n    left_arm.home()\n")
    assert [(d.code, d.span.line) for d in diagnostics] == [("void-variable", 1),
                                                           ("void-variable", 2)]


# ---------------------------------------------------------------- Translate (A5)


def test_translate_with_angles_is_a_warning() -> None:
    _, diagnostics = checked("Transformation x = Translate [0.1, 0, 0, 0, 0, 10]\n"
                             "Transformation y = Translate [0.1, 0, 0, 0, 0, 0]\n")
    assert [(d.code, d.severity.value, d.span.line) for d in diagnostics] == [
        ("translate-angles", "warning", 1)]


# ---------------------------------------------------------------- property: numbers


def number_expressions() -> st.SearchStrategy[tuple[str, bool]]:
    """(source text, whether it is an int expression) of random arithmetic on literals."""
    leaves = st.one_of(st.integers(0, 50).map(lambda i: (str(i), True)),
                       st.sampled_from(["0.5", "2.25", "1e1"]).map(lambda f: (f, False)))

    def extend(inner: st.SearchStrategy[tuple[str, bool]]) -> st.SearchStrategy[
            tuple[str, bool]]:
        binary = st.tuples(inner, st.sampled_from(["+", "-", "*", "/"]), inner).map(
            lambda t: (f"({t[0][0]} {t[1]} {t[2][0]})",
                       t[0][1] and t[2][1] and t[1] != "/"))
        negated = inner.map(lambda e: (f"-{e[0]}", e[1]))
        return st.one_of(binary, negated)

    return st.recursive(leaves, extend, max_leaves=12)


@settings(max_examples=80, deadline=None)
@given(number_expressions())
def test_number_arithmetic_is_int_exactly_when_all_ints_and_no_division(
        generated: tuple[str, bool]) -> None:
    text, is_int = generated
    init, diagnostics = probe(text)
    assert types.type_of(init) == ("int" if is_int else "float")
    assert all(d.code == "division-by-zero" for d in diagnostics)


@pytest.mark.parametrize(("expression", "message"), [
    ("<1, 2> + <1, 2, 3>", "operator '+' needs JVectors of one length, found 2 and 3 elements"),
    ("q - <1, 2> * 2", "operator '-' needs JVectors of one length, found 7 and 2 elements"),
])
def test_jvector_arithmetic_needs_equal_known_lengths(expression: str, message: str) -> None:
    init, diagnostics = probe(expression, "JVector")
    assert types.type_of(init) == types.ERROR
    assert [(d.code, d.message) for d in diagnostics] == [("jvector-length-mismatch", message)]


def test_jvector_lengths_flow_through_variables_and_arithmetic() -> None:
    init, diagnostics = probe("-(q * 2) / 3 + q", "JVector")
    assert not diagnostics
    assert types.jvector_length(init) == 7
    root, _ = checked("JVector j = <1, 2>\nj = <1, 2, 3>\nJVector k = j + <1, 2>\n")
    (k,) = [n for n in root.walk() if isinstance(n, VarDecl) and n.name == "k"]
    assert k.init is not None and types.jvector_length(k.init.left) is None  # assigned


# ---------------------------------------------------------------- robustness

PROGRAM_DIR = Path(__file__).parent / "programs"
SAMPLE_LINES = [line for path in sorted(PROGRAM_DIR.glob("*.rdsl"))
                for line in path.read_text().splitlines()
                if line.strip() and not line.lstrip().startswith("//")]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(SAMPLE_LINES), min_size=1, max_size=12))
def test_every_expression_attribute_evaluates_on_random_programs(lines: list[str]) -> None:
    """Lowering demands these on every expression, not only where diagnostics look."""
    result = check_source("\n".join(lines) + "\n", model("yumi"), "r.rdsl")
    if result.compilation is None:
        return  # a syntax error: nothing to analyse
    for node in result.compilation.walk():
        if isinstance(node, Expr):
            found = types.type_of(node)
            assert found in {*types.NUMBERS, *types.VECTORS, "Transformation", "void",
                             "bool", "Object", "string", types.ERROR} \
                or component_types.is_jvector(found) \
                or found in components.components(result.compilation)
            types.expected_types(node)
            units.unit_kind(node)
            types.jvector_length(node)
            constants.const_value(node)
