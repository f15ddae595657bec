"""Round trips: a random AST, written out as source (`unparse.py`, minimal parentheses,
commas or spaces between vector elements), parses back to an equal tree. This checks that
the grammar covers every node kind and gets precedence, associativity, vector element
separation and the transformation literals' arguments right. The strategies cover Part B
(docs/language.md B1) too: `PART_A_PROGRAMS` only Part A, `PROGRAMS` both."""

from __future__ import annotations

import os

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.syntax.lexer import KEYWORDS, UNITS
from rdsl.syntax.parse import parse_program
from tests.syntax.sexpr import sexpr
from tests.syntax.unparse import unparse

NAMES = st.one_of(
    st.sampled_from(["x", "left_arm", "Arm", "_p2", "moveTo", "isX", "Scale_", "repeat1",
                     "MirrorXY", "d", "e", "ms", "degree"]),
    st.text("abzAZ_09", min_size=1, max_size=5).map(lambda t: "n" + t),
).filter(lambda n: n not in KEYWORDS and n not in UNITS)
PART_A_TYPES = st.sampled_from(["void", "float", "int", "CVector", "JVector",
                                "Transformation"]).map(ast.TypeUse)
TYPES = st.one_of(
    PART_A_TYPES,
    st.sampled_from(["bool", "Object"]).map(ast.TypeUse),
    NAMES.map(lambda n: ast.ComponentTypeUse(n, ast.CompUse(n))),
    NAMES.map(lambda n: ast.JVectorTypeUse("JVector", ast.CompUse(n))),
)
STRINGS = st.text(st.sampled_from(list('ab "\\\n\t\u00e9/*<>[]')), max_size=8)
NUMBERS = st.one_of(
    st.integers(0, 10**6).map(lambda i: (str(i), True)),
    st.sampled_from(["1.5", ".5", "0.25", "1e-3", "2E+4", "180.0", "3."]).map(
        lambda t: (t, False)),
)


def num(draw_pair: tuple[str, bool], unit: str) -> ast.NumLit:
    text, is_int = draw_pair
    return ast.NumLit(text, is_int, unit)


@st.composite
def number_lit(draw: st.DrawFn) -> ast.NumLit:
    unit = draw(st.sampled_from(["", "", "", "deg", "rad", "m", "cm", "mm"]))
    return num(draw(NUMBERS), unit)


def comp(name: str) -> ast.CompUse:
    return ast.CompUse(name)


PART_A_BINARY = [ast.Add, ast.Sub, ast.Mul, ast.Div, ast.Compose]
PART_B_BINARY = [ast.Or, ast.And, ast.Eq, ast.Ne, ast.Lt, ast.Le, ast.Gt, ast.Ge]


def expressions(part_b: bool = True) -> st.SearchStrategy[ast.Expr]:
    leaf_kinds: list[st.SearchStrategy[ast.Expr]] = [
        number_lit(), NAMES.map(ast.VarUse),
        st.sampled_from([ast.MirrorXLit, ast.MirrorYLit, ast.MirrorZLit]).map(lambda c: c())]
    if part_b:
        leaf_kinds += [st.booleans().map(ast.BoolLit), STRINGS.map(ast.StringLit)]
    leaves = st.one_of(*leaf_kinds)
    operators = PART_A_BINARY + (PART_B_BINARY if part_b else [])
    constructors = [ast.ScaleLit, ast.TranslateLit, ast.RotateXLit, ast.RotateYLit,
                    ast.RotateZLit] + ([ast.PoseLit] if part_b else [])

    def extend(inner: st.SearchStrategy[ast.Expr]) -> st.SearchStrategy[ast.Expr]:
        binary = st.tuples(st.sampled_from(operators), inner, inner).map(
            lambda t: t[0](t[1], t[2]))
        call = st.tuples(st.one_of(st.none(), NAMES.map(comp)), NAMES,
                         st.lists(inner, max_size=3)).map(lambda t: ast.Call(*t, None))
        literal = st.tuples(st.sampled_from(constructors), inner).map(lambda t: t[0](t[1]))
        kinds = [binary, binary, inner.map(ast.Neg), call, literal,
                 st.lists(inner, min_size=1, max_size=6).map(ast.CVectorLit),
                 st.lists(inner, min_size=1, max_size=7).map(ast.JVectorLit)]
        if part_b:
            kinds += [
                inner.map(ast.Not),
                st.tuples(inner, NAMES).map(lambda t: ast.Field(*t)),
                st.tuples(inner, NAMES, st.lists(inner, max_size=2)).map(
                    lambda t: ast.Call(None, t[1], t[2], t[0])),
            ]
        return st.one_of(*kinds)

    return st.recursive(leaves, extend, max_leaves=12)


EXPR = expressions()
PART_A_EXPR = expressions(part_b=False)


@st.composite
def name_rooted_call(draw: st.DrawFn, expr: st.SearchStrategy[ast.Expr]) -> ast.Call:
    """A call that may stand as a statement (B1 `call_stmt`): `f()`, `X.f()`, or a chain
    of calls and fields rooted at a name or a call (`a.b.f()`, `f().g()`)."""
    def args() -> list[ast.Expr]:
        return draw(st.lists(expr, max_size=2))

    root: ast.Expr = (ast.VarUse(draw(NAMES)) if draw(st.booleans())
                      else ast.Call(draw(st.one_of(st.none(), NAMES.map(comp))), draw(NAMES),
                                    args(), None))
    if isinstance(root, ast.Call) and not draw(st.booleans()):
        return root
    steps = draw(st.integers(0, 2))
    for _ in range(steps):
        if draw(st.booleans()):
            root = ast.Field(root, draw(NAMES))
        elif isinstance(root, ast.VarUse):  # `X.f()`: the Part A method call
            root = ast.Call(comp(root.name), draw(NAMES), args(), None)
        else:
            root = ast.Call(None, draw(NAMES), args(), root)
    if isinstance(root, ast.VarUse):  # `X.f()`: the Part A method call
        return ast.Call(comp(root.name), draw(NAMES), args(), None)
    return ast.Call(None, draw(NAMES), args(), root)


def blocks(inner: st.SearchStrategy[ast.Stmt]) -> st.SearchStrategy[ast.Block]:
    return st.lists(inner, min_size=1, max_size=3).map(ast.Block)


def statements(part_b: bool = True) -> st.SearchStrategy[ast.Stmt]:
    expr, types = (EXPR, TYPES) if part_b else (PART_A_EXPR, PART_A_TYPES)
    comps = st.lists(NAMES.map(comp), min_size=1, max_size=4)
    params = st.lists(st.tuples(types, NAMES).map(lambda t: ast.Param(*t)), max_size=3)
    simple_kinds: list[st.SearchStrategy[ast.Stmt]] = [
        st.tuples(types, NAMES, st.one_of(st.none(), expr)).map(lambda t: ast.VarDecl(*t)),
        st.tuples(NAMES.map(ast.VarUse), expr).map(lambda t: ast.Assign(*t)),
        st.tuples(st.one_of(st.none(), NAMES.map(comp)), NAMES,
                  st.lists(expr, max_size=3)).map(lambda t: ast.CallStmt(ast.Call(*t, None))),
        expr.map(ast.Return),
        comps.map(ast.Sync),
        st.tuples(NAMES.map(comp), NAMES.map(comp)).map(lambda t: ast.IsStmt(*t)),
    ]
    if part_b:
        simple_kinds += [
            name_rooted_call(expr).map(ast.CallStmt),
            st.builds(ast.SyncAll),
            st.tuples(comps, comps).map(lambda t: ast.SyncAfter(*t)),
            NAMES.map(lambda n: ast.AbstractComp(comp(n))),
            st.tuples(types, NAMES.map(comp), NAMES, params).map(
                lambda t: ast.AbstractFunc(*t)),
        ]
    simple = st.one_of(*simple_kinds)

    def extend(inner: st.SearchStrategy[ast.Stmt]) -> st.SearchStrategy[ast.Stmt]:
        literal = st.one_of(
            st.sampled_from([ast.MirrorXLit, ast.MirrorYLit, ast.MirrorZLit]).map(
                lambda c: c()),
            st.tuples(st.sampled_from([ast.ScaleLit, ast.RotateYLit]), number_lit()).map(
                lambda t: t[0](t[1])))
        kinds = [
            st.tuples(types, st.one_of(st.none(), NAMES.map(comp)), NAMES,
                      params, blocks(inner)).map(lambda t: ast.FuncDecl(*t)),
            st.tuples(st.one_of(st.none(), expr), blocks(inner)).map(
                lambda t: ast.Repeat(*t)),
            st.tuples(expr, blocks(inner)).map(lambda t: ast.TransformBlock(t[0], t[1], True)),
            st.tuples(literal, blocks(inner)).map(
                lambda t: ast.TransformBlock(t[0], t[1], False)),
        ]
        if part_b:
            kinds += [
                st.tuples(expr, blocks(inner), st.one_of(st.none(), blocks(inner))).map(
                    lambda t: ast.If(*t)),
                st.tuples(expr, blocks(inner), expr, blocks(inner)).map(  # else if
                    lambda t: ast.If(t[0], t[1], ast.Block([ast.If(t[2], t[3], None)]))),
                st.tuples(expr, blocks(inner)).map(lambda t: ast.While(*t)),
                st.tuples(NAMES.map(comp), NAMES.map(comp), blocks(inner)).map(
                    lambda t: ast.Follows(*t)),
                st.tuples(comps, blocks(inner)).map(lambda t: ast.Together(*t)),
            ]
        return st.one_of(*kinds)

    return st.recursive(simple, extend, max_leaves=8)


PROGRAMS = st.lists(statements(), max_size=6).map(ast.Program)
PART_A_PROGRAMS = st.lists(statements(part_b=False), max_size=6).map(ast.Program)


@settings(max_examples=int(os.environ.get("RDSL_FUZZ", "80")), deadline=None)
@given(PROGRAMS, st.booleans())
def test_unparse_then_parse_gives_the_same_tree(program: ast.Program, spaces: bool) -> None:
    text = unparse(program, spaces)
    result = parse_program(text, "rt.rdsl")
    assert result.diagnostics == [], (text, [d.message for d in result.diagnostics])
    assert result.program is not None
    assert result.program.tree_equal(program), (text, sexpr(result.program), sexpr(program))


@settings(max_examples=int(os.environ.get("RDSL_FUZZ", "150")), deadline=None)
@given(EXPR)
def test_expressions_round_trip_with_spaces_in_vectors(e: ast.Expr) -> None:
    program = ast.Program([ast.VarDecl(ast.TypeUse("float"), "x", e)])  # any expression
    for spaces in (False, True):
        text = unparse(program.copy(), spaces)
        result = parse_program(text, "rt.rdsl")
        assert result.program is not None, (text, [d.message for d in result.diagnostics])
        assert result.program.tree_equal(program), (text, sexpr(result.program),
                                                    sexpr(program))
