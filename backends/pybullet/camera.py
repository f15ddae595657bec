"""Where the pictures of a run are taken from: a camera framed on what moves.

`frame_camera(points, view, width, height)` places a perspective camera looking along the
view's direction (`iso`, `front` or `top`, `VIEWS`) so that every point is in the picture
with a margin and the points fill it: the robot's base and the workspace of the components
that move (their links over the run and their targets, collected by the executor). The
`Camera` gives the OpenGL view and projection matrices that PyBullet's TinyRenderer takes
and projects world points with exactly those matrices, so what is drawn over an image
(`recording.Overlay`) lands where the renderer put the robot.

Units: metres in the world frame, which is the robot's base frame (the robot is loaded with
its base at the origin); angles in degrees; image sizes and coordinates in pixels, x to the
right and y down from the top-left corner.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import attrs
import numpy as np
import numpy.typing as npt

from rdsl.backends.pybullet.views import VIEWS

FloatArray = npt.NDArray[np.float64]

FIELD_OF_VIEW = 45.0  # degrees, vertical
MARGIN = 0.06  # share of the image width and height left free on each side


def _unit(v: Sequence[float] | FloatArray) -> FloatArray:
    a = np.asarray(v, dtype=float)
    return a / np.linalg.norm(a)


@attrs.frozen
class Camera:
    """A perspective camera: `eye` looks at `target` with `up` up (metres, world frame),
    `fov` the vertical field of view (degrees), `near`/`far` the clipping distances
    (metres), an image of `width` x `height` pixels."""

    eye: tuple[float, float, float]
    target: tuple[float, float, float]
    up: tuple[float, float, float]
    width: int
    height: int
    fov: float = FIELD_OF_VIEW
    near: float = 0.05
    far: float = 20.0

    def view(self) -> FloatArray:
        """The 4x4 world-to-camera matrix (gluLookAt: the camera looks along -z)."""
        eye = np.asarray(self.eye, dtype=float)
        forward = _unit(np.asarray(self.target) - eye)
        right = _unit(np.cross(forward, self.up))
        up = np.cross(right, forward)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = right, up, -forward
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    def projection(self) -> FloatArray:
        """The 4x4 OpenGL perspective matrix (gluPerspective)."""
        f = 1.0 / math.tan(math.radians(self.fov) / 2.0)
        n, fa = self.near, self.far
        m = np.zeros((4, 4))
        m[0, 0], m[1, 1] = f * self.height / self.width, f
        m[2, 2], m[2, 3] = (fa + n) / (n - fa), 2.0 * fa * n / (n - fa)
        m[3, 2] = -1.0
        return m

    def renderer_projection(self) -> FloatArray:
        """`projection()` moved by half a pixel for TinyRenderer, which samples pixel (i, j)
        at (i, j + 1) of `project`'s coordinates instead of its centre (i + 0.5, j + 0.5):
        so its pixels and `project`'s agree, and a picture mirrored about the image's
        middle is one mirrored by `numpy.fliplr`."""
        m = self.projection()
        m[0, 2] += 1.0 / self.width  # x in NDC moves by -1/W: half a pixel to the left
        m[1, 2] += 1.0 / self.height  # y in NDC moves by -1/H: half a pixel down the image
        return m

    def view_matrix(self) -> list[float]:
        """`view()` as PyBullet takes it: 16 floats, column-major."""
        return [float(v) for v in self.view().T.reshape(16)]

    def projection_matrix(self) -> list[float]:
        """`renderer_projection()` as PyBullet takes it: 16 floats, column-major."""
        return [float(v) for v in self.renderer_projection().T.reshape(16)]

    def project(self, points: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """World points (n x 3) -> pixel x, pixel y (continuous: pixel (i, j) covers
        [i, i+1) x [j, j+1)) and the depth in front of the camera (metres)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        camera = (self.view() @ np.c_[p, np.ones(len(p))].T)
        clip = self.projection() @ camera
        w = clip[3]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (clip[0] / w + 1.0) / 2.0 * self.width
            y = (1.0 - clip[1] / w) / 2.0 * self.height
        return x, y, -camera[2]

    def linear_depth(self, buffer: npt.ArrayLike) -> FloatArray:
        """A depth buffer (OpenGL's [0, 1] values, as getCameraImage returns them) as the
        depth in front of the camera in metres (`far` and beyond: nothing there)."""
        d = np.asarray(buffer, dtype=float)
        n, f = self.near, self.far
        return f * n / (f - (f - n) * d)

    def rays(self) -> tuple[FloatArray, FloatArray]:
        """The eye and the unit direction of the ray through each pixel's centre
        (height x width x 3), for drawing the floor."""
        eye = np.asarray(self.eye, dtype=float)
        forward = _unit(np.asarray(self.target) - eye)
        right = _unit(np.cross(forward, self.up))
        up = np.cross(right, forward)
        tan_y = math.tan(math.radians(self.fov) / 2.0)
        tan_x = tan_y * self.width / self.height
        xs = ((np.arange(self.width) + 0.5) / self.width * 2.0 - 1.0) * tan_x
        ys = (1.0 - (np.arange(self.height) + 0.5) / self.height * 2.0) * tan_y
        directions = (forward[None, None, :] + xs[None, :, None] * right[None, None, :]
                      + ys[:, None, None] * up[None, None, :])
        return eye, directions / np.linalg.norm(directions, axis=2, keepdims=True)


    def floor_seen(self, z: float) -> tuple[FloatArray, FloatArray] | None:
        """The (x, y) bounds (metres) of where the picture's rays meet the plane at height
        `z` (rays that never meet it are left out); None if none does."""
        eye, rays = self.rays()
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (z - eye[2]) / rays[..., 2]
        hits = (t > 0) & np.isfinite(t)
        if not hits.any():
            return None
        xy = eye[:2] + t[hits][:, None] * rays[hits][:, :2]
        return xy.min(axis=0), xy.max(axis=0)


def frame_camera(points: npt.ArrayLike, view: str, width: int, height: int,
                 margin: float = MARGIN, fov: float = FIELD_OF_VIEW) -> Camera:
    """The camera of `view` that sees every point (n x 3, metres) inside the image less a
    `margin` on each side, centred on them: the points' projection touches the margin on
    two opposite sides (the nearest points bound the distance, so the picture is filled).
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(p) == 0:
        p = np.zeros((1, 3))
    direction, world_up = VIEWS[view]
    back = _unit(direction)
    forward = -back
    right = _unit(np.cross(forward, world_up))
    up = np.cross(right, forward)
    tan_y = math.tan(math.radians(fov) / 2.0)
    tan_x = tan_y * width / height
    fill = 1.0 - 2.0 * margin
    size = max(float(np.ptp(p, axis=0).max()), 0.05)
    centre = (p.min(axis=0) + p.max(axis=0)) / 2.0

    def distance(centre: FloatArray) -> float:
        rel = p - centre
        r, u, d = rel @ right, rel @ up, rel @ forward
        needed = np.maximum(np.abs(r) / (fill * tan_x), np.abs(u) / (fill * tan_y)) - d
        return max(float(needed.max()), float((0.05 - d).max()), 0.1)

    for _ in range(8):  # centre the projected points (perspective makes them lopsided)
        dist = distance(centre)
        rel = p - centre
        depth = dist + rel @ forward
        x, y = (rel @ right) / (depth * tan_x), (rel @ up) / (depth * tan_y)
        cx, cy = (x.min() + x.max()) / 2.0, (y.min() + y.max()) / 2.0
        if abs(cx) < 1e-4 and abs(cy) < 1e-4:
            break
        centre = centre + right * cx * dist * tan_x + up * cy * dist * tan_y
    dist = distance(centre)
    eye = centre + back * dist
    depths = (p - eye) @ forward
    near = max(0.01, 0.5 * float(depths.min()))
    far = float(depths.max()) + 4.0 * size + 5.0
    return Camera(_triple(eye), _triple(centre), _triple(world_up), width, height, fov, near,
                  far)


def _triple(v: Sequence[float] | FloatArray) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])
