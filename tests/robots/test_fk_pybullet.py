"""Our pinocchio FK against PyBullet's own FK of the same URDF (DIRECT, real engine)."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin
import pybullet
import pytest

from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel


@pytest.fixture()
def bullet() -> Iterator[int]:
    client = pybullet.connect(pybullet.DIRECT)
    yield client
    pybullet.disconnect(client)


def _pybullet_tcp(client: int, robot: RobotModel, values: dict[str, float], tcp: str) -> np.ndarray:
    body = pybullet.loadURDF(robot.urdf_path, useFixedBase=True, physicsClientId=client)
    index = {}
    for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
        info = pybullet.getJointInfo(body, i, physicsClientId=client)
        index[info[1].decode()] = i
        index["link:" + info[12].decode()] = i
    for name, value in values.items():
        pybullet.resetJointState(body, index[name], value, physicsClientId=client)
    state = pybullet.getLinkState(body, index["link:" + tcp], computeForwardKinematics=True,
                                  physicsClientId=client)
    out = np.eye(4)
    out[:3, 3] = state[4]  # the link frame (URDF frame), not its centre of mass
    out[:3, :3] = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
    pybullet.removeBody(body, physicsClientId=client)
    return out


@pytest.mark.parametrize(("robot_name", "group"), [
    ("yumi", "left_arm"), ("yumi", "right_arm"), ("panda", "panda_arm")])
def test_fk_matches_pybullet(
    request: pytest.FixtureRequest, bullet: int, robot_name: str, group: str
) -> None:
    robot: RobotModel = request.getfixturevalue(robot_name)
    kin = ChainKinematics(robot, group)
    rng = np.random.default_rng(3)
    configurations = [np.zeros(kin.dof)] + [rng.uniform(kin.lower, kin.upper) for _ in range(4)]
    for q in configurations:
        ours = kin.fk(q)
        theirs = _pybullet_tcp(bullet, robot, dict(zip(kin.joint_names, q, strict=True)),
                               kin.tcp_link)
        assert np.linalg.norm(ours[:3, 3] - theirs[:3, 3]) < 1e-6
        assert np.linalg.norm(pin.log3(ours[:3, :3].T @ theirs[:3, :3])) < 1e-6
