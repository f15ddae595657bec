"""`python -m rdsl.backends.cpp.eigen`: print the folder of the `cmeel-eigen` package's
Eigen3Config.cmake, for a machine without a system Eigen:

    cmake -S DIR -B DIR/build -DEigen3_DIR="$(python -m rdsl.backends.cpp.eigen)"

The generated CMakeLists.txt holds no path of the machine it was generated on (it is the
user's to edit and to move), so this is how a local Eigen is given to it.
"""

from __future__ import annotations

import sys

from rdsl.backends.cpp.package import eigen_cmake_dir


def main() -> int:
    folder = eigen_cmake_dir()
    if folder is None:
        print("rdsl: the cmeel-eigen package is not installed", file=sys.stderr)
        return 1
    print(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
