"""docs/framework.md stays true: its code blocks are run in order, in a fresh folder.

Conventions of the page: an `ast` block or a `python` block whose first line is
`// file: NAME` / `# file: NAME` is written to that file; a `console` block's `$ python ...`
lines are run with this interpreter; every other `python` block is executed, all of them in
one namespace, as a reader would type them.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "framework.md"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```$", re.MULTILINE | re.DOTALL)
FILE_LINE = re.compile(r"^(?://|#) file: (\S+)\n")


def blocks() -> list[tuple[str, str]]:
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(DOC.read_text(encoding="utf-8"))]


@pytest.fixture
def in_fresh_folder(tmp_path: Path) -> Iterator[Path]:
    old_cwd, old_path = os.getcwd(), sys.path[:]
    old_modules = set(sys.modules)
    os.chdir(tmp_path)
    sys.path.insert(0, str(tmp_path))
    try:
        yield tmp_path
    finally:
        os.chdir(old_cwd)
        sys.path[:] = old_path
        for name in set(sys.modules) - old_modules:
            if name.startswith(("calc_", "graph_")):
                del sys.modules[name]


def test_the_page_has_the_blocks_it_promises() -> None:
    kinds = [kind for kind, _ in blocks()]
    assert kinds.count("ast") == 1 and kinds.count("console") == 1
    assert kinds.count("python") >= 6


def test_every_code_block_runs(in_fresh_folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    namespace: dict[str, object] = {"__name__": "framework_doc"}
    executed = 0
    for kind, body in blocks():
        named = FILE_LINE.match(body)
        if kind in ("ast", "python") and named:
            (in_fresh_folder / named.group(1)).write_text(body, encoding="utf-8")
        elif kind == "console":
            for line in body.splitlines():
                assert line.startswith("$ python "), line
                command = [sys.executable, *line.removeprefix("$ python ").split()]
                result = subprocess.run(command, capture_output=True, text=True, check=False)
                assert result.returncode == 0, result.stderr
        elif kind == "python":
            exec(compile(body, f"{DOC}:block{executed}", "exec"), namespace)  # noqa: S102
            executed += 1
    assert executed >= 5
    out = capsys.readouterr().out
    assert "Program" in out and "evaluations" in out and "2 problems weaving aspects" in out
    assert (in_fresh_folder / "calc_nodes.py").read_text().startswith('"""')
