"""The `rdsl` command line: parses arguments and wires the stages; no analysis lives here.

Exit codes (DESIGN.md): 0 ok (warnings allowed), 1 the program has errors, 2 usage or
unreadable input. Diagnostics go to stderr; `--format json` prints them to stdout.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from rdsl import __version__
from rdsl.api import InputError, check_file, resolve_robot
from rdsl.ast_spec.source import Diagnostic, render_all_text, render_json
from rdsl.robots.library import ROBOT_NAMES
from rdsl.robots.model import RobotModel

EXIT_OK = 0
EXIT_PROGRAM_ERRORS = 1
EXIT_USAGE = 2


def add_robot_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("robot (default: yumi)")
    group.add_argument("--robot", choices=ROBOT_NAMES, default="yumi",
                       help="a robot of the library")
    group.add_argument("--urdf", type=Path, help="any robot: its URDF (with --srdf)")
    group.add_argument("--srdf", type=Path, help="any robot: its SRDF (with --urdf)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rdsl",
        description="Check, run and build rdsl robot programs.",
    )
    parser.add_argument("--version", action="version", version=f"rdsl {__version__}")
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
    return parser


def report(diagnostics: Sequence[Diagnostic], sources: dict[str, str], fmt: str) -> None:
    """Diagnostics as text on stderr, or as a JSON list on stdout."""
    if fmt == "json":
        print(render_json(diagnostics))
    elif diagnostics:
        print(render_all_text(diagnostics, sources), file=sys.stderr)


def load_model(args: argparse.Namespace) -> RobotModel:
    return resolve_robot(args.robot, args.urdf, args.srdf)


def run_check(args: argparse.Namespace) -> int:
    try:
        model = load_model(args)
        if args.profile:
            from rdsl.aspects import format_table, tracing

            with tracing() as trace:
                result = check_file(args.file, model)
            print(format_table(trace.table()), file=sys.stderr)
        else:
            result = check_file(args.file, model)
    except InputError as exc:
        report(exc.diagnostics, {}, args.format)
        return EXIT_USAGE
    report(result.diagnostics, result.sources, args.format)
    return EXIT_OK if result.ok else EXIT_PROGRAM_ERRORS


COMMANDS = {"check": run_check}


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
        return COMMANDS[args.command](args)
    except KeyboardInterrupt:
        print("rdsl: interrupted", file=sys.stderr)
        return 130
