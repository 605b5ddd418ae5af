"""Statements of an action body, run by the interpreter (interp/interpreter.py).

`Statements` is a mixin of `Interpreter`: it reads the interpreter's
`var_types`, compiled expressions (`_fn`), monitor objects and their atoms.
Each write checks the variable's domain, makes a new stage that every later
read of the tick sees, and records a `Write` event; a choice reads the tick's
value (per run of a re-ticked child: `t.run`); `return` sets the node's status
once (the first return wins); a monitor `test` steps without keeping the new
state, a `commit` keeps it (or resets it by its policy) and writes the verdict.
"""
from __future__ import annotations

from ..dsl import model as m
from ..errors import BtmError, InternalError
from ..semantics import Status
from .events import Choice, MonitorStep, Returned, Write
from .expr import EvalError, in_domain

SUCCESS, FAILURE, RUNNING = Status.SUCCESS.value, Status.FAILURE.value, Status.RUNNING.value


class Statements:
    """`t` in every method is the tick in progress (`interpreter._Tick`)."""

    def _write(self, t, var: str, new, node, stmt):
        typ = self.var_types.get(var)
        if typ is None:
            raise InternalError(f"interpreter: write to unknown variable {var!r}")
        if not in_domain(typ, new):
            raise EvalError(f"{stmt.id}: value {new!r} out of the domain {typ} of {var}",
                            getattr(stmt, "loc", None))
        old = t.values[var]
        t.values[var] = new
        t.stages[var].append(new)
        t.events.append(Write(var, old, new, node, stmt.id))

    def _body(self, body, node: str | None, t):
        for s in body:
            if isinstance(s, m.Assign):
                self._write(t, s.var, self._fn(s.expr)(t.values, None), node, s)
            elif isinstance(s, m.Choose):
                name = s.choice + t.run
                v = t.choices[name]
                if v not in s.values:
                    raise BtmError(f"choice {name!r}: {v!r} is not one of {list(s.values)}")
                t.used[name] = v
                t.events.append(Choice(name, v, node, s.id))
                self._write(t, s.var, v, node, s)
            elif isinstance(s, m.ChooseExpr):
                name = s.choice + t.run
                k = t.choices[name]
                if k not in range(len(s.options)):
                    raise BtmError(f"choice {name!r}: {k!r} is not an option index 0..{len(s.options) - 1}")
                t.used[name] = k
                t.events.append(Choice(name, k, node, s.id))
                self._write(t, s.var, self._fn(s.options[k])(t.values, None), node, s)
            elif isinstance(s, m.If):
                branch = s.then if self._fn(s.cond)(t.values, None) else s.other
                self._body(branch, node, t)
            elif isinstance(s, m.MonitorStmt):
                self._monitor(s, node, t)
            elif isinstance(s, m.Return):
                if t.status is None:
                    st = self._fn(s.status)(t.values, None)
                    if st not in (SUCCESS, FAILURE, RUNNING):
                        raise InternalError(f"interpreter: {s.id} returns {st!r}")
                    t.status = st
                    t.events.append(Returned(node, s.id, st))
            else:
                raise InternalError(f"interpreter: unknown statement {type(s).__name__}")

    def _monitor(self, s: m.MonitorStmt, node, t):
        mon = self.monitor_objs[s.monitor]
        valuation = {p: bool(fn(t.values, None)) for p, fn in self._atoms[s.monitor]}
        before = t.mon[s.monitor]
        after = mon.step(before, valuation)
        verdict = mon.verdict(after)
        if s.mode == "test":
            kept = before
        elif s.mode == "commit":
            kept = after
            if s.reset == "reset" and verdict in ("safe", "unsafe"):
                kept = mon.initial
            elif s.reset == "reset_on_failure" and verdict == "unsafe":
                kept = mon.initial
            elif s.reset not in ("reset", "reset_on_failure", "no_reset"):
                raise InternalError(f"interpreter: unknown reset policy {s.reset!r}")
        else:
            raise InternalError(f"interpreter: unknown monitor mode {s.mode!r}")
        t.mon[s.monitor] = kept
        t.events.append(MonitorStep(s.monitor, s.mode, before, after, verdict, node, s.id,
                                    kept, tuple(sorted(valuation.items()))))
        self._write(t, s.var, verdict, node, s)
