"""Source spans: every node has one, in the right file, nested in its parent's, and covering
exactly the text of the construct."""

from __future__ import annotations

import pytest

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.source import Span
from tests.syntax.sexpr import parse_ok
from tests.syntax.test_parse_examples import LANGUAGE_MD_EXAMPLE, VALID_EXAMPLES
from tests.syntax.test_parse_fuzz import PART_B_PROGRAM


def text_at(text: str, span: Span) -> str:
    """The source text a span covers (lines and columns from 1, end exclusive)."""
    lines = text.splitlines(keepends=True)
    if span.line == span.end_line:
        return lines[span.line - 1][span.col - 1:span.end_col - 1]
    first = lines[span.line - 1][span.col - 1:]
    middle = "".join(lines[span.line:span.end_line - 1])
    last = lines[span.end_line - 1][:span.end_col - 1]
    return first + middle + last


def start(span: Span) -> tuple[int, int]:
    return (span.line, span.col)


def end(span: Span) -> tuple[int, int]:
    return (span.end_line, span.end_col)


ALL_EXAMPLES = {"docs/language.md": LANGUAGE_MD_EXAMPLE, **VALID_EXAMPLES,
                "Part B": PART_B_PROGRAM}


@pytest.mark.parametrize("name", sorted(ALL_EXAMPLES))
def test_every_node_has_a_span_nested_in_its_parents(name: str) -> None:
    program = parse_ok(ALL_EXAMPLES[name], "ex.rdsl")
    for node in program.walk():
        assert node.span is not None, node
        assert node.span.file == "ex.rdsl"
        assert start(node.span) <= end(node.span)
        if node.parent is not None:
            assert node.parent.span is not None
            assert start(node.parent.span) <= start(node.span), node
            assert end(node.span) <= end(node.parent.span), node


@pytest.mark.parametrize("name", sorted(ALL_EXAMPLES))
def test_name_nodes_cover_exactly_their_name(name: str) -> None:
    text = ALL_EXAMPLES[name]
    program = parse_ok(text, "ex.rdsl")
    names = [n for n in program.walk() if isinstance(n, (ast.VarUse, ast.CompUse, ast.TypeUse))]
    assert names
    for node in names:
        assert node.span is not None
        if isinstance(node, ast.JVectorTypeUse):  # `JVector<C>`; `of` covers C
            assert text_at(text, node.span).replace(" ", "") == f"JVector<{node.of.name}>"
        else:
            assert text_at(text, node.span) == node.name


@pytest.mark.parametrize("name", sorted(ALL_EXAMPLES))
def test_statements_cover_their_text_without_the_line_break(name: str) -> None:
    text = ALL_EXAMPLES[name]
    program = parse_ok(text, "ex.rdsl")
    for stmt in program.walk():
        if isinstance(stmt, (ast.VarDecl, ast.Assign, ast.CallStmt, ast.Sync, ast.IsStmt,
                             ast.Return, ast.SyncAll, ast.AbstractComp, ast.AbstractFunc)):
            assert stmt.span is not None
            covered = text_at(text, stmt.span)
            assert "\n" not in covered and covered == covered.strip()
            assert stmt.span.line == stmt.span.end_line


def test_spans_of_a_call_statement() -> None:
    text = "left_arm.moveTo(at + [0 0 1 0 0 0])\n"
    call_stmt = parse_ok(text).stmt_list[0]
    assert isinstance(call_stmt, ast.CallStmt)
    call = call_stmt.call
    assert call.span == Span("test.rdsl", 1, 1, 1, 36)
    assert call.receiver is not None
    assert call.receiver.span == Span("test.rdsl", 1, 1, 1, 9)
    arg = call.arg_list[0]
    assert isinstance(arg, ast.Add)
    assert text_at(text, arg.span or Span("", 0, 0, 0, 0)) == "at + [0 0 1 0 0 0]"
    assert call.arg_list.span == arg.span


def test_number_literal_span_includes_the_unit() -> None:
    text = "float a = 90 deg + 25mm\n"
    decl = parse_ok(text).stmt_list[0]
    assert isinstance(decl, ast.VarDecl) and isinstance(decl.init, ast.Add)
    left, right = decl.init.left, decl.init.right
    assert left.span is not None and right.span is not None
    assert text_at(text, left.span) == "90 deg"
    assert text_at(text, right.span) == "25mm"


def test_parenthesised_expression_span_includes_the_parentheses() -> None:
    text = "float a = -(1 + 2)\n"
    decl = parse_ok(text).stmt_list[0]
    assert isinstance(decl, ast.VarDecl) and isinstance(decl.init, ast.Neg)
    assert decl.init.span is not None and decl.init.operand.span is not None
    assert text_at(text, decl.init.span) == "-(1 + 2)"
    assert text_at(text, decl.init.operand.span) == "(1 + 2)"


def test_function_and_block_spans() -> None:
    text = "void Arm.f(CVector p)\n    Arm.moveTo(p)\n    g()\nh()\n"
    decl = parse_ok(text).stmt_list[0]
    assert isinstance(decl, ast.FuncDecl)
    assert decl.span == Span("test.rdsl", 1, 1, 3, 8)
    assert decl.body.span == Span("test.rdsl", 2, 5, 3, 8)
    assert decl.param_list.span == Span("test.rdsl", 1, 12, 1, 21)


def test_empty_lists_and_options_are_points_where_they_would_be() -> None:
    text = "f()\nfloat x\nrepeat\n    g()\n"
    call_stmt, decl, repeat = parse_ok(text).stmt_list
    assert isinstance(call_stmt, ast.CallStmt)
    assert call_stmt.call.arg_list.span == Span("test.rdsl", 1, 3, 1, 3)
    receiver_opt = call_stmt.call.children()[0]
    assert isinstance(receiver_opt, Opt) and receiver_opt.span == Span("test.rdsl", 1, 1, 1, 1)
    init_opt = decl.children()[1]
    assert isinstance(init_opt, Opt) and init_opt.span == Span("test.rdsl", 2, 8, 2, 8)
    count_opt = repeat.children()[0]
    assert isinstance(count_opt, Opt) and count_opt.span == Span("test.rdsl", 3, 7, 3, 7)


def test_program_spans_the_whole_file() -> None:
    program = parse_ok("// head\nf()\n\n// tail")
    assert program.span == Span("test.rdsl", 1, 1, 4, 8)
    assert parse_ok("").span == Span("test.rdsl", 1, 1, 1, 1)


def test_spans_after_multi_line_comments_and_crlf() -> None:
    text = "/* one\n two */\r\nf(x)\r\n"
    call_stmt = parse_ok(text).stmt_list[0]
    assert call_stmt.span == Span("test.rdsl", 3, 1, 3, 5)


def test_lists_and_options_have_spans_too() -> None:
    program = parse_ok("void A.f(float x)\n    g(x, 1)\n")
    kinds = {type(n) for n in program.walk() if n.span is not None}
    assert {List, Opt} <= kinds
    assert all(isinstance(n, Node) and n.span is not None for n in program.walk())
