"""`rdsl build --backend cpp --moveit-config DIR`: the program mapped onto a MoveIt
configuration package, checked against a copy of the upstream Panda demo configuration
(tests/backends/cpp/fixtures/moveit_resources_panda_moveit_config, SOURCE.md names it)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from rdsl.backends.cpp import build_cpp
from rdsl.backends.cpp.moveit_config import (
    GRIPPER_COMMAND,
    MoveItConfigError,
    read_moveit_config,
    shipped_mapping,
)
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.test_cpp_examples import EXAMPLES, robot_of

PANDA_CONFIG = Path(__file__).resolve().parent / "fixtures" / "moveit_resources_panda_moveit_config"
PANDA_EXAMPLES = [p for p in EXAMPLES if robot_of(p) == "panda"]
HANDOVER = Path(__file__).resolve().parents[3] / "examples" / "handover.rdsl"


def rdsl(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rdsl", *args], capture_output=True, text=True,
                          timeout=300)


@pytest.mark.parametrize("path", PANDA_EXAMPLES, ids=lambda p: p.stem)
def test_panda_examples_map_onto_the_upstream_demo_config(path: Path, panda: RobotModel) -> None:
    _, program = compile_program(path, panda)
    assert program is not None
    target = read_moveit_config(PANDA_CONFIG, program, panda)
    assert target.package == "moveit_resources_panda_moveit_config"
    assert target.srdf_file == "config/panda.srdf"
    assert target.components["panda_hand"].group == "hand"  # upstream's name, not rdsl's
    assert target.components["panda_arm"].tcp_link == "panda_hand"
    kinds = {c.name: (c.kind, c.action, c.joints) for c in target.controllers}
    assert kinds["panda_hand_controller"] == (GRIPPER_COMMAND, "panda_hand_controller/gripper_cmd",
                                              ("panda_finger_joint1",))
    assert kinds["panda_arm_controller"][1] == "panda_arm_controller/follow_joint_trajectory"


def test_the_tcp_offset_of_the_mapping_is_rdsls_tcp_in_the_upstream_link(panda: RobotModel) -> None:
    """rdsl's TCP panda_grasptarget, seen from the link the mapping sets targets on."""
    mapping = shipped_mapping("moveit_resources_panda_moveit_config")
    assert mapping is not None
    urdf = yourdfpy.URDF.load(panda.urdf_path, load_meshes=False, build_collision_scene_graph=False)
    for component in ("panda_arm", "panda_arm_hand"):
        spec = mapping["components"][component]
        seen = urdf.get_transform(panda.groups[component].tcp_link, spec["tcp_link"])
        x, y, z, roll, pitch, yaw = spec["tcp_offset"]
        assert np.allclose(seen[:3, 3], [x, y, z], atol=1e-12)
        assert (roll, pitch, yaw) == (0, 0, 0) and np.allclose(seen[:3, :3], np.eye(3))


def test_the_generated_package_uses_the_configurations_names(panda: RobotModel,
                                                             tmp_path: Path) -> None:
    _, program = compile_program(PANDA_EXAMPLES[0], panda)
    assert program is not None
    out = tmp_path / "pkg"
    build_cpp(program, panda, out, moveit_config=PANDA_CONFIG)
    source = next(p for p in (out / "src").glob("*.cpp") if p.name != "main.cpp").read_text()
    assert 'robot.planning_groups["panda_hand"] = "hand";' in source
    assert ('"panda_hand_controller/gripper_cmd", {"panda_finger_joint1"}, "gripper_command"'
            in source)
    launch = (out / "launch" / "rdsl.launch.py").read_text()
    assert "package_name='moveit_resources_panda_moveit_config'" in launch
    assert ".robot_description_semantic(file_path='config/panda.srdf')" in launch
    assert ".joint_limits(file_path=\"config/joint_limits.yaml\")" in launch
    compile(launch, "rdsl.launch.py", "exec")  # valid Python
    # the package's own MoveIt configuration is not written: the upstream one is used
    assert not (out / "config" / "panda.srdf").exists()
    assert "kind: gripper_command" in (out / "config" / "controllers.yaml").read_text()


def test_a_program_for_another_robot_names_both_sides(yumi: RobotModel, tmp_path: Path) -> None:
    _, program = compile_program(HANDOVER, yumi)
    assert program is not None
    with pytest.raises(MoveItConfigError) as err:
        read_moveit_config(PANDA_CONFIG, program, yumi)
    text = str(err.value)
    assert ("the mapping shipped for moveit_resources_panda_moveit_config is for the robot "
            "'panda'") in text
    assert re.search(r"rdsl component 'left_arm' has no planning group 'left_arm' in "
                     r"moveit_resources_panda_moveit_config \(config/panda.srdf\); its groups: "
                     r"panda_arm, hand, panda_arm_hand", text)


def test_a_joint_no_controller_drives_fails_the_build(panda: RobotModel, tmp_path: Path) -> None:
    config = tmp_path / "config_pkg"
    shutil.copytree(PANDA_CONFIG, config)
    for name in ("ros2_controllers.yaml", "gripper_moveit_controllers.yaml"):
        path = config / "config" / name
        path.write_text(path.read_text().replace("panda_hand_controller", "other_controller")
                        .replace("panda_finger_joint1", "some_joint"))
    _, program = compile_program(PANDA_EXAMPLES[0], panda)
    assert program is not None
    with pytest.raises(MoveItConfigError, match=r"rdsl component 'panda_hand' moves "
                       r"panda_finger_joint1; no controller of "
                       r"moveit_resources_panda_moveit_config"):
        read_moveit_config(config, program, panda)


def test_a_missing_state_and_a_different_group_fail(panda: RobotModel, tmp_path: Path) -> None:
    config = tmp_path / "config_pkg"
    shutil.copytree(PANDA_CONFIG, config)
    srdf = config / "config" / "panda.srdf"
    srdf.write_text(srdf.read_text().replace('group="hand" name="open"', 'group="hand" name="wide"')
                    .replace('<joint name="panda_finger_joint1"/>', '<link name="panda_link7"/>'))
    _, program = compile_program(PANDA_EXAMPLES[0], panda)
    assert program is not None
    with pytest.raises(MoveItConfigError) as err:
        read_moveit_config(config, program, panda)
    text = str(err.value)
    assert "rdsl component 'panda_hand' moves to the state 'open'; group 'hand' of " \
           "moveit_resources_panda_moveit_config (config/panda.srdf) has no such state" in text
    assert re.search(r"rdsl component 'panda_hand' has the joints panda_finger_joint1; group "
                     r"'hand' of moveit_resources_panda_moveit_config \(config/panda.srdf\) has "
                     r"[a-z_0-9, ]*panda_joint7", text)


def test_the_cli_reports_a_mismatch_as_a_build_error(tmp_path: Path) -> None:
    done = rdsl("build", str(HANDOVER), "--backend", "cpp", "-o", str(tmp_path / "out"),
                "--moveit-config", str(PANDA_CONFIG))
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert "rdsl: the program does not fit the MoveIt configuration" in done.stderr
    assert "'left_arm'" in done.stderr and "panda_arm, hand, panda_arm_hand" in done.stderr
    assert not (tmp_path / "out").exists()
    missing = rdsl("build", str(HANDOVER), "--backend", "cpp", "-o", str(tmp_path / "out"),
                   "--moveit-config", str(tmp_path / "nowhere"))
    assert missing.returncode == 2 and "not a directory" in missing.stderr
    trace = rdsl("build", str(HANDOVER), "--backend", "cpp", "-o", str(tmp_path / "out"),
                 "--executor", "trace", "--moveit-config", str(PANDA_CONFIG))
    assert trace.returncode == 2 and "--moveit-config has no effect" in trace.stderr


def test_the_cli_builds_the_panda_for_the_upstream_config(tmp_path: Path) -> None:
    out = tmp_path / "out"
    done = rdsl("build", str(PANDA_EXAMPLES[0]), "--robot", "panda", "--backend", "cpp",
                "-o", str(out), "--moveit-config", str(PANDA_CONFIG))
    assert done.returncode == 0, done.stderr
    assert (out / "launch" / "rdsl.launch.py").is_file()
