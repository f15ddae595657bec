"""Shared fixtures: the library robots and their arms' kinematics, loaded once per test session.

Folder conftests keep only what is their own (the C++ compiler of tests/backends/cpp).
"""

from __future__ import annotations

import pytest

from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel
from tests.robot_models import model


@pytest.fixture(scope="session")
def yumi() -> RobotModel:
    return model("yumi")


@pytest.fixture(scope="session")
def panda() -> RobotModel:
    return model("panda")


@pytest.fixture(scope="session")
def left_arm(yumi: RobotModel) -> ChainKinematics:
    return ChainKinematics(yumi, "left_arm")


@pytest.fixture(scope="session")
def right_arm(yumi: RobotModel) -> ChainKinematics:
    return ChainKinematics(yumi, "right_arm")


@pytest.fixture(scope="session")
def panda_arm(panda: RobotModel) -> ChainKinematics:
    return ChainKinematics(panda, "panda_arm")
