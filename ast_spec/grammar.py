"""The `.ast` grammar language: a reader for JastAdd abstract syntax into plain data.

Syntax (JastAdd2's `.ast` files, with Python token types)::

    abstract Expr;                        // an abstract node type
    Add : Expr ::= Left:Expr Right:Expr;  // named children of a type
    Block ::= Stmt* [Label] <Name> <Depth:int> /Scope:Env/;
    Leaf : Expr;                          /* no own components */

A component is a child `C` or `Name:C`, a list `C*` or `Name:C*`, an optional child `[C]` or
`[Name:C]`, a token `<Name>` (type `str`) or `<Name:type>` (`type` a Python builtin such as
`int`, or a dotted importable name such as `fractions.Fraction`), or a nonterminal attribute
(NTA) `/C/`, `/Name:C/`, `/Name:C*/` or `/[Name:C]/`, which is computed by an attribute and
is therefore no constructor argument. A subtype inherits the components of its supertype;
its own components follow them.

`parse_grammar` reads and checks one file and returns a `Grammar`, or raises `GrammarError`
carrying every problem found as a `Diagnostic` (file, line, column). Checks: syntax, unknown
and duplicate types, duplicate component names in a type (its inherited ones included),
cycles in the supertype relation, reserved names, token types of the wrong form. Whether a
dotted token type is importable is checked when classes are generated (`codegen`), not here:
reading a grammar imports nothing.
"""

from __future__ import annotations

import keyword
import re
from collections.abc import Iterator
from typing import Literal

import attrs

from rdsl.ast_spec.source import Diagnostic, Span, error, sort_diagnostics

ComponentKind = Literal["one", "list", "opt", "token", "nta"]
Shape = Literal["one", "list", "opt"]

#: Token types that need no import: immutable Python builtins (tokens are compared with ==
#: and copied by reference, so mutable values such as lists are not allowed).
BUILTIN_TOKEN_TYPES = frozenset(
    {"str", "int", "float", "bool", "bytes", "complex", "object", "tuple", "frozenset"}
)

#: Type names a grammar may not declare: the framework's own classes and names every
#: generated module imports.
RESERVED_TYPE_NAMES = frozenset(
    {"Node", "List", "Opt", "Span", "Iterable", "ChildSpec", "TokenSpec", "Grammar",
     "None", "True", "False"}
)

#: Accessor names a component may not have: `Node`'s own attributes and methods, the
#: constructor's `self`/`span` parameters, and the builtin generated constructors call.
RESERVED_ACCESSORS = frozenset(
    {"self", "parent", "span", "children", "child_index", "child_slot", "root", "walk", "copy",
     "tree_equal", "pretty", "set_child", "replace_child", "isinstance"}
)


class GrammarError(Exception):
    """An `.ast` file is wrong; `diagnostics` holds every problem, sorted by position."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics = sort_diagnostics(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else None
        where = (
            f"{first.span.file}:{first.span.line}:{first.span.col}: {first.message}"
            if first
            else "invalid grammar"
        )
        more = len(self.diagnostics) - 1
        super().__init__(where + (f" (and {more} more)" if more > 0 else ""))


def snake_case(name: str) -> str:
    """The Python accessor spelling of a component name: `ReturnType` -> `return_type`,
    `ID` -> `id`, `HTTPServer` -> `http_server`; a Python keyword gets a trailing `_`."""
    spaced = re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name)
    snake = spaced.lower()
    return snake + "_" if keyword.iskeyword(snake) else snake


@attrs.frozen
class Component:
    """One component of a production, as written (`Name:Type`, `Type*`, `<Tok:int>`, ...).

    `name` is the component name (explicit, or the type name when omitted); `type_name` is a
    node type, or for a token a Python type name. `shape` is the multiplicity: for a child it
    follows `kind`; for an NTA it says whether the attribute yields one node, a `List` or an
    `Opt`.
    """

    kind: ComponentKind
    name: str
    type_name: str
    span: Span
    shape: Shape = "one"

    @property
    def accessor(self) -> str:
        """The Python name: snake_case of `name`, plus `_list` for a parsed list child."""
        base = snake_case(self.name)
        if self.kind == "list":
            return base[:-1] + "_list" if base.endswith("_") else base + "_list"
        return base

    def render(self) -> str:
        """The component in `.ast` syntax, names always explicit."""
        named = f"{self.name}:{self.type_name}"
        if self.kind == "one":
            return named
        if self.kind == "list":
            return named + "*"
        if self.kind == "opt":
            return f"[{named}]"
        if self.kind == "token":
            return f"<{named}>"
        inner = {"one": named, "list": named + "*", "opt": f"[{named}]"}[self.shape]
        return f"/{inner}/"


@attrs.frozen
class TypeDecl:
    """One production: `[abstract] Name [: Super] [::= components];`."""

    name: str
    abstract: bool
    super_name: str | None
    components: tuple[Component, ...]
    span: Span
    super_span: Span | None = None
    doc: str = ""

    def render(self) -> str:
        """The production in `.ast` syntax (own components only)."""
        head = ("abstract " if self.abstract else "") + self.name
        if self.super_name is not None:
            head += f" : {self.super_name}"
        if self.components:
            head += " ::= " + " ".join(c.render() for c in self.components)
        return head + ";"


@attrs.frozen
class Grammar:
    """A checked `.ast` file: its types in source order, and the text they came from."""

    filename: str
    text: str
    types: tuple[TypeDecl, ...]
    doc: str = ""
    _by_name: dict[str, TypeDecl] = attrs.field(init=False, eq=False, repr=False)

    @_by_name.default
    def _index_types(self) -> dict[str, TypeDecl]:
        return {t.name: t for t in self.types}

    def type(self, name: str) -> TypeDecl:
        """The declaration of node type `name` (KeyError if there is none)."""
        return self._by_name[name]

    def has_type(self, name: str) -> bool:
        return name in self._by_name

    def supertypes(self, name: str) -> tuple[str, ...]:
        """`name`'s proper supertypes, nearest first."""
        chain: list[str] = []
        current = self.type(name).super_name
        while current is not None:
            chain.append(current)
            current = self.type(current).super_name
        return tuple(chain)

    def subtypes(self, name: str) -> tuple[str, ...]:
        """The types that extend `name` directly or indirectly, in source order."""
        return tuple(t.name for t in self.types if name in self.supertypes(t.name))

    def all_components(self, name: str) -> tuple[Component, ...]:
        """Every component of `name`: the inherited ones (farthest supertype first), then its
        own, which is the order of constructor arguments and children."""
        order = [*reversed(self.supertypes(name)), name]
        return tuple(c for t in order for c in self.type(t).components)

    def supertype_order(self) -> tuple[TypeDecl, ...]:
        """All types, each after its supertype, otherwise in source order."""
        done: set[str] = set()
        out: list[TypeDecl] = []
        for t in self.types:
            pending = [t.name, *self.supertypes(t.name)]
            for n in reversed(pending):
                if n not in done:
                    done.add(n)
                    out.append(self.type(n))
        return tuple(out)


# --------------------------------------------------------------------------- lexing


@attrs.frozen
class _Tok:
    kind: str  # "ident", "::=", ":", ";", "*", "[", "]", "<", ">", "/", ".", "eof"
    text: str
    span: Span


_PUNCT = ("::=", ":", ";", "*", "[", "]", "<", ">", "/", ".")
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@attrs.frozen
class _Comment:
    """A comment: its lines (markers stripped), where it starts and ends, and whether a
    token precedes it on its first line (a trailing comment documents nothing below it)."""

    lines: tuple[str, ...]
    line: int
    end_line: int
    trailing: bool


def _comment_lines(body: str, block: bool) -> tuple[str, ...]:
    """The text of a comment, markers and one separating space removed, indentation kept."""
    def unspace(s: str) -> str:
        return (s[1:] if s.startswith(" ") else s).rstrip()

    if not block:
        return (unspace(body),)
    return tuple(unspace(s.strip().removeprefix("*")) if s.strip().startswith("*")
                 else s.strip() for s in body.splitlines())


def _lex(text: str, filename: str,
         diags: list[Diagnostic]) -> tuple[list[_Tok], list[_Comment]]:
    """The tokens of `text` (ending with an `eof` token), and its comments."""
    toks: list[_Tok] = []
    comments: list[_Comment] = []
    i, line, col = 0, 1, 1
    n = len(text)

    def advance(k: int) -> None:
        nonlocal i, line, col
        for ch in text[i : i + k]:
            if ch == "\n":
                line, col = line + 1, 1
            else:
                col += 1
        i += k

    def trailing() -> bool:
        return bool(toks) and toks[-1].span.end_line == line

    while i < n:
        ch = text[i]
        if ch in " \t\r\n\f":
            advance(1)
        elif text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            comments.append(_Comment(_comment_lines(text[i + 2 : end], False), line, line,
                                     trailing()))
            advance(end - i)
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            if end < 0:
                diags.append(error(Span(filename, line, col, line, col + 2),
                                   "grammar-syntax", "unterminated /* comment"))
                advance(n - i)
                break
            first, is_trailing = line, trailing()
            body = text[i + 2 : end]
            advance(end + 2 - i)
            comments.append(_Comment(_comment_lines(body, True), first, line, is_trailing))
        else:
            m = _IDENT.match(text, i)
            if m:
                word = m.group()
                toks.append(_Tok("ident", word, Span(filename, line, col, line, col + len(word))))
                advance(len(word))
                continue
            for p in _PUNCT:
                if text.startswith(p, i):
                    toks.append(_Tok(p, p, Span(filename, line, col, line, col + len(p))))
                    advance(len(p))
                    break
            else:
                diags.append(error(Span.point(filename, line, col), "grammar-syntax",
                                   f"unexpected character {ch!r}"))
                advance(1)
    toks.append(_Tok("eof", "", Span.point(filename, line, col)))
    return toks, comments


def _file_doc(comments: list[_Comment], toks: list[_Tok]) -> str:
    """The comments before the first token: the grammar's documentation."""
    first_line = toks[0].span.line if toks[0].kind != "eof" else None
    lines = [ln for c in comments
             if first_line is None or c.end_line < first_line
             for ln in c.lines]
    return "\n".join(lines).strip()


def _decl_doc(comments: list[_Comment], line: int) -> str:
    """The comment block directly above `line` (no blank line between), if any."""
    by_end = {c.end_line: c for c in comments if not c.trailing}
    block: list[_Comment] = []
    expected = line if line in by_end else line - 1
    while expected in by_end:
        c = by_end[expected]
        block.append(c)
        expected = c.line - 1
    return "\n".join(ln for c in reversed(block) for ln in c.lines).strip()


# --------------------------------------------------------------------------- parsing


class _Syntax(Exception):
    """A syntax error inside one production; the parser records it and skips to `;`."""

    def __init__(self, diagnostic: Diagnostic) -> None:
        super().__init__(diagnostic.message)
        self.diagnostic = diagnostic


def _describe(tok: _Tok) -> str:
    if tok.kind == "eof":
        return "end of file"
    return f"identifier {tok.text!r}" if tok.kind == "ident" else f"{tok.text!r}"


class _Parser:
    """Recursive descent over the flat `.ast` syntax (productions do not nest)."""

    def __init__(self, toks: list[_Tok]) -> None:
        self.toks = toks
        self.pos = 0
        self.diags: list[Diagnostic] = []

    def peek(self, ahead: int = 0) -> _Tok:
        return self.toks[min(self.pos + ahead, len(self.toks) - 1)]

    def take(self) -> _Tok:
        tok = self.peek()
        self.pos = min(self.pos + 1, len(self.toks) - 1)
        return tok

    def expect(self, kind: str, what: str) -> _Tok:
        tok = self.peek()
        if tok.kind != kind:
            raise _Syntax(error(tok.span, "grammar-syntax",
                                f"expected {what}, found {_describe(tok)}"))
        return self.take()

    def recover(self) -> None:
        """Skip past the next `;` (or to the end)."""
        while self.peek().kind not in ("eof", ";"):
            self.take()
        if self.peek().kind == ";":
            self.take()

    def starts_production(self) -> bool:
        """Whether the next token begins a new declaration on a line after the previous
        token (`Name ::=`, `Name : Super ::=`, `abstract Name`): then a `;` is missing."""
        tok = self.peek()
        if tok.kind != "ident" or self.pos == 0 or \
                tok.span.line <= self.toks[self.pos - 1].span.line:
            return False
        nxt = self.peek(1)
        if nxt.kind == "::=" or (tok.text == "abstract" and nxt.kind == "ident"):
            return True
        return nxt.kind == ":" and self.peek(2).kind == "ident" and self.peek(3).kind == "::="

    def missing_semicolon(self, name: _Tok) -> Diagnostic:
        last = self.toks[self.pos - 1].span
        at = Span(last.file, last.end_line, last.end_col, last.end_line, last.end_col)
        after = "at the end of the file" if self.peek().kind == "eof" else \
            f"before the next declaration on line {self.peek().span.line}"
        return error(at, "grammar-syntax",
                     f"missing ';' at the end of the declaration of {name.text} "
                     f"(line {name.span.line}), {after}")

    def productions(self, diags: list[Diagnostic]) -> list[TypeDecl]:
        out: list[TypeDecl] = []
        self.diags = diags
        while self.peek().kind != "eof":
            try:
                out.append(self.production())
            except _Syntax as e:
                diags.append(e.diagnostic)
                self.recover()
        return out

    def production(self) -> TypeDecl:
        abstract = False
        if self.peek().kind == "ident" and self.peek().text == "abstract" \
                and self.peek(1).kind == "ident":
            self.take()
            abstract = True
        name = self.expect("ident", "a type name")
        super_name: _Tok | None = None
        if self.peek().kind == ":":
            self.take()
            super_name = self.expect("ident", "a supertype name after ':'")
        components: list[Component] = []
        has_body = self.peek().kind == "::="
        if has_body:
            self.take()
            while self.peek().kind not in (";", "eof"):
                if self.starts_production():
                    break
                components.append(self.component())
        if self.peek().kind != ";" and (self.starts_production() or (
                self.peek().kind == "eof" and self.pos > 0) or (
                not has_body and self.peek().kind == "ident" and self.pos > 0
                and self.peek().span.line > self.toks[self.pos - 1].span.line)):
            self.diags.append(self.missing_semicolon(name))  # reported once, parsing goes on
        else:
            self.expect(";", "';'" if has_body else "';' or '::='")
        return TypeDecl(name.text, abstract, super_name.text if super_name else None,
                        tuple(components), name.span,
                        super_name.span if super_name else None)

    def named_type(self) -> tuple[str, str, Span]:
        """`Type` or `Name:Type`: (name, type, span of the whole)."""
        first = self.expect("ident", "a component (Name, Name:Type, Type*, [Type], <Token>)")
        if self.peek().kind == ":":
            self.take()
            typ = self.expect("ident", "a type name after ':'")
            return first.text, typ.text, first.span.to(typ.span)
        return first.text, first.text, first.span

    def component(self) -> Component:
        tok = self.peek()
        if tok.kind == "ident":
            name, typ, span = self.named_type()
            if self.peek().kind == "*":
                star = self.take()
                return Component("list", name, typ, span.to(star.span), "list")
            return Component("one", name, typ, span, "one")
        if tok.kind == "[":
            self.take()
            name, typ, _ = self.named_type()
            close = self.expect("]", "']'")
            return Component("opt", name, typ, tok.span.to(close.span), "opt")
        if tok.kind == "<":
            self.take()
            tname = self.expect("ident", "a token name after '<'")
            ttype = "str"
            if self.peek().kind == ":":
                self.take()
                ttype = self.dotted()
            close = self.expect(">", "'>' closing the token")
            return Component("token", tname.text, ttype, tok.span.to(close.span), "one")
        if tok.kind == "/":
            self.take()
            shape: Shape = "one"
            if self.peek().kind == "[":
                self.take()
                name, typ, _ = self.named_type()
                self.expect("]", "']'")
                shape = "opt"
            else:
                name, typ, _ = self.named_type()
                if self.peek().kind == "*":
                    self.take()
                    shape = "list"
            close = self.expect("/", "'/' closing the nonterminal attribute")
            return Component("nta", name, typ, tok.span.to(close.span), shape)
        raise _Syntax(error(tok.span, "grammar-syntax",
                            f"expected a component or ';', found {_describe(tok)}"))

    def dotted(self) -> str:
        parts = [self.expect("ident", "a token type (str, int, float, bool or a.dotted.Name)")]
        while self.peek().kind == ".":
            self.take()
            parts.append(self.expect("ident", "a name after '.'"))
        return ".".join(p.text for p in parts)


# --------------------------------------------------------------------------- checking


def _check(decls: list[TypeDecl], diags: list[Diagnostic]) -> list[TypeDecl]:
    """Semantic checks; returns the declarations that are kept (first of duplicates)."""
    by_name: dict[str, TypeDecl] = {}
    kept: list[TypeDecl] = []
    for d in decls:
        if d.name in by_name:
            first = by_name[d.name]
            diags.append(error(d.span, "grammar-duplicate-type",
                               f"type {d.name!r} is declared twice",
                               f"first declared at {first.span.line}:{first.span.col}"))
            continue
        by_name[d.name] = d
        kept.append(d)
        if d.name in RESERVED_TYPE_NAMES or keyword.iskeyword(d.name):
            diags.append(error(d.span, "grammar-reserved-name",
                               f"{d.name!r} is reserved and cannot be a node type name"))
        elif not d.name[0].isupper():
            diags.append(error(d.span, "grammar-type-name",
                               f"node type {d.name!r} must start with an upper-case letter",
                               "type names become classes; accessors are lower-case"))

    for d in kept:
        if d.super_name is not None and d.super_name not in by_name:
            span = d.super_span or d.span
            diags.append(error(span, "grammar-unknown-type",
                               f"unknown supertype {d.super_name!r} of {d.name!r}"))
        for c in d.components:
            if c.kind == "token":
                _check_token_type(c, diags)
            elif c.type_name not in by_name:
                diags.append(error(c.span, "grammar-unknown-type",
                                   f"unknown type {c.type_name!r} in component {c.name!r} "
                                   f"of {d.name!r}"))
            if not c.name[0].isalpha():
                diags.append(error(c.span, "grammar-component-name",
                                   f"component name {c.name!r} must start with a letter"))
            elif c.accessor in RESERVED_ACCESSORS:
                diags.append(error(c.span, "grammar-reserved-name",
                                   f"component {c.name!r} would have the accessor "
                                   f"{c.accessor!r}, which is reserved by Node"))

    cyclic = _check_cycles(kept, by_name, diags)
    for d in kept:
        if d.name not in cyclic:
            _check_component_names(d, by_name, cyclic, diags)
    return kept


def _check_token_type(c: Component, diags: list[Diagnostic]) -> None:
    if "." in c.type_name or c.type_name in BUILTIN_TOKEN_TYPES:
        return
    diags.append(error(c.span, "grammar-token-type",
                       f"token {c.name!r} has type {c.type_name!r}, which is not a Python "
                       "builtin token type",
                       "use str, int, float, bool, bytes, complex, tuple, frozenset, object "
                       "or a dotted importable name such as fractions.Fraction"))


def _supers(name: str, by_name: dict[str, TypeDecl]) -> Iterator[TypeDecl]:
    """Supertype declarations of `name`, nearest first; stops at unknown names or cycles."""
    seen = {name}
    current = by_name[name].super_name
    while current is not None and current in by_name and current not in seen:
        seen.add(current)
        yield by_name[current]
        current = by_name[current].super_name


def _check_cycles(kept: list[TypeDecl], by_name: dict[str, TypeDecl],
                  diags: list[Diagnostic]) -> set[str]:
    """Report each cycle in the `:` relation once; return every type on or above a cycle."""
    cyclic: set[str] = set()
    reported: set[frozenset[str]] = set()
    for d in kept:
        path = [d.name]
        current = d.super_name
        while current is not None and current in by_name and current not in path:
            path.append(current)
            current = by_name[current].super_name
        if current is not None and current in path:
            cycle = path[path.index(current):]
            cyclic.update(path)
            key = frozenset(cycle)
            if key not in reported:
                reported.add(key)
                first = min((by_name[n] for n in cycle),
                            key=lambda t: (t.span.line, t.span.col))
                start = cycle.index(first.name)
                ordered = cycle[start:] + cycle[:start]
                diags.append(error(first.span, "grammar-inheritance-cycle",
                                   "cycle in supertypes: "
                                   + " : ".join([*ordered, ordered[0]])))
    return cyclic


def _check_component_names(d: TypeDecl, by_name: dict[str, TypeDecl], cyclic: set[str],
                           diags: list[Diagnostic]) -> None:
    """No two components of `d` (inherited ones included) share a name or an accessor."""
    seen: dict[str, tuple[Component, str]] = {}
    inherited = [(c, s.name) for s in reversed(list(_supers(d.name, by_name)))
                 for c in s.components]
    for c, owner in inherited:
        seen.setdefault(c.name, (c, owner))
        seen.setdefault(c.accessor, (c, owner))
    for c in d.components:
        for key in dict.fromkeys((c.name, c.accessor)):
            if key in seen:
                other, owner = seen[key]
                where = ("inherited from " + owner) if owner != d.name else \
                    f"first at {other.span.line}:{other.span.col}"
                what = "name" if key == c.name and key == other.name else "accessor"
                diags.append(error(c.span, "grammar-duplicate-component",
                                   f"duplicate component {what} {key!r} in {d.name!r}",
                                   where))
                break
        else:
            seen[c.name] = (c, d.name)
            seen[c.accessor] = (c, d.name)


def parse_grammar(text: str, filename: str) -> Grammar:
    """Read and check one `.ast` file; raise `GrammarError` with all problems found."""
    diags: list[Diagnostic] = []
    toks, comments = _lex(text, filename, diags)
    decls = [attrs.evolve(d, doc=_decl_doc(comments, d.span.line))
             for d in _Parser(toks).productions(diags)]
    doc = _file_doc(comments, toks)
    kept = _check(decls, diags)
    if diags:
        raise GrammarError(diags)
    return Grammar(filename, text, tuple(kept), doc)
