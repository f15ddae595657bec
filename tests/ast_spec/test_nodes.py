"""Node behaviour, on the checked-in example module: construction and parent links, accessors
and editing, List/Opt, copy, structural equality, pretty printing, deep trees, properties."""

from __future__ import annotations

import gc
import sys
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rdsl.aspects.evaluation import memoised
from rdsl.ast_spec.node import List, Node, Opt, place_over, shift_packed
from rdsl.ast_spec.source import Span
from tests.ast_spec import fixtures_nodes as m

DEEP = 100_000


def sample() -> m.Program:
    """x: int = 3; f(a) { y = a + 1/3 } as `l`; main {}."""
    return m.Program(
        [
            m.VarDecl("x", "int", m.IntLit(3, span=Span("s.x", 1, 10, 1, 11)),
                      span=Span("s.x", 1, 1, 1, 11)),
            m.FuncDecl("f", [m.VarDecl("a", "int", None)],
                       m.Block([m.Assign("y", m.Add(m.VarUse("a"), m.FracLit(Fraction(1, 3))))],
                               m.Label("l"))),
        ],
        m.Block([], None),
        span=Span("s.x", 1, 1, 9, 1),
    )


def check_links(root: Node) -> None:
    """Every child's parent is the node holding it, at its `child_index`."""
    for node in root.walk():
        for i, kid in enumerate(node.children()):
            assert kid.parent is node
            assert kid.child_index == i


# ------------------------------------------------------------------ construction


def test_constructor_sets_parent_links_slots_and_indices() -> None:
    p = sample()
    check_links(p)
    assert p.parent is None and p.child_slot is None and p.root() is p
    decls = p.decl_list
    assert isinstance(decls, List) and decls.child_slot == "Decl" and decls.child_index == 0
    x, f = decls
    assert (x.child_slot, x.child_index, f.child_slot, f.child_index) == ("Decl", 0, "Decl", 1)
    assert isinstance(f, m.FuncDecl)
    assert f.body.child_slot == "Body" and f.body.child_index == 1
    assert p.main.child_slot == "Main" and p.main.child_index == 1
    assign = f.body.stmt_list[0]
    assert isinstance(assign, m.Assign)
    assert assign.value.child_slot == "Value"
    add = assign.value
    assert isinstance(add, m.Add)
    assert (add.left.child_slot, add.right.child_slot) == ("Left", "Right")
    assert add.right.root() is p
    label = f.body.label
    assert label is not None and label.name == "l" and label.child_slot == "Label"
    opt = label.parent
    assert isinstance(opt, Opt) and opt.child_slot == "Label" and opt.parent is f.body


def test_tokens_spans_and_cache_are_plain_slots() -> None:
    p = sample()
    x = p.decl_list[0]
    assert isinstance(x, m.VarDecl)
    assert (x.name, x.type) == ("x", "int")
    assert x.span == Span("s.x", 1, 1, 1, 11)
    assert p.main.span is None
    assert all(memoised(n) == {} for n in p.walk())
    assert not hasattr(x, "__dict__")


def test_children_are_the_parsed_components_with_list_and_opt_nodes() -> None:
    p = sample()
    kids = p.children()
    assert isinstance(kids, tuple) and len(kids) == 2
    assert kids[0] is p.decl_list and kids[1] is p.main
    x = p.decl_list[0]
    assert isinstance(x, m.VarDecl)
    (opt,) = x.children()
    assert isinstance(opt, Opt) and isinstance(opt.value, m.IntLit) and x.init is opt.value
    assert m.IntLit(1).children() == ()


def test_walk_is_preorder() -> None:
    p = sample()
    names = [type(n).__name__ for n in p.walk()]
    assert names == ["Program", "List", "VarDecl", "Opt", "IntLit", "FuncDecl", "List",
                     "VarDecl", "Opt", "Block", "List", "Assign", "Add", "VarUse", "FracLit",
                     "Opt", "Label", "Block", "List", "Opt"]


def test_abstract_classes_cannot_be_instantiated() -> None:
    for cls in (Node, m.Stmt, m.Decl, m.Expr, m.Binary):
        with pytest.raises(TypeError, match="abstract"):
            cls()
    with pytest.raises(TypeError, match="Binary is abstract"):
        m.Binary(m.IntLit(1), m.IntLit(2))
    assert isinstance(List(), Node) and isinstance(Opt(), Node)


def test_wrong_child_types_are_rejected_with_the_component_name() -> None:
    with pytest.raises(TypeError, match="Add: the Right child must be Expr, not Label"):
        m.Add(m.IntLit(1), m.Label("x"))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="the Stmt child must be Stmt, not IntLit"):
        m.Block([m.IntLit(1)], None)  # type: ignore[list-item]
    with pytest.raises(TypeError, match="the Init child must be Expr"):
        m.VarDecl("x", "int", m.Label("l"))  # type: ignore[arg-type]


def test_a_node_cannot_get_a_second_parent() -> None:
    lit = m.IntLit(1)
    m.ExprStmt(lit)
    with pytest.raises(ValueError, match="already has a parent"):
        m.ExprStmt(lit)
    with pytest.raises(ValueError, match="already has a parent"):
        m.Call("f", [lit])
    with pytest.raises(ValueError, match="already has a parent"):
        m.VarDecl("x", "int", lit)
    ok = m.ExprStmt(lit.copy())
    assert ok.expr.tree_equal(lit)


def test_a_parentless_list_is_adopted_as_is() -> None:
    args: List[m.Expr] = List([m.IntLit(1), m.IntLit(2)])
    call = m.Call("f", args)
    assert call.args_list is args and args.parent is call
    assert [a.child_slot for a in args] == ["Args", "Args"]
    with pytest.raises(ValueError, match="already has a parent"):
        m.Call("g", args)


def test_match_statements_see_the_components() -> None:
    match m.Add(m.IntLit(1), m.VarUse("x")):
        case m.Add(m.IntLit(value=1), m.VarUse(id=name)):
            assert name == "x"
        case _:
            pytest.fail("pattern did not match")


# ------------------------------------------------------------------ editing


def test_child_setters_replace_and_detach() -> None:
    assign = m.Assign("y", m.IntLit(1))
    old = assign.value
    new = m.VarUse("z")
    assign.value = new
    assert assign.value is new and new.parent is assign and new.child_slot == "Value"
    assert old.parent is None and old.child_slot is None
    with pytest.raises(TypeError, match="must be Expr"):
        assign.value = m.Label("l")  # type: ignore[assignment]
    with pytest.raises(ValueError, match="already has a parent"):
        assign.value = new


def test_opt_setter_sets_and_clears() -> None:
    decl = m.VarDecl("x", "int", None)
    assert decl.init is None
    three = m.IntLit(3)
    decl.init = three
    assert decl.init is three and three.child_slot == "Init"
    assert three.parent is decl.children()[0]
    decl.init = None
    assert decl.init is None and three.parent is None
    not_an_expr: Any = m.Label("l")
    with pytest.raises(TypeError, match="holds Expr"):
        decl.init = not_an_expr


def test_list_editing_keeps_indices_and_types() -> None:
    block = m.Block([], None)
    stmts = block.stmt_list
    a, b, c = (m.ExprStmt(m.IntLit(i)) for i in range(3))
    stmts.append(a)
    stmts.append(c)
    stmts.insert(1, b)
    assert list(stmts) == [a, b, c] and len(stmts) == 3 and stmts[1] is b
    assert [s.child_index for s in stmts] == [0, 1, 2]
    assert all(s.child_slot == "Stmt" and s.parent is stmts for s in stmts)
    stmts.remove(a)
    assert list(stmts) == [b, c] and [s.child_index for s in stmts] == [0, 1]
    assert a.parent is None
    stmts.extend([m.ExprStmt(m.IntLit(9))])
    check_links(block)
    with pytest.raises(TypeError, match="holds Stmt, not IntLit"):
        stmts.append(m.IntLit(1))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="already has a parent"):
        stmts.append(b)
    with pytest.raises(ValueError, match="not an element"):
        stmts.remove(a)


def test_set_child_and_replace_child() -> None:
    add = m.Add(m.IntLit(1), m.IntLit(2))
    right = add.right
    add.replace_child(right, m.IntLit(5))
    assert isinstance(add.right, m.IntLit) and add.right.value == 5 and right.parent is None
    add.set_child(-2, m.VarUse("v"))
    assert isinstance(add.left, m.VarUse) and add.left.child_index == 0
    with pytest.raises(IndexError):
        add.set_child(2, m.IntLit(0))
    with pytest.raises(ValueError, match="not a child"):
        add.replace_child(right, m.IntLit(0))
    nta_like = m.IntLit(9)  # as the attribute engine attaches an NTA value: parent, no slot
    nta_like.parent, nta_like._index = add, len(add.children())
    with pytest.raises(ValueError, match="not a child"):
        add.replace_child(nta_like, m.IntLit(0))
    with pytest.raises(TypeError, match="must be List"):
        m.Call("f", []).set_child(0, m.IntLit(1))
    fresh: List[m.Expr] = List([m.IntLit(7)])
    call = m.Call("f", [m.IntLit(1)])
    call.set_child(0, fresh)
    assert call.args_list is fresh and fresh[0].child_slot == "Args"


# ------------------------------------------------------------------ whole trees


def test_copy_is_deep_fresh_and_detached() -> None:
    p = sample()
    p.decl_list._cache = {"some": "value"}
    c = p.copy()
    assert c.tree_equal(p) and c is not p
    assert not {id(n) for n in c.walk()} & {id(n) for n in p.walk()}
    assert all(memoised(n) == {} for n in c.walk())
    check_links(c)
    assert [n.span for n in c.walk()] == [n.span for n in p.walk()]
    assign = p.decl_list[1]
    assert isinstance(assign, m.FuncDecl)
    sub = assign.body.copy()
    assert sub.parent is None and sub.child_slot is None and sub.child_index == 0
    assert sub.tree_equal(assign.body)


def test_tree_equal_compares_classes_tokens_and_children_not_spans() -> None:
    a = m.Add(m.IntLit(1, span=Span("a", 1, 1, 1, 2)), m.VarUse("x"))
    b = m.Add(m.IntLit(1, span=Span("b", 7, 7, 7, 8)), m.VarUse("x"))
    assert a.tree_equal(b) and b.tree_equal(a)
    assert not a.tree_equal(m.Mul(m.IntLit(1), m.VarUse("x")))
    assert not a.tree_equal(m.Add(m.IntLit(2), m.VarUse("x")))
    assert not m.Call("f", [m.IntLit(1)]).tree_equal(m.Call("f", []))
    assert not m.Call("f", []).tree_equal(m.Call("g", []))
    assert not a.tree_equal("Add")
    assert a != b and a == a and len({a, b}) == 2  # identity, not structure
    nan = float("nan")
    assert m.FloatLit(nan).tree_equal(m.FloatLit(nan))


def test_pretty_prints_one_node_per_line() -> None:
    assert sample().pretty() == "\n".join([
        "Program",
        "  decl_list: List",
        "    VarDecl name='x' type='int'",
        "      init: Opt",
        "        IntLit value=3",
        "    FuncDecl name='f'",
        "      param_list: List",
        "        VarDecl name='a' type='int'",
        "          init: Opt",
        "      body: Block",
        "        stmt_list: List",
        "          Assign target='y'",
        "            value: Add",
        "              left: VarUse id='a'",
        "              right: FracLit value=Fraction(1, 3)",
        "        label: Opt",
        "          Label name='l'",
        "  main: Block",
        "    stmt_list: List",
        "    label: Opt",
    ])


def test_pretty_with_spans_and_repr() -> None:
    lines = sample().pretty(spans=True).splitlines()
    assert lines[0] == "Program @ s.x:1:1"
    assert lines[2] == "    VarDecl name='x' type='int' @ s.x:1:1"
    assert lines[5] == "    FuncDecl name='f'"
    assert repr(m.IntLit(4, span=Span("r", 2, 3, 2, 4))) == "<IntLit(value=4) @ r:2:3>"
    assert repr(sample()) == "<Program() @ s.x:1:1>"


# ------------------------------------------------------------------ deep trees


def deep_chain(n: int) -> m.Add:
    """`((0 + 0) + 1) + ... + (n-1)`: n nested Add nodes, built bottom-up."""
    e: m.Expr = m.IntLit(0)
    for i in range(n):
        e = m.Add(e, m.IntLit(i))
    assert isinstance(e, m.Add)
    return e


def deep_blocks(n: int) -> m.Block:
    """n Blocks each nested in the previous one's statement List (3n nodes deep)."""
    b = m.Block([], m.Label("bottom"))
    for _ in range(n):
        b = m.Block([b], None)
    return b


def leftmost_leaf(node: Node) -> Node:
    while node.children():
        node = node.children()[0]
    return node


@pytest.fixture(scope="module")
def chain() -> Iterator[m.Add]:
    yield deep_chain(DEEP)
    gc.collect()


def test_deep_chain_builds_walks_and_finds_its_root(chain: m.Add) -> None:
    assert sys.getrecursionlimit() < DEEP
    assert sum(1 for _ in chain.walk()) == 2 * DEEP + 1
    leaf = leftmost_leaf(chain)
    assert isinstance(leaf, m.IntLit) and leaf.root() is chain


def test_deep_chain_copies_and_compares(chain: m.Add) -> None:
    c = chain.copy()
    assert c.tree_equal(chain)
    leaf = leftmost_leaf(c)
    assert isinstance(leaf, m.IntLit)
    leaf.value = -1
    assert not c.tree_equal(chain)
    assert leaf.root() is c


def test_deep_chain_pretty_prints_in_linear_size(chain: m.Add) -> None:
    text = chain.pretty()
    lines = text.splitlines()
    assert len(lines) == 2 * DEEP + 1
    assert lines[0] == "Add"
    assert lines[1] == "  left: Add"
    assert lines[-1] == "  right: IntLit value=99999"
    assert max(len(line) for line in lines) < 120
    assert f"[depth {DEEP}] left: IntLit value=0" in text
    assert repr(chain) == "<Add()>"


def test_deep_list_nesting_round_trips() -> None:
    b = deep_blocks(DEEP // 3)
    c = b.copy()
    assert c.tree_equal(b)
    assert c.pretty() == b.pretty()
    bottom = [n for n in c.walk() if isinstance(n, m.Label)]
    assert len(bottom) == 1 and bottom[0].root() is c
    del b, c, bottom
    gc.collect()


# ------------------------------------------------------------------ properties


def leaves() -> st.SearchStrategy[m.Expr]:
    return st.one_of(
        st.builds(m.IntLit, st.integers()),
        st.builds(m.FloatLit, st.floats()),
        st.builds(m.BoolLit, st.booleans()),
        st.builds(m.FracLit, st.fractions()),
        st.builds(m.VarUse, st.text(max_size=4)),
    )


def extend_exprs(inner: st.SearchStrategy[m.Expr]) -> st.SearchStrategy[m.Expr]:
    names = st.text(alphabet="fgh", min_size=1, max_size=2)
    return st.one_of(
        st.builds(m.Add, inner, inner),
        st.builds(m.Mul, inner, inner),
        st.builds(m.Call, names, st.lists(inner, max_size=3)),
        st.builds(m.CheckedCall, names, st.lists(inner, max_size=3), st.none() | inner),
    )


exprs = st.recursive(leaves(), extend_exprs, max_leaves=25)

stmts = st.recursive(
    st.one_of(st.builds(m.Assign, st.text(max_size=3), exprs), st.builds(m.ExprStmt, exprs)),
    lambda inner: st.builds(m.Block, st.lists(inner, max_size=3),
                            st.none() | st.builds(m.Label, st.text(max_size=3))),
    max_leaves=6,
)

programs = st.builds(
    m.Program,
    st.lists(st.one_of(
        st.builds(m.VarDecl, st.text(max_size=3), st.sampled_from(["int", "str"]),
                  st.none() | exprs),
        st.builds(m.FuncDecl, st.text(max_size=3),
                  st.lists(st.builds(m.VarDecl, st.text(max_size=2), st.just("int"),
                                     st.none()), max_size=2),
                  st.builds(m.Block, st.lists(stmts, max_size=3), st.none())),
    ), max_size=3),
    st.builds(m.Block, st.lists(stmts, max_size=3), st.none()),
)


@settings(max_examples=150, deadline=None)
@given(programs)
def test_copy_is_tree_equal_and_shares_no_node(tree: m.Program) -> None:
    check_links(tree)
    c = tree.copy()
    assert c.tree_equal(tree) and tree.tree_equal(c)
    assert not {id(n) for n in c.walk()} & {id(n) for n in tree.walk()}
    check_links(c)
    assert [type(n) for n in c.walk()] == [type(n) for n in tree.walk()]


@settings(max_examples=150, deadline=None)
@given(programs)
def test_pretty_is_stable(tree: m.Program) -> None:
    text = tree.pretty()
    assert tree.pretty() == text
    assert tree.copy().pretty() == text
    assert len(text.splitlines()) == sum(1 for _ in tree.walk())


@settings(max_examples=100, deadline=None)
@given(programs, st.data())
def test_changing_one_token_breaks_equality(tree: m.Program, data: st.DataObject) -> None:
    c = tree.copy()
    ints = [n for n in c.walk() if isinstance(n, m.IntLit)]
    if not ints:
        c.decl_list.append(m.VarDecl("extra", "int", None))
    else:
        target = data.draw(st.sampled_from(ints))
        target.value += 1
    assert not c.tree_equal(tree)


@given(st.integers(0, 2**33), st.integers(0, 2**33), st.integers(0, 70_000),
       st.integers(0, 2**33))
def test_a_span_reads_back_as_set_in_every_packing(line: int, col: int, lines: int,
                                                   end_col: int) -> None:
    """Spans are packed in a narrow (32-byte) or a wide int, or kept as a `Span` when the
    positions fit neither (node.py): each way, the span reads back as it was set, and so
    does the span `place_over` makes from the start of one node and the end of another."""
    span = Span("p.x", line, col, line + lines, end_col)
    node = m.IntLit(1, span=span)
    assert node.span == span
    other = m.IntLit(2, span=Span("p.x", line + lines, end_col, line + lines + 1, 3))
    joined = m.IntLit(3)
    place_over(joined, node, other)
    assert joined.span == Span("p.x", line, col, line + lines + 1, 3)


@given(st.integers(1, 2**21), st.integers(0, 5000), st.integers(0, 70_000),
       st.integers(0, 5000), st.integers(-2**21, 2**21))
def test_a_shifted_span_moves_by_whole_lines_in_either_packing(
        line: int, col: int, lines: int, end_col: int, delta: int) -> None:
    """`shift_packed` (the editor server's splice) moves both lines of a packed span by
    `delta` and keeps the columns, whether the span or its result is narrow or wide."""
    node = m.IntLit(1, span=Span("p.x", line, col, line + lines, end_col))
    packed = node._span
    assume(line + delta >= 0)
    assert isinstance(packed, int)
    shifted = shift_packed(packed, delta)
    assert shifted is not None
    node._span = shifted
    assert node.span == Span("p.x", line + delta, col, line + lines + delta, end_col)
