"""lark's LALR(1) tables for `rdsl.lark`, in the shape the drivers of `parse.py` read.

This is the one module that reaches into lark beyond its public API, for speed: the parser's
driver loops run over plain dicts made from lark's parse table rather than through lark's
`InteractiveParser`, which takes lark tokens and builds a parse tree. What of lark's
internals is used, all here (tested with lark 1.2 and 1.3; pyproject.toml pins
`lark>=1.2,<1.4`, widen it after checking a new release):
- the parse table: `Lark(...).parser.parser.parser.parse_table` (`states`, `start_states`,
  `end_states`), its actions (`lark.parsers.lalr_analysis.Shift`, else a reduction by a
  `Rule` with `origin`, `expansion` and `alias`);
- `InteractiveParser.parser_state.state_stack`/`value_stack`, to put lark's public
  `InteractiveParser.accepts()` on a state stack of our drivers (`Tables.accepts`).
The state numbers of the table are lark's, so a state stack means the same to both.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Sequence
from importlib import resources
from typing import Any

import attrs
from lark import Lark
from lark.common import LexerConf
from lark.lexer import Lexer
from lark.parsers.lalr_analysis import Shift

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
    lark: Lark = attrs.field(eq=False, repr=False)

    def accepts(self, stack: Sequence[int]) -> set[str]:
        """The terminals that can come next on the state stack `stack`: those lark's
        `InteractiveParser.accepts()` finds the parser would shift (LR tables also list
        look-aheads of reductions that end in an error; it tries each one)."""
        parser = self.lark.parse_interactive()
        parser.parser_state.state_stack = list(stack)
        parser.parser_state.value_stack = [None] * (len(stack) - 1)
        accepted: set[str] = parser.accepts()
        return accepted


class _NoLexer(Lexer):
    """lark needs a lexer class to build the parser; tokens come from `lexer.py` instead."""

    def __init__(self, conf: LexerConf) -> None:
        pass

    def lex(self, lexer_state: Any, parser_state: Any) -> Iterator[Any]:
        return iter(())


@functools.cache
def tables() -> Tables:
    """Generate the tables once (`strict`: a grammar conflict is an error, not a guess)."""
    grammar = resources.files("rdsl.syntax").joinpath("rdsl.lark").read_text("utf-8")
    lark = Lark(grammar, parser="lalr", lexer=_NoLexer, strict=True)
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
    return Tables(states, table.start_states["start"], table.end_states["start"],
                  tuple(names), lark)
