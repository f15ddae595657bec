"""Types of expressions and expected types of contexts (docs/language.md A3, A5).

Types are the names `int float CVector JVector Transformation void`, and `error` for an
expression whose problem is already reported (or whose name or call does not resolve:
name_binding and function_lookup report those). An operand of type `error` makes its
operator `error` too, silently: one mistake gives one diagnostic, never a cascade.

Expressions (A3):
- a number literal is an `int` when written as digits without a unit, else a `float` (a
  unit converts: `25 mm` is 0.025 m, `1 rad` 57.29...°);
- `+ -`: int with int is int, numbers otherwise float; CVector with CVector, JVector with
  JVector of the same length where both lengths are known (`jvector-length-mismatch`);
  `*`: numbers, number with vector either way round; `/`: numbers (always a float),
  vector by number; unary `-` on numbers and vectors; `<<` on two Transformations;
- vector literals: their elements are numbers; a CVector has exactly six (`cvector-length`);
- `Scale s`, `RotateX/Y/Z a` take a number, `Translate v` a CVector; all are Transformations;
- a variable has its declared type, a call its function's return type
  (`function_lookup.resolve`).

Contexts (A3: every context has a set of expected types; `int` widens to `float`):
the initialiser of a variable and the value assigned to it (its declared type), `return`
(the function's return type), `repeat (n)` (`int`), `transform E` (`Transformation`),
vector elements and transformation arguments as above. (`sync` members are components:
a name there that is no component, a variable included, is components.py's
`unknown-component`.) Call arguments are matched against the parameters by overload resolution
(function_lookup: `no-matching-overload`), not here. A mismatch names both types
(`type-mismatch`). A variable or parameter cannot be `void` (`void-variable`).

Part B (B2):
- bools, comparisons, `&& || !` and the conditions of `if`/`while` are conditions.py's
  equations of these attributes; a condition that is no bool is `non-bool-condition`;
- a component name in an expression is a component value of that component's type (an
  abstract one only inside a function declared on it, where it means the running component);
  a variable of a component type has it; contexts accept a subtype (component_types.py);
- `JVector<C>`: a JVector literal or untyped JVector converts to it where its length fits C's
  joints (`jvector-length`), a `JVector<A>` given to `C.moveTo` must be one C may take
  (`jvector-component-mismatch`, naming both);
- `p.x` ... `p.yaw` are floats of a CVector (`field-not-cvector` on anything else,
  `unknown-field` for another name); `Pose p` takes a CVector and is a Transformation;
- a string literal is a `string`, allowed only as an argument of `print`
  (`string-outside-print`); the prelude directions are CVectors.

Units (A4) are `units.py`'s concern. `Translate v` with non-zero angles in a statically
known `v` is a warning (`translate-angles`).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import attrs

from rdsl.analysis import component_types as component_types_
from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import diagnostics as diagnostics_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import placement as placement_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List, Node
from rdsl.ast_spec.rdsl_nodes import (
    Add,
    Assign,
    Binary,
    Call,
    CallStmt,
    Compilation,
    Compose,
    CVectorLit,
    Div,
    Expr,
    Field,
    JVectorLit,
    MirrorLit,
    Mul,
    Neg,
    NumLit,
    Param,
    PoseLit,
    Program,
    Repeat,
    Return,
    RotateLit,
    ScaleLit,
    StringLit,
    Sub,
    TransformBlock,
    TranslateLit,
    Unary,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Diagnostic, error, warning
from rdsl.ir.transformation import translate_has_angles
from rdsl.ir.vectors import CVectorValue

aspect = Aspect(__name__)

ERROR = "error"
"""The type of an expression whose problem has been reported: accepted everywhere."""
NUMBERS = ("int", "float")
VECTORS = ("CVector", "JVector")
CVECTOR_SIZE = 6
CVECTOR_SLOTS = ("x", "y", "z", "roll", "pitch", "yaw")


def accepts(expected: tuple[str, ...], actual: str) -> bool:
    """Whether a value of type `actual` fits a context expecting one of `expected`:
    the same type, `int` where a `float` is expected, or an already reported `error`
    (the Part A rule; `accepts_at` adds the component and JVector<C> conversions)."""
    return actual == ERROR or actual in expected or (actual == "int" and "float" in expected)


def accepts_at(node: Node, expected: tuple[str, ...], actual: str) -> bool:
    """`accepts`, with the conversions of B2 (component_types.conversion)."""
    if accepts(expected, actual):
        return True
    root = components_.compilation_of(node)
    return any(component_types_.converts(root, t, actual) for t in expected)


def _describe(expected: tuple[str, ...]) -> str:
    if expected == NUMBERS:
        return "a number (int or float)"
    return " or ".join(expected)


# ---------------------------------------------------------------- expression types


@attrs.frozen
class Typing:
    """The type of an expression and, if the expression itself is ill-typed (an operator
    applied to the wrong types), the diagnostic saying so."""

    type: str
    problem: Diagnostic | None = None


_PLAIN: Mapping[str, Typing] = MappingProxyType({
    t: Typing(t) for t in ("int", "float", "CVector", "JVector", "Transformation", "void",
                           "bool", "Object", "string", ERROR)})
"""The problem-free `Typing` of each type, shared: most expressions have one, and a frozen
value needs no copy per expression (fewer objects to build, and for the collector to scan)."""


def plain(type_name: str) -> Typing:
    """The `Typing` of an expression of type `type_name` without a problem of its own."""
    found = _PLAIN.get(type_name)
    return found if found is not None else Typing(type_name)


def operator_mismatch(e: Binary | Unary, symbol: str, *operands: str) -> Typing:
    if "string" in operands:
        return plain(ERROR)  # string-outside-print says what is wrong (strings.py)
    shown = " and ".join(operands)
    return Typing(ERROR, error(span_of(e), "type-mismatch",
                               f"operator '{symbol}' cannot be applied to {shown}"))


@aspect.syn(Expr)
def typing(e: Expr) -> Typing:
    """The type of `e` and its own type problem (default, for an expression kind no other
    equation types: the error type)."""
    return plain(ERROR)


def _number_type(e: NumLit) -> str:
    return "int" if e.is_int and e.unit == "" else "float"


@typing.equation(NumLit)
def _number(e: NumLit) -> Typing:
    return plain(_number_type(e))


@typing.equation(VarUse)
def _variable(e: VarUse) -> Typing:
    declaration = name_binding_.decl(e)
    if declaration is None:
        if name_binding_.names_component(e):
            return _component_value(e)
        if name_binding_.names_prelude(e):
            return plain("CVector")
        return plain(ERROR)  # unknown-variable, reported by name binding
    declared = name_binding_.declared_type(declaration)
    if declared == "void" or not component_types_.is_known(components_.compilation_of(e),
                                                           declared):
        return plain(ERROR)  # void-variable, unknown-component: reported
    return plain(declared)


def _component_value(e: VarUse) -> Typing:
    """A component name as a value (B2); an abstract one means the running component, so
    only inside a function declared on it."""
    root = components_.compilation_of(e)
    component = components_.components(root)[e.name]
    if component.is_concrete:
        return plain(e.name)
    func = placement_.enclosing_function(e)
    if func is not None and func.receiver is not None and func.receiver.name == e.name:
        return plain(e.name)
    members = components_.concrete_members(root, e.name)
    example = f" (its members: {', '.join(members)})" if members else ""
    return Typing(ERROR, error(span_of(e), "abstract-receiver",
                               f"'{e.name}' is an abstract component; it can be used as a "
                               f"value only inside a function declared on {e.name}",
                               f"name a concrete component instead{example}"))


@typing.equation(Call)
def _call(e: Call) -> Typing:
    func = function_lookup_.resolve(e)
    if func is None:
        return plain(ERROR)
    returned = function_lookup_.call_return_type(e, func)
    if not component_types_.is_known(components_.compilation_of(e), returned):
        return plain(ERROR)
    return plain(returned)


@typing.equation(StringLit)
def _string(e: StringLit) -> Typing:
    return plain("string")  # outside print: string-outside-print


@typing.equation(Field)
def _field(e: Field) -> Typing:
    target = type_of(e.target)
    if target == ERROR:
        return plain(ERROR)
    if target != "CVector":
        return Typing(ERROR, error(span_of(e), "field-not-cvector",
                                   f"field '{e.name}' of a {target}: only a CVector has "
                                   "fields", "the fields are x y z roll pitch yaw"))
    if e.name not in CVECTOR_SLOTS:
        return Typing(ERROR, error(span_of(e), "unknown-field",
                                   f"a CVector has no field '{e.name}'"
                                   f"{diagnostics_.suggestion(e.name, CVECTOR_SLOTS)}",
                                   "the fields are x y z roll pitch yaw"))
    return plain("float")


@typing.equation(PoseLit)
def _pose(e: PoseLit) -> Typing:
    return plain("Transformation")  # the frame is a context


@typing.equation(CVectorLit)
def _cvector(e: CVectorLit) -> Typing:
    return plain("CVector")  # elements and size: checked as contexts, no cascade


@typing.equation(JVectorLit)
def _jvector(e: JVectorLit) -> Typing:
    return plain("JVector")


def _additive(e: Add | Sub, symbol: str) -> Typing:
    left, right = type_of(e.left), type_of(e.right)
    if ERROR in (left, right):
        return plain(ERROR)
    if left in NUMBERS and right in NUMBERS:
        return plain("int" if left == right == "int" else "float")
    if left == right and left in VECTORS:
        sizes = jvector_length(e.left), jvector_length(e.right)
        if left == "JVector" and None not in sizes and sizes[0] != sizes[1]:
            return Typing(ERROR, error(span_of(e), "jvector-length-mismatch",
                                       f"operator '{symbol}' needs JVectors of one length, "
                                       f"found {sizes[0]} and {sizes[1]} elements"))
        return plain(left)
    return operator_mismatch(e, symbol, left, right)


@typing.equation(Add)
def _add(e: Add) -> Typing:
    return _additive(e, "+")


@typing.equation(Sub)
def _sub(e: Sub) -> Typing:
    return _additive(e, "-")


@typing.equation(Mul)
def _mul(e: Mul) -> Typing:
    left, right = type_of(e.left), type_of(e.right)
    if ERROR in (left, right):
        return plain(ERROR)
    if left in NUMBERS and right in NUMBERS:
        return plain("int" if left == right == "int" else "float")
    if left in NUMBERS and right in VECTORS:
        return plain(right)
    if left in VECTORS and right in NUMBERS:
        return plain(left)
    return operator_mismatch(e, "*", left, right)


@typing.equation(Div)
def _div(e: Div) -> Typing:
    left, right = type_of(e.left), type_of(e.right)
    if ERROR in (left, right):
        return plain(ERROR)
    if left in NUMBERS and right in NUMBERS:
        return plain("float")  # A3: int / int is a float
    if left in VECTORS and right in NUMBERS:
        return plain(left)
    return operator_mismatch(e, "/", left, right)


@typing.equation(Compose)
def _compose(e: Compose) -> Typing:
    left, right = type_of(e.left), type_of(e.right)
    if ERROR in (left, right):
        return plain(ERROR)
    if left == right == "Transformation":
        return plain("Transformation")
    return operator_mismatch(e, "<<", left, right)


@typing.equation(Neg)
def _neg(e: Neg) -> Typing:
    operand = type_of(e.operand)
    if operand == ERROR or operand in NUMBERS or operand in VECTORS:
        return plain(operand)
    return operator_mismatch(e, "-", operand)


@typing.equation(ScaleLit)
def _scale(e: ScaleLit) -> Typing:
    return plain("Transformation")  # the factor is a context


@typing.equation(TranslateLit)
def _translate(e: TranslateLit) -> Typing:
    return plain("Transformation")


@typing.equation(RotateLit)
def _rotate(e: RotateLit) -> Typing:
    return plain("Transformation")


@typing.equation(MirrorLit)
def _mirror(e: MirrorLit) -> Typing:
    return plain("Transformation")


@aspect.syn(Expr)
def jvector_length(e: Expr) -> int | None:
    """The number of elements of a JVector expression where it is known statically (a
    literal, a variable holding its initialiser, arithmetic on those), else None."""
    return None


@jvector_length.equation(JVectorLit)
def _literal_length(e: JVectorLit) -> int | None:
    return len(e.element_list)


@jvector_length.equation(VarUse)
def _variable_length(e: VarUse) -> int | None:
    declaration = name_binding_.decl(e)
    typed = _typed_length(e, type_of(e))
    if typed is not None:
        return typed
    if (isinstance(declaration, VarDecl) and declaration.type.name == "JVector"
            and declaration.init is not None and not name_binding_.is_assigned(declaration)):
        return jvector_length(declaration.init)
    return None


def _either_length(left: Expr, right: Expr) -> int | None:
    found = jvector_length(left)
    return found if found is not None else jvector_length(right)


@jvector_length.equation(Add)
def _add_length(e: Add) -> int | None:
    return _either_length(e.left, e.right)


@jvector_length.equation(Sub)
def _sub_length(e: Sub) -> int | None:
    return _either_length(e.left, e.right)


@jvector_length.equation(Mul)
def _mul_length(e: Mul) -> int | None:
    return _either_length(e.left, e.right)


@jvector_length.equation(Div)
def _div_length(e: Div) -> int | None:
    return jvector_length(e.left)


@jvector_length.equation(Neg)
def _neg_length(e: Neg) -> int | None:
    return jvector_length(e.operand)


@jvector_length.equation(Call)
def _call_length(e: Call) -> int | None:
    return _typed_length(e, type_of(e))


def _typed_length(node: Node, type_name: str) -> int | None:
    """The length of a `JVector<C>`: C's joint count (for an abstract C, its members'
    when they agree), or None."""
    component = component_types_.jvector_component(type_name)
    return None if component is None else joint_count(node, component)


def joint_count(node: Node, component: str) -> int | None:
    """How many joints a JVector for `component` has: a concrete one's, or the one count
    every concrete member of an abstract one has (None when they differ or there are none)."""
    root = components_.compilation_of(node)
    counts = {len(root.model.groups[m].joints)
              for m in components_.concrete_members(root, component)}
    return counts.pop() if len(counts) == 1 else None


def type_of(e: Expr) -> str:
    """The type of expression `e`: "int", "float", "CVector", "JVector",
    "Transformation", "void", "bool", "Object", "string", a component type (a component's
    name), "JVector<C>", or "error" (a problem already reported). A number literal's is
    read off its tokens, as its equation does, without a memo entry (see `literal`)."""
    if isinstance(e, NumLit):
        return _number_type(e)
    return typing(e).type


# ---------------------------------------------------------------- contexts


@attrs.frozen
class Expectation:
    """What the context of an expression expects: the accepted types and how to name the
    context in a message. `checked` is False where another aspect reports a mismatch
    (call arguments: overload resolution)."""

    types: tuple[str, ...]
    context: str
    checked: bool = True
    code: str = "type-mismatch"


# The expectations that do not depend on names, built once and shared (frozen values).
_REPEAT_COUNT = Expectation(("int",), "the count of repeat")
_TRANSFORMED_BLOCK = Expectation(("Transformation",), "a transformed block")
_SCALE_FACTOR = Expectation(NUMBERS, "Scale")
_TRANSLATE_OFFSET = Expectation(("CVector",), "Translate")
_POSE_FRAME = Expectation(("CVector",), "Pose")
_ROTATE_ANGLES: Mapping[str, Expectation] = MappingProxyType({
    name: Expectation(NUMBERS, name) for name in ("RotateX", "RotateY", "RotateZ")})
_SHARED_ELEMENTS = 16
"""Element expectations are shared for this many leading elements of a vector literal."""
_CVECTOR_ELEMENTS = tuple(Expectation(NUMBERS, f"element {i + 1} of a CVector")
                          for i in range(_SHARED_ELEMENTS))
_JVECTOR_ELEMENTS = tuple(Expectation(NUMBERS, f"element {i + 1} of a JVector")
                          for i in range(_SHARED_ELEMENTS))


def _element_expectation(shared: tuple[Expectation, ...], vector: str,
                         index: int) -> Expectation:
    """What element `index` (from 0) of a vector literal expects."""
    if index < len(shared):
        return shared[index]
    return Expectation(NUMBERS, f"element {index + 1} of a {vector}")


expectation = aspect.inh("expectation", on=Expr, params=0)
"""`expectation(e)`: what the context of `e` expects, or None where anything goes (the
operands of operators, whose rules are the operator's; a call statement)."""


def expected_types(e: Expr) -> tuple[str, ...] | None:
    """The types the context of `e` accepts (int widening to float aside), or None."""
    found: Expectation | None = expectation(e)
    return None if found is None else found.types


@expectation.equation(Compilation)
def _nothing_at_root(root: Compilation, child: Node) -> Expectation | None:
    return None


@expectation.equation(Program)
def _nothing_at_top(program: Program, child: Node) -> Expectation | None:
    return None


@expectation.equation(Binary)
def _operands(e: Binary, child: Node) -> Expectation | None:
    return None


@expectation.equation(Unary)
def _operand(e: Unary, child: Node) -> Expectation | None:
    return None


@expectation.equation(CallStmt)
def _call_statement(stmt: CallStmt, child: Node) -> Expectation | None:
    return None  # a call statement discards the value, of any type


@expectation.equation(VarDecl)
def _initialiser(d: VarDecl, child: Node) -> Expectation | None:
    declared = name_binding_.declared_type(d)
    if declared == "void":
        return None  # void-variable, reported on the declaration
    return Expectation((declared,), f"the initialiser of {declared} variable '{d.name}'")


@expectation.equation(PoseLit)
def _pose_frame(t: PoseLit, child: Node) -> Expectation | None:
    return _POSE_FRAME


@expectation.equation(Field)
def _field_target(e: Field, child: Node) -> Expectation | None:
    return None  # the field's own typing names what is wrong


@expectation.equation(Assign)
def _assigned_value(a: Assign, child: Node) -> Expectation | None:
    if child is a.target:
        return None
    declaration = name_binding_.decl(a.target)
    if declaration is None or name_binding_.declared_type(declaration) == "void":
        return None
    declared = name_binding_.declared_type(declaration)
    return Expectation((declared,), f"the assignment to {declared} variable '{a.target.name}'")


@expectation.equation(Return)
def _returned_value(r: Return, child: Node) -> Expectation | None:
    func = placement_.enclosing_function(r)
    if func is None or placement_.is_void(func):
        return None  # misplaced-return / return-in-void: placement's concern
    returned = function_lookup_.return_type(func)
    return Expectation((returned,), f"the return value of {returned} function '{func.name}'")


@expectation.equation(Repeat)
def _repeat_count(r: Repeat, child: Node) -> Expectation | None:
    return _REPEAT_COUNT


@expectation.equation(TransformBlock)
def _transform(t: TransformBlock, child: Node) -> Expectation | None:
    return _TRANSFORMED_BLOCK


@expectation.equation(CVectorLit)
def _cvector_element(v: CVectorLit, child: Node) -> Expectation | None:
    return _element_expectation(_CVECTOR_ELEMENTS, "CVector", child.child_index)


@expectation.equation(JVectorLit)
def _jvector_element(v: JVectorLit, child: Node) -> Expectation | None:
    return _element_expectation(_JVECTOR_ELEMENTS, "JVector", child.child_index)


@expectation.equation(ScaleLit)
def _scale_factor(t: ScaleLit, child: Node) -> Expectation | None:
    return _SCALE_FACTOR


@expectation.equation(RotateLit)
def _rotate_angle(t: RotateLit, child: Node) -> Expectation | None:
    name = type(t).__name__.removesuffix("Lit")
    found = _ROTATE_ANGLES.get(name)
    return found if found is not None else Expectation(NUMBERS, name)


@expectation.equation(TranslateLit)
def _translate_offset(t: TranslateLit, child: Node) -> Expectation | None:
    return _TRANSLATE_OFFSET


@expectation.equation(Call)
def _argument(call: Call, child: Node) -> Expectation | None:
    if child is call.receiver_expr:
        return None  # a receiver: receivers.py checks it is a component
    func = function_lookup_.resolve(call)
    if func is None:
        return None
    if predefined_.variadic_minimum(func) is not None:
        return None if func.name == "print" else Expectation(
            ("CVector",), f"argument {child.child_index + 1} of '{func.name}'", checked=False)
    if child.child_index >= len(func.param_list):
        return None
    param = func.param_list[child.child_index]
    return Expectation((name_binding_.declared_type(param),),
                       f"argument {child.child_index + 1} of '{func.name}'", checked=False)


def _known_expectation(node: Node, expected: Expectation) -> Expectation | None:
    """The expectation, or None when its type names an unknown component (reported where
    the type is written)."""
    root = components_.compilation_of(node)
    return expected if all(component_types_.is_known(root, t) for t in expected.types) \
        else None


def _context_mismatch(e: Expr) -> bool:
    holder = e.parent.parent if isinstance(e.parent, List) else e.parent
    if isinstance(holder, Binary | Unary | Call | CallStmt):
        return False  # no checked expectation there: skip the inherited walk (speed)
    if isinstance(holder, CVectorLit | JVectorLit):
        # An element expects a number (`_element_expectation`): decided without demanding
        # the inherited attribute, a third of the demands of a file of motions.
        element = type_of(e)
        return element != "string" and not accepts(NUMBERS, element)
    found: Expectation | None = expectation(e)
    if found is not None and len(found.types) == 1 and found.types[0] not in _PLAIN:
        found = _known_expectation(e, found)
    actual = type_of(e)
    if actual == "string":
        return False  # string-outside-print (strings.py)
    return found is not None and found.checked and not accepts_at(e, found.types, actual)


def _context_problem(e: Expr) -> Diagnostic:
    found: Expectation = expectation(e)
    actual = type_of(e)
    if found.code == "non-bool-condition":
        return error(span_of(e), "non-bool-condition",
                     f"{found.context} must be a bool, found {actual}",
                     "nothing converts to bool: compare, e.g. `x > 0`")
    notes = _why_not(e, found.types, actual)
    return error(span_of(e), found.code,
                 f"{found.context} expects {_describe(found.types)}, found {actual}", *notes)


def _why_not(node: Node, expected: tuple[str, ...], actual: str) -> tuple[str, ...]:
    """A note when a component value or `JVector<C>` does not fit a component type."""
    if len(expected) != 1:
        return ()
    (wanted,) = expected
    if component_types_.is_component_type(wanted) \
            and component_types_.is_component_type(actual):
        return (f"{actual} is not {wanted} and does not inherit from it",)
    of_wanted = component_types_.jvector_component(wanted)
    of_actual = component_types_.jvector_component(actual)
    if of_wanted is not None and of_actual is not None:
        return (f"a JVector for {of_actual} is one for {of_wanted} only when {of_wanted} "
                f"is or inherits from {of_actual}",)
    return ()


@aspect.contribute("problems", on=Expr, each=True)
def _expression_problems(e: Expr) -> tuple[Diagnostic, ...]:
    """The expression's own type problem (an operator applied to the wrong types), else a
    mismatch with what its context expects (an ill-typed expression has the type `error`,
    which every context accepts). One contribution for both: it runs on every expression.
    A number literal has no type problem of its own, and no memo entry is made for it."""
    problem = None if isinstance(e, NumLit) else typing(e).problem
    if problem is not None:
        return (problem,)
    return (_context_problem(e),) if _context_mismatch(e) else ()


@aspect.contribute("problems", on=CVectorLit,
                   when=lambda v: len(v.element_list) != CVECTOR_SIZE, each=True)
def _cvector_size(v: CVectorLit) -> list[Diagnostic]:
    return [error(span_of(v), "cvector-length",
                  f"a CVector has {CVECTOR_SIZE} elements (x y z roll pitch yaw), found "
                  f"{len(v.element_list)}")]


def _is_void_declaration(d: VarDecl | Param) -> bool:
    return d.type.name == "void"


@aspect.contribute("problems", on=VarDecl, when=_is_void_declaration, each=True)
def _void_variable(d: VarDecl) -> list[Diagnostic]:
    return [error(span_of(d), "void-variable", f"variable '{d.name}' cannot have type void",
                  "void is only the return type of a function that returns nothing")]


@aspect.contribute("problems", on=Param, when=_is_void_declaration, each=True)
def _void_parameter(p: Param) -> list[Diagnostic]:
    return [error(span_of(p), "void-variable", f"parameter '{p.name}' cannot have type void",
                  "void is only the return type of a function that returns nothing")]


# ---------------------------------------------------------------- Translate (A5)


def _translate_with_angles(t: TranslateLit) -> bool:
    value = constants_.const_value(t.offset)
    return isinstance(value, CVectorValue) and translate_has_angles(value)


@aspect.contribute("problems", on=TranslateLit, when=_translate_with_angles, each=True)
def _translate_angles(t: TranslateLit) -> list[Diagnostic]:
    return [warning(span_of(t.offset), "translate-angles",
                    "the angles of a Translate vector are ignored: they should be 0",
                    "Translate moves positions only; use RotateX/Y/Z to turn")]

