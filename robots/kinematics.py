"""Forward and inverse kinematics of one component's chain, with pinocchio.

`ChainKinematics(robot, group)` builds, once, a pinocchio model reduced to the group's
actuated joints (every other joint locked at its start-state value) and the group's tool
centre point frame (docs/language.md A4). Poses are 4x4 homogeneous matrices of the TCP in the
robot's base frame (the URDF root link), joint vectors are numpy arrays in the group's JVector
order, SI units.

Continuous joints (unbounded revolute, e.g. the PR2's forearm and wrist rolls) are one value,
the angle, in a joint vector as in a JVector and in MoveIt; pinocchio represents them by two
configuration values (cos, sin), which only this module sees: FK and IK work on angles and
convert. An angle of a continuous joint is not wrapped (400 degrees is a turn and 40 more);
the IK answers, for each continuous joint, the angle within half a turn of the seed's.

Inverse kinematics (`ik`) is a damped least-squares (Levenberg-Marquardt) iteration on the
6-D error [position; orientation], with the damping growing with the squared error so that
it is Gauss-Newton near the solution; joint limits are respected by projecting every step
into them; the redundant degrees of freedom are resolved by a pull toward `rest`, projected
into the null space of the task, so that equal inputs give equal joint vectors. If the
iteration from `seed` does not converge, it restarts from `rest` and then from a fixed list
of configurations spread over the joint space (drawn once from a fixed-seed generator), so
the result is deterministic. Success means a position error under 0.1 mm and an orientation
error under 0.1 degree (`IkResult.ok`); the caller reports failures.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import attrs
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from rdsl.robots.errors import RobotLoadError, robot_error
from rdsl.robots.model import RobotModel
from rdsl.robots.xmltree import parse_xml_file

FloatArray = npt.NDArray[np.float64]

POSITION_TOLERANCE_M = 1e-4
"""IK succeeds below this position error: 0.1 mm."""
ORIENTATION_TOLERANCE_RAD = math.radians(0.1)
"""IK succeeds below this orientation error: 0.1 degree."""


@attrs.frozen(eq=False)
class IkResult:
    """The joint vector found (JVector order, SI), its remaining errors, and whether it is ok."""

    q: FloatArray
    position_error_m: float
    orientation_error_rad: float
    iterations: int
    ok: bool


class KinematicsError(ValueError):
    """The kinematics of a group cannot be built; the message says why (for a diagnostic)."""


class ChainKinematics:
    """FK and IK of one group's tool centre point; build once per group and reuse.

    Raises `KinematicsError` for a group without a TCP or with a joint pinocchio models
    otherwise than as one value (or one angle), `RobotLoadError` if pinocchio rejects the
    URDF (after the loader's own checks this should not happen).

    Not thread-safe (it keeps one pinocchio Data workspace); create one per thread.

    Tuning (defaults chosen with `bench/ik_bench.py` on the YuMi arms): `max_iterations` per
    attempt; `restarts` extra starting points after `seed` and `rest`; `pull_gain`, the
    fraction of the way to `rest` that each step moves in the task's null space;
    `damping_gain`, the Levenberg-Marquardt damping per squared error; `max_step`, the
    largest joint change of one step (rad or m). An attempt also stops after 10 steps that
    do not reduce the error by 2 %.
    """

    def __init__(
        self,
        robot: RobotModel,
        group: str,
        *,
        max_iterations: int = 80,
        restarts: int = 64,
        pull_gain: float = 0.02,
        damping_gain: float = 0.01,
        max_step: float = 1.0,
    ) -> None:
        g = robot.groups.get(group)
        if g is None:
            raise KinematicsError(f"the robot has no group {group!r}")
        if g.tcp_link is None:
            raise KinematicsError(
                f"group {group!r} has no tool centre point (it is not a single chain)")
        data, root = parse_xml_file(Path(robot.urdf_path))  # safe parse before pinocchio
        try:
            full = pin.buildModelFromXML(data.decode("utf-8", errors="replace"))
        except (RuntimeError, ValueError) as exc:
            message = f"pinocchio cannot build a model from it: {exc}"
            raise RobotLoadError(
                [robot_error(robot.urdf_path, root.line, root.col, "robot-urdf", message)]
            ) from None
        start = robot.start_configuration(robot.default_start_state or "")
        q_ref = pin.neutral(full)
        for jid in range(1, full.njoints):
            name = full.names[jid]
            if name in start:
                _set_angle(q_ref, full.joints[jid], start[name])
        keep = set(g.joints)
        missing = keep - set(full.names)
        if missing:
            raise KinematicsError(f"group {group!r}: pinocchio has no joint "
                                  f"{', '.join(sorted(missing))}")
        lock = [jid for jid in range(1, full.njoints) if full.names[jid] not in keep]
        try:
            self.model = pin.buildReducedModel(full, lock, q_ref) if lock else full
        except (RuntimeError, ValueError):
            # pinocchio cannot reduce some URDFs (a link with the name of a joint: ANYmal C):
            # then the whole model is used, the other joints held at q_ref.
            self.model = full
        self.data = self.model.createData()
        self._q_base: FloatArray = (q_ref if self.model is full else pin.neutral(self.model))
        # Joint vectors here are in "pin order": the group's joints sorted as pinocchio
        # orders their velocities (one value per joint, the angle of a continuous one);
        # `_perm` maps JVector order to it, `_columns` are their Jacobian columns.
        index = {self.model.names[jid]: self.model.joints[jid]
                 for jid in range(1, self.model.njoints)}
        for name in g.joints:
            if (index[name].nq, index[name].nv) not in ((1, 1), (2, 1)):
                raise KinematicsError(f"group {group!r}: pinocchio models joint {name!r} with "
                                      f"{index[name].nq} values; rdsl handles joints of one")
        by_v = sorted(g.joints, key=lambda j: index[j].idx_v)
        self._perm = np.array([by_v.index(j) for j in g.joints], dtype=np.intp)
        self._columns = np.array([index[j].idx_v for j in by_v], dtype=np.intp)
        self._all_columns = self.model.nv == len(g.joints)
        plain = [k for k, j in enumerate(by_v) if index[j].nq == 1]
        rolls = [k for k, j in enumerate(by_v) if index[j].nq == 2]
        self._plain_v = np.array(plain, dtype=np.intp)
        self._plain_q = np.array([index[by_v[k]].idx_q for k in plain], dtype=np.intp)
        self._roll_v = np.array(rolls, dtype=np.intp)
        self._roll_q = np.array([index[by_v[k]].idx_q for k in rolls], dtype=np.intp)
        self._unwrapped = not rolls and self._all_columns  # configuration == joint vector
        self.continuous: npt.NDArray[np.bool_] = np.array(
            [index[j].nq == 2 for j in g.joints], dtype=bool)
        """Per joint (JVector order): whether it is continuous (pinocchio's cos, sin)."""
        if not self.model.existFrame(g.tcp_link, pin.FrameType.BODY):
            raise KinematicsError(f"group {group!r}: pinocchio has no link {g.tcp_link!r}")
        self.group = group
        self.joint_names: tuple[str, ...] = g.joints
        self.tcp_link: str = g.tcp_link
        self.frame_id = self.model.getFrameId(g.tcp_link, pin.FrameType.BODY)
        self.lower: FloatArray = np.array([robot.joints[j].lower for j in g.joints])
        self.upper: FloatArray = np.array([robot.joints[j].upper for j in g.joints])
        self.max_iterations = max_iterations
        self.pull_gain = pull_gain
        self.damping_gain = damping_gain
        self.max_step = max_step
        finite_lo = np.where(np.isfinite(self.lower), self.lower, -math.pi)
        finite_hi = np.where(np.isfinite(self.upper), self.upper, math.pi)
        rng = np.random.default_rng(20261212)
        self._restart_seeds: list[FloatArray] = [
            rng.uniform(finite_lo, finite_hi) for _ in range(restarts)
        ]

    @property
    def dof(self) -> int:
        return len(self.joint_names)

    def _to_pin(self, q: FloatArray) -> FloatArray:
        """JVector order -> pin order (one value per joint)."""
        out = np.empty(self.dof)
        out[self._perm] = q
        return out

    def configuration(self, v: FloatArray) -> FloatArray:
        """Pinocchio's configuration vector for the group's joint values in pin order: the
        values themselves, with (cos, sin) in place of the angle of a continuous joint, and
        every other joint of the model (if any) at its start value."""
        if self._unwrapped:
            return v
        out = self._q_base.copy()
        out[self._plain_q] = v[self._plain_v]
        angles = v[self._roll_v]
        out[self._roll_q] = np.cos(angles)
        out[self._roll_q + 1] = np.sin(angles)
        return out

    def fk(self, q: Sequence[float] | FloatArray) -> FloatArray:
        """The TCP pose (4x4) in the base frame for joint values `q` (JVector order, SI)."""
        qp = self.configuration(self._to_pin(np.asarray(q, dtype=float)))
        pin.forwardKinematics(self.model, self.data, qp)
        pin.updateFramePlacement(self.model, self.data, self.frame_id)
        return np.array(self.data.oMf[self.frame_id].homogeneous)

    def joint_vector(self, values: Mapping[str, float]) -> FloatArray:
        """The group's joints picked from a name -> value mapping (e.g. a start configuration
        or a group state), in JVector order. KeyError if one is missing."""
        return np.array([float(values[j]) for j in self.joint_names])

    def joint_values(self, q: Sequence[float] | FloatArray) -> dict[str, float]:
        """The inverse of `joint_vector`: joint name -> value."""
        return {j: float(v) for j, v in zip(self.joint_names, q, strict=True)}

    def clamp(self, q: Sequence[float] | FloatArray) -> FloatArray:
        return np.clip(np.asarray(q, dtype=float), self.lower, self.upper)

    def ik(
        self,
        target: FloatArray,
        seed: Sequence[float] | FloatArray,
        rest: Sequence[float] | FloatArray | None = None,
    ) -> IkResult:
        """Joint values that put the TCP at `target` (4x4), starting at `seed`.

        `rest` (default: `seed`) is where the redundant freedom is pulled. Deterministic.
        """
        t = np.asarray(target, dtype=float)
        p_target = np.ascontiguousarray(t[:3, 3])
        r_target = np.ascontiguousarray(t[:3, :3])
        seed_q = self.clamp(seed)
        rest_q = self.clamp(rest) if rest is not None else seed_q
        total = 0
        best: IkResult | None = None
        starts = [seed_q] if np.array_equal(seed_q, rest_q) else [seed_q, rest_q]
        for start in (*starts, *self._restart_seeds):
            result = self._solve(p_target, r_target, start, rest_q)
            total += result.iterations
            if best is None or _score(result) < _score(best):
                best = result
            if result.ok:
                break
        assert best is not None
        q = best.q
        if self.continuous.any():  # the turn of each continuous joint nearest the seed's
            turns = np.round((q - seed_q) / (2.0 * math.pi))
            q = np.where(self.continuous, q - 2.0 * math.pi * turns, q)
        return attrs.evolve(best, q=q, iterations=total)

    def _solve(
        self, p_target: FloatArray, r_target: FloatArray, start: FloatArray, rest: FloatArray
    ) -> IkResult:
        model, data, fid = self.model, self.data, self.frame_id
        perm, lower, upper = self._perm, self.lower, self.upper
        q = self._to_pin(start)
        rest_p = self._to_pin(rest)
        lo, hi = self._to_pin(lower), self._to_pin(upper)
        e = np.empty(6)
        best = (math.inf, math.inf, math.inf, q)  # (squared error, position, angle, q)
        stalled = 0
        config = self.configuration
        for iteration in range(1, self.max_iterations + 1):
            jac = pin.computeFrameJacobian(model, data, config(q), fid, pin.LOCAL_WORLD_ALIGNED)
            if not self._all_columns:
                jac = jac[:, self._columns]
            placement = data.oMf[fid]
            rot = placement.rotation
            e[:3] = p_target - placement.translation
            e[3:] = rot @ pin.log3(rot.T @ r_target)
            pos_err = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            rot_err = math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
            if pos_err < POSITION_TOLERANCE_M and rot_err < ORIENTATION_TOLERANCE_RAD:
                return IkResult(q[perm], pos_err, rot_err, iteration - 1, True)
            err2 = pos_err * pos_err + rot_err * rot_err
            if err2 > best[0] * 0.98:
                stalled += 1
                if stalled >= 10:
                    break
            else:
                stalled = 0
            if err2 < best[0]:
                best = (err2, pos_err, rot_err, q)
            damping = 1e-6 + self.damping_gain * err2
            pull = self.pull_gain * (rest_p - q)
            dq = _step(jac, e, damping, pull)
            # Joints at a limit that the step pushes further out are taken out of the
            # problem (their Jacobian columns zeroed) and the step is solved again.
            blocked = ((q <= lo) & (dq < 0.0)) | ((q >= hi) & (dq > 0.0))
            if blocked.any():
                jac = jac.copy()
                jac[:, blocked] = 0.0
                pull[blocked] = 0.0
                dq = _step(jac, e, damping, pull)
                dq[blocked] = 0.0
            step = float(np.abs(dq).max())
            if step > self.max_step:
                dq *= self.max_step / step
            q = np.minimum(np.maximum(q + dq, lo), hi)
        _, pos_err, rot_err, q = best  # the closest configuration this attempt met
        return IkResult(q[perm], pos_err, rot_err, iteration, False)


    @property
    def restart_seeds(self) -> tuple[FloatArray, ...]:
        """The fixed restart configurations `ik` tries after the seed and the rest (JVector
        order, SI), in the order it tries them."""
        return tuple(self._restart_seeds)

    def chain_description(self) -> KinematicChain:
        """The reduced model and the IK's settings as plain data, for a port of `fk`/`ik`
        (the C++ runtime's kinematics.hpp): everything the iteration reads, exactly."""
        joints = []
        for jid in range(1, self.model.njoints):
            joint = self.model.joints[jid]
            kind, axis = _joint_kind(joint.shortname(), joint)
            placement = self.model.jointPlacements[jid]
            joints.append(ChainJoint(
                self.model.names[jid], int(self.model.parents[jid]) - 1, kind, axis,
                _floats(placement.rotation.reshape(9)), _floats(placement.translation)))
        frame = self.model.frames[self.frame_id]
        return KinematicChain(
            group=self.group, joints=tuple(joints),
            jvector_to_model=tuple(int(i) for i in self._perm),
            tcp_link=self.tcp_link, tcp_joint=int(frame.parentJoint) - 1,
            tcp_rotation=_floats(frame.placement.rotation.reshape(9)),
            tcp_translation=_floats(frame.placement.translation),
            lower=_floats(self.lower), upper=_floats(self.upper),
            restart_seeds=tuple(_floats(q) for q in self._restart_seeds),
            continuous=tuple(bool(c) for c in self.continuous),
            max_iterations=self.max_iterations, pull_gain=self.pull_gain,
            damping_gain=self.damping_gain, max_step=self.max_step)


@attrs.frozen
class ChainJoint:
    """One joint of a reduced chain model, in model order: its `parent` (the index of the
    previous joint of the model, -1 for the base frame), its kind ("revolute" or
    "prismatic") and unit `axis` in its own frame, and its placement in the parent joint's
    frame: a row-major rotation (9 numbers) and a translation (metres)."""

    name: str
    parent: int
    kind: str
    axis: tuple[float, float, float]
    rotation: tuple[float, ...]
    translation: tuple[float, ...]


@attrs.frozen
class KinematicChain:
    """A `ChainKinematics` as data (`chain_description`): the joints in model order (fixed
    joints merged into the placements, joints outside the group locked at their start
    value), `jvector_to_model[k]` the model index of JVector joint k, the TCP frame (parent
    joint and placement), the limits and restart seeds in JVector order (SI), the tuning."""

    group: str
    joints: tuple[ChainJoint, ...]
    jvector_to_model: tuple[int, ...]
    tcp_link: str
    tcp_joint: int
    tcp_rotation: tuple[float, ...]
    tcp_translation: tuple[float, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    restart_seeds: tuple[tuple[float, ...], ...]
    continuous: tuple[bool, ...]  # JVector order: the answer is the turn nearest the seed's
    max_iterations: int
    pull_gain: float
    damping_gain: float
    max_step: float


_ALIGNED_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _joint_kind(shortname: str, joint: pin.JointModel) -> tuple[str, tuple[float, float, float]]:
    """The kind and axis of a one-variable pinocchio joint (ValueError for another)."""
    for prefix, kind in (("JointModelR", "revolute"), ("JointModelP", "prismatic")):
        aligned = shortname.removeprefix(prefix)
        if aligned in _ALIGNED_AXES:
            return kind, _ALIGNED_AXES[aligned]
    # A continuous joint (pinocchio's unbounded revolute, configured by cos and sin) is a
    # revolute joint for the port: the IK iterates on its angle like any other.
    unbounded = shortname.removeprefix("JointModelRUB")
    if unbounded in _ALIGNED_AXES:
        return "revolute", _ALIGNED_AXES[unbounded]
    if shortname in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned",
                     "JointModelRevoluteUnboundedUnaligned"):
        kind = "revolute" if "Revolute" in shortname else "prismatic"
        x, y, z = (float(v) for v in joint.extract().axis)
        return kind, (x, y, z)
    raise ValueError(f"a {shortname} joint has no port to the C++ kinematics")


def _floats(values: FloatArray) -> tuple[float, ...]:
    return tuple(float(v) for v in np.asarray(values, dtype=float).reshape(-1))



def _set_angle(q: FloatArray, joint: pin.JointModel, value: float) -> None:
    """Write one joint's value into a full configuration vector: the value of a one-value
    joint, (cos, sin) of a continuous one; other joints (planar, floating) keep theirs."""
    if joint.nq == 1:
        q[joint.idx_q] = value
    elif joint.nq == 2 and joint.nv == 1:
        q[joint.idx_q] = math.cos(value)
        q[joint.idx_q + 1] = math.sin(value)


def _step(jac: FloatArray, e: FloatArray, damping: float, pull: FloatArray) -> FloatArray:
    """The damped least-squares step toward `e`, plus `pull` projected into the null space."""
    solved = np.linalg.solve(jac @ jac.T + damping * _EYE6, np.column_stack((e, jac)))
    dq: FloatArray = jac.T @ solved[:, 0]
    dq += pull - jac.T @ (solved[:, 1:] @ pull)
    return dq


_EYE6 = np.eye(6)


def _score(result: IkResult) -> tuple[bool, float]:
    return (not result.ok, result.position_error_m + 0.1 * result.orientation_error_rad)
