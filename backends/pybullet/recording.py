"""Images of a run: an animated GIF of frames (`--record`) and a PNG of the final state.

Frames are RGB arrays from `Simulation.render` (TinyRenderer, headless). Files are written
through a temporary file in the same folder and renamed, so a failed run never leaves a
half-written image behind.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt
from PIL import Image

from rdsl.backends.output_files import write_atomically

FRAME_INTERVAL = 0.1
"""Seconds of simulated time between two recorded frames (the GIF plays in real time)."""


def write_gif(path: Path, frames: Sequence[npt.NDArray[np.uint8]],
              interval: float = FRAME_INTERVAL) -> None:
    """An animated GIF, one frame per `interval` seconds, looping; at least one frame."""
    if not frames:
        raise ValueError("a GIF needs at least one frame")
    images = [Image.fromarray(frame, "RGB") for frame in frames]

    def write(tmp: Path) -> None:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                       duration=max(int(round(interval * 1000)), 20), loop=0, optimize=False)

    write_atomically(path, write)


def write_png(path: Path, frame: npt.NDArray[np.uint8]) -> None:
    """One RGB image as a PNG."""
    image = Image.fromarray(frame, "RGB")
    write_atomically(path, lambda tmp: image.save(tmp, format="PNG"))
