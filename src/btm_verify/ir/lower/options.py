"""The lowering's options (each a measured performance choice; defaults are the best found)."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class LowerOptions:
    liveness: bool = True  # variables not observable across ticks become definitions
    table_invar_rows: int = 32  # a table with at least this many rows: one aux VAR + INVAR per call
    atom_invar_size: int = 60  # a monitor atom bigger than this: aux VAR + INVAR
    pin_unused_choices: bool = True  # INVAR: a choice whose statement does not run takes its first value
    materialize_size: int | None = 40  # a define this big read twice or more: VAR + INVAR (None: never)
    permute_sets: bool = True  # try several coordinate orders for tuple sets
    subtree_order: bool = True  # trees with BT.CPP nodes: VARs declared by subtree (order.py; the BDD order)
    gf_as_ctl: bool = True  # LTL `G F p` (p without temporal operators) is checked as CTL `AG AF p`
    safety_as_invariant: bool = True  # a syntactically safe LTL spec: invariant over its monitors (safety.py)
