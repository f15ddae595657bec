"""Write `yumi.urdf` from the published YuMi kinematics (kth-ros-pkg/yumi, BSD-2-Clause).

Run `python robots/yumi/make_urdf.py` to regenerate: it writes `yumi.urdf`, then recomputes
the `disable_collisions` of `yumi.srdf` from the new shapes
(`python -m rdsl.robots.collision_matrix yumi.urdf yumi.srdf`, 5,000 samples, seed 0), so
the two files stay consistent; tests check that both checked-in files equal a fresh
generation. `python robots/yumi/make_urdf.py OUT.urdf` writes only that URDF.

Kinematics (joint origins, axes, limits) are the published figures; shapes and inertias are
this project's simple approximations: a cylinder per arm link from its joint to the next
joint, boxes for body, gripper and fingers, solid-body inertias about the shape's centre, so
that PyBullet can simulate it.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

PI = math.pi
Vec = tuple[float, float, float]

# (joint, xyz, rpy, lower, upper, velocity) per arm, in physical order 1 2 7 3 4 5 6.
_ARM: list[tuple[str, Vec, Vec, float, float, float]] = [
    ("1", (0.05355, -0.0725, 0.41492), (-0.9795, -0.5682, -2.3155), -2.94088, 2.94088, 3.1416),
    ("2", (0.03, 0.0, 0.1), (1.5708, 0.0, 0.0), -2.50455, 0.75922, 3.1416),
    ("7", (-0.03, 0.17283, 0.0), (-1.5708, 0.0, 0.0), -2.94088, 2.94088, 3.1416),
    ("3", (-0.04188, 0.0, 0.07873), (1.5708, -1.5708, 0.0), -2.15548, 1.39626, 3.1416),
    ("4", (0.0405, 0.16461, 0.0), (-1.5708, 0.0, 0.0), -5.06145, 5.06145, 6.9813),
    ("5", (-0.027, 0.0, 0.10039), (1.5708, 0.0, 0.0), -1.53589, 2.40855, 6.9813),
    ("6", (0.027, 0.029, 0.0), (-1.5708, 0.0, 0.0), -3.99680, 3.99680, 6.9813),
]
_LEFT_JOINT_1: tuple[Vec, Vec] = ((0.05355, 0.0725, 0.41492), (0.9781, -0.5716, 2.3180))
_FLANGE: Vec = (0.0, 0.0, 0.007)  # link_7 -> gripper base, rpy 0 0 pi
_FINGER_Z = 0.0837
_FINGER_LENGTH = 0.05
TCP_Z = 0.13
"""The TCP, between the finger tips: this far along the gripper base's z axis."""
_RADII = (0.045, 0.04, 0.035, 0.035, 0.03, 0.03, 0.03)
_MASSES = (2.0, 1.8, 1.5, 1.2, 1.0, 0.6, 0.3)


def _f(x: float) -> str:
    text = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _v(v: Vec) -> str:
    return " ".join(_f(x) for x in v)


def _box_inertial(mass: float, size: Vec, xyz: Vec, rpy: Vec = (0.0, 0.0, 0.0)) -> str:
    a, b, c = size
    i = (mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12)
    return _inertial(mass, i, xyz, rpy)


def _inertial(mass: float, i: Vec, xyz: Vec, rpy: Vec) -> str:
    return (
        f'    <inertial>\n      <origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>\n'
        f'      <mass value="{_f(mass)}"/>\n'
        f'      <inertia ixx="{i[0]:.3e}" ixy="0" ixz="0" iyy="{i[1]:.3e}" iyz="0" '
        f'izz="{i[2]:.3e}"/>\n    </inertial>\n'
    )


def _shape(geometry: str, xyz: Vec, rpy: Vec, material: str) -> str:
    origin = f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'
    return (
        f"    <visual>\n      {origin}\n      <geometry>{geometry}</geometry>\n"
        f'      <material name="{material}"/>\n    </visual>\n'
        f"    <collision>\n      {origin}\n      <geometry>{geometry}</geometry>\n"
        f"    </collision>\n"
    )


def _box_link(name: str, size: Vec, xyz: Vec, mass: float, material: str) -> str:
    geometry = f'<box size="{_v(size)}"/>'
    return (
        f'  <link name="{name}">\n{_box_inertial(mass, size, xyz)}'
        f"{_shape(geometry, xyz, (0.0, 0.0, 0.0), material)}  </link>\n"
    )


def _cylinder_link(name: str, to: Vec, radius: float, mass: float, material: str) -> str:
    """A link shaped as a cylinder from its origin to `to` (the next joint's origin)."""
    length = max(math.sqrt(sum(c * c for c in to)), 0.01)
    pitch = math.atan2(math.hypot(to[0], to[1]), to[2])
    yaw = math.atan2(to[1], to[0])
    rpy = (0.0, pitch, yaw)
    centre = (to[0] / 2, to[1] / 2, to[2] / 2)
    across = mass * (3 * radius * radius + length * length) / 12
    inertia = (across, across, mass * radius * radius / 2)
    geometry = f'<cylinder radius="{_f(radius)}" length="{_f(length)}"/>'
    return (
        f'  <link name="{name}">\n{_inertial(mass, inertia, centre, rpy)}'
        f"{_shape(geometry, centre, rpy, material)}  </link>\n"
    )


def _joint(name: str, kind: str, parent: str, child: str, xyz: Vec, rpy: Vec, extra: str) -> str:
    return (
        f'  <joint name="{name}" type="{kind}">\n'
        f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>\n{extra}  </joint>\n'
    )


def _arm(side: str) -> str:
    """Links and joints of one arm (`side` is "l" or "r"), gripper and TCP included."""
    out: list[str] = []
    parent = "yumi_body"
    for k, (number, xyz, rpy, lower, upper, velocity) in enumerate(_ARM):
        if number == "1" and side == "l":
            xyz, rpy = _LEFT_JOINT_1
        link = f"yumi_link_{k + 1}_{side}"
        limit = (
            '    <axis xyz="0 0 1"/>\n'
            f'    <limit lower="{_f(lower)}" upper="{_f(upper)}" effort="300" '
            f'velocity="{_f(velocity)}"/>\n    <dynamics damping="0.5"/>\n'
        )
        out.append(_joint(f"yumi_joint_{number}_{side}", "revolute", parent, link, xyz, rpy, limit))
        to = _ARM[k + 1][1] if k + 1 < len(_ARM) else _FLANGE
        out.append(_cylinder_link(link, to, _RADII[k], _MASSES[k], "yumi_grey"))
        parent = link
    base = f"gripper_{side}_base"
    out.append(_joint(f"yumi_link_7_{side}_joint", "fixed", parent, base, _FLANGE, (0, 0, PI), ""))
    out.append(_box_link(base, (0.05, 0.06, 0.07), (0.0, 0.0, 0.035), 0.23, "yumi_dark"))
    finger = (
        '    <axis xyz="-1 0 0"/>\n'
        '    <limit lower="0" upper="0.025" effort="20" velocity="2"/>\n'
    )
    size = (0.01, 0.012, _FINGER_LENGTH)
    centre = (-0.005, 0.0, _FINGER_LENGTH / 2)
    for suffix, y, yaw, mimic in (("r", -0.0065, 0.0, ""), ("l", 0.0065, PI, "_m")):
        name = f"gripper_{side}_finger_{suffix}"
        extra = finger + (f'    <mimic joint="gripper_{side}_joint"/>\n' if mimic else "")
        out.append(_joint(f"gripper_{side}_joint{mimic}", "prismatic", base, name,
                          (0.0, y, _FINGER_Z), (0.0, 0.0, yaw), extra))
        out.append(_box_link(name, size, centre, 0.01, "yumi_dark"))
    tcp = f"yumi_tcp_{side}"
    out.append(_joint(f"yumi_tcp_{side}_joint", "fixed", base, tcp, (0.0, 0.0, TCP_Z),
                      (0.0, 0.0, 0.0), ""))
    out.append(
        f'  <link name="{tcp}">\n'
        f"{_inertial(0.001, (1e-7, 1e-7, 1e-7), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))}  </link>\n"
    )
    return "".join(out)


def urdf_text() -> str:
    """The complete URDF, deterministic."""
    body = (
        '  <link name="yumi_body">\n'
        # The base plate stays behind x = 0.04 m and below z = 0.08 m: in `home` the
        # fingers (opened) come down to about x = 0.05 m, z = 0.09 m in front of it.
        + _box_inertial(15.0, (0.26, 0.40, 0.08), (-0.09, 0.0, 0.04))
        + _shape('<box size="0.26 0.4 0.08"/>', (-0.09, 0.0, 0.04), (0, 0, 0), "yumi_grey")
        + _shape('<box size="0.14 0.12 0.3"/>', (-0.06, 0.0, 0.25), (0, 0, 0), "yumi_grey")
        + "  </link>\n"
    )
    return (
        '<?xml version="1.0"?>\n'
        "<!-- ABB YuMi (IRB 14000), written for rdsl by robots/yumi/make_urdf.py from the\n"
        "     published kinematics (kth-ros-pkg/yumi, BSD-2-Clause). Simple shapes. -->\n"
        '<robot name="yumi">\n'
        '  <material name="yumi_grey"><color rgba="0.82 0.82 0.84 1"/></material>\n'
        '  <material name="yumi_dark"><color rgba="0.25 0.25 0.28 1"/></material>\n'
        + body + _arm("l") + _arm("r") + "</robot>\n"
    )


def main(argv: list[str]) -> int:
    """`python make_urdf.py [OUT.urdf]`: write the URDF to OUT.urdf, or, without an argument,
    regenerate the checked-in yumi.urdf and the disabled collision pairs of yumi.srdf."""
    parser = argparse.ArgumentParser(prog="make_urdf.py", description=main.__doc__)
    parser.add_argument("output", nargs="?", type=Path,
                        help="where to write the URDF (default: the checked-in yumi.urdf, "
                        "and then yumi.srdf's disable_collisions are recomputed)")
    args = parser.parse_args(argv[1:])
    if args.output is not None:
        args.output.write_text(urdf_text(), encoding="utf-8")
        return 0
    urdf = Path(__file__).with_name("yumi.urdf")
    urdf.write_text(urdf_text(), encoding="utf-8")
    from rdsl.robots.collision_matrix import main as collision_matrix

    return collision_matrix([str(urdf), str(urdf.with_name("yumi.srdf"))])


if __name__ == "__main__":
    sys.exit(main(sys.argv))
