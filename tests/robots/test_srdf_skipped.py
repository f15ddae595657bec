"""SRDF elements that name what the robot lacks are skipped, as MoveIt's srdfdom skips them:
one warning each (file, line, code), and the robot loads with what remains. One small
hand-written robot; one test per kind of warning; then what a program and `rdsl check`
see of a skipped group."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.api import check_source
from rdsl.ast_spec.source import Severity
from rdsl.cli import main
from rdsl.ir.errorcodes import codes
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import load_robot_files
from rdsl.robots.model import RobotModel

LIMIT = '<limit lower="-2" upper="2" effort="1" velocity="1"/>'
URDF = f"""<?xml version="1.0"?>
<robot name="toy">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="head"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>{LIMIT}</joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>{LIMIT}</joint>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="pan" type="revolute"><parent link="base"/><child link="head"/>{LIMIT}</joint>
</robot>
"""
SRDF = """<?xml version="1.0"?>
<robot name="toy">
  <group name="arm"><chain base_link="base" tip_link="tool"/></group>
  <group name="head"><joint name="pan"/></group>
  <group name="all"><group name="arm"/><group name="head"/></group>
  <group_state name="home" group="arm"><joint name="j1" value="0"/><joint name="j2" value="0"/>
  </group_state>
  <group_state name="home" group="head"><joint name="pan" value="0"/></group_state>
  <end_effector name="tip" parent_link="tool" group="head" parent_group="arm"/>
  <disable_collisions link1="base" link2="l1" reason="Adjacent"/>
</robot>
"""


def write(folder: Path, srdf: str = SRDF, urdf: str = URDF) -> tuple[Path, Path]:
    u, s = folder / "toy.urdf", folder / "toy.srdf"
    u.write_text(urdf)
    s.write_text(srdf)
    return u, s


def loaded(folder: Path, old: str, new: str, urdf: str = URDF) -> tuple[RobotModel, int]:
    """The toy robot with `old` in its SRDF replaced by `new`, and the line of `new`."""
    assert old in SRDF
    srdf = SRDF.replace(old, new, 1)
    line = next(i for i, text in enumerate(srdf.splitlines(), 1) if new.strip() in text)
    model = load_robot_files(*write(folder, srdf, urdf))
    for d in model.warnings:
        assert d.severity is Severity.WARNING and d.code in codes("robot")
        assert d.span.file in (str(folder / "toy.srdf"), str(folder / "toy.urdf"))
    return model, line


def test_the_toy_robot_loads_without_warnings(tmp_path: Path) -> None:
    model = load_robot_files(*write(tmp_path))
    assert model.warnings == ()
    assert model.groups["all"].joints == ("j1", "j2", "pan")


def test_a_group_joint_the_urdf_lacks_is_left_out_of_the_group(tmp_path: Path) -> None:
    model, line = loaded(tmp_path, '<joint name="pan"/></group>',
                         '<joint name="pna"/><joint name="pan"/></group>')
    (d,) = model.warnings
    assert (d.code, d.span.line) == ("robot-unknown-joint", line)
    assert d.message == ("group 'head' names joint 'pna', which the URDF does not have; did "
                         "you mean 'pan'?; it is skipped, as MoveIt skips it")
    assert model.groups["head"].joints == ("pan",)


def test_a_chain_end_the_urdf_lacks_skips_the_chain(tmp_path: Path) -> None:
    model, line = loaded(tmp_path, 'tip_link="tool"', 'tip_link="tool0"')
    d, state = model.warnings
    assert (d.code, d.span.line) == ("robot-unknown-link", line)
    assert "the chain of group 'arm' names link 'tool0'" in d.message
    # the arm is now empty: the values its state gives are skipped, in one warning
    assert state.code == "robot-state-other-joint" and "sets j1, j2, which are" in state.message
    assert model.groups["arm"].joints == () and not model.groups["arm"].can_move


def test_a_chain_whose_tip_is_not_below_its_base_is_skipped(tmp_path: Path) -> None:
    model, line = loaded(tmp_path, '<chain base_link="base" tip_link="tool"/>',
                         '<chain base_link="head" tip_link="tool"/><joint name="j1"/>')
    d, state = model.warnings
    assert (d.code, d.span.line) == ("robot-not-a-chain", line)
    assert "chain tip 'tool' is not below base 'head'" in d.message
    assert "common ancestor" in d.message  # what MoveIt would do instead
    assert model.groups["arm"].joints == ("j1",)
    assert state.code == "robot-state-other-joint"
    assert "sets j2, which is no actuated joint" in state.message


def test_a_group_of_an_undeclared_group_is_skipped_with_what_names_it(tmp_path: Path) -> None:
    srdf = SRDF.replace('<group name="head"/></group>', '<group name="haed"/></group>').replace(
        "</robot>", '  <group name="outer"><group name="all"/></group>\n'
        '  <group_state name="up" group="all"><joint name="j1" value="0"/></group_state>\n'
        "</robot>")
    model = load_robot_files(*write(tmp_path, srdf))
    found = [(d.span.line, d.code, d.message) for d in model.warnings]
    assert found == [
        (5, "robot-unknown-group", "group 'all' contains group 'haed', which the SRDF does "
         "not declare; did you mean 'head'?; it is skipped, as MoveIt skips it"),
        (11, "robot-unknown-group", "group 'outer' contains group 'all', which is skipped "
         "(line 5); it is skipped, as MoveIt skips it"),
        (12, "robot-unknown-group", "group_state 'up' is for group 'all', which is skipped "
         "(line 5); it is skipped, as MoveIt skips it"),
    ]
    assert set(model.groups) == {"arm", "head"}


def test_a_state_of_an_undeclared_group_and_an_unknown_state_joint(tmp_path: Path) -> None:
    model, line = loaded(tmp_path, '<group_state name="home" group="head">',
                         '<group_state name="home" group="hed">')
    (d,) = model.warnings
    assert (d.code, d.span.line) == ("robot-unknown-group", line)
    assert "home" not in model.groups["head"].states
    model, line = loaded(tmp_path, '<joint name="pan" value="0"/>',
                         '<joint name="pan" value="0"/><joint name="root_joint" value="0"/>')
    (d,) = model.warnings
    assert (d.code, d.span.line) == ("robot-unknown-joint", line)
    assert "pinocchio" in d.message  # the hint for SRDFs written for pinocchio
    assert model.groups["head"].states["home"] == {"pan": 0.0}


def test_a_state_value_for_a_joint_of_another_group_is_skipped(tmp_path: Path) -> None:
    model, line = loaded(tmp_path, '<joint name="pan" value="0"/>',
                         '<joint name="pan" value="0"/><joint name="j1" value="1"/>')
    (d,) = model.warnings
    assert (d.code, d.span.line) == ("robot-state-other-joint", line)
    assert d.message == ("group_state 'home' of 'head' sets j1, which is no actuated joint of "
                         "that group (its joints: pan); the value is skipped, as MoveIt "
                         "skips it")
    assert model.groups["head"].states["home"] == {"pan": 0.0}


@pytest.mark.parametrize(("old", "new", "needle"), [
    ('parent_link="tool"', 'parent_link="toll"', "names link 'toll'"),
    ('group="head" parent_group', 'group="hand" parent_group', "names group 'hand'"),
    ('parent_group="arm"', 'parent_group="amr"', "names group 'amr'"),
])
def test_an_end_effector_naming_what_the_robot_lacks_is_skipped(
        tmp_path: Path, old: str, new: str, needle: str) -> None:
    model, line = loaded(tmp_path, old, new)
    (d,) = model.warnings
    assert d.span.line == line and needle in d.message
    assert d.code == ("robot-unknown-link" if "link" in needle else "robot-unknown-group")
    assert model.end_effectors == ()
    assert model.groups["arm"].tcp_link == "tool"  # the chain's tip, as without an effector


def test_a_collision_pair_passive_or_virtual_joint_the_urdf_lacks_is_skipped(
        tmp_path: Path) -> None:
    model, line = loaded(
        tmp_path, '<disable_collisions link1="base" link2="l1" reason="Adjacent"/>',
        '<disable_collisions link1="base" link2="l7"/><passive_joint name="caster"/>'
        '<virtual_joint name="world" type="fixed" parent_frame="odom" child_link="bse"/>')
    assert [(d.span.line, d.code) for d in model.warnings] == [
        (line, "robot-unknown-link"), (line, "robot-unknown-joint"),
        (line, "robot-unknown-link")]
    assert model.disabled_collisions == frozenset()
    assert model.passive_joints == frozenset() and model.virtual_joints == ()


def test_an_element_without_an_attribute_it_needs_is_skipped(tmp_path: Path) -> None:
    model, line = loaded(tmp_path, '<group_state name="home" group="head">',
                         '<group_state name="home">')
    (d,) = model.warnings
    assert (d.code, d.span.line) == ("robot-missing-attribute", line)
    assert "<group_state> has no 'group' attribute" in d.message


def test_an_srdf_without_groups_loads_as_a_robot_without_components(tmp_path: Path) -> None:
    srdf = '<robot name="toy">\n  <disable_collisions link1="base" link2="l1"/>\n</robot>\n'
    model = load_robot_files(*write(tmp_path, srdf))
    (d,) = model.warnings
    assert (d.code, d.span.line) == ("robot-no-groups", 1)
    assert model.groups == {} and model.default_start_state == ""
    found = check_source("arm.moveTo(<0, 0>)\n", model, "p.rdsl").diagnostics
    assert [(d.span.line, d.code) for d in found] == [(1, "unknown-component")]


def test_urdf_mimics_of_unknown_joints_and_limits_without_bounds(tmp_path: Path) -> None:
    urdf = URDF.replace(
        '<child link="head"/>' + LIMIT,
        '<child link="head"/><limit effort="1" velocity="1"/><mimic joint="tilt"/>')
    model, _ = loaded(tmp_path, "<group", "<group", urdf=urdf)
    assert [d.code for d in model.warnings] == ["robot-default-limits", "robot-unknown-mimic"]
    pan = model.joints["pan"]
    assert (pan.lower, pan.upper, pan.mimic) == (0.0, 0.0, None)  # urdfdom's and MoveIt's
    assert model.groups["head"].joints == ("pan",)


def test_what_remains_must_still_be_consistent(tmp_path: Path) -> None:
    """A skipped element never hides an error in what is kept: a state outside the limits."""
    srdf = SRDF.replace('<joint name="pan" value="0"/>',
                        '<joint name="pan" value="3"/><joint name="pna" value="0"/>')
    with pytest.raises(RobotLoadError) as info:
        load_robot_files(*write(tmp_path, srdf))
    found = {(d.code, d.severity) for d in info.value.diagnostics}
    assert found == {("robot-state-limits", Severity.ERROR),
                     ("robot-unknown-joint", Severity.WARNING)}


# --- what a program sees ------------------------------------------------------------------

SKIPPED_HEAD = ('<group name="head"><joint name="pan"/></group>',
                '<group name="head"><group name="neck"/></group>')


def test_a_program_naming_a_skipped_group_gets_unknown_component(tmp_path: Path) -> None:
    model, _ = loaded(tmp_path, *SKIPPED_HEAD)
    assert "head" not in model.groups
    found = check_source("arm.home()\nhead.moveTo(<0>)\n", model, "p.rdsl").diagnostics
    assert [(d.span.line, d.code) for d in found] == [(2, "unknown-component")]
    assert found[0].message == ("unknown component 'head': its SRDF group was skipped while "
                                "loading the robot")
    assert found[0].notes[0] == (f"{tmp_path / 'toy.srdf'}:4: group 'head' contains group "
                                 "'neck', which the SRDF does not declare")


def test_rdsl_check_prints_the_warnings_and_checks_the_program(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    srdf = SRDF.replace(*SKIPPED_HEAD)
    urdf, srdf_path = write(tmp_path, srdf)
    source = tmp_path / "p.rdsl"
    source.write_text("arm.home()\n")
    args = ["check", str(source), "--urdf", str(urdf), "--srdf", str(srdf_path)]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert (f"{srdf_path}:4:22: warning: group 'head' contains group 'neck', which the SRDF "
            "does not declare") in err
    assert '<group name="head"><group name="neck"/></group>' in err  # the source line
    source.write_text("arm.home()\nhead.moveTo(<0>)\n")
    assert main(args) == 1  # the program is still checked
    err = capsys.readouterr().err
    assert "warning: group 'head' contains group 'neck'" in err
    assert f"{source}:2:1: error:" in err and "[unknown-component]" in err
    assert err.index("warning: group 'head'") < err.index("error: unknown component")
    assert main([*args, "--format", "json"]) == 1
    out = capsys.readouterr().out
    assert '"robot-unknown-group"' in out and '"unknown-component"' in out


def test_rdsl_run_prints_the_warnings_and_runs(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf, srdf_path = write(tmp_path, SRDF.replace(*SKIPPED_HEAD))
    source = tmp_path / "p.rdsl"
    source.write_text("arm.home()\narm.moveTo(<10, 20>)\n")
    trace = tmp_path / "t.json"
    assert main(["run", str(source), "--backend", "trace", "--urdf", str(urdf),
                 "--srdf", str(srdf_path), "--trace", str(trace)]) == 0
    err = capsys.readouterr().err
    assert f"{srdf_path}:4:22: warning: group 'head' contains group 'neck'" in err
    assert '"component": "arm"' in trace.read_text()
