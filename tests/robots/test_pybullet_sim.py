"""The written YuMi URDF in PyBullet: it loads, holds its states, and is collision-free there."""

from __future__ import annotations

import itertools
from collections.abc import Iterator

import pybullet
import pytest

from rdsl.robots.model import RobotModel


@pytest.fixture()
def yumi_body(yumi: RobotModel) -> Iterator[tuple[int, int, dict[str, int], dict[int, str]]]:
    client = pybullet.connect(pybullet.DIRECT)
    pybullet.setGravity(0, 0, -9.81, physicsClientId=client)
    body = pybullet.loadURDF(yumi.urdf_path, useFixedBase=True, physicsClientId=client)
    joints: dict[str, int] = {}
    links: dict[int, str] = {-1: yumi.base_link}
    for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
        info = pybullet.getJointInfo(body, i, physicsClientId=client)
        joints[info[1].decode()] = i
        links[i] = info[12].decode()
    yield client, body, joints, links
    pybullet.disconnect(client)


def _set(client: int, body: int, joints: dict[str, int], values: dict[str, float]) -> None:
    for name, value in values.items():
        pybullet.resetJointState(body, joints[name], value, physicsClientId=client)


@pytest.mark.parametrize("state", ["home", "ready"])
def test_states_have_no_collision_between_enabled_pairs(
    yumi: RobotModel, yumi_body: tuple[int, int, dict[str, int], dict[int, str]], state: str
) -> None:
    client, body, joints, links = yumi_body
    _set(client, body, joints, yumi.start_configuration(state) | {"gripper_l_joint": 0.025})
    touching = []
    for a, b in itertools.combinations(sorted(links), 2):
        if frozenset((links[a], links[b])) in yumi.disabled_collisions:
            continue
        if pybullet.getClosestPoints(body, body, 0.0, a, b, physicsClientId=client):
            touching.append((links[a], links[b]))
    assert touching == []


def test_pybullet_holds_the_home_state_under_gravity(
    yumi: RobotModel, yumi_body: tuple[int, int, dict[str, int], dict[int, str]]
) -> None:
    client, body, joints, _ = yumi_body
    home = yumi.start_configuration("home")
    _set(client, body, joints, home)
    for name, value in home.items():
        pybullet.setJointMotorControl2(body, joints[name], pybullet.POSITION_CONTROL,
                                       targetPosition=value, force=yumi.joints[name].effort,
                                       physicsClientId=client)
    for _ in range(240):  # one simulated second
        pybullet.stepSimulation(physicsClientId=client)
    for name, value in home.items():
        position = pybullet.getJointState(body, joints[name], physicsClientId=client)[0]
        assert abs(position - value) < 0.01, name
    masses = [pybullet.getDynamicsInfo(body, i, physicsClientId=client)[0] for i in joints.values()]
    assert all(m > 0 for m in masses)
