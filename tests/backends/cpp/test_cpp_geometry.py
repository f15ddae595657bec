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
from rdsl.backends.world.contact import ContactHit, first_contact
from rdsl.backends.world.objects import WorldObject, contains_point, grasp_target
from rdsl.ir import transformation as tf
from rdsl.ir.poses import Matrix, cvector_to_matrix, matrix_to_cvector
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


def pose(rng: np.random.Generator, centre: Sequence[float], spread: float,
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


def box(name: str, m: Matrix, size: Sequence[float], *, fixed: bool = False,
        cylinder: bool = False) -> WorldObject:
    """A box of `size` (full extents), or a cylinder of radius size[0] and height size[1]."""
    extents = tuple(float(v) for v in (size[:2] if cylinder else size))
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
    cases = []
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
    cases = []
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
    lambda: tf.rotate_z(-20) << tf.translate((0.02, 0.0, 0.01)))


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

            kin.ik = ik  # type: ignore[method-assign]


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
