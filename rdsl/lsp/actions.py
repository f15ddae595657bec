"""Code actions: quick fixes for the diagnostics that say "did you mean 'x'?", and the
offers to insert a component's current pose from a running `rdsl live`.

The misspelt name is the first quoted name of the message (`unknown variable 'tabel'`,
`no function 'mvoeTo' on left_arm`, `unknown component 'lft_arm'`); the fix replaces it,
where it is written inside the diagnostic's span, by the suggestion.

The live offers ("Insert current pose of `left_arm`", "Insert current joints of
`left_arm`") are for the components named on the cursor's line (`left_arm.moveTo(|)`), else
for every chain of the session; the server asks the session for the pose when one is chosen
(`rdsl.lsp.live`).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence

import attrs

from rdsl.ast_spec.rdsl_nodes import Compilation, CompUse
from rdsl.ast_spec.source import Diagnostic, Span
from rdsl.lsp.positions import WORD

SUGGESTION = re.compile(r"did you mean '([A-Za-z_][A-Za-z0-9_]*)'\?")
QUOTED = re.compile(r"'([A-Za-z_][A-Za-z0-9_]*)'")


@attrs.frozen
class QuickFix:
    """Replace `span` by `text`, fixing `diagnostic`."""

    title: str
    span: Span
    text: str
    diagnostic: Diagnostic


def _written(name: str, span: Span, lines: Sequence[str]) -> Span | None:
    for line in range(span.line, min(span.end_line, len(lines)) + 1):
        text = lines[line - 1]
        for match in WORD.finditer(text):
            start, end = match.start() + 1, match.end() + 1
            if match.group() != name:
                continue
            if (line, start) >= (span.line, span.col) and (line, end) <= (span.end_line,
                                                                           span.end_col):
                return Span(span.file, line, start, line, end)
    return None


def quick_fix(diagnostic: Diagnostic, lines: Sequence[str]) -> QuickFix | None:
    """The fix of one diagnostic, or None if it suggests nothing."""
    suggested = SUGGESTION.search(diagnostic.message)
    wrong = QUOTED.search(diagnostic.message)
    if suggested is None or wrong is None or wrong.start() > suggested.start():
        return None
    span = _written(wrong.group(1), diagnostic.span, lines)
    if span is None:
        return None
    return QuickFix(f"Change '{wrong.group(1)}' to '{suggested.group(1)}'", span,
                    suggested.group(1), diagnostic)


def _overlaps(span: Span, start: tuple[int, int], end: tuple[int, int]) -> bool:
    """Whether the diagnostic is on one of the lines of the range (editors ask with the
    cursor's position, which is often beside the misspelt name rather than on it)."""
    return span.line <= end[0] and start[0] <= span.end_line


def quick_fixes(diagnostics: Sequence[Diagnostic], lines: Sequence[str],
                start: tuple[int, int], end: tuple[int, int]) -> Iterator[QuickFix]:
    """The fixes of the diagnostics on the lines from `start` to `end`."""
    for d in diagnostics:
        if _overlaps(d.span, start, end):
            fix = quick_fix(d, lines)
            if fix is not None:
                yield fix


# ---------------------------------------------------------------- live poses


@attrs.frozen
class LiveOffer:
    """A code action that inserts the current `what` ("pose" or "joints") of `component`,
    asked of a running `rdsl live` session (`rdsl.lsp.live`)."""

    component: str
    what: str

    @property
    def title(self) -> str:
        return f"Insert current {self.what} of `{self.component}`"


def components_on_line(root: Compilation | None, line: int) -> list[str]:
    """The component names written on `line` (call receivers, `sync` members, the sides of
    `is` and `follows`, ...), in order, each once."""
    if root is None:
        return []
    names: dict[str, None] = {}
    for stmt in root.program.stmt_list:
        span = stmt.span
        if span is None or not span.line <= line <= span.end_line:
            continue
        for node in stmt.walk():
            if isinstance(node, CompUse) and node.span is not None and node.span.line == line:
                names[node.name] = None
    return list(names)


def live_offers(root: Compilation | None, line: int, components: Sequence[str],
                chains: Sequence[str]) -> list[LiveOffer]:
    """What to offer at `line`: for the session's components named on the line (else for
    each of its chains), the pose of a chain (it has a TCP) and the joints."""
    named = [c for c in components_on_line(root, line) if c in components]
    offers = []
    for component in named or chains:
        if component in chains:
            offers.append(LiveOffer(component, "pose"))
        offers.append(LiveOffer(component, "joints"))
    return offers
