"""Transformer rules for expressions, sets and ranges.

Number sets `{1, 2..4, (5, 0..3)}` come as one token and are read with a
regular expression (about 50x faster than through the grammar)."""
from __future__ import annotations

import re

from lark import v_args

from ..errors import BtmError
from .ast_nodes import (Binop, BoolLit, Call, QualName, CaseE, InE, IteE, Name, NodeRef, Num, NumSetE, PathE,
                        RangeE, SetE, TupleE, Unop)
from .limits import INT_MAX
from .valueset import Span
from .grammar import op_word as _op

_NUMSET_TOKEN = re.compile(
    r"(?P<range>-?[0-9]+\.\.-?[0-9]+)|(?P<num>-?[0-9]+)|(?P<open>\()|(?P<close>\))|(?P<comma>,)"
    r"|(?P<ws>\s+)|(?P<bad>.)")

_NUMSET_COLUMN = re.compile(r"-?[0-9]+(?:\.\.-?[0-9]+)?")  # a number or a range, as the fast reader sees them
_NUMBER_CHARS = str.maketrans("123456789.-", "00000000000")


class _Columns(dict):
    """Column text → its `Span` (False: not a number or range the checker accepts)."""

    def __missing__(self, t: str):
        c = False
        if _NUMSET_COLUMN.fullmatch(t):
            lo, _, hi = t.partition("..")
            lo = int(lo)
            hi = int(hi) if hi else lo
            if -INT_MAX <= lo <= hi <= INT_MAX:
                c = Span(lo, hi)
        self[t] = c
        return c


class ExprRules:
    """Part of `parser._ToAst` (uses its `_loc` and `where`)."""

    # ----- expressions
    @v_args(meta=True)
    def ite(self, meta, ch):
        return IteE(ch[0], ch[1], ch[2], self._loc(meta))

    def _chain(self, meta, ch):
        # left-associative chain: a op b op c
        acc = ch[0]
        for i in range(1, len(ch), 2):
            acc = Binop(_op(ch[i]), acc, ch[i + 1], acc.loc)
        return acc

    @v_args(meta=True)
    def iff_e(self, meta, ch):
        return self._chain(meta, ch)

    @v_args(meta=True)
    def imp_e(self, meta, ch):
        return Binop("implies", ch[0], ch[2], ch[0].loc)

    @v_args(meta=True)
    def or_e(self, meta, ch):
        return self._chain(meta, ch)

    @v_args(meta=True)
    def and_e(self, meta, ch):
        return self._chain(meta, ch)

    @v_args(meta=True)
    def until_e(self, meta, ch):
        return Binop(_op(ch[1]), ch[0], ch[2], ch[0].loc)

    @v_args(meta=True)
    def not_e(self, meta, ch):
        return Unop("not", ch[1], self._loc(meta))

    @v_args(meta=True)
    def tunary(self, meta, ch):
        op = _op(ch[0])
        loc = self._loc(meta)
        if len(op) == 2:  # AG AF AX EG EF EX
            return PathE(op[0], Unop(op[1], ch[1], loc), loc)
        return Unop(op, ch[1], loc)

    @v_args(meta=True)
    def comparison(self, meta, ch):
        return Binop(_op(ch[1]), ch[0], ch[2], ch[0].loc)

    @v_args(meta=True)
    def in_e(self, meta, ch):
        return InE(ch[0], ch[1], ch[0].loc)

    @v_args(meta=True)
    def sum(self, meta, ch):
        return self._chain(meta, ch)

    @v_args(meta=True)
    def product(self, meta, ch):
        return self._chain(meta, ch)

    @v_args(meta=True)
    def neg_e(self, meta, ch):
        arg = ch[0]
        loc = self._loc(meta)
        if isinstance(arg, Num):
            return Num(-arg.value, loc)
        return Unop("neg", arg, loc)

    def int_lit(self, ch):
        return Num(int(ch[0]), self._loc(ch[0]))

    @v_args(meta=True)
    def true_lit(self, meta, ch):
        return BoolLit(True, self._loc(meta))

    @v_args(meta=True)
    def false_lit(self, meta, ch):
        return BoolLit(False, self._loc(meta))

    def name_e(self, ch):
        return Name(str(ch[0]), self._loc(ch[0]))

    def call_e(self, ch):
        return Call(str(ch[0]), list(ch[1:]), self._loc(ch[0]))

    def call_ref(self, ch):
        return NodeRef(str(ch[0]), str(ch[1]), self._loc(ch[0]))

    def call_stage_ref(self, ch):
        """`after(x, node@2)`: the node id as a Name argument."""
        return Call(str(ch[0]), [ch[1], Name(str(ch[2]), self._loc(ch[2]))], self._loc(ch[0]))

    def primed(self, ch):
        """`x'` is `after(x)`."""
        return Call("after", [Name(str(ch[0]), self._loc(ch[0]))], self._loc(ch[0]))

    def qual_name(self, ch):
        return QualName(str(ch[0]), str(ch[1]), self._loc(ch[0]))

    @v_args(meta=True)
    def tuple_e(self, meta, ch):
        return TupleE(list(ch), self._loc(meta))

    @v_args(meta=True)
    def ctl_until(self, meta, ch):
        return PathE(_op(ch[0]), ch[1], self._loc(meta))

    @v_args(meta=True)
    def case_e(self, meta, ch):
        subject = None
        rest = list(ch)
        if rest and not (isinstance(rest[0], tuple)):
            subject = rest.pop(0)
        arms = [a for a in rest if a[0] == "arm"]
        other = [a[1] for a in rest if a[0] == "else"]
        return CaseE(subject, [(a[1], a[2], a[3]) for a in arms], other[0] if other else None,
                     self._loc(meta))

    @v_args(meta=True)
    def case_arm(self, meta, ch):
        return ("arm", list(ch[:-1]), ch[-1], self._loc(meta))

    def case_else(self, ch):
        return ("else", ch[0])

    @v_args(meta=True)
    def set_lit(self, meta, ch):
        return SetE([c for c in ch if c is not None], self._loc(meta))

    def num_set(self, ch):
        """`{(0..1, 1), (0, 3), 7}`: integers, ranges and flat tuples of them, read
        without the grammar. A well-formed set whose numbers the checker accepts
        becomes a `NumSetE` holding its boxes (no node per number; `_num_set_boxes`);
        anything else goes through the general reader, which builds one AST node
        per number and reports syntax errors with their locations."""
        tok = ch[0]
        fast = _num_set_boxes(str(tok))
        if fast is None:
            return self._num_set_items(tok)
        boxes, arity = fast
        return NumSetE(boxes, arity, self._loc(tok), lambda: self._num_set_items(tok).items)

    def _num_set_items(self, tok) -> SetE:
        """The general reader: one regular expression over the tokens of the set."""
        text = str(tok)

        line, line_start = tok.line, -tok.column  # offset in `text` where the current line starts, minus 1

        def loc(k):
            return self.where(line, k - line_start)

        items, tuple_items, tuple_loc, expect_item = [], None, None, True
        for m in _NUMSET_TOKEN.finditer(text, 1, len(text) - 1):
            kind, k = m.lastgroup, m.start()
            if kind == "ws":
                nl = m.group().rfind("\n")
                if nl >= 0:
                    line += m.group().count("\n")
                    line_start = k + nl
                continue
            if kind == "bad" or expect_item != (kind in ("num", "range", "open")):
                raise BtmError(f"syntax error in the set: unexpected {m.group()!r}", loc(k),
                               "write a set as {1, 2..4, (5, 0..3)}")
            if kind == "open":
                if tuple_items is not None:
                    raise BtmError("syntax error in the set: nested tuple", loc(k))
                tuple_items, tuple_loc = [], loc(k)
                continue  # still expecting an item
            if kind in ("num", "range"):
                at = loc(k)  # one Location per item: a range's bounds stand at the same place
                if kind == "num":
                    item = Num(int(m.group()), at)
                else:
                    lo, hi = m.group().split("..")
                    item = RangeE(Num(int(lo), at), Num(int(hi), at), at)
                (items if tuple_items is None else tuple_items).append(item)
                expect_item = False
            elif kind == "close":
                if tuple_items is None or len(tuple_items) < 2:
                    raise BtmError("syntax error in the set: a tuple needs two or more items", loc(k))
                items.append(TupleE(tuple_items, tuple_loc))
                tuple_items = None
            elif kind == "comma":
                expect_item = True
        if tuple_items is not None:
            raise BtmError("syntax error in the set: unclosed '('", tuple_loc)
        return SetE(items, self._loc(tok))

    @v_args(meta=True)
    def range(self, meta, ch):
        return RangeE(ch[0], ch[1], self._loc(meta))


def _num_set_boxes(text: str):
    """(boxes, arity) of a set token `{…}` of only tuples or only single
    columns that the general reader accepts and whose numbers the checker
    accepts (within ±INT_MAX, ranges lo <= hi, every tuple of one arity): one
    tuple of `Span` columns per element, as written; else None. Equal column
    texts share one Span and equal tuple texts one box, so a dense set costs
    a few string operations and a dictionary look-up per element."""
    pieces = text[1:-1].split()
    if "0 0" in " ".join(pieces).translate(_NUMBER_CHARS):
        return None  # white space between two numbers (an error), or between a number and `..`
    body = "".join(pieces)
    if body.endswith(","):  # one trailing comma is allowed
        body = body[:-1]
        if not body:
            return None
    if not body:
        return [], None
    cols = _Columns()
    col = cols.__getitem__

    if body[0] != "(":
        if "(" in body or ")" in body:
            return None  # single values and tuples mixed (or a syntax error)
        boxes = [(c,) for c in map(col, body.split(","))]
        arities = {1}
    else:
        contents = body[1:-1].split("),(")
        if body[-1] != ")" or body.count("(") != len(contents) or body.count(")") != len(contents):
            return None
        tuples: dict = {}
        boxes = []
        for inner in contents:
            box = tuples.get(inner)
            if box is None:
                box = tuples[inner] = tuple(map(col, inner.split(",")))
            boxes.append(box)
        arities = {len(b) for b in tuples.values()}
        if min(arities) < 2:
            return None
    if len(arities) > 1 or any(c is False for c in cols.values()):
        return None
    return boxes, arities.pop()
