"""The registry of diagnostic codes: every code rdsl reports, in one place.

A code is one or more lower-case words joined by `-` (kebab case), printed after a message as
`[code]`. Each is an `ErrorCode` with a one-line description and a category:

- `static`: found without running the program: by `rdsl check` on the program (syntax,
  names, types, ...), on its input and command line, or by the framework on an `.ast`
  grammar file;
- `robot`: found while loading a robot description (URDF, SRDF);
- `run-time`: found by a back end while it runs or builds the program.

A code of the static checks keeps its category where a back end reports the same problem at
run time, when the value is only known then (`division-by-zero` in a function called with a
zero). docs/diagnostics.md explains every code; tests/ir/test_errorcodes.py checks that every
code the source passes to a diagnostic, and every code the C++ runtime prints, is here.

Imports nothing of the project.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Final, Literal

Category = Literal["static", "robot", "run-time"]
CATEGORIES: Final[tuple[Category, ...]] = ("static", "robot", "run-time")

_KEBAB: Final = re.compile(r"[a-z][a-z0-9]*(?:-[a-z0-9]+)*")


@dataclass(frozen=True)
class ErrorCode:
    """One diagnostic code: the code itself, what it means in one line, and its category."""

    code: str
    description: str
    category: Category

    def __str__(self) -> str:
        return self.code


class UnknownCodeError(LookupError):
    """A code that is not registered here."""


_REGISTRY: dict[str, ErrorCode] = {}

REGISTRY: Final[Mapping[str, ErrorCode]] = MappingProxyType(_REGISTRY)
"""Every registered code: the code string -> its `ErrorCode` (read-only)."""


def _code(code: str, description: str, category: Category) -> ErrorCode:
    if not _KEBAB.fullmatch(code):
        raise ValueError(f"diagnostic code {code!r} is not kebab-case")
    if code in _REGISTRY:
        raise ValueError(f"diagnostic code {code!r} is registered twice")
    if category not in CATEGORIES:
        raise ValueError(f"diagnostic code {code!r}: unknown category {category!r}")
    _REGISTRY[code] = ErrorCode(code, description, category)
    return _REGISTRY[code]


def lookup(code: str) -> ErrorCode:
    """The registered `ErrorCode` of `code`; UnknownCodeError if there is none."""
    try:
        return _REGISTRY[code]
    except KeyError:
        raise UnknownCodeError(f"unknown diagnostic code {code!r}") from None


def codes(category: Category | None = None) -> frozenset[str]:
    """The registered codes, all of them or those of one category."""
    return frozenset(c for c, e in _REGISTRY.items() if category in (None, e.category))


# --- static: the program (rdsl check) ------------------------------------------------------

# components and the `is` graph
UNKNOWN_COMPONENT = _code(
    "unknown-component", "a receiver or sync member names no component", "static")
IS_CONCRETE_SUPER = _code(
    "is-concrete-super", "`A is B` where B is a concrete component (an SRDF group)", "static")
IS_CYCLE = _code("is-cycle", "the `is` statements make a component inherit from itself",
                 "static")
ABSTRACT_WITHOUT_MEMBERS = _code(
    "abstract-without-members", "an abstract component that no concrete component inherits "
    "from (warning)", "static")

# functions: declarations, lookup, dispatch
DUPLICATE_FUNCTION = _code(
    "duplicate-function", "two function declarations with the same signature", "static")
REDECLARED_PREDEFINED = _code(
    "redeclared-predefined", "a declaration with the signature of a predefined function",
    "static")
UNKNOWN_FUNCTION = _code(
    "unknown-function", "no function of that name is available on the receiver", "static")
NO_MATCHING_OVERLOAD = _code(
    "no-matching-overload", "no declaration of the function takes arguments of these types",
    "static")
AMBIGUOUS_CALL = _code(
    "ambiguous-call", "two declarations fit a call equally well", "static")
ABSTRACT_RECEIVER = _code(
    "abstract-receiver", "an abstract component as receiver outside a function declared on it",
    "static")
MISSING_ON_MEMBER = _code(
    "missing-on-member", "a call on an abstract receiver that some concrete members cannot "
    "run", "static")
RETURN_TYPE_DIFFERS = _code(
    "return-type-differs", "dispatch on some member runs an implementation with another "
    "return type", "static")
IS_ORDER_DISPATCH = _code(
    "is-order-dispatch", "the order of `is` statements decides between two candidates "
    "(warning)", "static")

# joint targets
JVECTOR_LENGTH = _code(
    "jvector-length", "a JVector has another number of values than the component has joints",
    "static")
JOINT_LIMIT = _code(
    "joint-limit", "a JVector value lies outside the joint's limits", "static")
COMPONENT_CANNOT_MOVE = _code(
    "component-cannot-move", "a motion of a component without actuated joints (an SRDF "
    "group of fixed, passive or virtual joints only)", "static")

# names and definite assignment
UNKNOWN_VARIABLE = _code(
    "unknown-variable", "no declaration before the use names the variable", "static")
DUPLICATE_VARIABLE = _code(
    "duplicate-variable", "two declarations of one name in one scope", "static")
READ_BEFORE_ASSIGNMENT = _code(
    "read-before-assignment", "a variable is read before it has a value", "static")

# placement of statements
FUNCTION_NOT_TOP_LEVEL = _code(
    "function-not-top-level", "a function declaration inside a block", "static")
IS_NOT_TOP_LEVEL = _code("is-not-top-level", "an `is` statement inside a block", "static")
MISPLACED_RETURN = _code(
    "misplaced-return", "`return` outside a function or not its last statement", "static")
RETURN_IN_VOID = _code("return-in-void", "a `return` in a void function", "static")
MISSING_RETURN = _code(
    "missing-return", "a non-void function does not end with `return`", "static")

# types, units and constants
TYPE_MISMATCH = _code(
    "type-mismatch", "an expression's type is not one its context accepts", "static")
CVECTOR_LENGTH = _code(
    "cvector-length", "a CVector literal does not have six elements", "static")
VOID_VARIABLE = _code("void-variable", "a variable or parameter of type void", "static")
UNIT_MISMATCH = _code(
    "unit-mismatch", "a length unit where an angle belongs, or the other way round", "static")
TRANSLATE_ANGLES = _code(
    "translate-angles", "a Translate vector with angles that are not zero (warning)", "static")
SCALE_NOT_POSITIVE = _code(
    "scale-not-positive", "`Scale s` with a factor s <= 0", "static")
DIVISION_BY_ZERO = _code("division-by-zero", "a division by zero", "static")
JVECTOR_LENGTH_MISMATCH = _code(
    "jvector-length-mismatch", "`+` or `-` of two JVectors of different lengths", "static")
NEGATIVE_REPEAT_COUNT = _code(
    "negative-repeat-count", "`repeat (n)` with n < 0", "static")

# coordinated motion, world objects and settings (Part B, issue 11)
FOLLOWER_MOVED = _code(
    "follower-moved", "a motion of the follower (or of a component sharing its joints) "
    "inside its `follows` block", "static")
FOLLOWS_ITSELF = _code("follows-itself", "`S follows S`: a component follows itself", "static")
FOLLOWS_NOT_CHAIN = _code(
    "follows-not-chain", "a member of `follows` is not a chain (it has no TCP)", "static")
FOLLOWS_SHARED_JOINTS = _code(
    "follows-shared-joints", "the follower and the master of `follows` share joints", "static")
TOGETHER_MOTION_COUNT = _code(
    "together-motion-count", "the listed components of `together` issue statically different "
    "numbers of motions in the block", "static")
TOGETHER_SHARED_JOINTS = _code(
    "together-shared-joints", "two components listed in `together` share joints", "static")
GETTER_IN_TOGETHER = _code(
    "getter-in-together", "a getter or `locate` inside a `together` block", "static")
DUPLICATE_MEMBER = _code(
    "duplicate-member", "a component listed twice in `together` (error) or `sync` (warning)",
    "static")
OBJECT_NOT_TOP_LEVEL = _code(
    "object-not-top-level", "an Object variable declared inside a block", "static")
OBJECT_NOT_CONSTRUCTED = _code(
    "object-not-constructed", "an Object variable without an object constructor as its "
    "initialiser", "static")
OBJECT_ARGUMENT_NOT_CONSTANT = _code(
    "object-argument-not-constant", "an object constructor argument that is not a constant",
    "static")
OBJECT_SIZE_NOT_POSITIVE = _code(
    "object-size-not-positive", "an object size (extent, radius, height) <= 0", "static")
OBJECT_ASSIGNED = _code("object-assigned", "an assignment to an Object variable", "static")
OBJECT_CONSTRUCTOR_MISPLACED = _code(
    "object-constructor-misplaced", "an object constructor that is not the initialiser of an "
    "Object variable", "static")
SPEED_OUT_OF_RANGE = _code(
    "speed-out-of-range", "`setSpeed(f)` with a constant f outside 0 < f <= 1", "static")
FORCE_NOT_POSITIVE = _code(
    "force-not-positive", "`setMaxForce` or a `contactMove` force <= 0 (constant)", "static")

# syntax
SYNTAX_ERROR = _code("syntax-error", "the text does not follow the grammar", "static")
TAB_INDENT = _code("tab-indent", "a tab in the indentation of a line", "static")
BAD_DEDENT = _code(
    "bad-dedent", "a line indented back to no enclosing block's column", "static")
UNCLOSED_BRACKET = _code("unclosed-bracket", "a bracket that is never closed", "static")
UNTERMINATED_COMMENT = _code(
    "unterminated-comment", "a `/*` comment that is never closed", "static")
BAD_CHARACTER = _code(
    "bad-character", "a character that starts no token of the language", "static")
BAD_NUMBER = _code(
    "bad-number", "digits followed by something that makes no number", "static")
BAD_ENCODING = _code("bad-encoding", "the source is not valid UTF-8", "static")
BAD_ESCAPE = _code(
    "bad-escape", "a backslash in a string literal that starts no escape", "static")
UNTERMINATED_STRING = _code(
    "unterminated-string", "a string literal not closed on its line", "static")
CHAINED_COMPARISON = _code(
    "chained-comparison", "comparisons chained without `&&` (`a < b < c`)", "static")
PART_B_KEYWORD = _code(
    "part-b-keyword", "a Part B keyword used as a name in a Part A program", "static")
# Part B types and calls (docs/language.md B2-B7; analysis/types.py, receivers.py, ...).
NON_BOOL_CONDITION = _code(
    "non-bool-condition", "the condition of `if` or `while` is not a bool", "static")
RECEIVER_NOT_COMPONENT = _code(
    "receiver-not-component", "a call receiver or coordination member is a value that is not "
    "a component", "static")
FIELD_NOT_CVECTOR = _code(
    "field-not-cvector", "a field (`.x` ... `.yaw`) of something that is not a CVector",
    "static")
UNKNOWN_FIELD = _code(
    "unknown-field", "a CVector field other than x y z roll pitch yaw", "static")
STRING_OUTSIDE_PRINT = _code(
    "string-outside-print", "a string literal that is not an argument of `print`", "static")
JVECTOR_COMPONENT_MISMATCH = _code(
    "jvector-component-mismatch", "a `JVector<A>` given to the `moveTo` of a component that "
    "is not A and does not inherit from it", "static")
JVECTOR_MIXED_JOINTS = _code(
    "jvector-mixed-joints", "`JVector<C>` of an abstract C whose concrete members have "
    "different joints", "static")
MISSING_IMPLEMENTATION = _code(
    "missing-implementation", "a concrete member lacks an implementation of an abstract "
    "function declaration", "static")
ABSTRACT_CONCRETE = _code(
    "abstract-concrete", "`abstract` of a concrete component (an SRDF group)", "static")
NEEDS_CHAIN = _code(
    "needs-chain", "a function that needs a tool centre point called on a component that is "
    "not a chain", "static")
LOCATE_NOT_OBJECT = _code(
    "locate-not-object", "`locate` of something that is not an Object", "static")
NEEDS_GRIPPER = _code(
    "needs-gripper", "`holding` called on a component that is not a gripper", "static")

# --- static: the input and the command line -----------------------------------------------

USAGE = _code("usage", "the command line is wrong (an option that needs another, a value "
              "the robot does not have)", "static")
UNREADABLE_FILE = _code(
    "unreadable-file", "the program file cannot be read", "static")
FILE_TOO_LARGE = _code(
    "file-too-large", "the program file is larger than rdsl accepts (16 MiB)", "static")
INTERNAL_ERROR = _code(
    "internal-error", "rdsl itself failed while checking the program (a bug)", "static")

# --- static: the framework's .ast grammar files --------------------------------------------

GRAMMAR_SYNTAX = _code(
    "grammar-syntax", "an .ast file does not follow the .ast syntax", "static")
GRAMMAR_DUPLICATE_TYPE = _code(
    "grammar-duplicate-type", "an .ast file declares a node type twice", "static")
GRAMMAR_RESERVED_NAME = _code(
    "grammar-reserved-name", "a node type or component name that the framework reserves",
    "static")
GRAMMAR_TYPE_NAME = _code(
    "grammar-type-name", "a node type name that does not start with an upper-case letter",
    "static")
GRAMMAR_UNKNOWN_TYPE = _code(
    "grammar-unknown-type", "a supertype or component type that the .ast file does not "
    "declare", "static")
GRAMMAR_COMPONENT_NAME = _code(
    "grammar-component-name", "a component name that does not start with a letter", "static")
GRAMMAR_TOKEN_TYPE = _code(
    "grammar-token-type", "a token type that is no builtin and no importable name", "static")
GRAMMAR_INHERITANCE_CYCLE = _code(
    "grammar-inheritance-cycle", "node types that are their own supertypes", "static")
GRAMMAR_DUPLICATE_COMPONENT = _code(
    "grammar-duplicate-component", "two components of a node type with the same name or "
    "accessor", "static")

# --- robot: loading a URDF and an SRDF -------------------------------------------------------

ROBOT_FILE = _code(
    "robot-file", "a robot description file cannot be read", "robot")
ROBOT_XML = _code("robot-xml", "a robot description file is not well-formed XML", "robot")
ROBOT_XML_FORBIDDEN = _code(
    "robot-xml-forbidden", "a robot description declares a DTD or an entity", "robot")
ROBOT_URDF = _code("robot-urdf", "the URDF is structurally wrong", "robot")
ROBOT_MISSING_LIMITS = _code(
    "robot-missing-limits", "a revolute or prismatic joint lacks a limit", "robot")
ROBOT_UNKNOWN_MIMIC = _code(
    "robot-unknown-mimic", "a URDF joint mimics a joint the URDF lacks (warning: it is read "
    "as an ordinary joint, as MoveIt reads it)", "robot")
ROBOT_DEFAULT_LIMITS = _code(
    "robot-default-limits", "a revolute or prismatic joint's <limit> lacks lower or upper "
    "(warning: taken as 0, as urdfdom takes it)", "robot")
ROBOT_SRDF = _code("robot-srdf", "the SRDF is structurally wrong", "robot")
ROBOT_UNKNOWN_JOINT = _code(
    "robot-unknown-joint", "an SRDF element names a joint that the URDF does not have "
    "(warning: the element is skipped, as MoveIt skips it)", "robot")
ROBOT_UNKNOWN_LINK = _code(
    "robot-unknown-link", "an SRDF element names a link that the URDF does not have "
    "(warning: the element is skipped)", "robot")
ROBOT_UNKNOWN_GROUP = _code(
    "robot-unknown-group", "an SRDF element names a group that the SRDF does not declare or "
    "that is skipped (warning: the element is skipped)", "robot")
ROBOT_NOT_A_CHAIN = _code(
    "robot-not-a-chain", "an SRDF chain whose tip is not below its base in the URDF tree "
    "(warning: the chain is skipped)", "robot")
ROBOT_MISSING_ATTRIBUTE = _code(
    "robot-missing-attribute", "an SRDF element lacks an attribute it needs (warning: the "
    "element is skipped)", "robot")
ROBOT_NO_GROUPS = _code(
    "robot-no-groups", "the SRDF declares no group: the robot has no components (warning)",
    "robot")
ROBOT_STATE_OTHER_JOINT = _code(
    "robot-state-other-joint", "a group state sets a joint that is no actuated joint of its "
    "group (warning: the value is skipped)", "robot")
ROBOT_STATE_JOINT = _code(
    "robot-state-joint", "a group state leaves a joint of its group unset", "robot")
ROBOT_STATE_LIMITS = _code(
    "robot-state-limits", "a group state value lies outside the joint's limits", "robot")
ROBOT_STATE_CLAMPED = _code(
    "robot-state-clamped", "a group state value lies at most 0.05 outside the joint's limits "
    "(warning: clamped to the limit)", "robot")
ROBOT_UNKNOWN_STATE = _code(
    "robot-unknown-state", "the default start state is not a group state of the SRDF",
    "robot")
ROBOT_UNKNOWN = _code("robot-unknown", "no robot of that name in the robot library", "robot")

# --- run-time: the back ends ---------------------------------------------------------------

BAD_TRANSFORMATION = _code(
    "bad-transformation", "a transformation from a value it cannot be made of (not finite)",
    "run-time")
INT_OVERFLOW = _code("int-overflow", "an int result does not fit in 64 bits", "run-time")
VECTOR_LENGTH = _code(
    "vector-length", "arithmetic on vectors of different lengths, or a CVector of another "
    "length than six", "run-time")
CALL_DEPTH = _code("call-depth", "calls nest deeper than 100 (unbounded recursion)",
                   "run-time")
NESTING_TOO_DEEP = _code(
    "nesting-too-deep", "calls and blocks nest too deeply for the interpreter", "run-time")
UNREACHABLE_POSE = _code(  # static: rdsl check finds targets beyond reach (analysis/reach.py)
    "unreachable-pose", "no configuration puts the tool at a Cartesian target: beyond the "
    "chain's reach (check), or no inverse kinematics solution (run time)", "static")
PLANNING_FAILED = _code(
    "planning-failed", "the planner or the robot could not carry out a motion", "run-time")
UNKNOWN_JOINT = _code(
    "unknown-joint", "a motion names a joint the planner knows nothing of", "run-time")
COLLISION = _code(
    "collision", "two robot links touch in the simulation (a warning, or an error under "
    "--on-collision stop)", "run-time")
SIMULATOR = _code(
    "simulator", "the PyBullet simulation itself failed", "run-time")
CANNOT_WRITE = _code(
    "cannot-write", "an output file of the run (recording, image) cannot be written",
    "run-time")
MISSING_TARGET = _code(
    "missing-target", "a lowered motion without a target (a bug in lowering)", "run-time")
VOID_VALUE = _code(
    "void-value", "the value of a void function is used (a bug in lowering)", "run-time")
ARITY = _code(
    "arity", "a call with another number of arguments than parameters (a bug in lowering)",
    "run-time")
TOGETHER_COUNT = _code(  # static where both counts are known (the statics' own code)
    "together-count", "the components of a together block issued different numbers of "
    "motions (found at run time)", "run-time")
# `getter-in-together` and `follower-moved` are also found at run time (the trace back end):
# registered once, above, as static codes (merge of wt-checks with wt-interp).
SETTER_RANGE = _code(
    "setter-range", "setSpeed outside (0, 1], or a contact force / setMaxForce not > 0 "
    "(found at run time)", "run-time")
BACKEND_UNSUPPORTED = _code(
    "backend-unsupported", "the executor does not run this construct yet (a C++ executor "
    "without a Part B entry point)", "run-time")
PATH_INFEASIBLE = _code(
    "path-infeasible", "inverse kinematics cannot follow a straight or arc path within 1 mm "
    "and 1 degree everywhere, or a joint jumps on it", "run-time")
ARC_COLLINEAR = _code(
    "arc-collinear", "no circle passes through a moveArc's start, via and end: they are "
    "collinear or two coincide", "run-time")
FOLLOW_INFEASIBLE = _code(
    "follow-infeasible", "a follower cannot keep its pose relative to its master along the "
    "master's path", "run-time")
OUTSIDE_WORKSPACE = _code(
    "outside-workspace", "a moveRelative or contactMove path leaves the chain's workspace",
    "run-time")
LOCATE_FAILED = _code(
    "locate-failed", "the MoveIt package's `locate` found no TF frame named after the object "
    "within its timeout", "run-time")
INTERNAL = _code(
    "internal", "a lowered construct the back end does not know (a bug)", "run-time")
