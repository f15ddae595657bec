"""Mutated robot files never raise anything but `RobotLoadError` with positioned diagnostics."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.ir.errorcodes import codes
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import load_robot_files, robot_files

URDF, SRDF = robot_files("yumi")
TEXTS = {"urdf": URDF.read_text(), "srdf": SRDF.read_text()}


@st.composite
def mutated(draw: st.DrawFn) -> tuple[str, str]:
    which = draw(st.sampled_from(["urdf", "srdf"]))
    lines = TEXTS[which].splitlines()
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(lines) - 1))
        kind = draw(st.sampled_from(["delete", "duplicate", "swap", "garble", "truncate"]))
        if kind == "delete":
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif kind == "garble":
            line = lines[i]
            at = draw(st.integers(0, len(line)))
            junk = draw(st.text(alphabet='<>/="&;!x 0.-', max_size=6))
            lines[i] = line[:at] + junk + line[at + len(junk):]
        else:
            lines = lines[: i + 1]
        if not lines:
            lines = [""]
    return which, "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None)
@given(case=mutated())
def test_mutations_give_diagnostics_not_tracebacks(case: tuple[str, str]) -> None:
    which, text = case
    with tempfile.TemporaryDirectory() as folder:
        urdf, srdf = Path(folder) / "r.urdf", Path(folder) / "r.srdf"
        urdf.write_text(text if which == "urdf" else TEXTS["urdf"])
        srdf.write_text(text if which == "srdf" else TEXTS["srdf"])
        try:
            model = load_robot_files(urdf, srdf)
        except RobotLoadError as exc:
            assert exc.diagnostics
            for d in exc.diagnostics:
                assert d.code in codes("robot")
                assert d.span.file in (str(urdf), str(srdf)) and d.span.line >= 1
        else:
            assert model.groups  # a harmless mutation (e.g. a duplicated comment line)
