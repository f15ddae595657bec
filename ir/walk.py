"""Walks over the lowered program that more than one back end needs (`rdsl.ir.program`)."""

from __future__ import annotations

from collections.abc import Iterator

from rdsl.ir import program as ir


def nested_blocks(stmt: ir.Stmt) -> list[tuple[ir.Stmt, ...]]:
    """The blocks a statement holds (a loop's body, each branch of an `if`, each case of a
    dispatch), in program order; [] for a simple statement."""
    match stmt:
        case ir.Repeat(body=body) | ir.Transform(body=body) | ir.While(body=body) \
                | ir.Follows(body=body) | ir.Together(body=body):
            return [body]
        case ir.If(branches=branches, orelse=orelse):
            return [*(b for _, b in branches), orelse]
        case ir.Dispatch(cases=cases):
            return [b for _, b in cases]
    return []


def statements(stmts: tuple[ir.Stmt, ...]) -> Iterator[ir.Stmt]:
    """Every statement, nested blocks included, in program order."""
    for s in stmts:
        yield s
        for block in nested_blocks(s):
            yield from statements(block)


def bodies(program: ir.Program) -> list[tuple[ir.Stmt, ...]]:
    """The top-level statements, then the body of every function."""
    return [program.body, *(f.body for f in program.functions.values())]


def has_forever_repeat(program: ir.Program) -> bool:
    """Whether a `repeat` without count occurs anywhere (top level or a function)."""
    return any(isinstance(s, ir.Repeat) and s.count is None
               for body in bodies(program) for s in statements(body))


def has_unbounded_loop(program: ir.Program) -> bool:
    """Whether a loop that may run forever occurs: a `repeat` without count or a `while`."""
    return any((isinstance(s, ir.Repeat) and s.count is None) or isinstance(s, ir.While)
               for body in bodies(program) for s in statements(body))


def own_expressions(stmt: ir.Stmt) -> list[ir.Expr]:
    """The expressions a statement evaluates itself (not those of its nested block)."""
    match stmt:
        case ir.Declare(init=init):
            return [] if init is None else [init]
        case ir.Assign(value=value) | ir.Return(value=value):
            return [value]
        case ir.Call(arguments=args) | ir.Print(arguments=args):
            return list(args)
        case ir.Motion(target=target, vias=vias, force=force):
            return [e for e in (target, *vias, force) if e is not None]
        case ir.Repeat(count=count):
            return [] if count is None else [count]
        case ir.Transform(transformation=t):
            return [t]
        case ir.While(condition=c):
            return [c]
        case ir.If(branches=branches):
            return [c for c, _ in branches]
        case ir.Setter(value=value):
            return [value]
        case ir.Dispatch(receiver=receiver):
            return [receiver]
    return []


def subexpressions(e: ir.Expr) -> Iterator[ir.Expr]:
    """`e` and every expression inside it (dispatch cases included), parents first."""
    yield e
    match e:
        case ir.Unary(operand=x) | ir.Length(argument=x) | ir.Not(operand=x) \
                | ir.Field(target=x) | ir.Locate(object=x):
            yield from subexpressions(x)
        case ir.Binary(left=a, right=b) | ir.Compare(left=a, right=b) | ir.Logic(left=a, right=b):
            yield from subexpressions(a)
            yield from subexpressions(b)
        case ir.MakeCVector(elements=xs) | ir.MakeJVector(elements=xs) \
                | ir.CallValue(arguments=xs):
            for x in xs:
                yield from subexpressions(x)
        case ir.MakeTransformation(argument=x) if x is not None:
            yield from subexpressions(x)
        case ir.DispatchValue(receiver=r, cases=cases):
            yield from subexpressions(r)
            for _, x in cases:
                yield from subexpressions(x)


_PART_B_TYPES = ("bool", "Component", "Object", "string")
_PART_B_EXPRESSIONS: dict[type, str] = {
    ir.Logic: "&& / ||", ir.Not: "!", ir.Field: "a CVector field",
    ir.Locate: "locate", ir.DispatchValue: "a call on a component value",
}
_PART_B_STATEMENTS: dict[type, str] = {
    ir.If: "if", ir.While: "while", ir.Follows: "follows", ir.Together: "together",
    ir.Print: "print", ir.Dispatch: "a call on a component value",
}


def _part_b_expression(e: ir.Expr) -> str | None:
    for x in subexpressions(e):
        match x:
            case ir.Compare(op=op):
                return op
            case ir.Getter(kind=kind):
                return kind
            case ir.MakeTransformation(kind="Pose"):
                return "Pose"
            case ir.Const(type=t) | ir.VarRef(type=t) if t in _PART_B_TYPES:
                return f"a {t} value"
        name = _PART_B_EXPRESSIONS.get(type(x))
        if name is not None:
            return name
    return None


def _part_b_statement(s: ir.Stmt) -> str | None:
    match s:
        case ir.Motion(kind=kind) if kind not in ("moveTo", "state"):
            return kind
        case ir.Setter(kind=kind):
            return kind
        case ir.Sync(components=components, after=after) \
                if after is not None and set(after) != set(components):
            return "sync ... after"
        case ir.Declare(type=t) if t in _PART_B_TYPES:
            return f"a {t} variable"
    name = _PART_B_STATEMENTS.get(type(s))
    if name is not None:
        return name
    for e in own_expressions(s):
        found = _part_b_expression(e)
        if found is not None:
            return found
    return None


def first_part_b(program: ir.Program) -> tuple[str, ir.Loc] | None:
    """The first Part B construct of a program (docs/language.md Part B) with its position,
    in source order, or None for a Part A program: what a back end that runs only Part A
    refuses cleanly. World objects count (at their declaration)."""
    found: list[tuple[str, ir.Loc]] = [("objects (`box`, `cylinder`, ...)", o.loc)
                                       for o in program.objects]
    for function in program.functions.values():
        for p in function.params:
            if p.type in _PART_B_TYPES:
                found.append((f"a {p.type} parameter", function.loc))
        if function.return_type in _PART_B_TYPES:
            found.append((f"a {function.return_type} function", function.loc))
    for body in bodies(program):
        for s in statements(body):
            what = _part_b_statement(s)
            if what is not None:
                found.append((what, s.loc))
    if not found:
        return None
    return min(found, key=lambda item: (item[1].line, item[1].col))
