"""`build_cpp`: write the generated package to a directory without losing a user's file.

The package's files are computed first (`package_files`), so a build that fails leaves the
directory exactly as it was. They are then written through `OutputDirectory`
(`rdsl.backends.output_files`, whose module doc has the rules): a rebuild rewrites only the
files rdsl generated, removes those it no longer generates if they are unmodified, leaves
every other file and the `build/` folder alone, and refuses (`OutputConflict`, a
FileExistsError naming each file) to overwrite a generated file the user edited, unless
`force`. A non-empty directory without the marker is refused unless `force`; a path that is
a file is refused (NotADirectoryError). Every file is written to a temporary file beside it
and renamed into place.
"""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.cpp.moveit_config import read_moveit_config
from rdsl.backends.cpp.package import package_files
from rdsl.backends.output_files import MARKER, OutputDirectory
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel

__all__ = ["MARKER", "build_cpp"]


def build_cpp(program: ir.Program, model: RobotModel, out_dir: Path, *,
              executor: str = "moveit", force: bool = False,
              moveit_config: Path | None = None) -> None:
    """Write the ROS 2 package (executor "moveit") or the plain CMake program ("trace").
    `moveit_config`: a MoveIt configuration package to map the program onto (MoveItConfigError
    naming every mismatch, before anything is written)."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise NotADirectoryError(f"{out_dir} exists and is not a directory")
    target = None if moveit_config is None or executor != "moveit" else \
        read_moveit_config(moveit_config, program, model)
    contents = {name: text.encode("utf-8")
                for name, text in package_files(program, model, executor, target).items()}
    with OutputDirectory.prepare(out_dir, "cpp", dict(contents), force) as directory:
        directory.write(contents)
