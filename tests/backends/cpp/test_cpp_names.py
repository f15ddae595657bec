"""Mangled names and literals: always valid, never reserved C++ identifiers, and injective."""

from __future__ import annotations

import keyword
import math
import re
import struct

from hypothesis import given
from hypothesis import strategies as st

from rdsl.backends.cpp.literals import comment_text, cpp_double, cpp_string
from rdsl.backends.cpp.names import mangle, unique_names

CPP_KEYWORDS = set("""alignas alignof and and_eq asm auto bitand bitor bool break case catch char
char16_t char32_t class compl const constexpr const_cast continue decltype default delete do
double dynamic_cast else enum explicit export extern false float for friend goto if inline int
long mutable namespace new noexcept not not_eq nullptr operator or or_eq private protected public
register reinterpret_cast return short signed sizeof static static_assert static_cast struct
switch template this thread_local throw true try typedef typeid typename union unsigned using
virtual void volatile wchar_t while xor xor_eq main std rdsl_rt""".split())
IDENTIFIERS = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,12}", fullmatch=True)
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def valid_unreserved(name: str) -> bool:
    return bool(IDENTIFIER.fullmatch(name)) and "__" not in name and not name.startswith("_") \
        and name not in CPP_KEYWORDS and not keyword.iskeyword(name)


@given(IDENTIFIERS)
def test_a_mangled_name_is_a_valid_unreserved_identifier(name: str) -> None:
    for prefix in ("v", "f"):
        assert valid_unreserved(mangle(prefix, name))


@given(st.lists(IDENTIFIERS, min_size=2, max_size=8, unique=True))
def test_mangling_is_injective(names: list[str]) -> None:
    assert len({mangle("v", n) for n in names}) == len(names)


@given(st.lists(st.tuples(st.integers(0, 20), IDENTIFIERS), max_size=12))
def test_unique_names_never_clash_and_stay_valid(pairs: list[tuple[int, str]]) -> None:
    result = unique_names((str(k), mangle("v", n)) for k, n in pairs)
    assert len(set(result.values())) == len(result)
    assert all(valid_unreserved(v) for v in result.values())


@given(st.floats(allow_nan=False))
def test_double_literals_are_exact(x: float) -> None:
    text = cpp_double(x)
    if math.isinf(x):
        assert "infinity" in text
    else:
        assert struct.pack("<d", float(text)) == struct.pack("<d", x)


@given(st.text())
def test_string_literals_and_comments_are_safe(text: str) -> None:
    literal = cpp_string(text)
    inner = literal[1:-1]
    assert literal.startswith('"') and literal.endswith('"')
    assert all(0x20 <= ord(c) < 0x7F for c in literal)
    assert not re.search(r'(?<!\\)"', re.sub(r"\\\\", "", inner))  # every quote escaped
    comment = comment_text(text)
    assert "\n" not in comment and "/*" not in comment and not comment.endswith("\\")
    assert all(0x20 <= ord(c) < 0x7F for c in comment)
