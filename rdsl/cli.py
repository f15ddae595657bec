"""The `rdsl` command line: parses arguments and wires the stages; no analysis lives here.

Exit codes (DESIGN.md): 0 ok (warnings allowed), 1 the program has errors, 2 usage or
unreadable input.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from rdsl import __version__

EXIT_OK = 0
EXIT_PROGRAM_ERRORS = 1
EXIT_USAGE = 2


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rdsl",
        description="Check, run and build rdsl robot programs.",
    )
    parser.add_argument("--version", action="version", version=f"rdsl {__version__}")
    parser.add_subparsers(dest="command", metavar="COMMAND")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:  # argparse exits 2 on usage errors, 0 on --help/--version
        return int(exit_.code or 0)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    return EXIT_OK
