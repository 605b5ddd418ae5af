"""C identifiers for model names: never a keyword, a reserved name or a macro.

`c_ident(name)` is the name itself when that is safe in C (and C++), else
``bt_`` + name. Unsafe: C23 and C++ keywords (``for``, ``sizeof``, ``int``,
``bool``, ``class`` …), reserved identifiers (any leading ``_``: ``_Bool``,
``__init__``), object-like macros of the headers the generated code includes
or the compiler predefines (``INT8_MAX``, ``EOF``, ``NULL``, ``stdin``,
``linux`` …), btm-verify's own names (``btm_…``, ``BTM_…``), and every name
that already starts with ``bt_`` — which makes the mapping one-to-one: two
model names never become the same C name.

`enum_macros(enums)` names each enum member's index macro
``BTM_<ENUM>_<MEMBER>`` (upper case). When two members of the header would get
the same macro (``Up`` and ``UP``; enum ``a_b`` member ``c`` and enum ``a``
member ``b_c``) or the macro is one of btm-verify's own, those members get
``BTM_<len(enum)><enum>_<member>`` in their own spelling instead (``BTM_3Dir_Up``),
which cannot collide.
"""
from __future__ import annotations

import re
from collections import Counter
from typing import Iterable

ESCAPE = "bt_"

C_KEYWORDS = frozenset("""
auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef
union unsigned void volatile while alignas alignof bool constexpr false nullptr static_assert
thread_local true typeof typeof_unqual asm
and and_eq bitand bitor catch char8_t char16_t char32_t class compl concept consteval
constinit const_cast co_await co_return co_yield decltype delete dynamic_cast explicit export
friend mutable namespace new noexcept not not_eq operator or or_eq private protected public
reinterpret_cast requires static_cast template this throw try typeid typename using virtual
wchar_t xor xor_eq
""".split())

#: object-like macros of <stdint.h>, <stdio.h> (the driver) and common predefined ones
C_MACROS = frozenset("""
NULL EOF BUFSIZ FILENAME_MAX FOPEN_MAX L_tmpnam L_ctermid TMP_MAX SEEK_SET SEEK_CUR SEEK_END
P_tmpdir stdin stdout stderr linux unix i386 errno assert offsetof
""".split())

_STDINT_MACRO = re.compile(r"^U?INT(?:\d+|MAX|PTR|_LEAST\d+|_FAST\d+)_(?:MAX|MIN|C)$"
                           r"|^(?:SIZE|PTRDIFF|SIG_ATOMIC|WCHAR|WINT)_(?:MAX|MIN)$")

#: macro names the generated headers define themselves
OWN_MACROS = frozenset({"BTM_SAFE", "BTM_UNSAFE", "BTM_UNKNOWN", "BTM_VERDICT_DEFINED"})


def _unsafe(name: str) -> bool:
    return (name in C_KEYWORDS or name in C_MACROS or bool(_STDINT_MACRO.match(name))
            or name.startswith("_") or name[0].isdigit() or name.startswith(ESCAPE)
            or name.lower().startswith("btm_") or name.lower() == "btm")


def c_ident(name: str) -> str:
    """A safe, one-to-one C identifier for the model name `name` (see the module doc)."""
    out = "".join(ch if (ch.isascii() and ch.isalnum()) or ch == "_" else "_" for ch in name)
    if not out:
        return ESCAPE
    return ESCAPE + out if _unsafe(out) else out


def _plain_macro(enum_name: str, member: str) -> str:
    return f"BTM_{enum_name.upper()}_{member.upper()}"


def enum_macros(enums: Iterable) -> dict[tuple[str, str], str]:
    """{(enum name, member): macro name} for every member of `enums` (EnumType objects),
    no two the same (see the module doc)."""
    pairs = list(dict.fromkeys((e.name, m) for e in enums for m in e.members))
    plain = {p: _plain_macro(*p) for p in pairs}
    uses = Counter(plain.values())
    out = {}
    for (en, m), mac in plain.items():
        if uses[mac] > 1 or mac in OWN_MACROS or mac.endswith("_MONITOR_H"):
            mac = f"BTM_{len(en)}{en}_{m}"
        out[(en, m)] = mac
    return out
