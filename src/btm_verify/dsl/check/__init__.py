"""Semantic checker: AST (dsl/ast_nodes.py) → checked `Model` (dsl/model/).

What it does, in order:
1. collects every declared name (one namespace for constants, enums and their
   members, variables, defines, tables, monitors, checks, actions, subtrees;
   specs and views have their own) and reports duplicates;
2. evaluates constants (ints, booleans, enum members, sets of values or tuples);
3. types the variables and their initial values;
4. types every expression, folding constants, substituting defines at their
   use sites, turning `case` into nested `Ite` and `clamp` into min/max.
   Integer expressions carry their static value interval as their type
   (`IntType(lo, hi)`, interval arithmetic), which is how an assignment that
   can leave its variable's domain, or a division by a range containing 0,
   is found;
5. checks actions, the environment update, the tree (expanding subtrees,
   giving every node a unique id) and the monitors;
6. turns temporal formulas into `Formula`s whose maximal temporal-free
   subformulas are single `Atom(expr)`s (monitors are then abstracted to
   p0, p1, … by `ltl.abstraction.abstract`);
7. checks specs and views.

Every problem is a `BtmError` with a Location and a hint; nothing else escapes.
The parts live in one module each (scopes, sets, exprs, tables, statements,
tree, formulas); `checker.Checker` combines them.
"""
from __future__ import annotations

from .checker import Checker, check

__all__ = ["Checker", "check"]
