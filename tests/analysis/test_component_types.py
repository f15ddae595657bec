"""Component types, JVector<C> and their conversions (analysis/component_types.py, B2)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import component_types as ct
from rdsl.analysis import components
from tests.analysis.helpers import analysed

CONCRETE = ("left_arm", "right_arm", "left_gripper")
ABSTRACT = ("A", "B", "C", "D")

# `is` edges from a component to an abstract one later in the list: never a cycle
EDGES = st.lists(st.tuples(st.sampled_from(CONCRETE + ABSTRACT[:3]),
                           st.sampled_from(ABSTRACT)), max_size=8).map(
    lambda es: [(a, b) for a, b in es
                if a in CONCRETE or ABSTRACT.index(a) < ABSTRACT.index(b)])


def hierarchy(edges: list[tuple[str, str]]) -> str:
    declared = "".join(f"abstract {a}\n" for a in ABSTRACT)
    return declared + "".join(f"{a} is {b}\n" for a, b in edges)


def test_numbers_widen_and_nothing_converts_to_bool() -> None:
    root = analysed("left_arm is Arm\n")
    assert ct.conversion(root, "Arm", "left_arm") == 0  # evaluates attributes (see the end)
    assert ct.conversion(root, "float", "int") == 1
    assert ct.conversion(root, "int", "float") is None
    assert all(ct.conversion(root, "bool", t) is None
               for t in ("int", "float", "CVector", "JVector", "left_arm"))
    assert ct.conversion(root, "float", "error") == 0


def test_type_names() -> None:
    assert ct.jvector_component("JVector<left_arm>") == "left_arm"
    assert ct.jvector_component("JVector") is None
    assert ct.is_component_type("Arm") and not ct.is_component_type("Object")
    assert not ct.is_component_type("JVector<Arm>") and ct.is_jvector("JVector<Arm>")


# Last in the file: the first attribute evaluation of a process must not run under
# hypothesis, which raises the recursion limit while a test runs (rdsl.aspects.state reads
# the limit once, when the evaluation state is made).
@settings(max_examples=40, deadline=None)
@given(EDGES)
def test_component_conversion_is_inheritance_and_jvector_conversion_runs_backwards(
        edges: list[tuple[str, str]]) -> None:
    root = analysed(hierarchy(edges))
    names = CONCRETE + ABSTRACT
    for a in names:
        assert ct.converts(root, a, a)
        for b in names:
            inherits = components.inherits(root, a, b)
            assert ct.converts(root, b, a) == inherits
            assert ct.converts(root, f"JVector<{a}>", f"JVector<{b}>") == inherits
            assert ct.more_specific(root, (a,), (b,)) == (inherits and a != b)
            for c in names:  # transitive
                if ct.converts(root, b, a) and ct.converts(root, c, b):
                    assert ct.converts(root, c, a)
        assert ct.converts(root, "JVector", f"JVector<{a}>")
        assert ct.converts(root, f"JVector<{a}>", "JVector")
        assert ct.more_specific(root, (f"JVector<{a}>",), ("JVector",))
        assert not ct.converts(root, "CVector", a) and not ct.converts(root, a, "bool")
