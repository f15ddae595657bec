"""The lowered program as readable C++17: one class, one member function per rdsl function.

`program_source(program, robot_data, executor)` returns the text of `src/<program>.cpp`:
- a class `Program` whose members are the program's global variables (`rdsl_rt::Var<T>`:
  reading one before it has a value is a run-time error, A8) and whose member functions are
  the monomorphised rdsl functions, plus `run()` for the top-level statements;
- every statement is preceded by a comment with its source line, every motion is a call of
  `rt_.move_to` / `rt_.state` (queued, it does not wait: A9), `transform` blocks are an RAII
  `TransformScope` (the dynamic current Transformation of A5), `repeat` is a `for` loop that
  reports each iteration to the executor (time limits);
- C++ evaluates function arguments in an unspecified order, rdsl from left to right: a
  statement whose expressions call a user function is written with one `const` temporary per
  sub-expression in rdsl's order, so side effects (motions, assignments) happen in order; so
  is an expression nested deeper than FLAT_DEPTH (no compiler limit on nesting is met).
- The writer recurses over expressions; `with_deep_stack` runs it with room for any nesting
  the lowering produces.

Anything the C++ type system would reject (only a hand-built or broken lowering can contain
it: a checked program never does) becomes a run-time error statement with the code the trace
back end uses, so every lowered program compiles.
"""

from __future__ import annotations

import math
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Literal, TypeVar

import attrs

from rdsl.backends.cpp.literals import comment_text, cpp_double, cpp_int, cpp_string
from rdsl.backends.cpp.names import mangle, unique_names
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir import values
from rdsl.ir.program import Loc, TypeName, VarId
from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import ComponentValue, CVectorValue, JVectorValue, ObjectValue
from rdsl.ir.walk import own_expressions, statements

CPP_TYPES: dict[str, str] = {
    "int": "rdsl_rt::Int",
    "float": "double",
    "CVector": "rdsl_rt::CVector",
    "JVector": "rdsl_rt::JVector",
    "Transformation": "rdsl_rt::Transformation",
    "bool": "bool",
    "Component": "rdsl_rt::Component",
    "Object": "rdsl_rt::Object",
    "string": "std::string",
}
NUMBERS = ("int", "float")
VECTORS = ("CVector", "JVector")
_OPS = {"+": "add", "-": "sub", "*": "mul", "/": "div"}
_AXES = {"X": 0, "Y": 1, "Z": 2}
_GETTERS: dict[str, tuple[str, TypeName]] = {
    "getPosition": ("get_position", "CVector"), "getJoints": ("get_joints", "JVector"),
    "contact": ("contact", "bool"), "holding": ("holding", "bool")}
_SETTERS = {"setSpeed": "set_speed", "setMaxForce": "set_max_force", "setTool": "set_tool"}
_PATH_MOTIONS = {"moveLinear": "move_linear", "moveArc": "move_arc", "moveVia": "move_via",
                 "moveRelative": "move_relative", "contactMove": "contact_move"}
INDENT = "  "
T = TypeVar("T")


def with_deep_stack(work: Callable[[], T], depth: int = 200_000,
                    stack_bytes: int = 512 * 2**20) -> T:
    """`work()` in a thread with a large stack and recursion limit (restored afterwards), so
    that deeply nested expressions of a program are written, not a RecursionError."""
    results: list[T] = []
    errors: list[BaseException] = []

    def run() -> None:
        old = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old, depth))
        try:
            results.append(work())
        except BaseException as err:  # re-raised in the calling thread
            errors.append(err)
        finally:
            sys.setrecursionlimit(old)

    old_size = threading.stack_size(stack_bytes)
    try:
        thread = threading.Thread(target=run, name="rdsl-cpp-codegen")
        thread.start()
        thread.join()
    finally:
        threading.stack_size(old_size)
    if errors:
        raise errors[0]
    return results[0]


class _RunTimeError(Exception):
    """A construct that cannot be C++: the statement becomes `rdsl_rt::fail(...)`."""

    def __init__(self, loc: Loc, code: str, message: str) -> None:
        super().__init__(message)
        self.loc, self.code, self.message = loc, code, message


@attrs.frozen
class VarInfo:
    """A variable as C++ sees it: its name, rdsl type and where it lives."""

    cpp: str
    name: str
    type: TypeName
    storage: Literal["global", "local", "param"]


def binary_type(op: str, a: TypeName, b: TypeName) -> TypeName | None:
    """The result type of `a op b` (A3, A5), None where the operation does not exist."""
    if op == "<<":
        return "Transformation" if a == b == "Transformation" else None
    if a in NUMBERS and b in NUMBERS:
        return "float" if op == "/" or "float" in (a, b) else "int"
    if op in ("+", "-") and a == b and a in VECTORS:
        return a
    if op == "*" and a in NUMBERS and b in VECTORS:
        return b
    if op in ("*", "/") and a in VECTORS and b in NUMBERS:
        return a
    return None


def loc_code(loc: Loc) -> str:
    """A source position in generated code (`using rdsl_rt::Loc` is in effect)."""
    return f"Loc{{{int(loc.line)}, {int(loc.col)}}}"


def _floats(values: tuple[float, ...]) -> str:
    return ", ".join(cpp_double(v) for v in values)


def transformation_code(value: Transformation) -> str:
    """A constant Transformation as the constructor that makes it, where it is one
    (`rdsl_rt::Transformation::mirror_y()`, `...::rotate_z(30.0)`); a composition as its
    parts (`from_parts(scale, Q, t, F)`), which no single constructor gives."""
    if value == tf.IDENTITY:
        return "rdsl_rt::identity()"
    for candidate in _constructors(value):
        code, made = candidate
        if made == value:
            return f"rdsl_rt::Transformation::{code}"
    q = _floats(tuple(v for row in value.orthogonal for v in row))
    f = _floats(tuple(v for row in value.right for v in row))
    t = _floats(value.translation)
    return (f"rdsl_rt::Transformation::from_parts({cpp_double(value.scale)}, {{{q}}}, "
            f"{{{t}}}, {{{f}}})")


def _constructors(value: Transformation) -> list[tuple[str, Transformation]]:
    """The single constructors `value` may be (each checked by the caller)."""
    out: list[tuple[str, Transformation]] = [("mirror_x()", tf.mirror_x()),
                                             ("mirror_y()", tf.mirror_y()),
                                             ("mirror_z()", tf.mirror_z())]
    x, y, z = value.translation
    out.append((f"translation_by({_floats((x, y, z))})", tf.translate((x, y, z, 0, 0, 0))))
    if math.isfinite(value.scale) and value.scale > 0:
        out.append((f"scaled({cpp_double(value.scale)})", tf.scale(value.scale)))
    q = value.orthogonal
    for axis, name in enumerate("xyz"):
        i, j = [k for k in range(3) if k != axis]
        if axis == 1:
            i, j = j, i
        degrees = math.degrees(math.atan2(q[j][i], q[i][i]))
        rounded = round(degrees, 9)
        degrees = rounded if abs(rounded - degrees) < 1e-9 else degrees
        rotation = (tf.rotate_x, tf.rotate_y, tf.rotate_z)[axis](degrees)
        out.append((f"rotate_{name}({cpp_double(degrees)})", rotation))
    return out


def const_code(value: object, loc: Loc) -> tuple[str, TypeName]:
    """A lowered constant as a C++ expression, and its type."""
    if isinstance(value, bool):
        return ("true" if value else "false"), "bool"
    if isinstance(value, str):
        return cpp_string(value), "string"
    if isinstance(value, ComponentValue):
        return f"rdsl_rt::Component{{{cpp_string(value.name)}}}", "Component"
    if isinstance(value, ObjectValue):
        return f"rdsl_rt::Object{{{cpp_string(value.name)}}}", "Object"
    kind = values.value_type(value)
    if isinstance(value, int) and kind == "int":
        try:
            return cpp_int(value), "int"
        except ValueError as err:
            raise _RunTimeError(loc, "int-overflow", str(err)) from None
    if isinstance(value, float):
        return cpp_double(value), "float"
    if isinstance(value, CVectorValue) and len(value.values) == 6:
        return f"rdsl_rt::CVector{{{{{_floats(value.values)}}}}}", "CVector"
    if isinstance(value, JVectorValue):
        inner = _floats(value.values)
        return (f"rdsl_rt::JVector{{{{{inner}}}}}" if inner else "rdsl_rt::JVector{}"), "JVector"
    if isinstance(value, Transformation):
        return transformation_code(value), "Transformation"
    raise _RunTimeError(loc, "type-mismatch", f"not an rdsl value: {value!r}")


def as_double(code: str, e: ir.Expr) -> str:
    """An int expression widened to double; an int literal is written as a double literal."""
    if isinstance(e, ir.Const) and isinstance(e.value, int) and not isinstance(e.value, bool):
        return cpp_double(float(e.value))
    return f"rdsl_rt::widen({code})"


FLAT_DEPTH = 40
"""Expressions nested deeper than this are written flat (one temporary per step), so that
no C++ compiler meets a deeply nested call expression."""


def _children(e: ir.Expr) -> tuple[ir.Expr, ...]:
    match e:
        case ir.Unary(operand=x) | ir.Length(argument=x) | ir.Not(operand=x) \
                | ir.Field(target=x) | ir.Locate(object=x):
            return (x,)
        case ir.Binary(left=a, right=b) | ir.Compare(left=a, right=b) | ir.Logic(left=a, right=b):
            return (a, b)
        case ir.MakeCVector(elements=xs) | ir.MakeJVector(elements=xs):
            return xs
        case ir.MakeTransformation(argument=x) if x is not None:
            return (x,)
        case ir.CallValue(arguments=xs):
            return xs
        case ir.DispatchValue(receiver=r, cases=cases):
            return (r, *(x for _, x in cases))
    return ()


_EFFECTS = (ir.CallValue, ir.Getter, ir.Locate, ir.DispatchValue)
"""Expressions that act (run a function, wait for motions and set the program clock) or
choose among their operands: a statement holding one is written in rdsl's order."""


def needs_order(e: ir.Expr) -> bool:
    """Whether `e` has effects (a call, a getter, `locate`, a dispatch) or nests deeply
    (iterative: any depth)."""
    stack = [(e, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, _EFFECTS) or depth > FLAT_DEPTH:
            return True
        stack.extend((c, depth + 1) for c in _children(node))
    return False


class _Expressions:
    """Writes the expressions of one statement; in ordered mode, one temporary per step
    (`prelude`), so that effects happen in rdsl's order (left to right, B: `&&`/`||` only
    as far as they decide, a dispatch only in its component's case)."""

    def __init__(self, gen: _FunctionWriter, ordered: bool) -> None:
        self.gen = gen
        self.ordered = ordered
        self.prelude: list[str] = []

    def _bind(self, code: str, type_: TypeName) -> str:
        if not self.ordered:
            return code
        name = f"t{self.gen.next_temp()}"
        self.prelude.append(f"const {CPP_TYPES[type_]} {name} = {code};")
        return name

    def widened(self, e: ir.Expr, expected: TypeName, what: str) -> str:
        """`e` where a value of type `expected` is needed (int widens to float, A3)."""
        code, type_ = self.expr(e)
        if type_ == expected:
            return code
        if expected == "float" and type_ == "int":
            return as_double(code, e)
        raise _RunTimeError(e.loc, "type-mismatch", f"{what} needs a {expected}, got a {type_}")

    def condition(self, e: ir.Expr, what: str) -> str:
        """A bool expression (the condition of `if`/`while`, an operand of `&&`/`||`)."""
        code, type_ = self.expr(e)
        if type_ != "bool":
            raise _RunTimeError(e.loc, "type-mismatch",
                                f"the condition of {what} must be a bool, got a {type_}")
        return code

    def expr(self, e: ir.Expr) -> tuple[str, TypeName]:
        match e:
            case ir.Const(value=value, loc=loc):
                return const_code(value, loc)
            case ir.VarRef(var=var, name=name, loc=loc):
                info = self.gen.visible.get(var)
                if info is None:
                    raise _RunTimeError(loc, "read-before-assignment",
                                        f"variable '{name}' is read before it has a value")
                if info.storage == "param":
                    return self._bind(info.cpp, info.type), info.type
                if var in self.gen.assigned:  # it has a value here: no check needed
                    return self._bind(f"{info.cpp}.value()", info.type), info.type
                return self._bind(f"{info.cpp}.get({loc_code(loc)})", info.type), info.type
            case ir.Unary(operand=operand, loc=loc):
                code, type_ = self.expr(operand)
                if type_ not in (*NUMBERS, *VECTORS):
                    raise _RunTimeError(loc, "type-mismatch",
                                        f"unary '-' does not apply to a {type_}")
                if type_ == "int":  # overflow is an error
                    return self._bind(f"rdsl_rt::neg({loc_code(loc)}, {code})", type_), type_
                text = f"-{code}" if type_ == "float" else f"rdsl_rt::neg({code})"
                return self._bind(text, type_), type_
            case ir.Binary(op=op, left=left, right=right, loc=loc):
                return self._binary(op, left, right, loc)
            case ir.MakeCVector(elements=elements, loc=loc):
                parts = [self._number(x, "CVector") for x in elements]
                if len(parts) != 6:
                    raise _RunTimeError(loc, "vector-length",
                                        f"a CVector has 6 elements, got {len(parts)}")
                return self._bind(f"rdsl_rt::CVector{{{{{', '.join(parts)}}}}}", "CVector"), \
                    "CVector"
            case ir.MakeJVector(elements=elements):
                parts = [self._number(x, "JVector") for x in elements]
                code = f"rdsl_rt::JVector{{{{{', '.join(parts)}}}}}" if parts else \
                    "rdsl_rt::JVector{}"
                return self._bind(code, "JVector"), "JVector"
            case ir.MakeTransformation(kind=kind, argument=argument, loc=loc):
                return self._bind(self._transformation(kind, argument, loc),
                                  "Transformation"), "Transformation"
            case ir.CallValue(function=fid, arguments=args, loc=loc):
                code, type_ = self.gen.call_code(fid, args, loc, self)
                if type_ == "void":
                    raise _RunTimeError(loc, "void-value", f"'{fid}' returns no value")
                return self._bind(code, type_), type_
            case ir.Length(argument=argument, loc=loc):
                code, type_ = self.expr(argument)
                if type_ != "CVector":
                    raise _RunTimeError(loc, "type-mismatch",
                                        f"length needs a CVector, got a {type_}")
                return self._bind(f"rdsl_rt::length({code})", "float"), "float"
            case ir.Compare(op=op, left=left, right=right, loc=loc):
                return self._compare(op, left, right, loc)
            case ir.Logic(op=op, left=left, right=right):
                return self._logic(op, left, right), "bool"
            case ir.Not(operand=operand):
                code = self.condition(operand, "'!'")
                return self._bind(f"!{_parenthesised(code)}", "bool"), "bool"
            case ir.Field(target=target, field=name, loc=loc):
                code, type_ = self.expr(target)
                if type_ != "CVector":
                    raise _RunTimeError(loc, "type-mismatch",
                                        f".{name} needs a CVector, got a {type_}")
                return self._bind(f"{code}.{name}()", "float"), "float"
            case ir.Getter(component=component, kind=kind, loc=loc):
                method, result = _GETTERS[kind]
                return self._bind(f"rt_.{method}({loc_code(loc)}, {cpp_string(component)})",
                                  result), result
            case ir.Locate(object=target, loc=loc):
                code, type_ = self.expr(target)
                if type_ != "Object":
                    raise _RunTimeError(target.loc, "type-mismatch",
                                        f"locate needs an Object, got a {type_}")
                return self._bind(f"rt_.locate({loc_code(loc)}, {code})", "CVector"), "CVector"
            case ir.DispatchValue(receiver=receiver, cases=cases, type=type_, loc=loc):
                return self._dispatch_value(receiver, cases, type_, loc), type_
        raise _RunTimeError(e.loc, "internal", f"unknown lowered expression {type(e).__name__}")

    def _number(self, x: ir.Expr, what: str) -> str:
        code, type_ = self.expr(x)
        if type_ not in NUMBERS:
            raise _RunTimeError(x.loc, "type-mismatch",
                                f"a {what} element must be a number, got a {type_}")
        return code if type_ == "float" else as_double(code, x)

    def _binary(self, op: str, left: ir.Expr, right: ir.Expr, loc: Loc) -> tuple[str, TypeName]:
        a, ta = self.expr(left)
        b, tb = self.expr(right)
        result = binary_type(op, ta, tb)
        if result is None:
            raise _RunTimeError(loc, "type-mismatch",
                                f"'{op}' does not apply to a {ta} and a {tb}")
        where = loc_code(loc)
        if op == "<<":
            return self._bind(f"rdsl_rt::compose({where}, {a}, {b})", result), result
        if ta in NUMBERS and tb in NUMBERS and ta != tb and op != "/":
            a = as_double(a, left) if ta == "int" else a
            b = as_double(b, right) if tb == "int" else b
        if result == "float" and op != "/":  # IEEE arithmetic, as Python's: no error
            return self._bind(f"({a} {op} {b})", result), result
        if result == "CVector" and op != "/" or op == "*" and result == "JVector":
            return self._bind(f"rdsl_rt::{_OPS[op]}({a}, {b})", result), result
        # int overflow, division by zero, JVector lengths: errors at this operator
        return self._bind(f"rdsl_rt::{_OPS[op]}({where}, {a}, {b})", result), result

    def _compare(self, op: str, left: ir.Expr, right: ir.Expr,
                 loc: Loc) -> tuple[str, TypeName]:
        """B2: numbers (an int widens to float unless both are ints), `==`/`!=` of bools,
        components and objects."""
        a, ta = self.expr(left)
        b, tb = self.expr(right)
        if ta in NUMBERS and tb in NUMBERS:
            if ta != tb:
                a = as_double(a, left) if ta == "int" else a
                b = as_double(b, right) if tb == "int" else b
        elif not (op in ("==", "!=") and ta == tb and ta in ("bool", "Component", "Object")):
            raise _RunTimeError(loc, "type-mismatch",
                                f"'{op}' does not compare a {ta} and a {tb}")
        return self._bind(f"({a} {op} {b})", "bool"), "bool"

    def _logic(self, op: str, left: ir.Expr, right: ir.Expr) -> str:
        """`&&`/`||`: the right operand runs only when the left one does not decide."""
        a = self.condition(left, f"'{op}'")
        if not self.ordered:  # no effects: C++'s own short-circuit
            b = self.condition(right, f"'{op}'")
            return f"({a} {op} {b})"
        name = f"t{self.gen.next_temp()}"
        inner = _Expressions(self.gen, True)
        b = inner.condition(right, f"'{op}'")
        self.prelude.append(f"bool {name} = {a};")
        self.prelude.append(f"if ({name if op == '&&' else '!' + name}) {{")
        self.prelude.extend(INDENT + line for line in inner.prelude)
        self.prelude.append(f"{INDENT}{name} = {b};")
        self.prelude.append("}")
        return name

    def _dispatch_value(self, receiver: ir.Expr, cases: tuple[tuple[str, ir.Expr], ...],
                        type_: TypeName, loc: Loc) -> str:
        """A call on a component value used as a value: the case of the receiver's
        component runs (only it); always written in order (needs_order)."""
        if type_ not in CPP_TYPES:
            raise _RunTimeError(loc, "type-mismatch", f"a call cannot give a {type_}")
        r, rtype = self.expr(receiver)
        if rtype != "Component":
            raise _RunTimeError(receiver.loc, "type-mismatch",
                                f"a call needs a component as receiver, got a {rtype}")
        if not self.ordered:  # only a hand-built lowering gets here: needs_order says so
            raise _RunTimeError(loc, "internal", "a dispatch outside an ordered statement")
        n = self.gen.next_temp()
        who, name = f"receiver{n}", f"t{n}"
        self.prelude.append(f"const rdsl_rt::Component {who} = {r};")
        self.prelude.append(f"{CPP_TYPES[type_]} {name}{{}};")
        keyword = "if"
        for component, case in cases:
            inner = _Expressions(self.gen, True)
            code = inner.widened(case, type_, "the call")
            self.prelude.append(f"{keyword} ({who}.is({cpp_string(component)})) {{")
            self.prelude.extend(INDENT + line for line in inner.prelude)
            self.prelude.append(f"{INDENT}{name} = {code};")
            keyword = "} else if"
        self.prelude.append("} else {" if cases else "{")
        self.prelude.append(f"{INDENT}rdsl_rt::no_case({loc_code(loc)}, {who});")
        self.prelude.append("}")
        return name

    def _transformation(self, kind: str, argument: ir.Expr | None, loc: Loc) -> str:
        where = loc_code(loc)
        if kind.startswith("Mirror") and kind[-1] in _AXES:
            return f"rdsl_rt::Transformation::mirror_{kind[-1].lower()}()"
        if argument is None:
            code = "scale-not-positive" if kind == "Scale" else "bad-transformation"
            raise _RunTimeError(loc, code, f"{kind} needs an argument")
        code, type_ = self.expr(argument)
        if kind == "Translate" and type_ == "CVector":
            return f"rt_.translate_checked({where}, {code})"
        if kind == "Pose" and type_ == "CVector":
            return f"rdsl_rt::pose_frame({where}, {code})"
        if kind == "Scale" and type_ in NUMBERS:
            return f"rdsl_rt::scale({where}, {code})"
        if kind.startswith("Rotate") and kind[-1] in _AXES and type_ in NUMBERS:
            return f"rdsl_rt::rotate({where}, {_AXES[kind[-1]]}, {code})"
        raise _RunTimeError(loc, "scale-not-positive" if kind == "Scale" else "bad-transformation",
                            f"{kind} does not take a {type_}")


def _parenthesised(code: str) -> str:
    """`code` as an operand of a prefix operator (`!`)."""
    simple = code.replace("_", "").replace(".", "").replace("()", "").isalnum()
    wrapped = code.startswith("(") and code.endswith(")") and _balanced(code[1:-1])
    return code if simple or wrapped else f"({code})"


@attrs.frozen
class Names:
    """The C++ names of a whole program's variables and functions."""

    variables: dict[VarId, VarInfo]
    functions: dict[str, str]
    globals: tuple[VarId, ...]
    locals: dict[str, tuple[VarId, ...]]  # per function id: params first, then locals


def program_names(program: ir.Program) -> Names:
    """Unique, mangled C++ names; every VarId gets one (globals first, in program order)."""
    declared: list[tuple[VarId, str, TypeName, Literal["global", "local", "param"]]] = []
    for s in statements(program.body):
        if isinstance(s, ir.Declare):
            declared.append((s.var, s.name, s.type, "global"))
    per_function: dict[str, list[VarId]] = {}
    for f in program.functions.values():
        own = per_function.setdefault(f.id, [])
        for p in f.params:
            declared.append((p.var, p.name, p.type, "param"))
            own.append(p.var)
        for s in statements(f.body):
            if isinstance(s, ir.Declare):
                declared.append((s.var, s.name, s.type, "local"))
                own.append(s.var)
    cpp = unique_names((var, mangle("v", name)) for var, name, _, _ in declared)
    variables: dict[VarId, VarInfo] = {}
    for var, name, type_, storage in declared:
        if type_ in CPP_TYPES and var not in variables:
            variables[var] = VarInfo(cpp[var], name, type_, storage)
    functions = unique_names(
        (f.id, mangle("f", f.name if f.component is None else f"{f.name}_{f.component}"))
        for f in program.functions.values())
    globals_ = tuple(dict.fromkeys(v for v, _, _, s in declared if s == "global"
                                   and v in variables and variables[v].storage == "global"))
    locals_ = {fid: tuple(dict.fromkeys(v for v in own if v in variables))
               for fid, own in per_function.items()}
    return Names(variables, functions, globals_, locals_)


class _FunctionWriter:
    """Writes the body of one function (or of `run()`)."""

    def __init__(self, program: ir.Program, names: Names, source: list[str],
                 visible: dict[VarId, VarInfo], return_type: TypeName | None) -> None:
        self.program = program
        self.names = names
        self.source = source
        self.visible = visible
        self.return_type = return_type  # None: the top level
        self.temps = 0
        self.loops = 0
        self.lines: list[str] = []
        self.last_comment_line = 0
        self.assigned: set[VarId] = set()
        """The variables certain to have a value where the statement being written runs
        (declared with a value earlier in an enclosing block): read without a check."""
        self._pending = ""  # the count or transformation of the compound statement being written

    def next_temp(self) -> int:
        self.temps += 1
        return self.temps

    def emit(self, depth: int, text: str) -> None:
        self.lines.append(INDENT * depth + text)

    def comment(self, depth: int, loc: Loc, fallback: str) -> None:
        if loc.line == self.last_comment_line:
            return
        self.last_comment_line = loc.line
        text = self.source[loc.line - 1] if 1 <= loc.line <= len(self.source) else fallback
        self.emit(depth, f"// line {loc.line}: {comment_text(text)}")

    def call_code(self, fid: str, args: tuple[ir.Expr, ...], loc: Loc,
                  exprs: _Expressions) -> tuple[str, TypeName]:
        function = self.program.functions.get(fid)
        if function is None or fid not in self.names.functions:
            raise _RunTimeError(loc, "unknown-function", f"no function '{fid}' in the program")
        if len(args) != len(function.params):
            raise _RunTimeError(loc, "arity", f"'{function.name}' takes "
                                f"{len(function.params)} arguments, got {len(args)}")
        codes = [exprs.widened(a, p.type, f"parameter '{p.name}' of '{function.name}'")
                 for a, p in zip(args, function.params, strict=True)]
        call = f"{self.names.functions[fid]}({', '.join([loc_code(loc), *codes])})"
        return call, function.return_type

    # --- statements ------------------------------------------------------------------------

    def block(self, stmts: tuple[ir.Stmt, ...], depth: int) -> None:
        """A block's statements; what it declares has a value only inside it."""
        outer = set(self.assigned)
        for stmt in stmts:
            self.statement(stmt, depth)
        self.assigned = outer

    def statement(self, stmt: ir.Stmt, depth: int) -> None:
        self.comment(depth, stmt.loc, type(stmt).__name__)
        if isinstance(stmt, ir.If):
            self._if(stmt, depth)
            return
        ordered = any(needs_order(e) for e in own_expressions(stmt))
        exprs = _Expressions(self, ordered)
        try:
            body = self._simple(stmt, exprs)
        except _RunTimeError as err:
            self.emit(depth, f"rdsl_rt::fail({loc_code(err.loc)}, {cpp_string(err.code)}, "
                             f"{cpp_string(err.message)});")
            return
        if body is None:  # a compound statement, written by _compound
            self._compound(stmt, exprs, depth)
            return
        if exprs.prelude:
            self.emit(depth, "{")
            for line in exprs.prelude:
                self.emit(depth + 1, line)
            for line in body:
                self.emit(depth + 1, line)
            self.emit(depth, "}")
        else:
            for line in body:
                self.emit(depth, line)
        if isinstance(stmt, ir.Declare) and stmt.init is not None:
            self.assigned.add(stmt.var)

    def _simple(self, stmt: ir.Stmt, exprs: _Expressions) -> list[str] | None:
        """The C++ lines of a statement without a block; None for the compound ones."""
        match stmt:
            case ir.Declare(var=var, type=type_, init=init, loc=loc):
                info = self.visible.get(var)
                if info is None:
                    raise _RunTimeError(loc, "type-mismatch", f"a variable cannot be {type_}")
                if info.storage == "global":  # readable from here on (A8)
                    if init is None:
                        return [f"{info.cpp}.declare();"]
                    return [f"{info.cpp}.declare({exprs.widened(init, info.type, info.name)});"]
                if init is None:
                    return [f"{info.cpp}.reset();"]
                return [f"{info.cpp}.set({exprs.widened(init, info.type, info.name)});"]
            case ir.Assign(var=var, name=name, value=value, loc=loc):
                info = self.visible.get(var)
                if info is None:
                    raise _RunTimeError(loc, "read-before-assignment",
                                        f"variable '{name}' is assigned but not declared here")
                code = exprs.widened(value, info.type, f"variable '{name}'")
                return [f"{info.cpp} = {code};" if info.storage == "param"
                        else f"{info.cpp}.set({code});"]
            case ir.Call(function=fid, arguments=args, loc=loc):
                code, _ = self.call_code(fid, args, loc, exprs)
                return [code + ";"]
            case ir.Motion():
                return [self._motion(stmt, exprs)]
            case ir.Sync(components=components, loc=loc, after=after):
                names = ", ".join(cpp_string(c) for c in components)
                if after is None or set(after) == set(components):
                    return [f"rt_.sync({loc_code(loc)}, {{{names}}});"]
                waited = ", ".join(cpp_string(c) for c in after)
                return [f"rt_.sync({loc_code(loc)}, {{{names}}}, {{{waited}}});"]
            case ir.Setter(component=component, kind=kind, value=value):
                expected: TypeName = "CVector" if kind == "setTool" else "float"
                code = exprs.widened(value, expected, f"{component}.{kind}")
                return [f"rt_.{_SETTERS[kind]}({loc_code(value.loc)}, {cpp_string(component)}, "
                        f"{code});"]
            case ir.Print(arguments=args, loc=loc):
                codes = [exprs.expr(a)[0] for a in args]
                return [f"rt_.print({loc_code(loc)}, rdsl_rt::print_line({', '.join(codes)}));"]
            case ir.Return(value=value):
                if self.return_type in (None, "void"):
                    code, _ = exprs.expr(value)
                    return [f"static_cast<void>({code});", "return;"]
                assert self.return_type is not None
                return [f"return {exprs.widened(value, self.return_type, 'return')};"]
            case ir.Repeat(count=count) if count is not None:
                code, type_ = exprs.expr(count)
                if type_ != "int":
                    raise _RunTimeError(count.loc, "type-mismatch",
                                        f"a repeat count must be an int, got a {type_}")
                self._pending = code  # used by _compound
                return None
            case ir.Repeat() | ir.While() | ir.Follows() | ir.Together():
                return None
            case ir.Transform(transformation=expr, loc=loc):
                code, type_ = exprs.expr(expr)
                if type_ != "Transformation":
                    raise _RunTimeError(loc, "type-mismatch",
                                        f"transform needs a Transformation, got a {type_}")
                self._pending = code
                return None
            case ir.Dispatch(receiver=receiver):
                code, type_ = exprs.expr(receiver)
                if type_ != "Component":
                    raise _RunTimeError(receiver.loc, "type-mismatch",
                                        f"a call needs a component as receiver, got a {type_}")
                self._pending = code
                return None
        raise _RunTimeError(stmt.loc, "internal", f"unknown statement {type(stmt).__name__}")

    def _motion(self, m: ir.Motion, exprs: _Expressions) -> str:
        where, component = loc_code(m.loc), cpp_string(m.component)
        if m.kind == "state":
            return f"rt_.state({where}, {component}, {cpp_string(m.state or '')});"
        if m.target is None:
            raise _RunTimeError(m.loc, "missing-target", f"{m.component}.{m.kind} has no target")
        if m.kind == "moveTo":
            code, type_ = exprs.expr(m.target)
            if type_ not in VECTORS:
                raise _RunTimeError(m.loc, "type-mismatch", f"{m.component}.moveTo needs a "
                                                            f"CVector or a JVector, got a {type_}")
            return f"rt_.move_to({where}, {component}, {code});"
        method = _PATH_MOTIONS.get(m.kind)
        if method is None:
            raise _RunTimeError(m.loc, "internal", f"unknown motion kind {m.kind}")
        vias = [self._cartesian(v, m, exprs) for v in m.vias]  # the vias come first (B3)
        target = self._cartesian(m.target, m, exprs)
        arguments = [where, component]
        if m.kind == "moveVia":
            arguments.append("{" + ", ".join(vias) + "}")
        elif m.kind == "moveArc":
            if len(vias) != 1:
                raise _RunTimeError(m.loc, "missing-target",
                                    f"{m.component}.moveArc needs one via point, got {len(vias)}")
            arguments.append(vias[0])
        arguments.append(target)
        if m.kind == "contactMove" and m.force is not None:
            force = exprs.widened(m.force, "float", "a contact force")
            arguments += [loc_code(m.force.loc), force]
        return f"rt_.{method}({', '.join(arguments)});"

    def _cartesian(self, e: ir.Expr, m: ir.Motion, exprs: _Expressions) -> str:
        code, type_ = exprs.expr(e)
        if type_ != "CVector":
            raise _RunTimeError(e.loc, "type-mismatch",
                                f"{m.component}.{m.kind} needs a CVector, got a {type_}")
        return code

    def _if(self, stmt: ir.If, depth: int) -> None:
        """`if c1 b1 else if c2 b2 ... else e`: a condition runs only when the ones before
        it were false (its temporaries are written in its `else`)."""
        try:
            conditions = []
            for condition, _ in stmt.branches:
                exprs = _Expressions(self, needs_order(condition))
                conditions.append((exprs.condition(condition, "if"), exprs.prelude))
        except _RunTimeError as err:
            self.emit(depth, f"rdsl_rt::fail({loc_code(err.loc)}, {cpp_string(err.code)}, "
                             f"{cpp_string(err.message)});")
            return
        closing = 0
        for k, ((code, prelude), (_, block)) in enumerate(zip(conditions, stmt.branches,
                                                              strict=True)):
            if k == 0:
                inner = depth
                if prelude:
                    self.emit(depth, "{")
                    closing, inner = 1, depth + 1
                for line in prelude:
                    self.emit(inner, line)
                self.emit(inner, f"if ({_unwrapped(code)}) {{")
            elif prelude:
                self.emit(inner, "} else {")
                inner += 1
                closing += 1
                for line in prelude:
                    self.emit(inner, line)
                self.emit(inner, f"if ({_unwrapped(code)}) {{")
            else:
                self.emit(inner, f"}} else if ({_unwrapped(code)}) {{")
            self.block(block, inner + 1)
            self.last_comment_line = 0
        if stmt.orelse:
            self.emit(inner, "} else {")
            self.block(stmt.orelse, inner + 1)
        self.emit(inner, "}")
        for _ in range(closing):
            inner -= 1
            self.emit(inner, "}")
        self.last_comment_line = 0

    def _compound(self, stmt: ir.Stmt, exprs: _Expressions, depth: int) -> None:
        self.loops += 1
        n = self.loops
        where = loc_code(stmt.loc)
        self.emit(depth, "{")
        for line in exprs.prelude:
            self.emit(depth + 1, line)
        if isinstance(stmt, ir.Transform):
            self.emit(depth + 1, f"const rdsl_rt::TransformScope transform_{n}(rt_, {where}, "
                                 f"{self._pending});")
            self.block(stmt.body, depth + 1)
        elif isinstance(stmt, ir.Repeat) and stmt.count is None:
            self.emit(depth + 1, f"for (rdsl_rt::Int i{n} = 0;; ++i{n}) {{  // repeat forever")
            self.emit(depth + 2, f"rt_.iteration({where}, -1, i{n});")
            self.block(stmt.body, depth + 2)
            self.emit(depth + 1, "}")
        elif isinstance(stmt, ir.Repeat) and stmt.count is not None:
            count = stmt.count
            if isinstance(count, ir.Const) and isinstance(count.value, int) and count.value >= 0:
                checked = self._pending  # a count that cannot be negative: no check
            else:
                checked = f"rdsl_rt::repeat_count({loc_code(count.loc)}, {self._pending})"
            self.emit(depth + 1, f"const rdsl_rt::Int count{n} = {checked};")
            self.emit(depth + 1, f"for (rdsl_rt::Int i{n} = 0; i{n} < count{n}; ++i{n}) {{")
            self.emit(depth + 2, f"rt_.iteration({where}, count{n}, i{n});")
            self.block(stmt.body, depth + 2)
            self.emit(depth + 1, "}")
        elif isinstance(stmt, ir.While):
            self._while(stmt, depth + 1, n)
        elif isinstance(stmt, ir.Follows | ir.Together):
            kind = "follows" if isinstance(stmt, ir.Follows) else "together"
            members = (stmt.follower, stmt.master) if isinstance(stmt, ir.Follows) \
                else stmt.components
            names = ", ".join(cpp_string(c) for c in members)
            self.emit(depth + 1, f"const rdsl_rt::BlockScope {kind}_{n}(rt_, {where}, "
                                 f"{cpp_string(kind)}, {{{names}}});")
            self.block(stmt.body, depth + 1)
        elif isinstance(stmt, ir.Dispatch):
            self._dispatch(stmt, depth + 1, n)
        self.emit(depth, "}")
        self.last_comment_line = 0

    def _while(self, stmt: ir.While, depth: int, n: int) -> None:
        """`while c`: the condition before every iteration, then the iteration event (the
        executor watches a while as a repeat forever: time limit, idle loops)."""
        exprs = _Expressions(self, needs_order(stmt.condition))
        try:
            code = exprs.condition(stmt.condition, "while")
        except _RunTimeError as err:
            self.emit(depth, f"rdsl_rt::fail({loc_code(err.loc)}, {cpp_string(err.code)}, "
                             f"{cpp_string(err.message)});")
            return
        self.emit(depth, f"for (rdsl_rt::Int i{n} = 0;; ++i{n}) {{  // while")
        for line in exprs.prelude:
            self.emit(depth + 1, line)
        self.emit(depth + 1, f"if (!{_parenthesised(code)}) break;")
        self.emit(depth + 1, f"rt_.while_iteration({loc_code(stmt.loc)}, i{n});")
        self.block(stmt.body, depth + 1)
        self.emit(depth, "}")

    def _dispatch(self, stmt: ir.Dispatch, depth: int, n: int) -> None:
        """A statement on a component value: the case of the receiver's component."""
        who = f"receiver{n}"
        self.emit(depth, f"const rdsl_rt::Component {who} = {self._pending};")
        keyword = "if"
        for component, block in stmt.cases:
            self.emit(depth, f"{keyword} ({who}.is({cpp_string(component)})) {{")
            self.last_comment_line = stmt.loc.line  # each case is the dispatch's own line
            self.block(block, depth + 1)
            keyword = "} else if"
        self.emit(depth, "} else {" if stmt.cases else "{")
        self.emit(depth + 1, f"rdsl_rt::no_case({loc_code(stmt.loc)}, {who});")
        self.emit(depth, "}")


def _unwrapped(code: str) -> str:
    """A condition without the parentheses that `if (...)` already gives."""
    if code.startswith("(") and code.endswith(")") and _balanced(code[1:-1]):
        return code[1:-1]
    return code


def _balanced(code: str) -> bool:
    depth = 0
    for c in code:
        depth += {"(": 1, ")": -1}.get(c, 0)
        if depth < 0:
            return False
    return depth == 0


def _signature(function: ir.Function, names: Names, qualified: bool) -> str:
    result = "void" if function.return_type == "void" else CPP_TYPES.get(
        function.return_type, "void")
    params = ["[[maybe_unused]] Loc at"] + [
        f"[[maybe_unused]] {CPP_TYPES[names.variables[p.var].type]} {names.variables[p.var].cpp}"
        for p in function.params if p.var in names.variables]
    owner = "Program::" if qualified else ""
    return f"{result} {owner}{names.functions[function.id]}({', '.join(params)})"


def _function_comment(function: ir.Function, source: list[str]) -> str:
    line = function.loc.line
    text = source[line - 1] if 1 <= line <= len(source) else function.id
    where = f", on {function.component}" if function.component else ""
    return f"// line {line}: {comment_text(text)}  [{comment_text(function.id)}{where}]"


def _objects_source(program: ir.Program) -> list[str]:
    """The world objects (B5), handed to the executor before the first statement."""
    if not program.objects:
        return []
    out = ["  // the world objects (metres, degrees), before the first statement",
           "  rt_.objects({"]
    for o in program.objects:
        size = ", ".join(cpp_double(v) for v in o.size)
        out.append(f"      {{{cpp_string(o.name)}, {cpp_string(o.shape)}, "
                   f"{'true' if o.fixed else 'false'}, rdsl_rt::CVector{{{{{_floats(o.pose)}}}}}, "
                   f"{{{size}}}, {loc_code(o.loc)}}},")
    out.append("  });")
    return out


def read_source(program: ir.Program) -> list[str]:
    """The program's source lines, for comments ([] when the file cannot be read)."""
    try:
        return Path(program.file).read_text(encoding="utf-8", errors="replace").splitlines()
    except (OSError, ValueError):
        return []


def class_source(program: ir.Program, names: Names, source: list[str]) -> list[str]:
    """The `Program` class: declaration and member function definitions."""
    out = [
        "/// The rdsl program: its global variables, its functions and its top-level statements.",
        "class Program {",
        " public:",
        "  explicit Program(rdsl_rt::Runtime& rt) : rt_(rt) {}",
        "",
        "  /// The top-level statements, in order (A9).",
        "  void run();",
        "",
        " private:",
        "  rdsl_rt::Runtime& rt_;",
    ]
    if names.globals:
        out.append("  // global variables")
    for var in names.globals:
        info = names.variables[var]
        out.append(f"  rdsl_rt::Global<{CPP_TYPES[info.type]}> {info.cpp}"
                   f"{{{cpp_string(info.name)}}};")
    if program.functions:
        out.append("  // functions (those on abstract components: one per concrete component)")
    for function in program.functions.values():
        out.append(f"  {_signature(function, names, qualified=False)};")
    out += ["};", ""]
    globals_ = {v: names.variables[v] for v in names.globals}
    for function in program.functions.values():
        own = {v: names.variables[v] for v in names.locals.get(function.id, ())}
        visible = {**globals_, **own}
        writer = _FunctionWriter(program, names, source, visible, function.return_type)
        out.append(_function_comment(function, source))
        out.append(_signature(function, names, qualified=True) + " {")
        out.append(f"  const rdsl_rt::CallGuard call(rt_, at, {cpp_string(function.name)});")
        for info in own.values():
            if info.storage == "local":
                out.append(f"  [[maybe_unused]] rdsl_rt::Var<{CPP_TYPES[info.type]}> {info.cpp}"
                           f"{{{cpp_string(info.name)}}};")
        writer.last_comment_line = function.loc.line
        writer.block(function.body, 1)
        out += writer.lines
        if function.return_type != "void":
            out.append(f"  rdsl_rt::missing_return(at, {cpp_string(function.name)});")
        out += ["}", ""]
    writer = _FunctionWriter(program, names, source, dict(globals_), None)
    writer.block(program.body, 1)
    out.append("void Program::run() {")
    out += _objects_source(program)
    out += writer.lines
    out += ["}", ""]
    return out
