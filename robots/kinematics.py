"""Forward and inverse kinematics of one component's chain, with pinocchio.

`ChainKinematics(robot, group)` builds, once, a pinocchio model reduced to the group's
actuated joints (every other joint locked at its start-state value) and the group's tool
centre point frame (docs/language.md A4). Poses are 4x4 homogeneous matrices of the TCP in the
robot's base frame (the URDF root link), joint vectors are numpy arrays in the group's JVector
order, SI units.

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


class ChainKinematics:
    """FK and IK of one group's tool centre point; build once per group and reuse.

    Raises ValueError for a group without a TCP, `RobotLoadError` if pinocchio rejects the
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
        g = robot.groups[group]
        if g.tcp_link is None:
            raise ValueError(f"group {group!r} has no tool centre point (not a single chain)")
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
            if name in start and full.joints[jid].nq == 1:
                q_ref[full.joints[jid].idx_q] = start[name]
        keep = set(g.joints)
        lock = [jid for jid in range(1, full.njoints) if full.names[jid] not in keep]
        self.model = pin.buildReducedModel(full, lock, q_ref) if lock else full
        self.data = self.model.createData()
        order = [self.model.names[jid] for jid in range(1, self.model.njoints)]
        if sorted(order) != sorted(g.joints) or self.model.nq != len(g.joints):
            raise ValueError(f"group {group!r}: joints {g.joints} are not all 1-DoF URDF joints")
        # pinocchio orders joints depth first, as the group does for a chain; map anyway.
        self._perm = np.array([order.index(j) for j in g.joints])
        self.group = group
        self.joint_names: tuple[str, ...] = g.joints
        self.tcp_link: str = g.tcp_link
        self.frame_id = self.model.getFrameId(g.tcp_link)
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
        out = np.empty(self.dof)
        out[self._perm] = q
        return out

    def fk(self, q: Sequence[float] | FloatArray) -> FloatArray:
        """The TCP pose (4x4) in the base frame for joint values `q` (JVector order, SI)."""
        qp = self._to_pin(np.asarray(q, dtype=float))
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
        return attrs.evolve(best, iterations=total)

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
        for iteration in range(1, self.max_iterations + 1):
            jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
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
    if shortname in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        kind = "revolute" if "Revolute" in shortname else "prismatic"
        x, y, z = (float(v) for v in joint.extract().axis)
        return kind, (x, y, z)
    raise ValueError(f"a {shortname} joint has no port to the C++ kinematics")


def _floats(values: FloatArray) -> tuple[float, ...]:
    return tuple(float(v) for v in np.asarray(values, dtype=float).reshape(-1))

def _step(jac: FloatArray, e: FloatArray, damping: float, pull: FloatArray) -> FloatArray:
    """The damped least-squares step toward `e`, plus `pull` projected into the null space."""
    solved = np.linalg.solve(jac @ jac.T + damping * _EYE6, np.column_stack((e, jac)))
    dq: FloatArray = jac.T @ solved[:, 0]
    dq += pull - jac.T @ (solved[:, 1:] @ pull)
    return dq


_EYE6 = np.eye(6)


def _score(result: IkResult) -> tuple[bool, float]:
    return (not result.ok, result.position_error_m + 0.1 * result.orientation_error_rad)
