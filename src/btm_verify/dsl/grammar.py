"""The grammar `bt.lark`, loaded once (LALR(1), contextual lexer), and its keywords."""
from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import lark
from lark import Lark

_OPS = {"!": "not", "&&": "and", "||": "or", "->": "implies", "<->": "iff", "[]": "G", "<>": "F", "V": "R"}


def op_word(tok) -> str:
    """The normalised word of an operator token (or a one-token rule):
    `!`→not, `&&`→and, `||`→or, `->`→implies, `<->`→iff, `[]`→G, `<>`→F, `V`→R."""
    s = str(tok.children[0]) if isinstance(tok, lark.Tree) else str(tok)
    return _OPS.get(s, s)


@lru_cache(maxsize=1)
def lark_parser() -> Lark:
    """The lark parser for bt.lark; start symbols `start` (a file) and
    `formula_only` (the text of a quoted formula)."""
    grammar = (Path(__file__).parent / "bt.lark").read_text(encoding="utf-8")
    return Lark(grammar, parser="lalr", lexer="contextual", start=["start", "formula_only"],
                propagate_positions=True, maybe_placeholders=False, cache=True)


@lru_cache(maxsize=1)
def reserved_words() -> frozenset:
    """Every keyword of the language (they cannot be used as names)."""
    out = set()
    for t in lark_parser().terminals:
        if isinstance(t.pattern, lark.lexer.PatternStr) and re.fullmatch(r"[A-Za-z_]\w*", t.pattern.value):
            out.add(t.pattern.value)
    return frozenset(out)
