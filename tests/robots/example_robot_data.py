"""Where the `example-robot-data` package (a test dependency, pyproject.toml `test` extra)
keeps its robots, and which URDF goes with each of its SRDFs.

The package is a cmeel wheel: its files are installed under
`<site-packages>/cmeel.prefix/share/example-robot-data/robots/<robot>_description/`, with
`urdf/` or `robots/` (URDFs), `srdf/` and `meshes/`. No Python module of it is imported.
"""

from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

from rdsl.robots.library import load_robot_files
from rdsl.robots.model import RobotModel

URDF_OF_SRDF: dict[str, str] = {
    "alexander_description/srdf/alexander.srdf": "urdf/alexander_v1.lowerBodyOnly.urdf",
    "baxter_description/srdf/baxter_manipulation.srdf": "urdf/baxter.urdf",
    "hyq_description/srdf/hyq.srdf": "robots/hyq_no_sensors.urdf",
    "pr2_description/srdf/pr2_manipulation.srdf": "urdf/pr2.urdf",
    "romeo_description/srdf/romeo_moveit.srdf": "urdf/romeo.urdf",
    "solo_description/srdf/solo.srdf": "robots/solo12.urdf",
    "talos_data/srdf/talos.srdf": "robots/talos_reduced.urdf",
    "ur_description/srdf/ur5.srdf": "urdf/ur5_robot.urdf",
}
"""SRDF -> URDF (relative to the SRDF's package folder) where the names differ, as the
package's own Python loaders (example-robot-data-loaders) pair them; every other SRDF goes
with the URDF of its own name in `urdf/` or `robots/`."""


@cache
def robots_folder() -> Path:
    """The installed `robots/` folder; a clear failure if the package is not installed."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        raise AssertionError("the test dependency example-robot-data is not installed: "
                             'pip install -e ".[test]"') from None
    folder = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    assert folder.is_dir(), f"example-robot-data has no robots folder at {folder}"
    return folder


def srdf_files() -> list[Path]:
    """Every SRDF the package ships, sorted."""
    return sorted(robots_folder().glob("*/srdf/*.srdf"))


def urdf_of(srdf: Path) -> Path | None:
    """The URDF that goes with an SRDF of the package, or None if the package has none."""
    package = srdf.parent.parent
    key = srdf.relative_to(robots_folder()).as_posix()
    if key in URDF_OF_SRDF:
        return package / URDF_OF_SRDF[key]
    for folder in ("urdf", "robots"):
        candidate = package / folder / f"{srdf.stem}.urdf"
        if candidate.is_file():
            return candidate
    return None


def pr2_files() -> tuple[Path, Path]:
    """The PR2's URDF and its MoveIt SRDF (`pr2_manipulation.srdf`, two arms)."""
    package = robots_folder() / "pr2_description"
    return package / "urdf" / "pr2.urdf", package / "srdf" / "pr2_manipulation.srdf"


@cache
def pr2() -> RobotModel:
    """The PR2 of example-robot-data, loaded once per test session."""
    return load_robot_files(*pr2_files())
