"""Legal, stable, readable SMV names.

NuSMV/nuXmv identifiers: ``[A-Za-z_][A-Za-z0-9_$#-]*``, never a keyword (the
NuSMV 2.5.4 manual's list plus nuXmv's additions; `count` and the single-letter
temporal operators X F G U V … are keywords). We never start a name with
``__`` (NuSMV hides those in traces) and never use ``-``, ``$`` or ``#``
(legal, but they make ``a-b`` an identifier). A variable/define name is also
never equal to a symbolic constant (NuSMV cannot tell them apart).
"""
from __future__ import annotations

import re

KEYWORDS = frozenset(
    """MODULE DEFINE MDEFINE CONSTANTS VAR IVAR FROZENVAR INIT TRANS INVAR SPEC CTLSPEC
    LTLSPEC PSLSPEC COMPUTE NAME INVARSPEC FAIRNESS JUSTICE COMPASSION ISA ASSIGN CONSTRAINT
    SIMPWFF CTLWFF LTLWFF PSLWFF COMPWFF IN MIN MAX MIRROR PRED PREDICATES process array of
    boolean integer real word word1 bool signed unsigned extend resize sizeof uwconst swconst
    EX AX EF AF EG AG E F O G H X Y Z A U S V T BU EBF ABF EBG ABG case esac mod next init
    union in xor xnor self TRUE FALSE count toint abs max min floor pi exp ln log sin cos tan
    asin acos atan sqrt pow typeof READ WRITE CONSTARRAY FUN itype clock time URGENT
    INVARSPEC LTLSPEC PARSYNTH NEXT IVARS TO""".split()
)

_ILLEGAL = re.compile(r"[^A-Za-z0-9_]")


def sanitize(raw: str) -> str:
    s = raw.replace("@", "_at").replace("#", "_")
    s = _ILLEGAL.sub("_", s)
    s = re.sub(r"__+", "_", s)
    if not s or not (s[0].isalpha() or s[0] == "_"):
        s = "n" + s
    if s.startswith("_"):
        s = "n" + s
    return s


class Namer:
    """Hands out unique legal names; `reserve` blocks names (e.g. enum symbols)."""

    def __init__(self):
        self.used: set = set()

    def reserve(self, name: str):
        self.used.add(name)

    def fresh(self, raw: str) -> str:
        base = sanitize(raw)
        name = base
        if name in KEYWORDS or name in self.used:
            name = base + "_v" if base in KEYWORDS else base
            k = 2
            while name in KEYWORDS or name in self.used:
                name = f"{base}_{k}"
                k += 1
        self.used.add(name)
        return name


def symbol_for(member: str, taken: set) -> str:
    """SMV symbol for an enum member: unchanged when legal."""
    if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", member) and member not in KEYWORDS and not member.startswith("__"):
        return member
    base = "e_" + sanitize(member)
    name, k = base, 2
    while name in taken or name in KEYWORDS:
        name = f"{base}_{k}"
        k += 1
    return name
