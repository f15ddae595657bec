"""The timeline SVG: legend, rows for the components that move, bars labelled with their call
chain and duration, the failed motion in red; and the trace keys it reads (`calls`,
`failure`), written by the trace interpreter and kept optional in the format."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import attrs
import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.timeline import (
    FAILED,
    LABEL_WIDTH,
    PALETTE,
    call_chain,
    moving_components,
    timeline_svg,
)
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import (
    Trace,
    TraceEvent,
    TraceFailure,
    TraceFormatError,
    dumps,
    loads,
    trace_to_json,
)
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program

SVG = "{http://www.w3.org/2000/svg}"

NESTED = """\
left_arm is Arm
right_arm is Arm

CVector far = [0.2, 0.9, 0.1, 180, 0, 90]

void Arm.reach(CVector at)
    Arm.moveTo(at + [0, 0, 0.10, 0, 0, 0])
    Arm.moveTo(at)

void both(CVector at)
    left_arm.reach(at)

left_gripper.open()
both([0.40, 0.20, 0.10, 180, 0, 90])
right_arm.reach([0.40, -0.20, 0.10, 180, 0, 90])
sync [left_arm right_arm right_gripper]
"""
UNREACHABLE = NESTED + "left_arm.reach(far)\n"


def program_of(source: str, model: RobotModel, tmp_path: Path) -> Program:
    path = tmp_path / "p.rdsl"
    path.write_text(source, encoding="utf-8")
    result, program = compile_program(path, model)
    assert program is not None, result.diagnostics
    return program


def run(source: str, model: RobotModel, tmp_path: Path) -> Trace:
    """The trace of `source` under the `model` time model (which solves IK), also when it
    fails (then the error's trace)."""
    planner = model_planner_for(model)
    try:
        return run_trace(program_of(source, model, tmp_path), planner,
                         start_joints=planner.start).trace
    except RunError as err:
        assert err.trace is not None
        return err.trace


def svg(trace: Trace, components: tuple[str, ...] | None = None) -> ET.Element:
    return ET.fromstring(timeline_svg(trace, components))


# --- the call chains in the trace ----------------------------------------------------------


def test_motions_carry_the_lines_of_the_calls_they_were_issued_in(yumi: RobotModel,
                                                                   tmp_path: Path) -> None:
    trace = run(NESTED, yumi, tmp_path)
    chains = [(m.component, m.line, m.calls) for m in trace.motions]
    assert chains == [("left_gripper", 13, ()),
                      ("left_arm", 7, (11, 14)), ("left_arm", 8, (11, 14)),
                      ("right_arm", 7, (15,)), ("right_arm", 8, (15,))]
    assert trace.failure is None


def test_a_motion_issued_inside_a_called_value_has_that_call_in_its_chain(
        yumi: RobotModel, tmp_path: Path) -> None:
    source = ("CVector lifted(CVector at)\n"
              "    left_gripper.open()\n"
              "    return at + [0, 0, 0.1, 0, 0, 0]\n"
              "left_arm.moveTo(lifted([0.40, 0.20, 0.10, 180, 0, 90]))\n")
    trace = run(source, yumi, tmp_path)
    assert [(m.line, m.calls) for m in trace.motions] == [(2, (4,)), (4, ())]


def test_an_unreachable_pose_is_the_traces_failure_at_the_time_it_would_start(
        yumi: RobotModel, tmp_path: Path) -> None:
    trace = run(UNREACHABLE, yumi, tmp_path)
    failure = trace.failure
    assert failure is not None
    assert (failure.component, failure.line, failure.col, failure.calls, failure.code) == \
        ("left_arm", 7, 5, (17,), "unreachable-pose")
    # it waited for the sync over both arms: it would have started when both had arrived
    assert failure.after == (2, 4)
    assert failure.time == pytest.approx(max(m.end for m in trace.motions if m.id in (2, 4)))
    assert "not reachable" in failure.message and "in reach" not in failure.message


# --- the trace format keeps them optional ---------------------------------------------------


def test_calls_and_failure_round_trip_and_are_optional(yumi: RobotModel,
                                                       tmp_path: Path) -> None:
    trace = run(UNREACHABLE, yumi, tmp_path)
    assert loads(dumps(trace)) == trace
    data = trace_to_json(trace)
    assert data["failure"]["calls"] == [17] and data["motions"][1]["calls"] == [11, 14]
    assert "calls" not in data["motions"][0]  # issued at the top level: no key
    # a trace without them (the C++ trace executor's) is read as before
    del data["failure"]
    for motion in data["motions"]:
        motion.pop("calls", None)
    plain = loads(json.dumps(data))
    assert plain.failure is None and all(m.calls == () for m in plain.motions)


@pytest.mark.parametrize(("path", "value", "message"), [
    (("motions", 1, "calls"), ["x"], "trace.motions[1].calls[0]: expected an integer"),
    (("failure", "after"), [99], "trace.failure.after[0]: 99 is not the id of a motion"),
    (("failure", "time"), None, "trace.failure.time: expected a finite number"),
])
def test_bad_calls_or_failure_fields_are_named(yumi: RobotModel, tmp_path: Path,
                                               path: tuple[object, ...], value: object,
                                               message: str) -> None:
    data = trace_to_json(run(UNREACHABLE, yumi, tmp_path))
    node = data
    for key in path[:-1]:
        node = node[key]  # type: ignore[index]
    node[path[-1]] = value  # type: ignore[index]
    with pytest.raises(TraceFormatError, match=message.replace("[", r"\[").replace("]", r"\]")):
        loads(json.dumps(data))


# --- the SVG -----------------------------------------------------------------------------


def test_the_legend_names_motions_syncs_collisions_and_failures(yumi: RobotModel,
                                                                tmp_path: Path) -> None:
    root = svg(run(NESTED, yumi, tmp_path))
    (legend,) = root.findall(f"{SVG}g[@class='legend']")
    items = legend.findall(f"{SVG}g[@class='legend-item']")
    texts = [item.findtext(f"{SVG}text") or "" for item in items]
    assert texts[0].startswith("motion") and texts[1:] == ["sync", "collision", "other event",
                                                           "failed motion"]
    assert all(len(list(item)) == 2 for item in items)  # a sample mark and its text


def test_rows_only_for_the_components_that_move(yumi: RobotModel, tmp_path: Path) -> None:
    trace = run(NESTED, yumi, tmp_path)  # the sync names right_gripper, which never moves
    everything = tuple(yumi.groups)
    root = svg(trace, everything)
    rows = [t.text for t in root.findall(f".//{SVG}text[@class='component']")]
    assert rows == ["left_arm", "right_arm", "left_gripper"]  # in the given order
    assert moving_components(trace) == ["left_gripper", "left_arm", "right_arm"]
    # the sync is drawn across the rows it has
    (barrier,) = root.findall(f".//{SVG}line[@class='sync']")
    assert float(barrier.get("y2", "0")) - float(barrier.get("y1", "0")) == 80  # two rows


def test_each_bar_is_labelled_with_its_call_chain_and_duration(yumi: RobotModel,
                                                               tmp_path: Path) -> None:
    trace = run(NESTED, yumi, tmp_path)
    root = svg(trace)
    groups = root.findall(f".//{SVG}g[@data-id]")
    assert len(groups) == len(trace.motions)
    for group, motion in zip(groups, trace.motions, strict=True):
        chain = group.findtext(f"{SVG}text[@class='chain']")
        duration = group.findtext(f"{SVG}text[@class='duration']")
        assert chain == call_chain(motion.line, motion.calls)
        assert duration == f"{motion.end - motion.start:.3f} s"
        tip = group.findtext(f"{SVG}title") or ""
        assert f"line {motion.line}" in tip and f"{motion.start:.3f}" in tip
    labels = [g.findtext(f"{SVG}text[@class='chain']") for g in groups]
    assert labels == ["L13", "L7 ← L11 ← L14", "L8 ← L11 ← L14", "L7 ← L15", "L8 ← L15"]
    # a label is clipped to its bar, so narrow bars do not write over their neighbours
    clip = groups[1].find(f"{SVG}clipPath/{SVG}rect")
    bar = groups[1].find(f"{SVG}rect[@class='motion']")
    assert clip is not None and bar is not None
    assert clip.get("x") == bar.get("x") and clip.get("width") == bar.get("width")


def test_a_long_chain_is_shortened_in_the_label() -> None:
    assert call_chain(3, ()) == "L3"
    assert call_chain(3, (9, 8, 7)) == "L3 ← L9 ← L8 ← L7"
    assert call_chain(3, (9, 8, 7, 6, 5, 4)) == "L3 ← L9 ← L8 ← L7 ← … ← L4"


def test_the_failed_motion_is_red_at_the_time_it_failed(yumi: RobotModel,
                                                        tmp_path: Path) -> None:
    trace = run(UNREACHABLE, yumi, tmp_path)
    assert trace.failure is not None
    root = svg(trace)
    (failed,) = root.findall(f".//{SVG}g[@class='failed']")
    mark = failed.find(f"{SVG}rect[@class='failed']")
    assert mark is not None and mark.get("fill") == FAILED
    # at its time, on the left arm's row (the second row), after the last bar there
    rows = [t.text for t in root.findall(f".//{SVG}text[@class='component']")]
    bars = {g.get("data-id"): g.find(f"{SVG}rect[@class='motion']")
            for g in root.findall(f".//{SVG}g[@data-id]")}
    left_bar = bars["2"]
    assert left_bar is not None
    assert mark.get("y") == left_bar.get("y") and rows[1] == "left_arm"
    x_mark = float(mark.get("x", "nan"))
    scale = (float(left_bar.get("x", "nan")) - LABEL_WIDTH) / trace.motions[2].start
    assert x_mark == pytest.approx(LABEL_WIDTH + trace.failure.time * scale, abs=0.01)
    assert (failed.findtext(f"{SVG}text") or "").startswith("✗ L7 ← L17: unreachable-pose")
    assert "not reachable" in (failed.findtext(f"{SVG}title") or "")
    # the bars that ran are not red
    assert all(b is not None and b.get("fill") in PALETTE for b in bars.values())


def test_a_motion_stopped_while_running_is_drawn_red(yumi: RobotModel, tmp_path: Path) -> None:
    trace = run(NESTED, yumi, tmp_path)
    cut = trace.motions[2]
    stopped = attrs.evolve(trace, failure=TraceFailure(
        cut.component, cut.line, cut.col, cut.end, "collision", "links a and b collide",
        cut.calls, cut.after), events=(TraceEvent(cut.end, "collision", cut.line, ("a", "b")),))
    root = svg(stopped)
    (red,) = root.findall(f".//{SVG}g[@class='motion failed']")
    assert red.get("data-id") == str(cut.id)
    rect = red.find(f"{SVG}rect[@class='motion']")
    assert rect is not None and rect.get("fill") == FAILED
    (collision,) = root.findall(f".//{SVG}line[@data-kind='collision']")
    assert collision.get("class") == "event collision"


def test_other_events_are_not_drawn_as_collisions() -> None:
    trace = Trace("yumi", "unit", 1.0, events=(TraceEvent(0.5, "time-limit", 3),))
    (line,) = svg(trace).findall(f".//{SVG}line[@data-kind='time-limit']")
    assert line.get("class") == "event" and line.get("stroke-dasharray") == "1 2"


def test_a_tooltip_names_one_calling_line_in_the_singular() -> None:
    from rdsl.backends.timeline import _called  # noqa: PLC0415

    assert _called(()) == ""
    assert _called((29,)) == " (called at line 29)"
    assert _called((29, 12)) == " (called at lines 29, 12)"
