"""The `rdsl` command line: parses arguments and wires the stages; no analysis lives here.

Exit codes (docs/design.md): 0 ok (warnings allowed), 1 the program has errors, 2 usage or
unreadable input, 130 interrupted (Ctrl-C; what the run did so far is written). Diagnostics
go to stderr; `--format json` prints them to stdout.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from rdsl.api import InputError, check_file, read_source, resolve_robot
from rdsl.ast_spec.source import Diagnostic, Span, error, render_all_text, render_json
from rdsl.backends.pybullet.views import VIEWS
from rdsl.ir import errorcodes
from rdsl.robots.library import ROBOT_NAMES
from rdsl.robots.model import RobotModel
from rdsl.usage import Given, option_problems, output_problems, parse_size

if TYPE_CHECKING:  # `check` imports no back end: start-up stays short (docs/design.md)
    from rdsl.backends.registry import RunOptions

EXIT_OK = 0
EXIT_PROGRAM_ERRORS = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130  # Ctrl-C: 128 + SIGINT, as shells report it


class VersionAction(argparse.Action):
    """`--version`: print `rdsl VERSION` and exit, as argparse's own action does, but look
    the version up only when asked (`importlib.metadata` would cost every start-up)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: object) -> None:
        super().__init__(option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                         nargs=0, help="show program's version number and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        import rdsl

        print(f"rdsl {rdsl.__version__}")
        parser.exit()


def add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("robot (default: yumi)")
    group.add_argument("--robot", choices=ROBOT_NAMES,
                       help="a robot of the library (default: yumi)")
    group.add_argument("--urdf", type=Path, help="any robot: its URDF (with --srdf)")
    group.add_argument("--srdf", type=Path, help="any robot: its SRDF (with --urdf)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rdsl",
        description="Check, run and build rdsl robot programs.",
    )
    parser.add_argument("--version", action=VersionAction)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    check = commands.add_parser("check", help="analyse a program and report its diagnostics",
                                description="Analyse FILE against a robot model and report "
                                "every problem, sorted by position.")
    check.add_argument("file", type=Path, metavar="FILE")
    add_robot_arguments(check)
    check.add_argument("--format", choices=("text", "json"), default="text",
                       help="text on stderr (default) or a JSON list on stdout")
    check.add_argument("--profile", action="store_true",
                       help="print the attribute evaluation table (evaluations, cache hits, "
                       "time) to stderr")

    run = commands.add_parser("run", help="execute a program (PyBullet simulation or trace)",
                              description="Check FILE and execute it: in a PyBullet simulation "
                              "(default) or with the reference trace interpreter.")
    run.add_argument("file", type=Path, metavar="FILE")
    add_robot_arguments(run)
    run.add_argument("--backend", choices=("pybullet", "trace"), default="pybullet")
    add_run_arguments(run)
    run.add_argument("--trace", type=Path, metavar="OUT.json", help="write the trace (JSON)")
    run.add_argument("--timeline", type=Path, metavar="OUT.svg",
                     help="write a timeline of the motions (SVG)")

    build = commands.add_parser("build", help="build a program: a ROS 2 package (cpp) or a "
                                "simulation record (pybullet)",
                                description="Check FILE and build it into DIR.")
    build.add_argument("file", type=Path, metavar="FILE")
    build.add_argument("--backend", choices=("cpp", "pybullet"), required=True)
    add_robot_arguments(build)
    build.add_argument("-o", "--output", type=Path, required=True, metavar="DIR",
                       help="the directory to write; a rebuild rewrites only the files rdsl "
                       "generated (a directory rdsl did not create is refused unless --force)")
    build.add_argument("--executor", choices=("moveit", "trace"),
                       help="cpp: execute with MoveIt (default) or print a trace, no ROS")
    build.add_argument("--moveit-config", type=Path, metavar="DIR",
                       help="cpp, executor moveit: the MoveIt configuration package to run on "
                       "(its SRDF groups, links and controllers; the build fails where the "
                       "program does not fit it)")
    build.add_argument("--force", action="store_true",
                       help="overwrite generated files you edited, and write into DIR even "
                       "if rdsl did not create it (no other file is touched)")
    add_run_arguments(build)

    live = commands.add_parser("live", help="a live 3D page: runs FILE on every save, jogs "
                               "the robot, copies poses (docs/live.md)",
                               description="Serve a local 3D page of the robot that checks and "
                               "runs FILE on every save and plays its trace; jog the arms and "
                               "copy their poses as literals. An HTTP API for editors is on "
                               "the next port (docs/live.md). Ctrl-C stops it.")
    live.add_argument("file", type=Path, metavar="FILE")
    add_robot_arguments(live)
    live.add_argument("--backend", choices=("trace", "pybullet"), default="trace",
                      help="what plays the program: the trace model (default) or the "
                      "simulator (where it accepts the program; else the trace model)")
    live.add_argument("--host", default="127.0.0.1",
                      help="the address to serve on (default: 127.0.0.1, this machine only)")
    live.add_argument("--port", type=int, default=8080, metavar="PORT",
                      help="the page's port (default: 8080; 0: any free port)")
    live.add_argument("--api-port", type=int, metavar="PORT",
                      help="the API's port (default: the page's port + 1; any free port "
                      "with --port 0)")
    live.add_argument("--no-browser", action="store_true",
                      help="do not open the page in the browser (headless use)")
    live.add_argument("--time-model", choices=("unit", "model"),
                      help="trace model: every motion 1 s (unit) or its planned duration "
                      "(model, default)")
    live.add_argument("--start-state", metavar="NAME",
                      help="the SRDF state the robot starts in (default: its home state)")
    live.add_argument("--max-time", type=float, metavar="SECONDS",
                      help="stop each run after this much program time")

    commands.add_parser("lsp", help="the language server, on stdin/stdout",
                        description="Serve the Language Server Protocol on stdin/stdout "
                        "(diagnostics, hover, definitions, completion, ...; docs/editors.md).")
    return parser


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--time-model", choices=("unit", "model"),
                        help="trace back end: every motion 1 s (unit) or its planned "
                        "trajectory duration (model, default)")
    parser.add_argument("--start-state", metavar="NAME",
                        help="the SRDF state the robot starts in (default: its home state)")
    parser.add_argument("--max-time", type=float, metavar="SECONDS",
                        help="stop after this much program time (repeat forever needs it)")
    parser.add_argument("--gui", action="store_true", help="pybullet: open a window")
    parser.add_argument("--record", type=Path, metavar="OUT.gif",
                        help="pybullet: record the run as an animated GIF")
    parser.add_argument("--on-collision", choices=("warn", "stop"),
                        help="pybullet: what a collision (of robot links, or with an object) "
                        "does: stop (default) ends the run with an error, warn reports it and "
                        "goes on")
    parser.add_argument("--view", choices=tuple(VIEWS),
                        help="pybullet pictures (the --record GIF, build's final.png): where "
                        "the camera looks from (default: iso; top and front show mirroring)")
    parser.add_argument("--record-size", metavar="WxH",
                        help="pybullet pictures: width x height in pixels (default: 640x480)")


def report(diagnostics: Sequence[Diagnostic], sources: dict[str, str], fmt: str,
           model: RobotModel | None = None) -> None:
    """Diagnostics as text on stderr, or as a JSON list on stdout; first the warnings of
    loading `model` (SRDF elements skipped, with the SRDF's file and line)."""
    if model is not None and model.warnings:
        if fmt == "json":
            diagnostics = [*model.warnings, *diagnostics]
        else:  # the robot's warnings first, then the program's diagnostics
            print(render_all_text(model.warnings, input_sources(model.warnings)),
                  file=sys.stderr)
    if fmt == "json":
        print(render_json(diagnostics))
    elif diagnostics:
        print(render_all_text(diagnostics, sources), file=sys.stderr)


def input_sources(diagnostics: Sequence[Diagnostic]) -> dict[str, str]:
    """The text of the files that input diagnostics point into (a robot's URDF or SRDF),
    so they are shown with their source line and caret; unreadable files are left out."""
    sources: dict[str, str] = {}
    for d in diagnostics:
        path = Path(d.span.file)
        if d.span.file not in sources and path.is_file() and path.stat().st_size < 1 << 24:
            try:
                sources[d.span.file] = path.read_text(encoding="utf-8", errors="replace")
            except OSError:
                continue
    return sources


def load_model(args: argparse.Namespace) -> RobotModel:
    return resolve_robot(args.robot or "yumi", args.urdf, args.srdf)


class UsageError(Exception):
    """The command line asks for something that cannot be done or would do nothing."""


def given_options(args: argparse.Namespace) -> Given:
    return Given(command=args.command, backend=args.backend, robot=args.robot,
                 urdf=args.urdf, srdf=args.srdf, time_model=args.time_model,
                 max_time=args.max_time, gui=args.gui, record=args.record,
                 on_collision=args.on_collision, start_state=args.start_state,
                 executor=getattr(args, "executor", None), trace=getattr(args, "trace", None),
                 timeline=getattr(args, "timeline", None), output=getattr(args, "output", None),
                 moveit_config=getattr(args, "moveit_config", None),
                 view=args.view, record_size=args.record_size)


def check_usage(args: argparse.Namespace) -> None:
    """Raise UsageError naming every option problem and every output path that cannot be
    written, before anything runs."""
    given = given_options(args)
    problems = option_problems(given) + output_problems(given)
    if problems:
        raise UsageError("\n".join(problems))


def run_check(args: argparse.Namespace) -> int:
    problems = option_problems(Given(command="check", backend="", robot=args.robot,
                                     urdf=args.urdf, srdf=args.srdf))
    if problems:
        raise UsageError("\n".join(problems))
    try:
        model = load_model(args)
        if args.profile:
            from rdsl.aspects import format_table, profiling

            with profiling() as profile:
                result = check_file(args.file, model)
            print(format_table(profile.table()), file=sys.stderr)
        else:
            result = check_file(args.file, model)
    except InputError as exc:
        report(exc.diagnostics, input_sources(exc.diagnostics), args.format)
        return EXIT_USAGE
    report(result.diagnostics, result.sources, args.format, model)
    return EXIT_OK if result.ok else EXIT_PROGRAM_ERRORS


def run_options(args: argparse.Namespace) -> RunOptions:
    """The RunOptions of parsed arguments that `check_usage` accepted."""
    from rdsl.backends.registry import RunOptions

    size = RunOptions().record_size if args.record_size is None else parse_size(args.record_size)
    assert size is not None, "check_usage refuses a bad --record-size"
    return RunOptions(time_model=args.time_model or "model", start_state=args.start_state,
                      max_time=args.max_time, gui=args.gui, record=args.record,
                      on_collision=args.on_collision or "stop",
                      progress=sys.stdout.isatty(), view=args.view or "iso", record_size=size)


def start_state_problem(model: RobotModel, state: str | None) -> Diagnostic | None:
    names = sorted({s for g in model.groups.values() for s in g.states})
    if state is None or state in names:
        return None
    return error(Span.point("<command line>", 1, 1), errorcodes.USAGE.code,
                 f"--start-state {state!r} is no state of robot {model.name!r}; its states: "
                 f"{', '.join(names)}")


def run_run(args: argparse.Namespace) -> int:
    from rdsl.running import run_file, write_outputs

    check_usage(args)
    try:
        model = load_model(args)
        problem = start_state_problem(model, args.start_state)
        if problem is not None:
            raise InputError([problem])
        outcome = run_file(args.file, model, args.backend, run_options(args))
    except InputError as exc:
        report(exc.diagnostics, input_sources(exc.diagnostics), "text")
        return EXIT_USAGE
    report(outcome.diagnostics, outcome.check.sources, "text", model)
    if outcome.trace is not None:
        write_outputs(outcome.trace, tuple(model.groups), args.trace, args.timeline)
        from rich.console import Console

        from rdsl.backends.summary import print_summary

        # A pipe or a log file gets the full table, not rich's 80-column default; an empty
        # program gets the table too, which says "0 motions".
        print_summary(outcome.trace, None if sys.stdout.isatty() else Console(width=110))
    if outcome.interrupted:
        written = [str(p) for p in (args.trace, args.timeline, args.record) if p is not None]
        kept = f"; what ran before it is in {', '.join(written)}" if written else ""
        print(f"rdsl: interrupted{kept}", file=sys.stderr)
        return EXIT_INTERRUPTED
    return EXIT_PROGRAM_ERRORS if outcome.failed else EXIT_OK


def run_build(args: argparse.Namespace) -> int:
    from rdsl.building import BuildError, build_file

    check_usage(args)
    try:
        model = load_model(args)
        problem = start_state_problem(model, args.start_state)
        if problem is not None:
            raise InputError([problem])
        outcome = build_file(args.file, model, args.backend, args.output, run_options(args),
                             executor=args.executor or "moveit", force=args.force,
                             moveit_config=args.moveit_config)
    except InputError as exc:
        report(exc.diagnostics, input_sources(exc.diagnostics), "text")
        return EXIT_USAGE
    except BuildError as exc:
        print(f"rdsl: {exc}", file=sys.stderr)
        return EXIT_USAGE
    report(outcome.diagnostics, outcome.sources, "text", model)
    if not outcome.failed:
        print(f"wrote {args.output}")
    return EXIT_PROGRAM_ERRORS if outcome.failed else EXIT_OK


def run_live(args: argparse.Namespace) -> int:
    from rdsl.backends.registry import RunOptions
    from rdsl.live.command import LiveOptions, LiveStartError, serve

    problems = option_problems(Given(command="live", backend=args.backend, robot=args.robot,
                                     urdf=args.urdf, srdf=args.srdf, max_time=args.max_time,
                                     time_model=args.time_model))
    for flag, port in (("--port", args.port), ("--api-port", args.api_port)):
        if port is not None and not 0 <= port <= 65535:
            problems.append(f"{flag} {port}: a port is a number from 0 to 65535")
    if problems:
        raise UsageError("\n".join(problems))
    try:
        model = load_model(args)
        problem = start_state_problem(model, args.start_state)
        if problem is not None:
            raise InputError([problem])
        read_source(args.file)  # a missing or unreadable FILE: refused before serving
    except InputError as exc:
        report(exc.diagnostics, input_sources(exc.diagnostics), "text")
        return EXIT_USAGE
    options = LiveOptions(
        file=args.file, host=args.host, port=args.port, api_port=args.api_port,
        backend=args.backend, open_browser=not args.no_browser,
        run=RunOptions(time_model=args.time_model or "model", start_state=args.start_state,
                       max_time=args.max_time))
    try:
        return serve(options, model)
    except LiveStartError as exc:
        print(f"rdsl live: error: {exc}", file=sys.stderr)
        return EXIT_USAGE


def run_lsp(args: argparse.Namespace) -> int:
    from rdsl.lsp.server import main as serve

    return serve()


COMMANDS = {"check": run_check, "run": run_run, "build": run_build, "live": run_live,
            "lsp": run_lsp}


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse exits 2 on usage errors, 0 on --help/--version
        return int(exit_.code or 0)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        code = COMMANDS[args.command](args)
        if not sys.stdout.closed:  # (the language server closes it when the client exits)
            sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return code
    except UsageError as exc:
        for line in str(exc).splitlines():
            print(f"rdsl {args.command}: error: {line}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("rdsl: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`rdsl check ... | head -1`): stop quietly, as Unix tools do.
        # Later writes to the dead pipe go to /dev/null, so the exit flush cannot fail.
        devnull = os.open(os.devnull, os.O_WRONLY)
        for stream in (sys.stdout, sys.stderr):
            try:
                os.dup2(devnull, stream.fileno())
            except (OSError, ValueError):
                pass
        return EXIT_OK


def console_main() -> None:
    """The `rdsl` command and `python -m rdsl`: `main` on the process's arguments, then exit.
    After `check`, the process ends without the interpreter's teardown (`os._exit`, as mypy
    does): freeing a large analysed tree object by object costs a tenth of a second for
    10,000 lines and nothing of a check needs a tidy shutdown (no atexit handler, no
    temporary file). Other commands exit normally."""
    argv = sys.argv[1:]
    code = main(argv)
    if argv[:1] != ["check"]:
        sys.exit(code)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: main already went quiet
            pass
    os._exit(code)

