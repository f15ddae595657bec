"""Components and the `is` graph (analysis/components.py, docs/language.md A6)."""

from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import components
from rdsl.ast_spec.rdsl_nodes import CompUse
from tests.analysis.helpers import analysed, reported
from tests.robot_models import model as robot

# ---------------------------------------------------------------- which components exist


def test_concrete_components_are_the_srdf_groups_in_srdf_order() -> None:
    for name in ("yumi", "panda"):
        root = analysed("", name)
        found = components.components(root)
        assert list(found) == list(robot(name).groups)
        assert all(c.is_concrete and c.group is robot(name).groups[c.name]
                   for c in found.values())


def test_abstract_components_are_implied_by_is_and_function_receivers_in_order() -> None:
    root = analysed(
        "void Gripper.grab()\n"
        "    Gripper.close()\n"
        "left_arm is Arm\n"
        "Arm is Limb\n"
        "left_gripper is Gripper\n"
    )
    found = components.components(root)
    abstract = [c for c in found.values() if not c.is_concrete]
    assert [c.name for c in abstract] == ["Gripper", "Arm", "Limb"]
    assert all(c.group is None for c in abstract)
    assert [c.span.line for c in abstract if c.span is not None] == [1, 3, 4]


def test_call_receivers_and_sync_members_do_not_imply_components() -> None:
    root = analysed("lft_arm.home()\nsync [left_arm rigth_arm]\n")
    assert "lft_arm" not in components.components(root)
    unknown = reported(root, "unknown-component")
    assert [(d.span.line, d.span.col, d.message) for d in unknown] == [
        (1, 1, "unknown component 'lft_arm'; did you mean 'left_arm'?"),
        (2, 16, "unknown component 'rigth_arm'; did you mean 'right_arm'?"),
    ]


def test_an_unknown_component_far_from_every_name_lists_the_components() -> None:
    root = analysed("zzzz.home()\n")
    (d,) = reported(root, "unknown-component")
    assert d.message == "unknown component 'zzzz'"
    assert any("left_arm, right_arm, left_gripper, right_gripper, both_arms" in n
               for n in d.notes)


def test_component_of_binds_every_kind_of_use() -> None:
    root = analysed("left_arm is Arm\nvoid Arm.f()\n    Arm.home()\nleft_arm.f()\n")
    uses = [n for n in root.program.walk() if isinstance(n, CompUse)]
    bound = [(u.name, c.is_concrete if (c := components.component_of(u)) else None)
             for u in uses]
    assert bound == [("left_arm", True), ("Arm", False), ("Arm", False), ("Arm", False),
                     ("left_arm", True)]


# ---------------------------------------------------------------- the is graph


def test_a_concrete_super_is_an_error_and_adds_no_edge() -> None:
    root = analysed("Arm is left_arm\n")
    (d,) = reported(root, "is-concrete-super")
    assert (d.span.line, d.span.col) == (1, 8)
    assert "'left_arm' is a concrete component" in d.message
    assert not components.is_graph(root).has_edge("Arm", "left_arm")
    assert not reported(root, "abstract-without-members")  # a consequence: not reported


def test_parents_are_in_the_order_of_the_is_statements() -> None:
    root = analysed("left_arm is Tool\nleft_arm is Arm\nleft_arm is Tool\nArm is Limb\n")
    assert components.parents_in_order(root, "left_arm") == ("Tool", "Arm")
    assert components.parents_in_order(root, "Arm") == ("Limb",)
    assert components.parents_in_order(root, "Limb") == ()
    assert components.parents_in_order(root, "nothing") == ()


def test_inheritance_is_transitive() -> None:
    root = analysed("left_arm is Arm\nright_arm is Arm\nArm is Limb\nleft_gripper is Limb\n")
    assert components.supers(root, "left_arm") == {"Arm", "Limb"}
    assert components.inherits(root, "left_arm", "Limb")
    assert components.inherits(root, "Arm", "Arm")
    assert not components.inherits(root, "Limb", "Arm")
    assert components.concrete_members(root, "Limb") == ("left_arm", "right_arm",
                                                         "left_gripper")
    assert components.concrete_members(root, "Arm") == ("left_arm", "right_arm")
    assert components.concrete_members(root, "left_arm") == ("left_arm",)


def test_the_dispatch_walk_is_depth_first_in_is_order() -> None:
    # rule 1 before rule 2: B's whole branch (B, D) comes before C
    root = analysed("left_arm is B\nleft_arm is C\nB is D\nC is D\n")
    assert components.is_walk(root, "left_arm") == ("left_arm", "B", "D", "C")
    assert components.is_path(root, "left_arm", "D") == ("left_arm", "B", "D")
    assert components.is_path(root, "left_arm", "C") == ("left_arm", "C")
    assert components.is_path(root, "B", "C") == ()


def test_a_cycle_is_shown_as_its_path_at_the_statement_closing_it() -> None:
    root = analysed("left_arm is Arm\nArm is Limb\nLimb is Arm\n")
    (d,) = reported(root, "is-cycle")
    assert d.message == "inheritance cycle: Arm is Limb is Arm"
    assert d.span.line == 3
    assert components.is_walk(root, "left_arm") == ("left_arm", "Arm", "Limb")
    assert "Arm" in components.supers(root, "Arm")


def test_a_self_cycle_and_a_longer_cycle() -> None:
    root = analysed("left_arm is A\nA is A\nB is C\nC is D\nD is B\nright_arm is B\n")
    found = sorted((d.span.line, d.message) for d in reported(root, "is-cycle"))
    assert found == [(2, "inheritance cycle: A is A"),
                     (5, "inheritance cycle: B is C is D is B")]


def test_an_abstract_component_without_members_is_a_warning_with_a_suggestion() -> None:
    root = analysed("left_arm is Arm\nvoid Amr.reach()\n    Amr.home()\n")
    (d,) = reported(root, "abstract-without-members")
    assert d.severity.value == "warning"
    assert (d.span.line, d.span.col) == (2, 6)
    assert d.message == ("abstract component 'Amr' has no concrete members, so its "
                         "functions never run; did you mean 'Arm'?")


def test_members_through_several_levels_count() -> None:
    root = analysed("Arm is Limb\nleft_arm is Arm\n")
    assert not reported(root, "abstract-without-members")


# ---------------------------------------------------------------- properties

NAMES = ("left_arm", "right_arm", "A", "B", "C", "D")


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(NAMES), st.sampled_from(NAMES[2:])), max_size=8))
def test_the_is_graph_agrees_with_networkx_on_any_program(
        edges: list[tuple[str, str]]) -> None:
    source = "".join(f"{a} is {b}\n" for a, b in edges)
    root = analysed(source)
    expected = nx.DiGraph(edges)
    assert set(components.is_graph(root).edges) == set(expected.edges)
    has_cycle = not nx.is_directed_acyclic_graph(expected) if edges else False
    assert bool(reported(root, "is-cycle")) == has_cycle
    for name in {a for a, _ in edges}:
        walk = components.is_walk(root, name)
        assert walk[0] == name
        assert len(set(walk)) == len(walk)
        assert set(walk) - {name} == set(nx.descendants(expected, name)) - {name}
        for other in walk[1:]:
            path = components.is_path(root, name, other)
            assert path[0] == name and path[-1] == other
            assert all(expected.has_edge(u, v) for u, v in zip(path, path[1:], strict=False))


@settings(max_examples=80, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(NAMES), st.sampled_from(NAMES[2:])), max_size=10))
def test_inheritance_answers_agree_with_networkx(edges: list[tuple[str, str]]) -> None:
    """`supers`, `concrete_members` and the cycle test work on plain data
    (`components.inheritance`); networkx's algorithms on the same graph are the oracle."""
    root = analysed("".join(f"{a} is {b}\n" for a, b in edges))
    graph = components.is_graph(root)
    assert set(graph.edges) == {(a, b) for a, b in edges if b in NAMES[2:]}
    for name in graph.nodes:
        on_cycle = any(graph.has_edge(p, name) for p in nx.descendants(graph, name)) \
            or graph.has_edge(name, name)
        expected = set(nx.descendants(graph, name)) | ({name} if on_cycle else set())
        assert components.supers(root, name) == expected
        below = nx.ancestors(graph, name) | {name}
        known = components.components(root)
        assert set(components.concrete_members(root, name)) == {
            n for n in below if known[n].is_concrete}
    assert components._has_cycle(components.inheritance(root)) == (
        not nx.is_directed_acyclic_graph(graph))
