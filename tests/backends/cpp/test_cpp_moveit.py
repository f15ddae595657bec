"""The MoveIt package of every example (YuMi and Panda; the Panda also mapped onto the upstream
demo configuration with --moveit-config): its files, and a real g++ `-Wall -Wextra -Werror
-fsyntax-only` check of its C++ against the declaration-only ROS 2 Jazzy / MoveIt 2 headers in
tests/backends/cpp/fixtures/ros2_api."""

from __future__ import annotations

import re
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rdsl.backends.cpp import build_cpp
from rdsl.backends.cpp.package import ROS_DEPENDENCIES, program_stem
from rdsl.running import compile_program
from tests.backends.cpp.harness import CXXFLAGS, eigen
from tests.backends.cpp.test_cpp_examples import EXAMPLES, robot_of
from tests.robot_models import model

FIXTURES = Path(__file__).resolve().parent / "fixtures"
ROS_API = FIXTURES / "ros2_api"
PANDA_CONFIG = FIXTURES / "moveit_resources_panda_moveit_config"
CASES = [(p, None) for p in EXAMPLES] + [(p, PANDA_CONFIG) for p in EXAMPLES
                                         if robot_of(p) == "panda"]
ABSOLUTE = re.compile(r"(?<![\w.])/(?:root|home|tmp|usr|work|opt)/")


def syntax_check(package: Path, source: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["g++", *CXXFLAGS, "-fsyntax-only", "-I", str(ROS_API), "-I",
                           str(package / "include"), "-isystem", str(eigen()), str(source)],
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def checked_mains() -> set[str]:
    """The texts of src/main.cpp + headers already checked (the same for every package)."""
    return set()


@pytest.mark.parametrize(("path", "config"), CASES,
                         ids=lambda c: c.stem if isinstance(c, Path) and c.suffix else
                         ("upstream-config" if c else "own-config"))
def test_moveit_package_compiles_against_the_ros2_api(path: Path, config: Path | None,
                                                     tmp_path: Path,
                                                     checked_mains: set[str]) -> None:
    robot = model(robot_of(path))
    _, program = compile_program(path, robot)
    assert program is not None
    package = tmp_path / "pkg"
    build_cpp(program, robot, package, moveit_config=config)  # executor "moveit": the default
    sources = sorted((package / "src").glob("*.cpp"))
    assert [p.name for p in sources] == sorted([f"{program_stem(program)}.cpp", "main.cpp"])
    main = package / "src" / "main.cpp"
    key = main.read_text() + "".join(h.read_text() for h in
                                     sorted((package / "include").rglob("*.hpp")))
    for source in sources:
        if source == main and key in checked_mains:
            continue  # the identical main.cpp and runtime were checked for an earlier example
        result = syntax_check(package, source)
        assert result.returncode == 0, result.stderr[:6000]
    checked_mains.add(key)

    manifest = ET.parse(package / "package.xml").getroot()
    assert manifest.findtext("name") == f"rdsl_{program_stem(program)}"
    assert manifest.findtext("export/build_type") == "ament_cmake"
    assert set(ROS_DEPENDENCIES) <= {d.text for d in manifest.findall("depend")}
    cmake = (package / "CMakeLists.txt").read_text()
    assert "ament_package()" in cmake and "find_package(Eigen3 3.3 REQUIRED NO_MODULE)" in cmake
    assert "install(DIRECTORY config launch DESTINATION share/${PROJECT_NAME})" in cmake
    launch = (package / "launch" / "rdsl.launch.py").read_text()
    compile(launch, "rdsl.launch.py", "exec")
    for needed in ("moveit.robot_description,", "moveit.robot_description_semantic",
                   "moveit.robot_description_kinematics", "moveit.joint_limits", "controllers"):
        assert needed in launch
    for generated in package.rglob("*"):  # can be moved (the C++ names the rdsl source)
        if generated.is_file() and generated.suffix in (".txt", ".py", ".yaml", ".xml"):
            assert not ABSOLUTE.search(generated.read_text()), generated
    assert '#include "rdsl_runtime/moveit_executor.hpp"' in main.read_text()
    config = (package / "config" / "controllers.yaml").read_text()
    for component, joints in program.component_joints.items():
        for joint in joints:
            assert joint in config, (component, joint)


def test_the_fixture_rejects_a_wrong_signature(tmp_path: Path) -> None:
    """The fixture headers are strict enough to catch a wrong call (a sanity check)."""
    wrong = tmp_path / "wrong.cpp"
    wrong.write_text("#include <moveit/move_group_interface/move_group_interface.hpp>\n"
                     "void f(moveit::planning_interface::MoveGroupInterface& g) {\n"
                     "  g.setNamedTarget(42);\n}\n")
    result = subprocess.run(["g++", "-std=c++17", "-fsyntax-only", "-I", str(ROS_API),
                             str(wrong)], capture_output=True, text=True, timeout=60)
    assert result.returncode != 0 and "setNamedTarget" in result.stderr


def test_the_other_upstream_declarations_compile(tmp_path: Path) -> None:
    """PlanningSceneInterface, tf2_ros::Buffer, WrenchStamped, GripperCommand and the
    non-deprecated computeCartesianPath, used as upstream documents them."""
    use = tmp_path / "use.cpp"
    use.write_text("""
#include <control_msgs/action/gripper_command.hpp>
#include <geometry_msgs/msg/wrench_stamped.hpp>
#include <moveit/move_group_interface/move_group_interface.hpp>
#include <moveit/planning_scene_interface/planning_scene_interface.hpp>
#include <tf2_ros/buffer.h>
double f(moveit::planning_interface::MoveGroupInterface& g, tf2_ros::Buffer& tf,
         const geometry_msgs::msg::WrenchStamped& w) {
  moveit::planning_interface::PlanningSceneInterface scene;
  moveit_msgs::msg::CollisionObject box;
  box.id = "part";
  box.operation = moveit_msgs::msg::CollisionObject::ADD;
  scene.applyCollisionObjects({box});
  const auto t = tf.lookupTransform("world", "part", tf2::TimePoint(), tf2::Duration(1000000));
  std::vector<geometry_msgs::msg::Pose> waypoints(1);
  moveit_msgs::msg::RobotTrajectory trajectory;
  control_msgs::action::GripperCommand::Goal goal;
  goal.command.max_effort = w.wrench.force.z;
  return g.computeCartesianPath(waypoints, 0.01, trajectory, true) + t.transform.translation.x +
         goal.command.max_effort;
}
""")
    result = subprocess.run(["g++", *CXXFLAGS, "-fsyntax-only", "-I", str(ROS_API), str(use)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    deprecated = use.with_name("deprecated.cpp")
    deprecated.write_text(use.read_text().replace("0.01, trajectory", "0.01, 0.0, trajectory"))
    result = subprocess.run(["g++", *CXXFLAGS, "-fsyntax-only", "-I", str(ROS_API),
                             str(deprecated)], capture_output=True, text=True, timeout=60)
    assert result.returncode != 0 and "Drop jump_threshold" in result.stderr  # -Werror
