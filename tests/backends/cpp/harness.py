"""Generate, compile (real g++) and run C++ trace programs; compare them with the Python oracle.

`run_both(program, model, workdir, cxx, max_time)` builds the package with the trace
executor, compiles `src/*.cpp` with `g++ -std=c++17 -Wall -Wextra -Werror -O0`, runs it, and
runs the Python trace back end (`unit` time model, the robot's start state) on the same program.
`assert_same_run` then demands the same motions in the same order with the same times and
`after` lists, target poses and the target joints of joint motions within 1e-9, the joint
targets of Cartesian motions (each side's own inverse kinematics) within 1e-6
(`rdsl.backends.compare.IK_JOINT_TOL`), the same syncs, events and diagnostic.
"""

from __future__ import annotations

import hashlib
import io
import math
import os
import re
import subprocess
from pathlib import Path

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.compare import IK_JOINT_TOL
from rdsl.backends.cpp import build_cpp
from rdsl.backends.cpp.package import eigen_include_dir
from rdsl.backends.errors import RunError
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import Trace, loads
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel

TOL = 1e-9
CXXFLAGS = ("-std=c++17", "-O0", "-Wall", "-Wextra", "-Werror")
_DIAGNOSTIC = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<col>\d+): (?P<severity>error|warning):"
                         r" (?P<message>.*) \[(?P<code>[a-z0-9-]+)\]$")


@attrs.frozen
class Outcome:
    """One run: its trace (possibly partial) and its error as (file, line, col, code, message)."""

    trace: Trace | None
    error: tuple[str, int, int, str, str] | None
    warnings: tuple[tuple[str, int, int, str, str], ...] = ()
    printed: tuple[str, ...] = ()  # the lines `print` wrote, with their clock prefix


def eigen() -> Path:
    found = eigen_include_dir()
    assert found is not None, "cmeel-eigen (a dependency of rdsl) provides the Eigen headers"
    return found


class Compiler:
    """g++ for generated packages. `src/main.cpp` (the executor's `main`, the same text for
    every package of one executor) is compiled once per distinct text and headers, then
    linked with each program's own object: every package is compiled in full, only the
    identical part is not compiled twice."""

    def __init__(self, objects: Path) -> None:
        self.objects = objects
        self.compiled: dict[str, Path] = {}

    def _object(self, source: Path, package: Path) -> Path:
        headers = sorted((package / "include").rglob("*.hpp"))
        key = hashlib.sha256("\0".join([source.read_text(), *CXXFLAGS,
                                         *(h.read_text() for h in headers)]).encode()).hexdigest()
        if key not in self.compiled:
            target = self.objects / f"main-{key[:16]}.o"
            self._gxx(package, ["-c", str(source), "-o", str(target)])
            self.compiled[key] = target
        return self.compiled[key]

    def _gxx(self, package: Path, args: list[str]) -> None:
        result = subprocess.run(["g++", *CXXFLAGS, "-I", str(package / "include"), "-isystem",
                                 str(eigen()), *args], capture_output=True, text=True,
                                timeout=300)
        assert result.returncode == 0, f"g++ failed:\n{result.stderr[:6000]}"

    def program(self, package: Path) -> Path:
        """Compile and link the package into `package/rdsl_program`; any warning fails."""
        main = package / "src" / "main.cpp"
        (source,) = sorted(p for p in (package / "src").glob("*.cpp") if p.name != "main.cpp")
        exe = package / "rdsl_program"
        self._gxx(package, [str(source), str(self._object(main, package)), "-o", str(exe)])
        return exe


    def programs(self, packages: list[Path], workdir: Path) -> Path:
        """One executable for several packages (built with the same executor and headers):
        their program sources in one translation unit, each in its own namespace, behind a
        `robot_description`/`run_program` that choose by $RDSL_TEST_PROGRAM (the index).
        The headers are parsed once for all of them, which is most of a program's compile
        time."""
        parts: list[str] = []
        for k, package in enumerate(packages):
            (source,) = sorted(p for p in (package / "src").glob("*.cpp") if p.name != "main.cpp")
            parts.append(source.read_text().replace("namespace rdsl_generated {",
                                                    f"namespace rdsl_generated_{k} {{"))
        robot = "\n".join(f"    case {k}: return rdsl_generated_{k}::robot_description();"
                          for k in range(len(packages)))
        run = "\n".join(f"    case {k}: return rdsl_generated_{k}::run_program(rt);"
                        for k in range(len(packages)))
        parts.append(f"""
#include <cstdlib>
namespace rdsl_generated {{
static int chosen() {{
  const char* value = std::getenv("RDSL_TEST_PROGRAM");
  return value == nullptr ? 0 : std::atoi(value);
}}
rdsl_rt::RobotDescription robot_description() {{
  switch (chosen()) {{
{robot}
  }}
  std::abort();
}}
void run_program(rdsl_rt::Runtime& rt) {{
  switch (chosen()) {{
{run}
  }}
  std::abort();
}}
}}  // namespace rdsl_generated
""")
        combined = workdir / "programs.cpp"
        combined.write_text("\n".join(parts))
        exe = workdir / "rdsl_programs"
        main = self._object(packages[0] / "src" / "main.cpp", packages[0])
        self._gxx(packages[0], [str(combined), str(main), "-o", str(exe)])
        return exe


def _diagnostic_tuple(d: Diagnostic) -> tuple[str, int, int, str, str]:
    return (d.span.file, d.span.line, d.span.col, d.code, d.message)


def parse_diagnostics(stderr: str) -> list[tuple[str, str, int, int, str, str]]:
    """(severity, file, line, col, code, message) of every diagnostic line on stderr."""
    found = []
    for line in stderr.splitlines():
        m = _DIAGNOSTIC.match(line)
        if m:
            found.append((m["severity"], m["file"], int(m["line"]), int(m["col"]), m["code"],
                          m["message"]))
    return found


def run_cpp(exe: Path, max_time: float | None = None,
            index: int | None = None) -> tuple[Outcome, int]:
    """Run a program (`index`: the one of a `Compiler.programs` executable)."""
    args = [str(exe)] + ([] if max_time is None else ["--max-time", repr(float(max_time))])
    env = None if index is None else {**os.environ, "RDSL_TEST_PROGRAM": str(index)}
    result = subprocess.run(args, capture_output=True, text=True, timeout=120, env=env)
    diagnostics = parse_diagnostics(result.stderr)
    errors = [d[1:] for d in diagnostics if d[0] == "error"]
    warnings = tuple(d[1:] for d in diagnostics if d[0] == "warning")
    assert len(errors) <= 1, result.stderr
    if result.returncode == 0:
        assert not errors, result.stderr
    else:
        assert result.returncode == 1 and len(errors) == 1, (result.returncode, result.stderr)
    printed = tuple(line for line in result.stderr.splitlines() if line.startswith("["))
    return Outcome(loads(result.stdout), errors[0] if errors else None, warnings, printed), \
        result.returncode


def run_python(program: ir.Program, model: RobotModel, max_time: float | None) -> Outcome:
    out = io.StringIO()
    try:
        result = run_trace(program, unit_planner_for(model), max_time,
                           start_joints=model.start_configuration(), robot=model, stdout=out)
    except RunError as err:
        return Outcome(err.trace, _diagnostic_tuple(err.diagnostic),
                       printed=tuple(out.getvalue().splitlines()))
    return Outcome(result.trace, None, tuple(_diagnostic_tuple(w) for w in result.warnings),
                   tuple(out.getvalue().splitlines()))


def run_both(program: ir.Program, model: RobotModel, workdir: Path, cxx: Compiler,
             max_time: float | None = None) -> tuple[Outcome, Outcome]:
    """(C++ outcome, Python outcome) of one program."""
    package = workdir / "package"
    build_cpp(program, model, package, executor="trace", force=True)
    exe = cxx.program(package)
    cpp, _ = run_cpp(exe, max_time)
    return cpp, run_python(program, model, max_time)


def run_many(programs: list[tuple[ir.Program, RobotModel]], workdir: Path, cxx: Compiler,
             max_time: float | None = None) -> list[tuple[Outcome, Outcome]]:
    """(C++ outcome, Python outcome) of each program, the C++ ones from one executable."""
    packages = []
    for k, (program, model) in enumerate(programs):
        package = workdir / f"package{k}"
        build_cpp(program, model, package, executor="trace", force=True)
        packages.append(package)
    exe = cxx.programs(packages, workdir)
    return [(run_cpp(exe, max_time, k)[0], run_python(program, model, max_time))
            for k, (program, model) in enumerate(programs)]


def _close(a: tuple[float, ...] | None, b: tuple[float, ...] | None, angles: bool,
           tol: float = TOL) -> bool:
    if a is None or b is None:
        return a is b
    if len(a) != len(b):
        return False
    for i, (x, y) in enumerate(zip(a, b, strict=True)):
        d = x - y
        if angles and i >= 3:  # roll, pitch, yaw: the same angle may be written as +-pi
            d = math.remainder(d, 2 * math.pi)
        if abs(d) > tol:
            return False
    return True


FROM_KINEMATICS = ("follow", "moveRelative", "contactMove")
"""Motion kinds whose target pose comes from forward kinematics (the TCP where a follower
or a relative motion ends, where a contact move stopped), not from the program."""


def assert_same_trace(cpp: Trace, py: Trace) -> None:
    assert (cpp.robot, cpp.time_model, cpp.makespan) == (py.robot, py.time_model, py.makespan)
    assert len(cpp.motions) == len(py.motions), (len(cpp.motions), len(py.motions))
    for a, b in zip(cpp.motions, py.motions, strict=True):
        assert (a.id, a.component, a.kind, a.line, a.col, a.joints, a.calls, a.master,
                a.step) == (b.id, b.component, b.kind, b.line, b.col, b.joints, b.calls,
                            b.master, b.step)
        assert (a.start, a.end, a.after, a.planned_start, a.planned_end) == \
            (b.start, b.end, b.after, b.planned_start, b.planned_end), f"motion {a.id}"
        solved = b.target_pose is not None or b.kind != "moveTo"  # joints found by IK
        assert _close(a.target_joints, b.target_joints, angles=False,
                      tol=IK_JOINT_TOL if solved else TOL), \
            (a.id, a.target_joints, b.target_joints)
        pose_tol = IK_JOINT_TOL if b.kind in FROM_KINEMATICS else TOL
        assert _close(a.target_pose, b.target_pose, angles=True, tol=pose_tol), \
            (a.id, a.target_pose, b.target_pose)
        assert (a.via_poses is None) == (b.via_poses is None), a.id
        for va, vb in zip(a.via_poses or (), b.via_poses or (), strict=True):
            assert _close(va, vb, angles=True), (a.id, va, vb)
        assert a.reached_pose is None
    assert cpp.syncs == py.syncs
    assert [(e.time, e.kind, e.line, e.message, e.component, e.object, e.text)
            for e in cpp.events] == \
        [(e.time, e.kind, e.line, e.message, e.component, e.object, e.text) for e in py.events]
    for a, b in zip(cpp.events, py.events, strict=True):
        assert _close(a.point, b.point, angles=False, tol=IK_JOINT_TOL), (a, b)
    assert [(o.name, o.shape, o.size, o.fixed) for o in cpp.objects] == \
        [(o.name, o.shape, o.size, o.fixed) for o in py.objects]
    for oa, ob in zip(cpp.objects, py.objects, strict=True):
        assert _close(oa.initial_pose, ob.initial_pose, angles=True), oa.name
        assert _close(oa.final_pose, ob.final_pose, angles=True, tol=IK_JOINT_TOL), oa.name


def assert_same_run(cpp: Outcome, py: Outcome, *, same_messages: bool = True) -> None:
    """The same trace, error and warnings (messages too unless `same_messages` is False)."""
    assert (cpp.trace is None) == (py.trace is None)
    if cpp.trace is not None and py.trace is not None:
        assert_same_trace(cpp.trace, py.trace)
    if not same_messages:
        def strip(d: tuple[str, int, int, str, str] | None) -> object:
            return None if d is None else d[:4]
        assert strip(cpp.error) == strip(py.error), (cpp.error, py.error)
        assert [strip(w) for w in cpp.warnings] == [strip(w) for w in py.warnings]
        return
    assert cpp.error == py.error, (cpp.error, py.error)
    assert sorted(cpp.warnings) == sorted(py.warnings), (cpp.warnings, py.warnings)
    assert cpp.printed == py.printed
