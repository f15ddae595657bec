"""Object variables (analysis/objects.py, docs/language.md B2, B5): top level, built by a
constructor with constant arguments and positive sizes, never assigned.

Read on the analysed tree (the problems of these codes) until `rdsl check` analyses Part B
programs (analysis/part_b_pending.py)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis.diagnostics import problems
from tests.analysis.helpers import analysed

CODES = {"object-not-top-level", "object-not-constructed", "object-argument-not-constant",
         "object-size-not-positive", "object-assigned", "object-constructor-misplaced"}
POSE = "[0.4, 0.2, 0.05, 0, 0, 0]"


def codes_at(source: str) -> list[tuple[int, str]]:
    root = analysed(source)
    return sorted((d.span.line, d.code) for d in problems(root) if d.code in CODES)


@pytest.mark.parametrize("declaration", [
    f"Object a = box({POSE}, 0.03, 0.03, 0.03)",
    f"Object a = fixedBox({POSE}, 80 cm, 1.2, 2 cm)",
    f"Object a = cylinder({POSE}, 33 mm, 0.12)",
    f"Object a = fixedCylinder({POSE} + [0, 0, 0.1, 0, 0, 0], 0.02, 0.2)",
])
def test_constructed_objects_at_top_level_are_accepted(declaration: str) -> None:
    assert codes_at(declaration + "\n") == []


def test_an_object_needs_a_constructor() -> None:
    source = f"Object a = box({POSE}, 0.03, 0.03, 0.03)\nObject b\nObject c = a\n"
    assert codes_at(source) == [(2, "object-not-constructed"), (3, "object-not-constructed")]


def test_arguments_are_constants() -> None:
    source = (f"float s = 0.03\nfloat t = 0.03\nt = 0.04\n"
              f"Object a = box({POSE}, s, t, s * 2)\n"
              "Object b = cylinder(left_arm.getPosition(), s, s)\n")
    root = analysed(source)
    found = [(d.span.line, d.message) for d in problems(root)
             if d.code == "object-argument-not-constant"]
    assert found == [(4, "the sy of box for 'a' is not a constant"),
                     (5, "the pose of cylinder for 'b' is not a constant")]


@settings(max_examples=40, deadline=None)
@given(st.integers(-3, 3), st.sampled_from(["", " mm", " cm"]),
       st.sampled_from(["box", "fixedBox", "cylinder", "fixedCylinder"]))
def test_a_size_is_reported_exactly_when_it_is_not_positive(size: int, unit: str,
                                                            constructor: str) -> None:
    count = 3 if constructor.endswith("Box") or constructor == "box" else 2
    sizes = ", ".join([f"{size}{unit}"] + ["0.05"] * (count - 1))
    found = codes_at(f"Object a = {constructor}({POSE}, {sizes})\n")
    assert found == ([] if size > 0 else [(1, "object-size-not-positive")])


def test_objects_are_declared_at_top_level_and_never_assigned() -> None:
    source = (f"Object a = box({POSE}, 0.03, 0.03, 0.03)\n"
              f"Object b = box({POSE}, 0.03, 0.03, 0.03)\n"
              "a = b\n"
              "void f(Object o)\n"
              f"    Object local = box({POSE}, 0.03, 0.03, 0.03)\n"
              "repeat (2)\n"
              f"    Object again = box({POSE}, 0.03, 0.03, 0.03)\n")
    assert codes_at(source) == [(3, "object-assigned"), (5, "object-not-top-level"),
                                (7, "object-not-top-level")]


def test_a_constructor_outside_an_object_declaration_is_misplaced() -> None:
    source = (f"CVector p = locate(box({POSE}, 0.03, 0.03, 0.03))\n"
              f"CVector q = locate(cylinder({POSE}, 0.03, 0.03))\n")
    assert codes_at(source) == [(1, "object-constructor-misplaced"),
                                (2, "object-constructor-misplaced")]
