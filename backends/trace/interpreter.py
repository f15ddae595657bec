"""The reference interpreter of LANGUAGE.md A9 over the lowered program form.

`program_events(program)` is a generator: it runs the program and yields, in program order,
what an executor must act on — a `MotionEvent` per queued motion, a `SyncEvent` per barrier,
an `IterationEvent` at the start of every `repeat` iteration (so a consumer can cut a
`repeat` forever at its time limit simply by closing the generator) and a `WarningEvent` for
run-time warnings. Issuing never waits in Part A, so the executor's reply (`send`) is
ignored; Part B's getters will yield a query event and receive the value through `send`.

Semantics implemented here: variables live in frames keyed by `VarId` (a fresh frame per
call; globals readable and assignable from functions); `int` widens to `float` where the
declared type is float; `repeat (n)` with n >= 0; the transformation context is dynamic: a
`transform` block runs its body under `current << block`, and a called function inherits the
caller's current transformation. Cartesian targets are mapped by it; joint targets are not.
Run-time errors raise `RunError` with a `FILE:LINE:COL` diagnostic.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Generator, Iterator
from typing import Literal, TypeAlias, cast

import attrs
from rdsl.ast_spec.source import Diagnostic, warning
from rdsl.backends import lowered as ir
from rdsl.backends.lowered import CVectorValue, JVectorValue, Loc, TypeName, VarId
from rdsl.backends.trace.errors import RunError, run_error, span_of
from rdsl.backends.trace.values import (
    EvaluationError,
    Value,
    binary,
    compose,
    describe,
    length,
    negate,
    type_of,
    widen,
)
from rdsl.robots import transformation as tf
from rdsl.robots.transformation import Transformation

MAX_CALL_DEPTH = 100
"""Calls nested deeper than this stop the run (unbounded recursion; Part A has no `if`)."""


@attrs.frozen
class MotionEvent:
    """A motion queued on `component`. `target` is what the robot must reach: a CVector mapped
    by `transformation`, a JVector, or None for a named `state`; `written_target` is the value
    before the transformation."""

    component: str
    kind: Literal["moveTo", "state"]
    joints: tuple[str, ...]
    target: CVectorValue | JVectorValue | None
    written_target: CVectorValue | JVectorValue | None
    transformation: Transformation
    state: str | None
    loc: Loc

    def describe(self) -> str:
        """The motion as the program wrote it, for messages: `left_arm.moveTo([0.4 ...])`."""
        if self.kind == "state":
            return f"{self.component}.{self.state}()"
        written = "?" if self.written_target is None else describe(self.written_target)
        return f"{self.component}.moveTo({written})"


@attrs.frozen
class SyncEvent:
    components: tuple[str, ...]
    loc: Loc


@attrs.frozen
class IterationEvent:
    """Iteration `index` (from 0) of the `repeat` at `loc` begins; `count` None: forever.

    Everything issued between iteration k and k + 1 of one loop is that loop's k-th body."""

    loc: Loc
    count: int | None
    index: int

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


Event: TypeAlias = MotionEvent | SyncEvent | IterationEvent | WarningEvent
Events: TypeAlias = Generator[Event, object, None]


@attrs.frozen
class _Returned:
    value: Value


_Stmts: TypeAlias = Generator[Event, object, _Returned | None]
"""Running statements: their events; a `_Returned` when a `return` ran."""


class _Frame:
    """The variables of one call (or of the top level), with the globals behind them."""

    def __init__(self, globals_: dict[VarId, Value] | None, global_ids: frozenset[VarId]):
        self.values: dict[VarId, Value] = {}
        self.globals = self.values if globals_ is None else globals_
        self.global_ids = global_ids

    def read(self, var: VarId) -> Value | None:
        if var in self.values:
            return self.values[var]
        return self.globals.get(var)

    def write(self, var: VarId, value: Value) -> None:
        target = self.globals if var in self.global_ids and var not in self.values else self.values
        target[var] = value

    def declare(self, var: VarId, value: Value | None) -> None:
        if value is None:
            self.values.pop(var, None)  # a fresh scope: no value until assigned
        else:
            self.values[var] = value


@attrs.define
class _Cursor:
    """The statement running now (one per run), to place an error the stack cannot."""

    loc: Loc = Loc(1, 1)


@attrs.frozen
class _Env:
    frame: _Frame
    transformation: Transformation
    depth: int
    cursor: _Cursor


def _walk(stmts: tuple[ir.Stmt, ...]) -> Iterator[ir.Stmt]:
    for s in stmts:
        yield s
        if isinstance(s, ir.Repeat | ir.Transform):
            yield from _walk(s.body)


def has_forever_repeat(program: ir.Program) -> bool:
    """Whether a `repeat` without count occurs anywhere (top level or a function)."""
    bodies = [program.body, *(f.body for f in program.functions.values())]
    return any(isinstance(s, ir.Repeat) and s.count is None for b in bodies for s in _walk(b))


class Interpreter:
    """Runs one lowered program; `events()` is the generator described in the module doc."""

    def __init__(self, program: ir.Program) -> None:
        self.program = program
        self.global_ids = frozenset(s.var for s in _walk(program.body) if isinstance(s, ir.Declare))
        types: dict[VarId, TypeName] = {}
        for body in [program.body, *(f.body for f in program.functions.values())]:
            types.update({s.var: s.type for s in _walk(body) if isinstance(s, ir.Declare)})
        for f in program.functions.values():
            types.update({p.var: p.type for p in f.params})
        self.var_types = types

    def _error(self, loc: Loc, code: str, message: str) -> RunError:
        return run_error(self.program.file, loc, code, message)

    def events(self) -> Events:
        env = _Env(_Frame(None, self.global_ids), tf.IDENTITY, 0, _Cursor())
        try:
            yield from self._block(self.program.body, env)
        except RecursionError:  # deep nesting of calls, blocks and expressions together
            raise self._error(env.cursor.loc, "nesting-too-deep",
                              "calls, blocks and expressions nest too deeply to run here "
                              "(unbounded recursion?)") from None

    # --- statements ----------------------------------------------------------------------

    def _block(self, stmts: tuple[ir.Stmt, ...], env: _Env) -> _Stmts:
        for stmt in stmts:
            returned = yield from self._stmt(stmt, env)
            if returned is not None:
                return returned
        return None

    def _stmt(self, stmt: ir.Stmt, env: _Env) -> _Stmts:
        env.cursor.loc = stmt.loc
        match stmt:
            case ir.Declare(var=var, type=type_, init=init):
                value = None if init is None else widen((yield from self._eval(init, env)), type_)
                env.frame.declare(var, value)
            case ir.Assign(var=var, value=expr):
                value = yield from self._eval(expr, env)
                env.frame.write(var, widen(value, self.var_types.get(var, type_of(value))))
            case ir.Call(function=fid, arguments=args, loc=loc):
                yield from self._call(fid, args, env, loc)
            case ir.Motion():
                yield (yield from self._motion(stmt, env))
            case ir.Sync(components=components, loc=loc):
                yield SyncEvent(components, loc)
            case ir.Repeat():
                return (yield from self._repeat(stmt, env))
            case ir.Transform(transformation=expr, body=body, loc=loc):
                inner = yield from self._eval(expr, env)
                if not isinstance(inner, Transformation):
                    raise self._error(loc, "type-mismatch",
                                      f"transform needs a Transformation, got {describe(inner)}")
                try:
                    current = compose(env.transformation, inner)
                except EvaluationError as err:
                    raise self._error(loc, err.code, err.message) from None
                nested = attrs.evolve(env, transformation=current)
                return (yield from self._block(body, nested))
            case ir.Return(value=expr):
                return _Returned((yield from self._eval(expr, env)))
        return None

    def _motion(self, m: ir.Motion, env: _Env) -> Generator[Event, object, MotionEvent]:
        written: CVectorValue | JVectorValue | None = None
        target: CVectorValue | JVectorValue | None = None
        if m.kind == "moveTo":
            if m.target is None:
                raise self._error(m.loc, "missing-target", f"{m.component}.moveTo has no target")
            value = yield from self._eval(m.target, env)
            if isinstance(value, CVectorValue):
                mapped = value if env.transformation is tf.IDENTITY else tf.apply_cvector(
                    env.transformation, value)
                written, target = value, mapped
            elif isinstance(value, JVectorValue):
                written = target = value  # joint targets are not transformed (A5)
            else:
                raise self._error(m.loc, "type-mismatch",
                                  f"{m.component}.moveTo needs a CVector or a JVector, "
                                  f"got {describe(value)}")
        return MotionEvent(m.component, m.kind, m.joints, target, written, env.transformation,
                           m.state, m.loc)

    def _repeat(self, r: ir.Repeat, env: _Env) -> _Stmts:
        count_expr, count = r.count, None
        if count_expr is not None:
            value = yield from self._eval(count_expr, env)
            if not isinstance(value, int):
                raise self._error(count_expr.loc, "type-mismatch",
                                  f"a repeat count must be an int, got {describe(value)}")
            if value < 0:
                raise self._error(count_expr.loc, "negative-repeat-count",
                                  f"the repeat count is {value}; it must be >= 0")
            count = value
        indices = itertools.count() if count is None else range(count)
        for index in indices:
            yield IterationEvent(r.loc, count, index)
            returned = yield from self._block(r.body, env)
            if returned is not None:
                return returned
        return None

    def _call(self, fid: str, args: tuple[ir.Expr, ...], env: _Env,
              loc: Loc) -> Generator[Event, object, Value | None]:
        function = self.program.functions.get(fid)
        if function is None:
            raise self._error(loc, "unknown-function", f"no function '{fid}' in the program")
        if env.depth >= MAX_CALL_DEPTH:
            raise self._error(loc, "call-depth",
                              f"calls of '{function.name}' nest deeper than {MAX_CALL_DEPTH} "
                              "(unbounded recursion)")
        if len(args) != len(function.params):
            raise self._error(loc, "arity", f"'{function.name}' takes {len(function.params)} "
                              f"arguments, got {len(args)}")
        frame = _Frame(env.frame.globals, self.global_ids)
        for param, arg in zip(function.params, args, strict=True):
            frame.declare(param.var, widen((yield from self._eval(arg, env)), param.type))
        returned = yield from self._block(function.body,
                                          attrs.evolve(env, frame=frame, depth=env.depth + 1))
        if function.return_type == "void":
            return None
        if returned is None:
            raise self._error(loc, "missing-return",
                              f"'{function.name}' ended without returning a value")
        return widen(returned.value, function.return_type)

    # --- expressions ---------------------------------------------------------------------

    def _eval(self, e: ir.Expr, env: _Env) -> Generator[Event, object, Value]:
        try:
            return (yield from self._eval_unchecked(e, env))
        except EvaluationError as err:
            raise self._error(e.loc, err.code, err.message) from None

    def _numbers(self, exprs: tuple[ir.Expr, ...], env: _Env,
                 what: str) -> Generator[Event, object, tuple[float, ...]]:
        values: list[float] = []
        for x in exprs:
            v = yield from self._eval(x, env)
            if not isinstance(v, int | float):
                raise self._error(x.loc, "type-mismatch",
                                  f"a {what} element must be a number, got {describe(v)}")
            values.append(float(v))
        return tuple(values)

    def _eval_unchecked(self, e: ir.Expr, env: _Env) -> Generator[Event, object, Value]:
        match e:
            case ir.Const(value=value):
                return cast(Value, value)  # lowering puts only run-time values in a Const
            case ir.VarRef(var=var, name=name, loc=loc):
                found = env.frame.read(var)
                if found is None:
                    raise self._error(loc, "read-before-assignment",
                                      f"variable '{name}' is read before it has a value")
                return found
            case ir.Unary(operand=operand):
                return negate((yield from self._eval(operand, env)))
            case ir.Binary(op=op, left=left, right=right):
                a = yield from self._eval(left, env)
                b = yield from self._eval(right, env)
                return binary(op, a, b)
            case ir.MakeCVector(elements=elements, loc=loc):
                values = yield from self._numbers(elements, env, "CVector")
                if len(values) != 6:
                    raise self._error(loc, "vector-length",
                                      f"a CVector has 6 elements, got {len(values)}")
                return CVectorValue(values)
            case ir.MakeJVector(elements=elements):
                return JVectorValue((yield from self._numbers(elements, env, "JVector")))
            case ir.MakeTransformation(kind=kind, argument=argument, loc=loc):
                arg = None if argument is None else (yield from self._eval(argument, env))
                if kind == "Translate" and isinstance(arg, CVectorValue) \
                        and tf.translate_has_angles(arg):
                    span = span_of(self.program.file, loc)
                    yield WarningEvent(warning(span, "translate-angles",
                                               f"{tf.TRANSLATE_ANGLES_WARNING}: {describe(arg)}"))
                try:
                    return tf.construct(kind, arg)
                except ValueError as err:
                    code = "scale-not-positive" if kind == "Scale" else "bad-transformation"
                    raise self._error(loc, code, str(err)) from None
            case ir.CallValue(function=fid, arguments=args, loc=loc):
                value = yield from self._call(fid, args, env, loc)
                if value is None:
                    raise self._error(loc, "void-value", f"'{fid}' returns no value")
                return value
            case ir.Length(argument=argument):
                return length((yield from self._eval(argument, env)))
        raise self._error(e.loc, "internal", f"unknown lowered expression {type(e).__name__}")


def program_events(program: ir.Program) -> Events:
    """The events of running `program`, in program order (see the module docstring)."""
    return Interpreter(program).events()
