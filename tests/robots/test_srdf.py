"""The SRDF reader: every element, with its source line."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.ast_spec.source import Severity
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.srdf import read_srdf

SRDF = """<?xml version="1.0"?>
<robot name="toy">
  <virtual_joint name="world_joint" type="fixed" parent_frame="world" child_link="base"/>
  <group name="arm">
    <chain base_link="base" tip_link="tool"/>
  </group>
  <group name="hand">
    <joint name="finger"/>
    <link name="finger_link"/>
  </group>
  <group name="all">
    <group name="arm"/>
    <group name="hand"/>
  </group>
  <group_state name="up" group="arm">
    <joint name="j1" value="0.5"/>
    <joint name="j2" value="-1e-1"/>
  </group_state>
  <end_effector name="gripper" parent_link="tool" group="hand" parent_group="arm"/>
  <end_effector name="loose" parent_link="tool" group="hand"/>
  <disable_collisions link1="base" link2="l1" reason="Adjacent"/>
  <passive_joint name="caster"/>
  <unknown_element what="ignored"/>
</robot>
"""


@pytest.fixture()
def srdf_file(tmp_path: Path) -> Path:
    path = tmp_path / "toy.srdf"
    path.write_text(SRDF)
    return path


def test_groups_with_every_kind_of_member(srdf_file: Path) -> None:
    doc = read_srdf(srdf_file)
    assert doc.name == "toy"
    assert [g.name for g in doc.groups] == ["arm", "hand", "all"]
    arm, hand, everything = doc.groups
    assert [(b.name, t.name) for b, t in arm.chains] == [("base", "tool")]
    assert [j.name for j in hand.joints] == ["finger"]
    assert [k.name for k in hand.links] == ["finger_link"]
    assert [s.name for s in everything.subgroups] == ["arm", "hand"]
    assert arm.where.line == 4 and hand.joints[0].where.line == 8


def test_states_effectors_collisions_virtual_and_passive(srdf_file: Path) -> None:
    doc = read_srdf(srdf_file)
    (state,) = doc.group_states
    assert (state.name, state.group) == ("up", "arm")
    assert [(v.joint, v.value) for v in state.values] == [("j1", 0.5), ("j2", -0.1)]
    assert state.values[1].where.line == 17
    first, second = doc.end_effectors
    assert (first.name, first.parent_link, first.group, first.parent_group) == (
        "gripper", "tool", "hand", "arm")
    assert second.parent_group is None
    (pair,) = doc.disabled_collisions
    assert (pair.link1, pair.link2, pair.reason, pair.where.line) == ("base", "l1", "Adjacent", 21)
    (virtual,) = doc.virtual_joints
    assert (virtual.name, virtual.type, virtual.parent_frame, virtual.child_link) == (
        "world_joint", "fixed", "world", "base")
    assert [p.name for p in doc.passive_joints] == ["caster"]


@pytest.mark.parametrize(
    ("broken", "line", "needle"),
    [
        ('<group name="">', 4, "<group> has no 'name' attribute"),
        ('<chain base_link="base"/>', 5, "<chain> in group 'arm' has no 'tip_link' attribute"),
        ('<group_state name="up" group="">', 15, "<group_state> has no 'group' attribute"),
    ],
)
def test_an_element_without_an_attribute_it_needs_is_skipped(
    tmp_path: Path, broken: str, line: int, needle: str
) -> None:
    original = {
        4: '<group name="arm">',
        5: '<chain base_link="base" tip_link="tool"/>',
        15: '<group_state name="up" group="arm">',
    }[line]
    path = tmp_path / "bad.srdf"
    path.write_text(SRDF.replace(original, broken, 1))
    doc = read_srdf(path)
    (d,) = doc.warnings
    assert (d.span.file, d.span.line, d.code) == (str(path), line, "robot-missing-attribute")
    assert d.severity is Severity.WARNING and needle in d.message and "skipped" in d.message
    kept = {4: [g.name for g in doc.groups], 5: [len(g.chains) for g in doc.groups],
            15: [s.name for s in doc.group_states]}[line]
    assert kept == {4: ["hand", "all"], 5: [0, 0, 0], 15: []}[line]


def test_a_value_that_is_no_number_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "bad.srdf"
    path.write_text(SRDF.replace('<joint name="j1" value="0.5"/>',
                                 '<joint name="j1" value="zero"/>', 1))
    with pytest.raises(RobotLoadError) as info:
        read_srdf(path)
    (d,) = info.value.diagnostics
    assert (d.span.file, d.span.line, d.code) == (str(path), 16, "robot-srdf")
    assert "not a finite number" in d.message


def test_duplicate_group_and_wrong_root(tmp_path: Path) -> None:
    path = tmp_path / "dup.srdf"
    path.write_text('<robot name="r">\n<group name="a"/>\n<group name="a"/>\n</robot>\n')
    with pytest.raises(RobotLoadError) as info:
        read_srdf(path)
    (d,) = info.value.diagnostics
    assert d.span.line == 3 and "duplicate group 'a'" in d.message and "line 2" in d.message
    path.write_text("<robots/>")
    with pytest.raises(RobotLoadError) as info:
        read_srdf(path)
    assert info.value.diagnostics[0].code == "robot-srdf"
