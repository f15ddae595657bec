"""The URDF reader's joint values (read from the XML, `rdsl.robots.urdf`) equal yourdfpy's
on every URDF the tests know: the library's robots and every URDF of example-robot-data that
the reader accepts. yourdfpy was the reader until `rdsl check` stopped importing it (it pulls
in trimesh and scipy); here it is the reference the XML reading must agree with.
"""

from __future__ import annotations

import math
from pathlib import Path

import attrs
import pytest
import yourdfpy

from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import robot_files
from rdsl.robots.model import Joint
from rdsl.robots.urdf import read_urdf
from tests.robots.example_robot_data import robots_folder


def _urdfs() -> list[Path]:
    library = [robot_files(name)[0] for name in ("yumi", "panda")]
    return library + sorted(robots_folder().glob("*/*/*.urdf"))


def _yourdfpy_joint(j: object) -> Joint:
    """A joint as the reader used to build it from yourdfpy's values."""
    limit, mimic, kind = j.limit, j.mimic, j.type  # type: ignore[attr-defined]

    def value(x: float | None, default: float) -> float:
        return default if x is None else float(x)

    if kind == "continuous":
        lower, upper = -math.inf, math.inf
    elif kind in ("revolute", "prismatic") and limit is not None:
        lower, upper = value(limit.lower, 0.0), value(limit.upper, 0.0)  # urdfdom: 0
    else:
        lower, upper = 0.0, 0.0
    return Joint(
        name=j.name, type=kind, parent_link=j.parent, child_link=j.child,  # type: ignore[attr-defined]
        lower=lower, upper=upper,
        velocity=value(limit.velocity if limit is not None else None, math.inf),
        effort=value(limit.effort if limit is not None else None, math.inf),
        mimic=mimic.joint if mimic is not None else None,
        mimic_multiplier=value(mimic.multiplier if mimic is not None else None, 1.0),
        mimic_offset=value(mimic.offset if mimic is not None else None, 0.0),
    )


def _accepted() -> list[Path]:
    """The URDFs the reader accepts (the others are refused with diagnostics:
    tests/robots/test_example_robot_data.py)."""
    accepted = []
    for path in _urdfs():
        try:
            read_urdf(path)
        except RobotLoadError:
            continue
        accepted.append(path)
    return accepted


ACCEPTED = _accepted()


def test_the_reader_is_compared_on_many_urdfs() -> None:
    assert len(ACCEPTED) >= 60, ACCEPTED


@pytest.mark.parametrize("path", ACCEPTED, ids=lambda p: p.name)
def test_joint_values_equal_yourdfpys(path: Path) -> None:
    document = read_urdf(path)
    reference = yourdfpy.URDF.load(str(path), build_scene_graph=False,
                                   build_collision_scene_graph=False, load_meshes=False,
                                   load_collision_meshes=False)
    expected = {j.name: _yourdfpy_joint(j) for j in reference.robot.joints}
    for name, joint in expected.items():  # MoveIt: a mimic of an unknown joint is no mimic
        if joint.mimic is not None and joint.mimic not in expected:
            expected[name] = attrs.evolve(joint, mimic=None, mimic_multiplier=1.0,
                                          mimic_offset=0.0)
    assert document.joints == {name: expected[name] for name in document.joints}
    assert set(document.joints) == set(expected)
