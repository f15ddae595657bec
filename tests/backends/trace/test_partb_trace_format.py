"""The Part B keys of the trace JSON (docs/language.md B7, docs/design.md): written only where
they apply, so a Part A trace keeps its keys; read back and checked."""

from __future__ import annotations

import json

import pytest

from rdsl.backends.trace_format import (
    Trace,
    TraceEvent,
    TraceFormatError,
    TraceMotion,
    TraceObject,
    TraceSync,
    dumps,
    loads,
    trace_to_json,
)

PART_A_MOTION_KEYS = ["id", "component", "kind", "line", "col", "joints", "target_joints",
                      "target_pose", "reached_pose", "start", "end", "after", "planned_start",
                      "planned_end"]


def motion(id_: int, kind: str = "moveTo", **extra: object) -> TraceMotion:
    return TraceMotion(id_, "left_arm", kind, 1, 1, ("j",), (0.0,), None, None, 0.0, 1.0,
                       (), 0.0, 1.0, **extra)  # type: ignore[arg-type]


def test_a_part_a_trace_has_only_the_part_a_keys() -> None:
    trace = Trace("yumi", "unit", 1.0, (motion(0),), (TraceSync(2, ("left_arm",), 1.0),),
                  (TraceEvent(1.0, "time-limit", 3, message="m"),))
    data = trace_to_json(trace)
    assert list(data) == ["robot", "time_model", "makespan", "motions", "syncs", "events"]
    assert list(data["motions"][0]) == PART_A_MOTION_KEYS
    assert list(data["syncs"][0]) == ["line", "components", "time"]
    assert list(data["events"][0]) == ["time", "kind", "line", "message"]


def part_b() -> Trace:
    lego = TraceObject("lego", "box", (0.02, 0.02, 0.04), False, (0.3, 0, 0, 0, 0, 0),
                       (0.3, 0.1, 0, 0, 0, 0))
    return Trace(
        "yumi", "model", 1.0,
        (motion(0, step=1), motion(1, master=0, kind="follow"),
         motion(2, kind="moveVia", via_poses=((0.1, 0.2, 0.3, 0.0, 0.0, 0.0),))),
        (TraceSync(2, ("left_arm",), 1.0, ("right_arm",)),),
        (TraceEvent(1.0, "contact", 3, component="left_arm", object="lego",
                    point=(0.3, 0.0, 0.02)),
         TraceEvent(1.0, "print", 4, text="hello"),
         TraceEvent(0.5, "grasp", 5, component="left_gripper", object="lego")),
        objects=(lego,))


def test_part_b_keys_are_written_and_read_back() -> None:
    data = json.loads(dumps(part_b()))
    assert list(data) == ["robot", "time_model", "makespan", "motions", "syncs", "objects",
                          "events"]
    assert data["motions"][0]["step"] == 1 and data["motions"][1]["master"] == 0
    assert data["motions"][2]["via_poses"] == [[0.1, 0.2, 0.3, 0.0, 0.0, 0.0]]
    assert data["syncs"][0]["after"] == ["right_arm"]
    assert data["events"][0] == {"time": 1.0, "kind": "contact", "line": 3,
                                 "component": "left_arm", "object": "lego",
                                 "point": [0.3, 0.0, 0.02], "force": None}
    assert data["events"][1] == {"time": 1.0, "kind": "print", "line": 4, "text": "hello"}
    assert data["objects"][0]["final_pose"] == [0.3, 0.1, 0, 0, 0, 0]
    assert loads(dumps(part_b())) == part_b()


@pytest.mark.parametrize(("edit", "message"), [
    (lambda d: d["objects"][0].update(shape="sphere"), "trace.objects[0].shape: expected box"),
    (lambda d: d["objects"][0].update(fixed=1), "trace.objects[0].fixed: expected true or false"),
    (lambda d: d["motions"][0].update(step="1"), "trace.motions[0].step: expected an integer"),
    (lambda d: d["events"][0].update(point=[1, 2]), "trace.events[0].point: expected 3 numbers"),
    (lambda d: d["events"][1].update(colour="red"), "trace.events[1]: unknown field 'colour'"),
])
def test_bad_part_b_fields_are_named(edit: object, message: str) -> None:
    data = trace_to_json(part_b())
    edit(data)  # type: ignore[operator]
    with pytest.raises(TraceFormatError, match=message.replace("[", r"\[").replace("]", r"\]")):
        loads(json.dumps(data))


def test_physics_samples_are_written_read_back_and_checked() -> None:
    rows = ((0.0, 0.3, 0.0, 0.2, 3.14, 0.0, 0.0), (0.05, 0.31, 0.0, 0.2, 3.14, 0.0, 0.0))
    trace = Trace("yumi", "physics", 1.0, (motion(0, kind="moveLinear", samples=rows),))
    data = trace_to_json(trace)
    assert list(data["motions"][0]) == [*PART_A_MOTION_KEYS, "samples"]
    assert loads(dumps(trace)) == trace
    data["motions"][0]["samples"][1] = [0.05, 0.31, 0.0]
    with pytest.raises(TraceFormatError, match=r"motions\[0\]\.samples\[1\]: expected 7"):
        loads(json.dumps(data))
