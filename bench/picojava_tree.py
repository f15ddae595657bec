"""A deterministic generator of PicoJava programs as plain nested data (the bench's input).

Why plain data: the benchmark builds the *identical* tree in two frameworks (rdsl, and pASTadd
in a Python 3.13 subprocess). A nested list/str/None value is the one description both sides
can read: it round-trips through JSON unchanged, it is built by seeded pure code, and each
framework turns it into its own node classes (`examples.picojava.build_tree(spec)` for rdsl,
`bench/pastadd_picojava.py` for pASTadd). This module imports nothing but the standard library,
so the Python 3.13 venv can import it too.

The description format (JSON-compatible; tuples are accepted wherever lists are):

    program     = ["Program", [stmt, ...]]              the program's Block
    stmt        = ["ClassDecl", NAME, NAME | None, [stmt, ...]]
                                                        name, superclass name or None, body
                | ["VarDecl", NAME, access]             name, declared type
                | ["AssignStmt", access, exp]           variable := value
                | ["WhileStmt", exp, stmt]              condition, body (one statement)
    exp         = access | ["BooleanLiteral", "true" | "false"]
    access      = ["Use", NAME]                         an identifier use
                | ["Dot", access, NAME]                 `a.b`: NAME is an IdUse looked up in
                                                        the class that is the type of `a`

The predefined type `boolean` is not part of the description: the framework side supplies it
(PicoJava's PrimitiveDecl). The lookup rules the generated programs exercise (JastAdd
PicoJava): in a block a use sees the declarations *before* it, then the enclosing scopes; in a
class body, after the body's own earlier declarations, the members of the superclass chain,
then the scopes around the class; a superclass name is looked up in the scope around the
class; in `a.b`, `b` is looked up among the members of the class of `a` (and its
superclasses) only. Names that resolve nowhere are the errors.

Shape (why it looks like this): the program holds `groups` top-level classes; each holds a
few dozen classes with acyclic superclass chains (superclasses are always declared earlier in
the same group, so the result never depends on forward-reference or cycle rules). Each class
declares fields of type `boolean` or of an earlier class, may hold a nested class, and has
assignments and while loops that use its own fields, inherited fields, fields of enclosing
classes, dotted accesses through class-typed fields (up to two levels), and about 2% of uses
that must fail (unknown names, members of a non-class, a field used before its declaration).
Blocks stay small so lookup cost is dominated by the framework, not by scans of huge blocks.
"""

from __future__ import annotations

import json
import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

Spec = list[Any]
"""A program description in the format above (nested lists of str/None)."""

PRIMITIVE = "boolean"


@dataclass
class _ClassInfo:
    """What the generator knows about one generated class: enough to emit valid uses."""

    name: str
    superclass: _ClassInfo | None
    fields: dict[str, str | None] = field(default_factory=dict)
    """Field name -> type: a class name, or None for `boolean`."""

    def visible_fields(self) -> dict[str, str | None]:
        """Own fields and those of the superclass chain (own ones shadow inherited)."""
        chain: list[_ClassInfo] = []
        info: _ClassInfo | None = self
        while info is not None:
            chain.append(info)
            info = info.superclass
        merged: dict[str, str | None] = {}
        for ancestor in reversed(chain):
            merged.update(ancestor.fields)
        return merged


@dataclass
class _Generator:
    """Seeded, stateful-per-run builder; `generate` is the pure entry point."""

    rng: random.Random
    uses: int = 0
    errors_planted: int = 0
    classes: dict[str, _ClassInfo] = field(default_factory=dict)

    def use(self, name: str) -> Spec:
        """A variable use in a statement (counted towards `min_uses`)."""
        self.uses += 1
        return ["Use", name]

    def dot(self, target: Spec, name: str) -> Spec:
        self.uses += 1
        return ["Dot", target, name]

    def failing_use(self, info: _ClassInfo) -> Spec:
        """An access that must not resolve; which kind is drawn at random."""
        self.errors_planted += 1
        kind = self.rng.randrange(2)
        booleans = [n for n, t in info.visible_fields().items() if t is None]
        if kind == 0 and booleans:
            # A member of a boolean: `b.x` where b is boolean (no members).
            return self.dot(self.use(self.rng.choice(booleans)), "x")
        return self.use(f"missing{self.rng.randrange(50)}")

    def access(self, info: _ClassInfo, outer: dict[str, str | None]) -> Spec:
        """A resolvable access in a method-free class body: field, inherited, outer or dotted."""
        visible = info.visible_fields()
        roll = self.rng.random()
        class_typed = [n for n, t in visible.items() if t is not None]
        if roll < 0.35 and class_typed:
            return self.dotted(self.rng.choice(class_typed), visible)
        if roll < 0.45 and outer:
            return self.use(self.rng.choice(sorted(outer)))
        return self.use(self.rng.choice(sorted(visible)))

    def dotted(self, start: str, visible: dict[str, str | None]) -> Spec:
        """`start.f` or `start.f.g`, following field types through the class table."""
        target = self.use(start)
        type_name = visible[start]
        for _ in range(1 + (self.rng.random() < 0.3)):
            if type_name is None:
                break
            members = self.classes[type_name].visible_fields()
            if not members:
                break
            member = self.rng.choice(sorted(members))
            target = self.dot(target, member)
            type_name = members[member]
        return target

    def exp(self, info: _ClassInfo, outer: dict[str, str | None]) -> Spec:
        if self.rng.random() < 0.15:
            return ["BooleanLiteral", self.rng.choice(("true", "false"))]
        return self.any_access(info, outer)

    def any_access(self, info: _ClassInfo, outer: dict[str, str | None]) -> Spec:
        if self.rng.random() < 0.02:
            return self.failing_use(info)
        return self.access(info, outer)

    def statement(self, info: _ClassInfo, outer: dict[str, str | None], depth: int) -> Spec:
        if depth < 3 and self.rng.random() < 0.3:
            return ["WhileStmt", self.exp(info, outer), self.statement(info, outer, depth + 1)]
        return ["AssignStmt", self.any_access(info, outer), self.exp(info, outer)]

    def var_decl(self, info: _ClassInfo, name: str, earlier: list[str]) -> Spec:
        type_name = self.rng.choice(earlier) if earlier and self.rng.random() < 0.4 else None
        info.fields[name] = type_name
        return ["VarDecl", name, ["Use", type_name or PRIMITIVE]]  # a type use: not counted

    def class_decl(
        self,
        name: str,
        earlier: list[str],
        outer: dict[str, str | None],
        nested: bool,
    ) -> Spec:
        """A class with fields, statements, maybe one nested class; registers it."""
        superclass = self.rng.choice(earlier) if earlier and self.rng.random() < 0.7 else None
        info = _ClassInfo(name, self.classes[superclass] if superclass else None)
        self.classes[name] = info
        body: list[Spec] = []
        field_count = self.rng.randint(2, 5)
        # A field used before its declaration (an error under declare-before-use), sometimes.
        late = f"late_{name}" if self.rng.random() < 0.1 else None
        shadow_at = self.rng.randrange(field_count) if self.rng.random() < 0.3 else -1
        for k in range(field_count):
            body.append(self.var_decl(info, f"f{k}_{name}", earlier))
            if k == shadow_at:
                body.append(self.var_decl(info, "x", earlier))  # shadows an inherited `x`
        if late is not None:
            body.append(["AssignStmt", self.use(late), ["BooleanLiteral", "true"]])
            self.errors_planted += 1
            body.append(self.var_decl(info, late, []))
        if not nested and self.rng.random() < 0.25:
            inner_outer = {**outer, **info.visible_fields()}
            inner = self.class_decl(f"In_{name}", [], inner_outer, nested=True)
            body.append(inner)
        for _ in range(self.rng.randint(3, 8)):
            body.append(self.statement(info, outer, 0))
        return ["ClassDecl", name, superclass, body]

    def group(self, index: int, classes_per_group: int) -> Spec:
        """A top-level class holding a run of classes that extend one another."""
        name = f"G{index}"
        info = _ClassInfo(name, None)
        self.classes[name] = info
        body: list[Spec] = [self.var_decl(info, f"g{index}", [])]
        earlier: list[str] = []
        for c in range(classes_per_group):
            class_name = f"C{index}_{c}"
            body.append(self.class_decl(class_name, earlier, dict(info.fields), nested=False))
            earlier.append(class_name)
        return ["ClassDecl", name, None, body]


def generate(min_uses: int = 50_000, seed: int = 2026, classes_per_group: int = 25) -> Spec:
    """A PicoJava program with at least `min_uses` variable uses, the same for the same seed.

    Variable uses are the IdUses inside statements: every `["Use", ...]` there and the member
    name of every `["Dot", ...]`. The type names of declarations and the superclass names are
    IdUses too (and are resolved by the bench) but are not counted towards `min_uses`;
    `count_uses` counts all of them.
    """
    gen = _Generator(random.Random(seed))
    top: list[Spec] = []
    index = 0
    while gen.uses < min_uses:
        top.append(gen.group(index, classes_per_group))
        index += 1
    return ["Program", top]


def iter_nodes(spec: Spec) -> Iterator[Sequence[Any]]:
    """Every node description in `spec`, preorder, iteratively (deep specs are fine)."""
    stack: list[Sequence[Any]] = [spec]
    while stack:
        node = stack.pop()
        yield node
        kind = node[0]
        children: list[Sequence[Any]] = []
        if kind == "Program":
            children = list(node[1])
        elif kind == "ClassDecl":
            children = list(node[3])
        elif kind == "VarDecl":
            children = [node[2]]
        elif kind in ("AssignStmt", "WhileStmt"):
            children = [node[1], node[2]]
        elif kind == "Dot":
            children = [node[1]]
        stack.extend(reversed(children))


def count_uses(spec: Spec) -> int:
    """The number of IdUse nodes the spec denotes: uses, dotted member names, superclasses."""
    total = 0
    for node in iter_nodes(spec):
        kind = node[0]
        if kind in ("Use", "Dot"):
            total += 1
        elif kind == "ClassDecl" and node[2] is not None:
            total += 1
    return total


def count_variable_uses(spec: Spec) -> int:
    """The IdUses inside statements (what `generate`'s `min_uses` counts)."""
    type_uses = sum(
        1
        for node in iter_nodes(spec)
        if node[0] == "VarDecl"
        for part in iter_nodes(node[2])
        if part[0] in ("Use", "Dot")
    )
    superclass_uses = sum(
        1 for node in iter_nodes(spec) if node[0] == "ClassDecl" and node[2] is not None
    )
    return count_uses(spec) - type_uses - superclass_uses


def dumps(spec: Spec) -> str:
    """The spec as compact JSON (how the bench hands it to the pASTadd subprocess)."""
    return json.dumps(spec, separators=(",", ":"))


def loads(text: str) -> Spec:
    """Inverse of `dumps`."""
    value: Spec = json.loads(text)
    return value


# ---------------------------------------------------------------- a framework-free oracle


@dataclass(frozen=True)
class Resolution:
    """What a spec's name analysis must produce, computed without any attribute framework."""

    uses: int
    """IdUse nodes: every Use, every Dot member name, every superclass name."""
    resolved: int
    """Those that name a declaration (or the predefined `boolean`)."""

    @property
    def errors(self) -> int:
        """One error per unresolved use."""
        return self.uses - self.resolved


class _Scope:
    """A lookup scope of the oracle; `find` follows the lookup rules of the module doc."""

    def find(self, name: str) -> object | None:
        raise NotImplementedError


class _TopScope(_Scope):
    def find(self, name: str) -> object | None:
        return PRIMITIVE if name == PRIMITIVE else None


@dataclass(eq=False)
class _BlockScope(_Scope):
    """Position `index` of a block: earlier declarations, then the enclosing scope."""

    decls: dict[str, list[tuple[int, Sequence[Any]]]]
    index: int
    outer: _Scope

    def find(self, name: str) -> object | None:
        for position, decl in self.decls.get(name, ()):
            if position < self.index:
                return decl
            break
        return self.outer.find(name)


@dataclass(eq=False)
class _ClassBodyScope(_Scope):
    """A class body seen from inside: the superclass chain's members, then outside."""

    oracle: _Oracle
    decl: Sequence[Any]
    outer: _Scope

    def find(self, name: str) -> object | None:
        superclass = self.oracle.superclass_of(self.decl)
        found = self.oracle.member(superclass, name) if superclass is not None else None
        return found if found is not None else self.outer.find(name)


@dataclass(eq=False)
class _Oracle:
    """Scopes of every use, then resolution on demand with memo (order-independent)."""

    scope_of: dict[int, _Scope] = field(default_factory=dict)
    """id(use spec) -> the scope a plain Use or superclass name is looked up in."""
    object_of: dict[int, Sequence[Any]] = field(default_factory=dict)
    """id(member name's Dot spec) -> the Dot's object access."""
    members: dict[int, dict[str, Sequence[Any]]] = field(default_factory=dict)
    """id(ClassDecl spec) -> its body's declarations by name (the first of each name)."""
    superclass_use: dict[int, Sequence[Any]] = field(default_factory=dict)
    memo: dict[int, object | None] = field(default_factory=dict)

    def visit_block(self, stmts: Sequence[Sequence[Any]], outer: _Scope) -> None:
        decls: dict[str, list[tuple[int, Sequence[Any]]]] = {}
        for position, stmt in enumerate(stmts):
            if stmt[0] in ("ClassDecl", "VarDecl"):
                decls.setdefault(stmt[1], []).append((position, stmt))
        for position, stmt in enumerate(stmts):
            self.visit_stmt(stmt, _BlockScope(decls, position, outer))

    def visit_stmt(self, stmt: Sequence[Any], scope: _Scope) -> None:
        kind = stmt[0]
        if kind == "ClassDecl":
            members: dict[str, Sequence[Any]] = {}
            for member in stmt[3]:
                if member[0] in ("ClassDecl", "VarDecl"):
                    members.setdefault(member[1], member)
            self.members[id(stmt)] = members
            if stmt[2] is not None:
                superclass_use = ["Use", stmt[2]]
                self.superclass_use[id(stmt)] = superclass_use
                self.scope_of[id(superclass_use)] = scope
            self.visit_block(stmt[3], _ClassBodyScope(self, stmt, scope))
        elif kind == "VarDecl":
            self.visit_access(stmt[2], scope)
        elif kind == "AssignStmt":
            self.visit_access(stmt[1], scope)
            self.visit_exp(stmt[2], scope)
        elif kind == "WhileStmt":
            self.visit_exp(stmt[1], scope)
            self.visit_stmt(stmt[2], scope)

    def visit_exp(self, exp: Sequence[Any], scope: _Scope) -> None:
        if exp[0] != "BooleanLiteral":
            self.visit_access(exp, scope)

    def visit_access(self, access: Sequence[Any], scope: _Scope) -> None:
        if access[0] == "Use":
            self.scope_of[id(access)] = scope
        else:
            self.object_of[id(access)] = access[1]
            self.visit_access(access[1], scope)

    def decl_of(self, access: Sequence[Any]) -> object | None:
        """The declaration a Use, a Dot (its member name) or a superclass name denotes."""
        key = id(access)
        if key not in self.memo:
            if access[0] == "Use":
                self.memo[key] = self.scope_of[key].find(access[1])
            else:
                target = self.type_of(self.decl_of(self.object_of[key]))
                self.memo[key] = self.member(target, access[2]) if target else None
        return self.memo[key]

    def type_of(self, decl: object | None) -> Sequence[Any] | None:
        """The class a declaration's value belongs to (None for boolean and unknowns)."""
        if isinstance(decl, list | tuple) and decl[0] == "VarDecl":
            decl = self.decl_of(decl[2])
        if isinstance(decl, list | tuple) and decl[0] == "ClassDecl":
            return decl
        return None

    def superclass_of(self, decl: Sequence[Any]) -> Sequence[Any] | None:
        use = self.superclass_use.get(id(decl))
        found = self.decl_of(use) if use is not None else None
        return found if isinstance(found, list | tuple) and found[0] == "ClassDecl" else None

    def member(self, decl: Sequence[Any], name: str) -> Sequence[Any] | None:
        """`name` in the class or up its superclass chain (a cyclic chain ends the search)."""
        seen: set[int] = set()
        current: Sequence[Any] | None = decl
        while current is not None and id(current) not in seen:
            seen.add(id(current))
            found = self.members[id(current)].get(name)
            if found is not None:
                return found
            current = self.superclass_of(current)
        return None


def resolve(spec: Spec) -> Resolution:
    """The expected counts for `spec`, by direct scope tables (an oracle for both frameworks)."""
    oracle = _Oracle()
    oracle.visit_block(spec[1], _TopScope())
    accesses = [u for u in oracle.superclass_use.values()]
    accesses += [n for n in iter_nodes(spec) if n[0] in ("Use", "Dot")]
    resolved = sum(1 for access in accesses if oracle.decl_of(access) is not None)
    return Resolution(uses=len(accesses), resolved=resolved)
