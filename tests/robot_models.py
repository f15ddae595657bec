"""The library robots for tests, each loaded once per test session.

`model(name)` is the one cached loader: the session fixtures of tests/conftest.py (`yumi`,
`panda`) return its models, and helpers that run at import time or pick the robot by name
(tests/analysis/expectations.py, parametrised tests over examples) call it directly, so a
robot is parsed once however it is asked for.
"""

from __future__ import annotations

from functools import cache

from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel


@cache
def model(name: str) -> RobotModel:
    """The library robot `name` ("yumi" or "panda"), loaded on first use; "pr2" is the PR2
    of the test dependency example-robot-data (its MoveIt SRDF `pr2_manipulation.srdf`)."""
    if name == "pr2":
        from tests.robots.example_robot_data import pr2

        return pr2()
    return load_robot(name)
