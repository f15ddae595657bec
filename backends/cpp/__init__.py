"""The C++ back end: a ROS 2 / MoveIt package, or a plain CMake program printing the trace.

Public API: `build_cpp(program, model, out_dir, *, executor="moveit", force=False)`
(`rdsl build FILE --backend cpp -o DIR [--executor moveit|trace] [--force]`).
"""

from rdsl.backends.cpp.build import MARKER, build_cpp

__all__ = ["MARKER", "build_cpp"]
