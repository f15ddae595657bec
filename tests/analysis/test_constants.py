"""Constant folding (analysis/constants.py): numbers in user units, vectors, Transformations
folded with rdsl.ir.transformation, through never-assigned variables; Scale <= 0 and
division by zero; a hypothesis oracle against Python's own arithmetic."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import constants
from rdsl.ast_spec.rdsl_nodes import Compilation, Expr, VarDecl
from rdsl.ir import transformation as tf
from rdsl.ir.vectors import CVectorValue, JVectorValue
from tests.analysis.helpers import checked


def value_of(source: str, name: str = "probe") -> object:
    """The folded initialiser of the last declaration of `name` in `source`."""
    root, _ = checked(source)
    (*_, declaration) = [n for n in root.walk() if isinstance(n, VarDecl) and n.name == name]
    assert declaration.init is not None
    return constants.const_value(declaration.init)


def init_of(root: Compilation, name: str) -> Expr:
    (declaration,) = [n for n in root.walk() if isinstance(n, VarDecl) and n.name == name]
    assert declaration.init is not None
    return declaration.init


@pytest.mark.parametrize(("text", "expected"), [
    ("42", 42), ("1.5", 1.5), (".5", 0.5), ("1e-3", 0.001), ("25 mm", 0.025),
    ("20 cm", 0.2), ("2 m", 2.0), ("90 deg", 90.0), ("1 rad", 180 / math.pi),
    ("-3", -3), ("7 / 2", 3.5), ("2 * 3 + 1", 7), ("10 - 2.5", 7.5), ("1 m + 5 mm", 1.005),
])
def test_numbers_fold_in_metres_and_degrees(text: str, expected: float) -> None:
    value = value_of(f"float probe = {text}\n")
    assert value == pytest.approx(expected)
    assert type(value) is type(expected)  # int literals and int arithmetic stay ints


def test_int_expressions_stay_ints_and_widen_through_float_variables() -> None:
    root, _ = checked("int i = 2 * 3\nfloat w = i\nfloat probe = w\n")
    assert constants.const_value(init_of(root, "i")) == 6
    assert type(constants.const_value(init_of(root, "i"))) is int
    assert type(constants.const_value(init_of(root, "probe"))) is float


def test_vectors_fold_elementwise_with_units() -> None:
    value = value_of("CVector probe = [400 mm, 20 cm, 0.25, 1 rad, 0, 90] * 2 - "
                     "[0, 0, 0.5, 0, 0, 0]\n")
    assert isinstance(value, CVectorValue)
    assert value.values == pytest.approx((0.8, 0.4, 0.0, 360 / math.pi, 0.0, 180.0))
    joints = value_of("JVector probe = -<0, -130, 30 deg, 10 mm> / 2\n")
    assert isinstance(joints, JVectorValue)
    assert joints.values == pytest.approx((0.0, 65.0, -15.0, -0.005))


def test_jvectors_of_different_lengths_do_not_fold() -> None:
    assert value_of("JVector probe = <1, 2> + <1, 2, 3>\n") is None


def test_transformations_fold_to_the_algebras_values() -> None:
    value = value_of("Transformation f = MirrorX\nTransformation g = RotateY 45\n"
                     "Transformation h = f << g\n"
                     "Transformation probe = h << f << Scale 0.75 << "
                     "Translate [0.1, 0, 0, 0, 0, 0] << RotateZ 1.5 rad << RotateX 10\n")
    expected = (tf.mirror_x() << tf.rotate_y(45) << tf.mirror_x() << tf.scale(0.75)
                << tf.translate((0.1, 0, 0, 0, 0, 0)) << tf.rotate_z(math.degrees(1.5))
                << tf.rotate_x(10))
    assert isinstance(value, tf.Transformation)
    assert value.is_close(expected)
    assert value_of("Transformation probe = MirrorY << MirrorZ\n") == (
        tf.mirror_y() << tf.mirror_z())


@pytest.mark.parametrize("source", [
    "float x = 1\nx = 2\nfloat probe = x\n",                 # assigned somewhere
    "float x = 1\nrepeat (2)\n    x = x + 1\nfloat probe = x\n",
    "float x\nx = 1\nfloat probe = x\n",                     # no initialiser
    "float g(float p)\n    float probe = p\n    return probe\n",  # a parameter
    "float probe = length([0.4, 0.2, 0.25, 180, 0, 90])\n",  # a call
    "float probe = nowhere + 1\n",                           # an error
    "Transformation probe = Scale 0\n",                      # a bad Scale
    "float probe = 1 / (2 - 2)\n",                           # division by zero
    "float probe = 1e308 * 10\n",                            # not finite
])
def test_unknown_values_are_none(source: str) -> None:
    assert value_of(source) is None


def test_a_never_assigned_variable_folds_through_uses_and_functions() -> None:
    root, _ = checked("CVector a = [0.4, 0.2, 0.25, 180, 0, 90]\n"
                      "CVector b = a + a\n"
                      "float g()\n    float probe = b * 0\n    return 1\n")
    value = constants.const_value(init_of(root, "probe"))
    assert value == CVectorValue((0.0,) * 6)


@pytest.mark.parametrize(("source", "line", "message"), [
    ("Transformation s = Scale 0\n", 1, "Scale needs a factor greater than 0, found 0"),
    ("Transformation s = Scale -2\n", 1, "Scale needs a factor greater than 0, found -2"),
    ("float k = 1 - 1\nTransformation s = Scale (k * 5)\n", 2,
     "Scale needs a factor greater than 0, found 0"),
])
def test_a_known_non_positive_scale_is_an_error(source: str, line: int, message: str) -> None:
    _, diagnostics = checked(source)
    assert [(d.code, d.span.line, d.message) for d in diagnostics] == [
        ("scale-not-positive", line, message)]


def test_division_by_a_known_zero_is_an_error_an_unknown_divisor_is_not() -> None:
    _, diagnostics = checked("float z = 0\nfloat a = 1 / z\nCVector v = "
                             "[1, 1, 1, 0, 0, 0] / (z * 2)\nfloat m = 0\nm = 1\n"
                             "float b = 1 / m\n")
    assert [(d.code, d.span.line) for d in diagnostics] == [("division-by-zero", 2),
                                                           ("division-by-zero", 3)]


# ---------------------------------------------------------------- property: an oracle


def expressions() -> st.SearchStrategy[tuple[str, float | None]]:
    """(source, its value by Python arithmetic; None after a division by zero)."""
    leaves = st.integers(0, 20).map(lambda i: (str(i), float(i)))

    def combine(t: tuple[tuple[str, float | None], str, tuple[str, float | None]]) -> tuple[
            str, float | None]:
        (left, lv), op, (right, rv) = t
        value: float | None = None
        if lv is not None and rv is not None:
            if op == "+":
                value = lv + rv
            elif op == "-":
                value = lv - rv
            elif op == "*":
                value = lv * rv
            elif rv != 0:
                value = lv / rv
        return f"({left} {op} {right})", value

    def extend(inner: st.SearchStrategy[tuple[str, float | None]]) -> st.SearchStrategy[
            tuple[str, float | None]]:
        return st.tuples(inner, st.sampled_from("+-*/"), inner).map(combine)

    return st.recursive(leaves, extend, max_leaves=10)


@settings(max_examples=80, deadline=None)
@given(expressions())
def test_folding_agrees_with_python_arithmetic(generated: tuple[str, float | None]) -> None:
    text, expected = generated
    value = value_of(f"float probe = {text}\n")
    if expected is None:
        assert value is None
    else:
        assert value == pytest.approx(expected, rel=1e-9, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["RotateX", "RotateY", "RotateZ", "Scale"]),
                          st.integers(1, 359)), min_size=1, max_size=5))
def test_composed_literals_fold_like_the_algebra(parts: list[tuple[str, int]]) -> None:
    text = " << ".join(f"{kind} {amount}" for kind, amount in parts)
    value = value_of(f"Transformation probe = {text}\n")
    expected = tf.identity()
    for kind, amount in parts:
        expected = expected << tf.construct(kind, float(amount))
    assert isinstance(value, tf.Transformation) and value.is_close(expected)


def test_a_known_negative_repeat_count_is_an_error() -> None:
    _, diagnostics = checked("int k = 2\nrepeat (k - 3)\n    left_arm.home()\n"
                             "repeat (k - 2)\n    left_arm.home()\n")
    assert [(d.code, d.span.line, d.message) for d in diagnostics] == [
        ("negative-repeat-count", 2, "repeat runs its block n >= 0 times, found n = -1")]


@pytest.mark.parametrize("source", [
    f"float probe = {10 ** 400} * 1.5\n",
    f"float probe = {10 ** 400} / 3\n",
    f"float probe = {'9' * 5000}\n",                    # beyond Python's int-parsing limit
    "int probe = 3037000499 * 3037000499 * 3037000499\n",
    f"CVector probe = [{10 ** 400}, 0, 0, 0, 0, 0]\n",
    f"Transformation probe = Scale {10 ** 400} << RotateX {10 ** 400}\n",
    "Transformation probe = Scale 1e300 << Scale 1e300\n",          # the scale overflows
    "Transformation probe = Scale 1e300 << Translate [1e300, 0, 0, 0, 0, 0]\n",
])
def test_huge_numbers_are_left_to_the_run_time_without_raising(source: str) -> None:
    assert value_of(source) is None


def test_ints_up_to_the_limit_fold() -> None:
    assert value_of(f"int probe = {constants.INT_LIMIT}\n") == constants.INT_LIMIT
    assert value_of(f"int probe = -{constants.INT_LIMIT} - 1\n") is None


# --- Part B (B2): bools, comparisons, logic, fields, Pose, directions, components ---------


@pytest.mark.parametrize(("expr", "expected"), [
    ("true", True), ("!true", False), ("1 < 2", True), ("2 <= 2.0", True), ("3 > 4", False),
    ("1 == 1.0", True), ("true != false", True), ("true && false", False),
    ("false || !false", True), ("left_arm == left_arm", True),
    ("left_arm != right_arm", True)])
def test_bools_fold(expr: str, expected: bool) -> None:
    assert value_of(f"bool probe = {expr}\n") is expected


def test_logic_folds_where_the_left_operand_decides_as_the_run_time_short_circuits() -> None:
    assert value_of("bool probe = false && left_arm.contact()\n") is False
    assert value_of("bool probe = true || left_arm.contact()\n") is True
    assert value_of("bool probe = true && left_arm.contact()\n") is None


def test_fields_pose_and_directions_fold() -> None:
    assert value_of("float probe = [0.1, 0.2, 0.3, 10, 20, 30].pitch\n") == 20.0
    assert value_of("CVector probe = 5 cm * down + left\n") == CVectorValue(
        (0.0, 1.0, -0.05, 0.0, 0.0, 0.0))
    assert value_of("CVector up = [1, 1, 1, 0, 0, 0]\nCVector probe = up\n") == CVectorValue(
        (1.0, 1.0, 1.0, 0.0, 0.0, 0.0))
    pose = value_of("Transformation probe = Pose [0.1, 0, 0, 0, 0, 90]\n")
    assert isinstance(pose, tf.Transformation)
    moved = tf.apply_cvector(pose, CVectorValue((0.1, 0.0, 0.0, 0.0, 0.0, 0.0)))
    assert moved.values == pytest.approx((0.1, 0.1, 0.0, 0.0, 0.0, 90.0), abs=1e-12)


@settings(max_examples=80, deadline=None)
@given(st.integers(-5, 5), st.floats(-5, 5, allow_nan=False).map(lambda x: round(x, 3)),
       st.sampled_from(["<", "<=", ">", ">=", "==", "!="]))
def test_comparisons_fold_like_python(a: int, b: float, op: str) -> None:
    expected = {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "==": a == b,
                "!=": a != b}[op]
    assert value_of(f"bool probe = {a} {op} {b!r}\n") is expected
