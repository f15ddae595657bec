"""C++ names for rdsl identifiers: readable, and never a keyword, a reserved or a runtime name.

Every rdsl variable becomes `v_<name>` and every function `f_<name>[_<component>]`: the prefix
keeps them apart from C++ keywords (`class`), the standard library and macros (`int64_t`,
`std`, `main`, `errno`) and the runtime (`rdsl_rt`). A name that C++ reserves even behind a
prefix — one with a leading underscore or with `__` anywhere — is encoded (each `_` as `9_`)
under the prefix `<p>w_`, so it stays unique and can never form `__`.
`unique_names` then numbers clashes (`v_x`, `v_x_2`) so every VarId and FunctionId
gets its own C++ name.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

_PLAIN = re.compile(r"[A-Za-z0-9]+(_[A-Za-z0-9]+)*_?")


def _plain(name: str) -> bool:
    """A name that stays as it is behind a prefix: no leading `_`, no `__`, only [A-Za-z0-9_]."""
    return bool(_PLAIN.fullmatch(name))


def _encode(name: str) -> str:
    """Any string as identifier characters with no `__`: `_` becomes `9_`, others `9xHH_`."""
    out: list[str] = []
    for ch in name:
        if ch == "_":
            out.append("9_")
        elif ch.isascii() and ch.isalnum():
            out.append(ch)
        else:
            out.append(f"9x{ord(ch):x}_")
    return "".join(out)


def mangle(prefix: str, name: str) -> str:
    """`prefix_name` for a plain name, `prefixw_<encoded>` otherwise (never reserved)."""
    if _plain(name):
        return f"{prefix}_{name}"
    return f"{prefix}w_{_encode(name)}"


def unique_names(wanted: Iterable[tuple[str, str]]) -> dict[str, str]:
    """key -> C++ name, from (key, wanted name) in order; clashes get `_2`, `_3`, ..."""
    taken: set[str] = set()
    result: dict[str, str] = {}
    for key, name in wanted:
        if key in result:
            continue
        candidate, n = name, 1
        separator = "" if name.endswith("_") else "_"  # never form `__`
        while candidate in taken:
            n += 1
            candidate = f"{name}{separator}{n}"
        taken.add(candidate)
        result[key] = candidate
    return result
