"""Parse .bt text into the plain AST of ast.py.

The grammar is `bt.lark` (grammar.py loads it). The `_ToAst` transformer has
one method per grammar rule and builds the AST dataclasses; nothing here knows
what a name means (that is the checker's job, dsl/check/). Syntax errors
become `BtmError` with file:line:col and the expected tokens in words
(syntax_errors.py).

Operators are normalised while building the AST: `!`→not, `&&`→and, `||`→or,
`->`→implies, `<->`→iff, `[]`→G, `<>`→F, `V`→R, `AG p`→PathE('A', Unop('G', p)).
"""
from __future__ import annotations

import re
from typing import Callable

import lark
from lark import Token, Transformer, v_args

from ..errors import BtmError, Location
from .ast_nodes import (ActionDecl, BoolLit, BoolT, Binop, CaseE, Call, CheckDecl, ConstDecl, DefineDecl,
                  EnumDecl, InE, IteE, ModelAst, ModelHeader, MonitorLtl, MonitorNever, Name, NamedT,
                  NodeRef, Num, PathE, PrereqDecl, RangeE, RangeT, SAssign, SChoose, SetE, SIf,
                  SMonitor, SpecDecl, SReturn, SubtreeDecl, TableDecl, TComposite, TDecorator,
                  TRef, TreeDecl, TupleE, Unop, UpdateDecl, VarDecl, ViewDecl)
from .grammar import lark_parser
from .syntax_errors import syntax_error

_OPS = {"!": "not", "&&": "and", "||": "or", "->": "implies", "<->": "iff", "[]": "G", "<>": "F", "V": "R"}


_NUMSET_TOKEN = re.compile(
    r"(?P<range>-?[0-9]+\.\.-?[0-9]+)|(?P<num>-?[0-9]+)|(?P<open>\()|(?P<close>\))|(?P<comma>,)"
    r"|(?P<ws>\s+)|(?P<bad>.)")



def _op(tok) -> str:
    s = str(tok.children[0]) if isinstance(tok, lark.Tree) else str(tok)
    return _OPS.get(s, s)


class _ToAst(Transformer):
    """lark parse tree → AST. `where(line, col)` turns positions into Locations."""

    def __init__(self, where: Callable[[int, int], Location], file: str, parse_formula):
        super().__init__(visit_tokens=False)
        self.where = where
        self.file = file
        self.parse_formula = parse_formula

    def _loc(self, meta_or_tok) -> Location:
        if isinstance(meta_or_tok, Token):
            return self.where(meta_or_tok.line, meta_or_tok.column)
        if getattr(meta_or_tok, "empty", False):
            return self.where(1, 1)
        return self.where(meta_or_tok.line, meta_or_tok.column)

    # ----- top level
    @v_args(meta=True)
    def start(self, meta, ch):
        header = ch[0] if ch and isinstance(ch[0], ModelHeader) else None
        decls = []
        for d in ch[1:] if header else ch:
            decls.extend(d if isinstance(d, list) else [d])
        return ModelAst(self.file, header, decls)

    def formula_only(self, ch):
        return ch[0]

    @v_args(meta=True)
    def model_header(self, meta, ch):
        return ModelHeader(str(ch[0]), self._loc(meta))

    @v_args(meta=True)
    def const_decl(self, meta, ch):
        return ConstDecl(str(ch[0]), ch[1], self._loc(ch[0]))

    @v_args(meta=True)
    def enum_decl(self, meta, ch):
        return EnumDecl(str(ch[0]), [(str(t), self._loc(t)) for t in ch[1:]], self._loc(ch[0]))

    def _vars(self, ch, env):
        for d in ch:
            d.env = env
        return list(ch)

    def blackboard_decl(self, ch):
        return self._vars(ch, False)

    def environment_decl(self, ch):
        return self._vars(ch, True)

    @v_args(meta=True)
    def var_decl(self, meta, ch):
        init = ch[2] if len(ch) > 2 else None
        return VarDecl(str(ch[0]), ch[1], init, False, self._loc(ch[0]))

    def init_value(self, ch):
        return ("value", ch[0])

    def init_any(self, ch):
        return ("any", ch[0] if ch else None)

    @v_args(meta=True)
    def bool_type(self, meta, ch):
        return BoolT(self._loc(meta))

    @v_args(meta=True)
    def named_type(self, meta, ch):
        return NamedT(str(ch[0]), self._loc(ch[0]))

    @v_args(meta=True)
    def range_type(self, meta, ch):
        return RangeT(ch[0], ch[1], self._loc(meta))

    @v_args(meta=True)
    def define_decl(self, meta, ch):
        return DefineDecl(str(ch[0]), ch[1], self._loc(ch[0]))

    @v_args(meta=True)
    def table_decl(self, meta, ch):
        name, *params, result, src = ch
        kind, rows, default, file, file_loc = src
        return TableDecl(str(name), params, result, rows, default, file, file_loc, self._loc(name))

    def param_untyped(self, ch):
        return (str(ch[0]), None, self._loc(ch[0]))

    def param_typed(self, ch):
        return (str(ch[0]), ch[1], self._loc(ch[0]))

    def table_inline(self, ch):
        rows = [c for c in ch if not (isinstance(c, tuple) and c[0] == "else")]
        default = [c[1] for c in ch if isinstance(c, tuple) and c[0] == "else"]
        return ("inline", rows, default[0] if default else None, None, None)

    @v_args(meta=True)
    def table_row(self, meta, ch):
        return (ch[0], ch[1], self._loc(meta))

    def table_else(self, ch):
        return ("else", ch[0])

    def table_file(self, ch):
        tok = ch[0]
        return ("file", None, ch[1] if len(ch) > 1 else None, str(tok)[1:-1], self._loc(tok))

    @v_args(meta=True)
    def neg_int(self, meta, ch):
        return Num(-int(ch[0]), self._loc(meta))

    @v_args(meta=True)
    def monitor_ltl(self, meta, ch):
        return MonitorLtl(str(ch[0]), ch[1], self._loc(ch[0]))

    @v_args(meta=True)
    def monitor_never(self, meta, ch):
        tok = ch[1]
        where = ch[2] if len(ch) > 2 else []
        return MonitorNever(str(ch[0]), str(tok)[1:-1], self._loc(tok), where, self._loc(ch[0]))

    def where_clause(self, ch):
        return list(ch)

    def where_item(self, ch):
        return (str(ch[0]), ch[1], self._loc(ch[0]))

    def formula_src(self, ch):
        c = ch[0]
        if isinstance(c, Token) and c.type == "STRING":
            return self.parse_formula(c)
        return c

    @v_args(meta=True)
    def check_decl(self, meta, ch):
        return CheckDecl(str(ch[0]), ch[1], False, self._loc(ch[0]))

    @v_args(meta=True)
    def env_check_decl(self, meta, ch):
        return CheckDecl(str(ch[0]), ch[1], True, self._loc(ch[0]))

    @v_args(meta=True)
    def action_decl(self, meta, ch):
        return ActionDecl(str(ch[0]), ch[1], self._loc(ch[0]))

    @v_args(meta=True)
    def update_decl(self, meta, ch):
        return UpdateDecl(ch[0], self._loc(meta))

    @v_args(meta=True)
    def prereq_decl(self, meta, ch):
        return PrereqDecl(ch[0], self._loc(meta))

    @v_args(meta=True)
    def spec_decl(self, meta, ch):
        return SpecDecl(str(ch[0]), _op(ch[1]), ch[2], self._loc(ch[0]))

    @v_args(meta=True)
    def view_decl(self, meta, ch):
        return ViewDecl(str(ch[0]), list(ch[1:]), self._loc(ch[0]))

    def view_item(self, ch):
        return (str(ch[0]), ch[1], self._loc(ch[0]))

    # ----- statements
    def block(self, ch):
        return list(ch)

    @v_args(meta=True)
    def assign(self, meta, ch):
        return SAssign(str(ch[0]), ch[1], self._loc(ch[0]))

    @v_args(meta=True)
    def choose(self, meta, ch):
        return SChoose(str(ch[0]), ch[1] if len(ch) > 1 else None, self._loc(ch[0]))

    @v_args(meta=True)
    def monitor_stmt(self, meta, ch):
        policy = _op(ch[3]) if len(ch) > 3 else None
        return SMonitor(str(ch[0]), _op(ch[1]), str(ch[2]), policy, self._loc(ch[2]), self._loc(ch[0]))

    @v_args(meta=True)
    def if_stmt(self, meta, ch):
        other = ch[2] if len(ch) > 2 else []
        if isinstance(other, SIf):
            other = [other]
        return SIf(ch[0], ch[1], other, self._loc(meta))

    @v_args(meta=True)
    def return_stmt(self, meta, ch):
        return SReturn(ch[0], self._loc(meta))

    # ----- trees
    @v_args(meta=True)
    def tree_decl(self, meta, ch):
        return TreeDecl(ch[0], self._loc(meta))

    @v_args(meta=True)
    def subtree_decl(self, meta, ch):
        return SubtreeDecl(str(ch[0]), ch[1], self._loc(ch[0]))

    @v_args(meta=True)
    def composite(self, meta, ch):
        kind = _op(ch[0])
        kind = "selector" if kind == "fallback" else kind
        mods, name, kids = [], None, []
        for c in ch[1:]:
            if isinstance(c, lark.Tree) and c.data == "comp_mod":
                mods.append((str(c.children[0]), self._loc(c.children[0])))
            elif isinstance(c, Token) and c.type == "NAME":
                if name is not None:
                    raise BtmError(f"{kind} has two names, '{name}' and '{c}'", self._loc(c),
                                   "a composite has at most one name: `sequence NAME { … }`")
                name = str(c)
            else:
                kids.append(c)
        return TComposite(kind, mods, name, kids, self._loc(meta))

    @v_args(meta=True)
    def inverter(self, meta, ch):
        return TDecorator("inverter", ch[0], None, self._loc(meta))

    @v_args(meta=True)
    def tnot(self, meta, ch):
        return TDecorator("not", ch[0], None, self._loc(meta))

    @v_args(meta=True)
    def force(self, meta, ch):
        return TDecorator("force", ch[1], _op(ch[0]), self._loc(meta))

    @v_args(meta=True)
    def repeat(self, meta, ch):
        tok = ch[0]
        arg = Num(int(tok), self._loc(tok)) if tok.type == "INT" else Name(str(tok), self._loc(tok))
        return TDecorator("repeat", ch[1], arg, self._loc(meta))

    @v_args(meta=True)
    def one_shot(self, meta, ch):
        return TDecorator("one_shot", ch[0], None, self._loc(meta))

    @v_args(meta=True)
    def tref(self, meta, ch):
        return TRef(str(ch[0]), self._loc(ch[0]))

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
        with one regular expression instead of the grammar (about 50x faster)."""
        tok = ch[0]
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
                if kind == "num":
                    item = Num(int(m.group()), loc(k))
                else:
                    lo, hi = m.group().split("..")
                    item = RangeE(Num(int(lo), loc(k)), Num(int(hi), loc(k)), loc(k))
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


def parse(text: str, file: str = "<string>") -> ModelAst:
    """Parse a whole .bt text into a `ModelAst`. Raises BtmError on syntax errors."""

    def where(line, col):
        return Location(file, line, col)

    return _parse(text, file, where, "start")


def _parse(text: str, file: str, where: Callable[[int, int], Location], start: str):
    """Parse `text` from the grammar's `start` symbol; a quoted formula inside is
    parsed recursively with locations shifted to where the string stands."""
    def parse_formula(tok: Token):
        inner = str(tok)[1:-1]
        line0, col0 = tok.line, tok.column + 1

        def where2(line, col):
            return Location(file, line0 + line - 1, (col0 + col - 1) if line == 1 else col)

        return _parse(inner, file, where2, "formula_only")

    try:
        tree = lark_parser().parse(text, start=start)
    except lark.exceptions.UnexpectedInput as exc:
        raise syntax_error(exc, text, where) from None
    except lark.exceptions.LarkError as exc:  # pragma: no cover - defensive
        raise BtmError(f"syntax error: {exc}", where(1, 1)) from None
    try:
        return _ToAst(where, file, parse_formula).transform(tree)
    except lark.exceptions.VisitError as exc:
        if isinstance(exc.orig_exc, BtmError):
            raise exc.orig_exc from None
        raise
