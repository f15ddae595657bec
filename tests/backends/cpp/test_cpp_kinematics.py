"""The C++ trace executor's inverse kinematics (runtime/rdsl_runtime/kinematics.hpp) finds the
joint targets of the Python solver (backends/planning/cartesian.py, pinocchio) within 1e-6
(`IK_JOINT_TOL`) and refuses the same poses with the same message: many reachable targets
on every chain of both robots (from random configurations, mirrored, transformed), a pose
inside the reach sphere that no configuration reaches, the rest pull of another start state,
and the Panda's hand kept while `panda_arm_hand` moves."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

from rdsl.backends.compare import IK_JOINT_TOL
from rdsl.backends.cpp import build_cpp
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import loads
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.poses import matrix_to_cvector
from rdsl.ir.program import Loc
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel
from tests.backends.cpp.harness import Compiler, assert_same_run, run_both, run_cpp


def cartesian(component: str, model: RobotModel, pose: tuple[float, ...],
              line: int) -> ir.Motion:
    value = ir.Const(CVectorValue(tuple(float(v) for v in pose)), "CVector", Loc(line, 5))
    return ir.Motion(component, "moveTo", value, None, model.groups[component].joints,
                     Loc(line, 5))


def targets(model: RobotModel, group: str, count: int, seed: int) -> list[tuple[float, ...]]:
    """TCP poses of random configurations within the limits: reachable by construction."""
    kin = ChainKinematics(model, group)
    rng = np.random.default_rng(seed)
    return [tuple(matrix_to_cvector(kin.fk(rng.uniform(kin.lower, kin.upper))))
            for _ in range(count)]


def program_of(model: RobotModel, *body: ir.Stmt) -> ir.Program:
    joints = {name: group.joints for name, group in model.groups.items()}
    return ir.Program("test.rdsl", model.name, tuple(model.groups), joints, {}, body)


def largest_difference(cpp: list[tuple[float, ...] | None],
                       py: list[tuple[float, ...] | None]) -> float:
    """The largest difference of two lists of joint targets (every one must be solved)."""
    worst = 0.0
    for a, b in zip(cpp, py, strict=True):
        assert a is not None and b is not None
        worst = max(worst, max(abs(x - y) for x, y in zip(a, b, strict=True)))
    return worst


def test_random_reachable_targets_agree_with_python(yumi: RobotModel, panda: RobotModel,
                                                    tmp_path: Path, cxx: Compiler) -> None:
    worst = 0.0
    for model, groups in ((yumi, ("left_arm", "right_arm")),
                          (panda, ("panda_arm", "panda_arm_hand"))):
        body: list[ir.Stmt] = []
        line = 1
        for index, group in enumerate(groups):
            for pose in targets(model, group, 25, seed=11 + index):
                body.append(cartesian(group, model, pose, line))
                line += 1
        # the same targets mirrored and turned, as a program maps them
        turned = tuple(cartesian(groups[0], model, pose, 100 + i)
                       for i, pose in enumerate(targets(model, groups[0], 8, seed=5)))
        body.append(ir.Transform(ir.Const(tf.rotate_z(10) << tf.translate((0.01, 0, 0)),
                                          "Transformation", Loc(99, 1)), turned, Loc(99, 1)))
        cpp, py = run_both(program_of(model, *body), model, tmp_path / model.name, cxx)
        assert cpp.trace is not None and py.trace is not None
        assert_same_run(cpp, py, same_messages=False)
        assert py.error is None and len(py.trace.motions) == 58
        worst = max(worst, largest_difference([m.target_joints for m in cpp.trace.motions],
                                              [m.target_joints for m in py.trace.motions]))
    assert worst <= IK_JOINT_TOL
    print(f"largest C++ - Python joint difference: {worst:.3g} rad")  # noqa: T201


def test_an_unreachable_pose_fails_with_the_python_message(yumi: RobotModel, tmp_path: Path,
                                                           cxx: Compiler) -> None:
    # inside the arm's reach sphere (0.66 m from its first joint), but no configuration
    # reaches it with the tool pointing down
    prog = program_of(yumi, cartesian("left_arm", yumi, (0.4, 0.2, 0.3, 180, 0, 90), 1),
                      cartesian("left_arm", yumi, (0.7, 0.2, 0.4, 180, 0, 90), 2))
    cpp, py = run_both(prog, yumi, tmp_path, cxx)
    assert py.error is not None and py.error[1:4] == (2, 5, "unreachable-pose")
    assert "the closest configuration found is" in py.error[4]
    assert_same_run(cpp, py)  # the same message, figures included


def test_the_rest_pull_follows_the_start_state(yumi: RobotModel, tmp_path: Path,
                                               cxx: Compiler) -> None:
    prog = program_of(yumi, cartesian("left_arm", yumi, (0.35, 0.15, 0.25, 180, 0, 45), 1))
    package = tmp_path / "package"
    build_cpp(prog, yumi, package, executor="trace", force=True)
    exe = cxx.program(package)
    for state in ("home", "ready"):
        start = yumi.start_configuration(state)
        py = run_trace(prog, unit_planner_for(yumi, state), start_joints=start).trace
        result = subprocess.run([str(exe), "--start-state", state], capture_output=True,
                                text=True, timeout=120, check=True)
        cpp = loads(result.stdout)
        a, b = cpp.motions[0].target_joints, py.motions[0].target_joints
        assert a is not None and b is not None
        assert max(abs(x - y) for x, y in zip(a, b, strict=True)) <= IK_JOINT_TOL
    home, ready = (run_trace(prog, unit_planner_for(yumi, s),
                             start_joints=yumi.start_configuration(s)).trace.motions[0]
                   for s in ("home", "ready"))
    assert home.target_joints != ready.target_joints  # the start state matters


def test_the_panda_hand_keeps_its_value(panda: RobotModel, tmp_path: Path,
                                        cxx: Compiler) -> None:
    prog = program_of(panda, ir.Motion("panda_hand", "state", None, "close",
                                       panda.groups["panda_hand"].joints, Loc(1, 1)),
                      cartesian("panda_arm_hand", panda, (0.5, 0.1, 0.4, 180, 0, 0), 2))
    cpp, py = run_both(prog, panda, tmp_path, cxx)
    assert_same_run(cpp, py)
    assert cpp.trace is not None
    moved = cpp.trace.motions[1].target_joints
    assert moved is not None and moved[-1] == panda.groups["panda_hand"].states["close"][
        "panda_finger_joint1"]
    _, status = run_cpp(cxx.program(tmp_path / "package"))
    assert status == 0
