"""C++ literals and comments for generated code: exact doubles, int64 values, safe strings.

Doubles are written with Python's shortest round-trip `repr`, so the C++ value is bit for bit
the Python one (target poses agree with the trace back end far inside 1e-9). Strings and
comments are escaped so that no input text can break the generated code: string literals use
octal escapes for anything but printable ASCII, and comments keep printable ASCII only and
never end in a backslash (a line splice) or contain `/*`.
"""

from __future__ import annotations

import math

from rdsl.ir.values import INT_MAX, INT_MIN


def cpp_double(x: float) -> str:
    """A double literal with exactly the value `x` (infinities and NaN by name)."""
    x = float(x)
    if math.isnan(x):
        return "std::numeric_limits<double>::quiet_NaN()"
    if math.isinf(x):
        return ("" if x > 0 else "-") + "std::numeric_limits<double>::infinity()"
    text = repr(x)
    return text if any(c in text for c in ".eE") else text + ".0"


def cpp_int(n: int) -> str:
    """An `rdsl_rt::Int` literal; values outside 64 bits cannot occur in checked programs."""
    if not INT_MIN <= n <= INT_MAX:
        raise ValueError(f"the int {n} does not fit in 64 bits")
    if n == INT_MIN:
        return "rdsl_rt::Int{-9223372036854775807LL - 1}"
    return f"rdsl_rt::Int{{{n}LL}}" if abs(n) > 2**31 - 1 else f"rdsl_rt::Int{{{n}}}"


def cpp_string(text: str) -> str:
    """A C++ string literal for any text (UTF-8 bytes, octal escapes outside printable ASCII)."""
    out = ['"']
    for byte in text.encode("utf-8", errors="surrogatepass"):
        ch = chr(byte)
        if ch in '"\\?':
            out.append("\\" + ch)
        elif 0x20 <= byte < 0x7F:
            out.append(ch)
        else:
            out.append(f"\\{byte:03o}")
    out.append('"')
    return "".join(out)


def comment_text(text: str, limit: int = 110) -> str:
    """Text safe inside a `//` comment: printable ASCII, no `/*`, no trailing backslash."""
    cleaned = "".join(c if 0x20 <= ord(c) < 0x7F else "?" for c in text.expandtabs(1))
    cleaned = cleaned.replace("/*", "/ *").replace("*/", "* /").strip()
    if len(cleaned) > limit:
        cleaned = cleaned[: limit - 3] + "..."
    return cleaned.rstrip("\\ ")
