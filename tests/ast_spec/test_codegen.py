"""The node-class generator: generated modules (imported from tmp_path), their class
attributes and signatures, determinism, the up-to-date check, and the command line."""

from __future__ import annotations

import ast
import inspect
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest
from hypothesis import given, settings

from rdsl.ast_spec.codegen import check_generated, generate_source, main
from rdsl.ast_spec.grammar import GrammarError, parse_grammar
from rdsl.ast_spec.node import ChildSpec, List, Node, Opt, TokenSpec
from rdsl.ast_spec.source import Span
from tests.ast_spec.fixtures_strategies import grammars
from tests.framework.fixtures_loader import generate_and_import

HERE = Path(__file__).parent

GRAMMAR = '''\
/* Test grammar: "quotes" \\ and """triples""" survive in docstrings. */

// A whole program.
Root ::= Item* [Tail:Item] Main:Item /Extra:Item/;

// Items: the abstract base.
abstract Item;
// A concrete item that others extend.
Leaf : Item ::= <Name> <Count:int> <Weight:float> <On:bool> <Ratio:fractions.Fraction>;
Twig : Leaf ::= Args:Item* /Many:Item*/ /[Maybe:Item]/;
abstract Frozen : Leaf;
Keyworded : Item ::= <Class> <Return:int> Lambda:Item;
''' + (
    # one grammar line longer than 100 columns, with long names
    "Longish : Item ::= AVeryLongComponentNameNumberOne:Item "
    "AVeryLongComponentNameNumberTwo:Item* [AVeryLongComponentNameNumberThree:Item];\n"
)


@pytest.fixture(scope="module")
def gen(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("gen"), "gen_nodes")


def leaf(gen: ModuleType, name: str = "a") -> Node:
    from fractions import Fraction

    node: Node = gen.Leaf(name, 1, 2.5, True, Fraction(1, 2))
    return node


# ------------------------------------------------------------------ module contents


def test_module_has_grammar_and_every_class(gen: ModuleType) -> None:
    assert gen.GRAMMAR == parse_grammar(GRAMMAR, "gen_nodes.ast")
    assert list(gen.NODE_CLASSES) == ["Root", "Item", "Leaf", "Twig", "Frozen", "Keyworded",
                                      "Longish"]
    for name, cls in gen.NODE_CLASSES.items():
        assert cls.__name__ == name and issubclass(cls, Node)
    doc = gen.__doc__ or ""
    assert doc.startswith('Test grammar: "quotes" \\ and """triples""" survive')
    assert "Generated from gen_nodes.ast" in doc


def test_class_attributes_describe_the_components(gen: ModuleType) -> None:
    assert gen.Root.__ast_children__ == (
        ChildSpec("Item", "item_list", "Item", "list", "list"),
        ChildSpec("Tail", "tail", "Item", "opt", "opt"),
        ChildSpec("Main", "main", "Item", "one", "one"),
        ChildSpec("Extra", "extra", "Item", "nta", "one"),
    )
    assert gen.Root.__ast_tokens__ == ()
    assert gen.Leaf.__ast_tokens__ == (
        TokenSpec("Name", "name", "str"),
        TokenSpec("Count", "count", "int"),
        TokenSpec("Weight", "weight", "float"),
        TokenSpec("On", "on", "bool"),
        TokenSpec("Ratio", "ratio", "fractions.Fraction"),
    )
    assert gen.Twig.__ast_tokens__ == gen.Leaf.__ast_tokens__
    assert gen.Twig.__ast_children__ == (
        ChildSpec("Args", "args_list", "Item", "list", "list"),
        ChildSpec("Many", "many", "Item", "nta", "list"),
        ChildSpec("Maybe", "maybe", "Item", "nta", "opt"),
    )
    assert [(c.__ast_abstract__, c.__ast_super__) for c in gen.NODE_CLASSES.values()] == [
        (False, None), (True, None), (False, "Item"), (False, "Leaf"), (True, "Leaf"),
        (False, "Item"), (False, "Item")]
    assert issubclass(gen.Twig, gen.Leaf) and issubclass(gen.Frozen, gen.Leaf)


def test_constructor_signatures_are_typed(gen: ModuleType) -> None:
    def params(cls: type) -> list[tuple[str, str]]:
        sig = inspect.signature(cls)
        return [(p.name, str(p.annotation)) for p in sig.parameters.values()]

    assert params(gen.Root) == [("item_list", "Iterable[Item]"), ("tail", "Item | None"),
                                ("main", "Item"), ("span", "Span | None")]
    assert params(gen.Twig) == [("name", "str"), ("count", "int"), ("weight", "float"),
                                ("on", "bool"), ("ratio", "fractions.Fraction"),
                                ("args_list", "Iterable[Item]"), ("span", "Span | None")]
    assert params(gen.Keyworded) == [("class_", "str"), ("return_", "int"),
                                     ("lambda_", "Item"), ("span", "Span | None")]
    span = inspect.signature(gen.Root).parameters["span"]
    assert span.kind is inspect.Parameter.KEYWORD_ONLY and span.default is None
    assert gen.Root.__match_args__ == ("item_list", "tail", "main")
    assert inspect.get_annotations(gen.Root.main.fget)["return"] == "Item"
    assert inspect.get_annotations(gen.Root.item_list.fget)["return"] == "List[Item]"
    assert inspect.get_annotations(gen.Root.tail.fget)["return"] == "Item | None"


def test_generated_classes_build_typed_trees(gen: ModuleType) -> None:
    a, b, main_item = leaf(gen, "a"), leaf(gen, "b"), leaf(gen, "main")
    tail = gen.Twig("t", 0, 0.0, False, 0, [a])
    root = gen.Root([b], tail, main_item, span=Span("x", 1, 1, 2, 1))
    assert root.span == Span("x", 1, 1, 2, 1)
    assert isinstance(root.item_list, List) and list(root.item_list) == [b]
    assert root.tail is tail and root.main is main_item
    assert isinstance(root.children()[1], Opt) and len(root.children()) == 3
    assert tail.args_list[0] is a and a.root() is root
    assert (a.name, a.count, a.weight, a.on) == ("a", 1, 2.5, True)
    assert (tail.child_slot, a.child_slot, main_item.child_slot) == ("Tail", "Args", "Main")
    assert not hasattr(root, "extra")  # NTAs are installed by the attribute engine
    kw = gen.Keyworded("c", 3, leaf(gen))
    assert (kw.class_, kw.return_, kw.lambda_.name) == ("c", 3, "a")
    copied = root.copy()
    assert copied.tree_equal(root)
    assert "  tail: Opt\n    Twig name='t' count=0" in root.pretty()


def test_abstract_types_raise_even_below_a_concrete_supertype(gen: ModuleType) -> None:
    with pytest.raises(TypeError, match="Item is abstract"):
        gen.Item()
    with pytest.raises(TypeError, match="Frozen is abstract"):
        gen.Frozen("n", 1, 1.0, True, 1)


def test_class_docstrings_hold_the_comment_and_the_production(gen: ModuleType) -> None:
    assert gen.Leaf.__doc__.splitlines()[0] == "A concrete item that others extend."
    assert "`Twig : Leaf ::= Args:Item* /Many:Item*/ /[Maybe:Item]/;`" in gen.Twig.__doc__
    assert gen.Root.__doc__.startswith("A whole program.")
    assert gen.Keyworded.__doc__ == "`Keyworded : Item ::= <Class:str> <Return:int> Lambda:Item;`"


# ------------------------------------------------------------------ source properties


def test_source_is_deterministic_and_fits_in_100_columns() -> None:
    grammar = parse_grammar(GRAMMAR, "somewhere/else/gen_nodes.ast")
    first = generate_source(grammar)
    assert first == generate_source(parse_grammar(GRAMMAR, "gen_nodes.ast"))
    assert all(len(line) <= 100 for line in first.splitlines())
    compile(first, "gen_nodes.py", "exec")


def test_module_doc_argument_replaces_the_grammar_comment(tmp_path: Path) -> None:
    mod = generate_and_import("A ::= <X>;", tmp_path, "doc_nodes", module_doc="Custom doc.")
    assert (mod.__doc__ or "").startswith("Custom doc.\n\nGenerated from doc_nodes.ast")
    plain = generate_and_import("A ::= <X>;", tmp_path, "plain_nodes")
    assert (plain.__doc__ or "").startswith("AST node classes for the grammar plain_nodes.ast.")


def test_unimportable_token_types_are_grammar_errors_with_position() -> None:
    grammar = parse_grammar("A ::= <T:int>\n  <U:no_such_module_xyz.Thing> <V:fractions.Nope>;",
                            "bad.ast")
    with pytest.raises(GrammarError) as info:
        generate_source(grammar)
    diags = info.value.diagnostics
    assert [(d.code, d.span.line, d.span.col) for d in diags] == [
        ("grammar-token-type", 2, 3), ("grammar-token-type", 2, 32)]
    assert "cannot import module 'no_such_module_xyz'" in diags[0].message
    assert "has no attribute 'Nope'" in diags[1].message


def test_checked_in_example_is_up_to_date() -> None:
    assert check_generated(HERE / "fixtures_nodes.ast", HERE / "fixtures_nodes.py")


def test_check_generated_detects_stale_and_missing_files(tmp_path: Path) -> None:
    ast = tmp_path / "g.ast"
    ast.write_text("A ::= <X>;\n", encoding="utf-8")
    out = tmp_path / "g.py"
    assert not check_generated(ast, out)
    assert main([str(ast), "-o", str(out)]) == 0
    assert check_generated(ast, out)
    ast.write_text("A ::= <X> <Y:int>;\n", encoding="utf-8")
    assert not check_generated(ast, out)


# ------------------------------------------------------------------ command line


def test_cli_writes_checks_and_reports(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ast = tmp_path / "c.ast"
    ast.write_text("A ::= B;\nB;\n", encoding="utf-8")
    out = tmp_path / "c.py"
    assert main([str(ast), "-o", str(out), "--check"]) == 1
    assert "out of date" in capsys.readouterr().err
    assert main([str(ast), "-o", str(out)]) == 0
    assert main([str(ast), "-o", str(out), "--check"]) == 0
    assert out.read_text(encoding="utf-8") == generate_source(
        parse_grammar(ast.read_text(encoding="utf-8"), "c.ast"))

    ast.write_text("A ::= B;\nC ::= [D;\n", encoding="utf-8")
    assert main([str(ast), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"{ast}:1:7: error: unknown type 'B'" in err
    assert f"{ast}:2:9: error: expected ']'" in err
    assert "Traceback" not in err

    assert main([str(tmp_path / "missing.ast"), "-o", str(out)]) == 1
    assert "cannot read" in capsys.readouterr().err


def test_python_dash_m_entry_point(tmp_path: Path) -> None:
    ast = tmp_path / "m.ast"
    ast.write_text("Only ::= <Name>;\n", encoding="utf-8")
    out = tmp_path / "m.py"
    done = subprocess.run(
        [sys.executable, "-m", "rdsl.ast_spec.codegen", str(ast), "-o", str(out)],
        capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert "class Only(Node):" in out.read_text(encoding="utf-8")
    bad = subprocess.run(
        [sys.executable, "-m", "rdsl.ast_spec.codegen", str(tmp_path / "nope.ast"), "-o",
         str(out)], capture_output=True, text=True, check=False)
    assert bad.returncode == 1 and "Traceback" not in bad.stderr


@pytest.mark.parametrize("text", ["", "abstract A;", "A;", "A ::= <T:fractions.Fraction>;",
                                  "A ::= B*; B;", "A ::= [A];", GRAMMAR])
def test_every_import_of_a_generated_module_is_used(text: str) -> None:
    tree = ast.parse(generate_source(parse_grammar(text, "u.ast")))
    imported = {alias.asname or alias.name.split(".")[0]
                for node in ast.walk(tree) if isinstance(node, ast.Import | ast.ImportFrom)
                for alias in node.names} - {"annotations"}
    used = {node.id for node in ast.walk(tree) if isinstance(node, ast.Name)}
    assert imported and imported <= used


@settings(max_examples=40, deadline=None)
@given(grammars())
def test_generated_modules_match_their_grammar(text: str) -> None:
    try:
        grammar = parse_grammar(text, "p.ast")
    except GrammarError:
        return
    namespace: dict[str, object] = {"__name__": "p_nodes"}
    exec(compile(generate_source(grammar), "p_nodes.py", "exec"), namespace)
    classes = namespace["NODE_CLASSES"]
    assert isinstance(classes, dict) and list(classes) == [t.name for t in grammar.types]
    for t in grammar.types:
        cls = classes[t.name]
        comps = grammar.all_components(t.name)
        assert [c.accessor for c in cls.__ast_children__] == [
            c.accessor for c in comps if c.kind != "token"]
        assert [c.accessor for c in cls.__ast_tokens__] == [
            c.accessor for c in comps if c.kind == "token"]
        assert cls.__ast_abstract__ is t.abstract and cls.__ast_super__ == t.super_name
        if not t.abstract:
            params = list(inspect.signature(cls).parameters)
            assert params == [c.accessor for c in comps if c.kind != "nta"] + ["span"]
