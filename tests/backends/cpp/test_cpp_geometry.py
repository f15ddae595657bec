"""The C++ Part B geometry (runtime/rdsl_runtime/{poses,paths,world,motions}.hpp) gives the
Python trace model's answers (backends/planning, backends/world) on many random inputs, on
both YuMi arms and the Panda: Cartesian samples and poses at 1e-9, joints found by IK (path
samples, joint targets, follower paths) and poses from forward kinematics at 1e-6
(`IK_JOINT_TOL`), contact fractions and points, grasp decisions identical, and the same
error codes and messages where a motion cannot be planned. One driver binary
(geometry_driver.cpp, compiled once) answers every case from stdin."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import cast

import attrs
import numpy as np
import pytest

from rdsl.backends.compare import IK_JOINT_TOL
from rdsl.backends.planning import motions
from rdsl.backends.planning.cartesian import CartesianSolver
from rdsl.backends.planning.paths import (
    CartesianPath,
    PathError,
    arc_path,
    sample_fractions,
    straight_path,
)
from rdsl.backends.planning.planner import PlanningError, PlanRequest
from rdsl.backends.trace.scene import Scene
from rdsl.backends.world.contact import ContactHit, first_contact
from rdsl.backends.world.objects import WorldObject, contains_point, grasp_target
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.poses import Matrix, cvector_to_matrix, matrix_to_cvector
from rdsl.ir.program import Loc, ObjectDecl
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel
from tests.backends.cpp import geometry_cases as gc

TOL = 1e-9
ARMS = {"yumi": ("left_arm", "right_arm"), "panda": ("panda_arm", "panda_arm_hand")}


@pytest.fixture(scope="module")
def driver(yumi: RobotModel, panda: RobotModel,
           tmp_path_factory: pytest.TempPathFactory) -> gc.GeometryDriver:
    return gc.GeometryDriver.build((yumi, panda), tmp_path_factory.mktemp("geometry"))


def rng_of(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def rotation(rng: np.random.Generator, max_degrees: float) -> Matrix:
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle = math.radians(rng.uniform(0, max_degrees))
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def pose(rng: np.random.Generator, centre: Sequence[float] | Matrix, spread: float,
         max_degrees: float = 180.0) -> Matrix:
    m = np.eye(4)
    m[:3, :3] = rotation(rng, max_degrees)
    m[:3, 3] = np.asarray(centre, dtype=float) + rng.uniform(-spread, spread, 3)
    return m


def nudged(rng: np.random.Generator, m: Matrix, reach: float, degrees: float) -> Matrix:
    """`m` moved by up to `reach` metres and turned by up to `degrees`."""
    out = np.array(m, dtype=float)
    out[:3, :3] = out[:3, :3] @ rotation(rng, degrees)
    out[:3, 3] += rng.uniform(-reach, reach, 3)
    return out


def configuration(rng: np.random.Generator, kin: ChainKinematics) -> tuple[float, ...]:
    """A random configuration in the middle 60% of every joint's range."""
    lo, hi = np.asarray(kin.lower), np.asarray(kin.upper)
    mid, half = 0.5 * (lo + hi), 0.3 * (hi - lo)
    return tuple(float(v) for v in rng.uniform(mid - half, mid + half))


def box(name: str, m: Matrix, size: Sequence[float] | Matrix, *, fixed: bool = False,
        cylinder: bool = False) -> WorldObject:
    """A box of `size` (full extents), or a cylinder of radius size[0] and height size[1]."""
    extents = tuple(float(v) for v in (list(size)[:2] if cylinder else size))
    return WorldObject(name, "cylinder" if cylinder else "box", extents, fixed, m)


def assert_close(a: object, b: object, tol: float, what: object) -> None:
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert x.shape == y.shape, (what, x.shape, y.shape)
    assert np.all(np.abs(x - y) <= tol), (what, float(np.max(np.abs(x - y))))


def assert_same_hit(cpp: ContactHit | None, py: ContactHit | None, tol: float,
                    what: object) -> None:
    assert (cpp is None) == (py is None), (what, cpp, py)
    if cpp is not None and py is not None:
        assert (cpp.object, cpp.by) == (py.object, py.by), what
        assert abs(cpp.fraction - py.fraction) <= tol, (what, cpp.fraction, py.fraction)
        assert_close(cpp.point, py.point, tol, what)


# --- paths, contact and grasping: pure geometry, 1e-9 ---------------------------------------

def random_path(rng: np.random.Generator) -> tuple[CartesianPath, Sequence[float] | None]:
    start = pose(rng, (0.4, 0.0, 0.3), 0.2)
    end = nudged(rng, start, 0.15, rng.choice([0.0, 5.0, 60.0, 179.0]))
    if rng.random() < 0.35:
        middle = 0.5 * (start[:3, 3] + end[:3, 3]) + rng.uniform(-0.05, 0.05, 3)
        if rng.random() < 0.1:
            middle = 0.5 * (start[:3, 3] + end[:3, 3])  # collinear: no arc
        via = tuple(float(v) for v in middle)
        try:
            return arc_path(start, via, end), via
        except PathError:
            return CartesianPath(start, end, "arc"), via
    if rng.random() < 0.2:
        end[:3, :3] = start[:3, :3]  # constant orientation
    return straight_path(start, end), None


def test_cartesian_samples_agree(driver: gc.GeometryDriver) -> None:
    rng = rng_of(1)
    cases = [random_path(rng) for _ in range(120)]
    answers = driver.run([f"path {gc.path(p, via)}" for p, via in cases])
    failed = 0
    for (p, via), line in zip(cases, answers, strict=True):
        if p.kind == "arc" and p.centre is None:  # collinear points: the same refusal
            assert via is not None
            with pytest.raises(PathError) as err:
                arc_path(p.start, via, p.end)
            assert gc.error_of(line) == ("arc-collinear", err.value.message)
            failed += 1
            continue
        t = gc.Tokens(line)
        fractions = sample_fractions(p)
        assert t.count() == len(fractions)
        for s in fractions:
            assert abs(t.number() - s) <= TOL
            assert_close(t.matrix(), p.pose_at(s), TOL, s)
        assert abs(t.number() - p.length) <= TOL
        assert abs(t.number() - p.rotation) <= TOL
    assert 0 < failed < len(cases)


def random_world(rng: np.random.Generator, p: CartesianPath) -> list[WorldObject]:
    """Boxes and cylinders across the path (some turned), beside it, and a table."""
    world = []
    for k in range(int(rng.integers(1, 5))):
        at = p.pose_at(float(rng.uniform(0.1, 0.95)))[:3, 3]
        size = rng.uniform(0.01, 0.08, 3)
        m = pose(rng, at, 0.03, rng.choice([0.0, 30.0, 180.0]))
        world.append(box(f"o{k}", m, size, cylinder=bool(rng.random() < 0.3),
                         fixed=bool(rng.random() < 0.2)))
    if rng.random() < 0.5:
        table = np.eye(4)
        table[2, 3] = float(rng.uniform(-0.1, 0.3))
        world.append(box("table", table, (2.0, 2.0, 0.02), fixed=True))
    return world


def random_held(rng: np.random.Generator) -> list[tuple[WorldObject, Matrix]]:
    if rng.random() < 0.5:
        return []
    relative = pose(rng, (0.0, 0.0, 0.05), 0.02, 40.0)
    return [(box("part", np.eye(4), rng.uniform(0.01, 0.05, 3)), relative)]


def test_first_contact_agrees(driver: gc.GeometryDriver) -> None:
    rng = rng_of(2)
    cases: list[tuple[CartesianPath, Sequence[float] | None, list[WorldObject],
                      list[tuple[WorldObject, Matrix]], str]] = []
    while len(cases) < 90:
        p, via = random_path(rng)
        if p.kind == "arc" and p.centre is None:
            continue
        cases.append((p, via, random_world(rng, p), random_held(rng),
                      "sampled" if rng.random() < 0.2 else "auto"))
    answers = driver.run([f"contact {gc.path(p, via)} {gc.objects(world)} {gc.held(hold)} "
                          f"{method}" for p, via, world, hold, method in cases])
    hits = 0
    for (p, _, world, hold, method), line in zip(cases, answers, strict=True):
        py = first_contact(p, world, hold, method=method)  # type: ignore[arg-type]
        cpp = gc.Tokens(line).hit()
        assert_same_hit(cpp, py, TOL, line)
        hits += py is not None
    assert 20 < hits < len(cases)  # both outcomes are exercised


def test_grasp_decisions_agree(driver: gc.GeometryDriver) -> None:
    rng = rng_of(3)
    cases: list[tuple[list[WorldObject], Matrix]] = []
    for _ in range(200):
        objs = [box(f"b{k}", pose(rng, (0.4, 0.0, 0.1), 0.05), rng.uniform(0.02, 0.1, 3),
                    cylinder=bool(rng.random() < 0.3), fixed=bool(rng.random() < 0.2))
                for k in range(int(rng.integers(1, 4)))]
        if rng.random() < 0.2:  # an exact tie: a copy at the same place, declared later
            objs.append(box("twin", objs[0].pose, objs[0].size, cylinder=objs[0].shape ==
                            "cylinder"))
        point = objs[0].pose[:3, 3] + rng.uniform(-0.05, 0.05, 3)
        cases.append((objs, point))
    answers = driver.run([f"grasp {gc.objects(objs)} {gc.nums(point)}"
                          for objs, point in cases])
    grasped = set()
    for (objs, point), line in zip(cases, answers, strict=True):
        words = line.split()
        name = grasp_target(objs, point)
        assert words[0] == (name or "-"), line
        assert words[1:] == ["1" if contains_point(o, point) else "0" for o in objs]
        grasped.add(name)
    assert None in grasped and "b0" in grasped and len(grasped) > 2


# --- motions on the robots: IK and FK, 1e-6 -------------------------------------------------

def start_request(model: RobotModel, component: str, kind: str,
                  start: Sequence[float], **fields: object) -> PlanRequest:
    fields.setdefault("target", None)
    return PlanRequest(component, kind, model.groups[component].joints,  # type: ignore[arg-type]
                       tuple(start), **fields)  # type: ignore[arg-type]


def python_plan(solver: CartesianSolver, request: PlanRequest
                ) -> motions.PathPlan | tuple[str, str]:
    try:
        return motions.plan_path(solver, request)
    except PlanningError as err:
        return err.code, err.message


def assert_same_plan(cpp_line: str, py: motions.PathPlan | tuple[str, str],
                     cartesian_tcp: bool, what: object) -> None:
    """One plan: joints at IK_JOINT_TOL; the TCP samples of a Cartesian path (given by the
    program) at 1e-9, those from forward kinematics at IK_JOINT_TOL."""
    if isinstance(py, tuple):
        assert gc.error_of(cpp_line) == py, (what, cpp_line[:300])
        return
    assert gc.error_of(cpp_line) is None, (what, cpp_line[:300], py.joints)
    cpp = gc.parse_plan(cpp_line)
    tcp_tol = TOL if cartesian_tcp else IK_JOINT_TOL
    assert_close(cpp.joints, py.joints, IK_JOINT_TOL, what)
    assert_close(cpp.joint_path, py.joint_path, IK_JOINT_TOL, what)
    assert_close(cpp.tcp_path, py.tcp_path, tcp_tol, what)
    assert_close(cpp.pose, py.pose, tcp_tol, what)
    assert abs(cpp.length - py.length) <= tcp_tol * max(1, len(py.tcp_path)), what
    assert_same_hit(cpp.contact, py.contact, TOL, what)
    assert_close(cpp.via_poses, py.via_poses, TOL, what)
    assert cpp.approach == py.approach


def tool_of(rng: np.random.Generator) -> CVectorValue | None:
    if rng.random() < 0.6:
        return None
    return CVectorValue((0.0, 0.0, float(rng.uniform(0.0, 0.08)), 0.0, 0.0,
                         float(rng.choice([0.0, 90.0, 45.0]))))


def _mapped(m: Matrix) -> CVectorValue:
    return CVectorValue(matrix_to_cvector(m))


TRANSFORMATIONS: tuple[Callable[[], tf.Transformation], ...] = (
    tf.identity, lambda: tf.rotate_z(30), lambda: tf.mirror_y(),
    lambda: tf.rotate_z(-20) << tf.translate((0.02, 0.0, 0.01)),
    lambda: tf.scale(1.5) << tf.mirror_x() << tf.rotate_y(10))


def cartesian_cases(model: RobotModel, rng: np.random.Generator, count: int
                    ) -> list[tuple[PlanRequest, bool]]:
    """(request, whether its TCP samples are the program's path) of every path kind but
    follow, on both chains of the robot."""
    solver = CartesianSolver(model, model.start_configuration())
    out: list[tuple[PlanRequest, bool]] = []
    for index in range(count):
        component = ARMS[model.name][index % 2]
        kin = solver.kinematics(component)
        start = configuration(rng, kin)
        tool = tool_of(rng)
        here = solver.tcp_pose(component, start, tool)
        assert here is not None
        end = nudged(rng, here, 0.12, 25.0)
        kind = ("moveLinear", "moveArc", "moveRelative", "contactMove", "moveVia")[index % 5]
        fields: dict[str, object] = {"target": _mapped(end), "tool": tool}
        if kind == "moveArc":
            middle = 0.5 * (here[:3, 3] + end[:3, 3])
            if index % 7:
                middle = middle + rng.uniform(-0.04, 0.04, 3)
            fields["vias"] = (CVectorValue((*middle, 0.0, 0.0, 0.0)),)
        elif kind == "moveRelative":
            displacement = nudged(rng, np.eye(4), 0.06, 15.0)
            fields["target"] = _mapped(displacement)
            fields["transformation"] = TRANSFORMATIONS[index % len(TRANSFORMATIONS)]()
        elif kind == "contactMove":
            straight = straight_path(here, cvector_to_matrix(_mapped(end).values))
            fields["obstacles"] = tuple(random_world(rng, straight))
            fields["held"] = tuple(random_held(rng))
        elif kind == "moveVia":
            fields["vias"] = tuple(_mapped(nudged(rng, here, 0.08, 20.0))
                                   for _ in range(int(rng.integers(1, 3))))
        out.append((start_request(model, component, kind, start, **fields),
                    kind in ("moveLinear", "moveArc", "moveRelative", "contactMove")))
    return out


class ConvergenceRecorder:
    """Wraps the Python solver's IK to record whether every call in a plan converged (within
    0.1 mm and 0.1 degree). Where one did not, the answer is the best of attempts that
    iterated to their end without converging: those amplify rounding differences (pinocchio
    and LAPACK against the C++ port, which agree to ~1e-15 per step), so the two sides may
    pick different near-misses there (docs/decisions.md)."""

    def __init__(self, solver: CartesianSolver, components: Sequence[str]) -> None:
        self.converged = True
        for component in components:
            kin = solver.kinematics(component)
            original = kin.ik

            def ik(*args: object, _original: Callable[..., object] = original,
                   **kwargs: object) -> object:
                result = _original(*args, **kwargs)
                self.converged = self.converged and bool(result.ok)  # type: ignore[attr-defined]
                return result

            setattr(kin, "ik", ik)  # noqa: B010 (an instance attribute over the method)


def compare_plans(model: RobotModel, driver: gc.GeometryDriver,
                  cases: Sequence[tuple[PlanRequest, bool]]) -> tuple[dict[str, set[str]], int]:
    """Plan every case on both sides; every plan whose Python IK converged everywhere must
    agree (assert_same_plan). Returns the outcomes per kind and how many of the others
    disagreed (checked to be a small minority by the callers)."""
    answers = driver.run([f"robot {model.name}"] + [f"plan {gc.request(r)}" for r, _ in cases])
    assert answers[0] == "ok"
    solver = CartesianSolver(model, model.start_configuration())
    recorder = ConvergenceRecorder(solver, ARMS[model.name])
    outcomes: dict[str, set[str]] = {}
    chaotic = 0
    for (request, cartesian), line in zip(cases, answers[1:], strict=True):
        recorder.converged = True
        py = python_plan(solver, request)
        what = (request.component, request.kind, line[:200])
        if recorder.converged:
            assert_same_plan(line, py, cartesian, what)
        else:
            try:
                assert_same_plan(line, py, cartesian, what)
            except AssertionError:
                chaotic += 1
        outcomes.setdefault(request.kind, set()).add(py[0] if isinstance(py, tuple) else "ok")
    return outcomes, chaotic


@pytest.mark.parametrize("robot", ["yumi", "panda"])
def test_path_motions_agree(robot: str, yumi: RobotModel, panda: RobotModel,
                            driver: gc.GeometryDriver) -> None:
    model = yumi if robot == "yumi" else panda
    cases = cartesian_cases(model, rng_of(4 if robot == "yumi" else 5), 80)
    outcomes, chaotic = compare_plans(model, driver, cases)
    assert all("ok" in found for found in outcomes.values()), outcomes
    assert any(len(found) > 1 for found in outcomes.values()), outcomes  # errors too
    assert chaotic <= len(cases) // 20, chaotic
    print(f"{robot}: {chaotic} of {len(cases)} plans differ after an IK that did not "  # noqa: T201
          "converge")


def test_follower_paths_agree(yumi: RobotModel, driver: gc.GeometryDriver) -> None:
    """`right_arm follows left_arm` (B4): the follower's path pose(M)·X along the master's
    samples (1e-9) and its joints (1e-6), or the same follow-infeasible error."""
    rng = rng_of(6)
    solver = CartesianSolver(yumi, yumi.start_configuration())
    cases: list[tuple[PlanRequest, bool]] = []
    while len(cases) < 30:
        left = configuration(rng, solver.kinematics("left_arm"))
        right = configuration(rng, solver.kinematics("right_arm"))
        here = solver.tcp_pose("left_arm", left)
        assert here is not None
        master = python_plan(solver, start_request(
            yumi, "left_arm", "moveLinear", left, target=_mapped(nudged(rng, here, 0.08, 15.0))))
        if isinstance(master, tuple):
            continue
        tool = tool_of(rng)
        follower = solver.tcp_pose("right_arm", right, tool)
        assert follower is not None
        offset = np.linalg.inv(master.tcp_path[0]) @ follower
        cases.append((start_request(yumi, "right_arm", "follow", right, tool=tool,
                                    master_path=master.tcp_path, offset=offset), True))
    outcomes, chaotic = compare_plans(yumi, driver, cases)
    assert outcomes["follow"] >= {"ok", "follow-infeasible"}, outcomes
    assert chaotic <= 1, chaotic


def test_joint_motions_and_targets_agree(yumi: RobotModel, panda: RobotModel,
                                         driver: gc.GeometryDriver) -> None:
    """moveTo(CVector): the IK target (1e-6) and its sampled joint line with the TCP there;
    moveTo(JVector) and gripper motions: the joint line (1e-9) and TCP samples; the TCP of
    forward kinematics with a tool; an unreachable pose's message."""
    for model, seed in ((yumi, 7), (panda, 8)):
        rng = rng_of(seed)
        solver = CartesianSolver(model, model.start_configuration())
        gripper = model.end_effectors[0].group
        lines = [f"robot {model.name}"]
        expected: list[tuple[str, object]] = []
        for index in range(24):
            component = ARMS[model.name][index % 2]
            kin = solver.kinematics(component)
            start, end = configuration(rng, kin), configuration(rng, kin)
            tool = tool_of(rng)
            lines.append(f"fk {component} {gc.values(start)} {gc.cvector(tool)}")
            expected.append(("fk", solver.tcp_pose(component, start, tool)))
            target = _mapped(kin.fk(end)) if index % 12 else CVectorValue((0.9, 0.9, 0.9, 0, 0,
                                                                          0))
            request = start_request(model, component, "moveTo", start, target=target, tool=tool)
            lines.append(f"solve {gc.request(request)}")
            try:
                q = solver.solve(request, target, tuple(start))
                expected.append(("solve", (q, motions.joint_motion(solver, request, start, q))))
            except PlanningError as err:
                expected.append(("error", (err.code, err.message)))
            request = start_request(model, component, "moveTo", start, tool=tool)
            lines.append(f"jointmotion {gc.request(request)} {gc.values(end)}")
            expected.append(("line", motions.joint_motion(solver, request, start, end)))
        hand = model.groups[gripper].joints
        closed = tuple(model.groups[gripper].states["close"][j] for j in hand)
        opened = (0.0,) * len(hand)
        request = start_request(model, gripper, "state", opened)
        lines.append(f"jointmotion {gc.request(request)} {gc.values(closed)}")
        expected.append(("line", motions.joint_motion(solver, request, opened, closed)))
        kinds = set()
        for (kind, py), line in zip(expected, driver.run(lines)[1:], strict=True):
            t = gc.Tokens(line)
            if kind == "fk":
                assert_close(t.matrix(), py, TOL, line)
                continue
            if kind == "error":
                assert gc.error_of(line) == py
                kinds.add(kind)
                continue
            joint_path: object
            tcp_path: object
            if kind == "solve":
                q, (joint_path, tcp_path) = py  # type: ignore[misc]
                assert_close(t.values(), q, IK_JOINT_TOL, line)
                tol = IK_JOINT_TOL
            else:
                joint_path, tcp_path = py  # type: ignore[misc]
                tol = TOL
            assert_close([t.values() for _ in range(t.count())], joint_path, tol, line)
            if kind == "line":
                assert t.word() == ("notcp" if tcp_path is None else "tcp")
            if tcp_path is None:
                assert t.count() == 0
            else:
                assert_close(t.matrices(), tcp_path, IK_JOINT_TOL, line)
            kinds.add(kind)
        assert kinds == {"solve", "error", "line"}


def test_the_scene_agrees(driver: gc.GeometryDriver) -> None:
    """Grasp, carry, hand-over and release (B5, trace/scene.py) in random sequences: the same
    objects grasped, the same holders, the same poses (1e-9) and contactMove worlds."""
    rng = rng_of(9)
    grippers = ("left_gripper", "right_gripper")
    for _ in range(25):
        decls = [ObjectDecl(f"o{k}", f"o{k}", "cylinder" if k == 2 else "box", k == 3,
                            matrix_to_cvector(pose(rng, (0.4, 0.0, 0.1), 0.04)),
                            (0.03, 0.05) if k == 2 else tuple(rng.uniform(0.04, 0.1, 3)),
                            Loc(k + 1, 1)) for k in range(4)]
        scene = Scene.of(decls)
        world = [box(d.name, cvector_to_matrix(d.pose), d.size, fixed=d.fixed,
                     cylinder=d.shape == "cylinder") for d in decls]
        ops: list[str] = []
        expected: list[tuple[str, object]] = []
        tcp = {g: pose(rng, (0.4, 0.0, 0.1), 0.05) for g in grippers}
        for _ in range(12):
            g = grippers[int(rng.integers(2))]
            choice = rng.random()
            if choice < 0.4:
                tcp[g] = pose(rng, scene.objects[f"o{int(rng.integers(4))}"].pose[:3, 3], 0.02)
                name = scene.grasp_target(tcp[g][:3, 3], g)
                if name is not None:
                    scene.grasp(g, name, tcp[g])
                ops.append(f"grasp {g} {gc.nums(tcp[g])}")
                expected.append(("grasp", name or "-"))
            elif choice < 0.7:
                tcp[g] = nudged(rng, tcp[g], 0.05, 30.0)
                ops.append(f"carry {g} {gc.nums(tcp[g])}")
                expected.append(("carry", len(scene.carry(g, tcp[g]))))
            elif choice < 0.85:
                other = grippers[1 - grippers.index(g)]
                ops.append(f"release {g} 1 {other} {gc.nums(tcp[other])}")
                expected.append(("release", [f"{n}->{h or '-'}" for n, h in
                                             scene.release(g, {other: tcp[other]})]))
            else:
                ops.append(f"world {g} {gc.nums(tcp[g])}")
                obstacles, held = scene.obstacles_and_held(g, tcp[g])
                expected.append(("world", (obstacles, held)))
            expected.append(("state", [(o.pose.copy(), list(o.holders))
                                       for o in scene.objects.values()]))
        (line,) = driver.run([f"scene {gc.objects(world)} {' '.join(ops)} end"])
        t = gc.Tokens(line)
        for kind, py in expected:
            if kind == "grasp":
                assert t.word() == py
            elif kind == "carry":
                assert t.count() == py
            elif kind == "release":
                assert [t.word() for _ in py] == py  # type: ignore[attr-defined]
            elif kind == "world":
                obstacles, held = py  # type: ignore[misc]
                assert [t.word() for _ in range(t.count())] == [o.name for o in obstacles]
                assert t.count() == len(held)
                for o, relative in held:
                    assert t.word() == o.name
                    assert_close(t.matrix(), relative, TOL, o.name)
            else:
                assert t.word() == "|"
                for object_pose, holders in py:  # type: ignore[attr-defined]
                    assert_close(t.matrix(), object_pose, TOL, line[:100])
                    assert [t.word() for _ in range(t.count())] == holders
                assert t.word() == "|"


def test_a_part_b_program_carries_every_chain_and_the_end_effectors(yumi: RobotModel) -> None:
    """The robot data of a Part B program: every chain (its TCP is read by grasping, getters
    and `follows`, not only by moveTo) and the grippers' chains; a Part A program carries only
    the chains its moveTos move."""
    from rdsl.backends.cpp.robot_data import description_source
    from tests.backends.partb_builders import box as declared_box

    joints = {name: group.joints for name, group in yumi.groups.items()}
    part_a = ir.Program("t.rdsl", "yumi", tuple(yumi.groups), joints, {}, ())
    part_b = attrs.evolve(part_a, objects=(declared_box("lego", (0.4, 0, 0.1, 0, 0, 0),
                                                        (0.02, 0.02, 0.02)),))
    a, b = ("\n".join(description_source(p, yumi, False)) for p in (part_a, part_b))
    assert 'robot.chains["left_arm"]' not in a
    for chain in ("left_arm", "right_arm"):
        assert f'robot.chains["{chain}"]' in b
    for gripper, chain in (("left_gripper", "left_arm"), ("right_gripper", "right_arm")):
        assert f'rdsl_rt::EndEffector{{"{gripper}", "{chain}"}}' in b


def test_a_non_finite_pose_is_listed_as_python_writes_it(driver: gc.GeometryDriver) -> None:
    """The `the pose [...] is not finite` message lists the values as Python's repr does."""
    rng = rng_of(10)
    values = [0.0, -0.0, 1.0, 180.0, 0.1, 1e-4, 1e-5, 123456789012345.6, 1e16, 1e22, -2.5e-7,
              math.inf, -math.inf, math.nan, 5e-324, 1.7976931348623157e308,
              *(float(v) for v in rng.normal(0, 1, 40)),
              *(float(v) for v in 10.0 ** rng.uniform(-12, 20, 40) * rng.choice([-1, 1], 40))]
    (line,) = driver.run([f"repr {gc.values(values)}"])
    assert line.split() == [repr(v) for v in values]


STENMARK = Path(__file__).resolve().parents[3] / "examples" / "stenmark"


def test_the_stenmark_motions_agree(yumi: RobotModel, driver: gc.GeometryDriver,
                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """Every motion the Python trace model plans in five examples/stenmark programs (all the
    Part B motion kinds they use: moveLinear, moveVia, moveRelative, contactMove against
    their objects and held parts, follows, gripper and moveTo motions), planned again in
    C++ from the same requests: every IK of these programs converges, so all agree."""
    from rdsl.backends.registry import RunOptions
    from rdsl.running import run_file

    recorded: list[tuple[str, PlanRequest, object, object]] = []
    starts: list[dict[str, float]] = []
    plan_path, joint_motion, solve = motions.plan_path, motions.joint_motion, \
        CartesianSolver.solve

    def record_plan(solver: CartesianSolver, request: PlanRequest) -> motions.PathPlan:
        starts.append(solver.start)
        result = plan_path(solver, request)
        recorded.append(("plan", request, None, result))
        return result

    def record_line(solver: CartesianSolver, request: PlanRequest, start: tuple[float, ...],
                    end: tuple[float, ...]) -> object:
        result = joint_motion(solver, request, start, end)
        recorded.append(("line", request, end, result))
        return result

    def record_solve(solver: CartesianSolver, request: PlanRequest, target: CVectorValue,
                     start: tuple[float, ...]) -> tuple[float, ...]:
        result = solve(solver, request, target, start)
        recorded.append(("solve", request, target, result))
        return result

    monkeypatch.setattr(motions, "plan_path", record_plan)
    monkeypatch.setattr(motions, "joint_motion", record_line)
    monkeypatch.setattr(CartesianSolver, "solve", record_solve)
    for name in ("bagge", "exp", "give", "sidefold3", "WorkspaceMajLego"):
        outcome = run_file(STENMARK / f"{name}.rdsl", yumi, "trace",
                           RunOptions(time_model="unit"))
        assert not outcome.failed, name
    monkeypatch.undo()
    assert all(s == yumi.start_configuration() for s in starts)  # the driver's start state
    lines = ["robot yumi"]
    for kind, request, extra, _ in recorded:
        if kind == "plan":
            lines.append(f"plan {gc.request(request)}")
        elif kind == "line":
            lines.append(f"jointmotion {gc.request(request)} {gc.values(extra)}")  # type: ignore[arg-type]
        else:
            assert isinstance(extra, CVectorValue)
            lines.append(f"solve {gc.request(attrs.evolve(request, target=extra))}")
    kinds = set()
    for (kind, request, _, result), line in zip(recorded, driver.run(lines)[1:], strict=True):
        what = (kind, request.component, request.kind)
        kinds.add(request.kind)
        if kind == "plan":
            assert_same_plan(line, result, request.kind != "moveVia", what)  # type: ignore[arg-type]
            continue
        t = gc.Tokens(line)
        if kind == "solve":
            assert_close(t.values(), result, IK_JOINT_TOL, what)
            continue
        line_path, line_tcp = cast(tuple[object, object], result)
        assert_close([t.values() for _ in range(t.count())], line_path, TOL, what)
        assert t.word() == ("notcp" if line_tcp is None else "tcp")
        if line_tcp is not None:
            assert_close(t.matrices(), line_tcp, IK_JOINT_TOL, what)
    assert kinds >= {"moveLinear", "moveVia", "moveRelative", "contactMove", "follow",
                     "moveTo", "state"}, kinds
