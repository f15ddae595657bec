"""The parser's tables and their on-disk cache (`rdsl.syntax.lark_tables`).

- `Tables.accepts` (on our tables, no lark) equals lark's `InteractiveParser.accepts()` on the
  stacks met while parsing real programs, each a prefix of a file cut at every token, and
  after a wrong token.
- The cache: a second process reads what the first stored (and never imports lark); a cache
  of another grammar, lark or converter (another key), a corrupt file, a truncated file and
  a directory that cannot be written all give the freshly generated tables, never a failure.
"""

from __future__ import annotations

import os
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pytest

from rdsl.syntax import lark_tables
from rdsl.syntax.indenter import layout
from rdsl.syntax.lark_tables import Tables, cache_key, generate
from rdsl.syntax.lexer import tokenize

ROOT = Path(__file__).resolve().parents[2]
GRAMMAR = resources.files("rdsl.syntax").joinpath("rdsl.lark").read_text("utf-8")
PROGRAMS = sorted((ROOT / "examples").glob("*.rdsl")) + sorted(
    (ROOT / "tests" / "analysis" / "programs").glob("*.rdsl"))


def _stacks(lalr: Tables, text: str) -> list[list[int]]:
    """The state stack before every token of `text` (until the first syntax error)."""
    raw, _ = tokenize(text, "t.rdsl")
    tokens = layout(raw, text, "t.rdsl").tokens
    stack = [lalr.start]
    found = [list(stack)]
    for tok in tokens:
        if not _feed(lalr, stack, tok.type):
            break
        found.append(list(stack))
    return found


def _feed(lalr: Tables, stack: list[int], terminal: str) -> bool:
    probe = list(stack)
    if not lalr._shifts(probe, terminal):
        return False
    while True:  # the same steps again, on the real stack
        action = lalr.states[stack[-1]][terminal]
        if action[0]:
            stack.append(action[1])
            return True
        size, origin, _ = action[1]
        if size:
            del stack[-size:]
        stack.append(lalr.states[stack[-1]][origin][1])


def test_accepts_equals_larks_on_the_stacks_of_real_programs() -> None:
    lalr, lark = generate(GRAMMAR)
    compared = 0
    assert len(PROGRAMS) > 20
    for path in PROGRAMS:
        text = path.read_text(encoding="utf-8")
        for stack in _stacks(lalr, text)[::3]:
            parser = lark.parse_interactive()
            parser.parser_state.state_stack = list(stack)
            parser.parser_state.value_stack = [None] * (len(stack) - 1)
            assert lalr.accepts(stack) == parser.accepts(), (path.name, stack)
            compared += 1
    assert compared > 1_500


def test_accepts_after_a_wrong_token() -> None:
    lalr, lark = generate(GRAMMAR)
    stack = _stacks(lalr, "float x = 1 +\n")[-1]  # `+` then a newline: an operand expected
    parser = lark.parse_interactive()
    parser.parser_state.state_stack = list(stack)
    parser.parser_state.value_stack = [None] * (len(stack) - 1)
    expected = lalr.accepts(stack)
    assert expected == parser.accepts()
    assert "NUMBER" in expected and "_NL" not in expected


def _probe(cache: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    """A fresh process that loads the tables with `cache` as the cache directory and
    prints whether lark was imported and the size of the table."""
    code = ("import sys; from rdsl.syntax.lark_tables import tables; t = tables(); "
            "print('lark' in sys.modules, len(t.states), t.start, t.end)")
    env = dict(os.environ, RDSL_CACHE_DIR=str(cache), PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code, *extra], env=env, cwd=ROOT,
                          capture_output=True, text=True, timeout=120, check=True)


def _cache_file(cache: Path) -> Path:
    (file,) = cache.glob("lark-tables-*.marshal")
    return file


def test_a_second_process_reads_the_cache_without_lark(tmp_path: Path) -> None:
    first = _probe(tmp_path).stdout.split()
    assert first[0] == "True"  # generated: lark was imported
    assert _cache_file(tmp_path).name == f"lark-tables-{cache_key(GRAMMAR)[:24]}.marshal"
    second = _probe(tmp_path).stdout.split()
    assert second == ["False", *first[1:]]


@pytest.mark.parametrize("damage", ["corrupt", "truncated", "other key", "empty"])
def test_a_damaged_or_foreign_cache_is_regenerated(tmp_path: Path, damage: str) -> None:
    _probe(tmp_path)
    file = _cache_file(tmp_path)
    data = file.read_bytes()
    import marshal

    if damage == "corrupt":
        file.write_bytes(b"\x00garbage" + data[8:])
    elif damage == "truncated":
        file.write_bytes(data[: len(data) // 2])
    elif damage == "empty":
        file.write_bytes(b"")
    else:  # a table stored under this name for another key is never used
        _, states, start, end, names = marshal.loads(data)
        file.write_bytes(marshal.dumps(("0" * 64, {0: {}}, start, end, names)))
    again = _probe(tmp_path).stdout.split()
    assert again[0] == "True"  # regenerated, not read
    assert again[1:] == _probe(tmp_path).stdout.split()[1:]
    assert marshal.loads(file.read_bytes())[0] == cache_key(GRAMMAR)  # and stored again


def test_the_key_changes_with_the_grammar() -> None:
    assert cache_key(GRAMMAR) != cache_key(GRAMMAR + "\n// changed\n")
    assert cache_key(GRAMMAR) == cache_key(GRAMMAR)


def test_an_unwritable_cache_directory_does_not_fail_the_check(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")  # the cache dir cannot be created under a file
    out = _probe(blocker / "rdsl").stdout.split()
    assert out[0] == "True"
    code = ("import sys; from rdsl.cli import main; sys.exit(main(['check', sys.argv[1]]))")
    program = tmp_path / "one.rdsl"
    program.write_text("left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)\n")
    env = dict(os.environ, RDSL_CACHE_DIR=str(blocker / "rdsl"), PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-c", code, str(program)], env=env, cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert (done.returncode, done.stderr) == (0, "")


def test_the_process_cache_is_the_one_function(monkeypatch: pytest.MonkeyPatch,
                                               tmp_path: Path) -> None:
    """`tables()` in this process uses the cache directory it was given."""
    monkeypatch.setenv("RDSL_CACHE_DIR", str(tmp_path))
    assert lark_tables.cache_dir() == tmp_path
