"""The README's "Part B tour": its program runs, and prints what the README shows."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rdsl.cli import main

README = Path(__file__).resolve().parents[2] / "README.md"


def tour() -> tuple[str, str, list[str]]:
    """The tour's program, its command line and the output the README shows for it."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## Part B tour", 1)[1].split("\n## ", 1)[0]
    program, shown = re.findall(r"```[a-z]*\n(.*?)```", section, flags=re.S)[:2]
    command, *output = shown.rstrip("\n").splitlines()
    return program, command, output


def test_the_tour_runs_and_prints_what_the_readme_shows(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    program, command, output = tour()
    assert command == "$ rdsl run tour.rdsl --backend trace --time-model unit"
    for construct in ("Object ", "locate(", "moveLinear(", " follows ", "getPosition()",
                      "holding()", "print("):
        assert construct in program
    path = tmp_path / "tour.rdsl"
    path.write_text(program, encoding="utf-8")
    assert main(["run", str(path), "--backend", "trace", "--time-model", "unit"]) == 0
    printed = [line.rstrip() for line in capsys.readouterr().out.splitlines()]
    assert printed == output
