"""Every construct of docs/language.md B1 (the Part B lexical and grammar additions) parses
to the expected AST: one test per construct, the precedence table, the layout rules B1
states literally, string literals and their escapes, and the LALR(1) strictness of the
grammar."""

from __future__ import annotations

from importlib import resources

import pytest
from lark.exceptions import GrammarError

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.syntax import lark_tables
from rdsl.syntax.parse import parse_program
from tests.syntax.sexpr import expr, parse_ok, stmts

# ---------------------------------------------------------------------- statements


def test_if_then() -> None:
    assert stmts("if x < 1\n    f()\n") == [
        "(If (Lt x 1) (Block [(CallStmt (Call f _ []))]) _)"]


def test_if_else() -> None:
    assert stmts("if ok\n    f()\nelse\n    g()\n") == [
        "(If ok (Block [(CallStmt (Call f _ []))]) (Block [(CallStmt (Call g _ []))]))"]


def test_else_if_chain_nests_an_if_in_the_else_block() -> None:
    text = "if a\n    f()\nelse if b\n    g()\nelse if c\n    h()\nelse\n    k()\n"
    assert stmts(text) == [
        "(If a (Block [(CallStmt (Call f _ []))]) (Block [(If b (Block [(CallStmt "
        "(Call g _ []))]) (Block [(If c (Block [(CallStmt (Call h _ []))]) (Block "
        "[(CallStmt (Call k _ []))]))]))]))"]
    outer = parse_ok(text).stmt_list[0]
    assert isinstance(outer, ast.If) and outer.else_ is not None
    inner = outer.else_.stmt_list[0]
    assert isinstance(inner, ast.If)
    # The else block of an `else if` is exactly the inner `if`, from its `if` on.
    assert outer.else_.span == inner.span
    assert inner.span is not None and (inner.span.line, inner.span.col) == (3, 6)


def test_else_belongs_to_the_if_at_its_indentation() -> None:
    text = "if a\n    if b\n        f()\nelse\n    g()\n"
    assert stmts(text) == [
        "(If a (Block [(If b (Block [(CallStmt (Call f _ []))]) _)]) "
        "(Block [(CallStmt (Call g _ []))]))"]
    text = "if a\n    if b\n        f()\n    else\n        g()\n"
    assert stmts(text) == [
        "(If a (Block [(If b (Block [(CallStmt (Call f _ []))]) (Block [(CallStmt "
        "(Call g _ []))]))]) _)"]


def test_while() -> None:
    assert stmts("while !left_arm.contact()\n    left_arm.moveRelative(d)\n") == [
        "(While (Not (Call contact @left_arm [])) (Block [(CallStmt (Call moveRelative "
        "@left_arm [d]))]))"]


def test_sync_without_a_list_is_sync_all() -> None:
    assert stmts("sync\nrepeat\n    sync\n") == ["(SyncAll)", "(Repeat _ (Block [(SyncAll)]))"]


@pytest.mark.parametrize("text", ["sync [left_arm left_gripper] after [right_arm]",
                                  "sync [left_arm, left_gripper] after [right_arm]",
                                  "sync [left_arm\n      left_gripper] after [\n right_arm]"])
def test_sync_after(text: str) -> None:
    (stmt,) = parse_ok(text + "\n").stmt_list
    assert isinstance(stmt, ast.SyncAfter) and isinstance(stmt, ast.Sync)
    assert [c.name for c in stmt.component_list] == ["left_arm", "left_gripper"]
    assert [c.name for c in stmt.after_list] == ["right_arm"]


def test_a_two_way_sync_stays_a_plain_sync() -> None:
    (stmt,) = parse_ok("sync [a b]\n").stmt_list
    assert type(stmt) is ast.Sync


def test_follows() -> None:
    assert stmts("right_arm follows left_arm\n    left_arm.moveLinear(p)\n") == [
        "(Follows @right_arm @left_arm (Block [(CallStmt (Call moveLinear @left_arm [p]))]))"]


def test_together() -> None:
    assert stmts("together [left_arm right_arm]\n    left_arm.moveTo(a)\n"
                 "    right_arm.moveTo(b)\n") == [
        "(Together [@left_arm @right_arm] (Block [(CallStmt (Call moveTo @left_arm [a])) "
        "(CallStmt (Call moveTo @right_arm [b]))]))"]


def test_abstract_component_and_function() -> None:
    assert stmts("abstract Arm\nabstract float Arm.reachOf(CVector p, Arm other)\n"
                 "abstract void Gripper.grab()\n") == [
        "(AbstractComp @Arm)",
        "(AbstractFunc reachOf :float @Arm [(Param p :CVector) (Param other :@Arm)])",
        "(AbstractFunc grab :void @Gripper [])",
    ]


def test_abstract_function_span_starts_at_abstract() -> None:
    (stmt,) = parse_ok("abstract float Arm.reachOf(CVector p)\n").stmt_list
    assert stmt.span is not None and (stmt.span.col, stmt.span.end_col) == (1, 38)


# ---------------------------------------------------------------------- types


@pytest.mark.parametrize("type_name", ["bool", "Object"])
def test_new_type_keywords(type_name: str) -> None:
    assert stmts(f"{type_name} v\n") == [f"(VarDecl v :{type_name} _)"]


def test_component_types() -> None:
    program = parse_ok("Arm other = right_arm\nArm Arm.partner(Gripper g)\n    return other\n")
    assert stmts("Arm other = right_arm\n") == [
        "(VarDecl other :@Arm right_arm)"]
    decl = program.stmt_list[1]
    assert isinstance(decl, ast.FuncDecl)
    assert isinstance(decl.return_type, ast.ComponentTypeUse)
    assert decl.return_type.name == "Arm" and decl.return_type.component.name == "Arm"
    param = decl.param_list[0].type
    assert isinstance(param, ast.ComponentTypeUse) and param.component.name == "Gripper"
    assert param.component.span is not None and param.component.span.col == 17


def test_jvector_of_a_component() -> None:
    assert stmts("JVector<left_arm> j = <0 0 0 0 0 0 0>\n"
                 "JVector <Arm> Arm.home(JVector<Arm> k)\n    return k\nJVector plain\n") == [
        "(VarDecl j :JVector<@left_arm> (JVectorLit [0 0 0 0 0 0 0]))",
        "(FuncDecl home :JVector<@Arm> @Arm [(Param k :JVector<@Arm>)] (Block [(Return k)]))",
        "(VarDecl plain :JVector _)",
    ]
    decl = parse_ok("JVector<left_arm> j\n").stmt_list[0]
    assert isinstance(decl, ast.VarDecl) and isinstance(decl.type, ast.JVectorTypeUse)
    assert decl.type.of.span is not None and decl.type.of.span.col == 9


def test_only_jvector_takes_a_component() -> None:
    (d,) = parse_program("float<left_arm> x\n", "e.rdsl").diagnostics
    assert (d.code, d.span.col) == ("syntax-error", 6)


# ---------------------------------------------------------------------- expressions


@pytest.mark.parametrize("source, tree", [
    ("true", "(BoolLit True)"),
    ("false", "(BoolLit False)"),
    ("!ok", "(Not ok)"),
    ("!!ok", "(Not (Not ok))"),
    ("a == b", "(Eq a b)"),
    ("a != b", "(Ne a b)"),
    ("a < b", "(Lt a b)"),
    ("a <= b", "(Le a b)"),
    ("a > b", "(Gt a b)"),
    ("a >= b", "(Ge a b)"),
    ("a && b", "(And a b)"),
    ("a || b", "(Or a b)"),
    ("p.x", "(Field x p)"),
    ("p.yaw + 1", "(Add (Field yaw p) 1)"),
    ("left_arm.getPosition().z", "(Field z (Call getPosition @left_arm []))"),
    ("f().x", "(Field x (Call f _ []))"),
    ("[1 2 3 4 5 6].y", "(Field y (CVectorLit [1 2 3 4 5 6]))"),
    ("Pose p", "(PoseLit p)"),
    ("Pose locate(lego)", "(PoseLit (Call locate _ [lego]))"),
    ("Pose -p", "(PoseLit (Neg p))"),
])
def test_part_b_expressions(source: str, tree: str) -> None:
    assert expr(source) == tree


@pytest.mark.parametrize("source, tree", [
    # Lowest first: ||, &&, comparisons, <<, + -, * /, unary, postfix.
    ("a || b && c", "(Or a (And b c))"),
    ("a && b || c", "(Or (And a b) c)"),
    ("a || b || c", "(Or (Or a b) c)"),
    ("a && b && c", "(And (And a b) c)"),
    ("a < b && c >= d", "(And (Lt a b) (Ge c d))"),
    ("a == b || c != d", "(Or (Eq a b) (Ne c d))"),
    ("a + 1 < b * 2", "(Lt (Add a 1) (Mul b 2))"),
    ("F << G == H", "(Eq (Compose F G) H)"),
    ("!a && b", "(And (Not a) b)"),
    ("!(a && b)", "(Not (And a b))"),
    ("!a == b", "(Eq (Not a) b)"),
    ("-a < b", "(Lt (Neg a) b)"),
    ("-a.z", "(Neg (Field z a))"),
    ("-a.f().z", "(Neg (Field z (Call f @a [])))"),
    ("RotateZ p.yaw", "(RotateZLit (Field yaw p))"),
    ("RotateZ p.yaw << Pose q", "(Compose (RotateZLit (Field yaw p)) (PoseLit q))"),
    ("Translate a.f(x) * 2", "(Mul (TranslateLit (Call f @a [x])) 2)"),
    ("RotateZ -p.yaw", "(RotateZLit (Neg (Field yaw p)))"),
    ("(a < b) == c", "(Eq (Lt a b) c)"),
    ("a < (b < c)", "(Lt a (Lt b c))"),
    ("length(v) > h / 2", "(Gt (Call length _ [v]) (Div h 2))"),
])
def test_precedence(source: str, tree: str) -> None:
    assert expr(source) == tree


def test_calls_on_expressions() -> None:
    assert stmts("Arm.gripper().open()\nother.moveTo(p)\na.f(x).g()\nf().g(1)\n"
                 "a.b.c()\n") == [
        "(CallStmt (Call open _ [] (Call gripper @Arm [])))",
        "(CallStmt (Call moveTo @other [p]))",
        "(CallStmt (Call g _ [] (Call f @a [x])))",
        "(CallStmt (Call g _ [1] (Call f _ [])))",
        "(CallStmt (Call c _ [] (Field b a)))",
    ]


def test_a_receiver_that_is_a_plain_name_is_a_component_use() -> None:
    call = parse_ok("other.moveTo(p)\n").stmt_list[0]
    assert isinstance(call, ast.CallStmt)
    assert isinstance(call.call.receiver, ast.CompUse) and call.call.receiver_expr is None


def test_a_parenthesised_receiver_is_an_expression() -> None:
    assert expr("(other).f()") == "(Call f _ [] other)"
    assert expr("(a + b).f()") == "(Call f _ [] (Add a b))"


def test_a_postfix_chain_stands_as_a_statement_only_from_a_name_or_a_call() -> None:
    (d,) = parse_program("(other).f()\n", "e.rdsl").diagnostics
    assert (d.code, d.span.col) == ("syntax-error", 1)
    (d,) = parse_program("p.x\n", "e.rdsl").diagnostics
    assert d.code == "syntax-error" and d.message.startswith("expected '(' or '.'")


def test_print_with_strings() -> None:
    assert stmts('print("x = ", p.x, "\\n")\n') == [
        '(CallStmt (Call print _ ["x = " (Field x p) "\\n"]))']


# ---------------------------------------------------------------------- layout (B1)


@pytest.mark.parametrize("source, tree", [
    # B1 literally: six elements; one; a call's `(` must touch its name.
    ("[0.4 0.2 -0.1 180 0 90]", "(CVectorLit [0.4 0.2 (Neg 0.1) 180 0 90])"),
    ("[1 - 2]", "(CVectorLit [(Sub 1 2)])"),
    ("[f(1) 2]", "(CVectorLit [(Call f _ [1]) 2])"),
    ("[f (1)]", "(CVectorLit [f 1])"),
    ("[a < b c]", "(CVectorLit [(Lt a b) c])"),
    ("[a <1 2>]", "(CVectorLit [a (JVectorLit [1 2])])"),
    ("[a !b]", "(CVectorLit [a (Not b)])"),
    ("[true false]", "(CVectorLit [(BoolLit True) (BoolLit False)])"),
    ('["a" "b"]', '(CVectorLit ["a" "b"])'),
    ("[p.x p.y]", "(CVectorLit [(Field x p) (Field y p)])"),
    ("[a.f() 1]", "(CVectorLit [(Call f @a []) 1])"),
    # `<` at the start of an operand opens a JVector, after an operand it compares.
    ("<1 2> == j", "(Eq (JVectorLit [1 2]) j)"),
    ("j == <1 2>", "(Eq j (JVectorLit [1 2]))"),
    ("a < <1>", "(Lt a (JVectorLit [1]))"),
    ("<1> < a", "(Lt (JVectorLit [1]) a)"),
    ("<1> > a", "(Gt (JVectorLit [1]) a)"),
    ("<(a > b) 2>", "(JVectorLit [(Gt a b) 2])"),
])
def test_layout_of_part_b(source: str, tree: str) -> None:
    assert expr(source) == tree


def test_a_comparison_inside_a_jvector_needs_parentheses() -> None:
    (d,) = parse_program("x = <a > b>\n", "e.rdsl").diagnostics
    assert d.code == "syntax-error"


def test_an_if_condition_may_start_with_a_jvector() -> None:
    assert stmts("if <1 2> == j\n    f()\n") == [
        "(If (Eq (JVectorLit [1 2]) j) (Block [(CallStmt (Call f _ []))]) _)"]


def test_an_unclosed_bracket_before_an_if_line() -> None:
    result = parse_program("x = f(1,\nif c\n    g()\n", "e.rdsl")
    assert [(d.span.line, d.code) for d in result.diagnostics] == [(1, "unclosed-bracket")]


# ---------------------------------------------------------------------- strings (B1)


@pytest.mark.parametrize("source, value", [
    ('""', ""),
    ('"plain text"', "plain text"),
    ('"quote \\" here"', 'quote " here'),
    ('"back\\\\slash"', "back\\slash"),
    ('"line\\nbreak"', "line\nbreak"),
    ('"tab\\there"', "tab\there"),
    ('"\\\\n"', "\\n"),
    ('"caf\u00e9 // not a comment /* nor this */"', "caf\u00e9 // not a comment /* nor this */"),
])
def test_string_escapes(source: str, value: str) -> None:
    decl = parse_ok(f"x = print({source})\n").stmt_list[0]
    assert isinstance(decl, ast.Assign) and isinstance(decl.expr, ast.Call)
    lit = decl.expr.arg_list[0]
    assert isinstance(lit, ast.StringLit) and lit.value == value
    assert lit.span is not None and lit.span.end_col - lit.span.col == len(source)


@pytest.mark.parametrize("source, col, shown", [
    ('print("a\\qb")\n', 9, "'\\q'"),
    ('print("\\x41")\n', 8, "'\\x'"),
    ('print("ok\\ ")\n', 10, "'\\ '"),
])
def test_bad_escape(source: str, col: int, shown: str) -> None:
    (d,) = parse_program(source, "e.rdsl").diagnostics
    assert (d.span.line, d.span.col, d.code) == (1, col, "bad-escape")
    assert d.message.startswith(f"{shown} is not an escape")


def test_every_bad_escape_is_reported() -> None:
    result = parse_program('print("\\a\\b")\n', "e.rdsl")
    assert [(d.span.col, d.code) for d in result.diagnostics] == [(8, "bad-escape"),
                                                                 (10, "bad-escape")]


@pytest.mark.parametrize("source", ['print("open\n', 'print("open\\"\n', 'x = "a\\\n'])
def test_unterminated_string(source: str) -> None:
    result = parse_program(source + "f()\n", "e.rdsl")
    assert [(d.span.line, d.code) for d in result.diagnostics] == [(1, "unterminated-string")]


def test_a_string_ends_on_its_line() -> None:
    result = parse_program('print("a\nb")\n', "e.rdsl")
    assert result.diagnostics[0].code == "unterminated-string"


# ---------------------------------------------------------------------- Part A unchanged


def test_part_a_calls_have_no_receiver_expression() -> None:
    program = parse_ok("left_arm.moveTo(<1 2>)\nf(1)\nx = g()\n")
    calls = [n for n in program.walk() if isinstance(n, ast.Call)]
    assert len(calls) == 3 and all(c.receiver_expr is None for c in calls)


def test_transformation_literal_arguments_of_part_a_still_parse() -> None:
    assert expr("Scale MirrorX") == "(ScaleLit (MirrorXLit))"
    assert expr("RotateX -RotateY 4") == "(RotateXLit (Neg (RotateYLit 4)))"


# ---------------------------------------------------------------------- LALR(1)


def test_the_grammar_is_lalr1_without_conflicts_in_strict_mode() -> None:
    """`lark_tables.generate` builds the tables with `strict=True`: building them here from
    the grammar file proves it has no shift/reduce or reduce/reduce conflict (lark raises)."""
    grammar = resources.files("rdsl.syntax").joinpath("rdsl.lark").read_text("utf-8")
    tables, lark = lark_tables.generate(grammar)
    assert lark.options.strict and lark.options.parser == "lalr"
    assert len(tables.states) > 100


def test_strict_mode_does_reject_a_conflict() -> None:
    """The check above could fail: the same settings reject an ambiguous grammar."""
    grammar = "%declare A\nstart: a | b\na: A\nb: A\n"
    with pytest.raises(GrammarError):
        lark_tables.generate(grammar)


@pytest.mark.parametrize("line", ["Arm other = left_arm", "JVector<left_arm> j = <1>",
                                  "if c\n    g()", "while c\n    g()",
                                  "together [a b]\n    g()", "abstract Arm",
                                  "left_arm follows right_arm\n    g()", "sync"])
def test_a_part_b_statement_line_ends_an_unclosed_bracket(line: str) -> None:
    result = parse_program(f"x = f(1,\n{line}\n", "e.rdsl")
    assert [(d.span.line, d.code) for d in result.diagnostics] == [(1, "unclosed-bracket")]


# ---------------------------------------------------------------------- language.md Part B

#: The code that docs/language.md B2-B7 writes inline, as statements.
LANGUAGE_MD_B_SNIPPETS = {
    "Arm.moveLinear(p + 5 cm * down)":
        "(CallStmt (Call moveLinear @Arm [(Add p (Mul 5cm down))]))",
    "C.moveLinear(C.getPosition() + 5 cm * down)":
        "(CallStmt (Call moveLinear @C [(Add (Call getPosition @C []) (Mul 5cm down))]))",
    "C.moveTo(C.getPosition())": "(CallStmt (Call moveTo @C [(Call getPosition @C [])]))",
    "left_gripper.moveTo(<12 mm>)": "(CallStmt (Call moveTo @left_gripper [(JVectorLit [12mm])]))",
    "other.moveTo(p)": "(CallStmt (Call moveTo @other [p]))",
    "Arm.gripper().open()": "(CallStmt (Call open _ [] (Call gripper @Arm [])))",
    "abstract Arm": "(AbstractComp @Arm)",
    "abstract float Arm.reachOf(CVector p)":
        "(AbstractFunc reachOf :float @Arm [(Param p :CVector)])",
    "Object lego = box([0.4 0 0.02 0 0 0], 0.03, 0.03, 0.03)":
        "(VarDecl lego :Object (Call box _ [(CVectorLit [0.4 0 0.02 0 0 0]) 0.03 0.03 0.03]))",
    "transform Pose locate(lego)\n    left_arm.moveTo(p)":
        "(TransformBlock True (PoseLit (Call locate _ [lego])) (Block [(CallStmt "
        "(Call moveTo @left_arm [p]))]))",
    "sync [A B] after [C D]": "(SyncAfter [@A @B] [@C @D])",
    "S follows M\n    M.moveTo(p)": "(Follows @S @M (Block [(CallStmt (Call moveTo @M [p]))]))",
    "together [A B]\n    A.moveTo(p)":
        "(Together [@A @B] (Block [(CallStmt (Call moveTo @A [p]))]))",
    'print("x = ", p.x, true)': '(CallStmt (Call print _ ["x = " (Field x p) (BoolLit True)]))',
    "float up_z = up.z": "(VarDecl up_z :float (Field z up))",
}


@pytest.mark.parametrize("source", sorted(LANGUAGE_MD_B_SNIPPETS))
def test_the_code_of_language_md_part_b_parses(source: str) -> None:
    assert stmts(source + "\n") == [LANGUAGE_MD_B_SNIPPETS[source]]
