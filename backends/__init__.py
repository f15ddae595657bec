"""Back ends: they run or build a lowered program (`rdsl.ir.program`) and never redo analysis.

What every back end shares lives here: the trace format (`trace_format`), run-time errors
(`errors`), the result of a run (`result`), the SVG timeline (`timeline`), the terminal
summary (`summary`), comparing two traces (`compare`), writing output files (`output_files`),
motion planning (`planning/`) and the registry of back ends (`registry`). The back ends
themselves: `trace/` (the reference interpreter), `pybullet/` (simulation), `cpp/` (a ROS 2 /
MoveIt package).
"""
