"""The trace back end: the reference interpreter of docs/language.md A9 (docs/design.md).

Public API: `run_trace(program, planner, max_time=None, *, start_joints=None) -> RunResult`
(`runner.py`) and `TraceBackend` (the registry entry `trace`, `backend.py`). What every back
end shares (the trace format, `RunError`, `RunResult`, timeline, summary, trace comparison)
is in `rdsl.backends`; planners and time models are in `rdsl.backends.planning`.
"""

from rdsl.backends.trace.runner import run_trace

__all__ = ["run_trace"]
