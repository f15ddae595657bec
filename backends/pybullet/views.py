"""The camera views of `--view` (`iso`, `front`, `top`), as plain data: the command line
lists them without importing the camera code (numpy) that frames them (`camera.py`)."""

from __future__ import annotations

VIEWS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    # name: (direction from the scene to the eye, the world direction that is up in the image)
    "iso": ((1.0, 0.6, 0.5), (0.0, 0.0, 1.0)),  # from the front, left and above
    "front": ((1.0, 0.0, 0.35), (0.0, 0.0, 1.0)),  # from the front (+x), 19 degrees above
    "top": ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0)),  # from above, the robot's front (+x) up
}
"""The views of `--view`. `front` and `top` look along the robot's xz plane, so a program
mirrored in y (MirrorY) gives a picture mirrored left to right about its middle."""
DEFAULT_VIEW = "iso"
