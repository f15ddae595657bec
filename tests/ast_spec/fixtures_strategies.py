"""Hypothesis strategies shared by the framework tests."""

from __future__ import annotations

from hypothesis import strategies as st

_names = st.sampled_from(["Alpha", "Beta", "Gamma", "Delta", "Epsilon", "Zeta"])


@st.composite
def grammars(draw: st.DrawFn) -> str:
    """Valid grammar texts: a set of types, each with components of every kind."""
    names = draw(st.lists(_names, min_size=1, max_size=6, unique=True))
    lines = []
    for i, name in enumerate(names):
        sup = draw(st.sampled_from([None, *names[:i]]))
        comps = []
        for j in range(draw(st.integers(0, 4))):
            ref = draw(st.sampled_from(names))
            form = draw(st.sampled_from(["{r}", "C{i}:{r}", "C{i}:{r}*", "[C{i}:{r}]",
                                         "<T{i}:int>", "/N{i}:{r}/"]))
            comps.append(form.format(r=ref, i=f"{i}x{j}"))
        head = ("abstract " if draw(st.booleans()) else "") + name
        head += f" : {sup}" if sup else ""
        body = (" ::= " + " ".join(comps)) if comps else ""
        lines.append(head + body + ";")
    return "\n".join(lines)
