"""Back ends: the lowered program form, the trace interpreter, PyBullet, C++."""
