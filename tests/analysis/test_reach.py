"""Constant Cartesian targets beyond reach are `unreachable-pose` errors (analysis/reach.py);
the programs in tests/analysis/programs/reach_*.rdsl hold the cases, these the mechanics."""

from __future__ import annotations

import pytest

from rdsl.analysis import language, reach
from rdsl.ast_spec.rdsl_nodes import Compilation, FuncDecl
from rdsl.ir import transformation as tf
from rdsl.robots.reach import chain_reach
from tests.analysis.helpers import analysed, reported
from tests.robot_models import model


def found(source: str, robot: str = "yumi") -> list[tuple[int, int, str]]:
    return [(d.span.line, d.span.col, d.message)
            for d in reported(analysed(source, robot), "unreachable-pose")]


def test_the_error_is_at_the_call_with_the_distance_and_the_reach() -> None:
    assert found("left_gripper.open()\nleft_arm.moveTo([1.5, 0.2, 0.3, 180, 0, 90])\n") == [
        (2, 1, "the target is out of reach: its position [1.5, 0.2, 0.3] m is 1.457 m from "
               "left_arm's first joint (yumi_joint_1_l), and left_arm reaches at most "
               "0.819 m")]


@pytest.mark.parametrize(("robot", "group"), [("yumi", "left_arm"), ("panda", "panda_arm")])
@pytest.mark.parametrize("direction", [(1, 0, 0), (0, -1, 0), (0.6, 0, 0.8), (0, 0, -1)])
def test_the_boundary_is_the_reach_sphere(robot: str, group: str,
                                          direction: tuple[float, float, float]) -> None:
    sphere = chain_reach(model(robot), group)
    assert sphere is not None

    def at(distance: float) -> str:
        x, y, z = (c + distance * d for c, d in zip(sphere.centre, direction, strict=True))
        return f"{group}.moveTo([{x!r}, {y!r}, {z!r}, 0, 0, 0])\n"

    assert found(at(sphere.radius - 1e-6), robot) == []
    assert len(found(at(sphere.radius + 1e-6), robot)) == 1


def test_a_target_inside_the_sphere_is_left_to_the_run_time() -> None:
    # Behind the robot's body and below the floor, but within 0.819 m of the shoulder.
    assert found("left_arm.moveTo([-0.3, 0.1, -0.2, 0, 0, 0])\n") == []


def function(root: Compilation, name: str) -> FuncDecl:
    return next(s for s in root.program.stmt_list if isinstance(s, FuncDecl) and s.name == name)


def test_function_contexts_follow_the_calls() -> None:
    root = analysed("left_arm is Arm\nright_arm is Arm\n"
                    "void Arm.inner()\n    Arm.moveTo([0.4, 0.2, 0.3, 180, 0, 90])\n"
                    "void Arm.outer()\n    RotateZ 90\n        Arm.inner()\n"
                    "left_arm.outer()\nMirrorY\n    right_arm.outer()\n")
    contexts = reach.function_contexts(root)
    inner = contexts[function(root, "inner")]
    assert inner is not None
    assert {(c.component, c.transformation) for c in inner} == {
        ("left_arm", tf.rotate_z(90)), ("right_arm", tf.mirror_y() << tf.rotate_z(90))}
    assert contexts[function(root, "outer")] == frozenset({
        reach.Context("left_arm", tf.IDENTITY), reach.Context("right_arm", tf.mirror_y())})


def test_an_unknown_transformation_makes_the_callees_unknown() -> None:
    root = analysed("left_arm is Arm\n"
                    "void Arm.leaf()\n    Arm.moveTo([1.5, 0.2, 0.3, 180, 0, 90])\n"
                    "void Arm.middle()\n    Arm.leaf()\n"
                    "void Arm.top(Transformation t)\n    transform t\n        Arm.middle()\n"
                    "left_arm.top(MirrorY)\n")
    contexts = reach.function_contexts(root)
    assert contexts[function(root, "middle")] is None
    assert contexts[function(root, "leaf")] is None  # unknown propagates down the calls
    assert reported(root, "unreachable-pose") == []


def test_a_function_that_is_never_called_has_no_context() -> None:
    root = analysed("void left_arm.never()\n    left_arm.moveTo([3, 0, 0, 0, 0, 0])\n")
    assert function(root, "never") not in reach.function_contexts(root)
    assert reported(root, "unreachable-pose") == []


def test_recursion_is_undecided_past_the_context_limit() -> None:
    source = ("void left_arm.walk()\n    left_arm.moveTo([1.5, 0.2, 0.3, 180, 0, 90])\n"
              "    transform Translate [{step}, 0, 0, 0, 0, 0]\n        left_arm.walk()\n"
              "left_arm.walk()\n")
    root = analysed(source.format(step=0.1))
    assert reach.function_contexts(root)[function(root, "walk")] is None
    # a rotation by 90 degrees closes after four contexts: decided
    root = analysed(source.replace("Translate [{step}, 0, 0, 0, 0, 0]", "RotateZ 90"))
    walk = reach.function_contexts(root)[function(root, "walk")]
    assert walk is not None and len(walk) == 4
    assert len(reported(root, "unreachable-pose")) == 1


def test_a_subgroup_chain_is_checked_with_its_own_reach() -> None:
    (problem,) = found("panda_arm_hand.moveTo([1.2, 0, 0.9, 180, 0, 0])\n", "panda")
    assert "from panda_arm_hand's first joint (panda_joint1)" in problem[2]
    assert f"at most {1.091:.3f} m" in problem[2]


def test_every_diagnostic_is_reported_once() -> None:
    root = analysed("left_arm.moveTo([1.5, 0.2, 0.3, 180, 0, 90])\n")
    all_codes = [d.code for d in language.diagnostics(root)]
    assert all_codes == ["unreachable-pose"]
