"""Transformer rules for statements and trees."""
from __future__ import annotations

import lark
from lark import Token, v_args

from ..errors import BtmError
from .ast_nodes import (Name, Num, SAssign, SChoose, SIf, SMonitor, SReturn, SubtreeDecl,
                        TBt, TComposite, TDecorator, TInstance, TRef, TreeDecl)
from .grammar import op_word as _op


class BehaviourRules:
    """Part of `parser._ToAst` (uses its `_loc`)."""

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
        mods, name, kids, selected = [], None, [], None
        for c in ch[1:]:
            if isinstance(c, lark.Tree) and c.data == "comp_mod":
                mods.append((str(c.children[0]), self._loc(c.children[0])))
            elif isinstance(c, lark.Tree) and c.data == "selected_mod":
                mods.append(("success_on_selected", self._loc(c.meta)))
                selected = [(str(x), self._loc(x)) for x in c.children]
            elif isinstance(c, Token) and c.type == "NAME":
                if name is not None:
                    raise BtmError(f"{kind} has two names, '{name}' and '{c}'", self._loc(c),
                                   "a composite has at most one name: `sequence NAME { … }`")
                name = str(c)
            else:
                kids.append(c)
        return TComposite(kind, mods, name, kids, self._loc(meta), selected)

    @v_args(meta=True)
    def bt_node(self, meta, ch):
        kind = str(ch[0].children[0])
        ports, name, kids = [], None, []
        for c in ch[1:]:
            if isinstance(c, lark.Tree) and c.data == "bt_ports":
                ports = [(str(p.children[0]), p.children[1], self._loc(p.children[0])) for p in c.children]
            elif isinstance(c, Token) and c.type == "NAME":
                name = str(c)
            else:
                kids.append(c)
        return TBt(kind, ports, name, kids, self._loc(meta))

    def bt_text(self, ch):
        """A port value that only time/frame ports take (1.5, "map"): kept as text."""
        return str(ch[0])

    @v_args(meta=True)
    def inverter(self, meta, ch):
        return TDecorator("inverter", ch[0], None, self._loc(meta))

    @v_args(meta=True)
    def tnot(self, meta, ch):
        return TDecorator("not", ch[0], None, self._loc(meta))

    @v_args(meta=True)
    def force(self, meta, ch):
        return TDecorator("force", ch[1], _op(ch[0]), self._loc(meta))

    def _counted(self, kind, meta, ch):
        tok = ch[0]
        arg = Num(int(tok), self._loc(tok)) if tok.type == "INT" else Name(str(tok), self._loc(tok))
        return TDecorator(kind, ch[1], arg, self._loc(meta))

    @v_args(meta=True)
    def repeat(self, meta, ch):
        return self._counted("repeat", meta, ch)

    @v_args(meta=True)
    def retry(self, meta, ch):
        return self._counted("retry", meta, ch)

    @v_args(meta=True)
    def timeout(self, meta, ch):
        return self._counted("timeout", meta, ch)

    @v_args(meta=True)
    def eternal_guard(self, meta, ch):
        return TDecorator("eternal_guard", ch[1], Name(str(ch[0]), self._loc(ch[0])), self._loc(meta))

    @v_args(meta=True)
    def one_shot(self, meta, ch):
        policy = str(ch[0].children[0]) if len(ch) == 2 else None
        return TDecorator("one_shot", ch[-1], policy, self._loc(meta))

    # ----- named decorators: `KIND NAME [arg] { child }` (and `repeat NAME INT child`)
    def dchild(self, ch):
        return ch[0]

    @v_args(meta=True)
    def inverter_named(self, meta, ch):
        return TDecorator("inverter", ch[1], None, self._loc(meta), str(ch[0]))

    @v_args(meta=True)
    def force_named(self, meta, ch):
        return TDecorator("force", ch[2], _op(ch[0]), self._loc(meta), str(ch[1]))

    def _counted_named(self, kind, meta, ch):
        d = self._counted(kind, meta, ch[1:])
        d.name = str(ch[0])
        return d

    @v_args(meta=True)
    def repeat_named(self, meta, ch):
        return self._counted_named("repeat", meta, ch)

    @v_args(meta=True)
    def retry_named(self, meta, ch):
        return self._counted_named("retry", meta, ch)

    @v_args(meta=True)
    def timeout_named(self, meta, ch):
        return self._counted_named("timeout", meta, ch)

    @v_args(meta=True)
    def eternal_guard_named(self, meta, ch):
        return TDecorator("eternal_guard", ch[2], Name(str(ch[1]), self._loc(ch[1])), self._loc(meta), str(ch[0]))

    @v_args(meta=True)
    def one_shot_named(self, meta, ch):
        policy = str(ch[1].children[0]) if len(ch) == 3 else None
        return TDecorator("one_shot", ch[-1], policy, self._loc(meta), str(ch[0]))

    @v_args(meta=True)
    def tinstance(self, meta, ch):
        """`go_right = move(1, 0)`."""
        return TInstance(str(ch[0]), str(ch[1]), list(ch[2:]), self._loc(ch[0]), self._loc(ch[1]))

    @v_args(meta=True)
    def tref(self, meta, ch):
        return TRef(str(ch[0]), self._loc(ch[0]))
