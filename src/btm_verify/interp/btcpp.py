"""Tick and halt of the BehaviorTree.CPP 4 / Nav2 node kinds (`model.BtNode`),
for the interpreter. Each function follows the source file named in
dsl/btcpp_kinds.py; docs/btcpp-semantics.md has the table and the surprises.

Conventions (the interpreter's, see interpreter.py):
* `tick(ip, n, t, mem)` returns n's status; it reads n's memory `mem[n.id]`
  and writes the value after this tick to `t.new_mem[n.id]` exactly as the
  BT.CPP tick leaves its members (also when it returns success/failure).
* A node that returned running but whose ancestors did not ("halted" by an
  ancestor's resetChildren/haltChild), or a running node that is not ticked
  again (halted by its parent), gets `halted(n, value)`: what BT.CPP's
  halt() leaves. BT.CPP calls halt() only on RUNNING nodes.
* WhileDoElse returns running while its condition runs without halting a
  running branch: that branch is `freeze`d (memory kept, not ticked).
* Where BT.CPP ticks a child again in the same tick, so does this: Repeat /
  RetryUntilSuccessful after a child that was running and now completes
  (the loop goes on: a second run, which returns running by the wake-up
  rule if it completes at once with work left), and RecoveryNode after a
  recovery that succeeds (main again, and so on while retry_count_ <
  number_of_retries: main up to N+1 runs, the recovery up to N). `rerun`
  ticks run k >= 2 of a child as run "@<node>.<k>"; how many runs a child
  has, their numbers, names and tick order are in btcpp_runs.py. A re-run's
  leaves' choices are named `<choice>@<node>.<k>`, and it starts from the
  memory its last run left (halted as BT.CPP halts).
* Time, goals and paths are choices: `<id>.open` (gates), `<id>.elapsed`
  (Delay), `<id>.fired` (Timeout), each False/True per tick.
"""
from __future__ import annotations

from ..dsl import model as m
from ..dsl.btcpp_kinds import switch_cases, threshold
from ..errors import InternalError
from ..semantics import Status
from .btcpp_runs import apart, run_name

S, F, R, K = (Status.SUCCESS.value, Status.FAILURE.value, Status.RUNNING.value, Status.SKIPPED.value)
GATES_RUNNING = ("RateController", "DistanceController", "SpeedController", "GoalUpdatedController")
CHOICE = {**{g: "open" for g in GATES_RUNNING + ("SingleTrigger", "PathLongerOnApproach")},
          "Delay": "elapsed", "Timeout": "fired"}


def choice_name(n: m.BtNode) -> str | None:
    """The name of n's per-tick choice (None: n has none)."""
    word = CHOICE.get(n.bt)
    return f"{n.id}.{word}" if word else None


def rerun(ip, n: m.BtNode, i: int, k: int, t, mem) -> str:
    """Child i of n ticked as its run k of this tick (k = 1: an ordinary tick;
    k >= 2 after an earlier run, or, for an `apart` recovery, after main's)."""
    c = n.children[i]
    return ip._node(c, t, mem) if k == 1 else ip._rerun(c, run_name(n, k), t, mem)


# ---------------------------------------------------------------------- memory

def default(n: m.BtNode):
    """n's memory before its first tick and after a reset (None: no memory)."""
    k, b = len(n.children), n.bt
    if b in ("Sequence", "Fallback", "IfThenElse", "PipelineSequence", "PersistentSequence", "Delay"):
        return 0
    if b in ("Repeat", "RetryUntilSuccessful"):
        return (0, False)  # (count, child running: its prev_status is RUNNING, not IDLE)
    if b == "SequenceWithMemory":
        return (0, False)
    if b in ("Parallel", "ParallelAll"):
        return (None,) * k
    if b == "RunOnce":
        return "pending"
    if b == "Timeout" or b in GATES_RUNNING or b == "SingleTrigger":
        return False
    if b == "PathLongerOnApproach":
        return 0  # 0 child idle, 1 child running (so is n), 2 child left running while n succeeded
    if b == "RecoveryNode":
        return (0, 0, False)  # (child index, retry count, count kept while idle)
    if b == "RoundRobin":
        return (0, 0, False)
    return None


def domain(n: m.BtNode) -> tuple:
    """Every value n's memory can take."""
    k, b = len(n.children), n.bt
    if b in ("Sequence", "Fallback", "PipelineSequence", "PersistentSequence"):
        return tuple(range(k))
    if b == "IfThenElse":
        return tuple(range(k))
    if b in ("Delay", "PathLongerOnApproach"):
        return (0, 1, 2)
    if b in ("Repeat", "RetryUntilSuccessful"):
        c = n.port("num_cycles" if b == "Repeat" else "num_attempts")
        return tuple((i, r) for i in range(max(c, 1)) for r in (False, True))
    if b == "SequenceWithMemory":
        return tuple((i, r) for i in range(k) for r in (False, True))
    if b in ("Parallel", "ParallelAll"):
        import itertools
        return tuple(itertools.product((None, S, F), repeat=k))
    if b == "RunOnce":
        return ("pending", S, F)
    if b == "RecoveryNode":
        rs = range(n.port("number_of_retries") + 1)
        return tuple((i, r, False) for i in (0, 1) for r in rs) + tuple((0, r, True) for r in rs if r)
    if b == "RoundRobin":
        return tuple((i, f, r) for i in range(k) for f in range(k + 1) for r in (False, True))
    return (False, True)


def halted(n: m.BtNode, value):
    """n's memory after BT.CPP's halt() (n was running)."""
    if n.bt == "SequenceWithMemory":
        return (value[0], False)  # halt() does not reset current_child_idx_ (commented out)
    if n.bt in ("RunOnce", "PersistentSequence"):
        return value  # no reset in halt(); PersistentSequence's index is a blackboard entry
    return default(n)


def not_ticked(n: m.BtNode, value):
    """n's memory after a tick that did not tick it: halted if it was running."""
    if n.bt == "RoundRobin":
        return default(n) if value[2] else value
    if n.bt == "PathLongerOnApproach":
        return value if value == 2 else default(n)  # a succeeded node is not halted: its child stays
    if n.bt == "RecoveryNode":
        return value if value[2] else default(n)  # a kept count survives: BT.CPP halts running nodes only
    if n.bt in ("Sequence", "Fallback", "IfThenElse", "PipelineSequence", "Repeat", "RetryUntilSuccessful",
                "Parallel", "ParallelAll", "Delay", "Timeout") or n.bt in GATES_RUNNING \
            or n.bt == "SingleTrigger":
        return default(n)  # their memory is the default whenever they are not running
    return halted(n, value)


# ---------------------------------------------------------------------- ticks

def tick(ip, n: m.BtNode, t, mem: dict) -> str:
    fn = _TICKS.get(n.bt) or (_switch if switch_cases(n.bt) else None)
    if fn is None:
        raise InternalError(f"interpreter: unknown BT.CPP kind {n.bt!r}")
    return fn(ip, n, t, mem)


def _set(t, n, value):
    t.new_mem[n.id] = value


def _sequence(ip, n, t, mem):
    """Sequence (sequence_node.cpp): resumes at the running child; failure
    resets; all skipped → skipped. Fallback is the mirror (fallback_node.cpp)."""
    stop, done = (F, S) if n.bt == "Sequence" else (S, F)
    start = mem[n.id]
    skipped = 0
    for i in range(start, len(n.children)):
        s = ip._node(n.children[i], t, mem)
        if s == R:
            _set(t, n, i)
            return R
        if s == stop:
            _set(t, n, 0)
            return s
        skipped += s == K
    _set(t, n, 0)
    return K if start == 0 and skipped == len(n.children) else done


def _with_memory(ip, n, t, mem):
    """SequenceWithMemory: keeps its index after a failure and a halt; after a
    child that succeeds at its first tick it returns running (wake-up)."""
    start, resumed = mem[n.id]
    k = len(n.children)
    skipped = 0
    for i in range(start, k):
        s = ip._node(n.children[i], t, mem)
        if s == R:
            _set(t, n, (i, True))
            return R
        if s == F:
            _set(t, n, (i, False))
            return F
        if s == S and not (i == start and resumed) and i + 1 < k:
            _set(t, n, (i + 1, False))
            return R
        skipped += s == K
    _set(t, n, (0, False))
    return K if start == 0 and skipped == k else S


def _reactive(ip, n, t, mem):
    """ReactiveSequence / ReactiveFallback: from the first child every tick;
    a running child halts the others (they are not ticked: halted)."""
    stop, done = (F, S) if n.bt == "ReactiveSequence" else (S, F)
    skipped = 0
    for c in n.children:
        s = ip._node(c, t, mem)
        if s in (R, stop):
            return s
        skipped += s == K
    return K if skipped == len(n.children) else done


def _parallel(ip, n, t, mem):
    """Parallel (parallel_node.cpp): completed children are not ticked again;
    after each child: success if success_count reached, failure if it can no
    longer be reached or failure_count is reached (later children not ticked)."""
    k = len(n.children)
    st = list(mem[n.id])
    sv, fv = n.port("success_count"), n.port("failure_count")
    need, fmax = threshold(sv, k), threshold(fv, k)
    skipped = 0
    for i, c in enumerate(n.children):
        if st[i] is None:
            s = ip._node(c, t, mem)
            if s in (S, F):
                st[i] = s
            skipped += s == K
        sc, fc = st.count(S), st.count(F)
        if sc >= need or (sv < 0 and sc + skipped >= need):
            _set(t, n, default(n))
            return S
        if k - fc < need or fc == fmax:
            _set(t, n, default(n))
            return F
    _set(t, n, tuple(st))
    return K if skipped == k else R


def _parallel_all(ip, n, t, mem):
    """ParallelAll (parallel_all_node.cpp): ticks every child until all have
    completed; then failure iff at least max_failures failed."""
    k = len(n.children)
    st = list(mem[n.id])
    skipped = 0
    for i, c in enumerate(n.children):
        if st[i] is None:
            s = ip._node(c, t, mem)
            if s in (S, F):
                st[i] = s
            skipped += s == K
    if skipped == k:
        _set(t, n, tuple(st))
        return K
    if skipped + sum(x is not None for x in st) >= k:
        _set(t, n, default(n))
        return F if st.count(F) >= threshold(n.port("max_failures"), k) else S
    _set(t, n, tuple(st))
    return R


def _if_then_else(ip, n, t, mem):
    """IfThenElse: the condition is not ticked again while a branch runs."""
    idx = mem[n.id]
    if idx == 0:
        c = ip._node(n.children[0], t, mem)
        if c == R:
            _set(t, n, 0)
            return R
        if c == S:
            idx = 1
        elif c == F and len(n.children) == 3:
            idx = 2
        else:
            _set(t, n, 0)
            return c  # failure with two children (skipped: BT.CPP throws)
    s = ip._node(n.children[idx], t, mem)
    _set(t, n, idx if s == R else 0)
    return s


def _while_do_else(ip, n, t, mem):
    """WhileDoElse: the condition every tick; the other branch is halted."""
    c = ip._node(n.children[0], t, mem)
    if c == R:  # returns without halting a running branch: it keeps its memory
        for b in n.children[1:]:
            freeze(b, t, mem)
        return R
    if c == S:
        return ip._node(n.children[1], t, mem)
    if c == F and len(n.children) == 3:
        return ip._node(n.children[2], t, mem)
    return F


def freeze(node, t, mem) -> None:
    """`node`'s subtree is not ticked and not halted: its BT.CPP nodes keep
    their memory (py_trees kinds below follow their own stop rule: reset)."""
    for x in m.walk(node):
        t.frozen.add(x.id)
        if x.id in mem and isinstance(x, m.BtNode):
            t.new_mem[x.id] = mem[x.id]


def _switch(ip, n, t, mem):
    """SwitchN: the first case equal to the variable, else the last child;
    a running child of another case is halted."""
    v = ip._fn(n.var)(t.values, None)
    cases = [n.port(f"case_{i}") for i in range(1, switch_cases(n.bt) + 1)]
    idx = cases.index(v) if v in cases else len(cases)
    return ip._node(n.children[idx], t, mem)


def _decorator(ip, n, t, mem):
    """Inverter, ForceSuccess, ForceFailure, KeepRunningUntilFailure (skipped
    passes through; KeepRunningUntilFailure returns running then)."""
    s = ip._node(n.children[0], t, mem)
    b = n.bt
    if b == "Inverter":
        return {S: F, F: S}.get(s, s)
    if b == "ForceSuccess":
        return S if s in (S, F) else s
    if b == "ForceFailure":
        return F if s in (S, F) else s
    return F if s == F else R  # KeepRunningUntilFailure


def _counter(ip, n, t, mem):
    """Repeat (num_cycles) and RetryUntilSuccessful (num_attempts),
    repeat_node.cpp / retry_node.cpp: a counted child result with work left
    returns running if the child had been IDLE (the wake-up rule,
    prev_status == IDLE), else the loop ticks the child again at once (its
    prev_status is IDLE then, so at most two runs); -1 = forever; halt
    resets; skipped keeps the count."""
    repeat = n.bt == "Repeat"
    limit = n.port("num_cycles" if repeat else "num_attempts")
    counted, other = (S, F) if repeat else (F, S)
    if limit == 0:
        _set(t, n, default(n))
        return counted  # do_loop is false: the child is not ticked
    c, running = mem[n.id]
    for k in (1, 2):
        s = rerun(ip, n, 0, k, t, mem)
        if s != counted:
            break
        c = c + 1 if limit != -1 else 0
        if limit != -1 and c >= limit:
            _set(t, n, default(n))
            return counted
        if not running:  # requiresWakeUp() && prev_status == IDLE && do_loop
            _set(t, n, (c, False))
            return R
        running = False  # resetChild(): the next run starts IDLE
    if s == R:
        _set(t, n, (c, True))
    else:
        _set(t, n, default(n) if s == other else (c, False))
    return s


def _run_once(ip, n, t, mem):
    """RunOnce: ticks its child until it completes, then never again: skipped
    (then_skip) or the child's result, forever (halt does not reset it)."""
    v = mem[n.id]
    if v != "pending":
        _set(t, n, v)
        return K if n.port("then_skip") else v
    s = ip._node(n.children[0], t, mem)
    _set(t, n, s if s in (S, F) else "pending")
    return s


def _delay(ip, n, t, mem):
    """Delay: the first tick starts the timer (running); later ticks: not yet
    (running) or elapsed → the child is ticked until it completes."""
    phase = mem[n.id]
    if phase == 0 or (phase == 1 and not _choice(t, n)):
        _set(t, n, 1)
        return R
    s = ip._node(n.children[0], t, mem)
    _set(t, n, 2 if s == R else 0)
    return s


def _timeout(ip, n, t, mem):
    """Timeout: once started, the timer may fire before a tick (the child is
    halted, failure); else the child is ticked."""
    if mem[n.id] and _choice(t, n):
        _set(t, n, False)
        return F
    s = ip._node(n.children[0], t, mem)
    _set(t, n, s == R)
    return s


def _gate(ip, n, t, mem):
    """Nav2 gates: a running child is always ticked; else the choice says
    whether the rate/distance/speed/goal condition lets it be ticked. Closed:
    running (Rate/Distance/Speed/GoalUpdated return status() = RUNNING),
    failure (SingleTrigger)."""
    running = bool(mem[n.id])
    if not running and not _choice(t, n):
        _set(t, n, False)
        return F if n.bt == "SingleTrigger" else R
    s = ip._node(n.children[0], t, mem)
    _set(t, n, s == R)
    return s


def _path_longer(ip, n, t, mem):
    """PathLongerOnApproach: choice `open` → the child is ticked; else
    success without touching the child: a running child is left running,
    not halted (n's status is success, so no parent halts it) until n is
    ticked open again (memory 2: the child's subtree keeps its memory)."""
    if not _choice(t, n):
        if mem[n.id]:
            freeze(n.children[0], t, mem)
        _set(t, n, 2 if mem[n.id] else 0)
        return S
    s = ip._node(n.children[0], t, mem)
    _set(t, n, 1 if s == R else 0)
    return s


def parked(nodes, new: dict) -> set:
    """Ids of the BT.CPP nodes below a PathLongerOnApproach left with
    memory 2 (`new`: memory after the tick): they keep their old memory."""
    out = set()
    for n in nodes:
        if isinstance(n, m.BtNode) and n.bt == "PathLongerOnApproach" and new.get(n.id) == 2:
            out |= {x.id for x in m.walk(n.children[0]) if isinstance(x, m.BtNode)}
    return out


def _pipeline(ip, n, t, mem):
    """PipelineSequence: ticks from the first child every tick; earlier
    children may keep running; returns at the furthest running child."""
    last = mem[n.id]
    skipped = 0
    for i, c in enumerate(n.children):
        s = ip._node(c, t, mem)
        if s == F:
            _set(t, n, 0)
            return F
        skipped += s == K
        if s == R and i >= last:
            _set(t, n, i)
            return R
    _set(t, n, 0)
    return K if skipped == len(n.children) else S


def _recovery(ip, n, t, mem):
    """RecoveryNode { main; recovery } (recovery_node.cpp's while loop, all
    in one tick): main fails → recovery; recovery succeeds → retry count+1
    and main again at once, while retry_count_ < number_of_retries (so main
    runs up to N+1 times, the recovery up to N); a skipped recovery is
    failure without halt(): the count is kept."""
    idx, rc, _ = mem[n.id]
    limit = n.port("number_of_retries")
    runs = [0, 0]

    def tick_child(i):  # run numbers as step_slots gives them
        runs[i] += 1
        return rerun(ip, n, i, runs[0] + 1 if i == 1 and apart(n) else runs[i], t, mem)

    while rc <= limit:
        if idx == 0:
            s = tick_child(0)
            if s == R:
                _set(t, n, (0, rc, False))
                return R
            if s != F or rc >= limit:
                _set(t, n, default(n))
                return s
            idx = 1
        s = tick_child(1)
        if s == R:
            _set(t, n, (1, rc, False))
            return R
        if s == K:  # index reset, haltChild(1), no halt(): retry_count_ kept
            _set(t, n, (0, rc, rc > 0))
            return F
        if s == F:
            break
        rc, idx = rc + 1, 0  # the recovery succeeded: main again in this tick
    _set(t, n, default(n))
    return F


def _round_robin(ip, n, t, mem):
    """RoundRobin: starts at the child after the last one that succeeded;
    without wrap_around, the round ends with failure after the last child,
    even when it succeeded (round_robin_node.cpp: the `break`)."""
    idx, nf, _ = mem[n.id]
    k = len(n.children)
    wrap = n.port("wrap_around")
    skipped = 0
    while nf + skipped < k:
        s = ip._node(n.children[idx], t, mem)
        if s != R:
            idx += 1
            if idx == k:
                if wrap:
                    idx = 0
                else:
                    skipped += s == K
                    nf += s == F
                    break
        if s == S:
            _set(t, n, (idx, 0, False))
            return S
        if s == R:
            _set(t, n, (idx, nf, True))
            return R
        nf += s == F
        skipped += s == K
    _set(t, n, default(n))
    return K if skipped == k else F


def _persistent(ip, n, t, mem):
    """PersistentSequence: a Sequence whose index lives on the blackboard
    (kept across halts); skipped counts as success."""
    i = mem[n.id]
    while i < len(n.children):
        s = ip._node(n.children[i], t, mem)
        if s == R:
            _set(t, n, i)
            return R
        if s == F:
            _set(t, n, 0)
            return F
        i += 1
    _set(t, n, 0)
    return S


def _nonblocking(ip, n, t, mem):
    """NonblockingSequence: every child every tick until one fails;
    success when all succeed in one tick."""
    all_s = True
    for c in n.children:
        s = ip._node(c, t, mem)
        if s == F:
            return F
        all_s = all_s and s == S
    return S if all_s else R


def _choice(t, n) -> bool:
    name = choice_name(n) + t.run
    v = t.choices[name]
    t.used[name] = v
    return bool(v)


_TICKS = {
    "Sequence": _sequence, "Fallback": _sequence, "SequenceWithMemory": _with_memory,
    "ReactiveSequence": _reactive, "ReactiveFallback": _reactive,
    "Parallel": _parallel, "ParallelAll": _parallel_all,
    "IfThenElse": _if_then_else, "WhileDoElse": _while_do_else,
    "Inverter": _decorator, "ForceSuccess": _decorator, "ForceFailure": _decorator,
    "KeepRunningUntilFailure": _decorator,
    "Repeat": _counter, "RetryUntilSuccessful": _counter, "RunOnce": _run_once,
    "Delay": _delay, "Timeout": _timeout,
    "PipelineSequence": _pipeline, "RecoveryNode": _recovery, "RoundRobin": _round_robin,
    "PersistentSequence": _persistent, "NonblockingSequence": _nonblocking,
    **{g: _gate for g in GATES_RUNNING + ("SingleTrigger",)}, "PathLongerOnApproach": _path_longer,
}
