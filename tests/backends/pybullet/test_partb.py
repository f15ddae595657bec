"""Part B in PyBullet (docs/language.md B3-B7), on short programs run through the front end:
objects as bodies with gravity, grasp and release by the B5 rule, contact by measured force,
the simulated state read back by getters and `locate`, collisions with objects, `together`,
the measured `samples` of the trace, and the objects in the pictures (real PyBullet, DIRECT).

The programs start in the YuMi's `ready` state: from `home` the first joint-space move of an
arm sweeps its fingers through a table at z = 0 (a collision, B5)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from PIL import Image

from rdsl.backends.registry import BuildOptions, RunOptions, get_backend
from rdsl.backends.trace_format import Trace, TraceEvent, dumps, loads
from rdsl.robots.model import RobotModel
from rdsl.running import RunOutcome, compile_program, run_file

READY = RunOptions(start_state="ready")
TABLE = "Object table = fixedBox([0.40, 0, -0.02, 0, 0, 0], 0.60, 0.90, 0.04)\n"

PICK = """left_arm is Arm
""" + TABLE + """Object cube = box([0.40, 0.15, 0.015, 0, 0, 0], 0.03, 0.03, 0.03)

left_gripper.open()
left_arm.moveTo([0.40, 0.15, 0.10, 180, 0, 0])
left_arm.moveLinear([0.40, 0.15, 0.015, 180, 0, 0])
sync [left_arm left_gripper]
left_gripper.close()
sync [left_arm left_gripper]
print("holding: ", left_gripper.holding())
left_arm.moveLinear([0.40, 0.15, 0.10, 180, 0, 0])
left_arm.moveLinear([0.40, 0.25, 0.045, 180, 0, 0])
sync [left_arm left_gripper]
left_gripper.open()
sync [left_arm left_gripper]
print("holding: ", left_gripper.holding())
left_arm.moveLinear([0.40, 0.25, 0.12, 180, 0, 0])
print("cube at ", locate(cube))
"""

PRESS = """left_arm is Arm
""" + TABLE + """Object block = fixedBox([0.40, 0.15, 0.03, 0, 0, 0], 0.06, 0.06, 0.06)

left_gripper.close()
left_arm.moveTo([0.40, 0.15, 0.12, 180, 0, 0])
left_arm.contactMove([0.40, 0.15, 0.02, 180, 0, 0], 5)
print("pressed: ", left_arm.contact())
left_arm.moveLinear([0.40, 0.15, 0.15, 180, 0, 0])
left_arm.contactMove([0.40, 0.15, 0.20, 180, 0, 0])
print("above: ", left_arm.contact())
"""

WALL = """left_arm is Arm
Object wall = fixedBox([0.40, 0.20, 0.15, 0, 0, 0], 0.20, 0.01, 0.20)

left_arm.moveTo([0.40, 0.30, 0.15, 180, 0, 0])
left_arm.moveLinear([0.40, 0.10, 0.15, 180, 0, 0])
print("through at ", left_arm.getPosition())
"""

TOGETHER = """left_arm is Arm
right_arm is Arm

left_arm.moveTo([0.40, 0.20, 0.15, 180, 0, 0])
right_arm.moveTo([0.40, -0.20, 0.15, 180, 0, 0])
together [left_arm right_arm]
    left_arm.moveLinear([0.40, 0.20, 0.30, 180, 0, 0])
    right_arm.moveLinear([0.40, -0.20, 0.18, 180, 0, 0])
"""


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / f"{name}.rdsl"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("partb")


def run(folder: Path, yumi: RobotModel, name: str, text: str, backend: str = "pybullet",
        options: RunOptions = READY) -> RunOutcome:
    outcome = run_file(write(folder, name, text), yumi, backend, options)
    assert outcome.trace is not None
    return outcome


def events(trace: Trace, *kinds: str) -> list[TraceEvent]:
    return [e for e in trace.events if e.kind in kinds]


@pytest.fixture(scope="module")
def pick(folder: Path, yumi: RobotModel) -> tuple[Trace, Trace]:
    """The pick-and-drop program in the trace model and in the simulator."""
    model = run(folder, yumi, "pick", PICK, "trace", RunOptions(time_model="model",
                                                                  start_state="ready"))
    simulated = run(folder, yumi, "pick", PICK)
    assert not model.failed and not simulated.failed, simulated.diagnostics
    assert model.trace is not None and simulated.trace is not None
    return model.trace, simulated.trace


def test_grasp_and_release_happen_when_the_gripper_motions_end_and_start(
        pick: tuple[Trace, Trace]) -> None:
    _, trace = pick
    grasp, release = events(trace, "grasp"), events(trace, "release")
    assert [(e.component, e.object) for e in grasp + release] == [
        ("left_gripper", "cube"), ("left_gripper", "cube")]
    grippers = [m for m in trace.motions if m.component == "left_gripper"]
    closing, opening = grippers[1], grippers[2]
    assert grasp[0].time == pytest.approx(closing.end, abs=1e-9)
    assert release[0].time == pytest.approx(opening.start, abs=1e-9)
    texts = [e.text for e in events(trace, "print")]
    assert texts[:2] == ["holding: true", "holding: false"]


def test_a_released_cube_falls_and_locate_reads_where_it_lies(
        pick: tuple[Trace, Trace]) -> None:
    model, trace = pick
    # let go 3 cm above the table: the trace model (no gravity) keeps it there, the
    # simulation drops it onto the table (centre 1.5 cm up)
    assert model.objects[1].final_pose[2] == pytest.approx(0.045, abs=1e-3)
    cube = trace.objects[1]
    assert cube.name == "cube" and not cube.fixed
    assert cube.final_pose[2] == pytest.approx(0.015, abs=2e-3)
    assert np.hypot(cube.final_pose[0] - 0.40, cube.final_pose[1] - 0.25) < 0.01
    printed = events(trace, "print")[-1].text
    assert printed is not None
    located = re.search(r"\[(.*)\]", printed)
    assert located is not None
    z = float(located.group(1).split(", ")[2])
    assert z == pytest.approx(0.015, abs=2e-3)
    # the clock of the print is when locate's wait ended in simulation
    assert events(trace, "print")[-1].time == pytest.approx(trace.motions[-1].end, abs=1e-9)


def test_every_chain_motion_carries_its_measured_tcp_samples(
        pick: tuple[Trace, Trace], yumi: RobotModel) -> None:
    _, trace = pick
    for m in trace.motions:
        if m.component != "left_arm":
            assert m.samples is None
            continue
        assert m.samples is not None and len(m.samples) >= 2
        times = [s[0] for s in m.samples]
        assert times[0] == pytest.approx(m.start) and times[-1] == pytest.approx(m.end)
        assert max(np.diff(times)) <= 0.05 + 1e-9
        assert m.reached_pose is not None
        assert np.allclose(m.samples[-1][1:4], m.reached_pose[:3], atol=1e-9)
    line = next(m for m in trace.motions if m.kind == "moveLinear")
    assert line.samples is not None
    # the straight path down: x and y stay, measured
    xy = np.array([s[1:3] for s in line.samples])
    assert np.abs(xy - [0.40, 0.15]).max() < 1e-3
    assert loads(dumps(trace)) == trace  # samples survive the JSON


def test_contact_move_stops_on_the_measured_force(folder: Path, yumi: RobotModel) -> None:
    outcome = run(folder, yumi, "press", PRESS)
    assert not outcome.failed, outcome.diagnostics
    trace = outcome.trace
    assert trace is not None
    (contact,) = events(trace, "contact")
    (missed,) = events(trace, "no-contact")
    assert (contact.component, contact.object) == ("left_arm", "block")
    assert contact.force is not None and contact.force >= 5.0
    assert contact.point is not None and contact.point[2] == pytest.approx(0.06, abs=2e-3)
    assert contact.message is not None
    past = re.search(r"([\d.]+) mm past the first touch", contact.message)
    assert past is not None and float(past.group(1)) < 2.0
    press = next(m for m in trace.motions if m.kind == "contactMove")
    assert press.end - contact.time < 0.1  # it stopped there, not at its target
    assert missed.component == "left_arm"
    assert [e.text for e in events(trace, "print")] == ["pressed: true", "above: false"]


HOLD_DOWN = """left_arm is Arm
""" + TABLE + """Object parcel = box([0.40, 0.15, 0.04, 0, 0, 0], 0.16, 0.24, 0.08)

left_arm.moveTo([0.40, 0.15, 0.16, 180, 0, 90])
left_gripper.open()
left_arm.contactMove([0.40, 0.15, 0.04, 180, 0, 90])
print("held down: ", left_arm.contact())
left_arm.moveLinear([0.40, 0.15, 0.16, 180, 0, 90])
"""


def test_a_hand_holding_down_after_its_contact_is_no_collision(folder: Path,
                                                                yumi: RobotModel) -> None:
    """A contactMove that stopped on contact holds there until its end, pressing a little
    deeper into the movable parcel than at the first touch: still that contactMove (B5),
    so with the default "stop" the run goes on (sidefold1's left hand)."""
    outcome = run(folder, yumi, "hold_down", HOLD_DOWN)
    assert not outcome.failed, [d.message for d in outcome.diagnostics]
    trace = outcome.trace
    assert trace is not None and not events(trace, "collision")
    (contact,) = events(trace, "contact")
    assert (contact.component, contact.object) == ("left_arm", "parcel")
    assert [e.text for e in events(trace, "print")] == ["held down: true"]


def test_an_arm_through_a_fixed_object_is_a_collision(folder: Path, yumi: RobotModel) -> None:
    stopped = run(folder, yumi, "wall", WALL)
    assert stopped.failed
    error = stopped.diagnostics[-1]
    assert error.code == "collision" and error.span.line == 5
    assert "the object wall" in error.message
    # the collision happened while the getter waited: the run ends there, nothing printed
    assert stopped.trace is not None and not events(stopped.trace, "print")
    assert stopped.trace.failure is not None and stopped.trace.failure.line == 5
    warned = run(folder, yumi, "wall", WALL, options=RunOptions(start_state="ready",
                                                                on_collision="warn"))
    assert not warned.failed
    assert warned.trace is not None and len(warned.trace.motions) == 2
    assert any(e.kind == "collision" and e.object == "wall" for e in warned.trace.events)
    assert any(d.code == "collision" for d in warned.diagnostics)
    (line,) = [e.text or "" for e in events(warned.trace, "print")]
    measured = re.search(r"\[(.*)\]", line)  # the measured TCP, not the target exactly
    assert line.startswith("through at ") and measured is not None
    assert np.allclose([float(v) for v in measured.group(1).split(", ")[:3]],
                       [0.40, 0.10, 0.15], atol=1e-3)


def test_together_motions_start_and_end_within_one_step(folder: Path,
                                                         yumi: RobotModel) -> None:
    outcome = run(folder, yumi, "together", TOGETHER)
    assert not outcome.failed, outcome.diagnostics
    assert outcome.trace is not None
    left, right = (m for m in outcome.trace.motions if m.step == 1)
    assert left.start == right.start
    assert abs(left.end - right.end) <= 1 / 240 + 1e-9
    assert left.end - left.start > 0.2  # the longer path sets the pace


def test_the_final_picture_shows_the_objects(folder: Path, yumi: RobotModel,
                                             tmp_path: Path) -> None:
    _, program = compile_program(write(folder, "pick", PICK), yumi)
    assert program is not None
    get_backend("pybullet").build(program, yumi, tmp_path / "out",
                                  BuildOptions(run=READY))
    image = np.asarray(Image.open(tmp_path / "out" / "final.png").convert("RGB"), dtype=int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    orange = (r > 120) & (r - b > 80) & (g > 0.4 * r) & (g < 0.8 * r)  # the movable cube
    assert orange.sum() > 20


FOLLOW = """left_arm is Arm
right_arm is Arm

left_arm.moveTo([0.40, 0.10, 0.20, 180, 0, 0])
right_arm.moveTo([0.40, -0.10, 0.20, 180, 0, 0])
right_arm follows left_arm
    left_arm.moveLinear([0.45, 0.10, 0.25, 180, 0, 0])
    left_arm.moveArc([0.40, 0.15, 0.28, 180, 0, 0], [0.35, 0.10, 0.25, 180, 0, 0])
"""


def test_a_follower_stays_rigid_with_its_master_at_every_sample(folder: Path,
                                                                 yumi: RobotModel) -> None:
    """The follower's and the master's measured TCP samples (taken at the same steps) keep
    their relative pose X within 1 mm and 0.5 degree (B4), along a line and an arc."""
    from rdsl.ir.poses import angular_distance, rpy_to_matrix

    outcome = run(folder, yumi, "follow", FOLLOW)
    assert outcome.trace is not None and not outcome.failed, outcome.diagnostics
    motions = {m.id: m for m in outcome.trace.motions}
    pairs = [(motions[m.master], m) for m in outcome.trace.motions
             if m.kind == "follow" and m.master is not None]
    assert [m.kind for m, _ in pairs] == ["moveLinear", "moveArc"]

    def pose(row: tuple[float, ...]) -> np.ndarray:
        matrix = np.eye(4)
        matrix[:3, :3] = rpy_to_matrix(*row[4:7])
        matrix[:3, 3] = row[1:4]
        return matrix

    for master, follower in pairs:
        assert master.samples is not None and follower.samples is not None
        assert (master.start, master.end) == (follower.start, follower.end)
        assert [s[0] for s in master.samples] == [s[0] for s in follower.samples]
        relative = [np.linalg.inv(pose(a)) @ pose(b)
                    for a, b in zip(master.samples, follower.samples, strict=True)]
        x = relative[0]
        assert np.linalg.norm(x[:3, 3]) == pytest.approx(0.20, abs=1e-3)
        for r in relative:
            assert np.linalg.norm(r[:3, 3] - x[:3, 3]) < 1e-3
            assert np.degrees(angular_distance(r[:3, :3], x[:3, :3])) < 0.5


TOOL = """left_arm is Arm

left_arm.moveTo([0.40, 0.15, 0.20, 180, 0, 0])
left_arm.moveLinear([0.40, 0.15, 0.30, 180, 0, 0])
left_arm.setSpeed(0.25)
left_arm.setTool([0, 0, 0.05, 0, 0, 0])
left_arm.moveLinear([0.40, 0.15, 0.15, 180, 0, 0])
print(left_arm.getPosition())
"""


def test_set_tool_moves_the_tcp_and_set_speed_slows_the_motion(folder: Path,
                                                               yumi: RobotModel) -> None:
    outcome = run(folder, yumi, "tool", TOOL)
    assert outcome.trace is not None and not outcome.failed, outcome.diagnostics
    up, down = (m for m in outcome.trace.motions if m.kind == "moveLinear")
    # the same 10 cm (the TCP is 5 cm further along the tool's z, down, from 0.25 m to
    # 0.15 m), at a quarter of the velocity limits (accelerations are not scaled, B6, as
    # MoveIt's velocity scaling: a short line is slowed by a quarter, as in the trace model)
    assert down.end - down.start > 1.2 * (up.end - up.start)
    assert down.planned_end - down.planned_start > 1.2 * (up.planned_end - up.planned_start)
    assert down.samples is not None
    assert down.samples[0][3] == pytest.approx(0.25, abs=1e-3)
    # getPosition, the samples and reached_pose are the tool's TCP
    (line,) = [e.text or "" for e in events(outcome.trace, "print")]
    values = re.search(r"\[(.*)\]", line)
    assert values is not None
    assert np.allclose([float(v) for v in values.group(1).split(", ")[:3]],
                       [0.40, 0.15, 0.15], atol=1e-3)
    assert down.reached_pose is not None
    assert np.allclose(down.reached_pose[:3], [0.40, 0.15, 0.15], atol=1e-3)
    xy = np.array([s[1:3] for s in down.samples])
    assert np.abs(xy - [0.40, 0.15]).max() < 1e-3


def ready_tcp(yumi: RobotModel) -> np.ndarray:
    """The left arm's TCP (4x4) in the `ready` start state."""
    from rdsl.backends.planning.model_planner import model_planner_for

    planner = model_planner_for(yumi, "ready")
    joints = yumi.groups["left_arm"].joints
    start = yumi.start_configuration("ready")
    pose = planner.tcp_pose("left_arm", tuple(start[j] for j in joints))
    assert pose is not None
    return pose


def grasp_program(tcp: np.ndarray, offset: tuple[float, float, float]) -> str:
    """A 2 cm cube, turned 30 degrees, at the ready left hand's TCP + `offset` (metres, in
    the TCP's frame); the hand (which does not move) closes and says whether it holds it."""
    x, y, z = (tcp[:3, 3] + tcp[:3, :3] @ np.asarray(offset)).tolist()
    return f"""left_arm is Arm
Object cube = box([{x:.5f}, {y:.5f}, {z:.5f}, 0, 0, 30], 0.02, 0.02, 0.02)

left_gripper.close()
print(left_gripper.holding())
"""


@settings(max_examples=6, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(offset=st.tuples(st.floats(-0.016, 0.016), st.floats(-0.016, 0.016),
                        st.floats(-0.004, 0.016)))
@example(offset=(0.0, 0.0, 0.0))  # the TCP at the centre: grasped
@example(offset=(0.018, 0.018, 0.0))  # 25 mm away, beyond every corner (17 mm): not
def test_the_simulator_grasps_exactly_when_the_trace_model_does(
        offset: tuple[float, float, float], folder: Path, yumi: RobotModel) -> None:
    """B5's rule is one decision in every back end: the TCP inside the (turned) cube."""
    text = grasp_program(ready_tcp(yumi), offset)
    model = run(folder, yumi, "grasp", text, "trace", RunOptions(time_model="model",
                                                                   start_state="ready"))
    simulated = run(folder, yumi, "grasp", text,
                    options=RunOptions(start_state="ready", on_collision="warn"))
    assert model.trace is not None and simulated.trace is not None
    said = [[e.text for e in events(t, "print")] for t in (model.trace, simulated.trace)]
    assert said[0] == said[1] and said[0] in (["true"], ["false"])
    assert len(events(simulated.trace, "grasp")) == (said[1] == ["true"])
    if offset == (0.0, 0.0, 0.0):
        assert said[1] == ["true"]
    if offset == (0.018, 0.018, 0.0):
        assert said[1] == ["false"]


def test_rdsl_run_prints_at_the_simulated_clock(folder: Path, capsys: pytest.CaptureFixture[str],
                                                tmp_path: Path) -> None:
    from rdsl.cli import main

    path = write(folder, "press_cli", PRESS)
    code = main(["run", str(path), "--start-state", "ready", "--trace",
                 str(tmp_path / "trace.json")])
    out = capsys.readouterr().out
    assert code == 0
    printed = re.findall(r"^\[(\d+\.\d{3}) s\] (.*)$", out, re.MULTILINE)
    assert [text for _, text in printed] == ["pressed: true", "above: false"]
    trace = loads((tmp_path / "trace.json").read_text(encoding="utf-8"))
    assert trace.time_model == "physics" and trace.objects[1].name == "block"
    stamps = [float(t) for t, _ in printed]
    assert stamps == [pytest.approx(round(e.time, 3), abs=1e-3) for e in events(trace, "print")]
