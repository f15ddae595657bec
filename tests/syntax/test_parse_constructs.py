"""Every construct of docs/language.md A1 (lexical structure) and A2 (grammar) parses to the
expected AST."""

from __future__ import annotations

import pytest

from rdsl.ast_spec import rdsl_nodes as ast
from tests.syntax.sexpr import expr, parse_ok, sexpr, stmts

# ---------------------------------------------------------------------- statements (A2)


def test_var_decl_with_and_without_initialiser() -> None:
    assert stmts("CVector p = [1 2 3 4 5 6]\nfloat x\nint n = 3\n") == [
        "(VarDecl p :CVector (CVectorLit [1 2 3 4 5 6]))",
        "(VarDecl x :float _)",
        "(VarDecl n :int 3)",
    ]


@pytest.mark.parametrize("type_name", ["void", "float", "int", "CVector", "JVector",
                                       "Transformation"])
def test_every_type_keyword(type_name: str) -> None:
    assert stmts(f"{type_name} v\n") == [f"(VarDecl v :{type_name} _)"]


def test_assignment_targets_a_variable_use() -> None:
    program = parse_ok("x = x + 1\n")
    assign = program.stmt_list[0]
    assert isinstance(assign, ast.Assign)
    assert isinstance(assign.target, ast.VarUse) and assign.target.name == "x"
    assert sexpr(assign) == "(Assign x (Add x 1))"


def test_function_declarations_with_and_without_receiver() -> None:
    text = ("void Arm.reach(CVector at, float h)\n    Arm.moveTo(at)\n"
            "float f()\n    return 1.0\n")
    assert stmts(text) == [
        "(FuncDecl reach :void @Arm [(Param at :CVector) (Param h :float)] "
        "(Block [(CallStmt (Call moveTo @Arm [at]))]))",
        "(FuncDecl f :float _ [] (Block [(Return 1.0)]))",
    ]


def test_function_accessors() -> None:
    decl = parse_ok("Transformation Arm.t(float a)\n    return RotateZ a\n").stmt_list[0]
    assert isinstance(decl, ast.FuncDecl)
    assert decl.return_type.name == "Transformation"
    assert decl.receiver is not None and decl.receiver.name == "Arm"
    assert decl.name == "t"
    assert [(p.type.name, p.name) for p in decl.param_list] == [("float", "a")]
    assert isinstance(decl.body.stmt_list[0], ast.Return)


def test_calls_with_and_without_receiver_and_arguments() -> None:
    assert stmts("left_gripper.open()\nf(1, x)\nArm.moveTo(a + b)\n") == [
        "(CallStmt (Call open @left_gripper []))",
        "(CallStmt (Call f _ [1 x]))",
        "(CallStmt (Call moveTo @Arm [(Add a b)]))",
    ]


def test_return() -> None:
    text = "float f(float x)\n    return x * 2\n"
    assert stmts(text) == ["(FuncDecl f :float _ [(Param x :float)] "
                           "(Block [(Return (Mul x 2))]))"]


@pytest.mark.parametrize("members", ["[left_arm right_arm]", "[left_arm, right_arm]",
                                     "[left_arm,right_arm]", "[left_arm\n      right_arm]"])
def test_sync_members_separated_by_spaces_commas_or_lines(members: str) -> None:
    assert stmts(f"sync {members}\n") == ["(Sync [@left_arm @right_arm])"]


def test_sync_of_one_component() -> None:
    assert stmts("sync [left_arm]\n") == ["(Sync [@left_arm])"]


def test_repeat_with_count_and_forever() -> None:
    assert stmts("repeat (3)\n    f()\nrepeat\n    g()\nrepeat (n + 1)\n    f()\n") == [
        "(Repeat 3 (Block [(CallStmt (Call f _ []))]))",
        "(Repeat _ (Block [(CallStmt (Call g _ []))]))",
        "(Repeat (Add n 1) (Block [(CallStmt (Call f _ []))]))",
    ]


def test_transform_blocks_with_keyword_and_with_literal() -> None:
    text = "transform (F << RotateY 45)\n    f()\nMirrorX\n    f()\nRotateZ -90\n    f()\n"
    assert stmts(text) == [
        "(TransformBlock True (Compose F (RotateYLit 45)) (Block [(CallStmt (Call f _ []))]))",
        "(TransformBlock False (MirrorXLit) (Block [(CallStmt (Call f _ []))]))",
        "(TransformBlock False (RotateZLit (Neg 90)) (Block [(CallStmt (Call f _ []))]))",
    ]


def test_transform_with_a_variable() -> None:
    assert stmts("transform F\n    f()\n") == [
        "(TransformBlock True F (Block [(CallStmt (Call f _ []))]))"]


def test_is_statement() -> None:
    program = parse_ok("left_arm is Arm\n")
    stmt = program.stmt_list[0]
    assert isinstance(stmt, ast.IsStmt)
    assert (stmt.sub.name, stmt.super.name) == ("left_arm", "Arm")


def test_nested_blocks() -> None:
    text = ("repeat (2)\n"
            "    MirrorY\n"
            "        repeat\n"
            "            f()\n"
            "        g()\n"
            "    h()\n"
            "k()\n")
    assert stmts(text) == [
        "(Repeat 2 (Block [(TransformBlock False (MirrorYLit) (Block [(Repeat _ (Block "
        "[(CallStmt (Call f _ []))])) (CallStmt (Call g _ []))])) (CallStmt (Call h _ []))]))",
        "(CallStmt (Call k _ []))",
    ]


def test_dedent_over_several_levels_at_once() -> None:
    text = "repeat\n  repeat\n    repeat\n      f()\ng()\n"
    assert len(stmts(text)) == 2


def test_empty_program_and_comment_only_program() -> None:
    assert stmts("") == []
    assert stmts("// nothing\n/* at\n   all */\n\n") == []


# ---------------------------------------------------------------------- expressions (A2)


@pytest.mark.parametrize("source, tree", [
    ("1 + 2 * 3", "(Add 1 (Mul 2 3))"),
    ("1 * 2 + 3", "(Add (Mul 1 2) 3)"),
    ("1 - 2 - 3", "(Sub (Sub 1 2) 3)"),
    ("8 / 4 / 2", "(Div (Div 8 4) 2)"),
    ("(1 + 2) * 3", "(Mul (Add 1 2) 3)"),
    ("F << G << H", "(Compose (Compose F G) H)"),
    ("F << G + H", "(Compose F (Add G H))"),
    ("a + b << c * d", "(Compose (Add a b) (Mul c d))"),
    ("-a * b", "(Mul (Neg a) b)"),
    ("a * -b", "(Mul a (Neg b))"),
    ("- - a", "(Neg (Neg a))"),
    ("-(a + b)", "(Neg (Add a b))"),
    ("length(v) / 2", "(Div (Call length _ [v]) 2)"),
    ("left_arm.pos() + v", "(Add (Call pos @left_arm []) v)"),
])
def test_precedence_and_associativity(source: str, tree: str) -> None:
    assert expr(source) == tree


@pytest.mark.parametrize("source, tree", [
    ("MirrorX", "(MirrorXLit)"),
    ("MirrorY", "(MirrorYLit)"),
    ("MirrorZ", "(MirrorZLit)"),
    ("RotateX 10", "(RotateXLit 10)"),
    ("RotateY 45", "(RotateYLit 45)"),
    ("RotateZ 90 deg", "(RotateZLit 90deg)"),
    ("RotateY(-30)", "(RotateYLit (Neg 30))"),
    ("RotateY -30", "(RotateYLit (Neg 30))"),
    ("RotateY - 30", "(RotateYLit (Neg 30))"),
    ("RotateY a", "(RotateYLit a)"),
    ("Scale 0.75", "(ScaleLit 0.75)"),
    ("Scale(2)", "(ScaleLit 2)"),
    ("Translate v", "(TranslateLit v)"),
    ("Translate([0 0 0.1 0 0 0])", "(TranslateLit (CVectorLit [0 0 0.1 0 0 0]))"),
    ("Translate [0, 0, 0.1, 0, 0, 0]", "(TranslateLit (CVectorLit [0 0 0.1 0 0 0]))"),
    # The argument is a primary: the literal binds tighter than every operator.
    ("RotateY 45 << Scale 0.75", "(Compose (RotateYLit 45) (ScaleLit 0.75))"),
    ("H << F << Scale 0.75", "(Compose (Compose H F) (ScaleLit 0.75))"),
    ("Scale 2 * 3", "(Mul (ScaleLit 2) 3)"),
    ("RotateZ f(1)", "(RotateZLit (Call f _ [1]))"),
])
def test_transformation_literals(source: str, tree: str) -> None:
    assert expr(source) == tree


@pytest.mark.parametrize("source, tree", [
    ("[1 2 3 4 5 6]", "(CVectorLit [1 2 3 4 5 6])"),
    ("[1, 2, 3, 4, 5, 6]", "(CVectorLit [1 2 3 4 5 6])"),
    ("[1,2 ,3 , 4 5,6]", "(CVectorLit [1 2 3 4 5 6])"),
    # A `-` with space before and none after starts an element (the thesis writes
    # [0 0 -0.1 0 0 0]); with space on both sides, or none, it subtracts.
    ("[0 0 -0.1 0 0 0]", "(CVectorLit [0 0 (Neg 0.1) 0 0 0])"),
    ("[1 -2]", "(CVectorLit [1 (Neg 2)])"),
    ("[1 - 2]", "(CVectorLit [(Sub 1 2)])"),
    ("[1-2]", "(CVectorLit [(Sub 1 2)])"),
    ("[1- 2]", "(CVectorLit [(Sub 1 2)])"),
    ("[a -b]", "(CVectorLit [a (Neg b)])"),
    ("[-1 -2]", "(CVectorLit [(Neg 1) (Neg 2)])"),
    ("[1, -2]", "(CVectorLit [1 (Neg 2)])"),
    ("[x + 1 y * 2]", "(CVectorLit [(Add x 1) (Mul y 2)])"),
    ("[offset 0 0 0 0 0]", "(CVectorLit [offset 0 0 0 0 0])"),
    ("[(a) (b)]", "(CVectorLit [a b])"),
    ("[f(1) 2]", "(CVectorLit [(Call f _ [1]) 2])"),
    ("[f (1)]", "(CVectorLit [f 1])"),
    ("[90 deg 0]", "(CVectorLit [90deg 0])"),
    ("[1\n   2\n 3]", "(CVectorLit [1 2 3])"),
    ("[0,1.5,0,0,0,0]*height", "(Mul (CVectorLit [0 1.5 0 0 0 0]) height)"),
    ("<1 2 3>", "(JVectorLit [1 2 3])"),
    ("<0, -130, 135, 30, 0, 40, 0>", "(JVectorLit [0 (Neg 130) 135 30 0 40 0])"),
    ("<1.57 rad, -90 deg, 0.02 m>", "(JVectorLit [1.57rad (Neg 90deg) 0.02m])"),
    ("<a (b + 1) -2>", "(JVectorLit [a (Add b 1) (Neg 2)])"),
    ("<1\n 2>", "(JVectorLit [1 2])"),
    ("<1 2> + <3 4>", "(Add (JVectorLit [1 2]) (JVectorLit [3 4]))"),
    ("a - <1 2>", "(Sub a (JVectorLit [1 2]))"),
    # Inside a vector, `<` after white space and before none starts an element, like `-`.
    ("[a <1 2>]", "(CVectorLit [a (JVectorLit [1 2])])"),
    ("[<1> <2>]", "(CVectorLit [(JVectorLit [1]) (JVectorLit [2])])"),
])
def test_vector_literals(source: str, tree: str) -> None:
    assert expr(source) == tree


def test_jvector_after_an_opening_bracket_or_comma() -> None:
    assert stmts("f(<1 2>, <3>)\n") == [
        "(CallStmt (Call f _ [(JVectorLit [1 2]) (JVectorLit [3])]))"]


# ---------------------------------------------------------------------- lexical structure (A1)


@pytest.mark.parametrize("source, text, is_int, unit", [
    ("42", "42", True, ""),
    ("1.5", "1.5", False, ""),
    (".5", ".5", False, ""),
    ("1e-3", "1e-3", False, ""),
    ("2E+4", "2E+4", False, ""),
    ("1.", "1.", False, ""),
    ("90 deg", "90", True, "deg"),
    ("1.57 rad", "1.57", False, "rad"),
    ("25 mm", "25", True, "mm"),
    ("2 cm", "2", True, "cm"),
    ("0.5 m", "0.5", False, "m"),
    ("25mm", "25", True, "mm"),
    ("1e3m", "1e3", False, "m"),
])
def test_number_literals(source: str, text: str, is_int: bool, unit: str) -> None:
    program = parse_ok(f"float x = {source}\n")
    decl = program.stmt_list[0]
    assert isinstance(decl, ast.VarDecl)
    lit = decl.init
    assert isinstance(lit, ast.NumLit)
    assert (lit.text, lit.is_int, lit.unit) == (text, is_int, unit)


def test_unit_words_are_names_where_they_do_not_follow_a_number() -> None:
    assert stmts("float m = 2\nfloat deg = m * 3\nfloat x = deg\nm = 2 m\n") == [
        "(VarDecl m :float 2)",
        "(VarDecl deg :float (Mul m 3))",
        "(VarDecl x :float deg)",
        "(Assign m 2m)",
    ]


def test_a_unit_word_on_the_next_line_is_not_a_unit() -> None:
    assert stmts("float x = 2\nm = 3\n") == ["(VarDecl x :float 2)", "(Assign m 3)"]


def test_identifiers_may_contain_digits_and_underscores_and_contain_keywords() -> None:
    assert stmts("float _a1 = is_ok + repeat2 + Scale_x\n") == [
        "(VarDecl _a1 :float (Add (Add is_ok repeat2) Scale_x))"]


def test_line_and_block_comments() -> None:
    text = ("// a comment\n"
            "float x = 1 // trailing\n"
            "/* a block\n   comment */ float y = 2\n"
            "float z = 1 /* inline */ + 2\n"
            "float w = 1 /* spanning\n  lines */ + 2\n"
            "/* ** / * */\n")
    assert stmts(text) == ["(VarDecl x :float 1)", "(VarDecl y :float 2)",
                           "(VarDecl z :float (Add 1 2))", "(VarDecl w :float (Add 1 2))"]


def test_block_comments_do_not_nest() -> None:
    assert stmts("/* outer /* inner */ float x = 1\n") == ["(VarDecl x :float 1)"]


def test_comment_in_a_block_does_not_end_it() -> None:
    text = "repeat\n    f()\n// a comment at column 1\n    g()\nh()\n"
    assert stmts(text)[0] == ("(Repeat _ (Block [(CallStmt (Call f _ [])) "
                              "(CallStmt (Call g _ []))]))")


def test_newlines_inside_brackets_are_ignored() -> None:
    text = ("f(1,\n  2,\n        3)\n"
            "CVector v = [1\n2 3\n4 5 6]\n"
            "JVector j = <1,\n 2>\n"
            "void g(float a,\n       float b)\n    f(a,\nb)\n")
    assert stmts(text) == [
        "(CallStmt (Call f _ [1 2 3]))",
        "(VarDecl v :CVector (CVectorLit [1 2 3 4 5 6]))",
        "(VarDecl j :JVector (JVectorLit [1 2]))",
        "(FuncDecl g :void _ [(Param a :float) (Param b :float)] "
        "(Block [(CallStmt (Call f _ [a b]))]))",
    ]


def test_blank_lines_and_trailing_spaces_do_not_matter() -> None:
    text = "repeat\n\n    f()   \n\n\n    g()\n   \nh()"
    assert len(stmts(text)) == 2


def test_line_endings_crlf_and_cr_and_no_final_newline() -> None:
    unix = stmts("repeat\n    f()\ng()\n")
    assert stmts("repeat\r\n    f()\r\ng()\r\n") == unix
    assert stmts("repeat\r    f()\rg()") == unix


def test_byte_order_mark_is_skipped() -> None:
    assert stmts("\ufefffloat x = 1\n") == ["(VarDecl x :float 1)"]


def test_indentation_may_be_any_number_of_spaces_per_block() -> None:
    text = "repeat\n f()\n repeat\n         g()\nh()\n"
    assert stmts(text)[0] == ("(Repeat _ (Block [(CallStmt (Call f _ [])) "
                              "(Repeat _ (Block [(CallStmt (Call g _ []))]))]))")
