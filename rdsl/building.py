"""`rdsl build`: check and lower a program, then hand it to a back end that writes DIR.

The back ends own their output format; this module finds the back end in the registry
(`rdsl.backends.registry`, as `rdsl run` does) and turns what it refuses into a `BuildError`
(`cpp`: a ROS 2 package, `pybullet`: a simulation record).
"""

from __future__ import annotations

from pathlib import Path

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.errors import RunError
from rdsl.backends.registry import (
    BuildOptions,
    BuildRefused,
    BuildUnsupported,
    RunOptions,
    get_backend,
)
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program


class BuildError(Exception):
    """The output directory cannot be written: not rdsl's, a file, or a generated file in it
    was edited (the message names the files), or writing failed."""


@attrs.frozen
class BuildOutcome:
    diagnostics: tuple[Diagnostic, ...]
    sources: dict[str, str]
    failed: bool


def build_file(path: Path, model: RobotModel, backend: str, out_dir: Path,
               options: RunOptions, *, executor: str = "moveit",
               force: bool = False, moveit_config: Path | None = None) -> BuildOutcome:
    """Check, lower and build `path` into `out_dir` with `backend` ("cpp" or "pybullet")."""
    result, program = compile_program(path, model)
    if program is None:
        return BuildOutcome(tuple(result.diagnostics), result.sources, failed=True)
    diagnostics = list(result.diagnostics)
    try:
        chosen = get_backend(backend)
    except KeyError:
        raise BuildError(f"unknown back end {backend!r}") from None
    try:
        ran = chosen.build(program, model, out_dir,
                           BuildOptions(executor=executor, force=force, run=options,
                                        moveit_config=moveit_config))
        if ran is not None:
            diagnostics.extend(ran.warnings)
    except (BuildUnsupported, BuildRefused) as err:
        raise BuildError(str(err)) from None
    except RunError as err:
        diagnostics.append(err.diagnostic)
        return BuildOutcome(tuple(diagnostics), result.sources, failed=True)
    except OSError as err:  # a refusal (FileExistsError naming the files) or a failed write
        raise BuildError(str(err)) from None
    return BuildOutcome(tuple(diagnostics), result.sources, failed=False)
