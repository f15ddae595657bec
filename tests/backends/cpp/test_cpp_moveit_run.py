"""The MoveIt executor run here, on a test double of ROS 2 and MoveIt
(tests/backends/cpp/simulated_ros/simulated_ros.cpp: definitions of the fixture API that
behave as upstream does in the cases below). What is tested is the executor's own logic:
an exception of MoveIt in a worker is a run-time error, not a terminate; a controller that
never answers times out and the active goals are cancelled; one plan() at a time; motions
that start together share one header.stamp and are planned against each other's end states;
a component's next motion is planned while its previous one executes."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from rdsl.backends.cpp import build_cpp
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.harness import CXXFLAGS, eigen

HERE = Path(__file__).resolve().parent
PROGRAM = HERE / "programs_moveit" / "two_arms.rdsl"
SIMULATED = HERE / "simulated_ros" / "simulated_ros.cpp"
ROS_API = HERE / "fixtures" / "ros2_api"


@pytest.fixture(scope="module")
def executable(tmp_path_factory: pytest.TempPathFactory, yumi: RobotModel) -> Path:
    _, program = compile_program(PROGRAM, yumi)
    assert program is not None
    package = tmp_path_factory.mktemp("moveit") / "pkg"
    build_cpp(program, yumi, package)
    exe = package / "rdsl_program"
    sources = [str(p) for p in sorted((package / "src").glob("*.cpp"))]
    built = subprocess.run(["g++", *CXXFLAGS, "-pthread", "-I", str(ROS_API), "-I",
                            str(package / "include"), "-isystem", str(eigen()), *sources,
                            str(SIMULATED), "-o", str(exe)],
                           capture_output=True, text=True, timeout=600)
    assert built.returncode == 0, built.stderr[:6000]
    return exe


def run(exe: Path, tmp_path: Path, **env: str) -> tuple[int, str, list[str]]:
    log = tmp_path / "ros.log"
    variables = {**os.environ, "RDSL_SIM_LOG": str(log),
                 **{f"RDSL_SIM_{k}": v for k, v in env.items()}}
    done = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120, env=variables)
    lines = log.read_text().splitlines() if log.exists() else []
    return done.returncode, done.stderr, lines


def test_two_arms_plan_one_at_a_time_and_start_together(executable: Path, tmp_path: Path) -> None:
    status, stderr, log = run(executable, tmp_path)
    assert status == 0, stderr
    assert "max-concurrent-plans 1" in log
    goals = [line.split() for line in log if line.startswith("goal ")]
    arms = [g for g in goals if g[1] in ("left_arm_controller", "right_arm_controller")]
    assert [g[1] for g in arms].count("left_arm_controller") == 3
    first = {g[1]: g[2] for g in arms[:2]}
    second = {g[1]: g[2] for g in arms[2:4]}
    # the motions that start together have one stamp, and the second pair a later one
    assert len(first) == 2 and len(set(first.values())) == 1
    assert len(second) == 2 and len(set(second.values())) == 1
    assert float(next(iter(second.values()))) > float(next(iter(first.values())))
    # the arm planned second started from the first's planned end state
    starts = [line for line in log if line.startswith("start-state ")]
    assert any("yumi_joint_1_" in line for line in starts), log


def test_an_exception_of_moveit_is_a_run_time_error(executable: Path, tmp_path: Path) -> None:
    status, stderr, log = run(executable, tmp_path, MISSING_GROUP="right_arm")
    assert status == 1
    assert "terminate" not in stderr
    assert (f"{PROGRAM}:6:1: error: right_arm.moveTo(<0 -130 30 0 40 0 0>): "
            f"Group 'right_arm' was not found. [planning-failed]") in stderr, stderr


def test_a_controller_that_never_answers_times_out_and_goals_are_cancelled(
        executable: Path, tmp_path: Path) -> None:
    status, stderr, log = run(executable, tmp_path, HANG="left_arm_controller",
                              result_timeout_margin="0.5")
    assert status == 1
    assert "the controller 'left_arm_controller' did not complete the motion [planning-failed]" \
        in stderr, stderr
    assert "cancel left_arm_controller" in log


def test_a_motion_no_controller_drives_is_refused(executable: Path, tmp_path: Path) -> None:
    """config/controllers.yaml edited to drop the right arm's controller."""
    status, stderr, _ = run(executable, tmp_path,
                            controller_names="left_arm_controller,left_gripper_controller")
    assert status == 1
    assert (f"{PROGRAM}:6:1: error: right_arm.moveTo(<0 -130 30 0 40 0 0>): no controller "
            f"drives yumi_joint_1_r, yumi_joint_2_r") in stderr, stderr


def test_ctrl_c_cancels_the_active_goals(executable: Path, tmp_path: Path) -> None:
    log = tmp_path / "ros.log"
    env = {**os.environ, "RDSL_SIM_LOG": str(log), "RDSL_SIM_HANG": "right_arm_controller",
           "RDSL_SIM_result_timeout_margin": "60"}
    process = subprocess.Popen([str(executable)], stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (
            log.exists() and "goal right_arm_controller" in log.read_text()):
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "cancel right_arm_controller" in log.read_text().splitlines()
    assert "interrupted; the active goals were cancelled" in stderr


def test_the_next_motion_is_planned_while_the_previous_one_runs(executable: Path,
                                                                tmp_path: Path) -> None:
    status, stderr, log = run(executable, tmp_path, RESULT_DELAY="0.3")
    assert status == 0, stderr
    assert "velocity-scaling left_arm 1.000000" in log  # explicit, not MoveIt's 0.1
    left = [i for i, line in enumerate(log) if line in ("plan-begin left_arm",
                                                         "goal left_arm_controller",
                                                         "result left_arm_controller")
            or line.startswith("goal left_arm_controller ")]
    events = [log[i].split()[0] for i in left]
    # the third motion of the left arm is planned after the second was sent and before its
    # result came back; it starts from the second's planned end (its own joints included)
    assert events[-5:] == ["goal", "plan-begin", "result", "goal", "result"], events
    last_start = [line for line in log if line.startswith("start-state left_arm")][-1]
    assert "yumi_joint_1_l" in last_start
