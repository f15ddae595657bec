"""Error reporting, kept apart from the analyses that find the problems (mypy style).

Every analysis module contributes the problems of its concern to the collection attribute
`problems` on the `Compilation` root; `diagnostics(root)` returns them sorted by position
(docs/language.md A10: all of them, in one run). `did_you_mean` is the one suggestion helper.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.ast_spec.source import Diagnostic, Span, sort_diagnostics

aspect = Aspect(__name__)

problems = aspect.coll("problems", on=Compilation, initial=list, add=list.append)
"""Every diagnostic of the analysed program, in survey order (unsorted)."""


def diagnostics(root: Compilation) -> list[Diagnostic]:
    """All diagnostics of the program, sorted by position, duplicates removed."""
    return sort_diagnostics(problems(root))


def span_of(node: Node) -> Span:
    """Where to report a problem at `node`: its span, else its nearest ancestor's (nodes
    built by analysis, such as predefined declarations, have none), else the file's start."""
    current: Node | None = node
    while current is not None:
        if current.span is not None:
            return current.span
        current = current.parent
    root = node.root()
    return Span.point(root.file if isinstance(root, Compilation) else "<input>", 1, 1)


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """The closest candidate to a misspelt `name`, or None when nothing is close."""
    matches = difflib.get_close_matches(name, sorted(set(candidates)), n=1, cutoff=0.6)
    return matches[0] if matches else None


def suggestion(name: str, candidates: Iterable[str]) -> str:
    """`"; did you mean 'x'?"` or "" — appended to an unknown-name message."""
    close = did_you_mean(name, candidates)
    return f"; did you mean '{close}'?" if close else ""
