"""rdsl: a JastAdd-style reference attribute grammar framework, and the rdsl robot language.

The public Python API is re-exported here; the command line is `rdsl.cli`.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rdsl")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
