"""Generate a Python module of node classes from an `.ast` grammar.

    python -m rdsl.ast_spec.codegen GRAMMAR.ast -o MODULE.py [--check]

Choice: generated *source* (checked in), of plain classes with `__slots__` - not attrs and
not classes made at import. Source means mypy and editors see real classes, constructors and
typed accessors with no stub file beside them; plain slotted classes with a constructor that
stores its slots directly build a node in about a microsecond, which matters for trees of
100,000+ nodes (attrs would add a validator/converter layer per field and cannot express the
parent-link adoption in its generated `__init__` without a post-init hook per node).

For a production `B : A ::= C D:E F* [G] <Tok> <T:int> /N:X/;` the class `B(A)` has
- a constructor `B(c, d, f_list, g, tok, t, *, span=None)`: children are type-checked and
  adopted (parent link, `_slot`, `_index`); `f_list` is any iterable (a parentless `List` is
  taken as is), `g` a node or None;
- properties `c`, `d` (with setters), `f_list` (the `List` node), `g` (the node inside the
  `Opt`, or None; with a setter), and plain attributes `tok`, `t`;
- no member for the NTA `N`: the attribute engine installs it from the aspect declaring it;
- class attributes `__ast_children__`, `__ast_tokens__`, `__ast_abstract__`,
  `__ast_super__`, `__match_args__`.
The module also has `GRAMMAR` (the grammar, re-read from the embedded text at import) and
`NODE_CLASSES` (every generated class by name; `List`/`Opt` are in `rdsl.ast_spec.node`).
An abstract class's constructor raises `TypeError`.

Output is a pure function of the grammar (text and basename), so `check_generated` can tell
whether a checked-in module is up to date.
"""

from __future__ import annotations

import argparse
import builtins
import importlib
import sys
import textwrap
from collections.abc import Sequence
from pathlib import Path, PurePath

from rdsl.ast_spec.grammar import (
    BUILTIN_TOKEN_TYPES,
    Component,
    Grammar,
    GrammarError,
    TypeDecl,
    parse_grammar,
)
from rdsl.ast_spec.source import Diagnostic, error, render_all_text

_INDENT = "    "
#: Docstring text width: with the class indentation and quotes, lines stay within 100.
_DOC_WIDTH = 90


def _token_type_problem(type_name: str) -> str | None:
    """Why the token type `type_name` cannot be used, or None if it can."""
    if "." not in type_name:
        if type_name in BUILTIN_TOKEN_TYPES and hasattr(builtins, type_name):
            return None
        return f"{type_name!r} is not a builtin token type"
    module_name, _, attr = type_name.rpartition(".")
    try:
        module = importlib.import_module(module_name)
    except Exception as e:  # noqa: BLE001 - any import failure is the grammar's problem
        return f"cannot import module {module_name!r} ({type(e).__name__}: {e})"
    if not hasattr(module, attr):
        return f"module {module_name!r} has no attribute {attr!r}"
    return None


def _check_token_types(grammar: Grammar) -> None:
    diags: list[Diagnostic] = []
    for t in grammar.types:
        for c in t.components:
            if c.kind == "token":
                problem = _token_type_problem(c.type_name)
                if problem is not None:
                    diags.append(error(c.span, "grammar-token-type",
                                       f"token {c.name!r} of {t.name!r}: {problem}"))
    if diags:
        raise GrammarError(diags)


def _docstring(text: str, indent: str = "") -> str:
    body = text.replace("\\", "\\\\").replace('"""', '\\"\\"\\"').strip()
    if "\n" not in body:
        return f'{indent}"""{body}"""'
    lines = body.splitlines()
    out = [f'{indent}"""{lines[0]}']
    out.extend((indent + line) if line.strip() else "" for line in lines[1:])
    out.append(f'{indent}"""')
    return "\n".join(out)


def _fit(text: str, width: int) -> list[str]:
    """`text`'s lines, each longer than `width` wrapped at spaces (indentation kept)."""
    out: list[str] = []
    for line in text.splitlines():
        if len(line) <= width:
            out.append(line)
            continue
        indent = line[: len(line) - len(line.lstrip())]
        out.extend(textwrap.wrap(line, width, initial_indent="", subsequent_indent=indent + "  ",
                                 break_long_words=False, break_on_hyphens=False) or [""])
    return out


def _class_doc(t: TypeDecl) -> str:
    """A class docstring: the comment above the production, then the production itself."""
    production = _fit(f"`{t.render()}`", _DOC_WIDTH)
    production = [production[0], *("  " + p.strip() for p in production[1:])]
    if not t.doc:
        return "\n".join(production)
    return "\n".join([*_fit(t.doc, _DOC_WIDTH), "", *production])


def _string_chunks(text: str, width: int = 72) -> list[str]:
    """`text` as a list of Python string literals, each at most about `width` long."""
    chunks: list[str] = []
    for line in text.splitlines(keepends=True):
        while len(line) > width:
            chunks.append(repr(line[:width]))
            line = line[width:]
        chunks.append(repr(line))
    return chunks or ["''"]


def _annotation(c: Component) -> str:
    if c.kind == "list":
        return f"List[{c.type_name}]"
    if c.kind == "opt":
        return f"{c.type_name} | None"
    return c.type_name


def _param_annotation(c: Component) -> str:
    if c.kind == "list":
        return f"Iterable[{c.type_name}]"
    return _annotation(c)


class _Writer:
    """Collects the lines of the generated module and which imports they need."""

    def __init__(self, grammar: Grammar) -> None:
        self.grammar = grammar
        self.used: set[str] = set()
        self.lines: list[str] = []

    def emit(self, line: str = "") -> None:
        self.lines.append(line)

    def call(self, indent: str, prefix: str, args: Sequence[str], suffix: str = "",
             is_tuple: bool = False) -> None:
        """`prefix(args)suffix` on one line if it fits in 100 columns, else one argument a
        line with trailing commas, as formatters write it. `is_tuple`: a tuple display
        (`("a",)` for one element)."""
        trailer = "," if is_tuple and len(args) == 1 else ""
        line = f"{indent}{prefix}({', '.join(args)}{trailer}){suffix}"
        if len(line) <= 100:
            self.emit(line)
            return
        self.emit(f"{indent}{prefix}(")
        self.lines.extend(f"{indent}{_INDENT}{a}," for a in args)
        self.emit(f"{indent}){suffix}")

    def klass(self, t: TypeDecl) -> None:
        g = self.grammar
        comps = g.all_components(t.name)
        kids = [c for c in comps if c.kind in ("one", "list", "opt")]
        tokens = [c for c in comps if c.kind == "token"]
        own_tokens = [c for c in t.components if c.kind == "token"]
        args = [c for c in comps if c.kind != "nta"]
        base = t.super_name or "Node"
        self.emit()
        self.emit()
        self.emit(f"class {t.name}({base}):")
        self.emit(_docstring(_class_doc(t), _INDENT))
        self.emit()
        self.call(_INDENT, "__slots__ = ", [f'"{c.accessor}"' for c in own_tokens],
                  is_tuple=True)
        if not t.abstract:
            self.call(_INDENT, "__match_args__ = ", [f'"{c.accessor}"' for c in args],
                      is_tuple=True)
        child_specs = [c for c in comps if c.kind != "token"]
        if child_specs:
            self.emit(f"{_INDENT}__ast_children__: ClassVar[tuple[ChildSpec, ...]] = (")
            for c in child_specs:
                self.call(_INDENT * 2, "ChildSpec", [f'"{v}"' for v in (
                    c.name, c.accessor, c.type_name, c.kind, c.shape)], ",")
            self.emit(f"{_INDENT})")
        else:
            self.emit(f"{_INDENT}__ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()")
        if tokens:
            self.emit(f"{_INDENT}__ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (")
            for c in tokens:
                self.call(_INDENT * 2, "TokenSpec",
                          [f'"{v}"' for v in (c.name, c.accessor, c.type_name)], ",")
            self.emit(f"{_INDENT})")
        else:
            self.emit(f"{_INDENT}__ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()")
        self.emit(f"{_INDENT}__ast_abstract__: ClassVar[bool] = {t.abstract}")
        sup = f'"{t.super_name}"' if t.super_name else "None"
        self.emit(f"{_INDENT}__ast_super__: ClassVar[str | None] = {sup}")
        if own_tokens:
            self.emit()
            for c in own_tokens:
                self.emit(f"{_INDENT}{c.accessor}: {c.type_name}")
        self.emit()
        if t.abstract:
            self.constructor_abstract(t)
        else:
            self.constructor(t, kids, tokens, args)
        own_kids = [c for c in t.components if c.kind in ("one", "list", "opt")]
        first_own = len(kids) - len(own_kids)
        for i, c in enumerate(own_kids, start=first_own):
            self.accessor(c, i)

    def constructor_abstract(self, t: TypeDecl) -> None:
        self.emit(f"{_INDENT}def __init__(self, *args: object, **kwargs: object) -> None:")
        self.emit(f'{_INDENT * 2}raise TypeError("{t.name} is abstract and cannot be '
                  'instantiated")')

    def constructor(self, t: TypeDecl, kids: Sequence[Component],
                    tokens: Sequence[Component], args: Sequence[Component]) -> None:
        self.used.add("Span")
        params = [f"{c.accessor}: {_param_annotation(c)}" for c in args]
        for c in args:
            if c.kind == "list":
                self.used.update(("Iterable", "List"))
        one_line = f"{_INDENT}def __init__(self, {', '.join([*params, '*', 'span: Span | None = None'])}) -> None:"  # noqa: E501
        if len(one_line) <= 100:
            self.emit(one_line)
        else:
            self.emit(f"{_INDENT}def __init__(")
            self.emit(f"{_INDENT * 2}self,")
            for p in params:
                self.emit(f"{_INDENT * 2}{p},")
            self.emit(f"{_INDENT * 2}*,")
            self.emit(f"{_INDENT * 2}span: Span | None = None,")
            self.emit(f"{_INDENT}) -> None:")
        ind = _INDENT * 2
        self.emit(f"{ind}self.parent = None")
        # (the parser passes no span and places one without building a `Span`: then the
        # `span` property's setter, a Python call, is skipped)
        self.emit(f"{ind}self._span = self._file = None")
        self.emit(f"{ind}if span is not None:")
        self.emit(f"{ind}{_INDENT}self.span = span")
        self.emit(f"{ind}self._slot = None")
        self.emit(f"{ind}self._index = 0")
        self.emit(f"{ind}self._cache = None")
        for c in tokens:
            self.emit(f"{ind}self.{c.accessor} = {c.accessor}")
        for i, c in enumerate(kids):
            if c.kind != "one":
                continue
            a = c.accessor
            self.used.add("_bad_child")
            test = f"not isinstance({a}, {c.type_name}) or {a}.parent is not None"
            if len(f"{ind}if {test}:") <= 100:
                self.emit(f"{ind}if {test}:")
            else:
                self.emit(f"{ind}if (")
                self.emit(f"{ind}{_INDENT}not isinstance({a}, {c.type_name})")
                self.emit(f"{ind}{_INDENT}or {a}.parent is not None")
                self.emit(f"{ind}):")
            self.call(ind + _INDENT, "raise _bad_child",
                      [f'"{t.name}"', f'"{c.name}"', a, c.type_name])
            self.emit(f"{ind}{a}.parent = self")
            self.emit(f'{ind}{a}._slot = "{c.name}"')
            self.emit(f"{ind}{a}._index = {i}")
        items: list[str] = []
        for i, c in enumerate(kids):
            if c.kind == "one":
                items.append(c.accessor)
            else:
                helper = "_make_list" if c.kind == "list" else "_make_opt"
                self.used.add(helper)
                items.append(f'{helper}(self, {c.accessor}, {c.type_name}, "{c.name}", {i})')
        if not items:  # a leaf: the one shared empty child list (`node.NO_KIDS`)
            self.used.add("_NO_KIDS")
            self.emit(f"{ind}self._kids = _NO_KIDS")
            return
        # a tuple (the children of a node of a generated class are fixed in number: an
        # edit replaces the tuple, `set_child`), 32 bytes less than a list per node
        line = f"{ind}self._kids = ({', '.join(items)},)"
        if len(line) <= 100:
            self.emit(line)
            return
        self.emit(f"{ind}self._kids = (")
        for i, (c, item) in enumerate(zip(kids, items, strict=True)):
            if len(f"{ind}{_INDENT}{item},") <= 100:
                self.emit(f"{ind}{_INDENT}{item},")
            else:
                helper = item.split("(", 1)[0]
                self.call(ind + _INDENT, helper,
                          ["self", c.accessor, c.type_name, f'"{c.name}"', str(i)], ",")
        self.emit(f"{ind})")

    def accessor(self, c: Component, index: int) -> None:
        ann = _annotation(c)
        ind = _INDENT * 2
        self.emit()
        self.emit(f"{_INDENT}@property")
        self.emit(f"{_INDENT}def {c.accessor}(self) -> {ann}:")
        if c.kind == "one":
            self.emit(_docstring(f"The `{c.render()}` child.", ind))
            self.emit(f"{ind}return self._kids[{index}]  # type: ignore[return-value]")
            self.emit()
            self.emit(f"{_INDENT}@{c.accessor}.setter")
            self.emit(f"{_INDENT}def {c.accessor}(self, value: {ann}) -> None:")
            self.emit(f"{ind}self.set_child({index}, value)")
        elif c.kind == "list":
            self.used.add("List")
            self.emit(_docstring(f"The `{c.render()}` children (a `List` node).", ind))
            self.emit(f"{ind}return self._kids[{index}]  # type: ignore[return-value]")
        else:
            self.emit(_docstring(f"The `{c.render()}` child, or None.", ind))
            self.emit(f"{ind}kids = self._kids[{index}]._kids")
            self.emit(f"{ind}return kids[0] if kids else None  # type: ignore[return-value]")
            self.emit()
            self.emit(f"{_INDENT}@{c.accessor}.setter")
            self.emit(f"{_INDENT}def {c.accessor}(self, value: {ann}) -> None:")
            self.emit(f"{ind}self._kids[{index}].set(value)  # type: ignore[attr-defined]")


def generate_source(grammar: Grammar, module_doc: str | None = None) -> str:
    """The Python source of the node-class module for `grammar`.

    `module_doc` becomes the module docstring (default: the comment heading the `.ast`
    file, or a one-line description). Raises `GrammarError` if a dotted token type cannot be
    imported now.
    """
    _check_token_types(grammar)
    basename = PurePath(grammar.filename).name
    w = _Writer(grammar)
    for t in grammar.supertype_order():
        w.klass(t)
    body = w.lines

    doc = module_doc if module_doc is not None else (
        grammar.doc or f"AST node classes for the grammar {basename}.")
    doc = doc.rstrip() + (
        f"\n\nGenerated from {basename} by `python -m rdsl.ast_spec.codegen`; do not edit.\n"
        "Regenerate after changing the grammar (a test checks this file is up to date).\n"
    )
    out: list[str] = [_docstring(doc), "", "from __future__ import annotations", ""]
    dotted = sorted({c.type_name.rpartition(".")[0] for t in grammar.types
                     for c in t.components if c.kind == "token" and "." in c.type_name})
    if "Iterable" in w.used:
        out.append("from collections.abc import Iterable")
    typing_names = (["TYPE_CHECKING"] if dotted else []) + (["ClassVar"] if grammar.types else [])
    if typing_names:
        out.append(f"from typing import {', '.join(typing_names)}")
    if typing_names or "Iterable" in w.used:
        out.append("")
    out.append("from rdsl.ast_spec.grammar import Grammar, parse_grammar")
    w.used.add("Node")  # NODE_CLASSES's annotation
    if grammar.types:
        w.used.update(("ChildSpec", "TokenSpec"))  # every class's ClassVar annotations
    names: list[str] = [n for n in ("ChildSpec", "List", "Node", "Opt", "TokenSpec")
                        if n in w.used]
    helpers = ["_bad_child", "_bind_node_classes", "_make_list", "_make_opt"]
    w.used.add("_bind_node_classes")
    if "_NO_KIDS" in w.used:  # (isort order: the constant's line first)
        out.append("from rdsl.ast_spec.node import NO_KIDS as _NO_KIDS")
    out.append(f"from rdsl.ast_spec.node import {', '.join(names)}")
    out.extend(f"from rdsl.ast_spec.node import {n[1:]} as {n}" for n in helpers
               if n in w.used)
    if "Span" in w.used:
        out.append("from rdsl.ast_spec.source import Span")
    if dotted:
        out.append("")
        out.append("if TYPE_CHECKING:")
        out.extend(f"{_INDENT}import {m}" for m in dotted)
    out.append("")
    out.append("_GRAMMAR_SOURCE = (")
    out.extend(f"{_INDENT}{chunk}" for chunk in _string_chunks(grammar.text))
    out.append(")")
    out.append(f"GRAMMAR: Grammar = parse_grammar(_GRAMMAR_SOURCE, {basename!r})")
    out.extend(body)
    out.append("")
    out.append("")
    out.append("NODE_CLASSES: dict[str, type[Node]] = {")
    out.extend(f'{_INDENT}"{t.name}": {t.name},' for t in grammar.types)
    out.append("}")
    out.append("_bind_node_classes(NODE_CLASSES)")
    return "\n".join(out) + "\n"


def generate_file(ast_path: str | Path, py_path: str | Path,
                  module_doc: str | None = None) -> None:
    """Read `ast_path`, generate, and write `py_path` (raises `GrammarError`)."""
    text = Path(ast_path).read_text(encoding="utf-8")
    source = generate_source(parse_grammar(text, str(ast_path)), module_doc)
    Path(py_path).write_text(source, encoding="utf-8")


def check_generated(ast_path: str | Path, py_path: str | Path,
                    module_doc: str | None = None) -> bool:
    """Whether `py_path` is exactly what generating from `ast_path` produces now."""
    text = Path(ast_path).read_text(encoding="utf-8")
    expected = generate_source(parse_grammar(text, str(ast_path)), module_doc)
    try:
        actual = Path(py_path).read_text(encoding="utf-8")
    except OSError:
        return False
    return actual == expected


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: generate (or `--check`) a node-class module; 0 ok, 1 error/out of date."""
    parser = argparse.ArgumentParser(
        prog="python -m rdsl.ast_spec.codegen",
        description="Generate Python node classes from a JastAdd-style .ast grammar.")
    parser.add_argument("grammar", help="the .ast file")
    parser.add_argument("-o", "--output", required=True, help="the .py module to write")
    parser.add_argument("--doc", default=None, help="module docstring (default: the "
                        "comment heading the grammar)")
    parser.add_argument("--check", action="store_true",
                        help="do not write; exit 1 if OUTPUT is not up to date")
    args = parser.parse_args(argv)
    try:
        text = Path(args.grammar).read_text(encoding="utf-8")
    except OSError as e:
        print(f"{args.grammar}: error: cannot read: {e.strerror}", file=sys.stderr)
        return 1
    try:
        source = generate_source(parse_grammar(text, args.grammar), args.doc)
    except GrammarError as e:
        print(render_all_text(e.diagnostics, {args.grammar: text}), file=sys.stderr)
        return 1
    out = Path(args.output)
    if args.check:
        current = out.read_text(encoding="utf-8") if out.exists() else None
        if current != source:
            print(f"{out}: out of date with {args.grammar}; regenerate with "
                  f"python -m rdsl.ast_spec.codegen {args.grammar} -o {out}", file=sys.stderr)
            return 1
        return 0
    try:
        out.write_text(source, encoding="utf-8")
    except OSError as e:
        print(f"{out}: error: cannot write: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
