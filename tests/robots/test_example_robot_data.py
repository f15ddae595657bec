"""Robots described by others: every SRDF of the `example-robot-data` package (a test
dependency) with its URDF, and a two-arm program on the PR2's MoveIt SRDF.

- Every SRDF with a URDF loads as MoveIt loads it (but one, whose state is outside the
  limits), and then every chain of it has forward and inverse kinematics. What names
  joints, links or groups the robot lacks (most of these SRDFs were written for pinocchio,
  not MoveIt) is skipped with a warning that names a file and line. `EXPECTED` is the
  report: the warning codes of each.
- The PR2 (`pr2_manipulation.srdf`: groups and `passive_joint` name its virtual joint,
  the forearm and wrist rolls are continuous, `head` is a list of joints that forms a
  chain, `base` cannot move) runs a program in the trace back end, in PyBullet (its meshes
  are `package://` URIs) and as generated C++.
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from rdsl.api import check_source
from rdsl.ast_spec.source import Severity
from rdsl.backends.cpp import build_cpp
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.pybullet.simulator import CollisionChecker
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.trace_format import Trace, TraceMotion
from rdsl.ir import program as ir
from rdsl.ir.errorcodes import codes
from rdsl.ir.poses import matrix_to_si, rpy_to_matrix
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.library import load_robot_files
from rdsl.robots.meshes import mesh_references
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.harness import Compiler, assert_same_run, run_cpp, run_python
from tests.robots.example_robot_data import pr2, pr2_files, robots_folder, srdf_files, urdf_of

NO_URDF = "no URDF"
EXPECTED: dict[str, str | dict[str, int]] = {
    "a1_description/srdf/a1.srdf": {},
    "alex_description/srdf/alex_nub_hands.srdf": {"robot-unknown-link": 2},
    "alex_description/srdf/alex_psyonic_hands.srdf": {"robot-unknown-mimic": 8,
                                                      "robot-state-clamped": 2,
                                                      "robot-unknown-link": 2},
    "alex_description/srdf/alex_sake_hands.srdf": {"robot-unknown-link": 2},
    "alexander_description/srdf/alexander.srdf": {"robot-unknown-joint": 33,
                                                  "robot-unknown-link": 5},
    "anymal_b_simple_description/srdf/anymal-kinova.srdf": {},
    "anymal_b_simple_description/srdf/anymal.srdf": {},
    "anymal_c_simple_description/srdf/anymal.srdf": {},
    "b1_description/srdf/b1-z1.srdf": {"robot-state-other-joint": 2},
    "b1_description/srdf/b1.srdf": {},
    "baxter_description/srdf/baxter_manipulation.srdf": {"robot-unknown-joint": 38},
    "bolt_description/srdf/bolt.srdf": {"robot-unknown-joint": 1},
    "borinot_description/srdf/borinot_flying_arm_2.srdf": {"robot-unknown-link": 1,
                                                           "robot-missing-attribute": 1},
    "cassie_description/srdf/cassie_v2.srdf": NO_URDF,
    "centauro_description/srdf/centauro.srdf": {"robot-default-limits": 4},
    "finger_edu_description/srdf/finger_edu.srdf": {"robot-state-other-joint": 1},
    "go1_description/srdf/go1.srdf": {},
    "go2_description/srdf/go2.srdf": {},
    "hextilt_description/srdf/hextilt_flying_arm_5.srdf": {"robot-unknown-link": 1,
                                                           "robot-missing-attribute": 1},
    "hyq_description/srdf/hyq.srdf": {"robot-unknown-group": 9},
    "icub_description/srdf/icub.srdf": {"robot-not-a-chain": 2, "robot-unknown-joint": 1},
    "kinova_description/srdf/kinova.srdf": {"robot-missing-attribute": 1},
    "panda_description/srdf/panda.srdf": {},
    "pr2_description/srdf/pr2.srdf": {},
    "pr2_description/srdf/pr2_manipulation.srdf": {},
    "romeo_description/srdf/romeo.srdf": {"robot-state-other-joint": 1,
                                          "robot-unknown-joint": 8},
    "romeo_description/srdf/romeo_moveit.srdf": {},
    "romeo_description/srdf/romeo_small.srdf": {"robot-state-other-joint": 1,
                                                "robot-unknown-joint": 6},
    "simple_humanoid_description/srdf/simple_humanoid.srdf": {"robot-unknown-link": 4,
                                                              "robot-unknown-group": 1},
    "simple_humanoid_description/srdf/simple_humanoid_classical.srdf": {
        "robot-unknown-link": 4, "robot-unknown-group": 1},
    "solo_description/srdf/solo.srdf": {"robot-unknown-group": 9},
    "talos_data/srdf/talos.srdf": {"robot-unknown-joint": 1},
    "ur_description/srdf/ur3_gripper.srdf": {"robot-no-groups": 1},
    "ur_description/srdf/ur5.srdf": {"robot-no-groups": 1},
    "ur_description/srdf/ur5_gripper.srdf": {"robot-no-groups": 1},
    "ur_description/srdf/ur5_joint_limited_robot.srdf": {"robot-no-groups": 1},
    "xarm_description/srdf/xarm7.srdf": {},
    "z1_description/srdf/z1.srdf": {"robot-unknown-link": 1, "robot-missing-attribute": 2},
}
"""What each SRDF of example-robot-data 6.0 gives: it loads, with the codes of the warnings
(counted) about what was skipped, as MoveIt skips it; or why it does not load. Cassie has
only SDF files, no URDF. alex_psyonic_hands' `default` state puts both thumbs 0.001 rad above
their upper limit of 0: clamped with a warning, as MoveIt clamps a start state within
`start_state_max_bounds_error` (`robot-state-clamped`)."""

SRDFS = srdf_files()


def key(srdf: Path) -> str:
    return srdf.relative_to(robots_folder()).as_posix()


def test_the_package_ships_the_srdfs_of_the_report() -> None:
    assert sorted(key(s) for s in SRDFS) == sorted(EXPECTED)
    assert sum(isinstance(outcome, dict) for outcome in EXPECTED.values()) == 37


@pytest.mark.parametrize("srdf", SRDFS, ids=key)
def test_every_srdf_with_a_urdf_loads_with_positioned_warnings(srdf: Path) -> None:
    expected = EXPECTED[key(srdf)]
    urdf = urdf_of(srdf)
    if urdf is None:
        assert expected == NO_URDF
        return
    model = load_robot_files(urdf, srdf)
    assert Counter(d.code for d in model.warnings) == expected
    for d in model.warnings:
        assert d.severity is Severity.WARNING and d.code in codes("robot")
        assert d.span.file in (str(urdf), str(srdf)) and d.span.line >= 1
        source_line = Path(d.span.file).read_text(encoding="utf-8").splitlines()[d.span.line - 1]
        assert "<" in source_line  # the line of the skipped element
    check_kinematics(model)


def check_kinematics(model: RobotModel) -> None:
    """Every chain of the robot: FK at the start state, IK back to it from nearby."""
    planner = model_planner_for(model)
    for group in model.chain_groups():
        kin = planner.kinematics(group)  # a PlanningError (a diagnostic) if it cannot
        start = kin.joint_vector(planner.start)
        target = kin.fk(start)
        seed = kin.clamp(start + 0.05)
        result = kin.ik(target, seed=seed, rest=start)
        assert result.ok, (model.name, group)
        assert np.allclose(kin.fk(result.q), target, atol=1e-3)


# --- the PR2 ---------------------------------------------------------------------------


def test_the_pr2_reads_as_moveit_reads_it() -> None:
    robot = pr2()
    assert robot.virtual_joints[0].name == "world_joint"
    assert robot.passive_joints == frozenset({"world_joint"})
    assert not robot.groups["base"].can_move
    assert robot.groups["base"].other_joints == ("world_joint",)
    left = robot.groups["left_arm"]
    assert left.joints == ("l_shoulder_pan_joint", "l_shoulder_lift_joint",
                           "l_upper_arm_roll_joint", "l_elbow_flex_joint",
                           "l_forearm_roll_joint", "l_wrist_flex_joint", "l_wrist_roll_joint")
    assert robot.group_joint_types("left_arm")[4::2] == ("continuous", "continuous")
    assert left.tcp_link == "l_wrist_roll_link"
    head = robot.groups["head"]  # listed joint by joint: a chain
    assert head.is_chain and head.joints == ("head_pan_joint", "head_tilt_joint")
    assert set(robot.chain_groups()) == {"left_arm", "left_arm_and_torso", "right_arm",
                                         "right_arm_and_torso", "head", "torso"}


def test_the_pr2_meshes_are_found_next_to_the_urdf() -> None:
    urdf, _ = pr2_files()
    references = mesh_references(urdf)
    assert len(references) > 50
    assert all(r.uri.startswith("package://example-robot-data/robots/pr2_description/")
               for r in references)
    package = robots_folder().parent  # .../share/example-robot-data
    assert all(r.path is not None and r.path.is_relative_to(package.resolve())
               for r in references)


def test_continuous_joints_are_one_angle_in_fk_and_ik() -> None:
    robot = pr2()
    kin = ChainKinematics(robot, "left_arm")
    assert kin.continuous.tolist() == [False, False, False, False, True, False, True]
    q = np.radians([10, 20, 30, -40, 20, -30, 50])
    turned = q + np.radians([0, 0, 0, 0, 360, 0, -720])  # whole turns of the rolls
    np.testing.assert_allclose(kin.fk(turned), kin.fk(q), atol=1e-12)
    # IK from a seed three turns along: the rolls stay within half a turn of the seed
    seed = q + np.radians([5, 5, 5, 5, 1080, 5, 1080])
    result = kin.ik(kin.fk(q), seed=seed)
    assert result.ok
    assert np.all(np.abs(result.q - seed)[kin.continuous] <= math.pi)
    np.testing.assert_allclose(kin.fk(result.q), kin.fk(q), atol=2e-4)


def test_pr2_fk_matches_pybullet_with_continuous_joints() -> None:
    robot = pr2()
    start = robot.start_configuration()
    with CollisionChecker(robot) as twin:  # PyBullet, with every URDF link kept
        for group in ("left_arm", "right_arm", "head"):
            kin = ChainKinematics(robot, group)
            rng = np.random.default_rng(7)
            low = np.where(np.isfinite(kin.lower), kin.lower, -3 * math.pi)
            high = np.where(np.isfinite(kin.upper), kin.upper, 3 * math.pi)
            for q in (rng.uniform(low, high) for _ in range(3)):
                twin.set_joints({**start, **kin.joint_values(q)})
                theirs, ours = twin.link_pose(kin.tcp_link), kin.fk(q)
                assert np.linalg.norm(ours[:3, 3] - theirs[:3, 3]) < 1e-6
                assert np.linalg.norm(pin.log3(ours[:3, :3].T @ theirs[:3, :3])) < 1e-6


PR2_PROGRAM = """\
// the PR2's two arms: reach in front, mirrored, together; then joint and named motions
left_arm is Arm
right_arm is Arm
CVector front = [0.60, 0.25, 0.90, 0, 0, 0]   // l_wrist_roll_link in base_footprint
void Arm.reach(CVector at)
    Arm.moveTo(at + [0.05, 0, 0.10, 0, 0, 0])
    Arm.moveTo(at)
left_arm.reach(front)
MirrorY
    right_arm.reach(front)
sync [left_arm right_arm]
left_arm.moveTo(<10, 20, 30, -40, 400, -30, -200>)   // forearm and wrist roll: continuous
right_arm.tuck_right_arm()
head.moveTo([-0.00818027, 0.034, 1.172125, 0, 20, 30])   // a chain of two listed joints
"""


def compiled(tmp_path: Path, source: str = PR2_PROGRAM) -> ir.Program:
    path = tmp_path / "pr2.rdsl"
    path.write_text(source, encoding="utf-8")
    result, program = compile_program(path, pr2())
    assert program is not None, [d.message for d in result.diagnostics]
    assert result.diagnostics == []
    return program


def si_matrix(pose: tuple[float, ...]) -> np.ndarray:
    """A trace pose (metres, radians) as a 4x4 matrix."""
    out = np.eye(4)
    out[:3, :3] = rpy_to_matrix(*pose[3:])
    out[:3, 3] = pose[:3]
    return out


def assert_pose_close(a: tuple[float, ...] | None, b: tuple[float, ...] | None,
                      metres: float) -> None:
    assert a is not None and b is not None
    ma, mb = si_matrix(a), si_matrix(b)
    assert np.linalg.norm(ma[:3, 3] - mb[:3, 3]) < metres
    assert np.linalg.norm(pin.log3(ma[:3, :3].T @ mb[:3, :3])) < math.radians(0.1)


def check_pr2_plan(trace: Trace) -> list[TraceMotion]:
    """What both back ends must show of the PR2 program's plan."""
    robot = pr2()
    motions = trace.motions
    assert [(m.component, m.line) for m in motions] == [
        ("left_arm", 6), ("left_arm", 7), ("right_arm", 6), ("right_arm", 7),
        ("left_arm", 12), ("right_arm", 13), ("head", 14)]
    kinematics = {g: ChainKinematics(robot, g) for g in ("left_arm", "right_arm", "head")}
    for m in (*motions[:4], motions[6]):  # Cartesian targets: the IK places the TCP there
        assert m.target_joints is not None
        reached = matrix_to_si(kinematics[m.component].fk(np.array(m.target_joints)))
        assert_pose_close(reached, m.target_pose, metres=1e-4)
    left, right = motions[1].target_pose, motions[3].target_pose
    assert left is not None and right is not None
    np.testing.assert_allclose(right[:3], (left[0], -left[1], left[2]), atol=1e-12)
    # the sync: both arms' next motions wait for the later of the two arms
    (sync,) = trace.syncs
    assert sync.time == max(motions[1].end, motions[3].end)
    assert motions[4].start == motions[5].start == sync.time
    # the continuous rolls keep their value (no wrapping); the state is the SRDF's
    assert motions[4].target_joints == tuple(math.radians(v)
                                             for v in (10, 20, 30, -40, 400, -30, -200))
    tuck = robot.groups["right_arm"].states["tuck_right_arm"]
    assert motions[5].target_joints == tuple(tuck[j] for j in robot.groups["right_arm"].joints)
    return motions


def test_the_pr2_program_runs_in_the_trace_back_end(tmp_path: Path) -> None:
    result = get_backend("trace").run(compiled(tmp_path), pr2(), RunOptions(time_model="model"))
    assert result.warnings == ()
    motions = check_pr2_plan(result.trace)
    assert all(m.end > m.start for m in motions)  # timed by ruckig within the joint limits


def test_the_pr2_program_runs_in_pybullet(tmp_path: Path) -> None:
    # The PR2's collision meshes (convex hulls in PyBullet) touch in its start state, which
    # tucks only the right arm: collisions are warnings here, the motions are what is checked.
    result = get_backend("pybullet").run(compiled(tmp_path), pr2(),
                                         RunOptions(on_collision="warn"))
    motions = check_pr2_plan(result.trace)
    for m in motions:  # the simulated arms arrive where the plan sends them
        assert m.reached_pose is not None
        kin = ChainKinematics(pr2(), m.component)
        assert m.target_joints is not None
        planned = matrix_to_si(kin.fk(np.array(m.target_joints)))
        assert_pose_close(m.reached_pose, planned, metres=1e-3)


def test_the_pr2_program_as_generated_cpp_gives_the_python_trace(tmp_path: Path) -> None:
    source = PR2_PROGRAM.replace(
        "head.moveTo([-0.00818027, 0.034, 1.172125, 0, 20, 30])", "head.moveTo(<30, 20>)")
    program = compiled(tmp_path, source)
    build_cpp(program, pr2(), tmp_path / "package", executor="trace", force=True)
    compiler = Compiler(tmp_path)
    cpp, _ = run_cpp(compiler.program(tmp_path / "package"))
    python = run_python(program, pr2(), None)
    assert_same_run(cpp, python)
    assert cpp.trace is not None
    assert cpp.trace.motions[4].target_joints == tuple(
        math.radians(v) for v in (10, 20, 30, -40, 400, -30, -200))


def test_a_motion_of_the_pr2_base_is_refused_at_the_call() -> None:
    found = check_source("left_arm.tuck_left_arm()\nbase.moveTo(<0, 0, 0>)\n", pr2(),
                         "p.rdsl").diagnostics
    assert [(d.span.line, d.code) for d in found] == [(2, "component-cannot-move")]
    assert "world_joint is a virtual joint of the SRDF" in found[0].message
