"""The MoveIt executor's Part B paths, run on the ROS 2 / MoveIt test double
(tests/backends/cpp/simulated_ros/simulated_ros.cpp) through the driver
tests/backends/cpp/simulated_ros/partb_driver.cpp, which issues what a generated Part B
program issues (the executor API of rdsl_runtime/runtime.hpp) on a generated YuMi package.

What is tested is the executor's own logic against the upstream API: Cartesian motions go
through computeCartesianPath (the TCP link, eef_step, collision checking off only for a
contactMove) and fail with the fraction reached; setSpeed is the velocity scaling; the
waypoints of moveArc, moveRelative and a follower are rdsl's geometry (checked against the
Python trace model's kinematics and paths); objects go into the planning scene and are
attached and detached on grasp and release; locate looks up TF with a timeout; a contactMove
cancels its trajectory when the wrench topic reports the force along the motion."""

from __future__ import annotations

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rdsl.backends.cpp import build_cpp
from rdsl.backends.cpp.package import ROS_DEPENDENCIES, runtime_headers
from rdsl.backends.planning.paths import arc_path, sample_fractions
from rdsl.backends.registry import BuildOptions, get_backend
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.harness import CXXFLAGS, eigen

HERE = Path(__file__).resolve().parent
PROGRAM = HERE / "programs_moveit" / "two_arms.rdsl"
DOUBLE = HERE / "simulated_ros" / "simulated_ros.cpp"
DRIVER = HERE / "simulated_ros" / "partb_driver.cpp"
ROS_API = HERE / "fixtures" / "ros2_api"
TARGET = (0.35, 0.2, 0.3)  # the driver's target, metres (orientation roll 180 degrees)


@pytest.fixture(scope="module")
def driver(tmp_path_factory: pytest.TempPathFactory, yumi: RobotModel) -> Path:
    """The driver compiled with -Wall -Wextra -Werror against the fixture API and the double."""
    _, program = compile_program(PROGRAM, yumi)
    assert program is not None
    package = tmp_path_factory.mktemp("partb") / "pkg"
    build_cpp(program, yumi, package)
    exe = package / "partb_driver"
    built = subprocess.run(["g++", *CXXFLAGS, "-pthread", "-I", str(ROS_API), "-I",
                            str(package / "include"), "-isystem", str(eigen()),
                            str(package / "src" / "two_arms.cpp"), str(DRIVER), str(DOUBLE),
                            "-o", str(exe)], capture_output=True, text=True, timeout=600)
    assert built.returncode == 0, built.stderr[:6000]
    return exe


def group_joints(model: RobotModel) -> str:
    return ";".join(f"{name}:{','.join(g.joints)}" for name, g in model.groups.items()
                    if not g.subgroups)


def run(exe: Path, tmp_path: Path, model: RobotModel, scenario: str,
        **env: str) -> tuple[int, str, str, list[str]]:
    log = tmp_path / "ros.log"
    variables = {**os.environ, "RDSL_SIM_LOG": str(log), "RDSL_SCENARIO": scenario,
                 "RDSL_SIM_GROUP_JOINTS": group_joints(model),
                 **{k if k.startswith("RDSL_") else f"RDSL_SIM_{k}": v for k, v in env.items()}}
    done = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120, env=variables)
    lines = log.read_text().splitlines() if log.exists() else []
    return done.returncode, done.stdout, done.stderr, lines


def cartesian(log: list[str], group: str) -> list[list[str]]:
    return [line.split() for line in log if line.startswith(f"cartesian {group} ")]


def point(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split(",")])


def rest_pose(model: RobotModel, chain: str) -> np.ndarray:
    """The chain's TCP (4x4) with every joint at 0: where the double's robot rests."""
    kin = ChainKinematics(model, chain)
    return np.asarray(kin.fk(np.zeros(kin.dof)))


def test_straight_paths_go_through_compute_cartesian_path(driver: Path, tmp_path: Path,
                                                          yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "linear")
    assert status == 0, stderr
    assert "velocity-scaling left_arm 0.500000" in log  # setSpeed(0.5): MoveIt's scaling
    assert "acceleration-scaling left_arm 1.000000" in log
    assert "end-effector left_arm yumi_tcp_l" in log
    linear, relative = cartesian(log, "left_arm")
    assert linear[2:5] == ["1", "0.005", "avoid"]  # one waypoint, 5 mm steps, collision-checked
    assert np.allclose(point(linear[5]), TARGET, atol=1e-9)
    # moveRelative([0 0 0.05 0 0 0]): 5 cm along the tool z axis from where the previous
    # motion ended (the double plans every joint to 0), by rdsl's forward kinematics
    start = rest_pose(yumi, "left_arm")
    expected = start[:3, 3] + 0.05 * start[:3, 2]
    assert np.allclose(point(relative[5]), expected, atol=1e-5), (relative, expected)


def test_a_partial_cartesian_path_fails_with_the_fraction(driver: Path, tmp_path: Path,
                                                          yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "linear", FRACTION="0.37")
    assert status == 1
    assert (f"{PROGRAM}:2:1: error: left_arm.moveLinear([0.35 0.2 0.3 180 0 0]): MoveIt's "
            "computeCartesianPath follows only 37% of the straight path (fraction 0.37) "
            "[path-infeasible]") in stderr, stderr
    assert not any(line.startswith("goal ") for line in log)  # nothing was executed


def test_an_arc_is_sampled_as_the_trace_model_samples_it(driver: Path, tmp_path: Path,
                                                         yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "arc")
    assert status == 0, stderr
    (arc,) = cartesian(log, "left_arm")
    start = rest_pose(yumi, "left_arm")
    end = np.eye(4)
    end[:3, :3] = np.diag([1.0, -1.0, -1.0])  # roll 180 degrees
    end[:3, 3] = TARGET
    via = 0.5 * (start[:3, 3] + np.array(TARGET)) + np.array([0, 0, 0.1])
    fractions = sample_fractions(arc_path(start, via, end))
    assert int(arc[2]) == len(fractions) - 1  # every sample but the start is a waypoint
    assert np.allclose(point(arc[5]), TARGET, atol=1e-9)


def test_an_arc_through_collinear_points_is_a_run_time_error(driver: Path, tmp_path: Path,
                                                             yumi: RobotModel) -> None:
    status, _, stderr, _ = run(driver, tmp_path, yumi, "arc", RDSL_COLLINEAR="1")
    assert status == 1
    assert "the points are collinear or two of them coincide [arc-collinear]" in stderr, stderr
    assert f"{PROGRAM}:4:1: error: left_arm.moveArc(" in stderr


def test_a_contact_move_stops_when_the_force_along_it_reaches_the_threshold(
        driver: Path, tmp_path: Path, yumi: RobotModel) -> None:
    direction = np.array(TARGET) - rest_pose(yumi, "left_arm")[:3, 3]
    push = -4.0 * direction / np.linalg.norm(direction)  # 4 N against the motion, threshold 3
    wrench = "left_arm/wrench=" + ",".join(f"{v:.6f}" for v in push) + "@0.3"
    status, stdout, stderr, log = run(driver, tmp_path, yumi, "contact", WRENCH=wrench,
                                      RESULT_DELAY="3")
    assert status == 0, stderr
    assert "subscribe left_arm/wrench" in log  # the default topic of <component>.wrench_topic
    (contact, _) = cartesian(log, "left_arm")
    assert contact[4] == "touch"  # a contactMove is meant to touch: no collision check
    # the trajectory is cancelled at the contact, long before its result (3 s) would come
    assert log.index("cancel left_arm_controller") > log.index("wrench left_arm/wrench")
    goals = [i for i, line in enumerate(log) if line.startswith("goal left_arm_controller")]
    assert len(goals) == 2 and goals[1] > log.index("cancel left_arm_controller")
    assert "contact true" in stdout
    clock = float(stdout.split("]")[0].strip("[ s"))
    # the getter waited for the next motion (its result takes 3 s) after the stopped one, not
    # for the contactMove's full 3 s as well
    assert 3.0 < clock < 4.5, stdout


def test_a_contact_move_without_contact_warns_and_reaches_its_target(
        driver: Path, tmp_path: Path, yumi: RobotModel) -> None:
    # a force across the motion (z, the path runs almost level) does not count
    status, stdout, stderr, log = run(driver, tmp_path, yumi, "contact",
                                      WRENCH="left_arm/wrench=0,0,4@0")
    assert status == 0, stderr
    assert "cancel left_arm_controller" not in log
    assert "contact false" in stdout
    assert (f"{PROGRAM}:5:1: warning: left_arm.contactMove([0.35 0.2 0.3 180 0 0], 3): no "
            "contact: the force along the motion stayed below 3 N up to the target") in stderr


def test_locate_without_a_tf_frame_times_out_with_a_clear_error(driver: Path, tmp_path: Path,
                                                                yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "locate", locate_timeout="0.3")
    assert status == 1
    assert "tf-wait box1 0.3" in log
    assert (f"{PROGRAM}:8:9: error: locate(box1): no TF frame 'box1' in 'yumi_body' within "
            "0.3 s") in stderr, stderr
    assert "a camera or a static_transform_publisher must publish it [locate-failed]" in stderr


def test_locate_reads_the_tf_frame_in_the_base_frame(driver: Path, tmp_path: Path,
                                                     yumi: RobotModel) -> None:
    turn = math.sin(math.radians(15)), math.cos(math.radians(15))  # 30 degrees about z
    tf = f"box1=0.4,0.1,0.2,0,0,{turn[0]},{turn[1]}"
    status, stdout, stderr, _ = run(driver, tmp_path, yumi, "locate", TF=tf)
    assert status == 0, stderr
    assert "located [0.4 0.1 0.2 0 " in stdout and stdout.strip().endswith(" 30]"), stdout


def test_objects_are_in_the_scene_and_attached_on_grasp(driver: Path, tmp_path: Path,
                                                        yumi: RobotModel) -> None:
    status, stdout, stderr, log = run(driver, tmp_path, yumi, "grasp")
    assert status == 0, stderr
    # shape_msgs/SolidPrimitive: BOX = 1 (x y z), CYLINDER = 3 (height, radius)
    assert "scene-add box1 yumi_body type 1 0.04 0.04 0.04" in log
    assert "scene-add table yumi_body type 3 0.1 0.3" in log
    attach = log.index("attach box1 yumi_tcp_l gripper_l_finger_r gripper_l_finger_l yumi_tcp_l")
    closing, opening = [i for i, line in enumerate(log)
                        if line.startswith("goal left_gripper_controller")]
    assert closing < attach < opening  # held once the closing motion ended
    detach = log.index("detach box1 yumi_tcp_l")
    assert attach < detach < opening  # let go when the opening motion starts
    assert stdout.splitlines()[0].endswith("holding true")
    assert stdout.splitlines()[1].endswith("holding false")


def test_a_follower_is_carried_along_the_master_path(driver: Path, tmp_path: Path,
                                                     yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "follow")
    assert status == 0, stderr
    (master,) = cartesian(log, "left_arm")
    (follower,) = cartesian(log, "right_arm")
    assert follower[3] == "1e+06"  # one trajectory point per waypoint: joined point by point
    # the master's planned trajectory (the double's: at rest) carries the follower by the
    # relative pose fixed on entry: here the follower stays at its own rest pose
    assert np.allclose(point(follower[5]), rest_pose(yumi, "right_arm")[:3, 3], atol=1e-5)
    goals = [line.split() for line in log if line.startswith("goal ")]
    assert {g[1] for g in goals} == {"left_arm_controller", "right_arm_controller"}
    assert len({g[2] for g in goals}) == 1  # one trajectory, split over both controllers


def test_a_together_step_ends_together(driver: Path, tmp_path: Path, yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "together")
    assert status == 0, stderr
    goals = [line.split() for line in log if line.startswith("goal ")]
    left = [g for g in goals if g[1] == "left_arm_controller"]
    right = [g for g in goals if g[1] == "right_arm_controller"]
    assert len(left) == len(right) == 2
    # step 1: one start stamp; the short joint motion (the double: 0.05 s) is stretched to
    # the long arc's duration
    assert left[0][2] == right[0][2]
    assert float(right[0][4]) > 1.0 and left[0][4] == right[0][4], (left, right)
    # step 2 (issued left, right after both of step 1): its own common stamp, later
    assert left[1][2] == right[1][2] and float(left[1][2]) > float(left[0][2])
    assert left[1][4] == right[1][4] == "0.05"


def test_a_together_block_with_uneven_steps_is_a_run_time_error(driver: Path, tmp_path: Path,
                                                                 yumi: RobotModel) -> None:
    status, _, stderr, _ = run(driver, tmp_path, yumi, "uneven")
    assert status == 1
    assert (f"{PROGRAM}:26:1: error: the components of this together block issued different "
            "numbers of motions (left_arm 2, right_arm 1); each must issue the same "
            "[together-count]") in stderr, stderr


def test_a_one_way_sync_holds_only_its_own_components(driver: Path, tmp_path: Path,
                                                      yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "oneway", RESULT_DELAY="0.3")
    assert status == 0, stderr
    events = [" ".join(line.split()[:2]) for line in log if line.startswith(("goal ", "result "))]
    # right_arm waits for left_arm's first motion; left_arm's second waits for nothing of right
    assert events.index("goal right_arm_controller") > events.index("result left_arm_controller")
    second_left = [i for i, e in enumerate(events) if e == "goal left_arm_controller"][1]
    assert second_left < events.index("result right_arm_controller"), events


def test_every_ros_package_the_executor_includes_is_a_dependency() -> None:
    """The headers of the MoveIt executor include only what package.xml and CMake declare."""
    # moveit/<directory>/ -> the package that installs it
    provider = {"move_group_interface": "moveit_ros_planning_interface",
                "planning_scene_interface": "moveit_ros_planning_interface"}
    included: set[str] = set()
    for path, text in runtime_headers().items():
        if Path(path).name.startswith("moveit_"):
            for top, sub in re.findall(r"^#include <(\w+)/(\w+)", text, flags=re.MULTILINE):
                included.add(provider.get(sub, "moveit_core") if top == "moveit" else top)
    included -= {"Eigen"}  # found by find_package(Eigen3), not a ROS package
    assert included == set(ROS_DEPENDENCIES), included ^ set(ROS_DEPENDENCIES)
    for header in included - {"moveit_ros_planning_interface", "moveit_core"}:
        assert (ROS_API / header).is_dir(), header  # the fixture declares what is included


def test_a_part_b_program_builds_as_a_moveit_package(tmp_path: Path, yumi: RobotModel) -> None:
    """`rdsl build --backend cpp` (executor moveit) no longer refuses Part B: the package of a
    program with objects, locate and contactMove has the executor's Part B headers and the
    ROS dependencies they include (test_cpp_moveit.py compiles every such example)."""
    path = HERE.parents[2] / "examples" / "stenmark" / "WorkspaceMajLego.rdsl"
    _, program = compile_program(path, yumi)
    assert program is not None and program.objects
    get_backend("cpp").build(program, yumi, tmp_path / "pkg", BuildOptions(executor="moveit"))
    include = tmp_path / "pkg" / "include" / "rdsl_runtime"
    assert {"moveit_paths.hpp", "moveit_world.hpp"} <= {p.name for p in include.iterdir()}
    (source_file,) = [p for p in (tmp_path / "pkg" / "src").glob("*.cpp") if p.name != "main.cpp"]
    source = source_file.read_text()
    assert "robot.gripper_links[\"left_gripper\"]" in source
    manifest = (tmp_path / "pkg" / "package.xml").read_text()
    assert all(f"<depend>{d}</depend>" in manifest for d in ("tf2_ros", "shape_msgs"))


def test_move_via_is_one_trajectory_that_does_not_stop_at_the_vias(driver: Path, tmp_path: Path,
                                                                   yumi: RobotModel) -> None:
    status, _, stderr, log = run(driver, tmp_path, yumi, "via")
    assert status == 0, stderr
    # the planner's IK of each via and of the target: one plan each
    assert sum(line == "plan-begin left_arm" for line in log) == 3
    # their joint waypoints as one RobotTrajectory, timed by TOTG with setSpeed's scaling and
    # the path tolerance that keeps the TCP within 1 mm of each via
    totg = [line.split() for line in log if line.startswith("totg ")]
    assert totg == [["totg", "left_arm", "waypoints", "4", "tolerance", "0.000300",
                     "scaling", "0.5", "1"]]
    # executed as one goal: start, two vias, target, moving at both vias
    trajectories = [line.split() for line in log if line.startswith("trajectory ")]
    assert len(trajectories) == 1, log
    assert trajectories[0][2:] == ["points", "4", "stops", "0"]
