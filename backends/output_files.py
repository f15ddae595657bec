"""Files the back ends and the command line write for the user: always atomically.

Every output file is written to a temporary file beside it and renamed into place, so a
failed or interrupted run never leaves a half-written file behind. `MARKER` is the file a
directory written by `rdsl build` holds, so that a later build knows it may replace it.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

MARKER = ".rdsl-package"
"""The marker file of a directory that `rdsl build` created (any back end)."""


def write_atomically(path: Path, write: Callable[[Path], None]) -> None:
    """Call `write(tmp)` for a temporary file beside `path`, then rename it to `path`."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=directory)
    os.close(fd)
    try:
        write(Path(tmp))
        os.chmod(tmp, 0o644)  # mkstemp makes the file private; outputs are ordinary files
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomically(path: Path, text: str) -> None:
    """A UTF-8 text file, written through a temporary file and renamed."""
    def write(tmp: Path) -> None:
        tmp.write_text(text, encoding="utf-8")

    write_atomically(path, write)
