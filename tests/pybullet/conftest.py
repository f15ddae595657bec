"""Shared fixtures: the library robots, loaded once per test session."""

from __future__ import annotations

import pytest

from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel


@pytest.fixture(scope="session")
def yumi() -> RobotModel:
    return load_robot("yumi")


@pytest.fixture(scope="session")
def panda() -> RobotModel:
    return load_robot("panda")
