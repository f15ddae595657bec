"""The parts of `rdsl live` below the servers: literals, playback, and the command's refusals."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rdsl
from rdsl.backends.registry import RunOptions
from rdsl.backends.trace_format import Trace, TraceEvent, TraceMotion, TraceObject
from rdsl.cli import main
from rdsl.ir.poses import cvector_to_matrix
from rdsl.live.jogging import JoggedRobot
from rdsl.live.literals import cvector_text, jvector_text, move_via_text
from rdsl.live.playback import Playback

lengths = st.floats(-2.0, 2.0, allow_nan=False)
angles = st.floats(-180.0, 180.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.tuples(lengths, lengths, lengths, angles, angles, angles))
def test_a_cvector_literal_is_program_text_for_the_same_pose(cvector):
    text = cvector_text(cvector)
    assert rdsl.check(f"CVector p = {text}\n") == []
    written = [float(v) for v in text.strip("[]").split(", ")]
    assert np.allclose(cvector_to_matrix(written), cvector_to_matrix(cvector), atol=1e-3)


def test_jvector_and_move_via_texts():
    assert jvector_text([0.0, -130.0004, 1e-9, 0.01234], [False, False, False, True]) == (
        "<0, -130, 0, 0.0123>")
    assert cvector_text([0.1, -0.0, 0.25, -180.0, 0.004, 90.0]) == "[0.1, 0, 0.25, 180, 0, 90]"
    poses = [(0.3, 0.1, 0.2, 180, 0, 0), (0.35, 0.1, 0.2, 180, 0, 0)]
    call = move_via_text("left_arm", poses)
    assert call == "left_arm.moveVia([0.3, 0.1, 0.2, 180, 0, 0], [0.35, 0.1, 0.2, 180, 0, 0])"
    assert rdsl.check(call + "\n") == []
    assert move_via_text("left_arm", poses[:1]) is None


def motion(mid: int, component: str, joints: tuple[str, ...], targets: tuple[float, ...],
           start: float, end: float) -> TraceMotion:
    return TraceMotion(mid, component, "joint", 1, 1, joints, targets, None, None, start, end,
                       (), start, end)


def test_playback_goes_from_each_motion_start_to_its_target(yumi):
    robot = JoggedRobot(yumi)
    start = yumi.start_configuration()
    j1 = "yumi_joint_1_l"
    trace = Trace("yumi", "model", 3.0, motions=(
        motion(0, "left_arm", (j1,), (0.5,), 0.0, 1.0),
        motion(1, "left_arm", (j1,), (-0.2,), 2.0, 3.0)))
    play = Playback(trace, start, robot.tcp_matrix, {})
    assert play.joints_at(0.0)[j1] == start[j1]
    assert play.joints_at(0.5)[j1] == pytest.approx((start[j1] + 0.5) / 2)
    assert play.joints_at(1.5)[j1] == 0.5
    assert play.joints_at(2.25)[j1] == pytest.approx(0.5 - 0.7 * (0.25 ** 2 * 2.5))
    assert play.joints_at(9.0)[j1] == -0.2
    assert play.joints_at(9.0)["yumi_joint_2_l"] == start["yumi_joint_2_l"]


def test_a_grasped_object_rides_on_its_chain_until_released(yumi):
    robot = JoggedRobot(yumi)
    start = yumi.start_configuration()
    j1 = "yumi_joint_1_l"
    pose = (0.3, 0.2, 0.1, 0.0, 0.0, 0.0)
    trace = Trace("yumi", "model", 3.0, motions=(
        motion(0, "left_arm", (j1,), (0.6,), 1.0, 2.0),),
        objects=(TraceObject("cube", "box", (0.02, 0.02, 0.02), False, pose, pose),),
        events=(TraceEvent(0.5, "grasp", 1, component="left_gripper", object="cube"),
                TraceEvent(2.5, "release", 1, component="left_gripper", object="cube")))
    play = Playback(trace, start, robot.tcp_matrix, {"left_gripper": "left_arm"})
    at_rest = play.objects_at(0.0)["cube"]
    assert np.allclose(at_rest[:3, 3], pose[:3])
    moved = play.objects_at(2.2)["cube"]
    tcp_then, tcp_now = (robot.tcp_matrix("left_arm", play.joints_at(t)) for t in (0.5, 2.2))
    assert np.allclose(np.linalg.inv(tcp_now) @ moved, np.linalg.inv(tcp_then) @ at_rest)
    assert not np.allclose(moved[:3, 3], pose[:3], atol=1e-3)
    assert np.allclose(play.objects_at(3.0)["cube"], moved)  # let go: it stays there


def test_a_missing_file_or_a_bad_option_is_refused_before_serving(tmp_path, capsys):
    assert main(["live", str(tmp_path / "none.rdsl"), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert "none.rdsl:1:1: error: cannot read the file" in err and "Traceback" not in err
    program = tmp_path / "p.rdsl"
    program.write_text("left_arm.home()\n")
    assert main(["live", str(program), "--port", "70000"]) == 2
    assert "--port 70000" in capsys.readouterr().err
    assert main(["live", str(program), "--backend", "pybullet", "--time-model", "unit"]) == 2
    assert "--time-model has no effect" in capsys.readouterr().err
    assert main(["live", str(program), "--start-state", "nap", "--no-browser"]) == 2
    assert "'nap' is no state" in capsys.readouterr().err


def test_a_taken_port_is_exit_2(tmp_path):
    program = tmp_path / "p.rdsl"
    program.write_text("left_arm.home()\n")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = subprocess.run([sys.executable, "-m", "rdsl", "live", str(program),
                               "--no-browser", "--port", str(port)],
                              capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert f"the page port {port} on 127.0.0.1 is not available" in done.stderr
    assert "Traceback" not in done.stderr and "page:" not in done.stdout


def test_without_viser_the_command_says_how_to_install_it(tmp_path):
    program = tmp_path / "p.rdsl"
    program.write_text("left_arm.home()\n")
    script = ("import sys; sys.modules['viser'] = None\n"  # as if it were not installed
              "from rdsl.cli import main\n"
              f"sys.exit(main(['live', {str(program)!r}, '--no-browser', '--port', '0']))\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60, cwd=Path(__file__).resolve().parents[2])
    assert done.returncode == 2
    assert "needs the viser package" in done.stderr and "pip install 'rdsl[live]'" in (
        done.stderr)
    assert "Traceback" not in done.stderr


def test_a_bad_robot_is_a_diagnostic(tmp_path, capsys):
    program = tmp_path / "p.rdsl"
    program.write_text("left_arm.home()\n")
    urdf = tmp_path / "r.urdf"
    urdf.write_text("<robot name='r'><link name='a'/>\n<joint name='j'>\n</robot>\n")
    srdf = tmp_path / "r.srdf"
    srdf.write_text("<robot name='r'/>\n")
    assert main(["live", str(program), "--urdf", str(urdf), "--srdf", str(srdf),
                 "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert f"{urdf}:" in err and "error:" in err and "Traceback" not in err


def test_the_simulator_plays_part_a_and_part_b(tmp_path, yumi):
    from rdsl.live.snapshot import evaluate

    part_a = tmp_path / "a.rdsl"
    part_a.write_text("left_arm.moveTo(<10, -120, 130, 30, 0, 40, 0>)\n")
    simulated = evaluate(part_a, yumi, "pybullet", RunOptions(), 1)
    assert simulated.backend == "pybullet" and simulated.trace is not None
    assert simulated.trace.time_model == "physics" and simulated.diagnostics == ()
    part_b = tmp_path / "b.rdsl"
    part_b.write_text("Object b = box([0.3, 0.2, 0.0, 0, 0, 0], 0.02, 0.02, 0.02)\n"
                      "left_arm.moveTo(<10, -120, 130, 30, 0, 40, 0>)\n")
    played = evaluate(part_b, yumi, "pybullet", RunOptions(), 2)
    assert played.backend == "pybullet" and played.trace is not None
    assert played.trace.time_model == "physics"
    assert [o.name for o in played.objects] == ["b"] and len(played.trace.motions) == 1
