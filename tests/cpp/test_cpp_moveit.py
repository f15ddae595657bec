"""The MoveIt package of every example: its files, and a real g++ `-fsyntax-only` check of
its C++ against the declaration-only ROS 2 Jazzy / MoveIt 2 headers in tests/fixtures/ros2_api."""

from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from rdsl.backends.cpp import build_cpp
from rdsl.backends.cpp.package import ROS_DEPENDENCIES
from rdsl.robots import load_robot

from rdsl.running import compile_program
from tests.cpp.harness import CXXFLAGS, eigen
from tests.cpp.test_cpp_examples import EXAMPLES, robot_of

ROS_API = Path(__file__).resolve().parents[1] / "fixtures" / "ros2_api"


def syntax_check(package: Path) -> subprocess.CompletedProcess[str]:
    """Both files of src/ (the program, and main.cpp with the MoveIt executor)."""
    sources = [str(p) for p in sorted((package / "src").glob("*.cpp"))]
    assert len(sources) == 2
    return subprocess.run(["g++", *CXXFLAGS, "-fsyntax-only", "-I", str(ROS_API), "-I",
                           str(package / "include"), "-isystem", str(eigen()), *sources],
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_moveit_package_compiles_against_the_ros2_api(path: Path, tmp_path: Path) -> None:
    model = load_robot(robot_of(path))
    _, program = compile_program(path, model)
    assert program is not None
    package = tmp_path / "pkg"
    build_cpp(program, model, package)  # executor "moveit" is the default
    result = syntax_check(package)
    assert result.returncode == 0, result.stderr[:6000]

    manifest = ET.parse(package / "package.xml").getroot()
    assert manifest.findtext("name") == f"rdsl_{path.stem}"
    assert manifest.findtext("export/build_type") == "ament_cmake"
    assert set(ROS_DEPENDENCIES) <= {d.text for d in manifest.findall("depend")}
    cmake = (package / "CMakeLists.txt").read_text()
    assert "ament_package()" in cmake and "find_package(Eigen3 3.3 REQUIRED NO_MODULE" in cmake
    main = (package / "src" / "main.cpp").read_text()
    assert '#include "rdsl_runtime/moveit_executor.hpp"' in main
    config = (package / "config" / "controllers.yaml").read_text()
    for component, joints in program.component_joints.items():
        for joint in joints:
            assert joint in config, (component, joint)


def test_the_fixture_rejects_a_wrong_signature(tmp_path: Path) -> None:
    """The fixture headers are strict enough to catch a wrong call (a sanity check)."""
    wrong = tmp_path / "wrong.cpp"
    wrong.write_text("#include <moveit/move_group_interface/move_group_interface.h>\n"
                     "void f(moveit::planning_interface::MoveGroupInterface& g) {\n"
                     "  g.setNamedTarget(42);\n}\n")
    result = subprocess.run(["g++", "-std=c++17", "-fsyntax-only", "-I", str(ROS_API),
                             str(wrong)], capture_output=True, text=True, timeout=60)
    assert result.returncode != 0 and "setNamedTarget" in result.stderr
