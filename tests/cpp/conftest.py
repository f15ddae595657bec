"""Shared fixtures of the C++ back-end tests: robot models, loaded once per session."""

from __future__ import annotations

import shutil

import pytest

from rdsl.robots import load_robot
from rdsl.robots.model import RobotModel
from tests.cpp.harness import Compiler


@pytest.fixture(scope="session")
def yumi() -> RobotModel:
    return load_robot("yumi")


@pytest.fixture(scope="session")
def panda() -> RobotModel:
    return load_robot("panda")


@pytest.fixture(scope="session")
def cxx(tmp_path_factory: pytest.TempPathFactory) -> Compiler:
    """g++ for the generated packages, sharing the object of the executor's main."""
    return Compiler(tmp_path_factory.mktemp("objects"))


@pytest.fixture(scope="session", autouse=True)
def _gxx() -> None:
    assert shutil.which("g++"), "the C++ back-end tests compile with a real g++"
