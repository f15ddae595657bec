"""Broken, hostile and missing robot files: one diagnostic each, with file, line and code."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.ast_spec.source import Diagnostic, Severity
from rdsl.ir.errorcodes import codes
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import load_robot, load_robot_files, robot_files

YUMI_URDF, YUMI_SRDF = robot_files("yumi")


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def _load(tmp_path: Path, urdf: str | None = None, srdf: str | None = None) -> RobotLoadError:
    u, s = tmp_path / "robot.urdf", tmp_path / "robot.srdf"
    u.write_text(YUMI_URDF.read_text() if urdf is None else urdf)
    s.write_text(YUMI_SRDF.read_text() if srdf is None else srdf)
    with pytest.raises(RobotLoadError) as info:
        load_robot_files(u, s)
    assert all(d.code in codes("robot") for d in info.value.diagnostics)
    return info.value


def _warnings(tmp_path: Path, srdf: str) -> list[Diagnostic]:
    """The warnings of a YuMi whose SRDF is `srdf`, which loads (what it names wrong is
    skipped, as MoveIt skips it)."""
    u, s = tmp_path / "robot.urdf", tmp_path / "robot.srdf"
    u.write_text(YUMI_URDF.read_text())
    s.write_text(srdf)
    found = list(load_robot_files(u, s).warnings)
    assert all(d.code in codes("robot") and d.severity is Severity.WARNING for d in found)
    return found


def _srdf_with(old: str, new: str) -> tuple[str, int]:
    text = YUMI_SRDF.read_text()
    assert old in text
    return text.replace(old, new, 1), _line_of(text, old)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RobotLoadError) as info:
        load_robot_files(tmp_path / "nope.urdf", YUMI_SRDF)
    (d,) = info.value.diagnostics
    assert d.code == "robot-file" and d.span.file == str(tmp_path / "nope.urdf")
    assert d.span.line == 1 and "cannot read" in d.message


def test_unknown_library_robot() -> None:
    with pytest.raises(RobotLoadError) as info:
        load_robot("yumo")
    assert info.value.diagnostics[0].code == "robot-unknown"
    assert "yumi, panda" in info.value.diagnostics[0].message


def test_malformed_xml_names_the_line(tmp_path: Path) -> None:
    text = YUMI_URDF.read_text()
    line = _line_of(text, '<joint name="yumi_joint_3_l"')
    broken = text.replace('<joint name="yumi_joint_3_l" type="revolute">',
                          '<joint name="yumi_joint_3_l" type="revolute"', 1)
    error = _load(tmp_path, urdf=broken)
    (d,) = error.diagnostics
    assert d.code == "robot-xml" and d.span.file.endswith("robot.urdf")
    assert d.span.line in (line, line + 1)


def test_both_files_broken_reports_both(tmp_path: Path) -> None:
    error = _load(tmp_path, urdf="<robot>", srdf="<robot><group></robot>")
    assert {Path(d.span.file).name for d in error.diagnostics} == {"robot.urdf", "robot.srdf"}


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE lolz [
  <!ENTITY lol "lol">
  <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
  <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
]>
<robot name="&lol3;"/>
"""

EXTERNAL_ENTITY = """<?xml version="1.0"?>
<!DOCTYPE robot [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<robot name="&secret;"/>
"""

EXTERNAL_DTD = """<?xml version="1.0"?>
<!DOCTYPE robot SYSTEM "http://example.invalid/robot.dtd">
<robot name="r"/>
"""


@pytest.mark.parametrize("hostile", [BILLION_LAUGHS, EXTERNAL_ENTITY, EXTERNAL_DTD])
@pytest.mark.parametrize("which", ["urdf", "srdf"])
def test_hostile_xml_is_rejected_before_expansion(tmp_path: Path, hostile: str, which: str) -> None:
    error = _load(tmp_path, **{which: hostile})
    (d,) = error.diagnostics
    assert d.code == "robot-xml-forbidden" and d.span.file.endswith(f"robot.{which}")
    assert d.span.line == 2  # the DOCTYPE line: nothing after it was read


def test_unknown_joint_in_group_with_suggestion(tmp_path: Path) -> None:
    srdf, line = _srdf_with('<joint name="gripper_l_joint"/>', '<joint name="gripper_l_jiont"/>')
    d, *states = _warnings(tmp_path, srdf)
    assert (d.code, d.span.line) == ("robot-unknown-joint", line)
    assert "gripper_l_jiont" in d.message and "did you mean 'gripper_l_joint'" in d.message
    # the group has lost its joint: the values its states give it are skipped, one each
    assert [s.code for s in states] == ["robot-state-other-joint"] * 2
    assert "'open' of 'left_gripper' sets gripper_l_joint" in states[0].message


def test_unknown_link_in_chain(tmp_path: Path) -> None:
    srdf, line = _srdf_with('tip_link="yumi_tcp_l"', 'tip_link="yumi_tcp_left"')
    d, *states = _warnings(tmp_path, srdf)
    assert (d.code, d.span.line) == ("robot-unknown-link", line)
    assert "the chain of group 'left_arm' names link 'yumi_tcp_left'" in d.message
    assert {s.code for s in states} == {"robot-state-other-joint"}


def test_chain_that_is_not_a_path(tmp_path: Path) -> None:
    srdf, line = _srdf_with('<chain base_link="yumi_body" tip_link="yumi_tcp_l"/>',
                            '<chain base_link="yumi_link_3_r" tip_link="yumi_tcp_l"/>')
    d, *_ = _warnings(tmp_path, srdf)
    assert (d.code, d.span.line) == ("robot-not-a-chain", line) and "not below" in d.message


def test_unknown_subgroup_and_subgroup_cycle(tmp_path: Path) -> None:
    srdf, line = _srdf_with('<group name="right_arm"/>', '<group name="rigth_arm"/>')
    found = _warnings(tmp_path, srdf)  # both_arms is skipped, and so are its states
    assert (found[0].code, found[0].span.line) == ("robot-unknown-group", line)
    assert "did you mean 'right_arm'" in found[0].message
    assert {d.code for d in found} == {"robot-unknown-group"}
    assert all("'both_arms'" in d.message for d in found)
    srdf, line = _srdf_with('<group name="right_arm"/>', '<group name="both_arms"/>')
    (d,) = _load(tmp_path, srdf=srdf).diagnostics
    assert d.code == "robot-srdf" and "both_arms -> both_arms" in d.message


def test_state_with_a_wrong_joint(tmp_path: Path) -> None:
    srdf, line = _srdf_with('<joint name="yumi_joint_6_l" value="1.413717"/>',
                            '<joint name="yumi_joint_6_r" value="1.413717"/>')
    diagnostics = _load(tmp_path, srdf=srdf).diagnostics
    found = {(d.code, d.severity, d.span.line) for d in diagnostics}
    # a joint of another group: skipped, as MoveIt skips it; then 6_l is unset: an error
    assert ("robot-state-other-joint", Severity.WARNING, line) in found
    (unset,) = [d for d in diagnostics if d.severity is Severity.ERROR]
    assert unset.code == "robot-state-joint" and "leaves yumi_joint_6_l unset" in unset.message


def test_state_just_outside_limits_is_clamped_as_moveit_clamps_it(tmp_path: Path) -> None:
    """Within 0.05 of a limit (MoveIt's start_state_max_bounds_error) a state value is clamped
    with a warning; the loaded state holds the limit."""
    srdf, line = _srdf_with('<joint name="gripper_l_joint" value="0.025"/>',
                            '<joint name="gripper_l_joint" value="0.04"/>')
    (d,) = _warnings(tmp_path, srdf)
    assert (d.code, d.span.line) == ("robot-state-clamped", line)
    assert "0.04" in d.message and "clamped to 0.025" in d.message
    u, s = tmp_path / "robot.urdf", tmp_path / "robot.srdf"
    states = load_robot_files(u, s).groups["left_gripper"].states
    assert 0.025 in [v["gripper_l_joint"] for v in states.values()]


def test_state_outside_limits_and_unknown_group(tmp_path: Path) -> None:
    srdf, line = _srdf_with('<joint name="gripper_l_joint" value="0.025"/>',
                            '<joint name="gripper_l_joint" value="0.5"/>')
    (d,) = _load(tmp_path, srdf=srdf).diagnostics
    assert (d.code, d.span.line) == ("robot-state-limits", line) and "0.5" in d.message
    srdf, line = _srdf_with('<group_state name="open" group="left_gripper">',
                            '<group_state name="open" group="left_griper">')
    (d,) = _warnings(tmp_path, srdf)
    assert (d.code, d.span.line) == ("robot-unknown-group", line)


def test_missing_limits(tmp_path: Path) -> None:
    text = YUMI_URDF.read_text()
    old = '<limit lower="0" upper="0.025" effort="20" velocity="2"/>'
    line = _line_of(text, old)
    urdf = text.replace(old, '<limit effort="20" upper="0.025"/>', 1)
    (d,) = _load(tmp_path, urdf=urdf).diagnostics
    assert (d.code, d.span.line) == ("robot-missing-limits", line)
    assert "lower, velocity" in d.message
    joint_line = _line_of(text, '<joint name="yumi_joint_2_l"')
    no_limit = text.replace(
        '<limit lower="-2.50455" upper="0.75922" effort="300" velocity="3.1416"/>', "", 1)
    diagnostics = _load(tmp_path, urdf=no_limit).diagnostics
    assert [(d.code, d.span.line) for d in diagnostics] == [("robot-missing-limits", joint_line)]


def test_urdf_structure_errors(tmp_path: Path) -> None:
    text = YUMI_URDF.read_text()
    old = '<child link="yumi_link_4_l"/>'
    (d,) = _load(tmp_path, urdf=text.replace(old, '<child link="yumi_link_44_l"/>', 1)).diagnostics
    assert (d.code, d.span.line) == ("robot-urdf", _line_of(text, old))
    old = '<origin xyz="0.03 0 0.1" rpy="1.5708 0 0"/>'
    (d,) = _load(tmp_path, urdf=text.replace(old, '<origin xyz="0.03 zero 0.1"/>', 1)).diagnostics
    assert (d.code, d.span.line) == ("robot-urdf", _line_of(text, old)) and "xyz" in d.message
    two_roots = '<robot name="r"><link name="a"/><link name="b"/></robot>'
    (d,) = _load(tmp_path, urdf=two_roots).diagnostics
    assert d.code == "robot-urdf" and "exactly one root link" in d.message


@pytest.mark.parametrize("lower", ["", "low", "nan", "2"])
def test_bad_lower_limit_is_a_diagnostic(tmp_path: Path, lower: str) -> None:
    text = YUMI_URDF.read_text()
    old = '<limit lower="0" upper="0.025" effort="20" velocity="2"/>'
    urdf = text.replace(old, f'<limit lower="{lower}" upper="0.025" effort="20" velocity="2"/>', 1)
    (d,) = _load(tmp_path, urdf=urdf).diagnostics
    assert (d.code, d.span.line) == ("robot-urdf", _line_of(text, old))
    assert "lower" in d.message


def test_unknown_default_start_state() -> None:
    with pytest.raises(RobotLoadError) as info:
        load_robot_files(YUMI_URDF, YUMI_SRDF, default_start_state="raedy")
    (d,) = info.value.diagnostics
    assert d.code == "robot-unknown-state" and "did you mean 'ready'" in d.message
    assert d.span.file == str(YUMI_SRDF)
