"""The independent interpreter of the checked Model (replay oracle, simulation).

Never imports ir/, smv/ or traces/: it must not share the code it checks.
"""
from .events import (Choice, ChoiceMade, MonitorStep, NodeEnter, NodeExit, Returned, Skipped,
                     TickResult, Write)
from .expr import EvalError, compile_expr, div_trunc, evaluate, mod_trunc
from .explore import (ExplorationLimit, Graph, Lasso, check_invariant, check_ltl, explore, replay,
                      reachable_pairs)
from .interpreter import Interpreter, MissingChoice, monitors_used
from .state import State

__all__ = [
    "Interpreter", "State", "monitors_used", "TickResult", "replay", "explore", "check_invariant",
    "reachable_pairs", "Graph", "check_ltl", "Lasso", "ExplorationLimit", "MissingChoice", "EvalError",
    "NodeEnter", "NodeExit", "Write", "Choice", "ChoiceMade", "MonitorStep", "Returned",
    "Skipped", "compile_expr", "evaluate", "div_trunc", "mod_trunc",
]
