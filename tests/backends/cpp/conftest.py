"""Fixtures of the C++ back-end tests: the g++ they compile with (the robots are in
tests/conftest.py)."""

from __future__ import annotations

import shutil

import pytest

from tests.backends.cpp.harness import Compiler


@pytest.fixture(scope="session")
def cxx(tmp_path_factory: pytest.TempPathFactory) -> Compiler:
    """g++ for the generated packages, sharing the object of the executor's main."""
    return Compiler(tmp_path_factory.mktemp("objects"))


@pytest.fixture(scope="session", autouse=True)
def _gxx() -> None:
    assert shutil.which("g++"), "the C++ back-end tests compile with a real g++"
