"""The `.ast` reader: every syntax form, the data model, and every error with its position."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.ast_spec.grammar import (
    Component,
    Grammar,
    GrammarError,
    parse_grammar,
    snake_case,
)
from rdsl.ast_spec.source import Diagnostic, Span
from tests.ast_spec.fixtures_strategies import grammars

FULL = """\
// The heading comment is the grammar's doc.
// Second line.
abstract Stmt;
Block : Stmt ::= Stmt* [Label] <Name> <Depth:int> <Ratio:fractions.Fraction> /Scope:Env/;
Label;
Env ::= ;
Call ::= Callee:Expr Args:Expr* [Recv:Expr] <ReturnType:str> /Decl:Label*/ /[Alt:Label]/
         /Label/;
/* a
   block comment */ abstract Expr;
IntLit : Expr ::= <Value:int>;  // trailing comment
"""


def errors_of(text: str, filename: str = "g.ast") -> list[Diagnostic]:
    with pytest.raises(GrammarError) as info:
        parse_grammar(text, filename)
    return info.value.diagnostics


def where(d: Diagnostic) -> tuple[int, int]:
    return (d.span.line, d.span.col)


# ------------------------------------------------------------------ syntax forms


def test_every_syntax_form_reads_into_the_data_model() -> None:
    g = parse_grammar(FULL, "full.ast")
    assert [t.name for t in g.types] == ["Stmt", "Block", "Label", "Env", "Call", "Expr",
                                         "IntLit"]
    stmt, block = g.type("Stmt"), g.type("Block")
    assert stmt.abstract and stmt.super_name is None and stmt.components == ()
    assert not block.abstract and block.super_name == "Stmt"
    assert [(c.kind, c.name, c.type_name, c.shape) for c in block.components] == [
        ("list", "Stmt", "Stmt", "list"),
        ("opt", "Label", "Label", "opt"),
        ("token", "Name", "str", "one"),
        ("token", "Depth", "int", "one"),
        ("token", "Ratio", "fractions.Fraction", "one"),
        ("nta", "Scope", "Env", "one"),
    ]
    call = g.type("Call")
    assert [(c.kind, c.name, c.type_name, c.shape) for c in call.components] == [
        ("one", "Callee", "Expr", "one"),
        ("list", "Args", "Expr", "list"),
        ("opt", "Recv", "Expr", "opt"),
        ("token", "ReturnType", "str", "one"),
        ("nta", "Decl", "Label", "list"),
        ("nta", "Alt", "Label", "opt"),
        ("nta", "Label", "Label", "one"),
    ]
    assert g.type("Label").components == () and g.type("Env").components == ()
    assert g.type("Expr").abstract
    assert g.doc == "The heading comment is the grammar's doc.\nSecond line."
    assert g.filename == "full.ast" and g.text == FULL


def test_component_spans_point_at_the_source() -> None:
    g = parse_grammar("A ::= B  Name:B*\n  [C:B] <T:int>;\nB;\n", "s.ast")
    spans = [c.span for c in g.type("A").components]
    assert spans == [
        Span("s.ast", 1, 7, 1, 8),
        Span("s.ast", 1, 10, 1, 17),
        Span("s.ast", 2, 3, 2, 8),
        Span("s.ast", 2, 9, 2, 16),
    ]
    assert g.type("B").span == Span("s.ast", 3, 1, 3, 2)


def test_accessor_names_follow_the_contract() -> None:
    g = parse_grammar(
        "A ::= ReturnType:B <ID> Stmt:B* Args:B* [Opt1:B] <Class> HTTPServer:B;\nB;", "a.ast")
    assert [c.accessor for c in g.type("A").components] == [
        "return_type", "id", "stmt_list", "args_list", "opt1", "class_", "http_server"]
    assert snake_case("IntLit") == "int_lit"
    assert snake_case("x") == "x"
    assert snake_case("Return") == "return_"


def test_inheritance_queries() -> None:
    g = parse_grammar(
        "abstract A ::= X:L; abstract B : A ::= <T>; C : B ::= Y:L*; D : A; L; E : C;", "h.ast")
    assert g.supertypes("C") == ("B", "A")
    assert g.subtypes("A") == ("B", "C", "D", "E")
    assert [c.name for c in g.all_components("C")] == ["X", "T", "Y"]
    assert [c.name for c in g.all_components("E")] == ["X", "T", "Y"]
    assert not g.has_type("Z") and g.has_type("L")


def test_supertype_order_puts_supertypes_first() -> None:
    g = parse_grammar("C : B; B : A; abstract A; D;", "o.ast")
    order = [t.name for t in g.supertype_order()]
    assert order == ["A", "B", "C", "D"]


def test_an_abstract_type_nobody_extends_is_fine() -> None:
    g = parse_grammar("abstract Lonely; abstract WithKids ::= Lonely*;", "f.ast")
    assert g.type("Lonely").abstract


def test_abstract_is_also_a_usable_type_name() -> None:
    # `abstract` is a keyword only in front of a type name.
    g = parse_grammar("Abstract ::= <abstract>;", "k.ast")
    assert g.type("Abstract").components[0].accessor == "abstract"


def test_empty_and_comment_only_grammars() -> None:
    assert parse_grammar("", "e.ast").types == ()
    g = parse_grammar("/* only\n a comment */\n// and another\n", "e.ast")
    assert g.types == () and g.doc == "only\na comment\nand another"


def test_render_reads_back_to_the_same_types() -> None:
    g = parse_grammar(FULL, "full.ast")
    rendered = "\n".join(t.render() for t in g.types)
    again = parse_grammar(rendered, "full.ast")
    strip = [(t.name, t.abstract, t.super_name,
              [(c.kind, c.name, c.type_name, c.shape) for c in t.components])
             for t in again.types]
    assert strip == [(t.name, t.abstract, t.super_name,
                      [(c.kind, c.name, c.type_name, c.shape) for c in t.components])
                     for t in g.types]


# ------------------------------------------------------------------ errors


@pytest.mark.parametrize(
    ("text", "line", "col", "fragment"),
    [
        ("A ::= B @ C;\nB; C;", 1, 9, "unexpected character '@'"),
        ("A;\n/* never closed\n", 2, 1, "unterminated /* comment"),
        ("A ::= <T>\n", 1, 10, "missing ';' at the end of the declaration of A"),
        ("A ::= B:;\nB;", 1, 9, "expected a type name after ':'"),
        ("A : ;", 1, 5, "expected a supertype name"),
        ("A ::= [B;\nB;", 1, 9, "expected ']'"),
        ("A ::= <T:int;", 1, 13, "expected '>'"),
        ("A ::= <>;", 1, 8, "expected a token name"),
        ("A ::= <T:fractions.>;", 1, 20, "expected a name after '.'"),
        ("A ::= /N:B;\nB;", 1, 11, "expected '/' closing"),
        ("A ::= * ;", 1, 7, "expected a component or ';'"),
        ("A B;", 1, 3, "expected ';' or '::='"),
        ("::= A;", 1, 1, "expected a type name"),
        ("A", 1, 2, "missing ';' at the end of the declaration of A (line 1), at the end"),
    ],
)
def test_syntax_errors_have_line_and_column(text: str, line: int, col: int,
                                            fragment: str) -> None:
    diags = errors_of(text)
    assert fragment in diags[0].message
    assert where(diags[0]) == (line, col)
    assert diags[0].span.file == "g.ast"
    assert all(d.code == "grammar-syntax" for d in diags)


def test_every_syntax_error_is_reported_after_recovery() -> None:
    diags = errors_of("A ::= @;\nB ::= [C;\nC;\nD ::= <;\n")
    assert [where(d) for d in diags] == [(1, 7), (2, 9), (4, 8)]


@pytest.mark.parametrize(
    ("text", "code", "line", "col", "fragment"),
    [
        ("A ::= Missing;", "grammar-unknown-type", 1, 7, "unknown type 'Missing'"),
        ("A ::= X:Missing*;", "grammar-unknown-type", 1, 7, "unknown type 'Missing'"),
        ("A : Missing;", "grammar-unknown-type", 1, 5, "unknown supertype 'Missing'"),
        ("A;\nB;\n  A ::= B;", "grammar-duplicate-type", 3, 3, "'A' is declared twice"),
        ("A ::= B B;\nB;", "grammar-duplicate-component", 1, 9, "'B'"),
        ("A ::= X:B <X>;\nB;", "grammar-duplicate-component", 1, 11, "'X'"),
        ("A ::= Foo:B <foo>;\nB;", "grammar-duplicate-component", 1, 13, "accessor 'foo'"),
        ("abstract A ::= <T>;\nB : A ::= T:A;", "grammar-duplicate-component", 2, 11, "'T'"),
        ("A : A;", "grammar-inheritance-cycle", 1, 1, "A : A"),
        ("B : C;\nA : B;\nC : A;", "grammar-inheritance-cycle", 1, 1, "B : C : A : B"),
        ("List ::= <T>;", "grammar-reserved-name", 1, 1, "'List' is reserved"),
        ("A ::= <Parent>;", "grammar-reserved-name", 1, 7, "accessor 'parent'"),
        ("A ::= Span:A;", "grammar-reserved-name", 1, 7, "accessor 'span'"),
        ("A ::= <ChildSlot>;", "grammar-reserved-name", 1, 7, "accessor 'child_slot'"),
        ("lower ::= <T>;", "grammar-type-name", 1, 1, "upper-case"),
        ("A ::= <T:Foo>;", "grammar-token-type", 1, 7, "'Foo'"),
        ("A ::= <T:list>;", "grammar-token-type", 1, 7, "'list'"),
        ("A ::= _X:A;", "grammar-component-name", 1, 7, "must start with a letter"),
    ],
)
def test_semantic_errors_have_code_line_and_column(text: str, code: str, line: int, col: int,
                                                   fragment: str) -> None:
    diags = errors_of(text)
    assert [d.code for d in diags] == [code]
    assert where(diags[0]) == (line, col)
    assert fragment in diags[0].message


def test_duplicate_type_notes_the_first_declaration() -> None:
    (d,) = errors_of("A;\nB;\nA;")
    assert d.notes == ("first declared at 1:1",)


def test_a_cycle_is_reported_once_and_types_below_it_are_not() -> None:
    diags = errors_of("A : B;\nB : A;\nC : A ::= <T>;\nD ::= <T>;")
    assert [(d.code, where(d)) for d in diags] == [("grammar-inheritance-cycle", (1, 1))]


def test_all_errors_are_reported_together_in_order() -> None:
    diags = errors_of("A ::= Nope;\nA;\nB ::= C C;\nC : C;\nD ::= @;\n", "many.ast")
    assert [(d.code, where(d)) for d in diags] == [
        ("grammar-unknown-type", (1, 7)),
        ("grammar-duplicate-type", (2, 1)),
        ("grammar-duplicate-component", (3, 9)),
        ("grammar-inheritance-cycle", (4, 1)),
        ("grammar-syntax", (5, 7)),
    ]
    assert all(d.span.file == "many.ast" for d in diags)


def test_grammar_error_message_names_the_first_problem() -> None:
    with pytest.raises(GrammarError) as info:
        parse_grammar("A ::= X;\nB ::= Y;", "m.ast")
    assert str(info.value) == "m.ast:1:7: unknown type 'X' in component 'X' of 'A' (and 1 more)"


# ------------------------------------------------------------------ properties

@given(grammars())
def test_valid_grammars_read_and_render_stably(text: str) -> None:
    try:
        g = parse_grammar(text, "p.ast")
    except GrammarError as e:
        # Only a bare component of the same type twice can clash in this generator.
        assert {d.code for d in e.diagnostics} == {"grammar-duplicate-component"}
        return
    assert isinstance(g, Grammar)
    rendered = "\n".join(t.render() for t in g.types)
    again = parse_grammar(rendered, "p.ast")
    assert [t.render() for t in again.types] == [t.render() for t in g.types]
    for t in g.types:
        comps = g.all_components(t.name)
        assert len({c.accessor for c in comps}) == len(comps)
        assert all(isinstance(c, Component) for c in comps)


_fuzz_alphabet = st.sampled_from(list("AB:;*[]<>/.x \n") + ["::=", "abstract ", "//", "/*",
                                                           "*/", "int", "@"])


@settings(max_examples=300, deadline=None)
@given(st.lists(_fuzz_alphabet, max_size=40).map("".join))
def test_any_text_gives_a_grammar_or_positioned_diagnostics(text: str) -> None:
    try:
        parse_grammar(text, "fuzz.ast")
    except GrammarError as e:
        assert e.diagnostics
        lines = text.split("\n")
        for d in e.diagnostics:
            assert d.span.file == "fuzz.ast"
            assert 1 <= d.span.line <= len(lines)
            assert 1 <= d.span.col <= len(lines[d.span.line - 1]) + 1


@pytest.mark.parametrize(
    ("text", "line", "col"),
    [
        ("A ::= <X>\nB ::= <Y>;\n", 1, 10),
        ("abstract A\nB : A ::= <Y>;\n", 1, 11),
        ("A ::= C\nabstract C;\n", 1, 8),
        ("A ::= C\nC : B ::= <Z>;\nB;\n", 1, 8),
    ],
)
def test_a_missing_semicolon_is_reported_as_such_once(text: str, line: int, col: int) -> None:
    """Issue 10: a `;` forgotten at the end of a line is one diagnostic that says so, at the
    end of that line (it used to be 'expected a component or ';', found '::='' on the next
    one); the declarations after it are still read and checked."""
    with pytest.raises(GrammarError) as caught:
        parse_grammar(text, "x.ast")
    diags = caught.value.diagnostics
    assert len(diags) == 1
    assert diags[0].message.startswith("missing ';' at the end of the declaration of A (line 1)")
    assert (diags[0].span.line, diags[0].span.col) == (line, col)


def test_a_component_on_the_next_line_is_no_missing_semicolon() -> None:
    """A production may go on over several lines: `Y:Z;` on the next line is a component."""
    grammar = parse_grammar("A ::= X\n  Y:Z;\nX; Z;", "x.ast")
    assert [c.name for c in grammar.types[0].components] == ["X", "Y"]
