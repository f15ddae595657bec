"""Signatures, availability, overloads and dispatch (analysis/function_lookup.py, A6, A7)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import components, language
from rdsl.analysis import function_lookup as lookup
from rdsl.ast_spec.rdsl_nodes import Call, Compilation, FuncDecl, PredefinedFunc
from rdsl.ast_spec.source import Diagnostic
from tests.analysis.helpers import analysed


def diagnostics(root: Compilation) -> list[tuple[int, str, str]]:
    return [(d.span.line, d.code, d.message) for d in language.diagnostics(root)]


def codes(root: Compilation) -> list[str]:
    return [d.code for d in language.diagnostics(root)]


def calls(root: Compilation) -> list[Call]:
    return [n for n in root.program.walk() if isinstance(n, Call)]


def declaration(root: Compilation, receiver: str | None, name: str) -> FuncDecl:
    return next(n for n in root.program.walk() if isinstance(n, FuncDecl)
                and n.name == name and (n.receiver.name if n.receiver else None) == receiver)


def where(decl: FuncDecl | None) -> str | None:
    """`Arm.f` for a declaration (for readable assertions)."""
    if decl is None:
        return None
    receiver = f"{decl.receiver.name}." if decl.receiver is not None else ""
    return f"{receiver}{decl.name}"


def only(root: Compilation, code: str) -> Diagnostic:
    (found,) = [d for d in language.diagnostics(root) if d.code == code]
    return found


# ---------------------------------------------------------------- signatures


def test_a_signature_is_receiver_name_and_parameter_types() -> None:
    root = analysed("void Arm.reach(CVector at, float speed)\n    Arm.home()\n"
                    "left_arm is Arm\n")
    f = declaration(root, "Arm", "reach")
    assert lookup.signature(f) == ("Arm", "reach", ("CVector", "float"))
    assert lookup.signature_text(lookup.signature(f)) == "Arm.reach(CVector, float)"


def test_the_same_signature_twice_is_an_error_at_the_second() -> None:
    root = analysed("void wave()\n    left_arm.home()\nvoid wave()\n    left_arm.ready()\n"
                    "wave()\n")
    d = only(root, "duplicate-function")
    assert (d.span.line, d.message) == (3, "'wave()' is already declared (line 1)")
    assert where(lookup.resolve(calls(root)[-1])) == "wave"
    assert lookup.resolve(calls(root)[-1]) is declaration(root, None, "wave")


def test_redeclaring_a_predefined_signature_is_an_error() -> None:
    root = analysed("float length(CVector v)\n    return 1.0\n"
                    "void left_arm.moveTo(JVector j)\n    left_arm.home()\n"
                    "void left_gripper.open()\n    left_gripper.close()\n")
    found = [(d.span.line, d.message) for d in language.diagnostics(root)
             if d.code == "redeclared-predefined"]
    assert found == [
        (1, "'length(CVector)' is a predefined function and cannot be declared again"),
        (3, "'left_arm.moveTo(JVector)' is a predefined function and cannot be declared "
            "again"),
        (5, "'left_gripper.open()' is a predefined function and cannot be declared again"),
    ]


def test_new_signatures_next_to_predefined_ones_are_fine() -> None:
    root = analysed("float length(JVector v)\n    return 1.0\n"
                    "void left_arm.open()\n    left_arm.home()\n"
                    "void both_arms.moveTo(CVector p)\n    left_arm.moveTo(p)\n"
                    "float a = length(<1 2 3>)\nleft_arm.open()\n"
                    "both_arms.moveTo([0.3, 0, 0.2, 0, 0, 0])\n")
    assert codes(root) == []
    assert [where(lookup.resolve(c)) for c in calls(root)] == [
        "left_arm.home", "left_arm.moveTo", "length", "left_arm.open", "both_arms.moveTo"]
    assert not isinstance(lookup.resolve(calls(root)[2]), PredefinedFunc)


# ---------------------------------------------------------------- overloads


def test_overloads_by_parameter_types_and_int_widening() -> None:
    root = analysed(
        "void left_arm.go(float f)\n    left_arm.home()\n"
        "void left_arm.go(int i)\n    left_arm.ready()\n"
        "void left_arm.go(CVector p)\n    left_arm.moveTo(p)\n"
        "void left_arm.only(float f)\n    left_arm.home()\n"
        "left_arm.go(1)\nleft_arm.go(1.5)\nleft_arm.go([0.3, 0, 0.2, 0, 0, 0])\n"
        "left_arm.only(2)\n")
    params = [lookup.signature(d)[2] for c in calls(root)[4:]
              if (d := lookup.resolve(c)) is not None]
    assert params == [("int",), ("float",), ("CVector",), ("float",)]
    assert codes(root) == []


def test_an_overload_tie_is_ambiguous() -> None:
    root = analysed("void f(float a, int b)\n    left_arm.home()\n"
                    "void f(int a, float b)\n    left_arm.home()\nf(1, 2)\n")
    d = only(root, "ambiguous-call")
    assert d.span.line == 5 and "is ambiguous" in d.message
    assert "f(float, int), f(int, float)" in d.notes[0]
    assert lookup.resolve(calls(root)[-1]) is None


def test_no_matching_overload_names_the_candidates() -> None:
    root = analysed("left_arm.moveTo(1.5)\n")
    d = only(root, "no-matching-overload")
    assert d.message == "no 'moveTo' on left_arm takes (float)"
    assert d.notes == ("candidates: moveTo(CVector), moveTo(JVector)",)


def test_an_argument_with_an_error_does_not_cascade() -> None:
    root = analysed("left_arm.moveTo(nowhere)\nleft_arm.moveTo(nowhere + 1)\n")
    assert set(codes(root)) == {"unknown-variable"}


# ---------------------------------------------------------------- unknown functions


def test_an_unknown_function_suggests_a_close_name() -> None:
    root = analysed("left_arm is Arm\nvoid Arm.reach(CVector p)\n    Arm.moveTo(p)\n"
                    "left_arm.reech([0.3, 0, 0.2, 0, 0, 0])\n")
    d = only(root, "unknown-function")
    assert d.message == "no function 'reech' on left_arm; did you mean 'reach'?"


def test_an_unknown_function_far_from_every_name_lists_what_is_available() -> None:
    root = analysed("left_gripper.grab()\n")
    d = only(root, "unknown-function")
    assert d.message == "no function 'grab' on left_gripper"
    assert d.notes == ("available on left_gripper: close(), getJoints(), holding(), "
                       "moveTo(JVector), open(), setSpeed(float)",)


def test_a_function_on_another_component_is_named_in_a_note() -> None:
    root = analysed("left_arm is Arm\nvoid Arm.wave()\n    Arm.home()\nright_arm.wave()\n"
                    "wave()\n")
    found = [(d.span.line, d.message, d.notes[0]) for d in language.diagnostics(root)
             if d.code == "unknown-function"]
    assert found == [(4, "no function 'wave' on right_arm", "'wave' is declared on: Arm"),
                     (5, "no function 'wave' without a receiver",
                      "'wave' is declared on: Arm")]


# ---------------------------------------------------------------- availability (A7)


MIRRORED = (
    "left_arm is Arm\nright_arm is Arm\n"
    "void Arm.reach(CVector at)\n"
    "    Arm.moveTo(at + [0, 0, 0.10, 0, 0, 0])\n"
    "    Arm.moveTo(at)\n"
    "left_arm.reach([0.4, 0.2, 0.1, 180, 0, 90])\n"
    "right_arm.reach([0.4, -0.2, 0.1, 180, 0, 90])\n"
)


def test_a_function_on_an_abstract_component_is_available_on_its_members() -> None:
    root = analysed(MIRRORED)
    assert codes(root) == []
    reach = declaration(root, "Arm", "reach")
    assert [lookup.resolve(c) for c in calls(root)[2:]] == [reach, reach]
    inner = calls(root)[0]  # Arm.moveTo(...) inside Arm.reach
    assert isinstance(lookup.resolve(inner), PredefinedFunc)
    for arm in ("left_arm", "right_arm"):
        target = lookup.dispatch_target(inner, arm)
        assert target is not None and target.runs_on == arm
        assert where(target.decl) == f"{arm}.moveTo"


def test_a_function_on_every_member_is_available_on_the_abstract_component() -> None:
    root = analysed("left_gripper is Gripper\nright_gripper is Gripper\n"
                    "void left_gripper.grab()\n    left_gripper.close()\n"
                    "void right_gripper.grab()\n    right_gripper.close()\n"
                    "void Gripper.pick()\n    Gripper.open()\n    Gripper.grab()\n"
                    "left_gripper.pick()\n")
    assert codes(root) == []
    grab = next(c for c in calls(root) if c.name == "grab")
    assert where(lookup.dispatch(grab, "right_gripper")) == "right_gripper.grab"
    assert where(lookup.dispatch(grab, "left_gripper")) == "left_gripper.grab"


def test_not_on_every_member_is_an_error_naming_the_members_without() -> None:
    root = analysed("left_arm is Arm\nleft_gripper is Arm\n"
                    "void Arm.reach(CVector p)\n    Arm.moveTo(p)\n")
    d = only(root, "missing-on-member")
    assert d.message == ("'Arm.moveTo(CVector)' is not available on every member of Arm: "
                         "left_gripper has no such function")


def test_an_abstract_receiver_outside_its_functions_is_an_error() -> None:
    root = analysed(MIRRORED + "Arm.reach([0.4, 0.2, 0.1, 180, 0, 90])\n"
                    "void right_arm.other()\n    Arm.reach([0.4, 0.2, 0.1, 180, 0, 90])\n"
                    "sync [Arm]\n")
    found = [(d.span.line, d.message) for d in language.diagnostics(root)]
    assert found == [
        (8, "'Arm' is an abstract component; it can be used as a receiver only inside a "
            "function declared on Arm"),
        (10, "'Arm' is an abstract component; it can be used as a receiver only inside a "
             "function declared on Arm"),
        (11, "'Arm' is an abstract component; it can be used in a sync only inside a "
             "function declared on Arm"),
    ]


def test_concrete_receivers_are_always_allowed_inside_abstract_functions() -> None:
    root = analysed(MIRRORED + "void Arm.both()\n    left_gripper.open()\n"
                    "    sync [Arm left_gripper]\n")
    assert codes(root) == []


# ---------------------------------------------------------------- dispatch (A7)


def test_rule_1_is_order_beats_rule_2_closeness_with_a_warning() -> None:
    root = analysed("left_arm is B\nleft_arm is C\nB is D\n"
                    "void D.f()\n    D.home()\nvoid C.f()\n    C.ready()\nleft_arm.f()\n")
    call = calls(root)[-1]
    assert where(lookup.resolve(call)) == "D.f"
    target = lookup.dispatch_target(call, "left_arm")
    assert target is not None and target.path == ("left_arm", "B", "D")
    d = only(root, "is-order-dispatch")
    assert d.severity.value == "warning" and d.span.line == 8
    assert d.message == ("call 'left_arm.f()' runs D.f(), not C.f(): the `is` statements of "
                         "left_arm are searched in program order, and 'left_arm is B is D' "
                         "comes first")


def test_rule_2_the_closer_implementation_overrides_without_a_warning() -> None:
    root = analysed("left_arm is B\nB is C\n"
                    "void C.f()\n    C.home()\nvoid B.f()\n    B.ready()\nleft_arm.f()\n")
    assert where(lookup.resolve(calls(root)[-1])) == "B.f"
    assert codes(root) == []


def test_the_own_declaration_of_a_concrete_component_comes_first() -> None:
    root = analysed(MIRRORED + "void left_arm.reach(CVector at)\n    left_arm.moveTo(at)\n")
    first, second = calls(root)[2:4]
    assert where(lookup.resolve(first)) == "left_arm.reach"
    assert where(lookup.resolve(second)) == "Arm.reach"
    assert codes(root) == []


def test_a_diamond_where_the_walk_passes_over_an_override_warns() -> None:
    root = analysed("left_arm is B\nleft_arm is C\nB is D\nC is D\n"
                    "void D.f()\n    D.home()\nvoid C.f()\n    C.ready()\nleft_arm.f()\n")
    assert where(lookup.resolve(calls(root)[-1])) == "D.f"
    assert only(root, "is-order-dispatch").message.startswith(
        "call 'left_arm.f()' runs D.f(), not C.f()")


def test_is_order_warnings_for_an_abstract_receiver_name_the_member() -> None:
    root = analysed("left_arm is Arm\nleft_arm is Tool\nleft_arm is Holder\n"
                    "void Tool.f()\n    Tool.home()\nvoid Holder.f()\n    Holder.home()\n"
                    "void Arm.g()\n    Arm.f()\n")
    d = only(root, "is-order-dispatch")
    assert d.span.line == 9
    assert d.message.startswith("call 'Arm.f()' on left_arm runs Tool.f(), not Holder.f()")


# ---------------------------------------------------------------- SRDF subgroups (A6)


def test_a_function_on_a_subgroup_is_available_on_the_containing_group() -> None:
    root = analysed("panda_arm_hand.open()\npanda_arm_hand.extended()\n"
                    "panda_arm_hand.ready()\n", "panda")
    assert codes(root) == []
    found = [lookup.dispatch_target(c, "panda_arm_hand") for c in calls(root)]
    assert [(where(t.decl), t.runs_on) for t in found if t is not None] == [
        ("panda_hand.open", "panda_hand"), ("panda_arm.extended", "panda_arm"),
        ("panda_arm_hand.ready", "panda_arm_hand")]  # its own state wins


def test_the_containing_group_s_own_declaration_wins() -> None:
    root = analysed("void panda_arm_hand.open()\n    panda_hand.open()\n"
                    "    panda_arm.ready()\npanda_arm_hand.open()\n", "panda")
    assert where(lookup.resolve(calls(root)[-1])) == "panda_arm_hand.open"
    assert codes(root) == []


def test_user_functions_reach_the_containing_group_through_inheritance() -> None:
    root = analysed("panda_hand is Hand\nvoid Hand.grab()\n    Hand.close()\n"
                    "panda_arm_hand.grab()\n", "panda")
    target = lookup.dispatch_target(calls(root)[-1], "panda_arm_hand")
    assert target is not None and (where(target.decl), target.runs_on) == (
        "Hand.grab", "panda_hand")
    assert codes(root) == []


def test_two_subgroups_offering_one_signature_make_the_call_ambiguous() -> None:
    root = analysed("both_arms.moveTo([0.4, 0, 0.2, 180, 0, 90])\nboth_arms.home()\n")
    d = only(root, "ambiguous-call")
    assert d.span.line == 1
    assert d.message == ("call 'both_arms.moveTo(CVector)' is ambiguous: subgroups left_arm "
                         "and right_arm of both_arms both offer it")
    assert lookup.resolve(calls(root)[0]) is None
    assert where(lookup.resolve(calls(root)[1])) == "both_arms.home"


# ---------------------------------------------------------------- properties


@settings(max_examples=40, deadline=None)
@given(st.lists(st.sampled_from(["B", "C", "D"]), min_size=1, max_size=3, unique=True),
       st.lists(st.sampled_from(["B", "C", "D", "left_arm"]), min_size=1, max_size=4,
                unique=True))
def test_dispatch_picks_the_first_implementation_on_the_depth_first_walk(
        parents: list[str], implemented: list[str]) -> None:
    source = "".join(f"left_arm is {p}\n" for p in parents)
    source += "B is D\n"
    source += "".join(f"void {k}.f()\n    {k}.home()\n" for k in implemented)
    source += "left_arm.f()\n"
    root = analysed(source)
    walk = ["left_arm"]
    for p in parents:  # the walk by hand: each parent, then D after B
        for k in ([p, "D"] if p == "B" else [p]):
            if k not in walk:
                walk.append(k)
    expected = next((k for k in walk if k in implemented), None)
    found = lookup.resolve(calls(root)[-1])
    assert (found.receiver.name if found is not None and found.receiver else None) == expected
    if expected is None:
        assert "unknown-function" in codes(root)


STATEMENTS = (
    "left_arm is Arm", "right_arm is Arm", "left_gripper is Arm", "Arm is Limb",
    "left_gripper is Hand", "Hand is Limb", "Limb is Arm",
    "void Arm.f(CVector p)\n    Arm.moveTo(p)",
    "void Limb.f(float x)\n    Limb.home()",
    "void Hand.g()\n    Hand.open()\n    Hand.f(1)",
    "float Limb.h()\n    return 1.0",
    "void f(int a)\n    left_arm.f([0.4, 0, 0.2, 0, 0, 0])",
    "left_arm.f([0.4, 0, 0.2, 0, 0, 0])", "right_arm.f(2)", "left_gripper.g()",
    "Arm.f(1)", "f(1)", "f(1.5)", "both_arms.f(1)", "both_arms.moveTo([0.4, 0, 0.2, 0, 0, 0])",
    "float y = left_arm.h() + Limb.h()", "lft_arm.home()", "left_arm.moveTo(zz)",
)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(STATEMENTS), max_size=10))
def test_a_call_that_does_not_resolve_is_always_reported(statements: list[str]) -> None:
    root = analysed("".join(f"{s}\n" for s in statements))
    reported = language.diagnostics(root)
    for call in calls(root):
        if lookup.resolve(call) is not None:
            continue
        span = call.span
        assert span is not None
        inside = [d for d in reported if (span.line, span.col) <= (d.span.line, d.span.col)
                  and (d.span.end_line, d.span.end_col) <= (span.end_line, span.end_col)]
        receiver = call.receiver
        memberless = receiver is not None and not components.concrete_members(root,
                                                                                receiver.name)
        assert inside or memberless, f"{call.name} unresolved without a diagnostic"
