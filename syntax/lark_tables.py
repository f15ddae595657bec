"""lark's LALR(1) tables for `rdsl.lark`, in the shape the drivers of `parse.py` read,
generated once and cached on disk.

This is the one module that reaches into lark beyond its public API, for speed: the parser's
driver loops run over plain dicts made from lark's parse table rather than through lark's
`InteractiveParser`, which takes lark tokens and builds a parse tree. What of lark's
internals is used, all here (tested with lark 1.2 and 1.3; pyproject.toml pins
`lark>=1.2,<1.4`, widen it after checking a new release):
- the parse table: `Lark(...).parser.parser.parser.parse_table` (`states`, `start_states`,
  `end_states`), its actions (`lark.parsers.lalr_analysis.Shift`, else a reduction by a
  `Rule` with `origin`, `expansion` and `alias`);
- `Tables.accepts` does what lark's `InteractiveParser.accepts()` does (feed each terminal of
  the state's row to a copy of the stack, keep those that shift), on our tables; a test
  compares the two on the stacks of real programs.

The cache. Generating the tables imports lark and runs its LALR construction (some 80 ms, a
quarter of `rdsl check`'s start-up), so the tables are stored, as plain data (`marshal`), in
`$RDSL_CACHE_DIR`, else `$XDG_CACHE_HOME/rdsl`, else `~/.cache/rdsl`. The file's name and its
first field are a SHA-256 of the grammar text, lark's version, this module's source and the
Python version: a changed grammar, lark or converter never reads an old table (lark numbers
its states differently from run to run, so a table is only ever used whole, and nothing of
lark is mixed with it). A cache file that is missing, unreadable, corrupt or of another key
is regenerated; a cache directory that cannot be written only costs the generation.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import marshal
import os
import sys
import tempfile
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import attrs

#: A parse action: `(True, next_state)` to shift, `(False, (size, nonterminal, rule))` to
#: reduce by rule number `rule` (popping `size` values, then going to `nonterminal`).
Action = tuple[bool, Any]


@attrs.frozen
class Tables:
    """lark's LALR(1) tables for `rdsl.lark`, in the shape the drivers read, and the
    builder method name of each rule (None: a one-symbol rule that passes its value on)."""

    states: dict[int, dict[str, Action]]
    start: int
    end: int
    rule_names: tuple[str | None, ...]

    def accepts(self, stack: Sequence[int]) -> set[str]:
        """The terminals that can come next on the state stack `stack`: those the parser
        would shift (LR tables also list look-aheads of reductions that end in an error;
        each one is tried), as lark's `InteractiveParser.accepts()` finds them."""
        return {t for t in self.states[stack[-1]] if t.isupper() and self._shifts(stack, t)}

    def _shifts(self, stack: Sequence[int], terminal: str) -> bool:
        """Whether `terminal` is shifted after the reductions it causes on a copy of
        `stack`, or for `$END`, whether they reach the end state (lark's
        `InteractiveParser.feed_token`, without values)."""
        states, copy, is_end = self.states, list(stack), terminal == "$END"
        while True:
            action = states[copy[-1]].get(terminal)
            if action is None:
                return False
            if action[0]:
                return True
            size, origin, _ = action[1]
            if size:
                del copy[-size:]
            copy.append(states[copy[-1]][origin][1])
            if is_end and copy[-1] == self.end:
                return True


@functools.cache
def tables() -> Tables:
    """The tables: from the cache when it holds them for this grammar, else generated (and
    stored)."""
    grammar = resources.files("rdsl.syntax").joinpath("rdsl.lark").read_text("utf-8")
    key = cache_key(grammar)
    path = cache_dir() / f"lark-tables-{key[:24]}.marshal"
    cached = _load(path, key)
    if cached is not None:
        return cached
    generated = generate(grammar)[0]
    _store(path, key, generated)
    return generated


def cache_dir() -> Path:
    """Where the tables are cached (see the module docstring)."""
    explicit = os.environ.get("RDSL_CACHE_DIR")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rdsl"


def cache_key(grammar: str) -> str:
    """SHA-256 of everything the tables depend on: the grammar, lark (its `__init__.py`,
    which holds its version, read without importing lark), this module, and Python."""
    digest = hashlib.sha256()
    spec = importlib.util.find_spec("lark")
    lark_init = Path(spec.origin).read_bytes() if spec is not None and spec.origin else b""
    for part in (grammar.encode("utf-8"), lark_init, Path(__file__).read_bytes(),
                 sys.version.encode(), str(marshal.version).encode()):
        digest.update(len(part).to_bytes(8, "little"))
        digest.update(part)
    return digest.hexdigest()


def _load(path: Path, key: str) -> Tables | None:
    """The cached tables of `key`, or None (no file, unreadable, corrupt, another key)."""
    try:
        data = marshal.loads(path.read_bytes())
        stored_key, states, start, end, names = data
        if stored_key != key or not isinstance(states, dict) or not isinstance(names, tuple):
            return None
        return Tables(states, start, end, names)
    except (OSError, EOFError, ValueError, TypeError):
        return None


def _store(path: Path, key: str, lalr: Tables) -> None:
    """Write the tables atomically (a temporary file renamed over `path`); a directory
    that cannot be written is left alone: the check only pays the generation next time."""
    data = marshal.dumps((key, lalr.states, lalr.start, lalr.end, lalr.rule_names))
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".lark-tables-")
        try:
            with os.fdopen(fd, "wb") as out:
                out.write(data)
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    except OSError:
        pass


def generate(grammar: str) -> tuple[Tables, Any]:
    """Generate the tables with lark (`strict`: a grammar conflict is an error, not a
    guess); also the `Lark` object whose table they are (tests compare with it)."""
    from lark import Lark
    from lark.common import LexerConf
    from lark.lexer import Lexer
    from lark.parsers.lalr_analysis import Shift

    class NoLexer(Lexer):
        """lark needs a lexer class to build the parser; tokens come from `lexer.py`."""

        def __init__(self, conf: LexerConf) -> None:
            pass

        def lex(self, lexer_state: Any, parser_state: Any) -> Any:
            return iter(())

    lark = Lark(grammar, parser="lalr", lexer=NoLexer, strict=True)
    table = lark.parser.parser.parser.parse_table
    rules: dict[Any, int] = {}
    names: list[str | None] = []
    states: dict[int, dict[str, Action]] = {}
    for state, actions in table.states.items():
        row: dict[str, Action] = {}
        for symbol, (action, arg) in actions.items():
            if action is Shift:
                row[str(symbol)] = (True, arg)
                continue
            if arg not in rules:
                rules[arg] = len(names)
                alias = arg.alias or (None if len(arg.expansion) == 1 else arg.origin.name)
                names.append(None if alias is None else str(alias))
            row[str(symbol)] = (False, (len(arg.expansion), str(arg.origin.name), rules[arg]))
        states[state] = row
    generated = Tables(states, table.start_states["start"], table.end_states["start"],
                       tuple(names))
    return generated, lark
