"""The robot in PyBullet: one physics client per run, stepped at a fixed time step.

`Simulation(model, gui=False)` connects its own client (DIRECT by default, GUI for a window;
no global PyBullet state is used: every call names the client), loads the URDF with a fixed
base, and drives every non-fixed joint with PyBullet's position controller, once per step,
toward a commanded position and velocity. Mimic joints (the second finger of each gripper)
are commanded `multiplier * q + offset` of the joint they mimic, so grippers move as a whole.

Why position control and not `resetJointState`: the measured times and poses of the
`physics` time model should come from a simulated controller that takes time to arrive and
settle, not from copying the planned trajectory. The controller feeds the trajectory's
velocity forward and corrects the position error with a stiff gain, with at most the URDF
effort; the robots' own controllers compensate gravity, so the simulation runs without
gravity (nothing else is in the scene), and the joints settle to well under 1e-4 rad.
Joints are set directly only by `reset` (the start state) and by the brakes of an idle
branch (`hold`: it stays exactly where it settled, see "brakes" below).

Links of the robot do not push each other (PyBullet's self-collision is off in this client):
a `CollisionChecker` in a second client, never stepped, finds the overlapping link pairs of a
configuration, so a "warn" run goes on along its plan while every contact is reported.
"""

from __future__ import annotations

import ctypes
import itertools
import os
import sys
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType

import attrs
import numpy as np
import numpy.typing as npt

from rdsl.backends.pybullet.camera import Camera, frame_camera
from rdsl.backends.pybullet.views import DEFAULT_VIEW
from rdsl.robots.collision_matrix import CONTACT_DEPTH
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.meshes import urdf_with_resolved_meshes
from rdsl.robots.model import RobotModel

TIME_STEP = 1.0 / 240.0
"""Seconds per simulation step (PyBullet's recommended default)."""


@attrs.frozen
class SimulationConfig:
    """How the simulation steps and controls; the defaults are what `rdsl run` uses.

    `solver_iterations`: at most this many constraint solver iterations per step (the joint
    motors are constraints; the Panda's wrist needs about 50 to track without lag), fewer
    once the residual is below `solver_residual`; `position_gain`/`velocity_gain`: the
    position controller's gains (PyBullet's `positionGain`/`velocityGain`: the share of the
    position error corrected per step, the weight of the velocity error); `gravity` in
    m/s^2 along -z.
    """

    time_step: float = TIME_STEP
    solver_iterations: int = 50
    solver_residual: float = 1e-4
    position_gain: float = 1.0
    velocity_gain: float = 1.0
    gravity: float = 0.0


class PyBulletError(Exception):
    """PyBullet could not start or load the robot; the message says what and where."""


def _connect(gui: bool) -> int:
    if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        # PyBullet's GUI ends the whole process when it finds no X server: refuse first.
        raise PyBulletError("--gui needs a display, and DISPLAY is not set; run without "
                            "--gui for a headless run (add --record OUT.gif to see it)")
    client = int(pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT))
    if client < 0:
        raise PyBulletError("PyBullet could not start " + ("a GUI window (is there a display?)"
                                                            if gui else "a DIRECT client"))
    return client


@contextmanager
def _quiet(fd: int = 1) -> Iterator[None]:
    """Send C-level output on `fd` (1: stdout, 2: stderr) to /dev/null meanwhile: PyBullet's
    URDF loader prints a line per link when it merges fixed links, which would mix with a
    program's output, and its import prints a build-time banner on stderr."""
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = os.dup(fd)
        devnull = os.open(os.devnull, os.O_WRONLY)
    except OSError:  # no file descriptors to juggle (an embedded interpreter): stay loud
        yield
        return
    try:
        os.dup2(devnull, fd)
        yield
    finally:
        try:
            ctypes.CDLL(None).fflush(None)  # what C buffered goes to /dev/null too
        except (OSError, AttributeError, TypeError):  # no C library to flush (Windows)
            pass
        os.dup2(saved, fd)
        os.close(saved)
        os.close(devnull)


with _quiet(2):  # importing PyBullet prints "pybullet build time: ..." on stderr
    import pybullet  # noqa: E402


def _load(model: RobotModel, client: int, flags: int = 0) -> tuple[int, dict[str, int],
                                                                  dict[int, str]]:
    """Load the robot; return its body, joint name -> index, link index -> link name.

    Mesh names are resolved by rdsl (`rdsl.robots.meshes`: `package://` URIs next to the
    URDF): for a URDF with `package://` or `file://` names PyBullet loads a copy that names
    the files found, and a mesh that is not found is a PyBulletError naming its line
    (PyBullet itself says only "Cannot load URDF file")."""
    try:
        resolved = urdf_with_resolved_meshes(Path(model.urdf_path))
    except RobotLoadError as err:
        raise PyBulletError(str(err)) from None
    missing = resolved.missing
    # Only file names relative to the URDF: PyBullet reads the file itself.
    copied = resolved.text if resolved.needs_copy else None
    if missing:
        first = missing[0]
        more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
        raise PyBulletError(f"{model.urdf_path}:{first.line}:{first.col}: mesh {first.uri!r} "
                            f"not found next to the URDF{more}")
    try:
        with tempfile.TemporaryDirectory(prefix="rdsl-urdf-") as folder, _quiet():
            path = model.urdf_path
            if copied is not None:  # the copy lives as long as PyBullet reads it
                path = str(Path(folder) / Path(model.urdf_path).name)
                Path(path).write_text(copied, encoding="utf-8")
            body = pybullet.loadURDF(path, useFixedBase=True, flags=flags,
                                     physicsClientId=client)
    except pybullet.error as err:
        raise PyBulletError(f"{model.urdf_path}: PyBullet cannot load the URDF ({err})") from None
    except OSError as err:
        raise PyBulletError(f"cannot write a copy of {model.urdf_path} for PyBullet: "
                            f"{err.strerror or err}") from None
    joints: dict[str, int] = {}
    links: dict[int, str] = {-1: model.base_link}
    for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
        info = pybullet.getJointInfo(body, i, physicsClientId=client)
        name = info[1].decode()
        joints[name] = i
        links[i] = info[12].decode()
        _use_model_limits(model, body, i, name, (float(info[8]), float(info[9])), client)
    return int(body), joints, links


def _use_model_limits(model: RobotModel, body: int, index: int, name: str,
                      in_file: tuple[float, float], client: int) -> None:
    """Give PyBullet the model's position limits of a joint where they differ from the
    file's: the model's are the robot's (the library's Panda has Franka's published limits,
    narrower than those of PyBullet's panda.urdf), and PyBullet's limit constraint then
    stops the joint there. Continuous joints (infinite limits) are left unlimited."""
    joint = model.joints.get(name)
    if joint is None or joint.type not in ("revolute", "prismatic"):
        return
    if not (np.isfinite(joint.lower) and np.isfinite(joint.upper)):
        return
    if max(abs(joint.lower - in_file[0]), abs(joint.upper - in_file[1])) > 1e-9:
        pybullet.changeDynamics(body, index, jointLowerLimit=joint.lower,
                                jointUpperLimit=joint.upper, physicsClientId=client)


class Simulation:
    """One robot in one PyBullet client; close it (or use `with`) to disconnect."""

    def __init__(self, model: RobotModel, *, gui: bool = False,
                 config: SimulationConfig | None = None) -> None:
        self.model = model
        self.config = config or SimulationConfig()
        self.gui = gui
        self.client = _connect(gui)
        try:
            self._setup()
        except BaseException:
            pybullet.disconnect(physicsClientId=self.client)
            raise
        self.time = 0.0
        self.steps = 0

    def _setup(self) -> None:
        c, cfg = self.client, self.config
        pybullet.setGravity(0.0, 0.0, -cfg.gravity, physicsClientId=c)
        pybullet.setPhysicsEngineParameter(fixedTimeStep=cfg.time_step,
                                           numSolverIterations=cfg.solver_iterations,
                                           solverResidualThreshold=cfg.solver_residual,
                                           numSubSteps=0, physicsClientId=c)
        # Links fixed to their parent are merged into it: the same masses and shapes, fewer
        # bodies for the solver (a step takes about half the time for the YuMi).
        self.body, self.joint_index, self.link_names = _load(
            self.model, c, pybullet.URDF_MERGE_FIXED_LINKS)
        missing = [j for j in self.model.actuated_joints if j not in self.joint_index]
        if missing:
            raise PyBulletError(f"{self.model.urdf_path}: PyBullet has no joint {missing[0]!r}")
        # Every non-fixed URDF joint is driven: actuated ones and mimics of them.
        self.driven: tuple[str, ...] = tuple(
            n for n, j in self.model.joints.items()
            if j.type != "fixed" and n in self.joint_index
            and (j.mimic is None or j.mimic in self.model.joints))
        self._slot = {name: i for i, name in enumerate(self.driven)}
        self._indices = [self.joint_index[n] for n in self.driven]
        mimics = [(self._slot[n], self._slot[j.mimic], j.mimic_multiplier, j.mimic_offset)
                  for n in self.driven if (j := self.model.joints[n]).mimic is not None
                  and j.mimic in self._slot]
        self._mimic_slots = np.array([m[0] for m in mimics], dtype=int)
        self._mimic_sources = np.array([m[1] for m in mimics], dtype=int)
        self._mimic_multipliers = np.array([m[2] for m in mimics], dtype=float)
        self._mimic_offsets = np.array([m[3] for m in mimics], dtype=float)
        self._forces = [max(self.model.joints[n].effort, 1.0) for n in self.driven]
        self._kp = [cfg.position_gain] * len(self.driven)
        self._kd = [cfg.velocity_gain] * len(self.driven)
        self._mimics_due = True
        self._target = np.zeros(len(self.driven))
        self._velocity = np.zeros(len(self.driven))
        self._branch = np.array([self._top_joint(self.joint_index[n]) for n in self.driven],
                                dtype=np.intp)
        self._active = np.ones(len(self.driven), dtype=bool)
        self._refresh_active()
        # the robot's structure does not change: parents and moved links are looked up once
        # (`links_moved_by` was called several times per collision check, about 7% of a run)
        self._parent = {i: int(pybullet.getJointInfo(self.body, i, physicsClientId=c)[16])
                        for i in self.link_names if i >= 0}
        self._moved_by: dict[frozenset[str], tuple[int, ...]] = {}
        if self.gui:
            pybullet.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0, physicsClientId=c)

    def _top_joint(self, index: int) -> int:
        """The joint below the fixed root that joint `index` hangs from (its branch)."""
        while True:
            parent = int(pybullet.getJointInfo(self.body, index,
                                               physicsClientId=self.client)[16])
            if parent < 0:
                return index
            index = parent

    def _refresh_active(self) -> None:
        held = np.flatnonzero(~self._active)
        self._held_indices = [self._indices[i] for i in held]
        self._held_positions = [[float(self._target[i])] for i in held]
        self._held_velocities = [[0.0] for _ in held]
        self._active_slots = np.flatnonzero(self._active)
        self._active_indices = [self._indices[i] for i in self._active_slots]
        self._active_forces = [self._forces[i] for i in self._active_slots]
        self._active_kp = [self._kp[i] for i in self._active_slots]
        self._active_kd = [self._kd[i] for i in self._active_slots]

    # --- brakes --------------------------------------------------------------------------
    # The joints below one child of the fixed root form a branch (a YuMi arm with its
    # gripper; the whole Panda). A branch none of whose joints is in a running motion is
    # held by brakes: stopped where it settled and kept there exactly (its state is set back
    # after every step), with its motors off. The motor constraints are most of a step's
    # cost, and a branch without motors is not left free: PyBullet lets a free, undamped
    # branch drift (a held YuMi arm started to swing while the other arm moved). A branch
    # is released, motors holding where it was stopped, when a motion of it starts.

    def branches(self, slots: npt.NDArray[np.intp]) -> frozenset[int]:
        """The branches (top joint indices) the joints at `slots` belong to."""
        return frozenset(int(b) for b in self._branch[slots])

    @property
    def all_branches(self) -> frozenset[int]:
        return frozenset(int(b) for b in self._branch)

    def held_branches(self) -> frozenset[int]:
        """The branches whose brakes are on."""
        return frozenset(int(b) for b in self._branch[~self._active])

    def hold(self, branches: Iterable[int]) -> None:
        """Put the brakes on: stop these branches where they are (velocity 0), motors off."""
        slots = np.flatnonzero(np.isin(self._branch, list(branches)) & self._active)
        if not len(slots):
            return
        indices = [self._indices[i] for i in slots]
        states = pybullet.getJointStates(self.body, indices, physicsClientId=self.client)
        for slot, index, state in zip(slots, indices, states, strict=True):
            pybullet.resetJointState(self.body, index, state[0], 0.0,
                                     physicsClientId=self.client)
            self._target[slot] = state[0]
            self._velocity[slot] = 0.0
        pybullet.setJointMotorControlArray(self.body, indices, pybullet.VELOCITY_CONTROL,
                                           targetVelocities=[0.0] * len(indices),
                                           forces=[0.0] * len(indices),
                                           physicsClientId=self.client)
        self._active[slots] = False
        self._refresh_active()

    def release(self, branches: Iterable[int]) -> None:
        """Take the brakes off: the motors hold these branches where they were stopped."""
        slots = np.isin(self._branch, list(branches)) & ~self._active
        if slots.any():
            self._active |= slots
            self._refresh_active()

    # --- state -------------------------------------------------------------------------

    def reset(self, values: Mapping[str, float]) -> None:
        """Set joints (name -> SI value) directly, at rest, and hold them there (the start)."""
        for name, value in values.items():
            if name in self._slot:
                self._target[self._slot[name]] = value
        self._velocity[:] = 0.0
        self._apply_mimics()
        for name, slot in self._slot.items():
            pybullet.resetJointState(self.body, self.joint_index[name], float(self._target[slot]),
                                     0.0, physicsClientId=self.client)

    def slots(self, joints: Sequence[str]) -> npt.NDArray[np.intp]:
        """Where the named joints sit in the command vectors (for `command_slots`)."""
        return np.array([self._slot[name] for name in joints], dtype=np.intp)

    def command(self, joints: Sequence[str], positions: Sequence[float],
                velocities: Sequence[float]) -> None:
        """Set the reference of some joints (their mimics follow at the next step)."""
        self.command_slots(self.slots(joints), positions, velocities)

    def drives_mimics(self, slots: npt.NDArray[np.intp]) -> bool:
        """Whether some of these joints are mimicked (their mimics must follow them)."""
        return bool(np.isin(self._mimic_sources, slots).any())

    def command_slots(self, slots: npt.NDArray[np.intp], positions: Sequence[float],
                      velocities: Sequence[float], mimicked: bool = True) -> None:
        """`command` for joints given by `slots(joints)` (cheaper: called every step);
        `mimicked=False` promises that no joint among them is mimicked."""
        self._target[slots] = positions
        self._velocity[slots] = velocities
        self._mimics_due = self._mimics_due or mimicked

    def _apply_mimics(self) -> None:
        self._mimics_due = False
        if len(self._mimic_slots):
            sources = self._mimic_sources
            self._target[self._mimic_slots] = (self._mimic_multipliers * self._target[sources]
                                               + self._mimic_offsets)
            self._velocity[self._mimic_slots] = self._mimic_multipliers * self._velocity[sources]

    def step(self) -> None:
        """Drive every joint toward its reference for one time step."""
        if self._mimics_due:
            self._apply_mimics()
        active = self._active_slots
        if len(active):
            pybullet.setJointMotorControlArray(
                self.body, self._active_indices, pybullet.POSITION_CONTROL,
                targetPositions=self._target[active].tolist(),
                targetVelocities=self._velocity[active].tolist(),
                forces=self._active_forces, positionGains=self._active_kp,
                velocityGains=self._active_kd, physicsClientId=self.client)
        pybullet.stepSimulation(physicsClientId=self.client)
        if self._held_indices:  # brakes: held joints stay exactly where they were stopped
            pybullet.resetJointStatesMultiDof(self.body, self._held_indices,
                                              self._held_positions, self._held_velocities,
                                              physicsClientId=self.client)
        self.steps += 1
        self.time = self.steps * self.config.time_step

    def joint_state(self) -> tuple[dict[str, float], dict[str, float]]:
        """The measured (positions, velocities) of every driven joint, by name (SI)."""
        states = pybullet.getJointStates(self.body, self._indices, physicsClientId=self.client)
        # PyBullet's values are Python floats already: dict(zip) is the cheap way (every
        # collision check and settle test asks)
        positions = dict(zip(self.driven, [s[0] for s in states], strict=True))
        velocities = dict(zip(self.driven, [s[1] for s in states], strict=True))
        return positions, velocities

    # --- images ------------------------------------------------------------------------

    def snapshot(self, camera: Camera) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.float32],
                                                npt.NDArray[np.bool_]]:
        """The robot seen by `camera`, by PyBullet's TinyRenderer (CPU, headless): the RGB
        image (height x width x 3), the depth buffer (OpenGL's [0, 1] values,
        `Camera.linear_depth` gives metres) and the mask of pixels that show no body."""
        width, height = camera.width, camera.height
        _, _, rgba, depth, segmentation = pybullet.getCameraImage(
            width, height, camera.view_matrix(), camera.projection_matrix(),
            renderer=pybullet.ER_TINY_RENDERER, physicsClientId=self.client)
        image = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)
        return (np.ascontiguousarray(image[:, :, :3]),
                np.asarray(depth, dtype=np.float32).reshape(height, width),
                np.asarray(segmentation).reshape(height, width) < 0)

    def render(self, width: int = 320, height: int = 240,
               camera: Camera | None = None) -> npt.NDArray[np.uint8]:
        """An RGB image (height x width x 3) of the robot as it is now, from `camera`
        (default: the iso view framed on the whole robot as it stands)."""
        if camera is None:
            camera = frame_camera(self.link_points([{}], None), DEFAULT_VIEW, width, height)
        return self.snapshot(camera)[0]

    def links_moved_by(self, joints: Iterable[str]) -> list[int]:
        """The link indices that move when these joints (and their mimics) move: every
        link below one of them (with fixed links merged, a link stands for its merged
        children too). Computed once per set of joints (the structure is fixed)."""
        key = frozenset(joints)
        found = self._moved_by.get(key)
        if found is None:
            found = self._moved_by[key] = self._links_below(key)
        return list(found)

    def _links_below(self, joints: frozenset[str]) -> tuple[int, ...]:
        moving = set(joints)
        moving |= {n for n, j in self.model.joints.items() if j.mimic in moving}
        moved_index = {self.joint_index[n] for n in moving if n in self.joint_index}
        found = []
        for index in sorted(i for i in self.link_names if i >= 0):
            current = index
            while current >= 0 and current not in moved_index:
                current = self._parent[current]
            if current >= 0:
                found.append(index)
        return tuple(found)

    def link_points(self, configurations: Iterable[Mapping[str, float]],
                    links: Sequence[int] | None) -> npt.NDArray[np.float64]:
        """The corners of the world bounding boxes of `links` (link indices, -1 the base;
        None: every link), with the joints at each configuration in turn (name -> SI value;
        joints not named stay): an n x 3 array in metres, for framing the camera.

        It moves the joints: call it before `reset` sets the start state."""
        chosen = sorted(self.link_names) if links is None else list(links)
        corners: list[npt.NDArray[np.float64]] = []
        c = self.client
        for configuration in configurations:
            values = dict(configuration)
            for name, joint in self.model.joints.items():  # the mimics follow their joints
                if joint.mimic is not None and joint.mimic in values:
                    values[name] = joint.mimic_multiplier * values[joint.mimic] \
                        + joint.mimic_offset
            for name, value in values.items():
                if name in self.joint_index:
                    pybullet.resetJointState(self.body, self.joint_index[name], value, 0.0,
                                             physicsClientId=c)
            for index in chosen:
                low, high = pybullet.getAABB(self.body, index, physicsClientId=c)
                box = np.array([low, high], dtype=float)
                corners.append(np.array([[box[i, 0], box[j, 1], box[k, 2]]
                                         for i in (0, 1) for j in (0, 1) for k in (0, 1)]))
        return np.concatenate(corners) if corners else np.zeros((0, 3))

    # --- lifetime ----------------------------------------------------------------------

    def close(self) -> None:
        if self.client >= 0:
            pybullet.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def adjacent_links(model: RobotModel) -> frozenset[frozenset[str]]:
    """Link pairs joined by a URDF joint: they touch by construction and are never checked."""
    return frozenset(frozenset((j.parent_link, j.child_link)) for j in model.joints.values())


class CollisionChecker:
    """Which robot links overlap in a configuration: a second PyBullet client, never stepped
    (a kinematic twin of the simulated robot, with every URDF link kept).

    The robot is loaded with self-collision on; the SRDF's disabled pairs (computed by
    `rdsl.robots.collision_matrix` for the library robots, with this loading and criterion)
    and URDF parent/child pairs are filtered out. `contacts(positions)` sets the joints, runs
    PyBullet's collision detection and returns the touching link pairs (penetration depth >
    `tolerance` metres).
    """

    def __init__(self, model: RobotModel, tolerance: float = CONTACT_DEPTH) -> None:
        self.model = model
        self.tolerance = tolerance
        self._last: tuple[dict[str, float], frozenset[tuple[str, str]]] | None = None
        self.client = _connect(False)
        try:
            flags = pybullet.URDF_USE_SELF_COLLISION
            self.body, self.joint_index, self.link_names = _load(model, self.client, flags)
            skip = model.disabled_collisions | adjacent_links(model)
            self.checked: list[tuple[str, str]] = []
            for (a, name_a), (b, name_b) in itertools.combinations(
                    sorted(self.link_names.items()), 2):
                if frozenset((name_a, name_b)) in skip:
                    pybullet.setCollisionFilterPair(self.body, self.body, a, b, 0,
                                                    physicsClientId=self.client)
                else:
                    self.checked.append((name_a, name_b))
        except BaseException:
            pybullet.disconnect(physicsClientId=self.client)
            raise

    def set_joints(self, positions: Mapping[str, float]) -> None:
        """Put the joints (name -> SI value; unknown names ignored) at `positions`."""
        self._last = None  # joints not in a later `contacts` call may have changed
        self._set_joints(positions)

    def _set_joints(self, positions: Mapping[str, float]) -> None:
        known = [(self.joint_index[n], v) for n, v in positions.items() if n in self.joint_index]
        pybullet.resetJointStatesMultiDof(self.body, [i for i, _ in known],
                                          [[v] for _, v in known], physicsClientId=self.client)

    def link_pose(self, link: str) -> npt.NDArray[np.float64]:
        """The 4x4 pose of a link's URDF frame in the base frame, as PyBullet computes it
        (a cross-check of the pinocchio forward kinematics; this twin keeps every link)."""
        index = next(i for i, n in self.link_names.items() if n == link)
        pose = np.eye(4)
        if index < 0:
            position, orientation = pybullet.getBasePositionAndOrientation(
                self.body, physicsClientId=self.client)
        else:
            state = pybullet.getLinkState(self.body, index, computeForwardKinematics=True,
                                          physicsClientId=self.client)
            position, orientation = state[4], state[5]
        pose[:3, :3] = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        pose[:3, 3] = position
        return pose

    def contacts(self, positions: Mapping[str, float]) -> set[tuple[str, str]]:
        """The link pairs (each sorted by name) that overlap with the joints at `positions`."""
        c = self.client
        if self._last is not None and self._last[0] == positions:
            # the same configuration gives the same pairs (this twin is never stepped): a
            # check while every branch is held or idle costs a dict comparison
            return set(self._last[1])
        self._set_joints(positions)
        pybullet.performCollisionDetection(physicsClientId=c)
        found: set[tuple[str, str]] = set()
        for point in pybullet.getContactPoints(self.body, self.body, physicsClientId=c):
            if point[8] < -self.tolerance and point[3] != point[4]:
                a, b = sorted((self.link_names[point[3]], self.link_names[point[4]]))
                found.add((a, b))
        self._last = (dict(positions), frozenset(found))
        return found

    def close(self) -> None:
        if self.client >= 0:
            pybullet.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> CollisionChecker:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def max_abs_difference(a: Mapping[str, float], b: Mapping[str, float],
                       names: Iterable[str]) -> float:
    """The largest |a[n] - b[n]| over `names` (0 for none)."""
    return max((abs(a[n] - b[n]) for n in names), default=0.0)


__all__ = ["TIME_STEP", "CollisionChecker", "PyBulletError", "Simulation", "SimulationConfig",
           "adjacent_links", "max_abs_difference"]
