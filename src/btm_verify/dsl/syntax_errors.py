"""Syntax errors in words: a lark exception → one located `BtmError`.

The message names the unexpected token or character; the hint lists what was
expected, in words ("an expression", "a name", "'}'"), and notes a reserved
word standing where a name was probably meant.
"""
from __future__ import annotations

import re
from typing import Callable

import lark

from ..errors import BtmError, Location
from .grammar import lark_parser, reserved_words

_WORDS = {
    "NAME": "a name",
    "DECLNAME": "a declaration 'name: type'",
    "ASSIGNNAME": "an assignment 'name := …'",
    "NODEREF": "a node id like 'name@2'",
    "INT": "a number",
    "STRING": 'a quoted "string"',
    "$END": "the end of the file",
}


def _words(names) -> list[str]:
    parser = lark_parser()
    out = set()
    for n in names:
        if n in _WORDS:
            out.add(_WORDS[n])
            continue
        try:
            pat = parser.get_terminal(n).pattern
        except KeyError:
            out.add(n.lower())
            continue
        if isinstance(pat, lark.lexer.PatternStr):
            out.add(f"'{pat.value}'")
        else:
            out.add(n.lower())
    return sorted(out, key=lambda w: (not w[0].isalpha(), w))


def _expected_text(names) -> str:
    names = set(names)
    parser = lark_parser()
    starts = set()
    for n in names:
        try:
            pat = parser.get_terminal(n).pattern
        except KeyError:
            continue
        if n in ("NAME", "INT") or (isinstance(pat, lark.lexer.PatternStr) and pat.value in (
                "(", "-", "not", "!", "case", "true", "false", "if", "A", "E", "G", "F", "X",
                "AG", "AF", "AX", "EG", "EF", "EX", "[]", "<>")):
            starts.add(n)
    words = []
    if "NAME" in starts and "INT" in starts and len(starts) >= 4:
        names -= starts
        words.append("an expression")
    words += _words(names)
    if len(words) > 10:
        words = [w for w in words if not w.startswith("'") or w[1:-1].isalpha()][:10] + ["…"]
    return ", ".join(words)


def _syntax_error(exc: lark.exceptions.UnexpectedInput, where) -> BtmError:
    loc = where(max(exc.line, 1) if exc.line not in (None, -1) else 1,
                max(exc.column, 1) if exc.column not in (None, -1) else 1)
    if isinstance(exc, lark.exceptions.UnexpectedCharacters):
        ch = exc.char
        allowed = exc.allowed or set()
        hint = f"expected {_expected_text(allowed)}" if allowed else None
        return BtmError(f"unexpected character {ch!r}", loc, hint)
    if isinstance(exc, lark.exceptions.UnexpectedEOF):
        return BtmError("unexpected end of the file", loc,
                        f"expected {_expected_text(exc.expected)}")
    if isinstance(exc, lark.exceptions.UnexpectedToken):
        tok = exc.token
        expected = exc.accepts or exc.expected
        if tok.type == "$END":
            what = "unexpected end of the file"
            # point at the end of the text rather than at 1:1
        else:
            what = f"unexpected {str(tok)!r}"
        hint = f"expected {_expected_text(expected)}" if expected else None
        return BtmError(what, loc, hint)
    return BtmError(f"syntax error: {exc}", loc)


def _reserved_hint(err: BtmError, exc, text: str) -> None:
    """If a reserved word stands where a name was probably meant, say so."""
    pos = getattr(exc, "pos_in_stream", None)
    tok = getattr(exc, "token", None)
    if tok is not None and getattr(tok, "start_pos", None) is not None:
        pos = tok.start_pos
    if pos is None:
        return
    words = []
    if tok is not None and str(tok) in reserved_words():
        words.append(str(tok))
    before = re.search(r"([A-Za-z_]\w*)\s*$", text[:pos])
    if before and before.group(1) in reserved_words():
        words.append(before.group(1))
    for w in words:
        if w in ("A", "E", "G", "F", "X", "U", "R", "W", "V") or (tok is not None and str(tok) == w):
            note = f"'{w}' is a reserved word and cannot be used as a name"
            err.hint = f"{err.hint}; {note}" if err.hint else note
            return


def _end_location(text: str, where) -> Callable:
    lines = text.split("\n")
    return where(len(lines), len(lines[-1]) + 1)



def syntax_error(exc: lark.exceptions.UnexpectedInput, text: str,
                 where: Callable[[int, int], Location]) -> BtmError:
    """The BtmError for a lark parse failure of `text`; `where(line, col)`
    makes Locations. An unexpected end points at the end of the text."""
    err = _syntax_error(exc, where)
    _reserved_hint(err, exc, text)
    if isinstance(exc, lark.exceptions.UnexpectedEOF) or (
        isinstance(exc, lark.exceptions.UnexpectedToken) and exc.token.type == "$END"
    ):
        err.loc = _end_location(text, where)
    return err
