"""Part B path motions through the trace runner on the real YuMi: kinds in the trace, vias,
contact moves against the world, held boxes, follows along the master's path (B3-B5)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.backends.errors import RunError
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.world.objects import contains_point, object_from_decl
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.poses import cvector_to_matrix
from rdsl.robots.model import RobotModel
from tests.backends.partb_builders import Robot, box, follows, getter, print_, run
from tests.backends.trace.test_partb_yumi import LEFT_TARGET, RIGHT_TARGET, tcp
from tests.backends.trace_builders import const_t, cv, sync

DOWN = (0.35, 0.2, 0.15, 180, 0, 90)


def test_path_motions_carry_their_kind_and_vias(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(
        R.move("left_arm", cv(*LEFT_TARGET), 1),
        R.move("left_arm", cv(0.35, 0.25, 0.25, 180, 0, 90), 2, kind="moveLinear"),
        R.move("left_arm", cv(*LEFT_TARGET), 3, kind="moveVia",
               vias=(cv(0.38, 0.22, 0.27, 180, 0, 90),)),
        R.move("left_arm", cv(0.35, 0.15, 0.25, 180, 0, 90), 4, kind="moveArc",
               vias=(cv(0.38, 0.175, 0.25, 180, 0, 90),)))
    motions = run(prog, yumi).result.trace.motions
    assert [m.kind for m in motions] == ["moveTo", "moveLinear", "moveVia", "moveArc"]
    (via,) = motions[2].via_poses or ()
    assert np.allclose(via[:3], (0.38, 0.22, 0.27))
    assert motions[1].via_poses is None
    end = tcp(yumi, "left_arm", motions[3].target_joints)
    assert np.allclose(end[:3], (0.35, 0.15, 0.25), atol=1e-3)


def test_an_arc_through_collinear_points_is_a_run_time_error(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("left_arm", cv(0.35, 0.10, 0.25, 180, 0, 90), 2, kind="moveArc",
                            vias=(cv(0.35, 0.15, 0.25, 180, 0, 90),)))
    with pytest.raises(RunError) as info:
        run(prog, yumi)
    assert (info.value.diagnostic.code, info.value.diagnostic.span.line) == ("arc-collinear", 2)
    assert info.value.trace is not None and info.value.trace.failure is not None


def contact_program(R: Robot, *, hold: bool = False) -> ir.Program:
    table = box("table", (0.35, 0.2, 0.1, 0, 0, 0), (0.2, 0.2, 0.1), fixed=True, line=1)
    lego = box("lego", (*LEFT_TARGET[:3], 0, 0, 0), (0.02, 0.02, 0.04), line=1)
    grasp: tuple[ir.Stmt, ...] = (
        R.state("left_gripper", "open", 2), sync("left_arm", "left_gripper", line=2),
        R.state("left_gripper", "close", 3), sync("left_arm", "left_gripper", line=3),
    ) if hold else ()
    return R.program(
        R.move("left_arm", cv(*LEFT_TARGET), 1), *grasp,
        R.move("left_arm", cv(*DOWN), 4, kind="contactMove"),
        print_(getter("left_arm", "contact", 5), line=5),
        objects=(table, lego) if hold else (table,))


def test_a_contact_move_stops_on_the_table(yumi: RobotModel) -> None:
    ran = run(contact_program(Robot(yumi)), yumi)
    trace = ran.result.trace
    (hit,) = [e for e in trace.events if e.kind == "contact"]
    assert (hit.component, hit.object, hit.force) == ("left_arm", "table", None)
    assert hit.point is not None and hit.point[2] == pytest.approx(0.15, abs=1e-5)
    stop = tcp(yumi, "left_arm", trace.motions[-1].target_joints)
    assert stop[2] == pytest.approx(0.15, abs=2e-4)
    assert ran.printed.endswith("] true\n")


def test_a_held_box_touches_first(yumi: RobotModel) -> None:
    trace = run(contact_program(Robot(yumi), hold=True), yumi).result.trace
    (hit,) = [e for e in trace.events if e.kind == "contact"]
    assert hit.object == "table" and "with the held lego" in (hit.message or "")
    assert hit.point is not None and hit.point[2] == pytest.approx(0.15, abs=1e-5)
    lego = next(o for o in trace.objects if o.name == "lego")
    assert lego.final_pose[2] == pytest.approx(0.17, abs=3e-4)  # its bottom on the table


def test_a_contact_move_that_touches_nothing_records_no_contact(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("left_arm", cv(*DOWN), 2, kind="contactMove"),
                     print_(getter("left_arm", "contact", 3), line=3))
    ran = run(prog, yumi)
    assert [e.kind for e in ran.result.trace.events] == ["no-contact", "print"]
    assert ran.printed.endswith("] false\n")


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.floats(0.06, 0.12), st.floats(-0.03, 0.03), st.floats(-0.03, 0.03))
def test_contact_points_never_lie_inside_an_object(yumi: RobotModel, top: float, dx: float,
                                                   dy: float) -> None:
    # |dx|, |dy| <= 3 cm: the TCP's straight path down crosses the turned 10 cm block's top
    R = Robot(yumi)
    block = box("block", (0.35 + dx, 0.2 + dy, top - 0.05, 0, 0, 20), (0.1, 0.1, 0.1),
                fixed=True, line=1)
    prog = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                     R.move("left_arm", cv(0.35, 0.2, 0.0, 180, 0, 90), 2, kind="contactMove"),
                     objects=(block,))
    trace = run(prog, yumi).result.trace
    (hit,) = [e for e in trace.events if e.kind == "contact"]
    assert hit.point is not None
    world = object_from_decl(block)
    assert contains_point(world, hit.point, tolerance=1e-5)
    assert not contains_point(world, np.array(hit.point) + [0, 0, 1e-4])  # just above
    assert hit.point[2] == pytest.approx(top, abs=1e-5)


def test_follows_keeps_the_offset_along_a_straight_master_path(yumi: RobotModel) -> None:
    R = Robot(yumi)
    prog = R.program(
        R.move("left_arm", cv(*LEFT_TARGET), 1), R.move("right_arm", cv(*RIGHT_TARGET), 2),
        follows("right_arm", "left_arm",
                R.move("left_arm", cv(0.35, 0.2, 0.30, 180, 0, 90), 4, kind="moveLinear"),
                R.move("left_arm", cv(0.40, 0.2, 0.30, 180, 0, 90), 5), line=3))
    trace = run(prog, yumi, model_planner_for(yumi)).result.trace
    pairs = [(m, f) for m in trace.motions for f in trace.motions if f.master == m.id]
    assert len(pairs) == 2
    for master, follower in pairs:
        assert (follower.start, follower.end) == (master.start, master.end)
        right = tcp(yumi, "right_arm", follower.target_joints)
        left = tcp(yumi, "left_arm", master.target_joints)
        assert np.allclose(right[:3], np.array(left[:3]) + (0, -0.4, 0), atol=1e-3)


def test_mirrored_follows_stays_mirrored(yumi: RobotModel) -> None:
    """Under MirrorY, `left follows right` mirrors `right follows left` (B4 with A5)."""
    R = Robot(yumi)

    def block(follower: str, master: str, line: int) -> ir.Follows:
        return follows(follower, master,
                       R.move(master, cv(0.38, 0.18, 0.28, 180, 0, 90), line + 1,
                              kind="moveLinear"), line=line)

    plain = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                      R.move("right_arm", cv(*RIGHT_TARGET), 2), block("right_arm", "left_arm", 3))
    mirrored = R.program(R.move("left_arm", cv(*LEFT_TARGET), 1),
                         R.move("right_arm", cv(*RIGHT_TARGET), 2),
                         ir.Transform(const_t(tf.mirror_y()), (block("left_arm", "right_arm", 3),),
                                      ir.Loc(3, 1)))
    a = run(plain, yumi).result.trace.motions
    b = run(mirrored, yumi).result.trace.motions
    for arm, other in (("left_arm", "right_arm"), ("right_arm", "left_arm")):
        pa = tcp(yumi, arm, next(m for m in a[2:] if m.component == arm).target_joints)
        pb = tcp(yumi, other, next(m for m in b[2:] if m.component == other).target_joints)
        mirrored_pose = tf.apply_pose(tf.mirror_y(), cvector_to_matrix(pa))
        assert np.allclose(mirrored_pose[:3, 3], cvector_to_matrix(pb)[:3, 3], atol=1e-3)
