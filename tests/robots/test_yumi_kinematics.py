"""The YuMi model's kinematics: mirror symmetry, reachable example targets, the URDF file."""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from rdsl.robots.kinematics import (
    ORIENTATION_TOLERANCE_RAD,
    POSITION_TOLERANCE_M,
    ChainKinematics,
)
from rdsl.robots.library import robot_files
from rdsl.robots.model import RobotModel

MIRROR = np.diag([1.0, -1.0, 1.0])
# Mirroring a left joint vector (JVector order 1 2 7 3 4 5 6) gives the right one: the joints
# whose axes the XZ mirror turns around change sign (1, 7, 4, 6), the others keep it (2, 3, 5).
# Found by trying all 128 sign patterns; the only one that matches position and orientation.
MIRROR_SIGNS = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


def mirror_pose(pose: np.ndarray) -> np.ndarray:
    """docs/language.md A5 MirrorY: position M p, orientation M R M."""
    out = np.eye(4)
    out[:3, :3] = MIRROR @ pose[:3, :3] @ MIRROR
    out[:3, 3] = MIRROR @ pose[:3, 3]
    return out


def pose(xyz: tuple[float, float, float], rpy_deg: tuple[float, float, float]) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = pin.rpy.rpyToMatrix(*np.radians(rpy_deg))
    out[:3, 3] = xyz
    return out


def rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(pin.log3(a.T @ b)))


def test_pinocchio_left_and_right_arm_are_mirror_images(
    left_arm: ChainKinematics, right_arm: ChainKinematics
) -> None:
    rng = np.random.default_rng(7)
    worst_position = worst_angle = 0.0
    for _ in range(200):
        q_left = rng.uniform(np.maximum(left_arm.lower, -2.0), np.minimum(left_arm.upper, 2.0))
        q_right = MIRROR_SIGNS * q_left
        assert np.all(q_right >= right_arm.lower) and np.all(q_right <= right_arm.upper)
        expected = mirror_pose(left_arm.fk(q_left))
        actual = right_arm.fk(q_right)
        worst_position = max(worst_position, float(np.linalg.norm(actual[:3, 3] - expected[:3, 3])))
        worst_angle = max(worst_angle, rotation_angle(actual[:3, :3], expected[:3, :3]))
    assert worst_position < 0.004  # the published joint-1 origins are mirrored only roughly
    assert worst_angle < math.radians(0.5)
    assert worst_position > 1e-4  # ... so a perfect match would mean the test is not looking


def test_a_wrong_sign_breaks_the_mirror(
    left_arm: ChainKinematics, right_arm: ChainKinematics
) -> None:
    q_left = np.radians([20.0, -60.0, 30.0, 40.0, 50.0, 30.0, 60.0])
    for k in range(7):
        signs = MIRROR_SIGNS.copy()
        signs[k] = -signs[k]
        expected = mirror_pose(left_arm.fk(q_left))
        actual = right_arm.fk(signs * q_left)
        off = np.linalg.norm(actual[:3, 3] - expected[:3, 3])
        assert off > 0.01 or rotation_angle(actual[:3, :3], expected[:3, :3]) > 0.1


def test_states_place_the_tcp_where_the_readme_says(
    yumi: RobotModel, left_arm: ChainKinematics, right_arm: ChainKinematics
) -> None:
    def tcp(kin: ChainKinematics, group: str, state: str) -> np.ndarray:
        q = [yumi.groups[group].states[state][j] for j in kin.joint_names]
        return kin.fk(q)

    home = tcp(left_arm, "left_arm", "home")
    assert np.allclose(home[:3, 3], [0.102, 0.154, 0.140], atol=0.002)
    ready = tcp(left_arm, "left_arm", "ready")
    assert np.allclose(ready[:3, 3], [0.349, 0.200, 0.299], atol=0.002)
    assert rotation_angle(ready[:3, :3], pose((0, 0, 0), (180, 0, 90))[:3, :3]) < math.radians(1)
    assert ready[2, 2] < -0.999  # the tool's z axis points straight down
    for state in ("home", "ready"):
        mirrored = mirror_pose(tcp(left_arm, "left_arm", state))
        assert np.linalg.norm(tcp(right_arm, "right_arm", state)[:3, 3] - mirrored[:3, 3]) < 0.004


@pytest.mark.parametrize("xyz", [(0.40, 0.20, 0.25), (0.40, 0.20, 0.10)])
def test_language_example_targets_are_reachable(
    yumi: RobotModel, left_arm: ChainKinematics, right_arm: ChainKinematics,
    xyz: tuple[float, float, float],
) -> None:
    target = pose(xyz, (180.0, 0.0, 90.0))
    for kin, group, goal in (
        (left_arm, "left_arm", target),
        (right_arm, "right_arm", mirror_pose(target)),  # MirrorY of the left target
    ):
        ready = np.array([yumi.groups[group].states["ready"][j] for j in kin.joint_names])
        result = kin.ik(goal, ready, ready)
        assert result.ok, (group, xyz, result)
        reached = kin.fk(result.q)
        assert np.linalg.norm(reached[:3, 3] - goal[:3, 3]) < POSITION_TOLERANCE_M
        assert rotation_angle(reached[:3, :3], goal[:3, :3]) < ORIENTATION_TOLERANCE_RAD
        assert np.all(result.q >= kin.lower) and np.all(result.q <= kin.upper)


def test_checked_in_urdf_is_the_generated_one() -> None:
    urdf, _ = robot_files("yumi")
    spec = importlib.util.spec_from_file_location("make_urdf", urdf.with_name("make_urdf.py"))
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.urdf_text() == Path(urdf).read_text(encoding="utf-8")


def test_generator_help_writes_no_file(tmp_path: Path) -> None:
    urdf, _ = robot_files("yumi")
    ran = subprocess.run([sys.executable, str(urdf.with_name("make_urdf.py")), "--help"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert ran.returncode == 0 and "usage: make_urdf.py" in ran.stdout
    assert list(tmp_path.iterdir()) == []  # once, "--help" was taken as the output file


def test_tcp_is_between_the_finger_tips(left_arm: ChainKinematics, yumi: RobotModel) -> None:
    q = [yumi.groups["left_arm"].states["ready"][j] for j in left_arm.joint_names]
    flange_to_tcp = 0.007 + 0.13
    model, data = left_arm.model, left_arm.data
    q_pin = pin.neutral(model)  # the group's joints in pinocchio's order, by name
    for name, value in zip(left_arm.joint_names, q, strict=True):
        q_pin[model.joints[model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(model, data, q_pin)
    flange = data.oMf[model.getFrameId("yumi_link_7_l")]
    tcp = data.oMf[left_arm.frame_id]
    offset = flange.actInv(tcp).translation
    assert np.allclose(offset, [0.0, 0.0, flange_to_tcp], atol=1e-9)
