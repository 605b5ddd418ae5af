"""Transformer rules for declarations: constants, enums, variables, types, defines,
tables, monitors, checks, actions, update, prerequisite, specs, views."""
from __future__ import annotations

from lark import Token, v_args

from .ast_nodes import (ActionDecl, BoolT, CheckDecl, ConstDecl, DefineDecl, EnumDecl, ImportDecl,
                        ModelHeader, MonitorLtl, MonitorNever, NamedT, Num, PrereqDecl, RangeT, SetT, SpecDecl,
                        TableDecl, UpdateDecl, VarDecl, ViewDecl)
from .grammar import op_word as _op


class DeclRules:
    """Part of `parser._ToAst` (uses its `_loc`, `where`, `parse_formula`)."""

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
    def set_type(self, meta, ch):
        return SetT(ch[0], self._loc(meta))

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
        return CheckDecl(str(ch[0]), ch[-1], False, self._loc(ch[0]), ch[1] if len(ch) == 3 else [])

    @v_args(meta=True)
    def env_check_decl(self, meta, ch):
        return CheckDecl(str(ch[0]), ch[-1], True, self._loc(ch[0]), ch[1] if len(ch) == 3 else [])

    @v_args(meta=True)
    def action_decl(self, meta, ch):
        return ActionDecl(str(ch[0]), ch[-1], self._loc(ch[0]), ch[1] if len(ch) == 3 else [])

    def params(self, ch):
        return [(str(t), self._loc(t)) for t in ch]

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
    def lemma_decl(self, meta, ch):
        return SpecDecl(str(ch[0]), "lemma", ch[-1], self._loc(ch[0]))

    @v_args(meta=True)
    def import_decl(self, meta, ch):
        return ImportDecl(str(ch[0]), str(ch[1])[1:-1], self._loc(ch[1]), self._loc(meta))

    @v_args(meta=True)
    def view_decl(self, meta, ch):
        return ViewDecl(str(ch[0]), list(ch[1:]), self._loc(ch[0]))

    def view_item(self, ch):
        return (str(ch[0]), ch[1], self._loc(ch[0]))
