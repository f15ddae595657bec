"""Shared fixtures of the C++ back-end tests: robot models, loaded once per session."""

from __future__ import annotations

import shutil

import pytest
from rdsl.robots import load_robot
from rdsl.robots.model import RobotModel


@pytest.fixture(scope="session")
def yumi() -> RobotModel:
    return load_robot("yumi")


@pytest.fixture(scope="session")
def panda() -> RobotModel:
    return load_robot("panda")


@pytest.fixture(scope="session", autouse=True)
def _gxx() -> None:
    assert shutil.which("g++"), "the C++ back-end tests compile with a real g++"
