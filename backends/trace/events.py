"""What the interpreter yields to its executor (the runner), and the requests it waits on.

The interpreter is a generator (`interpreter.Events`). Most items are *events*: the executor
acts on them and sends nothing back (a motion is queued, a sync barrier set, a line printed).
A `Request` (a getter or `locate`, docs/language.md B5-B6) is answered: the executor sends the
value back with `generator.send(value)`, and the interpreter goes on with it. Sending nothing
(`next`) to a request is a protocol error the interpreter reports as an `internal` error.
"""

from __future__ import annotations

import math
from typing import TypeAlias

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.ir.program import GetterKind, Loc, MotionKind, SetterKind
from rdsl.ir.transformation import Transformation
from rdsl.ir.values import describe
from rdsl.ir.vectors import CVectorValue, JVectorValue


@attrs.frozen
class MotionEvent:
    """A motion queued on `component`. `target` is what the robot must reach: a CVector mapped
    by `transformation`, a JVector, or None for a named `state`; `written_target` is the value
    before the transformation. For `moveRelative`, `target` is the tool-frame displacement d
    (not mapped: B3 maps the end pose, which the runner computes). `vias` are the mapped via
    points of `moveVia`/`moveArc`; `force` the newtons of a `contactMove` (None: the
    component's `setMaxForce` value)."""

    component: str
    kind: MotionKind
    joints: tuple[str, ...]
    target: CVectorValue | JVectorValue | None
    written_target: CVectorValue | JVectorValue | None
    transformation: Transformation
    state: str | None
    loc: Loc
    calls: tuple[int, ...] = ()  # lines of the calls it was issued in, innermost first
    vias: tuple[CVectorValue, ...] = ()
    force: float | None = None
    written_vias: tuple[CVectorValue, ...] = ()  # the vias before the transformation

    def describe(self) -> str:
        """The motion as the program wrote it, for messages: `left_arm.moveTo([0.4 ...])`."""
        if self.kind == "state":
            return f"{self.component}.{self.state}()"
        if self.kind == "follow":
            return f"the follow motion of {self.component}"
        written = "?" if self.written_target is None else describe(self.written_target)
        arguments = [describe(v) for v in self.written_vias] + [written]
        if self.force is not None:
            arguments.append(f"{self.force:g}")
        return f"{self.component}.{self.kind}({', '.join(arguments)})"


@attrs.frozen
class SyncEvent:
    """`sync [components] after [after]`; `after` None: the same as `components` (A9)."""

    components: tuple[str, ...]
    loc: Loc
    after: tuple[str, ...] | None = None


@attrs.frozen
class SetterEvent:
    """`component.setSpeed/setMaxForce/setTool(value)` (B6): queued in order, no time."""

    component: str
    kind: SetterKind
    value: float | CVectorValue
    loc: Loc


@attrs.frozen
class BlockEvent:
    """Entry (`entering`) or exit of a `follows` block (`components` = (follower, master))
    or a `together` block (`components` = its list) (B4)."""

    kind: str  # "follows" | "together"
    components: tuple[str, ...]
    entering: bool
    loc: Loc


@attrs.frozen
class PrintEvent:
    """`print(...)` (B7): `text` is the line without the clock prefix."""

    text: str
    loc: Loc


@attrs.frozen
class IterationEvent:
    """Iteration `index` (from 0) of the loop at `loc` begins; `count` None: a `repeat`
    forever or a `while` (whose end is not known in advance).

    Everything issued between iteration k and k + 1 of one loop is that loop's k-th body."""

    loc: Loc
    count: int | None
    index: int
    loop: str = "repeat"  # "repeat" | "while"

    @property
    def forever(self) -> bool:
        return self.count is None

    @property
    def remaining(self) -> float:
        """Iterations still to come after this one (infinite for a `repeat` forever)."""
        return math.inf if self.count is None else self.count - self.index - 1


@attrs.frozen
class WarningEvent:
    diagnostic: Diagnostic


@attrs.frozen
class GetterRequest:
    """`component.kind()` (B6): the executor answers after the component's queued motions
    (getPosition: a CVector in the frame of `transformation`, i.e. E⁻¹ of the TCP pose;
    getJoints: a JVector; contact/holding: a bool)."""

    component: str
    kind: GetterKind
    transformation: Transformation
    loc: Loc


@attrs.frozen
class LocateRequest:
    """`locate(object)` (B5): the executor answers E⁻¹(the object's pose) as a CVector once
    every queued motion has finished."""

    object: str
    transformation: Transformation
    loc: Loc


Request: TypeAlias = GetterRequest | LocateRequest
Event: TypeAlias = (
    MotionEvent | SyncEvent | SetterEvent | BlockEvent | PrintEvent | IterationEvent
    | WarningEvent | GetterRequest | LocateRequest
)
