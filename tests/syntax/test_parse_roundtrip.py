"""Round trips: a random AST, written out as source (`unparse.py`, minimal parentheses,
commas or spaces between vector elements), parses back to an equal tree. This checks that
the grammar covers every node kind and gets precedence, associativity, vector element
separation and the transformation literals' arguments right."""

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
TYPES = st.sampled_from(["void", "float", "int", "CVector", "JVector", "Transformation"])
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


def expressions() -> st.SearchStrategy[ast.Expr]:
    leaves: st.SearchStrategy[ast.Expr] = st.one_of(
        number_lit(), NAMES.map(ast.VarUse),
        st.sampled_from([ast.MirrorXLit, ast.MirrorYLit, ast.MirrorZLit]).map(lambda c: c()))

    def extend(inner: st.SearchStrategy[ast.Expr]) -> st.SearchStrategy[ast.Expr]:
        binary = st.tuples(st.sampled_from([ast.Add, ast.Sub, ast.Mul, ast.Div, ast.Compose]),
                           inner, inner).map(lambda t: t[0](t[1], t[2]))
        call = st.tuples(st.one_of(st.none(), NAMES.map(comp)), NAMES,
                         st.lists(inner, max_size=3)).map(lambda t: ast.Call(*t))
        literal = st.tuples(st.sampled_from([ast.ScaleLit, ast.TranslateLit, ast.RotateXLit,
                                             ast.RotateYLit, ast.RotateZLit]),
                            inner).map(lambda t: t[0](t[1]))
        return st.one_of(
            binary, binary, inner.map(ast.Neg), call, literal,
            st.lists(inner, min_size=1, max_size=6).map(ast.CVectorLit),
            st.lists(inner, min_size=1, max_size=7).map(ast.JVectorLit),
        )

    return st.recursive(leaves, extend, max_leaves=12)


EXPR = expressions()


def blocks(inner: st.SearchStrategy[ast.Stmt]) -> st.SearchStrategy[ast.Block]:
    return st.lists(inner, min_size=1, max_size=3).map(ast.Block)


def statements() -> st.SearchStrategy[ast.Stmt]:
    simple: st.SearchStrategy[ast.Stmt] = st.one_of(
        st.tuples(TYPES.map(ast.TypeUse), NAMES, st.one_of(st.none(), EXPR)).map(
            lambda t: ast.VarDecl(*t)),
        st.tuples(NAMES.map(ast.VarUse), EXPR).map(lambda t: ast.Assign(*t)),
        st.tuples(st.one_of(st.none(), NAMES.map(comp)), NAMES,
                  st.lists(EXPR, max_size=3)).map(lambda t: ast.CallStmt(ast.Call(*t))),
        EXPR.map(ast.Return),
        st.lists(NAMES.map(comp), min_size=1, max_size=4).map(ast.Sync),
        st.tuples(NAMES.map(comp), NAMES.map(comp)).map(lambda t: ast.IsStmt(*t)),
    )

    def extend(inner: st.SearchStrategy[ast.Stmt]) -> st.SearchStrategy[ast.Stmt]:
        params = st.lists(st.tuples(TYPES.map(ast.TypeUse), NAMES).map(
            lambda t: ast.Param(*t)), max_size=3)
        literal = st.one_of(
            st.sampled_from([ast.MirrorXLit, ast.MirrorYLit, ast.MirrorZLit]).map(
                lambda c: c()),
            st.tuples(st.sampled_from([ast.ScaleLit, ast.RotateYLit]), number_lit()).map(
                lambda t: t[0](t[1])))
        return st.one_of(
            st.tuples(TYPES.map(ast.TypeUse), st.one_of(st.none(), NAMES.map(comp)), NAMES,
                      params, blocks(inner)).map(lambda t: ast.FuncDecl(*t)),
            st.tuples(st.one_of(st.none(), EXPR), blocks(inner)).map(
                lambda t: ast.Repeat(*t)),
            st.tuples(EXPR, blocks(inner)).map(lambda t: ast.TransformBlock(t[0], t[1], True)),
            st.tuples(literal, blocks(inner)).map(
                lambda t: ast.TransformBlock(t[0], t[1], False)),
        )

    return st.recursive(simple, extend, max_leaves=8)


PROGRAMS = st.lists(statements(), max_size=6).map(ast.Program)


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
    program = ast.Program([ast.VarDecl(ast.TypeUse("float"), "x", e)])
    for spaces in (False, True):
        text = unparse(program.copy(), spaces)
        result = parse_program(text, "rt.rdsl")
        assert result.program is not None, (text, [d.message for d in result.diagnostics])
        assert result.program.tree_equal(program), (text, sexpr(result.program),
                                                    sexpr(program))
