"""From source to trace: the docs/language.md example, checked, lowered and run under `unit`
against the real YuMi; its schedule and mirrored poses worked out by hand."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import Trace
from rdsl.ir.poses import angular_distance, cvector_to_matrix
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.language_md import LANGUAGE_MD_EXAMPLE

EXAMPLE = LANGUAGE_MD_EXAMPLE


def run_source(tmp_path: Path, model: RobotModel, source: str) -> Trace:
    path = tmp_path / "prog.rdsl"
    path.write_text(source, encoding="utf-8")
    check, program = compile_program(path, model)
    assert program is not None, [d.message for d in check.diagnostics]
    return run_trace(program, unit_planner_for(model),
                     start_joints=model.start_configuration()).trace


def test_language_example_schedule(tmp_path: Path, yumi: RobotModel) -> None:
    trace = run_source(tmp_path, yumi, EXAMPLE)
    got = [(m.id, m.component, m.line, m.start, m.end, m.after) for m in trace.motions]
    assert got == [
        (0, "left_gripper", 12, 0, 1, ()), (1, "right_gripper", 13, 0, 1, ()),
        (2, "left_arm", 9, 0, 1, ()), (3, "left_arm", 10, 1, 2, (2,)),
        (4, "right_arm", 9, 0, 1, ()), (5, "right_arm", 10, 1, 2, (4,)),
        # the grippers close once both arms and both grippers are done (first sync, at 2 s)
        (6, "left_gripper", 18, 2, 3, (0, 1, 3, 5)), (7, "right_gripper", 19, 2, 3, (0, 1, 3, 5)),
        # the second sync (3 s) holds the arms until the grippers closed
        (8, "left_arm", 22, 3, 4, (3, 5, 6, 7)), (9, "right_arm", 23, 3, 4, (3, 5, 6, 7)),
        (10, "left_arm", 22, 4, 5, (8,)), (11, "right_arm", 23, 4, 5, (9,)),
        (12, "left_arm", 22, 5, 6, (10,)), (13, "right_arm", 23, 5, 6, (11,)),
    ]
    assert [(s.line, s.time) for s in trace.syncs] == [(17, 2.0), (20, 3.0)]
    assert trace.makespan == 6.0


def test_language_example_mirrored_targets(tmp_path: Path, yumi: RobotModel) -> None:
    motions = run_source(tmp_path, yumi, EXAMPLE).motions
    pi = math.pi
    # table = above - 0.15 z = [0.4 0.2 0.1 180 0 90]; reach goes 0.1 above it first
    expected = {2: (0.4, 0.2, 0.2, pi, 0, pi / 2), 3: (0.4, 0.2, 0.1, pi, 0, pi / 2),
                # MirrorY: y -> -y, roll -> -roll (pi stays pi), yaw -> -yaw
                4: (0.4, -0.2, 0.2, pi, 0, -pi / 2), 5: (0.4, -0.2, 0.1, pi, 0, -pi / 2),
                8: (0.4, 0.2, 0.25, pi, 0, pi / 2)}
    for i, pose in expected.items():
        target, joints = motions[i].target_pose, motions[i].target_joints
        assert target is not None and joints is not None
        np.testing.assert_allclose(np.array(target), np.array(pose), atol=1e-12)
        # the unit time model solves IK too: its joint targets put the TCP at the pose
        # (within the IK's 0.1 mm and 0.1 degree)
        reached = ChainKinematics(yumi, motions[i].component).fk(joints)
        wanted = cvector_to_matrix([*pose[:3], *np.degrees(pose[3:])])
        assert np.linalg.norm(reached[:3, 3] - wanted[:3, 3]) < 1e-4
        assert angular_distance(reached[:3, :3], wanted[:3, :3]) < math.radians(0.1)
    # the JVector is in the YuMi's chain order 1, 2, 7, 3, 4, 5, 6, converted to radians
    right = motions[9].target_joints
    assert right is not None
    np.testing.assert_allclose(right, np.radians([0, -130, -135, 30, 0, 40, 0]), atol=1e-12)
    # ... and it is the right arm's `home` (the SRDF stores it rounded to 1e-6 rad)
    home = yumi.groups["right_arm"].states["home"]
    np.testing.assert_allclose(right, [home[j] for j in yumi.groups["right_arm"].joints],
                               atol=1e-6)
    # named states come from the SRDF
    assert motions[0].target_joints == (yumi.groups["left_gripper"].states["open"]
                                        ["gripper_l_joint"],)


def test_registry_runs_the_trace_back_end(tmp_path: Path, yumi: RobotModel) -> None:
    path = tmp_path / "prog.rdsl"
    path.write_text(EXAMPLE, encoding="utf-8")
    _, program = compile_program(path, yumi)
    assert program is not None
    result = get_backend("trace").run(program, yumi, RunOptions(time_model="unit"))
    assert result.trace.makespan == 6.0 and result.trace.time_model == "unit"


def test_run_time_error_from_source_points_at_the_motion(tmp_path: Path,
                                                         yumi: RobotModel) -> None:
    # a count the front end cannot fold: a parameter of a function
    source = "void f(int k)\n    repeat (k)\n        left_gripper.open()\nf(2 - 3)\n"
    path = tmp_path / "bad.rdsl"
    path.write_text(source, encoding="utf-8")
    _, program = compile_program(path, yumi)
    assert program is not None
    with pytest.raises(RunError) as info:
        run_trace(program, unit_planner_for(yumi))
    d = info.value.diagnostic
    assert (d.span.file, d.span.line, d.code) == (str(path), 2, "negative-repeat-count")
