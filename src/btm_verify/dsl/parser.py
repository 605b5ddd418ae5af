"""Parse .bt text into the plain AST of ast_nodes.py.

The grammar is `bt.lark` (grammar.py loads it). The `_ToAst` transformer has
one method per grammar rule and builds the AST dataclasses; nothing here knows
what a name means (that is the checker's job, dsl/check/). Syntax errors
become `BtmError` with file:line:col and the expected tokens in words
(syntax_errors.py).

Operators are normalised while building the AST: `!`→not, `&&`→and, `||`→or,
`->`→implies, `<->`→iff, `[]`→G, `<>`→F, `V`→R, `AG p`→PathE('A', Unop('G', p)).
"""
from __future__ import annotations

from typing import Callable

import lark
from lark import Token, Transformer, v_args

from ..errors import BtmError, Location
from .ast_nodes import ModelAst, ModelHeader
from .grammar import lark_parser
from .parse_behaviour import BehaviourRules
from .parse_decls import DeclRules
from .parse_exprs import ExprRules
from .syntax_errors import syntax_error

class _ToAst(DeclRules, BehaviourRules, ExprRules, Transformer):
    """lark parse tree → AST, one method per grammar rule (the rules live in
    parse_decls, parse_behaviour and parse_exprs). `where(line, col)` turns
    positions into Locations."""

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
