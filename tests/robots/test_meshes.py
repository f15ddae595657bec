"""Mesh names of a URDF are found next to it (`package://` URIs as a ROS package is laid out
on disk), and PyBullet loads the files found or the run stops with a diagnostic."""

from __future__ import annotations

from pathlib import Path

import pybullet
import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.pybullet.simulator import PyBulletError, Simulation
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.ir import program as ir
from rdsl.robots.library import load_robot_files
from rdsl.robots.meshes import mesh_references, resolve_mesh, urdf_with_resolved_meshes

CUBE_OBJ = """v -0.05 -0.05 -0.05
v 0.05 -0.05 -0.05
v 0.05 0.05 -0.05
v -0.05 0.05 -0.05
v -0.05 -0.05 0.05
v 0.05 -0.05 0.05
v 0.05 0.05 0.05
v -0.05 0.05 0.05
f 1 2 3 4
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
"""


def urdf_with_mesh(uri: str) -> str:
    return f"""<?xml version="1.0"?>
<robot name="block">
  <link name="base"/>
  <link name="block">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0"
      iyz="0"/></inertial>
    <collision>
      <geometry><mesh filename="{uri}"/></geometry>
    </collision>
  </link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="block"/>
    <limit lower="0" upper="0.5" effort="10" velocity="1"/></joint>
</robot>
"""


SRDF = """<?xml version="1.0"?>
<robot name="block"><group name="slider"><joint name="slide"/></group>
  <group_state name="home" group="slider"><joint name="slide" value="0"/></group_state>
</robot>
"""


def package(tmp_path: Path, folder: str, name: str) -> Path:
    """A ROS-style package folder with a package.xml, a mesh and a URDF folder."""
    root = tmp_path / folder
    (root / "meshes").mkdir(parents=True)
    (root / "urdf").mkdir()
    (root / "package.xml").write_text(f"<package format='3'><name>{name}</name></package>")
    (root / "meshes" / "cube.obj").write_text(CUBE_OBJ)
    return root


def test_package_uris_are_found_by_folder_name_content_or_package_xml(tmp_path: Path) -> None:
    root = package(tmp_path, "src_checkout", "my_robot")  # folder named otherwise
    urdf_dir = root / "urdf"
    cube = (root / "meshes" / "cube.obj").resolve()
    assert resolve_mesh("package://my_robot/meshes/cube.obj", urdf_dir) == cube
    assert resolve_mesh("package://src_checkout/meshes/cube.obj", urdf_dir) == cube
    assert resolve_mesh("package://src_checkout/meshes/cube.obj", tmp_path) == cube  # inside
    assert resolve_mesh("package://other/meshes/cube.obj", urdf_dir) is None
    assert resolve_mesh("package://my_robot/meshes/none.obj", urdf_dir) is None
    assert resolve_mesh("../meshes/cube.obj", urdf_dir) == cube
    assert resolve_mesh(f"file://{cube}", tmp_path) == cube
    assert resolve_mesh(str(cube), tmp_path) == cube


def test_the_urdf_text_names_the_files_found(tmp_path: Path) -> None:
    root = package(tmp_path, "src_checkout", "my_robot")
    urdf = root / "urdf" / "block.urdf"
    urdf.write_text(urdf_with_mesh("package://my_robot/meshes/cube.obj"))
    resolved = urdf_with_resolved_meshes(urdf)
    assert resolved.needs_copy and resolved.missing == ()
    cube = (root / "meshes" / "cube.obj").resolve()
    assert f'filename="{cube}"' in resolved.text and "package://" not in resolved.text
    ((reference),) = mesh_references(urdf)
    assert (reference.line, reference.path) == (8, cube)


def test_pybullet_loads_a_mesh_found_by_package_xml(tmp_path: Path) -> None:
    # PyBullet alone looks for `my_robot/meshes/cube.obj` in the URDF's folder and up to five
    # parents, and would not find it in `src_checkout/`: the block would have no shape.
    root = package(tmp_path, "src_checkout", "my_robot")
    urdf, srdf = root / "urdf" / "block.urdf", root / "block.srdf"
    urdf.write_text(urdf_with_mesh("package://my_robot/meshes/cube.obj"))
    srdf.write_text(SRDF)
    with Simulation(load_robot_files(urdf, srdf)) as sim:
        shapes = pybullet.getCollisionShapeData(sim.body, sim.joint_index["slide"],
                                                physicsClientId=sim.client)
    assert [(s[2], Path(s[4].decode()).name) for s in shapes] == [(pybullet.GEOM_MESH,
                                                                   "cube.obj")]


def test_a_missing_mesh_stops_the_simulation_with_its_line(tmp_path: Path) -> None:
    root = package(tmp_path, "src_checkout", "my_robot")
    urdf, srdf = root / "urdf" / "block.urdf", root / "block.srdf"
    urdf.write_text(urdf_with_mesh("package://my_robot/meshes/gone.obj"))
    srdf.write_text(SRDF)
    model = load_robot_files(urdf, srdf)  # loading needs no meshes
    with pytest.raises(PyBulletError) as caught:
        Simulation(model)
    assert str(caught.value) == (f"{urdf}:8:17: mesh 'package://my_robot/meshes/gone.obj' not "
                                 "found next to the URDF")
    program = ir.Program(file="p.rdsl", robot="block", components=("slider",),
                         component_joints={"slider": ("slide",)}, functions={}, body=())
    with pytest.raises(RunError) as run:
        get_backend("pybullet").run(program, model, RunOptions())
    assert run.value.diagnostic.code == "simulator"
    assert "gone.obj' not found next to the URDF" in run.value.diagnostic.message
