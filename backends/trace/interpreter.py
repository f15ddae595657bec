"""The reference interpreter of docs/language.md A9 and Part B over the lowered program form.

`program_events(program)` is a generator: it runs the program and yields, in program order,
what an executor must act on (events.py): a `MotionEvent` per queued motion, a `SyncEvent`
per barrier, a `SetterEvent` per setter, a `BlockEvent` at the entry and exit of `follows`
and `together`, a `PrintEvent` per `print`, an `IterationEvent` at the start of every
`repeat` or `while` iteration (so a consumer can cut a loop at its time limit simply by
closing the generator), a `WarningEvent` for run-time warnings — and a `GetterRequest` or
`LocateRequest` for each getter and `locate`, whose value the executor sends back
(`generator.send(value)`, README "The online protocol"). After an event the reply is
ignored.

Semantics implemented here: variables live in frames keyed by `VarId` (a fresh frame per
call; globals readable and assignable from functions); `int` widens to `float` where the
declared type is float; `repeat (n)` with n >= 0; `if`/`while` conditions must be bools,
`&&`/`||` short-circuit, comparisons widen ints; a dispatch evaluates its receiver once and
runs the case of its concrete component; the transformation context is dynamic: a
`transform` block runs its body under `current << block`, and a called function inherits the
caller's current transformation. Cartesian targets and vias are mapped by it; joint targets
and moveRelative's tool-frame displacement are not.
Each motion carries the lines of the calls it was issued in, innermost first (`calls`), so
a timeline can label it `L18 ← L30`.
Run-time errors raise `RunError` with a `FILE:LINE:COL` diagnostic; one inside a function
gets a note per call it happened inside, innermost first (`in reach (on left_arm), called at
line 15:1`), also when the consumer throws it back in at the event that caused it (the runner
does so for its own errors at an event). Expressions are evaluated with an explicit stack, so
only calls (at most MAX_CALL_DEPTH deep), `&&`/`||`, dispatches and nested blocks use
Python's stack.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Generator
from typing import TypeAlias, TypeVar, cast

import attrs

from rdsl.ast_spec.source import warning
from rdsl.backends.errors import RunError, call_note, compress_call_notes, run_error, span_of
from rdsl.backends.trace.events import (
    BlockEvent,
    Event,
    GetterRequest,
    IterationEvent,
    LocateRequest,
    MotionEvent,
    PrintEvent,
    SetterEvent,
    SyncEvent,
    WarningEvent,
)
from rdsl.backends.trace.printing import print_line
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.program import Loc, TypeName, VarId
from rdsl.ir.transformation import Transformation
from rdsl.ir.values import (
    EvaluationError,
    Value,
    binary,
    compose,
    describe,
    length,
    negate,
    widen,
)
from rdsl.ir.vectors import ComponentValue, CVectorValue, JVectorValue, ObjectValue
from rdsl.ir.walk import bodies, statements

__all__ = ["Events", "Interpreter", "IterationEvent", "MotionEvent", "SyncEvent",
           "program_events"]

_T = TypeVar("_T")

MAX_CALL_DEPTH = 100
"""Calls nested deeper than this stop the run (unbounded recursion; Part A has no `if`)."""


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
    calls: tuple[int, ...] = ()  # lines of the calls being run, innermost first


class Interpreter:
    """Runs one lowered program; `events()` is the generator described in the module doc."""

    def __init__(self, program: ir.Program) -> None:
        self.program = program
        self.global_ids = frozenset(
            s.var for s in statements(program.body) if isinstance(s, ir.Declare))
        types: dict[VarId, TypeName] = {}
        for body in bodies(program):
            types.update({s.var: s.type for s in statements(body) if isinstance(s, ir.Declare)})
        for f in program.functions.values():
            types.update({p.var: p.type for p in f.params})
        self.var_types = types

    def _error(self, loc: Loc, code: str, message: str) -> RunError:
        return run_error(self.program.file, loc, code, message)

    def events(self) -> Events:
        env = _Env(_Frame(None, self.global_ids), tf.IDENTITY, 0, _Cursor())
        try:
            yield from self._block(self.program.body, env)
        except RecursionError:  # deep nesting of calls and blocks together (not expressions)
            raise self._error(env.cursor.loc, "nesting-too-deep",
                              "calls, blocks and expressions nest too deeply to run here "
                              "(unbounded recursion?)") from None
        except RunError as err:  # each call it left added a note: make the chain readable
            raise err.with_notes(compress_call_notes(err.diagnostic.notes)) from None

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
                declared = self.var_types.get(var)
                env.frame.write(var, value if declared is None else widen(value, declared))
            case ir.Call(function=fid, arguments=args, loc=loc):
                yield from self._call(fid, args, env, loc)
            case ir.Motion():
                yield (yield from self._motion(stmt, env))
            case ir.Sync(components=components, loc=loc, after=after):
                yield SyncEvent(components, loc, after)
            case ir.Repeat():
                return (yield from self._repeat(stmt, env))
            case ir.While():
                return (yield from self._while(stmt, env))
            case ir.If(branches=branches, orelse=orelse):
                for condition, block in branches:
                    if (yield from self._condition(condition, env, "if")):
                        return (yield from self._block(block, env))
                return (yield from self._block(orelse, env))
            case ir.Follows(follower=follower, master=master, body=body, loc=loc):
                return (yield from self._coordinated("follows", (follower, master), body,
                                                     env, loc))
            case ir.Together(components=components, body=body, loc=loc):
                return (yield from self._coordinated("together", components, body, env, loc))
            case ir.Setter():
                yield (yield from self._setter(stmt, env))
            case ir.Print(arguments=args, loc=loc):
                values: list[object] = []
                for arg in args:
                    values.append((yield from self._eval(arg, env)))
                yield PrintEvent(print_line(values), loc)
            case ir.Dispatch(receiver=receiver, cases=cases, loc=loc):
                chosen = yield from self._case(receiver, cases, env, loc)
                return (yield from self._block(chosen, env))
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

    def _condition(self, e: ir.Expr, env: _Env, what: str) -> Generator[Event, object, bool]:
        value = yield from self._eval(e, env)
        if not isinstance(value, bool):
            raise self._error(e.loc, "type-mismatch",
                              f"the condition of {what} must be a bool, got {describe(value)}")
        return value

    def _case(self, receiver: ir.Expr, cases: tuple[tuple[str, _T], ...], env: _Env,
              loc: Loc) -> Generator[Event, object, _T]:
        """The case of a dispatch whose component the receiver's value names."""
        value = yield from self._eval(receiver, env)
        if not isinstance(value, ComponentValue):
            raise self._error(receiver.loc, "type-mismatch",
                              f"a call needs a component as receiver, got {describe(value)}")
        for name, case in cases:
            if name == value.name:
                return case
        raise self._error(loc, "internal",
                          f"no case for component {value.name} (a bug in lowering)")

    def _coordinated(self, kind: str, components: tuple[str, ...],
                     body: tuple[ir.Stmt, ...], env: _Env, loc: Loc) -> _Stmts:
        """A `follows` or `together` block between its entry and exit events (B4)."""
        yield BlockEvent(kind, components, True, loc)
        returned = yield from self._block(body, env)
        yield BlockEvent(kind, components, False, loc)
        return returned

    def _setter(self, s: ir.Setter, env: _Env) -> Generator[Event, object, SetterEvent]:
        value = yield from self._eval(s.value, env)
        if s.kind == "setTool":
            if not isinstance(value, CVectorValue):
                raise self._error(s.value.loc, "type-mismatch",
                                  f"setTool needs a CVector, got {describe(value)}")
            return SetterEvent(s.component, s.kind, value, s.loc)
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise self._error(s.value.loc, "type-mismatch",
                              f"{s.kind} needs a number, got {describe(value)}")
        number = float(value)
        if s.kind == "setSpeed" and not 0.0 < number <= 1.0:
            raise self._error(s.value.loc, "setter-range",
                              f"{s.component}.setSpeed({number:g}): the speed factor must be "
                              "in (0, 1]")
        if s.kind == "setMaxForce" and not (number > 0.0 and math.isfinite(number)):
            raise self._error(s.value.loc, "setter-range",
                              f"{s.component}.setMaxForce({number:g}): the force must be a "
                              "finite number of newtons > 0")
        return SetterEvent(s.component, s.kind, number, s.loc)

    def _cartesian(self, e: ir.Expr, m: ir.Motion,
                   env: _Env) -> Generator[Event, object, CVectorValue]:
        value = yield from self._eval(e, env)
        if not isinstance(value, CVectorValue):
            raise self._error(e.loc, "type-mismatch",
                              f"{m.component}.{m.kind} needs a CVector, got {describe(value)}")
        return value

    def _map(self, value: CVectorValue, env: _Env) -> CVectorValue:
        if env.transformation is tf.IDENTITY:
            return value
        return tf.apply_cvector(env.transformation, value)

    def _motion(self, m: ir.Motion, env: _Env) -> Generator[Event, object, MotionEvent]:
        written: CVectorValue | JVectorValue | None = None
        target: CVectorValue | JVectorValue | None = None
        vias: list[CVectorValue] = []
        written_vias: list[CVectorValue] = []
        force: float | None = None
        if m.kind != "state" and m.target is None:
            raise self._error(m.loc, "missing-target", f"{m.component}.{m.kind} has no target")
        if m.kind == "moveTo":
            assert m.target is not None
            value = yield from self._eval(m.target, env)
            if isinstance(value, CVectorValue):
                written, target = value, self._map(value, env)
            elif isinstance(value, JVectorValue):
                written = target = value  # joint targets are not transformed (A5)
            else:
                raise self._error(m.loc, "type-mismatch",
                                  f"{m.component}.moveTo needs a CVector or a JVector, "
                                  f"got {describe(value)}")
        elif m.kind != "state":
            assert m.target is not None
            for via in m.vias:  # the vias come first in the source
                written_vias.append((yield from self._cartesian(via, m, env)))
                vias.append(self._map(written_vias[-1], env))
            written = yield from self._cartesian(m.target, m, env)
            # moveRelative's displacement is in the untransformed tool frame (B3)
            target = written if m.kind == "moveRelative" else self._map(written, env)
            if m.force is not None:
                value = yield from self._eval(m.force, env)
                if not isinstance(value, int | float) or isinstance(value, bool):
                    raise self._error(m.force.loc, "type-mismatch",
                                      f"a contact force must be a number, got {describe(value)}")
                force = float(value)
                if not (force > 0 and math.isfinite(force)):
                    raise self._error(m.force.loc, "setter-range",
                                      f"the contact force {force:g} must be a finite number "
                                      "of newtons > 0")
        return MotionEvent(m.component, m.kind, m.joints, target, written, env.transformation,
                           m.state, m.loc, env.calls, tuple(vias), force,
                           tuple(written_vias))

    def _repeat(self, r: ir.Repeat, env: _Env) -> _Stmts:
        count_expr, count = r.count, None
        if count_expr is not None:
            value = yield from self._eval(count_expr, env)
            if not isinstance(value, int) or isinstance(value, bool):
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

    def _while(self, w: ir.While, env: _Env) -> _Stmts:
        """`while c` + block: an `IterationEvent` (count None) before each run of the body,
        so the runner watches it as a `repeat` forever (idle loops, the time limit)."""
        for index in itertools.count():
            env.cursor.loc = w.loc
            if not (yield from self._condition(w.condition, env, "while")):
                return None
            yield IterationEvent(w.loc, None, index, "while")
            returned = yield from self._block(w.body, env)
            if returned is not None:
                return returned
        return None  # pragma: no cover (itertools.count never ends)

    def _callee(self, fid: str, args: tuple[ir.Expr, ...], env: _Env, loc: Loc) -> ir.Function:
        """The function a call at `loc` runs, once it is known the call may run."""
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
        return function

    def _call(self, fid: str, args: tuple[ir.Expr, ...], env: _Env,
              loc: Loc) -> Generator[Event, object, Value | None]:
        """A call statement: check the call, evaluate the arguments in order, run it."""
        function = self._callee(fid, args, env, loc)
        arguments: list[Value] = []
        for arg in args:
            arguments.append((yield from self._eval(arg, env)))
        return (yield from self._run_call(function, arguments, env, loc))

    def _run_call(self, function: ir.Function, arguments: list[Value], env: _Env,
                  loc: Loc) -> Generator[Event, object, Value | None]:
        """Run `function` called at `loc` with the arguments' values; its returned value.

        A run-time error inside the body (also one a consumer throws in at an event the
        body issued) leaves with a note naming this call, so the chain of calls reads
        innermost first."""
        frame = _Frame(env.frame.globals, self.global_ids)
        for param, value in zip(function.params, arguments, strict=True):
            frame.declare(param.var, widen(value, param.type))
        inner = attrs.evolve(env, frame=frame, depth=env.depth + 1,
                             calls=(loc.line, *env.calls))
        try:
            returned = yield from self._block(function.body, inner)
        except RunError as err:
            raise err.with_note(call_note(function.name, function.component, loc)) from None
        if function.return_type == "void":
            return None
        if returned is None:
            raise self._error(loc, "missing-return",
                              f"'{function.name}' ended without returning a value")
        return widen(returned.value, function.return_type)

    # --- expressions ---------------------------------------------------------------------

    def _eval(self, e: ir.Expr, env: _Env) -> Generator[Event, object, Value]:
        """The value of `e`, with an explicit stack instead of Python recursion per level.

        Work items (an expression to visit, `_Combine`, `_CheckNumber`) are popped from
        `tasks`; finished values wait on `values`. Operands run left to right, each vector
        element is checked right after it is evaluated, and an `EvaluationError` of one node
        is reported at that node's position: the order of errors and events is that of
        evaluating the tree recursively. Only a call inside the expression recurses (into
        `_run_call`)."""
        if isinstance(e, _LEAVES):  # the most common case, without the stack
            return self._leaf(e, env)
        tasks: list[_Task] = [e]
        values: list[Value] = []
        while tasks:
            task = tasks.pop()
            if isinstance(task, _SPECIAL):
                values.append((yield from self._special(task, env)))
            elif not isinstance(task, _WORK):
                self._visit(task, env, tasks, values)
            elif isinstance(task, _CheckNumber):
                values.append(self._number(values.pop(), task.expr, task.what))
            else:
                node = task.expr
                operands = _pop(values, task.operands)
                try:
                    if isinstance(node, _EFFECTS):
                        values.append((yield from self._combine_effects(node, operands, env)))
                    else:
                        values.append(self._combine(node, operands))
                except EvaluationError as err:
                    raise self._error(node.loc, err.code, err.message) from None
        (value,) = values
        return value

    def _leaf(self, e: ir.Const | ir.VarRef, env: _Env) -> Value:
        if isinstance(e, ir.Const):
            return cast(Value, e.value)  # lowering puts only run-time values in a Const
        found = env.frame.read(e.var)
        if found is None:
            raise self._error(e.loc, "read-before-assignment",
                              f"variable '{e.name}' is read before it has a value")
        return found

    def _visit(self, e: ir.Expr, env: _Env, tasks: list[_Task], values: list[Value]) -> None:
        """Start evaluating `e`: a leaf's value now, else its combining step and operands."""
        if isinstance(e, _LEAVES):
            values.append(self._leaf(e, env))
            return
        if isinstance(e, ir.CallValue):  # its errors come before the arguments run
            self._callee(e.function, e.arguments, env, e.loc)
        operands = _operands(e)
        if operands is None or not isinstance(e, _COMPOUND):
            raise self._error(e.loc, "internal", f"unknown lowered expression {type(e).__name__}")
        tasks.append(_Combine(e, len(operands)))
        if isinstance(e, _VECTORS):
            for operand in reversed(operands):  # pushed in reverse: the first runs first
                tasks.append(_CheckNumber(operand, e.type))
                tasks.append(operand)
        else:
            tasks.extend(reversed(operands))

    def _number(self, v: Value, element: ir.Expr, what: str) -> float:
        if not isinstance(v, int | float):
            raise self._error(element.loc, "type-mismatch",
                              f"a {what} element must be a number, got {describe(v)}")
        return float(v)

    def _combine(self, e: _Compound, operands: list[Value]) -> Value:
        """The value of `e` (not a call or a transformation) from its operands' values."""
        match e:
            case ir.Unary():
                return negate(operands[0])
            case ir.Binary(op=op):
                return binary(op, operands[0], operands[1])
            case ir.MakeCVector(loc=loc):
                if len(operands) != 6:
                    raise self._error(loc, "vector-length",
                                      f"a CVector has 6 elements, got {len(operands)}")
                return CVectorValue(cast(tuple[float, float, float, float, float, float],
                                         tuple(operands)))
            case ir.MakeJVector():
                return JVectorValue(cast(tuple[float, ...], tuple(operands)))
            case ir.Length():
                return length(operands[0])
            case ir.Compare(op=op, loc=loc):
                return self._compare(op, operands[0], operands[1], loc)
            case ir.Not(loc=loc):
                if not isinstance(operands[0], bool):
                    raise self._error(loc, "type-mismatch",
                                      f"'!' needs a bool, got {describe(operands[0])}")
                return not operands[0]
            case ir.Field(field=field, loc=loc):
                if not isinstance(operands[0], CVectorValue):
                    raise self._error(loc, "type-mismatch",
                                      f".{field} needs a CVector, got {describe(operands[0])}")
                return operands[0].values[_FIELDS.index(field)]
        raise self._error(e.loc, "internal", f"{type(e).__name__} combined without effects")

    def _compare(self, op: str, a: Value, b: Value, loc: Loc) -> bool:
        """A comparison (B2): numbers (int widens), `==`/`!=` of bools and components."""
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in (a, b)):
            # two ints compare exactly (64-bit); otherwise the int widens to float (B2)
            x, y = (a, b) if isinstance(a, int) and isinstance(b, int) else (
                float(cast(float, a)), float(cast(float, b)))
            return {"==": x == y, "!=": x != y, "<": x < y, "<=": x <= y, ">": x > y,
                    ">=": x >= y}[op]
        same = (isinstance(a, bool) and isinstance(b, bool)) or (
            isinstance(a, ComponentValue | ObjectValue) and type(a) is type(b))
        if op in ("==", "!=") and same:
            return (a == b) == (op == "==")
        raise self._error(loc, "type-mismatch",
                          f"'{op}' does not compare {describe(a)} and {describe(b)}")

    def _special(self, e: _Special, env: _Env) -> Generator[Event, object, Value]:
        """The expressions that do not evaluate all their operands first (`&&`, `||`, a
        dispatch) or that wait for the executor's answer (a getter, `locate`)."""
        match e:
            case ir.Logic(op=op, left=left, right=right):
                first = yield from self._condition(left, env, f"'{op}'")
                if first == (op == "||"):  # short-circuit: the right operand does not run
                    return first
                return (yield from self._condition(right, env, f"'{op}'"))
            case ir.DispatchValue(receiver=receiver, cases=cases, loc=loc):
                chosen = yield from self._case(receiver, cases, env, loc)
                return (yield from self._eval(chosen, env))
            case ir.Getter(component=component, kind=kind, loc=loc):
                answer = yield GetterRequest(component, kind, env.transformation, loc)
                return self._answer(answer, loc, f"{component}.{kind}()")
            case ir.Locate(object=target, loc=loc):
                value = yield from self._eval(target, env)
                if not isinstance(value, ObjectValue):
                    raise self._error(target.loc, "type-mismatch",
                                      f"locate needs an Object, got {describe(value)}")
                answer = yield LocateRequest(value.name, env.transformation, loc)
                return self._answer(answer, loc, f"locate({value.name})")
        raise self._error(e.loc, "internal", f"unknown lowered expression {type(e).__name__}")

    def _answer(self, answer: object, loc: Loc, what: str) -> Value:
        if answer is None:
            raise self._error(loc, "internal", f"{what} got no answer from the executor")
        return cast(Value, answer)

    def _combine_effects(self, e: ir.CallValue | ir.MakeTransformation, operands: list[Value],
                         env: _Env) -> Generator[Event, object, Value]:
        """The value of a call (it runs the function) or of a transformation constructor
        (which may warn) from its operands' values."""
        if isinstance(e, ir.CallValue):
            function = self.program.functions[e.function]  # `_visit` checked the call
            value = yield from self._run_call(function, operands, env, e.loc)
            if value is None:
                raise self._error(e.loc, "void-value", f"'{e.function}' returns no value")
            return value
        arg = operands[0] if operands else None
        if e.kind == "Translate" and isinstance(arg, CVectorValue) \
                and tf.translate_has_angles(arg):
            span = span_of(self.program.file, e.loc)
            yield WarningEvent(warning(span, "translate-angles",
                                       f"{tf.TRANSLATE_ANGLES_WARNING}: {describe(arg)}"))
        try:
            return tf.construct(e.kind, arg)
        except ValueError as err:
            code = "scale-not-positive" if e.kind == "Scale" else "bad-transformation"
            raise self._error(e.loc, code, str(err)) from None


_Compound: TypeAlias = (
    ir.Unary | ir.Binary | ir.MakeCVector | ir.MakeJVector | ir.MakeTransformation
    | ir.CallValue | ir.Length | ir.Compare | ir.Not | ir.Field
)
"""An expression with operands (possibly none: `MirrorX`, a call without arguments)."""
_COMPOUND = (ir.Unary, ir.Binary, ir.MakeCVector, ir.MakeJVector, ir.MakeTransformation,
             ir.CallValue, ir.Length, ir.Compare, ir.Not, ir.Field)
_Special: TypeAlias = ir.Logic | ir.DispatchValue | ir.Getter | ir.Locate
_SPECIAL = (ir.Logic, ir.DispatchValue, ir.Getter, ir.Locate)
_FIELDS = ("x", "y", "z", "roll", "pitch", "yaw")


@attrs.frozen
class _Combine:
    """The `operands` values of `expr` are on top of the value stack: replace them by the
    value of `expr`."""

    expr: _Compound
    operands: int


@attrs.frozen
class _CheckNumber:
    """The value on top, element `expr` of a `what` ("CVector"/"JVector"), must be a number."""

    expr: ir.Expr
    what: str


_Task: TypeAlias = ir.Expr | _Combine | _CheckNumber
"""An expression: visit it (push its value if a leaf, else its `_Combine` and operands)."""
_WORK = (_Combine, _CheckNumber)
_LEAVES = (ir.Const, ir.VarRef)
_VECTORS = (ir.MakeCVector, ir.MakeJVector)
_EFFECTS = (ir.CallValue, ir.MakeTransformation)
"""The expressions whose combining step may issue events: a call, a constructor that warns."""


def _operands(e: ir.Expr) -> tuple[ir.Expr, ...] | None:
    """The sub-expressions of `e` in evaluation order; None for a leaf or an unknown node."""
    match e:
        case ir.Unary(operand=operand) | ir.Length(argument=operand) | ir.Not(operand=operand) \
                | ir.Field(target=operand):
            return (operand,)
        case ir.Binary(left=left, right=right) | ir.Compare(left=left, right=right):
            return (left, right)
        case ir.MakeCVector(elements=elements) | ir.MakeJVector(elements=elements):
            return elements
        case ir.MakeTransformation(argument=argument):
            return () if argument is None else (argument,)
        case ir.CallValue(arguments=arguments):
            return arguments
    return None


def _pop(values: list[Value], count: int) -> list[Value]:
    """The last `count` values, removed from `values` (in the order they were pushed)."""
    if count == 0:
        return []
    taken = values[-count:]
    del values[-count:]
    return taken


def program_events(program: ir.Program) -> Events:
    """The events of running `program`, in program order (see the module docstring)."""
    return Interpreter(program).events()
