"""Collisions on the command line: `rdsl run` ends with an error (exit 1) by default, naming
both components, both links, the time and both program lines; `--on-collision warn` reports
a warning and exits 0 (real PyBullet, DIRECT)."""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from rdsl.backends.pybullet.simulator import CollisionChecker
from rdsl.backends.registry import RunOptions
from rdsl.backends.trace_format import read_trace
from rdsl.cli import main
from rdsl.robots.model import RobotModel
from rdsl.running import run_file
from tests.robot_models import model as robot_model

CROSSING = """\
left_arm.moveTo(<-80, -130, 135, 30, 0, 40, 0>)
right_arm.moveTo(<80, -130, -135, 30, 0, 40, 0>)
"""
"""From home, each arm swings joint 1 toward the other arm: the grippers meet."""

MESSAGE = re.compile(
    r"crossing\.rdsl:1:1: error: collision at t = (\d+\.\d{3}) s between left_arm \(link "
    r"(\w+_l), moving: line 1\) and right_arm \(link (\w+_r), moving: line 2\) \[collision\]")


@pytest.fixture()
def crossing(tmp_path: Path) -> Path:
    path = tmp_path / "crossing.rdsl"
    path.write_text(CROSSING, encoding="utf-8")
    return path


def test_rdsl_run_stops_at_a_collision_by_default_with_exit_1(
        crossing: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace_path = tmp_path / "trace.json"
    assert main(["run", str(crossing), "--trace", str(trace_path)]) == 1
    err = capsys.readouterr().err
    found = MESSAGE.search(err)
    assert found, err
    assert "note: right_arm moves here: line 2:1" in err
    trace = read_trace(trace_path)  # the run up to the collision is kept
    (event,) = [e for e in trace.events if e.kind == "collision"]
    assert f"{event.time:.3f}" == found.group(1)
    assert set(event.links or ()) == {found.group(2), found.group(3)}
    assert trace.makespan == pytest.approx(event.time)


def test_rdsl_run_on_collision_warn_reports_and_goes_on_with_exit_0(
        crossing: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace_path = tmp_path / "trace.json"
    code = main(["run", str(crossing), "--on-collision", "warn", "--trace", str(trace_path)])
    assert code == 0
    err = capsys.readouterr().err
    assert "warning: collision at t = " in err and "[collision]" in err
    trace = read_trace(trace_path)
    assert len(trace.motions) == 2 and all(m.end > m.start for m in trace.motions)
    assert sum(e.kind == "collision" for e in trace.events) >= 2
    assert trace.makespan > max(e.time for e in trace.events if e.kind == "collision")


def test_rdsl_build_pybullet_stops_at_a_collision_by_default(
        crossing: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["build", str(crossing), "--backend", "pybullet", "-o", str(out)]) == 1
    assert MESSAGE.search(capsys.readouterr().err)
    assert (out / "trace.json").is_file()


def _named_states(model: RobotModel) -> Iterator[tuple[str, dict[str, float]]]:
    """Every arm state of the robot with every combination of gripper states over it."""
    hands = [name for name, group in model.groups.items() if "close" in group.states]
    poses = sorted({s for g in model.groups.values() for s in g.states} - {"open", "close"})
    for pose in poses:
        for combo in itertools.product(("open", "close"), repeat=len(hands)):
            values = model.start_configuration(pose)
            for hand, state in zip(hands, combo, strict=True):
                values.update(model.groups[hand].states[state])
            yield f"{pose} {combo}", values


@pytest.mark.parametrize("robot", ["yumi", "panda"])
def test_no_enabled_pair_touches_in_the_named_states(robot: str) -> None:
    """Home and ready with the grippers open or closed (the YuMi's opened fingers clear its
    body in home): nothing the checker reports, so nothing a run would stop for."""
    model = robot_model(robot)
    states = list(_named_states(model))
    assert len(states) == (8 if robot == "yumi" else 4)
    with CollisionChecker(model) as checker:
        assert {name: checker.contacts(values) for name, values in states} == {
            name: set() for name, _ in states}
        if robot == "yumi":  # the fingers and the body are checked, and they do not touch
            checked = {frozenset(pair) for pair in checker.checked}
            assert {frozenset(("gripper_l_finger_r", "yumi_body")),
                    frozenset(("gripper_r_finger_l", "yumi_body"))} <= checked


EXAMPLES = sorted((Path(__file__).resolve().parents[3] / "examples").glob("*.rdsl"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_no_enabled_pair_touches_at_the_examples_targets(path: Path) -> None:
    """Every state the examples' motions arrive in (planned with the trace back end)."""
    model = robot_model("panda" if path.read_text().startswith("// robot: panda") else "yumi")
    outcome = run_file(path, model, "trace", RunOptions())
    assert outcome.trace is not None and not outcome.failed
    values = model.start_configuration()
    touching = []
    with CollisionChecker(model) as checker:
        for motion in sorted(outcome.trace.motions, key=lambda m: (m.end, m.id)):
            assert motion.target_joints is not None
            values.update(zip(motion.joints, motion.target_joints, strict=True))
            touching += [(motion.line, pair) for pair in checker.contacts(values)]
    assert touching == []
