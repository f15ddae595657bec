"""The C++ back end as a registry entry (`rdsl.backends.registry`, name "cpp").

`CppBackend().run(program, model, options)` executes the program as generated C++: it writes
the trace-executor package to a temporary directory, compiles it with g++, runs it and reads
its trace and diagnostics back. The C++ trace executor has one time model, `unit`, whatever
`options.time_model` says; `options.max_time` and `options.start_state` are passed on.
`rdsl build --backend cpp` is the way to get the package itself (`build_cpp`).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from rdsl.ast_spec.source import Diagnostic, Span, error, warning
from rdsl.backends.cpp.build import build_cpp
from rdsl.backends.cpp.package import EXECUTABLE, eigen_include_dir
from rdsl.backends.errors import RunError
from rdsl.backends.registry import BuildOptions, RunOptions
from rdsl.backends.result import RunResult
from rdsl.backends.trace.printing import clock_prefix
from rdsl.backends.trace_format import TraceFormatError, loads
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel

CXXFLAGS = ("-std=c++17", "-O1", "-Wall", "-Wextra")
_DIAGNOSTIC = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<col>\d+): (?P<severity>error|warning):"
                         r" (?P<message>.*) \[(?P<code>[A-Za-z0-9-]+)\]$")


class CppToolchainError(RuntimeError):
    """The generated program could not be compiled or did not run as a program should."""


def parse_diagnostics(stderr: str) -> list[Diagnostic]:
    """The `FILE:LINE:COL: error|warning: MESSAGE [code]` lines a generated program printed."""
    found: list[Diagnostic] = []
    for line in stderr.splitlines():
        m = _DIAGNOSTIC.match(line)
        if m:
            span = Span.point(m["file"], int(m["line"]), int(m["col"]))
            make = error if m["severity"] == "error" else warning
            found.append(make(span, m["code"], m["message"]))
    return found


def compile_trace_program(package: Path) -> Path:
    """g++ the package's program (trace executor) into `package/rdsl_program`."""
    compiler = shutil.which("g++") or shutil.which("c++")
    include = eigen_include_dir()
    if compiler is None:
        raise CppToolchainError("no C++ compiler (g++) found on PATH")
    sources = [str(p) for p in sorted((package / "src").glob("*.cpp"))]
    exe = package / EXECUTABLE
    eigen = [] if include is None else ["-isystem", str(include)]
    result = subprocess.run([compiler, *CXXFLAGS, "-I", str(package / "include"), *eigen,
                             *sources, "-o", str(exe)], capture_output=True, text=True)
    if result.returncode != 0:
        raise CppToolchainError(f"the generated C++ did not compile:\n{result.stderr[:4000]}")
    return exe


class CppBackend:
    name = "cpp"

    def build(self, program: Program, model: RobotModel, out_dir: Path,
              options: BuildOptions) -> RunResult | None:
        """Write the ROS 2 package (`options.executor`: "moveit" or "trace"; both run all of
        Part B)."""
        build_cpp(program, model, out_dir, executor=options.executor, force=options.force,
                  moveit_config=options.moveit_config)
        return None

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> RunResult:
        """Generate, compile and run; RunError (with the trace so far) on a run-time error.
        What the program prints goes to stdout with its clock prefix, as the trace back end
        writes it (the executable writes those lines to stderr: its stdout is the trace)."""
        with tempfile.TemporaryDirectory(prefix="rdsl-cpp-") as tmp:
            package = Path(tmp) / "package"
            build_cpp(program, model, package, executor="trace")
            exe = compile_trace_program(package)
            args = [str(exe)]
            if options.max_time is not None:
                args += ["--max-time", repr(float(options.max_time))]
            if options.start_state is not None:
                args += ["--start-state", options.start_state]
            ran = subprocess.run(args, capture_output=True, text=True)
        diagnostics = parse_diagnostics(ran.stderr)
        errors = [d for d in diagnostics if d.severity.value == "error"]
        try:
            trace = loads(ran.stdout)
        except TraceFormatError as err:
            raise CppToolchainError(f"the generated program printed no trace ({err}); "
                                    f"stderr: {ran.stderr[:2000]}") from None
        for event in trace.events:  # what the program printed, as the trace back end does
            if event.kind == "print" and event.text is not None:
                sys.stdout.write(clock_prefix(event.time) + event.text + "\n")
        if ran.returncode == 1 and errors:
            raise RunError(errors[0], trace)
        if ran.returncode != 0:
            raise CppToolchainError(f"the generated program exited with {ran.returncode}: "
                                    f"{ran.stderr[:2000]}")
        return RunResult(trace, tuple(d for d in diagnostics if d not in errors))
