"""rdsl: a JastAdd-style reference attribute grammar framework, and the rdsl robot language.

The public Python API (`check`, `check_source`, `check_file`, `resolve_robot`) lives in
`rdsl.api` and is re-exported here lazily, so `import rdsl` stays cheap for the command line.

    >>> import rdsl
    >>> rdsl.check("left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)", robot="yumi")
    []
"""

from __future__ import annotations

import functools
from typing import Any

_API = ("check", "check_source", "check_file", "resolve_robot", "CheckResult", "InputError")

__all__ = ["__version__", *_API]


@functools.cache
def _version() -> str:
    """The installed version, looked up on first use (`importlib.metadata` is a tenth of a
    second of start-up otherwise spent by every `rdsl check`)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rdsl")
    except PackageNotFoundError:  # running from a source tree that was never installed
        return "0.0.0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":
        return _version()
    if name in _API:
        from rdsl import api

        return getattr(api, name)
    raise AttributeError(f"module 'rdsl' has no attribute {name!r}")
