"""The errors of the attribute engine: weave-time problems, cycles, misuse at evaluation time.

Weave-time problems are collected, never raised one by one: `WeaveError` carries all of them,
each naming the aspect module, its file and the line of the offending declaration or
equation, so a researcher fixes every problem of one weave in one go.
"""

from __future__ import annotations

from collections.abc import Sequence

import attrs

from rdsl.ast_spec.source import Span


@attrs.frozen
class WeaveProblem:
    """One problem found while weaving: where it was declared and what is wrong."""

    module: str
    """The aspect module (import name) holding the offending declaration or equation."""
    file: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: {self.message} (aspect {self.module}, line {self.line})"


class WeaveError(Exception):
    """Weaving found problems; `problems` lists all of them in declaration order."""

    def __init__(self, problems: Sequence[WeaveProblem]) -> None:
        self.problems = tuple(problems)
        count = len(self.problems)
        head = f"{count} problem{'s' if count != 1 else ''} weaving aspects:"
        super().__init__("\n".join([head, *(f"  {p}" for p in self.problems)]))


@attrs.frozen
class CycleStep:
    """One step of an attribute cycle: which attribute, with which arguments, on which node."""

    node_type: str
    attribute: str
    args: tuple[object, ...]
    span: Span | None

    def __str__(self) -> str:
        args = ", ".join(repr(a) for a in self.args)
        where = "(no span)"
        if self.span is not None:
            where = f"{self.span.file}:{self.span.line}:{self.span.col}"
        return f"{self.node_type}.{self.attribute}({args}) at {where}"


_SHOWN_STEPS = 40
"""How many steps a cycle message prints at most (half from each end); `steps` has all."""


class AttributeCycleError(Exception):
    """A non-circular attribute depends on itself; `steps` is the cycle, first step repeated
    last. Declare the attribute `circular` if a fixpoint is what was meant."""

    def __init__(self, steps: Sequence[CycleStep], path: str = "", *,
                 through_non_circular: bool = False) -> None:
        self.steps = tuple(steps)
        self.path = path
        """The tree path of the node whose attribute closed the cycle."""
        at = f" on {self.steps[0].node_type} (path {path})" if path else ""
        lines = [f"attribute cycle: {self.steps[0].attribute}{at} depends on itself "
                 f"({len(self.steps) - 1} step{'s' if len(self.steps) != 2 else ''}):"]
        shown: list[str] = [f"  {s}" for s in self.steps]
        if len(shown) > _SHOWN_STEPS:
            half = _SHOWN_STEPS // 2
            hidden = len(shown) - 2 * half
            shown = [*shown[:half], f"  ... {hidden} more steps ...", *shown[-half:]]
        lines.extend(shown)
        if through_non_circular:
            lines.append("  (a non-circular attribute of this cycle reads the approximation "
                         "of a circular one: declare every attribute of the cycle circular)")
        else:
            lines.append("  (declare the attribute circular if a fixpoint is meant)")
        super().__init__("\n".join(lines))


class AttributeEvaluationError(RuntimeError):
    """An attribute was demanded where it cannot be evaluated: before weaving, on a node type
    it is not declared on, or (inherited) with no equation above the node."""


class CircularNonConvergence(AttributeEvaluationError):
    """A circle ran past its iteration limit; `changing` lists (attribute, node) of what
    still changed in the last iteration."""

    def __init__(self, message: str, changing: Sequence[tuple[str, str]]) -> None:
        super().__init__(message)
        self.changing = tuple(changing)
