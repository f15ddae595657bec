"""The joint order as documented is the robots' own: docs/robots.md lists every component's
JVector order and limits, robots/yumi/README.md maps ABB's axis numbers onto it, and its
example values are what they say."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import Joint, RobotModel

ROOT = Path(__file__).resolve().parents[2]


def limits(joint: Joint) -> str:
    if joint.type == "prismatic":
        return f"[{joint.lower:g}, {joint.upper:g}] m"
    if math.isinf(joint.lower):
        return "unbounded"
    low, high = (round(math.degrees(x), 2) for x in (joint.lower, joint.upper))
    return f"[{low:g}, {high:g}]°"


def component_table(model: RobotModel) -> str:
    """The table docs/robots.md shows for a robot."""
    rows = ["| component | values | joints in JVector order, with limits | "
            "`moveTo(CVector)` places |", "|---|---|---|---|"]
    for group in model.groups.values():
        joints = ", ".join(f"`{j}` {limits(model.joints[j])}" for j in group.joints)
        tcp = f"`{group.tcp_link}`" if group.is_chain and group.tcp_link else "—"
        rows.append(f"| `{group.name}` | {len(group.joints)} | {joints} | {tcp} |")
    return "\n".join(rows)


def test_docs_list_every_components_joint_order(yumi: RobotModel, panda: RobotModel) -> None:
    text = (ROOT / "docs" / "robots.md").read_text(encoding="utf-8")
    for model in (yumi, panda):
        assert component_table(model) in text, model.name
    assert "(docs/robots.md)" in (ROOT / "README.md").read_text(encoding="utf-8")


def test_the_yumi_readme_maps_abb_axes_onto_the_jvector_order(yumi: RobotModel) -> None:
    text = (ROOT / "robots" / "yumi" / "README.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| (\d) \| `(\w+)` / `(\w+)` \| (\d) \| \[([-\d.]+), ([-\d.]+)\] \|$",
                      text, re.M)
    assert len(rows) == 7
    for position, left, right, axis, low, high in rows:
        k = int(position) - 1
        assert (left, right) == (yumi.groups["left_arm"].joints[k],
                                 yumi.groups["right_arm"].joints[k])
        assert left == f"yumi_joint_{axis}_l"  # the URDF names its joints by ABB's axis
        joint = yumi.joints[left]
        assert (float(low), float(high)) == (round(math.degrees(joint.lower), 2),
                                             round(math.degrees(joint.upper), 2))
    assert [int(row[3]) for row in rows] == [1, 2, 7, 3, 4, 5, 6]


def test_the_readmes_examples_are_true(yumi: RobotModel, left_arm: ChainKinematics) -> None:
    home = yumi.groups["left_arm"].states["home"]
    np.testing.assert_allclose(np.radians([0, -130, 135, 30, 0, 40, 0]),
                               left_arm.joint_vector(home), atol=1e-6)
    np.testing.assert_allclose(left_arm.fk(np.radians([0, -130, 135, 30, 0, 40, 0]))[:3, 3],
                               [0.10, 0.15, 0.14], atol=0.005)
    abb_order = left_arm.fk(np.radians([0, -130, 30, 0, 40, 0, 135]))
    np.testing.assert_allclose(abb_order[:3, 3], [-0.03, 0.66, 0.66], atol=0.005)


ABB_ORDER = re.compile(r"<\s*0\s*,?\s+-130\s*,?\s+-?30\s*,?\s+0\s*,?\s+40\s*,?\s+0\s*,?\s+-?135")
"""The YuMi's home written in ABB's axis order (axis 7 last) as an rdsl JVector."""


def test_no_example_or_doc_writes_the_home_in_abbs_order() -> None:
    files = [*ROOT.glob("examples/*.rdsl"), *ROOT.glob("docs/*.md"), ROOT / "README.md",
             *ROOT.glob("rdsl/*.py"), *ROOT.glob("tests/**/*.py"), *ROOT.glob("tests/**/*.rdsl"),
             *ROOT.glob("bench/*.py")]
    assert len(files) > 100
    found = [str(f.relative_to(ROOT)) for f in files
             if f != Path(__file__) and ABB_ORDER.search(f.read_text(encoding="utf-8"))]
    assert found == []
    # the YuMi's README shows it once, as the example of what it is not
    readme = (ROOT / "robots" / "yumi" / "README.md").read_text(encoding="utf-8")
    assert len(ABB_ORDER.findall(readme)) == 1
