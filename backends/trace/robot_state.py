"""What the runner knows of the robot beyond the planner: TCP poses, grippers, joint units.

`RobotState(model, planner)` answers the getters and the world rules of docs/language.md
B5-B6: the TCP pose of a chain from joint values (forward kinematics, with its `setTool`
offset), which groups are grippers and which chain carries each, and a gripper's `close`
state. Kinematics are the planner's where it has a solver (one pinocchio model per group
for the whole run), else built here on first use. Without a robot model (the interpreter's
tests with a bare planner) the geometric questions raise `PlanningError`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from rdsl.backends.planning.planner import PlanningError
from rdsl.ir.poses import Matrix
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.kinematics import ChainKinematics, KinematicsError
from rdsl.robots.model import RobotModel


class RobotState:
    def __init__(self, model: RobotModel | None, planner: object) -> None:
        self.model = model
        self._solver = getattr(planner, "solver", None)
        self._kinematics: dict[str, ChainKinematics] = {}
        # gripper -> the chain carrying it: the first end effector naming the gripper (the
        # Panda's hand is on `panda_arm` and on `panda_arm_hand`: the arm itself carries it)
        self.grippers: dict[str, str] = {}
        self.end_effectors = () if model is None else model.end_effectors
        for e in self.end_effectors:
            if e.parent_group is not None:
                self.grippers.setdefault(e.group, e.parent_group)

    def gripper_of(self, chain: str) -> str | None:
        """The gripper an end effector puts on `chain` (B5), if any."""
        for e in self.end_effectors:
            if e.parent_group == chain:
                return e.group
        return None

    def _model(self, what: str) -> RobotModel:
        if self.model is None:
            raise PlanningError(f"{what} needs the robot's kinematics (no robot model given)",
                                "internal")
        return self.model

    def kinematics(self, component: str) -> ChainKinematics:
        found = self._kinematics.get(component)
        if found is None:
            model = self._model(f"the TCP of {component}")
            if self._solver is not None and hasattr(self._solver, "kinematics"):
                found = self._solver.kinematics(component)
            else:
                try:
                    found = ChainKinematics(model, component)
                except (KinematicsError, RobotLoadError) as err:
                    raise PlanningError(f"no kinematics for {component}: {err}") from None
            assert found is not None
            self._kinematics[component] = found
        return found

    def tool_key(self, component: str) -> str:
        """What a tool offset belongs to (B6: the chain, shared by the groups containing it):
        the component's TCP link."""
        group = None if self.model is None else self.model.groups.get(component)
        return component if group is None or group.tcp_link is None else group.tcp_link

    def has_tcp(self, component: str) -> bool:
        group = None if self.model is None else self.model.groups.get(component)
        return group is not None and group.tcp_link is not None and group.is_chain

    def flange(self, component: str, joints: Mapping[str, float | None]) -> Matrix:
        """The pose (4x4, base frame) of the component's end-effector link."""
        kin = self.kinematics(component)
        values = []
        for name in kin.joint_names:
            value = joints.get(name)
            if value is None:
                start = None if self.model is None else self.model.start_configuration()
                value = None if start is None else start.get(name)
            if value is None:
                raise PlanningError(f"the value of joint {name} is not known", "internal")
            values.append(float(value))
        return np.asarray(kin.fk(values))

    def tcp(self, component: str, joints: Mapping[str, float | None],
            tool: Matrix | None) -> Matrix:
        """The TCP pose: the end-effector link's frame · the tool offset (B6)."""
        flange = self.flange(component, joints)
        return flange if tool is None else flange @ tool

    def close_state(self, gripper: str) -> Mapping[str, float] | None:
        if self.model is None or gripper not in self.model.groups:
            return None
        return self.model.groups[gripper].states.get("close")

    def closes(self, gripper: str, joints: tuple[str, ...], start: tuple[float | None, ...],
               target: tuple[float, ...] | None) -> bool | None:
        """Whether a motion of `gripper` closes it (B5: every joint moves toward, or stays
        at, its `close` value), opens it (False), or None when that is not known."""
        close = self.close_state(gripper)
        if close is None or target is None:
            return None
        for joint, s, t in zip(joints, start, target, strict=True):
            goal = close.get(joint)
            if goal is None:
                continue
            if s is None:
                return None
            if abs(t - goal) > abs(s - goal) + 1e-12:
                return False
        return True

    def joint_is_linear(self, joint: str) -> bool:
        return self.model is not None and joint in self.model.joints \
            and self.model.joints[joint].type == "prismatic"

    def user_joints(self, joints: tuple[str, ...],
                    values: Mapping[str, float | None]) -> tuple[float, ...]:
        """Joint values in the language's units (degrees, metres) for `getJoints`."""
        out = []
        for joint in joints:
            value = values.get(joint)
            if value is None:
                raise PlanningError(f"the value of joint {joint} is not known", "internal")
            out.append(float(value) if self.joint_is_linear(joint) else math.degrees(value))
        return tuple(out)
