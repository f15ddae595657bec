"""Differential test: random well-typed lowered programs run the same as generated C++ and in
the Python trace back end — the same motions, times, target poses and joint targets (within
1e-9; those solved by inverse kinematics within 1e-6), syncs, warnings and run-time errors
(division by zero, joint limits, Scale <= 0, unreachable poses ...).

Angles include the awkward ones (0, +-90, 180 degrees: gimbal lock and +-pi) so the rpy
conversions of both sides are compared where they are most fragile."""

from __future__ import annotations

import attrs
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.program import Loc, TypeName
from rdsl.ir.vectors import ComponentValue, CVectorValue, JVectorValue, ObjectValue
from rdsl.robots.model import RobotModel
from tests.backends.cpp.harness import Compiler, assert_same_run, run_many
from tests.backends.trace_builders import COMPONENT_JOINTS, program

AT = Loc(3, 7)
ANGLES = st.one_of(st.sampled_from([0.0, 90.0, -90.0, 180.0, -180.0, 45.0]),
                   st.floats(-360, 360, allow_nan=False))
FLOATS = st.floats(-2, 2, allow_nan=False)


#: Cartesian targets in front of the YuMi, most within both arms' reach, so that random
#: programs run on past their first Cartesian motion (IK in both back ends); the
#: transformations around them and random CVectors give unreachable ones too.
REACHABLE = st.tuples(st.floats(0.3, 0.5), st.floats(-0.3, 0.3), st.floats(0.1, 0.4),
                      st.sampled_from([180.0, 170.0]), st.sampled_from([0.0, 10.0]),
                      st.sampled_from([0.0, 45.0, 90.0, -90.0])).map(
    lambda v: ir.Const(CVectorValue(v), "CVector", AT))


def const(value: object, type_: TypeName) -> ir.Const:
    return ir.Const(value, type_, AT)


CONSTANTS: dict[str, st.SearchStrategy[ir.Expr]] = {
    "int": st.integers(-3, 3).map(lambda n: const(n, "int")),
    "float": FLOATS.map(lambda x: const(x, "float")),
    "CVector": st.tuples(FLOATS, FLOATS, FLOATS, ANGLES, ANGLES, ANGLES).map(
        lambda v: const(CVectorValue(v), "CVector")),
    "JVector": st.lists(st.floats(-20, 20, allow_nan=False), min_size=7, max_size=7).map(
        lambda v: const(JVectorValue(tuple(v)), "JVector")),
    "Transformation": st.sampled_from(
        [tf.mirror_y(), tf.mirror_x(), tf.rotate_z(30), tf.rotate_y(90), tf.scale(0.5),
         tf.translate((0.1, -0.05, 0.2))]).map(lambda t: const(t, "Transformation")),
}


def expression(type_: TypeName, variables: dict[TypeName, list[str]],
               depth: int = 2) -> st.SearchStrategy[ir.Expr]:
    """A random expression of `type_` over the declared `variables`."""
    leaves: list[st.SearchStrategy[ir.Expr]] = [CONSTANTS[type_]]
    if variables.get(type_):
        leaves.append(st.sampled_from(variables[type_]).map(
            lambda v: ir.VarRef(v, v.split("@")[0], type_, AT)))
    leaf = st.one_of(*leaves)
    if depth == 0:
        return leaf

    def sub(t: TypeName) -> st.SearchStrategy[ir.Expr]:
        return expression(t, variables, depth - 1)

    def binary(op: str, a: TypeName, b: TypeName) -> st.SearchStrategy[ir.Expr]:
        return st.tuples(sub(a), sub(b)).map(
            lambda p: ir.Binary(op, p[0], p[1], type_, AT))

    compound: list[st.SearchStrategy[ir.Expr]] = []
    if type_ == "int":
        compound += [binary(op, "int", "int") for op in "+-*"]
        compound.append(sub("int").map(lambda e: ir.Unary("-", e, "int", AT)))
    elif type_ == "float":
        compound += [binary("/", "int", "int"), binary("+", "float", "int"),
                     binary("*", "int", "float"), binary("/", "float", "float"),
                     sub("CVector").map(lambda e: ir.Length(e, AT))]
    elif type_ in ("CVector", "JVector"):
        compound += [binary("+", type_, type_), binary("-", type_, type_),
                     binary("*", "float", type_), binary("/", type_, "int"),
                     sub(type_).map(lambda e: ir.Unary("-", e, type_, AT))]
        if type_ == "CVector":
            compound.append(st.lists(sub("float"), min_size=6, max_size=6).map(
                lambda es: ir.MakeCVector(tuple(es), AT)))
    else:
        compound += [binary("<<", "Transformation", "Transformation"),
                     sub("CVector").map(lambda e: ir.MakeTransformation("Translate", e, AT)),
                     sub("float").map(lambda e: ir.MakeTransformation("Scale", e, AT)),
                     sub("int").map(lambda e: ir.MakeTransformation("RotateX", e, AT)),
                     sub("float").map(lambda e: ir.MakeTransformation("RotateZ", e, AT))]
    return st.one_of(leaf, *compound)


TYPES: tuple[TypeName, ...] = ("int", "float", "CVector", "JVector", "Transformation")


@st.composite
def statements(draw: st.DrawFn, variables: dict[TypeName, list[str]], line: list[int],
               depth: int = 0, count: int = 6) -> tuple[ir.Stmt, ...]:
    """A block of random well-typed statements; `line` numbers them in program order."""
    out: list[ir.Stmt] = []
    for _ in range(draw(st.integers(1, count))):
        line[0] += 1
        here = Loc(line[0], 1 + 4 * depth)
        kind = draw(st.sampled_from(["declare", "assign", "move", "move", "jmove", "state",
                                     "sync", "repeat", "transform"]))
        if kind == "declare" or (kind == "assign" and not any(variables.get(t) for t in TYPES)):
            type_ = draw(st.sampled_from(TYPES))
            var = f"x{line[0]}@{line[0]}:1"
            out.append(ir.Declare(var, var.split("@")[0], type_,
                                  draw(expression(type_, variables)), here))
            variables.setdefault(type_, []).append(var)
        elif kind == "assign":
            type_ = draw(st.sampled_from([t for t in TYPES if variables.get(t)]))
            var = draw(st.sampled_from(variables[type_]))
            out.append(ir.Assign(var, var.split("@")[0], draw(expression(type_, variables)), here))
        elif kind == "move":
            arm = draw(st.sampled_from(["left_arm", "right_arm"]))
            computed = draw(st.integers(0, 9)) == 0  # one target in ten an expression
            target = draw(expression("CVector", variables) if computed else REACHABLE)
            out.append(ir.Motion(arm, "moveTo", target, None, COMPONENT_JOINTS[arm], here))
        elif kind == "jmove":
            arm = draw(st.sampled_from(["left_arm", "right_arm"]))
            out.append(ir.Motion(arm, "moveTo", draw(expression("JVector", variables)), None,
                                 COMPONENT_JOINTS[arm], here))
        elif kind == "state":
            group = draw(st.sampled_from(["left_gripper", "right_arm", "both_arms"]))
            name = "open" if group == "left_gripper" else "ready"
            out.append(ir.Motion(group, "state", None, name, COMPONENT_JOINTS[group], here))
        elif kind == "sync":
            names = draw(st.lists(st.sampled_from(sorted(COMPONENT_JOINTS)), min_size=1,
                                  max_size=3, unique=True))
            out.append(ir.Sync(tuple(names), here))
        elif depth < 2 and kind == "repeat":
            count_expr = const(draw(st.integers(0, 2)), "int")
            out.append(ir.Repeat(count_expr, draw(statements(variables, line, depth + 1, 3)),
                                 here))
        elif depth < 2:
            t = draw(expression("Transformation", variables))
            out.append(ir.Transform(t, draw(statements(variables, line, depth + 1, 3)), here))
    return tuple(out)


@st.composite
def programs(draw: st.DrawFn) -> ir.Program:
    return program(*draw(statements({}, [0], 0, 25)))


@settings(max_examples=2, deadline=None, suppress_health_check=list(HealthCheck))
@given(progs=st.lists(programs(), min_size=3, max_size=3))
def test_random_programs_run_the_same_in_cpp_and_python(
        progs: list[ir.Program], yumi: RobotModel, cxx: Compiler,
        tmp_path_factory: pytest.TempPathFactory) -> None:
    """Three random Part A programs in one executable, each compared with Python."""
    workdir = tmp_path_factory.mktemp("differential")
    for cpp, py in run_many([(p, yumi) for p in progs], workdir, cxx):
        assert_same_run(cpp, py)


# --- Part B (docs/language.md B1-B7) --------------------------------------------------------

ARMS = ("left_arm", "right_arm")


def text_const(value: str) -> ir.Const:
    return ir.Const(value, "string", AT)


def bool_expression(variables: dict[TypeName, list[str]],
                    depth: int = 2) -> st.SearchStrategy[ir.Expr]:
    """A random bool: constants, bool variables, comparisons, `&&`/`||`, `!`, components."""
    leaves: list[st.SearchStrategy[ir.Expr]] = [st.booleans().map(lambda b: const(b, "bool"))]
    if variables.get("bool"):
        leaves.append(st.sampled_from(variables["bool"]).map(
            lambda v: ir.VarRef(v, v.split("@")[0], "bool", AT)))
    numbers = st.sampled_from(["int", "float"]).flatmap(
        lambda t: expression(t, variables, 1))
    compare = st.tuples(st.sampled_from(["==", "!=", "<", "<=", ">", ">="]), numbers,
                        numbers).map(lambda t: ir.Compare(t[0], t[1], t[2], AT))
    components = st.tuples(st.sampled_from(["==", "!="]), component_expression(variables),
                           component_expression(variables)).map(
        lambda t: ir.Compare(t[0], t[1], t[2], AT))
    leaf = st.one_of(*leaves, compare, components)
    if depth == 0:
        return leaf
    sub = bool_expression(variables, depth - 1)
    return st.one_of(
        leaf,
        st.tuples(st.sampled_from(["&&", "||"]), sub, sub).map(
            lambda t: ir.Logic(t[0], t[1], t[2], AT)),
        sub.map(lambda e: ir.Not(e, AT)))


def component_expression(variables: dict[TypeName, list[str]]) -> st.SearchStrategy[ir.Expr]:
    options: list[st.SearchStrategy[ir.Expr]] = [
        st.sampled_from(ARMS).map(lambda c: const(ComponentValue(c), "Component"))]
    if variables.get("Component"):
        options.append(st.sampled_from(variables["Component"]).map(
            lambda v: ir.VarRef(v, v.split("@")[0], "Component", AT)))
    return st.one_of(*options)


def print_argument(variables: dict[TypeName, list[str]]) -> st.SearchStrategy[ir.Expr]:
    getters = st.tuples(st.sampled_from(ARMS), st.sampled_from(["getJoints", "getPosition"])).map(
        lambda t: ir.Getter(t[0], t[1], AT, "JVector" if t[1] == "getJoints" else "CVector"))
    return st.one_of(st.text(alphabet="ab =:", max_size=4).map(text_const),
                     st.sampled_from(["int", "float", "CVector", "JVector"]).flatmap(
                         lambda t: expression(t, variables, 1)),
                     bool_expression(variables, 1), component_expression(variables), getters,
                     st.just(ir.Field(ir.Getter("left_arm", "getPosition", AT, "CVector"),
                                      "z", AT)))


def arm_move(draw: st.DrawFn, arm: str, here: Loc) -> ir.Motion:
    """A joint or Cartesian motion of `arm` that the IK can mostly reach."""
    if draw(st.booleans()):
        target = draw(REACHABLE)
    else:
        target = const(JVectorValue(tuple(draw(st.lists(st.floats(-20, 20), min_size=7,
                                                        max_size=7)))), "JVector")
    return ir.Motion(arm, "moveTo", target, None, COMPONENT_JOINTS[arm], here)


@st.composite
def statements_b(draw: st.DrawFn, variables: dict[TypeName, list[str]], line: list[int],
                 depth: int = 0, count: int = 6, world: bool = False) -> tuple[ir.Stmt, ...]:
    """A block of random well-typed statements of Part A and Part B (`world`: with the
    statements of B5, for a program with the objects of WORLD)."""
    out: list[ir.Stmt] = []
    for _ in range(draw(st.integers(1, count))):
        line[0] += 1
        here = Loc(line[0], 1 + 4 * depth)
        kind = draw(st.sampled_from(["partA", "partA", "bool", "if", "while", "print", "print",
                                     "nudge", "sync_after", "together", "speed", "dispatch",
                                     "linear", "follows",
                                     *(["world"] * 3 if world else [])]))
        nested = depth < 2
        if kind == "partA" or (not nested and kind in ("if", "while", "together", "dispatch",
                                                       "follows")):
            out.extend(draw(statements(variables, line, 2, 1)))
        elif kind == "bool":
            var = f"b{line[0]}@{line[0]}:1"
            out.append(ir.Declare(var, var.split("@")[0], "bool",
                                  draw(bool_expression(variables)), here))
            variables.setdefault("bool", []).append(var)
        elif kind == "if":
            branches = [(draw(bool_expression(variables)),
                         draw(statements_b(variables, line, depth + 1, 2, world)))
                        for _ in range(draw(st.integers(1, 2)))]
            orelse = draw(st.one_of(st.just(()),
                                    statements_b(variables, line, depth + 1, 2, world)))
            out.append(ir.If(tuple(branches), orelse, here))
        elif kind == "while":
            counter = f"i{line[0]}@{line[0]}:1"
            ref = ir.VarRef(counter, counter.split("@")[0], "int", AT)
            out.append(ir.Declare(counter, counter.split("@")[0], "int", const(0, "int"), here))
            body = draw(statements_b(variables, line, depth + 1, 2, world))
            step = ir.Assign(counter, counter.split("@")[0],
                             ir.Binary("+", ref, const(1, "int"), "int", AT), here)
            limit = ir.Compare("<", ref, const(draw(st.integers(0, 2)), "int"), AT)
            out.append(ir.While(limit, (*body, step), here))
        elif kind == "print":
            args = draw(st.lists(print_argument(variables), min_size=0, max_size=4))
            out.append(ir.Print(tuple(args), here))
        elif kind == "nudge":  # moveTo(getPosition() + a small offset): waits, then IK
            arm = draw(st.sampled_from(ARMS))
            offset = const(CVectorValue((0.0, 0.0, draw(st.sampled_from([0.01, -0.02])), 0.0,
                                         0.0, 0.0)), "CVector")
            target = ir.Binary("+", ir.Getter(arm, "getPosition", here, "CVector"), offset,
                               "CVector", AT)
            out.append(ir.Motion(arm, "moveTo", target, None, COMPONENT_JOINTS[arm], here))
        elif kind == "sync_after":
            names = draw(st.lists(st.sampled_from(sorted(COMPONENT_JOINTS)), min_size=1,
                                  max_size=2, unique=True))
            after = draw(st.lists(st.sampled_from(sorted(COMPONENT_JOINTS)), min_size=1,
                                  max_size=2, unique=True))
            out.append(ir.Sync(tuple(names), here, tuple(after)))
        elif kind == "together":
            steps = draw(st.integers(1, 2))
            body: list[ir.Stmt] = []
            for arm in ARMS:
                for _ in range(steps):
                    line[0] += 1
                    body.append(arm_move(draw, arm, Loc(line[0], 5 + 4 * depth)))
            out.append(ir.Together(ARMS, tuple(draw(st.permutations(body))), here))
        elif kind == "speed":
            out.append(ir.Setter(draw(st.sampled_from(ARMS)), "setSpeed",
                                 const(draw(st.sampled_from([0.5, 1.0, 1])),
                                       "float"), here))
        elif kind == "dispatch":
            var = f"c{line[0]}@{line[0]}:1"
            out.append(ir.Declare(var, var.split("@")[0], "Component",
                                  draw(component_expression(variables)), here))
            variables.setdefault("Component", []).append(var)
            receiver = ir.VarRef(var, var.split("@")[0], "Component", AT)
            cases = tuple((arm, (arm_move(draw, arm, here),)) for arm in ARMS)
            out.append(ir.Dispatch(receiver, cases, here))
        elif kind == "linear":  # short straight paths (B3), mostly feasible
            arm = draw(st.sampled_from(ARMS))
            offset = const(CVectorValue((draw(st.sampled_from([0.0, 0.02])), 0.0,
                                         draw(st.sampled_from([0.01, -0.02])), 0.0, 0.0, 0.0)),
                           "CVector")
            motion = draw(st.sampled_from(["moveLinear", "moveRelative"]))
            target: ir.Expr = offset
            if motion == "moveLinear":
                target = ir.Binary("+", ir.Getter(arm, "getPosition", here, "CVector"),
                                   offset, "CVector", AT)
            out.append(ir.Motion(arm, motion, target, None, COMPONENT_JOINTS[arm], here))
        elif kind == "world":  # B5: contact with the table, grasping, where the brick is
            arm = draw(st.sampled_from(ARMS))
            hand = "left_gripper" if arm == "left_arm" else "right_gripper"
            what = draw(st.sampled_from(["contact", "grip", "locate", "holding"]))
            if what == "contact":  # straight down from where the arm is, until it touches
                down = const(CVectorValue((0.0, 0.0, -0.3, 0.0, 0.0, 0.0)), "CVector")
                target = ir.Binary("+", ir.Getter(arm, "getPosition", here, "CVector"), down,
                                   "CVector", AT)
                out.append(ir.Motion(arm, "contactMove", target, None, COMPONENT_JOINTS[arm],
                                     here))
                line[0] += 1
                out.append(ir.Print((ir.Getter(arm, "contact", Loc(line[0], 1), "bool"),),
                                    Loc(line[0], 1 + 4 * depth)))
            elif what == "grip":
                out.append(ir.Motion(hand, "state", None, draw(st.sampled_from(["open", "close"])),
                                     COMPONENT_JOINTS[hand], here))
            elif what == "locate":
                brick = const(ObjectValue("brick"), "Object")
                out.append(ir.Print((text_const("brick "), ir.Locate(brick, AT)), here))
            else:
                out.append(ir.Print((ir.Getter(hand, "holding", here, "bool"),), here))
        elif kind == "follows" and nested:  # the left arm follows the right one (B4)
            line[0] += 1
            inner = Loc(line[0], 5 + 4 * depth)
            if draw(st.booleans()):  # a short move: the follower can mostly keep up
                offset = const(CVectorValue((0.0, draw(st.sampled_from([0.02, -0.03])), 0.0,
                                             0.0, 0.0, 0.0)), "CVector")
                target = ir.Binary("+", ir.Getter("right_arm", "getPosition", inner, "CVector"),
                                   offset, "CVector", AT)
                master = ir.Motion("right_arm", draw(st.sampled_from(["moveTo", "moveLinear"])),
                                   target, None, COMPONENT_JOINTS["right_arm"], inner)
            else:
                master = arm_move(draw, "right_arm", inner)
            out.append(ir.Follows("left_arm", "right_arm", (master,), here))
    return tuple(out)


WORLD = (ir.ObjectDecl("table@0", "table", "box", True, (0.4, 0.0, -0.02, 0.0, 0.0, 0.0),
                        (0.6, 0.9, 0.04), AT),
         ir.ObjectDecl("brick@0", "brick", "box", False, (0.4, 0.2, 0.02, 0.0, 0.0, 30.0),
                       (0.03, 0.05, 0.04), AT))
"""A table under both arms and a brick on it (B5)."""


@st.composite
def programs_b(draw: st.DrawFn) -> ir.Program:
    """A random Part B program; half of them in a world (WORLD), whose brick the left arm
    reaches first (and may grasp, so that the arm's later motions carry it)."""
    world = draw(st.booleans())
    body = draw(statements_b({}, [0], 0, 12, world))
    if not world:
        return program(*body)
    reach = (ir.Motion("left_gripper", "state", None, "open", COMPONENT_JOINTS["left_gripper"],
                       Loc(1, 1)),
             ir.Motion("left_arm", "moveTo", const(CVectorValue((0.4, 0.2, 0.02, 180.0, 0.0,
                                                                  30.0)), "CVector"), None,
                       COMPONENT_JOINTS["left_arm"], Loc(1, 1)),
             ir.Sync(("left_arm", "left_gripper"), Loc(1, 1)))
    if draw(st.booleans()):  # and grasps it: the arm's later motions carry it
        reach += (ir.Motion("left_gripper", "state", None, "close",
                            COMPONENT_JOINTS["left_gripper"], Loc(1, 1)),
                  ir.Sync(("left_arm", "left_gripper"), Loc(1, 1)))
        if draw(st.booleans()):  # lifting it off the table; else it rests on it, so that a
            # contact move starts exactly touching (a touch at the start: contact.AT_START_M)
            lifted = CVectorValue((0.4, 0.2, 0.07, 180.0, 0.0, 30.0))
            reach += (ir.Motion("left_arm", "moveTo", const(lifted, "CVector"), None,
                                COMPONENT_JOINTS["left_arm"], Loc(1, 1)),)
    return attrs.evolve(program(*reach, *body), objects=WORLD)


@settings(max_examples=2, deadline=None, suppress_health_check=list(HealthCheck))
@given(progs=st.lists(programs_b(), min_size=5, max_size=5))
def test_random_part_b_programs_run_the_same_in_cpp_and_python(
        progs: list[ir.Program], yumi: RobotModel, cxx: Compiler,
        tmp_path_factory: pytest.TempPathFactory) -> None:
    """Five random Part B programs in one executable, each compared with the Python model."""
    workdir = tmp_path_factory.mktemp("differential_b")
    for cpp, py in run_many([(p, yumi) for p in progs], workdir, cxx):
        assert_same_run(cpp, py)


def test_a_contact_move_from_a_held_brick_resting_on_the_table(
        yumi: RobotModel, cxx: Compiler, tmp_path_factory: pytest.TempPathFactory) -> None:
    """The brick, grasped where it lies, touches the table exactly at the start of the
    contact move (at 0 or 1e-17 by rounding): both implementations call that a touch at the
    start (`contact.AT_START_M`) and look for the next one, so their traces agree."""
    arm, hand, at = "left_arm", "left_gripper", Loc(1, 1)
    down = const(CVectorValue((0.0, 0.0, -0.3, 0.0, 0.0, 0.0)), "CVector")
    prog = program(
        ir.Motion(hand, "state", None, "open", COMPONENT_JOINTS[hand], at),
        ir.Motion(arm, "moveTo", const(CVectorValue((0.4, 0.2, 0.02, 180.0, 0.0, 30.0)),
                                       "CVector"), None, COMPONENT_JOINTS[arm], at),
        ir.Sync((arm, hand), at),
        ir.Motion(hand, "state", None, "close", COMPONENT_JOINTS[hand], at),
        ir.Sync((arm, hand), at),
        ir.Motion(arm, "contactMove", ir.Binary("+", ir.Getter(arm, "getPosition", Loc(2, 1),
                                                               "CVector"), down, "CVector",
                                                at), None, COMPONENT_JOINTS[arm], Loc(2, 1)),
        ir.Print((ir.Getter(arm, "contact", Loc(3, 1), "bool"),), Loc(3, 1)))
    (cpp, py), = run_many([(attrs.evolve(prog, objects=WORLD), yumi)],
                          tmp_path_factory.mktemp("resting"), cxx)
    assert py.trace is not None and any(e.kind == "grasp" for e in py.trace.events)
    assert_same_run(cpp, py)
