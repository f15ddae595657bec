"""The collision-matrix generator (`python -m rdsl.robots.collision_matrix`): the checked-in
SRDFs are its output, it is deterministic, it rewrites only `disable_collisions`, and the pairs
it leaves checked include every pair that can really meet."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from rdsl.robots.collision_matrix import (
    MARKER,
    DisabledPair,
    adjacent_pairs,
    compute_pairs,
    generated_srdf,
    main,
    rewrite_srdf,
)
from rdsl.robots.library import robot_files
from rdsl.robots.model import RobotModel
from rdsl.robots.urdf import read_urdf


@pytest.mark.parametrize("robot", ["yumi", "panda"])
def test_checked_in_srdf_is_the_generated_one(robot: str) -> None:
    urdf, srdf = robot_files(robot)
    assert generated_srdf(urdf, srdf) == srdf.read_text(encoding="utf-8")


def test_the_generator_is_deterministic_for_a_seed() -> None:
    urdf, _ = robot_files("yumi")
    first = compute_pairs(urdf, samples=150, seed=7)
    assert first == compute_pairs(urdf, samples=150, seed=7)
    # with MoveIt's default state (all joints 0) the two wrists are inside each other
    assert DisabledPair("gripper_l_base", "gripper_r_base", "Default") in first
    assert all(p.link1 < p.link2 for p in first) and first == sorted(first)


def test_links_that_can_meet_stay_checked(yumi: RobotModel, panda: RobotModel) -> None:
    disabled = yumi.disabled_collisions
    for a, b in [("gripper_l_base", "gripper_r_base"),  # MoveIt's all-zero state: "Default"
                 ("gripper_l_finger_l", "gripper_r_finger_l"),  # 6 mm apart, never touching
                 ("gripper_l_finger_r", "gripper_r_finger_r"),  # in 5,000 random states
                 ("gripper_l_finger_l", "yumi_body"), ("gripper_r_finger_r", "yumi_body"),
                 ("yumi_link_5_l", "yumi_link_5_r"), ("yumi_body", "yumi_link_4_l")]:
        assert frozenset((a, b)) not in disabled, (a, b)
    assert frozenset(("panda_hand", "panda_link6")) not in panda.disabled_collisions  # 2.8 cm apart


def test_reasons_follow_the_setup_assistant(panda: RobotModel) -> None:
    _, srdf = robot_files("panda")
    found = {(a, b): reason for a, b, reason in re.findall(
        r'link1="(\w+)" link2="(\w+)" reason="(\w+)"', srdf.read_text(encoding="utf-8"))}
    # joined through the shapeless panda_link8
    assert found[("panda_hand", "panda_link7")] == "Adjacent"
    # the closed fingers touch: the `close` state is a default state
    assert found[("panda_leftfinger", "panda_rightfinger")] == "Default"
    assert found[("panda_link5", "panda_link7")] == "User"  # kept, written by hand
    assert not any("panda_link8" in pair or "panda_grasptarget" in pair for pair in found)
    assert len(panda.disabled_collisions) == len(found)


def test_adjacency_goes_through_links_without_a_shape() -> None:
    urdf, _ = robot_files("panda")
    joints = read_urdf(urdf).joints.values()
    links = {j.child_link for j in joints} | {j.parent_link for j in joints}
    shaped = frozenset(links - {"panda_link8", "panda_grasptarget"})
    pairs = adjacent_pairs(joints, shaped)
    assert ("panda_hand", "panda_link7") in pairs
    assert ("panda_link6", "panda_link7") in pairs and ("panda_link5", "panda_link7") not in pairs
    assert all(a in shaped and b in shaped and a < b for a, b in pairs)


SRDF = """\
<?xml version="1.0"?>
<robot name="r">
  <!-- <disable_collisions link1="x" link2="y" reason="Never"/> in a comment stays -->
  <group name="g"><joint name="j"/></group>
  <disable_collisions link1="b" link2="a" reason="Adjacent"/>
  <group_state name="s" group="g"><joint name="j" value="0"/></group_state>
  <disable_collisions
      link1="c" link2="d" reason="Never"></disable_collisions>
</robot>
"""


def test_rewriting_replaces_only_the_disable_collisions() -> None:
    pairs = [DisabledPair("a", "b", "Adjacent"), DisabledPair("c", "e", "User")]
    out = rewrite_srdf(SRDF, pairs, "from r.urdf,\nnote -- here")
    assert out == """\
<?xml version="1.0"?>
<robot name="r">
  <!-- <disable_collisions link1="x" link2="y" reason="Never"/> in a comment stays -->
  <group name="g"><joint name="j"/></group>
  <!-- disable_collisions: computed by python -m rdsl.robots.collision_matrix from r.urdf,
       note - - here -->
  <disable_collisions link1="a" link2="b" reason="Adjacent"/>
  <disable_collisions link1="c" link2="e" reason="User"/>
  <group_state name="s" group="g"><joint name="j" value="0"/></group_state>
</robot>
"""
    assert rewrite_srdf(out, pairs, "from r.urdf,\nnote -- here") == out  # idempotent
    bare = rewrite_srdf('<robot name="r">\n  <group name="g"/>\n</robot>\n', pairs[:1], "n")
    assert bare == ('<robot name="r">\n  <group name="g"/>\n'
                    f"  {MARKER} n -->\n"
                    '  <disable_collisions link1="a" link2="b" reason="Adjacent"/>\n</robot>\n')


def _outside_block(text: str) -> str:
    """The text without its disable_collisions elements and the generator's comment."""
    text = re.sub(r"\s*<!-- disable_collisions: computed.*?-->", "", text, flags=re.S)
    return re.sub(r'\s*<disable_collisions [^>]*/>', "", text)


def test_the_command_keeps_user_pairs_recomputes_the_rest_and_checks(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf, srdf = robot_files("yumi")
    mine = tmp_path / "mine.srdf"
    original = srdf.read_text(encoding="utf-8").replace(
        "</robot>",
        '  <disable_collisions link1="gripper_l_base" link2="gripper_r_base" reason="Never"/>\n'
        '  <disable_collisions link1="yumi_link_2_r" link2="yumi_link_1_l" reason="User"/>\n'
        "</robot>")
    mine.write_text(original, encoding="utf-8")
    shutil.copy(urdf, tmp_path / "yumi.urdf")
    args = [str(tmp_path / "yumi.urdf"), str(mine), "--samples", "100", "--seed", "1"]
    assert main([*args, "--check"]) == 1
    assert mine.read_text(encoding="utf-8") == original  # --check writes nothing
    assert main(args) == 0
    text = mine.read_text(encoding="utf-8")
    assert '<disable_collisions link1="yumi_link_1_l" link2="yumi_link_2_r" reason="User"/>' \
        in text
    assert 'link1="gripper_l_base" link2="gripper_r_base"' not in text  # a stale "Never"
    assert 'link1="yumi_link_5_l" link2="yumi_link_7_l" reason="User"' in text
    assert _outside_block(text) == _outside_block(original)
    assert main([*args, "--check"]) == 0
    assert "100 random states, seed 1" in text
    capsys.readouterr()


def test_the_command_reports_bad_input_without_a_traceback(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf, _ = robot_files("yumi")
    assert main([str(urdf), str(tmp_path / "missing.srdf")]) == 2
    err = capsys.readouterr().err
    assert "missing.srdf" in err and "Traceback" not in err
    broken = tmp_path / "broken.srdf"
    broken.write_text('<robot name="yumi">\n  <group name="g">\n</robot>\n', encoding="utf-8")
    assert main([str(urdf), str(broken)]) == 2
    err = capsys.readouterr().err
    assert f"{broken}:" in err and "[robot-xml]" in err
    assert broken.read_text(encoding="utf-8").startswith('<robot name="yumi">\n  <group')
