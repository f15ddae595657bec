"""The C++ Part B geometry driver (geometry_driver.cpp) and the Python side of its cases.

`GeometryDriver.build(models, workdir)` writes `robots.hpp` (each robot's RobotDescription as
the generator writes it, `rdsl.backends.cpp.robot_data.description_source`, for a program
that moves every chain) and compiles the driver once; `driver.run(lines)` feeds it many cases
through stdin and returns its answer lines. The `*_line` functions write a case (floats as
`repr`, so the C++ side reads the very same doubles); `parse_*` read an answer back.
"""

from __future__ import annotations

import subprocess
from collections.abc import Sequence
from pathlib import Path

import attrs
import numpy as np

from rdsl.backends.cpp.robot_data import description_source
from rdsl.backends.planning.motions import PathPlan
from rdsl.backends.planning.paths import CartesianPath
from rdsl.backends.planning.planner import PlanRequest
from rdsl.backends.world.contact import ContactHit
from rdsl.backends.world.objects import WorldObject
from rdsl.ir import program as ir
from rdsl.ir.poses import Matrix
from rdsl.ir.program import Loc
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.model import RobotModel
from tests.backends.cpp.harness import CXXFLAGS, eigen

DRIVER = Path(__file__).with_name("geometry_driver.cpp")
RUNTIME = Path(__file__).parents[3] / "rdsl" / "backends" / "cpp" / "runtime"


def _program(model: RobotModel) -> ir.Program:
    """A program that moves every chain (so the description carries every chain)."""
    joints = {name: group.joints for name, group in model.groups.items()}
    body = tuple(ir.Motion(name, "moveTo", ir.Const(CVectorValue((0.4, 0, 0.3, 180, 0, 0)),
                                                    "CVector", Loc(1, 1)),
                           None, model.groups[name].joints, Loc(1, 1))
                 for name in model.chain_groups())
    return ir.Program("test.rdsl", model.name, tuple(model.groups), joints, {}, body)


@attrs.frozen
class GeometryDriver:
    exe: Path

    @classmethod
    def build(cls, models: Sequence[RobotModel], workdir: Path) -> GeometryDriver:
        source = ["#pragma once", "#include <limits>", '#include "rdsl_runtime/runtime.hpp"',
                  "namespace {"]
        for model in models:
            text = "\n".join(description_source(_program(model), model, False))
            source.append(text.replace("rdsl_rt::RobotDescription robot_description() {",
                                       f"rdsl_rt::RobotDescription description_{model.name}() {{"))
        source += ["rdsl_rt::RobotDescription description_of(const std::string& robot) {"]
        source += [f'  if (robot == "{m.name}") return description_{m.name}();' for m in models]
        source += ["  return rdsl_rt::RobotDescription{};", "}", "}  // namespace", ""]
        (workdir / "robots.hpp").write_text("\n".join(source))
        exe = workdir / "geometry_driver"
        result = subprocess.run(["g++", *CXXFLAGS, "-I", str(RUNTIME), "-I", str(workdir),
                                 "-isystem", str(eigen()), str(DRIVER), "-o", str(exe)],
                                capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, f"g++ failed:\n{result.stderr[:6000]}"
        return cls(exe)

    def run(self, lines: Sequence[str]) -> list[str]:
        result = subprocess.run([str(self.exe)], input="\n".join(lines) + "\n",
                                capture_output=True, text=True, timeout=600, check=True)
        answers = result.stdout.splitlines()
        assert len(answers) == len(lines), result.stderr
        return answers


# --- writing cases ------------------------------------------------------------------------

def num(x: float) -> str:
    return repr(float(x))


def nums(values: object) -> str:
    """Numbers (any nesting: a matrix row by row) as `repr` words."""
    return " ".join(num(v) for v in np.asarray(values, dtype=float).reshape(-1))


def values(q: Sequence[float] | Matrix) -> str:
    return f"{len(q)} {nums(q)}" if len(q) else "0"


def cvector(v: CVectorValue | None) -> str:
    return "-" if v is None else nums(v.values)


def obj(o: WorldObject) -> str:
    return (f"{o.name} {1 if o.shape == 'cylinder' else 0} {values(o.size)} "
            f"{1 if o.fixed else 0} {nums(o.pose)}")


def objects(objs: Sequence[WorldObject]) -> str:
    return " ".join([str(len(objs)), *(obj(o) for o in objs)])


def held(pairs: Sequence[tuple[WorldObject, Matrix]]) -> str:
    return " ".join([str(len(pairs)), *(f"{obj(o)} {nums(rel)}" for o, rel in pairs)])


def path(p: CartesianPath, via: Sequence[float] | None = None) -> str:
    if p.kind == "arc":
        assert via is not None
        return f"arc {nums(p.start)} {nums(p.end)} {nums(via)}"
    return f"straight {nums(p.start)} {nums(p.end)}"


def request(r: PlanRequest) -> str:
    starts = " ".join("none" if v is None else num(v) for v in r.start_joints)
    t = r.transformation
    transformation = "-" if t is None else (
        f"T {num(t.scale)} {nums(t.orthogonal)} {nums(t.translation)} {nums(t.right)}")
    master = r.master_path or ()
    return " ".join([
        r.component, r.kind, str(len(r.start_joints)), starts,
        cvector(r.target if isinstance(r.target, CVectorValue) else None),
        str(len(r.vias)), *(cvector(v) for v in r.vias), cvector(r.tool), transformation,
        objects(r.obstacles), held(r.held), str(len(master)), *(nums(m) for m in master),
        "-" if r.offset is None else nums(r.offset)])


# --- reading answers ----------------------------------------------------------------------

class Tokens:
    def __init__(self, line: str) -> None:
        self.words = line.split()
        self.at = 0

    def word(self) -> str:
        self.at += 1
        return self.words[self.at - 1]

    def number(self) -> float:
        return float(self.word())

    def count(self) -> int:
        return int(self.word())

    def values(self) -> tuple[float, ...]:
        return tuple(self.number() for _ in range(self.count()))

    def matrix(self) -> Matrix:
        return np.array([self.number() for _ in range(16)]).reshape(4, 4)

    def matrices(self) -> list[Matrix]:
        return [self.matrix() for _ in range(self.count())]

    def hit(self) -> ContactHit | None:
        first = self.word()
        if first == "-":
            return None
        fraction = float(first)
        point = np.array([self.number() for _ in range(3)])
        return ContactHit(fraction, point, self.word(), self.word())


def error_of(line: str) -> tuple[str, str] | None:
    """(code, message) of an error answer, else None."""
    if not line.startswith("error "):
        return None
    code, message = line[len("error "):].split("\t", 1)
    return code, message


def parse_plan(line: str) -> PathPlan:
    t = Tokens(line)
    joints = t.values()
    pose = t.matrix()
    joint_path = tuple(t.values() for _ in range(t.count()))
    tcp_path = tuple(t.matrices())
    length = t.number()
    contact = t.hit()
    via_poses = tuple(tuple(t.number() for _ in range(6)) for _ in range(t.count()))
    approach = t.word() == "1"
    return PathPlan(joints, pose, joint_path, tcp_path, length, contact,
                    via_poses, approach)  # type: ignore[arg-type]
