"""The independent interpreter of a checked `Model` (the oracle for the SMV lowering).

It reads only `dsl.model` and the monitor objects (`monitors.base`); it never
imports the IR, the SMV emitter or the trace reader, so a counterexample
replayed through it is checked by code that shares nothing with the code
that produced it.

One call of `Interpreter.tick` is one tick (`dsl/model/`, "Tick semantics"):

1. the prerequisite (if any) is evaluated on the pre-tick state; if false,
   the tree is not ticked: every status is None and every node memory is
   forgotten exactly as for a node that was not ticked (see below);
2. else the root is ticked once; nodes follow their docstrings in
   `dsl/model/`; statements run in order and each write makes a new
   stage that every later read in the tick sees;
3. the `environment` statements run (always, also when the prerequisite
   was false) and see the tick's stages;
4. the last stage of each variable is its next value; node memories follow
   `NodeMemory`: kept (updated) iff the node was ticked and returned
   running and so did every ancestor (a node that finishes stops its running
   descendants, as py_trees' stop(INVALID) does), else reset — except
   OneShot, whose memory changes only when it completes; monitor states are
   those after the last `commit`. docs/semantics.md has the table of every
   node kind and the py_trees class it follows. BehaviorTree.CPP/Nav2 kinds
   (`model.BtNode`) keep what their C++ halt() keeps instead (interp/btcpp.py,
   docs/btcpp-semantics.md).
"""
from __future__ import annotations

import itertools
import random as _random
from typing import Iterator, Mapping

from ..dsl import model as m
from ..errors import BtmError, InternalError
from . import btcpp, btcpp_runs
from .events import NodeEnter, NodeExit, Skipped, TickResult
from ..semantics import Status
from .expr import EvalError, compile_expr, in_domain
from .parallel import parallel_status
from .stages import stage_values, stages_read
from .statements import Statements
from .state import State

SUCCESS, FAILURE, RUNNING = Status.SUCCESS.value, Status.FAILURE.value, Status.RUNNING.value


class MissingChoice(BtmError):
    """`tick` needed a choice value that the caller did not give."""

    def __init__(self, name: str):
        super().__init__(f"no value given for choice {name!r}")
        self.name = name


class _NeedChoice(Exception):
    def __init__(self, name: str):
        self.name = name


class _Strict(Mapping):
    """Choices for enumeration: a missing one interrupts the tick."""

    def __init__(self, d):
        self.d = d

    def __getitem__(self, k):
        try:
            return self.d[k]
        except KeyError:
            raise _NeedChoice(k) from None

    def __iter__(self):
        return iter(self.d)

    def __len__(self):
        return len(self.d)


def monitors_used(model: m.Model) -> list[str]:
    """Names of the monitors that some monitor statement (tree or environment) uses."""
    return model.monitors_used()


class _Tick:
    """The working data of one tick."""

    __slots__ = ("values", "stages", "events", "statuses", "new_mem", "mon", "choices",
                 "used", "status", "frozen", "run", "runs")

    def __init__(self, state: State, choices, statuses):
        self.values = state.values_dict()
        self.stages = {k: [v] for k, v in state.vars}
        self.events = []
        self.statuses = statuses
        self.new_mem = {}
        self.mon = dict(state.monitors)
        self.choices = choices
        self.used = {}
        self.status = None  # the current action's decided status
        self.frozen = set()  # BT.CPP: nodes left running, untouched, by a running parent (btcpp.py)
        self.run = ""  # the run being ticked: "" first, "@<node>.<k>" re-runs in this tick (btcpp.rerun)
        self.runs = {}  # (node id, run) -> status


class Interpreter(Statements):
    """Executes ticks of `model` with the given monitor objects.

    ``monitors``: monitor name -> `DfaMonitor` | `SubsetMonitor` for every
    monitor that a monitor statement of the model uses (others are ignored;
    ``{}`` for a model without monitor statements).
    """

    def __init__(self, model: m.Model, monitors: Mapping | None = None):
        self.model = model
        self.monitor_objs = dict(monitors or {})
        self.var_names = tuple(model.variables)
        self.var_types = {n: v.type for n, v in model.variables.items()}
        self.nodes = model.nodes()
        ids = [n.id for n in self.nodes]
        if len(set(ids)) != len(ids):
            raise InternalError("interpreter: duplicate node ids in the model")
        self.node_by_id = {n.id: n for n in self.nodes}
        self.depth = {}
        self._depths(model.root, 0)
        self._fn_cache: dict[int, tuple] = {}
        self._stage_cache: dict[int, tuple] = {}

        # memory-bearing nodes, in pre-order
        self.memory_nodes = [n for n in self.nodes if self._has_memory(n)]
        self._mem_default = {n.id: self._memory_default(n) for n in self.memory_nodes}

        # statements, choices and monitors used
        all_stmts = model.statements()
        env_stmts = m.statements(model.environment)
        self._choice_domains: dict[str, tuple] = {}
        used_monitors = model.monitors_used()
        for s in all_stmts:
            if isinstance(s, m.Choose):
                prev = self._choice_domains.get(s.choice)
                if prev is not None and prev != tuple(s.values):
                    raise InternalError(f"interpreter: choice {s.choice!r} declared twice")
                self._choice_domains[s.choice] = tuple(s.values)
            if isinstance(s, m.ChooseExpr):  # the choice is an option index
                self._choice_domains[s.choice] = tuple(range(len(s.options)))
            if isinstance(s, m.Return) and any(s is x for x in env_stmts):
                raise InternalError("interpreter: `return` in the environment")
        for name in used_monitors:
            if name not in self.monitor_objs:
                raise BtmError(f"monitor {name!r} is used by the model but was not built",
                               hint="pass it to Interpreter(model, monitors)")
            if name not in model.monitors:
                raise InternalError(f"interpreter: monitor {name!r} has no declaration")
        for n in self.nodes:
            if isinstance(n, m.BtNode) and btcpp.choice_name(n):
                self._choice_domains[btcpp.choice_name(n)] = (False, True)
        self._choice_domains.update(self._rerun_choices(model))
        self.monitor_names = tuple(used_monitors)
        self._atoms = {
            name: tuple((p, self._fn(e)) for p, e in model.monitors[name].atoms.items())
            for name in used_monitors
        }
        self._prereq = self._fn(model.prerequisite) if model.prerequisite is not None else None

    # ------------------------------------------------------------------ structure

    def _rerun_choices(self, model) -> dict:
        """The choices of the runs after the first of a child that BT.CPP ticks
        again in the same tick: the choice's name followed by the run."""
        owner = {}
        for x in self.nodes:
            if isinstance(x, m.Action):
                for s in m.statements(x.body):
                    if isinstance(s, (m.Choose, m.ChooseExpr)):
                        owner.setdefault(x.id, []).append(s.choice)
            elif isinstance(x, m.BtNode) and btcpp.choice_name(x):
                owner.setdefault(x.id, []).append(btcpp.choice_name(x))
        out = {}
        for nid, runs in btcpp_runs.run_suffixes(model.root).items():
            for c in owner.get(nid, ()):
                for r in runs[1:]:
                    out[c + r] = self._choice_domains[c]
        return out

    def _depths(self, node, d):
        self.depth[node.id] = d
        for c in m.children(node):
            self._depths(c, d + 1)

    @staticmethod
    def _has_memory(n) -> bool:
        if isinstance(n, m.BtNode):
            return btcpp.default(n) is not None
        return (isinstance(n, (m.Sequence, m.Selector, m.Parallel)) and n.memory) or isinstance(
            n, (m.Repeat, m.Retry, m.Timeout, m.OneShot))

    @staticmethod
    def _memory_default(n):
        if isinstance(n, m.BtNode):
            return btcpp.default(n)
        if isinstance(n, (m.Sequence, m.Selector, m.Repeat, m.Retry, m.Timeout)):
            return 0
        if isinstance(n, m.Parallel):
            return (False,) * len(n.children)
        if isinstance(n, m.OneShot):
            return "pending"
        raise InternalError(n)

    def memory_domains(self) -> dict:
        """node id -> tuple of the values its memory can take."""
        out = {}
        for n in self.memory_nodes:
            if isinstance(n, m.BtNode):
                out[n.id] = btcpp.domain(n)
            elif isinstance(n, (m.Sequence, m.Selector)):
                out[n.id] = tuple(range(len(n.children)))
            elif isinstance(n, (m.Repeat, m.Retry)):
                out[n.id] = tuple(range(max(n.n, 1)))
            elif isinstance(n, m.Timeout):
                out[n.id] = tuple(range(n.n + 1))
            elif isinstance(n, m.Parallel):
                out[n.id] = tuple(itertools.product((False, True), repeat=len(n.children)))
            else:
                out[n.id] = ("pending", SUCCESS, FAILURE)
        return out

    def _fn(self, e: m.Expr):
        hit = self._fn_cache.get(id(e))
        if hit is None or hit[0] is not e:
            hit = (e, compile_expr(e, self.model.tables))
            self._fn_cache[id(e)] = hit
        return hit[1]

    # ------------------------------------------------------------------ states

    def init_domains(self) -> dict:
        """variable -> tuple of its possible initial values."""
        out = {}
        for name, v in self.model.variables.items():
            if v.init is not None:
                out[name] = (v.init,)
            elif v.init_choices:
                out[name] = tuple(v.init_choices)
            else:
                out[name] = tuple(v.type.values())
        return out

    def _default_memory(self):
        return tuple((n.id, self._mem_default[n.id]) for n in self.memory_nodes)

    def _initial_monitors(self):
        return tuple((name, self.monitor_objs[name].initial) for name in self.monitor_names)

    def initial_states(self) -> Iterator[State]:
        """Every initial state: the product of the initial values of the
        variables without `init_expr`; each variable with one then takes its
        expression's value on those (in dependency order)."""
        doms = self.init_domains()
        mem, mon = self._default_memory(), self._initial_monitors()
        free = [n for n in self.var_names if self.model.variables[n].init_expr is None]
        for combo in itertools.product(*(doms[n] for n in free)):
            yield State(self._initial_values(dict(zip(free, combo))), mem, mon)

    def random_initial_state(self, rng: _random.Random) -> State:
        doms = self.init_domains()
        free = {n: rng.choice(doms[n]) for n in self.var_names if self.model.variables[n].init_expr is None}
        return State(self._initial_values(free), self._default_memory(), self._initial_monitors())

    def _initial_values(self, vals: dict) -> tuple:
        """Complete `vals` with the variables whose initial value is an expression."""
        pending = [n for n in self.var_names if n not in vals]
        while pending:
            ready = [n for n in pending
                     if set(m.variables_read(self.model.variables[n].init_expr)) <= set(vals)]
            if not ready:
                raise InternalError(f"interpreter: initial values of {pending} depend on each other")
            for n in ready:
                v = self._fn(self.model.variables[n].init_expr)(vals, None)
                if not in_domain(self.var_types[n], v):
                    raise EvalError(f"the initial value {v!r} of {n} is outside its domain {self.var_types[n]}")
                vals[n] = v
            pending = [n for n in pending if n not in vals]
        return tuple((n, vals[n]) for n in self.var_names)

    def make_state(self, values: Mapping, memory: Mapping | None = None,
                   monitors: Mapping | None = None) -> State:
        """A State from plain dicts; memory and monitor states default to initial.

        Raises KeyError if a variable is missing, ValueError on unknown keys."""
        extra = set(values) - set(self.var_names)
        if extra:
            raise ValueError(f"unknown variables: {sorted(extra)}")
        memory = dict(memory or {})
        monitors = dict(monitors or {})
        if set(memory) - set(self._mem_default):
            raise ValueError(f"unknown memory nodes: {sorted(set(memory) - set(self._mem_default))}")
        if set(monitors) - set(self.monitor_names):
            raise ValueError(f"unknown monitors: {sorted(set(monitors) - set(self.monitor_names))}")
        return State(
            tuple((n, values[n]) for n in self.var_names),
            tuple((n.id, memory.get(n.id, self._mem_default[n.id])) for n in self.memory_nodes),
            tuple((k, monitors.get(k, self.monitor_objs[k].initial)) for k in self.monitor_names),
        )

    def choice_domains(self) -> dict:
        """choice name -> tuple of values, for every `Choose` (tree and environment)."""
        return dict(self._choice_domains)

    def random_choices(self, rng: _random.Random) -> dict:
        return {k: rng.choice(v) for k, v in self._choice_domains.items()}

    # ------------------------------------------------------------------ specs

    def holds(self, expr: m.Expr, state: State, tick_result: TickResult | None = None) -> bool:
        """Truth of a spec atom: variables read the pre-tick `state`,
        `NodeStatus` reads ``tick_result.statuses`` ('active' = ticked),
        `Stage` (after(x), after(x, n)) the tick's stages (stages.py)."""
        return bool(self.evaluate(expr, state, tick_result))

    def evaluate(self, expr: m.Expr, state: State, tick_result: TickResult | None = None):
        sts = None
        if tick_result is not None:  # status atoms: some run of the node in this tick returned it
            sts = tick_result.returned() if tick_result.runs else tick_result.statuses
        wanted = self._stage_keys(expr)
        vals = state._d
        if wanted:
            if tick_result is None:
                raise InternalError("a spec reading after(…) evaluated without its tick")
            vals = {**vals, **stage_values(self, wanted, state, tick_result)}
        return self._fn(expr)(vals, sts)

    def _stage_keys(self, expr: m.Expr) -> tuple:
        hit = self._stage_cache.get(id(expr))
        if hit is None or hit[0] is not expr:
            hit = (expr, stages_read(expr))
            self._stage_cache[id(expr)] = hit
        return hit[1]

    # ------------------------------------------------------------------ ticks

    def tick(self, state: State, choices: Mapping) -> TickResult:
        """One tick from `state`. ``choices`` maps choice names to values; only
        those read are needed (`MissingChoice` otherwise), extra ones are ignored."""
        try:
            return self._tick(state, _Strict(choices))
        except _NeedChoice as exc:
            raise MissingChoice(exc.name) from None

    def successors(self, state: State) -> Iterator[tuple[dict, TickResult]]:
        """Every distinct tick from `state`: pairs (choices read, result).

        Choices that a tick does not read are left out, so each pair stands
        for every full choice assignment that extends it (the pairs partition
        the product of `choice_domains()`)."""
        stack = [{}]
        while stack:
            partial = stack.pop()
            try:
                r = self._tick(state, _Strict(partial))
            except _NeedChoice as need:
                if need.name in partial:  # pragma: no cover - defensive
                    raise InternalError("interpreter: choice enumeration loops")
                for v in reversed(self._choice_domains[need.name]):
                    stack.append({**partial, need.name: v})
                continue
            yield dict(partial), r

    def _tick(self, state: State, choices) -> TickResult:
        statuses = {n.id: None for n in self.nodes}
        t = _Tick(state, choices, statuses)
        mem = dict(state.memory)
        ticked = True
        if self._prereq is not None and not self._prereq(t.values, None):
            ticked = False
            t.events.append(Skipped())
        else:
            self._node(self.model.root, t, mem)
            self._drop_stopped(self.model.root, t, True)
        t.status = None
        self._body(self.model.environment, None, t)

        new_mem = self._memory_after(self.memory_nodes, t, mem)
        nxt = State(
            tuple((k, t.values[k]) for k in self.var_names),
            tuple(new_mem),
            tuple((k, t.mon[k]) for k in self.monitor_names),
        )
        return TickResult(
            statuses=statuses,
            events=tuple(t.events),
            next_state=nxt,
            stages={k: tuple(v) for k, v in t.stages.items()},
            choices=dict(t.used),
            ticked=ticked,
            runs=dict(t.runs),
        )

    def _memory_after(self, nodes, t: _Tick, mem: dict) -> list:
        """(id, memory) of the memory-bearing `nodes` after a run (a tick, or a
        child's run that BT.CPP follows by another in the same tick)."""
        new_mem = []
        for n in nodes:
            if n.id in t.new_mem:
                new_mem.append((n.id, t.new_mem[n.id]))
            elif isinstance(n, m.BtNode):  # not ticked (or halted): BT.CPP's halt()
                new_mem.append((n.id, btcpp.not_ticked(n, mem[n.id])))
            elif isinstance(n, m.OneShot):
                new_mem.append((n.id, mem[n.id]))
            else:
                new_mem.append((n.id, self._mem_default[n.id]))
        keep = btcpp.parked(nodes, dict(new_mem))  # left running under PathLongerOnApproach
        return [(k, mem[k] if k in keep else v) for k, v in new_mem]

    def _rerun(self, child: m.Node, run: str, t: _Tick, mem: dict) -> str:
        """Tick `child` again in this tick (BT.CPP's Repeat/Retry/RecoveryNode
        loop): its last run completed, so its subtree is settled first
        (halted where BT.CPP halts, `mem` updated in place: the new run reads
        it), then ticked as run `t.run + run`."""
        self._drop_stopped(child, t, False)
        inside = [x for x in m.walk(child) if x.id in self._mem_default]
        for k, v in self._memory_after(inside, t, mem):
            mem[k] = v
            t.new_mem.pop(k, None)
        t.frozen -= {x.id for x in m.walk(child)}
        saved, t.run = t.run, t.run + run
        try:
            return self._node(child, t, mem)
        finally:
            t.run = saved

    # ------------------------------------------------------------------ nodes

    def _drop_stopped(self, node: m.Node, t: _Tick, alive: bool) -> None:
        """Forget the memory of every node stopped in this tick.

        py_trees: a node that returns success or failure calls `stop` on its
        children, which `stop(INVALID)`s every child still running and so on
        down (Parallel.stop, Decorator.stop); that resets their memory. So a
        node keeps its memory only if it and every ancestor returned running
        in this tick. OneShot's latched status survives a stop (py_trees'
        OneShot.terminate ignores INVALID)."""
        frozen = node.id in t.frozen
        if isinstance(node, m.BtNode):
            if not alive and node.id in t.new_mem and (t.statuses[node.id] == RUNNING or frozen):
                t.new_mem[node.id] = (btcpp.not_ticked if frozen else btcpp.halted)(node, t.new_mem[node.id])
        elif not alive and node.id in t.new_mem and not isinstance(node, m.OneShot):
            del t.new_mem[node.id]
        alive = alive and (t.statuses[node.id] == RUNNING or frozen)
        for c in m.children(node):
            self._drop_stopped(c, t, alive)

    def _node(self, node: m.Node, t: _Tick, mem: dict) -> str:
        d = self.depth[node.id]
        t.events.append(NodeEnter(node.id, d))
        s = self._status(node, t, mem)
        t.statuses[node.id] = s
        t.runs[(node.id, t.run)] = s
        t.events.append(NodeExit(node.id, s, d))
        return s

    def _status(self, node: m.Node, t: _Tick, mem: dict) -> str:
        if isinstance(node, m.Check):
            return SUCCESS if self._fn(node.cond)(t.values, None) else FAILURE
        if isinstance(node, m.Action):
            t.status = None
            self._body(node.body, node.id, t)
            s = t.status or SUCCESS
            t.status = None
            return s
        if isinstance(node, (m.Sequence, m.Selector)):
            return self._seq_sel(node, t, mem)
        if isinstance(node, m.Parallel):
            return self._parallel(node, t, mem)
        if isinstance(node, m.DECORATORS):
            return self._decorator(node, t, mem)
        if isinstance(node, m.BtNode):
            return btcpp.tick(self, node, t, mem)
        raise InternalError(f"interpreter: unknown node type {type(node).__name__}")

    def _seq_sel(self, node, t: _Tick, mem: dict) -> str:
        stop_on = FAILURE if isinstance(node, m.Sequence) else SUCCESS
        done = SUCCESS if isinstance(node, m.Sequence) else FAILURE
        start = mem[node.id] if node.memory else 0
        for i in range(start, len(node.children)):
            s = self._node(node.children[i], t, mem)
            if s == RUNNING:
                if node.memory:
                    t.new_mem[node.id] = i
                return RUNNING
            if s == stop_on:
                return s
        return done

    def _parallel(self, node: m.Parallel, t: _Tick, mem: dict) -> str:
        already = mem[node.id] if node.memory else (False,) * len(node.children)
        sts = [SUCCESS if done else self._node(c, t, mem) for done, c in zip(already, node.children)]
        res = parallel_status(node, sts)
        if res == RUNNING and node.memory:
            t.new_mem[node.id] = tuple(a or s == SUCCESS for a, s in zip(already, sts))
        return res

    def _decorator(self, node, t: _Tick, mem: dict) -> str:
        if isinstance(node, m.OneShot):
            if mem[node.id] != "pending":
                return mem[node.id]
            s = self._node(node.child, t, mem)
            if s in node.latches:
                t.new_mem[node.id] = s
            return s
        if isinstance(node, m.EternalGuard):
            if not self._fn(node.cond)(t.values, None):
                return FAILURE  # the child is not ticked (a running child is stopped)
            return self._node(node.child, t, mem)
        s = self._node(node.child, t, mem)
        if isinstance(node, m.Inverter):
            return {SUCCESS: FAILURE, FAILURE: SUCCESS}.get(s, s)
        if isinstance(node, m.Force):
            return node.target if s == node.source else s
        if isinstance(node, m.Repeat):
            return self._count(node, s, SUCCESS, t, mem)
        if isinstance(node, m.Retry):
            return self._count(node, s, FAILURE, t, mem)
        if isinstance(node, m.Timeout):
            if s != RUNNING:
                return s
            if mem[node.id] >= node.n:
                return FAILURE  # stops the running child (see _drop_stopped)
            t.new_mem[node.id] = mem[node.id] + 1
            return RUNNING
        raise InternalError(f"interpreter: unknown decorator {type(node).__name__}")

    @staticmethod
    def _count(node, s: str, counted: str, t: _Tick, mem: dict) -> str:
        """Repeat (counted = success) and Retry (counted = failure): the n-th
        counted child status of the run is returned, earlier ones are running;
        the other two statuses pass through."""
        if s == counted:
            count = mem[node.id] + 1
            if count >= node.n:
                return counted
            t.new_mem[node.id] = count
            return RUNNING
        if s == RUNNING:
            t.new_mem[node.id] = mem[node.id]
        return s
