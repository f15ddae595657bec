"""Nothing in a lowered program can produce C++ that does not compile: random (often
ill-typed) programs from the trace back end's robustness strategies, six per package (each
the body of a function, one the top level), pass g++ -Wall -Wextra -Werror -fsyntax-only."""

from __future__ import annotations

import subprocess

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.backends.cpp import build_cpp
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel
from tests.backends import trace_builders as builders
from tests.backends.cpp.harness import CXXFLAGS, eigen
from tests.backends.trace import test_trace_robustness

STATEMENTS = test_trace_robustness.statements


def as_package(bodies: list[list[ir.Stmt]]) -> ir.Program:
    """The first body at top level; every body also as a function of its own (void or int)."""
    functions = tuple(
        ir.Function(f"r{i}()", f"r{i}", None, (), "int" if i % 2 else "void", tuple(body),
                    ir.Loc(10 + i, 1))
        for i, body in enumerate(bodies))
    calls = tuple(ir.Call(f.id, (), ir.Loc(1, 1)) for f in functions)
    base = builders.program(*bodies[0], *calls)
    return ir.Program(base.file, base.robot, base.components, base.component_joints,
                      {f.id: f for f in functions}, base.body)


@settings(max_examples=4, deadline=None, suppress_health_check=list(HealthCheck))
@given(bodies=st.lists(st.lists(STATEMENTS, max_size=4), min_size=6, max_size=6))
def test_random_lowered_programs_compile(bodies: list[list[ir.Stmt]], yumi: RobotModel,
                                         tmp_path_factory: pytest.TempPathFactory) -> None:
    out = tmp_path_factory.mktemp("random") / "pkg"
    build_cpp(as_package(bodies), yumi, out, executor="trace")
    source = out / "src" / "test.cpp"
    result = subprocess.run(["g++", *CXXFLAGS, "-fsyntax-only", "-I", str(out / "include"),
                             "-isystem", str(eigen()), str(source)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[:6000]
