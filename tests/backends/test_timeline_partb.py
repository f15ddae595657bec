"""The timeline SVG and the summary of Part B traces: together steps, follow links, event
marks, objects moved (docs/language.md B4, B5, B7)."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest

from rdsl.backends.summary import objects_moved, render_summary
from rdsl.backends.timeline import event_label, timeline_svg
from rdsl.backends.trace_format import Trace, TraceObject, dumps, loads
from rdsl.robots.model import RobotModel
from tests.backends.partb_builders import Robot, follows, print_, run, text, together
from tests.backends.trace.test_partb_yumi import LEFT_TARGET, RIGHT_TARGET, pick_program
from tests.backends.trace_builders import cv, jv, unit_planner

SVG = "{http://www.w3.org/2000/svg}"


def together_trace() -> Trace:
    R = Robot()
    prog = R.program(together(("left_arm", "right_arm"), R.move("left_arm", jv(*[10] * 7), 2),
                              R.move("right_arm", jv(*[10] * 7), 3), line=1),
                     print_(text("a very long line that the timeline must shorten"), line=4))
    return run(prog, planner=unit_planner()).result.trace


def test_together_steps_are_bracketed_and_labelled() -> None:
    svg = timeline_svg(together_trace())
    root = ET.fromstring(svg)
    steps = [g for g in root.iter(f"{SVG}g") if g.get("class") == "step"]
    assert [(g.get("data-step"), g.get("data-motions")) for g in steps] == [("1", "0 1")]
    assert "step 1" in "".join(steps[0].itertext())


def test_print_events_are_marked_with_their_shortened_text() -> None:
    root = ET.fromstring(timeline_svg(together_trace()))
    marks = [g for g in root.iter(f"{SVG}g") if g.get("class") == "event-mark"]
    assert [g.get("data-kind") for g in marks] == ["print"]
    label = next(t for t in marks[0].iter(f"{SVG}text")).text
    assert label == 'print "a very long line that t…"'
    assert "a very long line that the timeline must shorten" in marks[0].find(
        f"{SVG}title").text  # type: ignore[union-attr]


@pytest.mark.parametrize(("kind", "obj", "text_", "label"), [
    ("grasp", "lego", None, "grasp lego"), ("no-contact", None, None, "no contact"),
    ("print", None, "x", 'print "x"')])
def test_event_labels(kind: str, obj: str | None, text_: str | None, label: str) -> None:
    assert event_label(kind, obj, text_) == label


def test_follow_motions_are_linked_to_their_master(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("right_arm", cv(*RIGHT_TARGET), 2),
                     follows("right_arm", "left_arm",
                             R.move("left_arm", cv(0.38, 0.2, 0.28, 180, 0, 90), 4), line=3))
    trace = run(prog, yumi).result.trace
    root = ET.fromstring(timeline_svg(trace))
    links = [e for e in root.iter(f"{SVG}line") if e.get("class") == "follow-link"]
    assert [(e.get("data-motion"), e.get("data-master")) for e in links] == [("3", "2")]
    labels = [t.text for t in root.iter(f"{SVG}text") if t.get("class") == "chain"]
    assert "L4 follows #2" in labels


def test_grasp_and_release_marks_sit_on_the_gripper_row(yumi: RobotModel) -> None:
    trace = run(pick_program(Robot(yumi)), yumi).result.trace
    svg = timeline_svg(trace)
    root = ET.fromstring(svg)
    kinds = [g.get("data-kind") for g in root.iter(f"{SVG}g")
             if g.get("class") == "event-mark"]
    assert kinds == ["grasp", "print", "release", "print", "locate", "print"]
    assert re.search(r">grasp lego<", svg) and re.search(r">release lego<", svg)
    summary = " ".join(render_summary(trace, width=200).split())
    assert "1 of 1 objects moved (lego)" in summary
    assert "grasp lego at 2.000 s (line 4)" in summary


def test_part_b_traces_round_trip_through_json(yumi: RobotModel) -> None:
    trace = run(pick_program(Robot(yumi)), yumi).result.trace
    assert loads(dumps(trace)) == trace
    assert '"objects"' in dumps(trace)
    assert loads(dumps(together_trace())) == together_trace()


def test_objects_moved_counts_only_objects_that_moved() -> None:
    still = TraceObject("table", "box", (1, 1, 0.1), True, (0,) * 6, (0,) * 6)
    moved = TraceObject("cup", "cylinder", (0.03, 0.1), False, (0,) * 6, (0.1,) + (0,) * 5)
    trace = Trace("yumi", "unit", 0.0, objects=(still, moved))
    assert objects_moved(trace) == "1 of 2 objects moved (cup)"


def test_the_part_b_legend_names_only_the_marks_present(yumi: RobotModel) -> None:
    root = ET.fromstring(timeline_svg(run(pick_program(Robot(yumi)), yumi).result.trace))
    legend = next(g for g in root.iter(f"{SVG}g") if g.get("class") == "legend part-b")
    assert [t.text for t in legend.iter(f"{SVG}text")] == ["grasp", "release", "locate",
                                                           "print"]
    plain = ET.fromstring(timeline_svg(Trace("yumi", "unit", 0.0)))
    assert not [g for g in plain.iter(f"{SVG}g") if g.get("class") == "legend part-b"]
