"""Shared fixtures: the library robots and their kinematics, loaded once per test session."""

from __future__ import annotations

import pytest

from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel


@pytest.fixture(scope="session")
def yumi() -> RobotModel:
    return load_robot("yumi")


@pytest.fixture(scope="session")
def panda() -> RobotModel:
    return load_robot("panda")


@pytest.fixture(scope="session")
def left_arm(yumi: RobotModel) -> ChainKinematics:
    return ChainKinematics(yumi, "left_arm")


@pytest.fixture(scope="session")
def right_arm(yumi: RobotModel) -> ChainKinematics:
    return ChainKinematics(yumi, "right_arm")


@pytest.fixture(scope="session")
def panda_arm(panda: RobotModel) -> ChainKinematics:
    return ChainKinematics(panda, "panda_arm")
