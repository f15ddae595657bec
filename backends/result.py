"""What a back end returns from a run that did not fail (a failed run raises `RunError`)."""

from __future__ import annotations

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.trace_format import Trace


@attrs.frozen
class RunResult:
    """A finished run of any back end: its trace and the run-time warnings (A10 diagnostics)."""

    trace: Trace
    warnings: tuple[Diagnostic, ...] = ()
