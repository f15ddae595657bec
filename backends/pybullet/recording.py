"""Images of a run: an animated GIF of frames (`--record`) and a PNG of the final state, with
what makes a picture of the cell readable drawn over the rendered robot.

Frames are rendered by PyBullet's TinyRenderer (`Simulation.snapshot`, headless), which
draws bodies only: PyBullet's debug lines are not rendered in DIRECT mode. So `Overlay`
draws the rest itself, with the camera's own matrices (`camera.Camera`), into every frame:
- a floor grid in the plane the robot stands on (`GRID_SPACING` squares), shown where the
  image shows no robot;
- the robot's base axes (x red, y green, z blue, with their letters);
- the Cartesian targets of the motions as small frames (the same colours);
- the view and the grid spacing in a corner and, on GIF frames, the simulated time.
Lines are tested against the renderer's depth buffer: a part hidden behind the robot is
drawn faint, so targets inside the gripper and axes inside the base stay visible.

Files are written through a temporary file in the same folder and renamed, so a failed run
never leaves a half-written image behind.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import attrs
import numpy as np
import numpy.typing as npt
from PIL import Image, ImageDraw, ImageFont

from rdsl.backends.output_files import write_atomically
from rdsl.backends.pybullet.camera import Camera

FRAME_INTERVAL = 0.1
"""Seconds of simulated time between two recorded frames (the GIF plays in real time)."""
GRID_SPACING = 0.1
"""Metres between two lines of the floor grid."""
HIDDEN_ALPHA = 0.3
"""How strongly a line is drawn where the robot hides it (1: as if in front)."""
DEPTH_TOLERANCE = 0.01
"""Metres: a line point this far behind the robot's surface still counts as in front."""
FLOOR = np.array([236.0, 236.0, 230.0])
GRID = np.array([160.0, 160.0, 156.0])
X_AXIS, Y_AXIS, Z_AXIS = (214, 39, 40), (44, 160, 44), (31, 119, 180)
AXIS_COLOURS = (X_AXIS, Y_AXIS, Z_AXIS)

RGB = tuple[int, int, int]
Uint8Image = npt.NDArray[np.uint8]


@attrs.frozen
class Segment:
    """A straight line from `start` to `end` (metres, world frame) in colour `colour`,
    `width` pixels wide per 480 pixels of image height (at least 1 pixel)."""

    start: tuple[float, float, float]
    end: tuple[float, float, float]
    colour: RGB
    width: float = 2.0


@attrs.frozen
class Picture:
    """An image of the cell (height x width x 3) and the mask of its pixels that show the
    robot (true where the renderer drew a body)."""

    image: Uint8Image
    robot: npt.NDArray[np.bool_]


@attrs.frozen
class Label:
    """A text at a world point (metres), drawn beside it, never hidden."""

    at: tuple[float, float, float]
    text: str
    colour: RGB


def axes(origin: Sequence[float], rotation: npt.ArrayLike, length: float,
         width: float = 2.0) -> list[Segment]:
    """The three axes of a frame (rotation: 3x3, its columns the axes) as segments."""
    o = np.asarray(origin, dtype=float)
    r = np.asarray(rotation, dtype=float)
    return [Segment(_point(o), _point(o + length * r[:, k]), AXIS_COLOURS[k], width)
            for k in range(3)]


def _point(v: npt.ArrayLike) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    return float(a[0]), float(a[1]), float(a[2])


def _font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # pillow < 10.1: the fixed bitmap font
        return ImageFont.load_default()


class Overlay:
    """What is drawn over every picture taken with one camera (see the module docstring).

    Everything that depends only on the camera is computed once: the floor and its grid
    as an image with a coverage per pixel, and the pixels and depths of every line; a frame
    then costs a few array operations.

    `floor_z`: height of the floor (metres); `extent`: the grid's (x_min, x_max, y_min,
    y_max) in metres; `caption`: the corner text.
    """

    def __init__(self, camera: Camera, *, floor_z: float,
                 extent: tuple[float, float, float, float], segments: Sequence[Segment],
                 labels: Sequence[Label] = (), caption: str = "",
                 spacing: float = GRID_SPACING) -> None:
        self.camera = camera
        self.labels = tuple(labels)
        self.caption = caption
        self.font = _font(max(10, camera.height // 40))
        self._floor_alpha, self._floor_colour = _floor(camera, floor_z, extent, spacing)
        self._line_index, self._line_depth, self._line_colour = _line_pixels(camera, segments)
        self._label_pixels = [(camera.project([lab.at]), lab) for lab in self.labels]

    def draw(self, rgb: Uint8Image, depth_buffer: npt.ArrayLike,
             background: npt.NDArray[np.bool_], time: float | None = None) -> Uint8Image:
        """`rgb` (height x width x 3) as rendered, with its depth buffer and the mask of the
        pixels that show no body, with the floor, the lines and the texts drawn in."""
        image = rgb.astype(float)
        alpha = self._floor_alpha * background
        image += alpha[..., None] * (self._floor_colour - image)
        flat = image.reshape(-1, 3)
        if len(self._line_index):
            depth = self.camera.linear_depth(depth_buffer).reshape(-1)
            seen = self._line_depth <= depth[self._line_index] + DEPTH_TOLERANCE
            weight = np.where(seen, 1.0, HIDDEN_ALPHA)[:, None]
            flat[self._line_index] += weight * (self._line_colour - flat[self._line_index])
        out = np.clip(image, 0, 255).astype(np.uint8)
        return self._texts(out, time)

    def _texts(self, image: Uint8Image, time: float | None) -> Uint8Image:
        picture = Image.fromarray(image, "RGB")
        pen = ImageDraw.Draw(picture)
        for (x, y, depth), label in self._label_pixels:
            if depth[0] > self.camera.near and np.isfinite(x[0]) and np.isfinite(y[0]):
                pen.text((float(x[0]) + 3, float(y[0]) - 6), label.text, fill=label.colour,
                         font=self.font)
        pad = max(4, self.camera.height // 80)
        if self.caption:
            pen.text((pad, self.camera.height - pad), self.caption, fill=(90, 90, 90),
                     font=self.font, anchor="ld")
        if time is not None:
            pen.text((pad, pad), f"t = {time:.1f} s", fill=(60, 60, 60), font=self.font,
                     anchor="lt")
        return np.asarray(picture, dtype=np.uint8).copy()


def _floor(camera: Camera, floor_z: float, extent: tuple[float, float, float, float],
           spacing: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Per pixel: how much the floor covers it (0..1) and its colour (floor or grid line).

    Each pixel's ray meets the floor plane at (X, Y); a grid line covers the pixel by how
    close X or Y is to a multiple of `spacing`, measured in pixels (the change of X and Y
    from one pixel to the next), so lines are about 1.5 px wide at any distance and fade out
    where they would crowd closer than a few pixels."""
    eye, rays = camera.rays()
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (floor_z - eye[2]) / rays[..., 2]
    x, y = eye[0] + t * rays[..., 0], eye[1] + t * rays[..., 1]
    x0, x1, y0, y1 = extent
    on = (t > 0) & (t < camera.far) & (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
    x, y = np.where(on, x, 0.0), np.where(on, y, 0.0)
    coverage = np.zeros(x.shape)
    for v in (x, y):
        gi, gj = np.gradient(v)
        step = np.maximum(np.hypot(gi, gj), 1e-9)  # metres per pixel across the lines
        off = np.abs(v - np.round(v / spacing) * spacing) / step  # pixels to the line
        line = np.clip(1.25 - off, 0.0, 1.0) * np.clip((spacing / step - 4.0) / 4.0, 0.0, 1.0)
        coverage = np.maximum(coverage, line)
    colour = FLOOR + coverage[..., None] * (GRID - FLOOR)
    return on.astype(float), colour


def _line_pixels(camera: Camera, segments: Sequence[Segment]
                 ) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.float64],
                            npt.NDArray[np.float64]]:
    """The pixels (flat indices), depths (metres) and colours of the lines."""
    width, height = camera.width, camera.height
    index, depth, colour = [], [], []
    for s in segments:
        thick = max(1, round(s.width * height / 480))
        offsets = [(dx, dy) for dx in range(thick) for dy in range(thick)]
        a, b = np.asarray(s.start), np.asarray(s.end)
        x, y, d = camera.project([a, b])
        if not (np.isfinite(x).all() and np.isfinite(y).all()) or (d <= camera.near).any():
            continue
        n = int(min(math.hypot(x[1] - x[0], y[1] - y[0]), 4 * (width + height)) * 1.5) + 2
        points = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
        px, py, pd = camera.project(points)
        for dx, dy in offsets:
            i, j = np.floor(px).astype(np.intp) + dx, np.floor(py).astype(np.intp) + dy
            inside = (i >= 0) & (i < width) & (j >= 0) & (j < height) & (pd > camera.near)
            index.append(j[inside] * width + i[inside])
            depth.append(pd[inside])
            colour.append(np.repeat([s.colour], int(inside.sum()), axis=0))
    if not index:
        return np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros((0, 3))
    return (np.concatenate(index), np.concatenate(depth),
            np.concatenate(colour).astype(float))


class GifFrames:
    """The frames of a recording, kept as palette images (a byte per pixel, a third of
    RGB) with the palette of the first frame: converting is then cheap (no new palette per
    frame), the colours do not flicker from frame to frame, and the GIF is written from
    them as they are."""

    def __init__(self) -> None:
        self.frames: list[Image.Image] = []
        self._palette: Image.Image | None = None

    def add(self, picture: Picture) -> None:
        image = Image.fromarray(picture.image, "RGB")
        if self._palette is None:
            self._palette = image.quantize(colors=256)
            self.frames.append(self._palette)
        else:
            self.frames.append(image.quantize(palette=self._palette, dither=Image.Dither.NONE))

    def __len__(self) -> int:
        return len(self.frames)


def write_gif(path: Path, frames: GifFrames | Sequence[Uint8Image],
              interval: float = FRAME_INTERVAL) -> None:
    """An animated GIF, one frame per `interval` seconds, looping; at least one frame."""
    if not len(frames):
        raise ValueError("a GIF needs at least one frame")
    images = frames.frames if isinstance(frames, GifFrames) else \
        [Image.fromarray(frame, "RGB") for frame in frames]

    def write(tmp: Path) -> None:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                       duration=max(int(round(interval * 1000)), 20), loop=0, optimize=False)

    write_atomically(path, write)


def write_png(path: Path, frame: Uint8Image) -> None:
    """One RGB image as a PNG."""
    image = Image.fromarray(frame, "RGB")
    write_atomically(path, lambda tmp: image.save(tmp, format="PNG"))
