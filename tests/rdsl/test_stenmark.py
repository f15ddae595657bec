"""The 13 programs of examples/stenmark/ (thesis appendix A, in rdsl Part B): each checks
clean and runs in the trace back end, and its trace shows that the task was done.

The expected places come from the task's own geometry: the scene as the trace lists it
(`objects[].initial_pose` and `size`) and the offsets the task names (one stud along a brick,
a flap turned 90 degrees about its hinge). Positions are compared within 1 mm, orientations
within 1 degree, as rotation matrices (the traces' roll-pitch-yaw is not unique near pitch
±90 degrees, where the folded flaps and the flanges are).
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.backends.registry import RunOptions
from rdsl.backends.timeline import timeline_svg
from rdsl.backends.trace_format import Trace, TraceEvent, TraceMotion, TraceObject
from rdsl.ir.poses import Matrix, angular_distance, cvector_to_matrix, rpy_to_matrix
from rdsl.running import run_file
from tests.robot_models import model

FOLDER = Path(__file__).resolve().parents[2] / "examples" / "stenmark"
PROGRAMS = ("bagge", "exp", "flavius", "give", "maxSkill", "paket", "paket1", "presen",
            "sidefold1", "sidefold2", "sidefold3", "WorkspaceMajLego", "WorkspaceMajUseMe")


@cache
def trace_of(name: str) -> Trace:
    outcome = run_file(FOLDER / f"{name}.rdsl", model("yumi"), "trace",
                       RunOptions(time_model="model"))
    assert not outcome.failed, [d.message for d in outcome.diagnostics]
    assert outcome.trace is not None
    return outcome.trace


# --- reading a trace ---------------------------------------------------------------------


def si_matrix(pose: tuple[float, ...]) -> Matrix:
    m = np.eye(4)
    m[:3, :3] = rpy_to_matrix(*pose[3:])
    m[:3, 3] = pose[:3]
    return m


def cv(x: float = 0, y: float = 0, z: float = 0, roll: float = 0, pitch: float = 0,
       yaw: float = 0) -> Matrix:
    """A pose written as a CVector (metres, degrees)."""
    return cvector_to_matrix((x, y, z, roll, pitch, yaw))


def obj(trace: Trace, name: str) -> TraceObject:
    return next(o for o in trace.objects if o.name == name)


def initial(trace: Trace, name: str) -> Matrix:
    return si_matrix(obj(trace, name).initial_pose)


def final(trace: Trace, name: str) -> Matrix:
    return si_matrix(obj(trace, name).final_pose)


def assert_pose(actual: Matrix, expected: Matrix, what: str) -> None:
    distance = float(np.linalg.norm(actual[:3, 3] - expected[:3, 3]))
    angle = math.degrees(angular_distance(actual[:3, :3], expected[:3, :3]))
    assert distance <= 1e-3 and angle <= 1.0, (
        f"{what}: {distance * 1000:.2f} mm and {angle:.2f} deg from where the task puts it "
        f"(at {np.round(actual[:3, 3], 4)}, expected {np.round(expected[:3, 3], 4)})")


def assert_ends_at(trace: Trace, name: str, expected: Matrix) -> None:
    assert_pose(final(trace, name), expected, name)


def assert_unmoved(trace: Trace, *names: str) -> None:
    for name in names:
        assert_pose(final(trace, name), initial(trace, name), f"{name} (should stay put)")


def events(trace: Trace, kind: str, *, component: str | None = None,
           object: str | None = None) -> list[TraceEvent]:  # noqa: A002 - the trace's key
    return [e for e in trace.events if e.kind == kind
            and (component is None or e.component == component)
            and (object is None or e.object == object)]


def motions(trace: Trace, component: str, kind: str | None = None) -> list[TraceMotion]:
    return sorted((m for m in trace.motions if m.component == component
                   and (kind is None or m.kind == kind)), key=lambda m: m.start)


def overlap(a: TraceMotion, b: TraceMotion) -> bool:
    return a.start < b.end and b.start < a.end


def last_end(trace: Trace, component: str) -> float:
    return max(m.end for m in motions(trace, component))


def half_height(trace: Trace, name: str) -> float:
    o = obj(trace, name)
    return o.size[-1] / 2  # box: sz; cylinder: height


def translate(x: float = 0, y: float = 0, z: float = 0) -> Matrix:
    return cv(x, y, z)


def turned_about_hinge(trace: Trace, flap: str, angle: float) -> Matrix:
    """Where a flap lies once turned by `angle` degrees about its hinge: the bottom edge of
    its outer face (flap frame: x into the parcel, y along the hinge, z up)."""
    thickness, _, height = obj(trace, flap).size
    hinge = translate(thickness / 2, 0, -height / 2)
    return initial(trace, flap) @ hinge @ cv(pitch=angle) @ np.linalg.inv(hinge)


def assert_mirrored(a: tuple[float, ...], b: tuple[float, ...], what: str) -> None:
    """SI poses a and b are mirror images in the robot's XZ plane."""
    mirror = np.diag([1.0, -1.0, 1.0, 1.0])
    assert_pose(si_matrix(b), mirror @ si_matrix(a) @ mirror, what)


# --- every program -----------------------------------------------------------------------


def test_there_are_the_thirteen_programs() -> None:
    assert sorted(p.stem for p in FOLDER.glob("*.rdsl")) == sorted(PROGRAMS)
    readme = (FOLDER / "README.md").read_text(encoding="utf-8")
    for name in PROGRAMS:
        assert f"`{name}.rdsl`" in readme


@pytest.mark.parametrize("name", PROGRAMS)
def test_the_program_checks_clean(name: str) -> None:
    from rdsl.api import check_file

    result = check_file(FOLDER / f"{name}.rdsl", model("yumi"))
    assert [f"{d.span.line}: {d.message} [{d.code}]" for d in result.diagnostics] == []


@pytest.mark.parametrize("name", PROGRAMS)
def test_the_program_runs_and_its_motions_do_not_collide_in_time(name: str) -> None:
    trace = trace_of(name)
    assert trace.motions and trace.failure is None
    assert not events(trace, "collision") and not events(trace, "no-contact")
    for component in {m.component for m in trace.motions}:
        mine = motions(trace, component)
        assert all(a.end <= b.start + 1e-9 for a, b in zip(mine, mine[1:], strict=False))
    svg = timeline_svg(trace)  # the --timeline picture marks what happened in the world
    for kind in {e.kind for e in trace.events} & {"grasp", "release", "contact"}:
        assert kind in svg


# --- the Lego programs -------------------------------------------------------------------


def test_workspace_maj_use_me_locates_the_brick_and_stands_above_it() -> None:
    trace = trace_of("WorkspaceMajUseMe")
    assert events(trace, "locate", object="largeLego")
    said = events(trace, "print")[0].text or ""
    assert said.startswith("the large brick is at [")
    numbers = [float(v) for v in re.findall(r"-?[\d.]+(?:e-?\d+)?", said)]
    brick = obj(trace, "largeLego").initial_pose
    assert numbers == pytest.approx([*brick[:3], *(math.degrees(a) for a in brick[3:])],
                                    abs=1e-9)
    last = motions(trace, "right_arm")[-1]
    assert last.target_pose is not None
    tcp = si_matrix(last.target_pose)
    assert_pose(tcp, initial(trace, "largeLego") @ cv(z=0.15, roll=180), "the right TCP")
    assert np.allclose(tcp[:3, 2], [0, 0, -1], atol=1e-6)  # the tool points down
    assert_unmoved(trace, "largeLego")


def test_bagge_builds_the_tower() -> None:
    trace = trace_of("bagge")
    on_tower = initial(trace, "tower") @ translate(
        z=half_height(trace, "tower") + half_height(trace, "largeLego"))
    assert_ends_at(trace, "largeLego", on_tower)
    # the small brick one stud (8 mm) along the large one, turned to suit the right hand
    assert_ends_at(trace, "smallLego", on_tower @ translate(
        y=0.008, z=half_height(trace, "largeLego") + half_height(trace, "smallLego"))
        @ cv(yaw=180))
    assert events(trace, "contact", component="left_arm", object="tower")
    assert events(trace, "contact", component="left_arm", object="largeLego")  # pressed
    assert events(trace, "contact", component="right_arm", object="largeLego")
    assert events(trace, "contact", component="right_arm", object="smallLego")  # pressed
    assert [e.object for e in events(trace, "grasp")] == ["largeLego", "smallLego"]
    assert [e.component for e in events(trace, "release")] == ["left_gripper", "right_gripper"]
    # Bagge's skill starts only when the tower is built (its locate waits for every motion)
    left_done = events(trace, "release", component="left_gripper")[0].time
    assert events(trace, "grasp", component="right_gripper")[0].time > left_done
    # Maj's skill rocks the brick with two tool-frame moves
    assert len(motions(trace, "left_arm", "moveRelative")) == 2


def test_flavius_puts_the_small_brick_on_the_large_one() -> None:
    trace = trace_of("flavius")
    large = initial(trace, "largeLego")
    assert_ends_at(trace, "small2", large @ translate(
        y=0.016, z=half_height(trace, "largeLego") + half_height(trace, "small2")))
    assert_unmoved(trace, "largeLego")
    assert events(trace, "contact", component="right_arm", object="largeLego")
    assert events(trace, "grasp", component="right_gripper", object="small2")
    assert events(trace, "release", component="right_gripper", object="small2")
    (via,) = motions(trace, "right_arm", "moveVia")
    assert via.via_poses and len(via.via_poses) == 1
    # lets go of the brick with a small opening, opens fully only once back at the ready pose
    let_go, fully = motions(trace, "right_gripper")[-2:]
    assert let_go.target_joints is not None and fully.target_joints is not None
    assert let_go.target_joints[0] < fully.target_joints[0]
    assert fully.start >= via.end - 1e-9


def test_max_skill_stacks_carefully_and_checks_the_contact() -> None:
    trace = trace_of("maxSkill")
    assert_ends_at(trace, "smallLego", initial(trace, "largeLego") @ translate(
        z=half_height(trace, "largeLego") + half_height(trace, "smallLego")))
    touched = [e.object for e in events(trace, "contact", component="right_arm")]
    assert touched == ["largeLego", "smallLego"]  # set down on it, then pressed home
    assert [e.text for e in events(trace, "print")] == ["right_arm stacked it; holding: false"]
    # setSpeed(0.3) near the bricks: the first straight move (5 cm down to the brick) is
    # slower than the last (8 cm up, at full speed again)
    straight = motions(trace, "right_arm", "moveLinear")
    first, last = straight[0], straight[-1]
    assert 0.05 / (first.end - first.start) < 0.08 / (last.end - last.start)


def test_workspace_maj_lego_moves_the_brick_onto_the_plate_and_returns() -> None:
    trace = trace_of("WorkspaceMajLego")
    plate_top = obj(trace, "plate").initial_pose[2] + half_height(trace, "plate")
    assert_ends_at(trace, "largeLego",
                   cv(0.48, -0.06, plate_top + half_height(trace, "largeLego"), yaw=-90))
    assert_unmoved(trace, "plate")
    assert [e.object for e in events(trace, "contact", component="right_arm")] == [
        "plate", "largeLego"]
    assert events(trace, "grasp", component="right_gripper", object="largeLego")
    vias = motions(trace, "right_arm", "moveVia")
    assert len(vias) == 3 and all(m.via_poses for m in vias)
    first, last = motions(trace, "right_arm")[0], motions(trace, "right_arm")[-1]
    assert first.target_pose is not None and last.target_pose is not None
    assert_pose(si_matrix(last.target_pose), si_matrix(first.target_pose), "back at the start")


# --- two arms together -------------------------------------------------------------------


def test_exp_the_slave_keeps_the_flanges_face_to_face() -> None:
    trace = trace_of("exp")
    left, right = final(trace, "leftFlange"), final(trace, "rightFlange")
    # held at its centre, tool along its axis (pinch), by the hand moved 4 cm forward, 5 cm
    # left and 6 cm up from the face-to-face pose
    pinch = cv(roll=180, yaw=90)
    assert_pose(left, cv(0.44, 0.07, 0.31, 90) @ np.linalg.inv(pinch), "leftFlange")
    # coaxial along y, faces touching: the centres one flange height apart
    assert np.allclose(np.abs(left[:3, 2]), [0, 1, 0], atol=1e-3)
    assert np.allclose(np.abs(right[:3, 2]), [0, 1, 0], atol=1e-3)
    gap = left[:3, 3] - right[:3, 3]
    assert np.allclose(gap, [0, 2 * half_height(trace, "leftFlange"), 0], atol=1e-3)
    masters = motions(trace, "left_arm", "moveLinear")[-2:]
    follows = motions(trace, "right_arm", "follow")
    assert [f.master for f in follows] == [m.id for m in masters]
    for m, f in zip(masters, follows, strict=True):
        assert (f.start, f.end) == (m.start, m.end)
    # the two arms fetch their flanges at the same time, mirrored
    grasps = events(trace, "grasp")
    assert {(e.component, e.object) for e in grasps} == {
        ("left_gripper", "leftFlange"), ("right_gripper", "rightFlange")}
    assert abs(grasps[0].time - grasps[1].time) < 0.05
    assert overlap(motions(trace, "left_arm")[0], motions(trace, "right_arm")[0])


def test_give_carries_the_armour_onto_the_stand() -> None:
    trace = trace_of("give")
    stand = obj(trace, "stand").initial_pose
    expected = initial(trace, "armour")  # not turned, lying on the stand's top
    expected[:3, 3] = (stand[0], stand[1],
                       stand[2] + half_height(trace, "stand") + half_height(trace, "armour"))
    assert_ends_at(trace, "armour", expected)
    grasps = events(trace, "grasp", object="armour")
    assert [e.component for e in grasps] == ["left_gripper", "right_gripper"]  # program order
    assert len(events(trace, "release", object="armour")) == 2
    for arm in ("left_arm", "right_arm"):  # the SyncMoves: step k of both at the same time
        assert [m.step for m in motions(trace, arm) if m.step is not None] == [1, 2, 1]
    stepped = [m for m in trace.motions if m.step is not None]
    for m in stepped:
        other = [n for n in stepped if n.component != m.component and n.step == m.step
                 and overlap(m, n)]
        assert len(other) == 1 and (other[0].start, other[0].end) == (m.start, m.end)
    masters = [m for m in motions(trace, "left_arm", "moveLinear") if m.step is None]
    follows = motions(trace, "right_arm", "follow")
    assert len(follows) == 2 and [f.master for f in follows] == [m.id for m in masters]
    assert all((f.start, f.end) == (m.start, m.end) for m, f in zip(masters, follows,
                                                                   strict=True))


def test_presen_puts_the_lid_on_the_present_in_step() -> None:
    trace = trace_of("presen")
    present = obj(trace, "present").initial_pose
    assert_ends_at(trace, "lid", cv(present[0], present[1], present[2] + half_height(
        trace, "present") + half_height(trace, "lid")))
    assert_unmoved(trace, "present")
    assert {e.component for e in events(trace, "grasp", object="lid")} == {
        "left_gripper", "right_gripper"}
    left, right = motions(trace, "left_arm"), motions(trace, "right_arm")
    assert len(left) == len(right) == 6
    for a, b in zip(left, right, strict=True):  # every move of one hand paired with the other's
        assert (a.step, a.start, a.end) == (b.step, b.start, b.end)
        assert a.target_pose is not None and b.target_pose is not None
        assert_mirrored(a.target_pose, b.target_pose, f"line {a.line}")
    (lv,), (rv,) = motions(trace, "left_arm", "moveVia"), motions(trace, "right_arm", "moveVia")
    assert lv.via_poses and rv.via_poses
    assert_mirrored(lv.via_poses[0], rv.via_poses[0], "the via points")


# --- the parcel --------------------------------------------------------------------------

GRIP = cv(0, -0.065, 0.025, -90, 0, 0)  # in a flap's frame: the pinch on its edge


def test_paket_gets_both_hands_ready_at_once_mirrored() -> None:
    trace = trace_of("paket")
    assert_unmoved(trace, "parcel", "lid1", "lid2")
    (left,), (right,) = motions(trace, "left_arm"), motions(trace, "right_arm")
    assert left.kind == right.kind == "moveVia" and overlap(left, right)
    assert left.target_pose is not None and right.target_pose is not None
    assert_pose(si_matrix(left.target_pose), initial(trace, "lid1") @ translate(y=-0.05) @ GRIP,
                "the left hand, 5 cm in front of its flap's edge")
    assert_mirrored(left.target_pose, right.target_pose, "the right hand")
    assert left.via_poses and right.via_poses
    assert_mirrored(left.via_poses[0], right.via_poses[0], "the via points")


def test_paket1_folds_the_left_flap_while_the_right_hand_holds_the_parcel() -> None:
    trace = trace_of("paket1")
    # let go at 85 degrees, nearly flat (no straight path to the flat pose; the trace model
    # has no gravity: in the simulator it then falls flat)
    assert_ends_at(trace, "lid1", turned_about_hinge(trace, "lid1", 85))
    assert_unmoved(trace, "parcel", "lid2")
    assert events(trace, "contact", component="right_arm", object="parcel")
    assert events(trace, "grasp", component="left_gripper", object="lid1")
    assert events(trace, "release", component="left_gripper", object="lid1")
    holding = motions(trace, "right_arm", "contactMove")[0]
    fold = events(trace, "grasp", component="left_gripper")[0].time
    assert holding.end <= fold  # held down before the fold
    right_last = motions(trace, "right_arm")[-1]  # Sync1: lets go after the fold
    assert right_last.start >= last_end(trace, "left_arm") - 1e-9


# one grip each: the flap is let go only once it lies flat (a hinge-less card does not stay
# half-folded in the simulator; examples/stenmark/README.md)
@pytest.mark.parametrize(("name", "grips"), [("sidefold1", 1), ("sidefold2", 1),
                                             ("sidefold3", 1)])
def test_sidefold_folds_the_end_flap_over(name: str, grips: int) -> None:
    trace = trace_of(name)
    assert_ends_at(trace, "corner", turned_about_hinge(trace, "corner", 90))
    assert_unmoved(trace, "parcel")
    assert len(events(trace, "grasp", component="right_gripper", object="corner")) == grips
    assert len(events(trace, "release", component="right_gripper", object="corner")) == grips
    assert events(trace, "contact", component="left_arm", object="parcel")  # held down
    # the left hand lets go of the parcel only after the right hand is done with the flap
    last_release = events(trace, "release", component="right_gripper")[-1].time
    left_after = [m for m in motions(trace, "left_arm") if m.start >= last_release - 1e-9]
    assert left_after
    # the hand moves are partial: the fingers pinch the 3 mm card at 4 mm
    pinches = [m for m in motions(trace, "right_gripper") if m.target_joints is not None
               and abs(m.target_joints[0] - 0.004) < 1e-9]
    assert len(pinches) == grips


def test_sidefold2_locates_the_flap_before_pinching_it() -> None:
    trace = trace_of("sidefold2")
    locates = [e.time for e in events(trace, "locate", object="corner")]
    grasps = [e.time for e in events(trace, "grasp", object="corner")]
    assert len(locates) == 1 and len(grasps) == 1 and locates[0] < grasps[0]
    (one_way,) = [s for s in trace.syncs if s.after is not None]
    assert one_way.components == ("left_arm",) and one_way.after == ("right_arm",)


def test_sidefold3_presses_the_folded_flap_flat() -> None:
    trace = trace_of("sidefold3")
    (pressed,) = events(trace, "contact", component="left_arm", object="corner")
    flap = final(trace, "corner")
    top = flap[2, 3] + obj(trace, "corner").size[0] / 2  # its x axis now points down
    assert pressed.point is not None and abs(pressed.point[2] - top) < 1e-4
    assert [e.text for e in events(trace, "print")] == ["pressed the flap flat: true"]
    assert pressed.time >= last_end(trace, "right_gripper")


# --- relative to what the camera sees ----------------------------------------------------

SCENE = settings(max_examples=int(os.environ.get("RDSL_STENMARK_SCENES", "10")), deadline=None,
                 suppress_health_check=[HealthCheck.too_slow])


def run_text(source: str, tmp: Path) -> Trace:
    path = tmp / "moved.rdsl"
    path.write_text(source, encoding="utf-8")
    outcome = run_file(path, model("yumi"), "trace", RunOptions(time_model="unit"))
    assert not outcome.failed, [d.message for d in outcome.diagnostics]
    assert outcome.trace is not None
    return outcome.trace


def moved(source: str, names: tuple[str, ...], dx: float, dy: float, dyaw: float) -> str:
    """`source` with the objects `names` declared `dx`, `dy` metres further and turned by
    `dyaw` degrees (each about its own centre)."""
    def shift(match: re.Match[str]) -> str:
        x, y, z, roll, pitch, yaw = (float(v) for v in match.group(2).split(","))
        return (f"{match.group(1)}[{x + dx!r}, {y + dy!r}, {z!r}, {roll!r}, {pitch!r}, "
                f"{yaw + dyaw!r}]")
    for name in names:
        source, count = re.subn(rf"(Object {name} = \w+\()\[([^\]]*)\]", shift, source)
        assert count == 1
    return source


@SCENE
@given(dx=st.floats(-0.03, 0.03), dy=st.floats(-0.03, 0.03))
def test_sidefold2_folds_the_flap_wherever_the_parcel_stands(dx: float, dy: float) -> None:
    source = (FOLDER / "sidefold2.rdsl").read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        trace = run_text(moved(source, ("parcel", "corner"), dx, dy, 0.0), Path(tmp))
    assert_ends_at(trace, "corner", turned_about_hinge(trace, "corner", 90))
    assert events(trace, "contact", component="left_arm", object="parcel")


@SCENE
@given(dx=st.floats(-0.03, 0.03), dy=st.floats(-0.03, 0.03), dyaw=st.floats(-30, 30))
def test_flavius_stacks_wherever_the_bricks_lie(dx: float, dy: float, dyaw: float) -> None:
    source = (FOLDER / "flavius.rdsl").read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        trace = run_text(moved(source, ("largeLego", "small2"), dx, dy, dyaw), Path(tmp))
    assert_ends_at(trace, "small2", initial(trace, "largeLego") @ translate(
        y=0.016, z=half_height(trace, "largeLego") + half_height(trace, "small2")))
