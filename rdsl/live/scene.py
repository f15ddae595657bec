"""The robot's visual geometry for the page: its URDF loaded with yourdfpy, meshes found as
the rest of rdsl finds them (`rdsl.robots.meshes`: `package://` URIs next to the URDF)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from rdsl.ir.poses import Matrix
from rdsl.robots.meshes import resolve_mesh
from rdsl.robots.model import RobotModel


def load_visual_urdf(model: RobotModel) -> Any:
    """The robot's yourdfpy URDF with its visual scene (meshes loaded, collision geometry
    not). A mesh that is not found is left out of the picture (yourdfpy warns)."""
    import yourdfpy

    path = Path(model.urdf_path)

    def find(fname: str) -> str:
        found = resolve_mesh(fname, path.parent)
        return str(found) if found is not None else fname

    return yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=True,
                              build_collision_scene_graph=False, load_collision_meshes=False,
                              filename_handler=find)


def urdf_configuration(urdf: Any, joints: dict[str, float]) -> np.ndarray:
    """The configuration vector yourdfpy wants (its actuated joints in its order) for a
    name -> value mapping (SI); joints missing from it stay at 0."""
    return np.array([float(joints.get(name, 0.0)) for name in urdf.actuated_joint_names])


def wxyz(pose: Matrix) -> tuple[float, float, float, float]:
    """The unit quaternion (w, x, y, z) of a 4x4 pose's rotation, as viser wants it."""
    import viser.transforms as vtf

    w, x, y, z = (float(v) for v in vtf.SO3.from_matrix(pose[:3, :3]).wxyz)
    return w, x, y, z


def camera_view(urdf: Any) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(camera position, look-at point): in front of the robot, a little above, looking at
    the middle of its bounding box, far enough to see all of it."""
    bounds = np.asarray(urdf.scene.bounds, dtype=float) if urdf.scene is not None else None
    if bounds is None or bounds.shape != (2, 3) or not np.isfinite(bounds).all():
        bounds = np.array([[-0.5, -0.5, 0.0], [0.5, 0.5, 1.0]])
    centre = bounds.mean(axis=0)
    size = max(float(np.linalg.norm(bounds[1] - bounds[0])), 0.5)
    eye = centre + np.array([1.05, 0.6, 0.55]) * size
    return ((float(eye[0]), float(eye[1]), float(eye[2])),
            (float(centre[0]), float(centre[1]), float(centre[2])))
