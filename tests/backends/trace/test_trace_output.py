"""Trace JSON (write, read, validate), the timeline SVG and the terminal summary."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import attrs
import pytest

from rdsl.backends.compare import IK_JOINT_TOL, trace_differences
from rdsl.backends.summary import render_summary
from rdsl.backends.timeline import timeline_svg, write_timeline
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import (
    Trace,
    TraceEvent,
    TraceFormatError,
    TraceMotion,
    dumps,
    loads,
    read_trace,
    trace_to_json,
    write_trace,
)
from tests.backends.trace_builders import (
    cv,
    jv,
    move,
    num,
    program,
    repeat,
    state,
    sync,
    unit_planner,
)

SVG = "{http://www.w3.org/2000/svg}"


def sample() -> Trace:
    prog = program(
        state("left_gripper", "open", 1),
        move("left_arm", cv(0.4, 0.2, 0.25, 180, 0, 90), 2),
        move("right_arm", jv(0, -130, -135, 30, 0, 40, 0), 3),
        sync("left_arm", "left_gripper", "right_arm", line=4),
        repeat(num(2), move("both_arms", jv(*[0] * 14), 6), line=5),
    )
    return run_trace(prog, unit_planner()).trace


def test_json_has_the_documented_shape() -> None:
    data = json.loads(dumps(sample()))
    assert list(data) == ["robot", "time_model", "makespan", "motions", "syncs", "events"]
    assert data["makespan"] == 3.0
    first = data["motions"][1]
    assert list(first) == ["id", "component", "kind", "line", "col", "joints", "target_joints",
                           "target_pose", "reached_pose", "start", "end", "after",
                           "planned_start", "planned_end"]
    assert first["target_joints"] is None and len(first["target_pose"]) == 6
    assert data["motions"][4]["after"] == [3]
    assert data["syncs"] == [{"line": 4, "components": ["left_arm", "left_gripper", "right_arm"],
                              "time": 1.0}]


def test_json_round_trip(tmp_path: Path) -> None:
    trace = sample()
    assert loads(dumps(trace)) == trace
    path = tmp_path / "trace.json"
    write_trace(trace, path)
    assert read_trace(path) == trace
    with_event = Trace(trace.robot, "physics", trace.makespan, trace.motions, trace.syncs,
                       (TraceEvent(1.3, "collision", 2, ("link_a", "link_b")),))
    assert loads(dumps(with_event)) == with_event


@pytest.mark.parametrize(("edit", "message"), [
    (lambda d: d.pop("robot"), "trace: missing field 'robot'"),
    (lambda d: d.update(time_model="wall"), "trace.time_model: expected unit or model"),
    (lambda d: d["motions"][1].update(start="soon"), "trace.motions[1].start: expected a "
                                                     "finite number"),
    (lambda d: d["motions"][1].update(after=[4]), "trace.motions[1].after[0]: 4 is not the id"),
    (lambda d: d["motions"][2].update(id=0), "trace.motions[2].id: motion id 0 appears twice"),
    (lambda d: d["motions"][0].update(target_joints=[1.0, 2.0]),
     "trace.motions[0].target_joints: expected 1 numbers"),
    (lambda d: d["syncs"][0].update(extra=1), "trace.syncs[0]: unknown field 'extra'"),
    (lambda d: d["motions"][3].update(end=-1.0), "trace.motions[3]: a motion cannot end before"),
])
def test_validation_names_the_field(edit: object, message: str) -> None:
    data = trace_to_json(sample())
    edit(data)  # type: ignore[operator]
    with pytest.raises(TraceFormatError) as info:
        loads(json.dumps(data))
    assert str(info.value).startswith(message)


def test_unreadable_files_are_format_errors(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{not json", encoding="utf-8")
    with pytest.raises(TraceFormatError, match="bad.json: trace: not JSON"):
        read_trace(bad)
    with pytest.raises(TraceFormatError, match="cannot read"):
        read_trace(tmp_path / "missing.json")


def test_timeline_is_well_formed_svg_with_one_bar_per_motion(tmp_path: Path) -> None:
    trace = sample()
    root = ET.fromstring(timeline_svg(trace))
    assert root.tag == f"{SVG}svg"
    bars = root.findall(f".//{SVG}rect[@class='motion']")
    assert len(bars) == len(trace.motions) == 5
    groups = root.findall(f".//{SVG}g[@class='motion']")
    labels = [text.text for g in groups for text in g.findall(f"{SVG}text[@class='chain']")]
    assert labels == ["L1", "L2", "L3", "L6", "L6"]
    rows = [t.text for t in root.findall(f".//{SVG}text[@class='component']")]
    assert rows == ["left_gripper", "left_arm", "right_arm", "both_arms"]
    (barrier,) = root.findall(f".//{SVG}line[@class='sync']")
    # the sync line sits at its release time (1 s), as far right as the bars that end there
    first = bars[0]
    assert float(barrier.get("x1", "nan")) == pytest.approx(
        float(first.get("x", "nan")) + float(first.get("width", "nan")))
    path = tmp_path / "t.svg"
    write_timeline(trace, path, components=["left_arm", "right_arm", "left_gripper",
                                            "right_gripper", "both_arms"])
    ordered = ET.parse(path).getroot().findall(f".//{SVG}text[@class='component']")
    assert [t.text for t in ordered][:2] == ["left_arm", "right_arm"]


def test_empty_trace_timeline_and_summary() -> None:
    empty = run_trace(program(), unit_planner()).trace
    assert ET.fromstring(timeline_svg(empty)).findall(f".//{SVG}rect[@class='motion']") == []
    assert "0 motions, 0 syncs" in render_summary(empty)


def test_summary_lists_every_component_with_its_busy_time() -> None:
    text = render_summary(sample(), width=120)
    assert "makespan 3.000 s" in text
    lines = {line.split("│")[1].strip(): line for line in text.splitlines() if "│" in line}
    assert lines["both_arms"].split("│")[2].strip() == "2"  # two motions
    assert lines["both_arms"].split("│")[3].strip() == "2.000"
    assert lines["left_arm"].split("│")[6].strip() == "33%"
    assert "5 motions, 1 syncs, 0 events" in text


def test_summary_headers_are_not_eaten_as_markup() -> None:
    header = next(line for line in render_summary(sample(), width=120).splitlines()
                  if "component" in line)
    assert "busy (s)" in header and "last end (s)" in header


def test_trace_differences_compare_poses_as_poses() -> None:
    trace = sample()
    assert trace_differences(trace, trace) == []
    moved = trace.motions[1]
    assert moved.target_pose is not None
    x, y, z, roll, pitch, yaw = moved.target_pose
    # the same rotation spelt differently (roll pi == roll -pi) is no difference
    same = attrs.evolve(moved, target_pose=(x, y, z, roll - 2 * math.pi, pitch, yaw))
    later = attrs.evolve(trace.motions[2], start=0.5, end=1.5, after=(0,))
    other = attrs.evolve(trace, motions=(trace.motions[0], same, later, *trace.motions[3:]))
    assert trace_differences(trace, other) == [
        "motion 2 (right_arm, line 3): after () != (0,)",
        "motion 2 (right_arm, line 3): start 0 != 0.5",
        "motion 2 (right_arm, line 3): end 1 != 1.5",
    ]
    rotated = attrs.evolve(moved, target_pose=(x, y, z, roll, pitch, yaw + 0.01))
    fewer = attrs.evolve(trace, motions=(trace.motions[0], rotated), syncs=())
    diffs = trace_differences(trace, fewer)
    assert diffs[0] == "5 motions != 2" and "target_pose" in diffs[1]
    assert diffs[-1] == "1 syncs != 0"


def test_ik_joint_targets_are_compared_within_the_ik_tolerance() -> None:
    trace = sample()
    moved = trace.motions[1]  # a Cartesian motion (it has a target pose)
    joint = next(m for m in trace.motions if m.target_pose is None and m.target_joints)
    assert moved.target_pose is not None and joint.target_joints is not None

    def shifted(motion: TraceMotion, by: float) -> TraceMotion:
        joints = motion.target_joints or (0.0,) * len(motion.joints)
        return attrs.evolve(motion, target_joints=tuple(v + by for v in joints))

    def differences(motion: TraceMotion, by: float) -> list[str]:
        expected = attrs.evolve(trace, motions=tuple(
            shifted(m, 0.0) if m.id == motion.id else m for m in trace.motions))
        actual = attrs.evolve(trace, motions=tuple(
            shifted(m, by) if m.id == motion.id else m for m in trace.motions))
        return trace_differences(expected, actual)

    assert differences(moved, 0.5 * IK_JOINT_TOL) == []  # two IK solvers: within 1e-6
    assert len(differences(moved, 2 * IK_JOINT_TOL)) == 1
    assert len(differences(joint, 0.5 * IK_JOINT_TOL)) == 1  # a JVector: within 1e-9
