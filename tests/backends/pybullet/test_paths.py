"""Timed joint paths of the Part B motions (rdsl/backends/pybullet/paths.py), without a
simulation: the YuMi's motions planned by the `model` planner, timed, and checked by
forward kinematics at dense times (tracking in PyBullet: test_paths_sim.py)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.paths import arc_path, joint_line, straight_path
from rdsl.backends.planning.planner import PlannedMotion, PlanningError, PlanRequest
from rdsl.backends.pybullet.path_checks import closest_approach, distance_from_path, pose_error
from rdsl.backends.pybullet.paths import (
    SMOOTHING_S,
    VIA_SAMPLE_RAD,
    JointsOf,
    MotionLimits,
    SampledPath,
    TimedPath,
    ViaPath,
    blended_via_path,
    motion_limits,
    scaled,
    timed_follow,
    timed_path,
    timed_via,
    together,
    via_waypoints,
)
from rdsl.backends.pybullet.refine import MAX_JOINT_STEP_RAD, refine_follow, refine_path
from rdsl.ir.poses import Matrix, cvector_to_matrix
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.limits import JointLimits, approach_speed, cartesian_speed_limit
from rdsl.robots.model import RobotModel

PICK = (0.40, 0.20, 0.10, 180.0, 0.0, 90.0)
RIGHT_PICK = (0.40, -0.20, 0.10, 180.0, 0.0, -90.0)
DT = 0.002  # dense checking times, s


@pytest.fixture(scope="module")
def planner(yumi: RobotModel) -> ModelPlanner:
    return model_planner_for(yumi)


def joints_of(planner: ModelPlanner, arm: str) -> tuple[str, ...]:
    return tuple(planner.model.groups[arm].joints)


def plan(planner: ModelPlanner, arm: str, kind: str, start: Sequence[float],
         target: Sequence[float] | None, **fields: object) -> PlannedMotion:
    value = None if target is None else CVectorValue(tuple(target))  # type: ignore[arg-type]
    return planner.plan(PlanRequest(arm, kind, joints_of(planner, arm),  # type: ignore[arg-type]
                                    tuple(start), value, **fields))  # type: ignore[arg-type]


def at(planner: ModelPlanner, arm: str, pose: Sequence[float]) -> tuple[float, ...]:
    home = planner.model.start_configuration()
    planned = plan(planner, arm, "moveTo", [home[j] for j in joints_of(planner, arm)], pose)
    assert planned.target_joints is not None
    return planned.target_joints


def times(path: TimedPath) -> np.ndarray:
    return np.append(np.arange(0.0, path.duration, DT), path.duration)


def check_limits(path: SampledPath, limits: MotionLimits) -> None:
    """Joint velocities and accelerations within the (setSpeed-scaled) limits at dense
    times (0.5% for the interpolation between the law's tabulated values)."""
    velocity = np.array([j.velocity for j in limits.joints]) * limits.speed
    acceleration = np.array([j.acceleration for j in limits.joints])
    for t in times(path):
        u, du, ddu = path.parameter(float(t))
        _, d1, d2 = path.joints_at(u)
        assert np.all(np.abs(d1 * du) <= velocity * 1.005)
        assert np.all(np.abs(d2 * du * du + d1 * ddu) <= acceleration * 1.005)
        assert path.sample(float(t))[1] == pytest.approx((d1 * du).tolist(), abs=1e-9)


def test_motion_limits_take_the_robots_limits(yumi: RobotModel) -> None:
    joints = tuple(yumi.groups["left_arm"].joints)
    line = motion_limits(yumi, joints, "moveLinear", speed=0.5)
    assert line.tcp_speed == cartesian_speed_limit(yumi) and line.speed == 0.5
    assert motion_limits(yumi, joints, "contactMove").tcp_speed == approach_speed(yumi)
    assert math.isinf(motion_limits(yumi, joints, "moveTo").tcp_speed)
    assert line.smoothing == SMOOTHING_S
    assert [j.velocity for j in line.scaled_joints()] == pytest.approx(
        [0.5 * j.velocity for j in line.joints])


def test_a_line_takes_the_trace_models_duration_plus_the_smoothing(
        planner: ModelPlanner) -> None:
    start = at(planner, "left_arm", PICK)
    planned = plan(planner, "left_arm", "moveLinear", start, (0.45, 0.30, 0.25, 180, 0, 120))
    assert planned.joint_path is not None
    limits = motion_limits(planner.model, joints_of(planner, "left_arm"), "moveLinear")
    timed = timed_path(planned.joint_path, planned.tcp_path, limits)
    assert timed.duration == pytest.approx(
        (timed.optimal_duration + limits.smoothing) * timed.time_scale)
    # the trace model leaves out the joints' acceleration where the joint path turns
    assert timed.optimal_duration >= planned.duration - 1e-9
    assert 1.0 <= timed.time_scale < 1.5
    assert timed.sample(0.0) == (list(start), [0.0] * 7)
    assert timed.sample(timed.duration) == (list(planned.joint_path[-1]), [0.0] * 7)
    # at rest at both ends and no jumps: the velocity grows from zero
    assert max(abs(v) for v in timed.sample(0.01)[1]) < 0.05
    assert max(abs(v) for v in timed.sample(timed.duration - 0.01)[1]) < 0.05
    unsmoothed = timed_path(planned.joint_path, planned.tcp_path,
                            MotionLimits(limits.joints, 1.0, limits.tcp_speed))
    assert unsmoothed.optimal_duration == timed.optimal_duration
    assert unsmoothed.duration == pytest.approx(
        unsmoothed.optimal_duration * unsmoothed.time_scale)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.filter_too_much,
                                                                 HealthCheck.too_slow])
@given(arm=st.sampled_from(["left_arm", "right_arm"]),
       offset=st.tuples(*[st.floats(-0.12, 0.12)] * 3),
       turn=st.floats(-30.0, 30.0), speed=st.sampled_from([1.0, 0.3]))
def test_random_feasible_lines_stay_within_1_mm_and_the_limits(
        planner: ModelPlanner, arm: str, offset: tuple[float, float, float], turn: float,
        speed: float) -> None:
    pick = PICK if arm == "left_arm" else RIGHT_PICK
    start_pose = (0.40, pick[1], 0.20, *pick[3:])
    end = (0.40 + offset[0], pick[1] + offset[1], 0.20 + offset[2], 180.0, 0.0,
           pick[5] + turn)
    assume(float(np.linalg.norm(offset)) > 0.01)
    start = at(planner, arm, start_pose)
    try:
        planned = plan(planner, arm, "moveLinear", start, end, speed=speed)
    except PlanningError:
        assume(False)
        return
    assert planned.joint_path is not None
    limits = motion_limits(planner.model, joints_of(planner, arm), "moveLinear", speed)
    timed = timed_path(planned.joint_path, planned.tcp_path, limits)
    kin = planner.kinematics(arm)
    ideal = straight_path(cvector_to_matrix(start_pose), cvector_to_matrix(end))
    tcp = [kin.fk(timed.sample(float(t))[0]) for t in times(timed)]
    assert max(distance_from_path(ideal, p[:3, 3]) for p in tcp) < 1e-3
    check_limits(timed, limits)
    # the TCP speed limit, scaled by setSpeed (finite differences of the dense samples)
    travelled = np.linalg.norm(np.diff([p[:3, 3] for p in tcp], axis=0), axis=1)
    assert travelled.max() / DT <= speed * limits.tcp_speed * 1.01


def test_an_arc_stays_within_1_mm_of_the_circle(planner: ModelPlanner) -> None:
    start = at(planner, "left_arm", PICK)
    end = (0.40, 0.30, 0.10, 180.0, 0.0, 90.0)
    via = (0.45, 0.25, 0.10)
    planned = plan(planner, "left_arm", "moveArc", start, end,
                   vias=(CVectorValue((*via, 0.0, 0.0, 0.0)),))
    assert planned.joint_path is not None
    limits = motion_limits(planner.model, joints_of(planner, "left_arm"), "moveArc")
    timed = timed_path(planned.joint_path, planned.tcp_path, limits)
    ideal = arc_path(cvector_to_matrix(PICK), via, cvector_to_matrix(end))
    kin = planner.kinematics("left_arm")
    deviations = [distance_from_path(ideal, kin.fk(timed.sample(float(t))[0])[:3, 3])
                  for t in times(timed)]
    assert max(deviations) < 1e-3
    assert distance_from_path(ideal, np.array([0.48, 0.25, 0.10])) == pytest.approx(0.03)
    assert distance_from_path(ideal, np.array([0.40, 0.25, 0.15])) == pytest.approx(
        math.hypot(0.05, 0.05))
    # beyond the sweep (the arc is the half circle on the via's side): the nearer end
    assert distance_from_path(ideal, np.array([0.32, 0.25, 0.10])) == pytest.approx(
        math.hypot(0.08, 0.05))
    check_limits(timed, limits)


def test_a_tool_offset_moves_the_tcp_on_the_line_not_the_flange(planner: ModelPlanner) -> None:
    tool = CVectorValue((0.0, 0.0, 0.10, 0.0, 0.0, 0.0))
    t = cvector_to_matrix(tool.values)
    flange_start = cvector_to_matrix(PICK) @ np.linalg.inv(t)
    start = at(planner, "left_arm", (*flange_start[:3, 3], *PICK[3:]))
    end = (0.45, 0.25, 0.15, 180.0, 40.0, 90.0)  # tilting: the flange leaves the line
    planned = plan(planner, "left_arm", "moveLinear", start, end, tool=tool)
    assert planned.joint_path is not None
    timed = timed_path(planned.joint_path, planned.tcp_path,
                       motion_limits(planner.model, joints_of(planner, "left_arm"),
                                     "moveLinear"))
    kin = planner.kinematics("left_arm")
    flanges = [kin.fk(timed.sample(float(s))[0]) for s in times(timed)]
    tcp_line = straight_path(flanges[0] @ t, cvector_to_matrix(end))
    flange_line = straight_path(flanges[0], flanges[-1])
    assert max(distance_from_path(tcp_line, (f @ t)[:3, 3]) for f in flanges) < 1e-3
    assert max(distance_from_path(flange_line, f[:3, 3]) for f in flanges) > 2e-3


def test_a_contact_move_travels_at_the_approach_speed(planner: ModelPlanner) -> None:
    start = at(planner, "left_arm", PICK)
    planned = plan(planner, "left_arm", "contactMove", start, (0.40, 0.20, 0.04, 180, 0, 90))
    assert planned.joint_path is not None and planned.contact is None
    limits = motion_limits(planner.model, joints_of(planner, "left_arm"), "contactMove")
    timed = timed_path(planned.joint_path, planned.tcp_path, limits)
    kin = planner.kinematics("left_arm")
    z = np.array([kin.fk(timed.sample(float(t))[0])[2, 3] for t in times(timed)])
    assert np.abs(np.diff(z)).max() / DT <= approach_speed(planner.model) * 1.01
    assert z[-1] == pytest.approx(0.04, abs=1e-4)


@pytest.fixture(scope="module")
def follow(planner: ModelPlanner) -> tuple[JointsOf, JointsOf, Matrix]:
    """The left arm moving an arc, the right arm following it with a fixed offset."""
    left = at(planner, "left_arm", (0.40, 0.12, 0.20, 180.0, 0.0, 90.0))
    right = at(planner, "right_arm", (0.40, -0.12, 0.20, 180.0, 0.0, -90.0))
    kin_l, kin_r = planner.kinematics("left_arm"), planner.kinematics("right_arm")
    offset = np.linalg.inv(kin_l.fk(left)) @ kin_r.fk(right)
    master = plan(planner, "left_arm", "moveArc", left, (0.40, 0.12, 0.30, 180.0, 0.0, 100.0),
                  vias=(CVectorValue((0.44, 0.12, 0.25, 0.0, 0.0, 0.0)),))
    follower = plan(planner, "right_arm", "follow", right, None,
                    master_path=master.tcp_path, offset=offset,
                    master_duration=master.duration)
    assert master.joint_path is not None and follower.joint_path is not None
    limits = [motion_limits(planner.model, joints_of(planner, a), k)
              for a, k in (("left_arm", "moveArc"), ("right_arm", "follow"))]
    timed_m, timed_s = timed_follow(master.joint_path, master.tcp_path, limits[0],
                                    follower.joint_path, follower.tcp_path, limits[1])
    assert timed_m.path is timed_s.path  # one time law
    check_limits(timed_m.path, MotionLimits((*limits[0].joints, *limits[1].joints)))
    assert timed_m.duration >= max(master.duration, follower.duration)
    assert timed_m.target == master.joint_path[-1]
    assert timed_s.target == follower.joint_path[-1]
    return timed_m, timed_s, offset


def test_the_follower_stays_within_1_mm_and_half_a_degree_of_the_offset(
        planner: ModelPlanner, follow: tuple[JointsOf, JointsOf, Matrix]) -> None:
    timed_m, timed_s, offset = follow
    kin_l, kin_r = planner.kinematics("left_arm"), planner.kinematics("right_arm")
    worst = (0.0, 0.0)
    for t in times(timed_m):
        p, a = pose_error(kin_r.fk(timed_s.sample(float(t))[0]),
                          kin_l.fk(timed_m.sample(float(t))[0]) @ offset)
        worst = (max(worst[0], p), max(worst[1], a))
    assert worst[0] < 1e-3 and worst[1] < math.radians(0.5)
    # the follower's own time law would not keep the offset between the samples
    alone = timed_path(timed_s.samples, None,
                       motion_limits(planner.model, joints_of(planner, "right_arm"), "moveTo"))
    assert alone.duration != pytest.approx(timed_m.duration, rel=1e-3)
    with pytest.raises(ValueError, match="must correspond"):
        timed_follow(timed_m.samples, None, MotionLimits(()), timed_s.samples[:-1], None,
                     MotionLimits(()))


@pytest.fixture(scope="module")
def via_motion(planner: ModelPlanner) -> tuple[PlannedMotion, ViaPath]:
    start = at(planner, "left_arm", PICK)
    vias = ((0.45, 0.30, 0.20, 180.0, 0.0, 90.0), (0.35, 0.35, 0.15, 180.0, 0.0, 60.0))
    planned = plan(planner, "left_arm", "moveVia", start, (0.40, 0.25, 0.10, 180, 0, 90),
                   vias=tuple(CVectorValue(v) for v in vias))
    assert planned.joint_path is not None and planned.tcp_path is not None
    timed = timed_via(planned.joint_path, planned.tcp_path, planned.via_poses,
                      motion_limits(planner.model, joints_of(planner, "left_arm"), "moveVia"),
                      planner.kinematics("left_arm").fk)
    return planned, timed


def test_move_via_passes_each_via_within_1_mm_without_stopping(
        planner: ModelPlanner, via_motion: tuple[PlannedMotion, ViaPath]) -> None:
    planned, timed = via_motion
    kin = planner.kinematics("left_arm")
    assert len(timed.via_times) == 2 and 0 < timed.via_times[0] < timed.via_times[1]
    for t, via in zip(timed.via_times, planned.via_poses, strict=True):
        position, velocity = timed.sample(t)
        p, a = pose_error(kin.fk(position), cvector_to_matrix(
            (*via[:3], *(math.degrees(v) for v in via[3:]))))
        assert p < 1e-3 and a < math.radians(1.0)
        assert max(abs(v) for v in velocity) > 0.02  # rad/s: passing, not stopping
        tcp_speed = np.linalg.norm(kin.fk(timed.sample(t + 1e-3)[0])[:3, 3]
                                   - kin.fk(timed.sample(t - 1e-3)[0])[:3, 3]) / 2e-3
        assert tcp_speed > 0.01  # m/s
    assert planned.joint_path is not None and planned.tcp_path is not None
    assert timed.sample(timed.duration) == (list(planned.joint_path[-1]), [0.0] * 7)
    limits = motion_limits(planner.model, joints_of(planner, "left_arm"), "moveVia")
    check_limits(timed, limits)
    # near the planner's path (the joint-space polyline through the vias) all the way
    planned_tcp = np.array([p[:3, 3] for p in planned.tcp_path])
    assert max(closest_approach(planned_tcp, kin.fk(timed.sample(float(t))[0])[:3, 3])
               for t in times(timed)) < 2e-3
    # about as long as stopping at the vias (the same joint-space lines, timed alike): a
    # corner within 0.5 mm of the via is tight, and taken at the speed it allows
    stretches = [joint_line(a, b) for a, b in zip(timed.waypoints, timed.waypoints[1:],
                                                  strict=False)]
    stops = sum(timed_path(q, [kin.fk(v) for v in q], limits).duration for q in stretches)
    assert timed.duration < 1.1 * stops


def test_a_sharp_corner_is_taken_slowly(planner: ModelPlanner) -> None:
    """A blend that cannot pass its via within 0.5 mm is a corner: the path almost stops."""
    kin = planner.kinematics("left_arm")
    a = np.array(at(planner, "left_arm", PICK))
    corner = a + 0.1
    b = corner + np.array([0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1])

    def far(q: np.ndarray) -> np.ndarray:  # a TCP that moves a metre per radian
        pose = np.eye(4)
        pose[:3, 3] = 1000.0 * (q - corner)[:3]
        return pose

    samples, vias = blended_via_path(np.array([a, corner, b]), far)
    assert np.abs(samples[round(vias[0])] - corner).max() < VIA_SAMPLE_RAD  # the corner
    blended, _ = blended_via_path(np.array([a, corner, b]), kin.fk)
    assert float(np.abs(blended - corner).sum(axis=1).min()) > 1e-3  # cut, not sharp
    limits = motion_limits(planner.model, joints_of(planner, "left_arm"), "moveVia")
    sharp = ViaPath(np.array([a, corner, b]), limits, far)
    smooth = ViaPath(np.array([a, corner, b]), limits, kin.fk)
    speeds = [float(np.abs(p.sample(p.via_times[0])[1]).max()) for p in (sharp, smooth)]
    assert speeds[0] < 0.5 * speeds[1]


def test_via_waypoints_are_the_via_solutions_on_the_planned_path(
        via_motion: tuple[PlannedMotion, ViaPath]) -> None:
    planned, timed = via_motion
    assert planned.joint_path is not None and planned.tcp_path is not None
    waypoints = via_waypoints(planned.joint_path, planned.tcp_path, planned.via_poses)
    assert waypoints == timed.waypoints and len(waypoints) == 4
    assert waypoints[0] == planned.joint_path[0] and waypoints[-1] == planned.joint_path[-1]
    with pytest.raises(ValueError, match="via 1"):
        via_waypoints(planned.joint_path, planned.tcp_path, [(9.0, 9.0, 9.0, 0.0, 0.0, 0.0)])


def test_together_slows_every_motion_of_a_step_to_the_longest(
        planner: ModelPlanner, via_motion: tuple[PlannedMotion, ViaPath]) -> None:
    _, via = via_motion
    start = at(planner, "right_arm", RIGHT_PICK)
    planned = plan(planner, "right_arm", "moveLinear", start, (0.40, -0.25, 0.12, 180, 0, -90))
    assert planned.joint_path is not None
    line = timed_path(planned.joint_path, planned.tcp_path,
                      motion_limits(planner.model, joints_of(planner, "right_arm"),
                                    "moveLinear"))
    assert line.duration < via.duration
    slowed, same = together([line, via])
    assert same is via and slowed.duration == pytest.approx(via.duration)
    k = line.duration / via.duration
    for t in np.linspace(0.0, via.duration, 57):
        position, velocity = slowed.sample(float(t))
        original = line.sample(float(t) * k)
        assert position == pytest.approx(original[0], abs=1e-12)
        assert velocity == pytest.approx([v * k for v in original[1]], abs=1e-12)
    assert slowed.sample(via.duration) == (list(line.target), [0.0] * 7)
    assert scaled(line, line.duration / 2) is line  # never faster
    assert together([]) == ()


def test_refining_puts_samples_on_the_path_where_joints_move_fast(
        planner: ModelPlanner) -> None:
    start = at(planner, "left_arm", PICK)
    end = (0.45, 0.30, 0.25, 180.0, 0.0, 150.0)
    planned = plan(planner, "left_arm", "moveLinear", start, end)
    assert planned.joint_path is not None and planned.tcp_path is not None
    kin = planner.kinematics("left_arm")
    sparse_q, sparse_p = planned.joint_path[::4], planned.tcp_path[::4]  # coarser samples
    assert np.abs(np.diff(sparse_q, axis=0)).max() > MAX_JOINT_STEP_RAD
    joints, poses = refine_path(kin, sparse_q, sparse_p)
    assert len(joints) == len(poses) > len(sparse_q)
    assert np.abs(np.diff(joints, axis=0)).max() <= MAX_JOINT_STEP_RAD + 1e-9
    ideal = straight_path(cvector_to_matrix(PICK), cvector_to_matrix(end))
    for q, pose in zip(joints, poses, strict=True):
        assert pose_error(kin.fk(q), pose)[0] < 1e-4  # each inserted sample solved there
        assert distance_from_path(ideal, pose[:3, 3]) < 1e-4
    assert joints[0] == tuple(sparse_q[0]) and joints[-1] == tuple(sparse_q[-1])


def test_refining_a_follow_keeps_the_samples_corresponding(planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", (0.40, 0.12, 0.20, 180.0, 0.0, 90.0))
    right = at(planner, "right_arm", (0.40, -0.12, 0.20, 180.0, 0.0, -90.0))
    kin_l, kin_r = planner.kinematics("left_arm"), planner.kinematics("right_arm")
    offset = np.linalg.inv(kin_l.fk(left)) @ kin_r.fk(right)
    master = plan(planner, "left_arm", "moveLinear", left, (0.42, 0.10, 0.30, 180.0, 0, 130))
    follower = plan(planner, "right_arm", "follow", right, None, master_path=master.tcp_path,
                    offset=offset, master_duration=master.duration)
    assert master.joint_path is not None and master.tcp_path is not None
    assert follower.joint_path is not None
    qm, pm, qs, ps = refine_follow(kin_l, master.joint_path[::4], master.tcp_path[::4], kin_r,
                                   follower.joint_path[::4], offset)
    assert len(qm) == len(pm) == len(qs) == len(ps) > len(master.joint_path[::4])
    assert max(np.abs(np.diff(qm, axis=0)).max(), np.abs(np.diff(qs, axis=0)).max()) \
        <= MAX_JOINT_STEP_RAD + 1e-9
    for a, b in zip(qm, qs, strict=True):
        p, angle = pose_error(kin_r.fk(b), kin_l.fk(a) @ offset)
        assert p < 2e-4 and angle < math.radians(0.2)
    with pytest.raises(ValueError, match="correspond"):
        refine_follow(kin_l, qm, pm, kin_r, qs[:-1], offset)


def test_short_and_standing_paths() -> None:
    limits = MotionLimits((JointLimits(1.0, 2.0, 20.0),) * 2, smoothing=SMOOTHING_S)
    still = timed_path([(0.1, 0.2)], None, limits)
    assert still.duration == 0.0 and still.sample(0.5) == ([0.1, 0.2], [0.0, 0.0])
    assert timed_path([(0.1, 0.2), (0.1, 0.2)], None, limits).duration == 0.0
    line = timed_path([(0.0, 0.0), (0.5, -0.2)], None, limits)
    position, velocity = line.sample(line.duration / 2)  # the line, symmetric in time
    assert position == pytest.approx([0.25, -0.1]) and velocity[0] == pytest.approx(
        -2.5 * velocity[1])
    # a repeated sample changes nothing (the law does not jump across it)
    repeated = timed_path([(0.0, 0.0), (0.1, 0.1), (0.1, 0.1), (0.3, 0.2)], None, limits)
    once = timed_path([(0.0, 0.0), (0.1, 0.1), (0.3, 0.2)], None, limits)
    assert repeated.duration == pytest.approx(once.duration, rel=0.05)
    assert repeated.sample(repeated.duration) == ([0.3, 0.2], [0.0, 0.0])


@settings(max_examples=15, deadline=None)
@given(st.lists(st.tuples(*[st.integers(-10, 10).map(lambda i: i / 20)] * 2), min_size=3,
                max_size=8),
       st.floats(0.2, 1.0))
def test_the_spline_runs_through_every_sample_and_within_the_limits(
        points: list[tuple[float, float]], speed: float) -> None:
    limits = MotionLimits((JointLimits(1.0, 2.0, 20.0), JointLimits(2.0, 4.0, 40.0)), speed,
                          smoothing=SMOOTHING_S)
    path = timed_path(points, None, limits)
    moving = [p for i, p in enumerate(points) if i == 0 or p != points[i - 1]]
    for k, point in enumerate(path.samples):
        q, _, _ = path.joints_at(float(k))
        assert q == pytest.approx(point, abs=1e-9)  # through every sample
    assert [tuple(s) for s in path.samples] == moving
    for k in range(1, len(path.samples) - 1):  # the tangent is continuous at a sample
        assert path.joints_at(k - 1e-9)[1] == pytest.approx(path.joints_at(k + 1e-9)[1],
                                                            abs=1e-6)
    check_limits(path, limits)
    assert path.sample(path.duration) == (list(points[-1]), [0.0, 0.0])
    slow, fast = together([path, scaled(path, 2.0 * path.duration)])[::-1]
    assert fast.duration == pytest.approx(slow.duration)
