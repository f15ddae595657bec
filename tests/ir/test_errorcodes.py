"""The registry of diagnostic codes (`rdsl.ir.errorcodes`) is complete and well-formed.

Every code the Python source hands to a diagnostic and every code the C++ runtime prints
must be registered. The Python scan finds the callables that take a diagnostic code by their
parameter (or attrs field) named `code`, and reads the string literals given for it: as
arguments, as defaults, and through a local variable assigned literals. As a second net,
every hyphenated kebab-case string literal in the package is a registered code or one of the
few other words listed here (so a code given to a helper the first scan cannot see is still
noticed).
"""

from __future__ import annotations

import ast
import re
from collections import defaultdict
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import pytest

from rdsl.ir import errorcodes
from rdsl.ir.errorcodes import REGISTRY, ErrorCode, UnknownCodeError, codes, lookup

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "rdsl"
RUNTIME = ROOT / "backends" / "cpp" / "runtime" / "rdsl_runtime"
KEBAB = re.compile(r"[a-z][a-z0-9]*(?:-[a-z0-9]+)*")

#: Hyphenated words in the source that are not diagnostic codes.
NOT_CODES = {
    "utf-8", "sans-serif",  # an encoding, a font family
    "cmeel-eigen",  # a PyPI distribution
    "rdsl-cpp-codegen", "rdsl-deep-attribute",  # thread names
    "move-joints", "move-pose",  # kinds of predefined functions (analysis/predefined.py)
    "time-limit", "idle-loop", "not-settled", "no-contact",  # kinds of trace events
    "run-time",  # a category of the registry
    "non-collection",  # a word of a message (aspects/weave.py)
}

#: The C++ runtime's calls that print a code: `fail(loc, "code", ...)` and the like.
CPP_CALLS = ("fail", "motion_error", "warn")
_CPP_CODE = re.compile(r"\b(" + "|".join(CPP_CALLS) + r")\(\s*[^,;()]*,\s*\"([^\"]*)\"")
_CPP_HYPHENATED = re.compile(r"\"([a-z][a-z0-9]*(?:-[a-z0-9]+)+)\"")


@cache
def modules() -> dict[Path, ast.Module]:
    """Every module of the package `rdsl`: rdsl/ itself and the folders its symlinks name."""
    files = set(PACKAGE.glob("*.py"))
    for entry in PACKAGE.iterdir():
        if entry.is_symlink() and entry.is_dir():
            files |= set(entry.resolve().rglob("*.py"))
    return {path: ast.parse(path.read_text(encoding="utf-8")) for path in sorted(files)}


def test_the_scan_sees_every_package_folder() -> None:
    folders = {p.relative_to(ROOT).parts[0] for p in modules()}
    assert {"rdsl", "analysis", "ast_spec", "aspects", "backends", "robots", "ir"} <= folders


def _callable_name(func: ast.expr) -> str | None:
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        return func.attr
    return None


def _literals(e: ast.expr) -> Iterator[str]:
    """The string literals an expression can evaluate to: a literal, or one of the branches
    of a conditional expression or of `or`/`and` (not a test, not an f-string's text)."""
    if isinstance(e, ast.Constant) and isinstance(e.value, str):
        yield e.value
    elif isinstance(e, ast.IfExp):
        yield from _literals(e.body)
        yield from _literals(e.orelse)
    elif isinstance(e, ast.BoolOp):
        for value in e.values:
            yield from _literals(value)


Positions = dict[str, set[int]]


def code_parameters(tree: ast.Module) -> tuple[Positions, set[str]]:
    """The diagnostic helpers one module defines: the callables with a parameter (or attrs
    field) `code` and one named `message`, name -> the positions of `code` among a call's
    positional arguments; and the defaults given to `code`."""
    positions: Positions = defaultdict(set)
    defaults: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef):
            fields = [s.target.id for s in node.body
                      if isinstance(s, ast.AnnAssign) and isinstance(s.target, ast.Name)]
            if {"code", "message"} <= set(fields):  # attrs or a dataclass: fields in order
                positions[node.name].add(fields.index("code"))
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == "__init__":
                    _parameters(item, node.name, positions, defaults)  # the constructor
        elif isinstance(node, ast.FunctionDef):  # functions and methods
            _parameters(node, node.name, positions, defaults)
    return positions, defaults


def _parameters(fn: ast.FunctionDef, name: str, positions: Positions,
                defaults: set[str]) -> None:
    params = [*fn.args.posonlyargs, *fn.args.args]
    names = [a.arg for a in params]
    if "code" not in names or "message" not in names:
        return
    index = names.index("code")
    positions[name].add(index - 1 if names[0] in ("self", "cls") else index)
    first_default = len(params) - len(fn.args.defaults)
    if index >= first_default:
        defaults.update(_literals(fn.args.defaults[index - first_default]))


def all_code_parameters() -> tuple[dict[Path, Positions], Positions, set[str]]:
    """Per module its own helpers; the helpers of the whole package; every default."""
    own: dict[Path, Positions] = {}
    union: Positions = defaultdict(set)
    defaults: set[str] = set()
    for path, tree in modules().items():
        own[path], found = code_parameters(tree)
        defaults |= found
        for name, where in own[path].items():
            union[name] |= where
    return own, union, defaults


def _assigned_literals(fn: ast.AST, variable: str) -> set[str]:
    """The string literals assigned to `variable` (alone, not unpacked) inside `fn`."""
    found: set[str] = set()
    for node in ast.walk(fn):
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == variable for t in node.targets):
            found.update(_literals(node.value))
    return found


def python_codes() -> dict[str, set[str]]:
    """Code literals given to diagnostic helpers: code -> the files that use it. A call names
    its helper by the name alone: the module's own definition if it has one, else any."""
    own, union, defaults = all_code_parameters()
    found: dict[str, set[str]] = defaultdict(set)
    for code in defaults:
        found[code].add("(a parameter default)")
    for path, tree in modules().items():
        where = str(path.relative_to(ROOT))
        for scope, call in _calls(tree, tree):
            name = _callable_name(call.func)
            if name is None or name not in own[path] and name not in union:
                continue
            indices = own[path].get(name) or union[name]
            given = [call.args[i] for i in indices if i < len(call.args)]
            given += [k.value for k in call.keywords if k.arg == "code"]
            for arg in given:
                if isinstance(arg, ast.Name):
                    literals = _assigned_literals(scope, arg.id)
                else:
                    literals = set(_literals(arg))
                for code in literals:
                    found[code].add(where)
    return found


def _calls(node: ast.AST, scope: ast.AST) -> Iterator[tuple[ast.AST, ast.Call]]:
    """Every call under `node`, with the innermost function (or module) it stands in."""
    for child in ast.iter_child_nodes(node):
        inner = child if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef) else scope
        if isinstance(child, ast.Call):
            yield scope, child
        yield from _calls(child, inner)


def hyphenated_literals() -> dict[str, set[str]]:
    """Every hyphenated kebab-case string literal of the package (docstrings left out)."""
    found: dict[str, set[str]] = defaultdict(set)
    for path, tree in modules().items():
        docstrings = {id(n.value) for n in ast.walk(tree)
                      if isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant)}
        for node in ast.walk(tree):
            if (isinstance(node, ast.Constant) and isinstance(node.value, str)
                    and id(node) not in docstrings and "-" in node.value
                    and KEBAB.fullmatch(node.value)):
                found[node.value].add(str(path.relative_to(ROOT)))
    return found


def cpp_codes() -> dict[str, set[str]]:
    """Codes the C++ runtime prints (`fail(loc, "code", ...)`, ...): code -> header files."""
    found: dict[str, set[str]] = defaultdict(set)
    for header in sorted(RUNTIME.glob("*.hpp")):
        for match in _CPP_CODE.finditer(header.read_text(encoding="utf-8")):
            found[match.group(2)].add(header.name)
    return found


def test_the_python_scan_finds_the_diagnostic_helpers() -> None:
    _, positions, defaults = all_code_parameters()
    for helper in ("error", "warning", "run_error", "robot_error", "PlanningError",
                   "EvaluationError", "Diagnostic"):
        assert helper in positions, helper
    assert {"planning-failed", "robot-srdf"} <= defaults
    found = python_codes()
    # one code of each way in: a call, a local variable, a default, a method, a keyword
    assert {"unknown-component", "bad-transformation", "planning-failed", "call-depth",
            "usage", "collision", "robot-xml-forbidden"} <= set(found)


def test_every_code_used_in_python_is_registered() -> None:
    missing = {code: sorted(files) for code, files in python_codes().items()
               if code not in REGISTRY}
    assert not missing, f"codes not in ir/errorcodes.py: {missing}"


def test_every_hyphenated_literal_is_a_code_or_a_known_other_word() -> None:
    unknown = {word: sorted(files) for word, files in hyphenated_literals().items()
               if word not in REGISTRY and word not in NOT_CODES}
    assert not unknown, (f"register these codes in ir/errorcodes.py, or list them in "
                         f"NOT_CODES if they are no codes: {unknown}")
    assert not NOT_CODES & set(REGISTRY)


def test_every_code_the_cpp_runtime_prints_is_registered() -> None:
    found = cpp_codes()
    assert {"division-by-zero", "joint-limit", "translate-angles"} <= set(found)
    missing = {code: sorted(files) for code, files in found.items() if code not in REGISTRY}
    assert not missing, f"codes printed by the C++ runtime, not in ir/errorcodes.py: {missing}"
    for header in RUNTIME.glob("*.hpp"):
        for word in _CPP_HYPHENATED.findall(header.read_text(encoding="utf-8")):
            assert word in REGISTRY or word in NOT_CODES, (header.name, word)


def test_registered_codes_are_used() -> None:
    used = set(python_codes()) | set(cpp_codes())
    assert not set(REGISTRY) - used, f"registered, never used: {sorted(set(REGISTRY) - used)}"


def test_constants_name_their_codes() -> None:
    constants = {name: value for name, value in vars(errorcodes).items()
                 if isinstance(value, ErrorCode)}
    assert {c.code for c in constants.values()} == set(REGISTRY)
    for name, value in constants.items():
        assert name == value.code.upper().replace("-", "_"), name
        assert REGISTRY[value.code] is value


@pytest.mark.parametrize("code", sorted(REGISTRY))
def test_entries_are_well_formed(code: str) -> None:
    entry = lookup(code)
    assert entry.code == code == str(entry) and KEBAB.fullmatch(code)
    assert entry.category in errorcodes.CATEGORIES
    assert entry.description and "\n" not in entry.description
    assert not entry.description.endswith(".")


def test_lookup_raises_on_unknown_codes_and_codes_filter_by_category() -> None:
    with pytest.raises(UnknownCodeError, match="no-such-code"):
        lookup("no-such-code")
    assert codes() == set(REGISTRY)
    assert codes("robot") == {c for c in REGISTRY if c.startswith("robot-")}
    assert codes("static") | codes("robot") | codes("run-time") == codes()
    with pytest.raises(TypeError):
        REGISTRY["x"] = errorcodes.USAGE  # type: ignore[index]


def test_the_registry_imports_nothing_of_the_project() -> None:
    tree = ast.parse((ROOT / "ir" / "errorcodes.py").read_text(encoding="utf-8"))
    imported = [n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    imported += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    assert not [m for m in imported if m and m.split(".")[0] in {"rdsl", "tests"}]
