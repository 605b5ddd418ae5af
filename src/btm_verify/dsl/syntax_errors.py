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
        prev = (getattr(exc, "token_history", None) or [None])[-1]
        if tok.type != "$END" and prev is not None and getattr(prev, "end_line", None) is not None \
                and prev.end_line < tok.line and not expected & _NAME_TOKENS:
            # something is missing after `prev`: say so where it ends, not lines later
            return BtmError(f"{what} (line {tok.line}) after {str(prev)!r}",
                            where(prev.end_line, prev.end_column), hint)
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
    names_expected = bool(set(getattr(exc, "expected", None) or ()) & _NAME_TOKENS)
    if tok is not None and str(tok) in reserved_words() and names_expected:
        words.append(str(tok))
    before = re.search(r"([A-Za-z_]\w*)\s*$", text[:pos])
    if before and before.group(1) in reserved_words():
        words.append(before.group(1))
    for w in words:
        if w in ("A", "E", "G", "F", "X", "U", "R", "W", "V") or (tok is not None and str(tok) == w):
            note = f"'{w}' is a reserved word and cannot be used as a name"
            err.hint = f"{err.hint}; {note}" if err.hint else note
            return


_NAME_TOKENS = {"NAME", "DECLNAME", "ASSIGNNAME"}

_DECLARES = re.compile(
    r"\b(?:const|define|action|check|env_check|subtree|table|monitor|enum)\s+([A-Za-z_]\w*)"
    r"|\b(?:blackboard|environment|enum\s+[A-Za-z_]\w*)\s*\{([^}]*)\}")
_BLANK_OUT = re.compile(r'#[^\n]*|//[^\n]*|"[^"\n]*"')


def _reserved_declaration(exc, text: str, where):
    """When a parse fails at (or right after) a reserved word that the text
    declared as a name earlier, the error belongs to that declaration:
    `blackboard { G: 0..1 }` fails only where G is read, lines later."""
    tok = getattr(exc, "token", None)
    pos = getattr(tok, "start_pos", None)
    if pos is None:
        return None
    words = {str(tok)}
    before = re.search(r"([A-Za-z_]\w*)\s*$", text[:pos])
    if before:
        words.add(before.group(1))
    words &= reserved_words()
    if not words:
        return None
    clean = _BLANK_OUT.sub(lambda mt: " " * len(mt.group()), text[:pos])
    for mt in _DECLARES.finditer(clean):
        if mt.group(1) in words:
            at, word = mt.start(1), mt.group(1)
        elif mt.group(2) is not None:
            inner = re.search(r"(?<![\w.])(%s)\b(?!\s*:=)" % "|".join(map(re.escape, sorted(words))),
                              mt.group(2))
            if inner is None:
                continue
            at, word = mt.start(2) + inner.start(1), inner.group(1)
        else:
            continue
        line = clean.count("\n", 0, at) + 1
        col = at - (clean.rfind("\n", 0, at) + 1) + 1
        return BtmError(f"'{word}' is a reserved word and cannot be used as a name", where(line, col),
                        "choose another name")
    return None


def _end_location(text: str, where) -> Callable:
    lines = text.split("\n")
    return where(len(lines), len(lines[-1]) + 1)


def syntax_error(exc: lark.exceptions.UnexpectedInput, text: str,
                 where: Callable[[int, int], Location]) -> BtmError:
    """The BtmError for a lark parse failure of `text`; `where(line, col)`
    makes Locations. An unexpected end points at the end of the text."""
    if isinstance(exc, lark.exceptions.UnexpectedToken):
        declared = _reserved_declaration(exc, text, where)
        if declared is not None:
            return declared
    err = _syntax_error(exc, where)
    _reserved_hint(err, exc, text)
    if isinstance(exc, lark.exceptions.UnexpectedEOF) or (
        isinstance(exc, lark.exceptions.UnexpectedToken) and exc.token.type == "$END"
    ):
        err.loc = _end_location(text, where)
    return err
