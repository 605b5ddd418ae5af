"""LTL2BA's input syntax: parser and printers.

Accepted syntax (LTL2BA's, plus a few aliases)::

    formula := formula <-> formula | formula -> formula        (lowest)
             | formula || formula                             (also \\/)
             | formula && formula                             (also /\\)
             | formula U formula | formula V formula           (also R, W)
             | ! f | [] f | <> f | X f                         (also G, F)
             | ( formula ) | true | false | atom               (highest)
    atom    := [a-z][a-z0-9_]*   (not `true` / `false`)

Binary temporal operators bind tighter than the boolean ones and are right
associative (`a U b U c` = `a U (b U c)`); `->` is right associative.
LTL2BA itself gives `&&`, `||`, `->` and `<->` one precedence level
(left to right); we use the conventional levels instead. The printers put
parentheses around every binary subformula, so the text we hand to LTL2BA or
Spin means the same to them as to us.

`V` is LTL2BA's release (our `R`); `W` (weak until) is not in LTL2BA or Spin
and is printed as `b V (a || b)`.
"""
from __future__ import annotations

import re

from lark import Lark, Transformer, exceptions as lark_exc

from ..errors import BtmError, Location
from .formula import FALSE, TRUE, Atom, BinOp, Const, Formula, Not, UnOp

_GRAMMAR = r"""
?start: iff
?iff: imp ("<->" imp)*                   -> iff_chain
?imp: or_ ("->" imp)?                    -> imp_opt
?or_: and_ (("||" | "\\/") and_)*        -> or_chain
?and_: until ((("&&" | "/\\") until))*   -> and_chain
?until: unary (BINTEMP until)?           -> until_opt
?unary: "!" unary                        -> not_
      | UNTEMP unary                     -> untemp
      | atom_
?atom_: "(" iff ")"
      | "true"                           -> true
      | "false"                          -> false
      | ATOM                             -> atom
BINTEMP: "U" | "V" | "R" | "W"
UNTEMP: "[]" | "<>" | "X" | "G" | "F"
ATOM: /(?!(true|false)(?![a-z0-9_]))[a-z][a-z0-9_]*/
%import common.WS
%ignore WS
"""


class _Build(Transformer):
    def iff_chain(self, items):
        f = items[0]
        for g in items[1:]:
            f = BinOp("iff", f, g)
        return f

    def imp_opt(self, items):
        if len(items) == 1:
            return items[0]
        return BinOp("implies", items[0], items[1])

    def or_chain(self, items):
        f = items[0]
        for g in items[1:]:
            f = BinOp("or", f, g)
        return f

    def and_chain(self, items):
        f = items[0]
        for g in items[1:]:
            f = BinOp("and", f, g)
        return f

    def until_opt(self, items):
        if len(items) == 1:
            return items[0]
        op = {"U": "U", "V": "R", "R": "R", "W": "W"}[str(items[1])]
        return BinOp(op, items[0], items[2])

    def not_(self, items):
        return Not(items[0])

    def untemp(self, items):
        op = {"[]": "G", "G": "G", "<>": "F", "F": "F", "X": "X"}[str(items[0])]
        return UnOp(op, items[1])

    def true(self, _):
        return TRUE

    def false(self, _):
        return FALSE

    def atom(self, items):
        return Atom(str(items[0]))


_PARSER = Lark(_GRAMMAR, parser="lalr", maybe_placeholders=False)


def parse_ltl2ba(text: str, file: str = "<formula>") -> Formula:
    """Parse an LTL formula in LTL2BA syntax; atoms become `Atom(name)`.

    Raises BtmError (with the column) on a syntax error.
    """
    try:
        tree = _PARSER.parse(text)
    except lark_exc.UnexpectedInput as exc:
        col = getattr(exc, "column", None) or 1
        token = getattr(exc, "token", None)
        if (isinstance(exc, lark_exc.UnexpectedEOF) or col < 0
                or getattr(token, "type", None) == "$END"):
            col = len(text) + 1
        near = text[col - 1:col + 9] if col - 1 < len(text) else "end of formula"
        raise BtmError(f"LTL syntax error at column {col} near {near!r}",
                       Location(file, 1, col),
                       "operators: [] <> X U V ! && || -> <->, atoms in lowercase") from None
    return _Build().transform(tree)


# --------------------------------------------------------------------------- printers

_ATOM_RE = re.compile(r"[a-z][a-z0-9_]*\Z")


def _atom_name(f: Atom) -> str:
    name = str(f.payload)
    if not _ATOM_RE.match(name) or name in ("true", "false"):
        raise BtmError(f"atom {name!r} is not a valid LTL2BA atom",
                       hint="abstract the formula first (ltl.abstraction.abstract)")
    return name


def _infix(f: Formula, ops: dict, allow_x: bool = True) -> str:
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Atom):
        return _atom_name(f)
    if isinstance(f, Not):
        return f"!{_infix_wrapped(f.arg, ops, allow_x)}"
    if isinstance(f, UnOp):
        if f.op == "X" and not allow_x:
            raise BtmError("Spin's -f has no X (next) operator",
                           hint="use the built-in translator or ltl2ba for formulas with X")
        return f"{ops[f.op]} {_infix_wrapped(f.arg, ops, allow_x)}"
    if isinstance(f, BinOp):
        if f.op == "W":  # a W b == b V (a || b)
            return _infix(BinOp("R", f.right, BinOp("or", f.left, f.right)), ops, allow_x)
        left = _infix_wrapped(f.left, ops, allow_x)
        right = _infix_wrapped(f.right, ops, allow_x)
        return f"{left} {ops[f.op]} {right}"
    raise TypeError(f"not an LTL formula: {f!r}")


def _infix_wrapped(f: Formula, ops: dict, allow_x: bool) -> str:
    s = _infix(f, ops, allow_x)
    return f"({s})" if isinstance(f, BinOp) else s


_LTL2BA_OPS = {"G": "[]", "F": "<>", "X": "X", "U": "U", "R": "V", "and": "&&",
               "or": "||", "implies": "->", "iff": "<->"}


def to_ltl2ba(f: Formula) -> str:
    """LTL2BA input text (`[] (p0 -> X !p1)`); every binary subformula below
    the top is parenthesised."""
    return _infix(f, _LTL2BA_OPS)


def to_spin(f: Formula) -> str:
    """Text for `spin -f`: the same operators as LTL2BA, but no X (BtmError)."""
    return _infix(f, _LTL2BA_OPS, allow_x=False)


def to_lbt(f: Formula) -> str:
    """LBT's prefix notation (`G i p0 X ! p1`); atoms must be named p<number>."""
    if isinstance(f, Const):
        return "t" if f.value else "f"
    if isinstance(f, Atom):
        name = str(f.payload)
        if not re.fullmatch(r"p\d+", name):
            raise BtmError(f"lbt needs atoms named p0, p1, ...; got {name!r}")
        return name
    if isinstance(f, Not):
        return f"! {to_lbt(f.arg)}"
    if isinstance(f, UnOp):
        return f"{f.op} {to_lbt(f.arg)}"
    if isinstance(f, BinOp):
        if f.op == "W":
            return to_lbt(BinOp("R", f.right, BinOp("or", f.left, f.right)))
        op = {"and": "&", "or": "|", "implies": "i", "iff": "e", "U": "U", "R": "V"}[f.op]
        return f"{op} {to_lbt(f.left)} {to_lbt(f.right)}"
    raise TypeError(f"not an LTL formula: {f!r}")
