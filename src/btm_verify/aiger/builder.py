"""A hash-consed And-Inverter Graph builder with constant folding, and its AIGER writer.

Literals follow AIGER: variable v has literals 2v (positive) and 2v+1
(negated); literal 0 is FALSE, 1 is TRUE. Every AND node is created after its
operands, so creation order is a topological order (the binary AIGER format
needs exactly that). `and_` folds constants, ``a & a``, ``a & !a`` and
returns an existing node for an operand pair it has seen before.

`write_aag`/`write_aig` keep only the cone of influence of the chosen
outputs (through latch next-state functions) and renumber it.
"""
from __future__ import annotations

FALSE, TRUE = 0, 1


def neg(lit: int) -> int:
    return lit ^ 1


class Aig:
    """Inputs, latches (reset to 0) and AND nodes, in creation order."""

    def __init__(self):
        self.kind = ["c"]  # per variable: 'c' const, 'i' input, 'l' latch, 'a' and
        self.left = [0]
        self.right = [0]
        self.names: dict[int, str] = {}  # variable -> name (inputs and latches)
        self.latch_next: dict[int, int] = {}  # latch variable -> next-state literal
        self._table: dict[tuple[int, int], int] = {}

    # --- construction ----------------------------------------------------------------------
    def _new(self, kind: str, a: int = 0, b: int = 0) -> int:
        self.kind.append(kind)
        self.left.append(a)
        self.right.append(b)
        return 2 * (len(self.kind) - 1)

    def input(self, name: str) -> int:
        lit = self._new("i")
        self.names[lit >> 1] = name
        return lit

    def latch(self, name: str) -> int:
        """A latch reset to 0; set its next state with `set_next`."""
        lit = self._new("l")
        self.names[lit >> 1] = name
        return lit

    def set_next(self, latch: int, nxt: int) -> None:
        self.latch_next[latch >> 1] = nxt

    def and_(self, a: int, b: int) -> int:
        if a == FALSE or b == FALSE or a == (b ^ 1):
            return FALSE
        if a == TRUE or a == b:
            return b
        if b == TRUE:
            return a
        if a < b:
            a, b = b, a
        key = (a, b)
        got = self._table.get(key)
        if got is None:
            got = self._table[key] = self._new("a", a, b)
        return got

    def or_(self, a: int, b: int) -> int:
        return self.and_(a ^ 1, b ^ 1) ^ 1

    def xor(self, a: int, b: int) -> int:
        if a == FALSE:
            return b
        if b == FALSE:
            return a
        if a == TRUE:
            return b ^ 1
        if b == TRUE:
            return a ^ 1
        if a == b:
            return FALSE
        if a == b ^ 1:
            return TRUE
        return self.or_(self.and_(a, b ^ 1), self.and_(a ^ 1, b))

    def mux(self, c: int, t: int, e: int) -> int:
        """c ? t : e"""
        if c == TRUE or t == e:
            return t
        if c == FALSE:
            return e
        if t == TRUE:
            return self.or_(c, e)
        if t == FALSE:
            return self.and_(c ^ 1, e)
        if e == TRUE:
            return self.or_(c ^ 1, t)
        if e == FALSE:
            return self.and_(c, t)
        return self.or_(self.and_(c, t), self.and_(c ^ 1, e))

    def all_(self, lits) -> int:
        out = TRUE
        for x in lits:
            out = self.and_(out, x)
            if out == FALSE:
                break
        return out

    def any_(self, lits) -> int:
        return self.all_(x ^ 1 for x in lits) ^ 1

    @property
    def n_ands(self) -> int:
        return len(self._table)

    # --- cone of influence and output --------------------------------------------------------
    def cone(self, roots) -> list[int]:
        """Variables (sorted, i.e. topologically) that the root literals depend on."""
        seen: set[int] = set()
        stack = [r >> 1 for r in roots]
        while stack:
            v = stack.pop()
            if v in seen or v == 0:
                continue
            seen.add(v)
            k = self.kind[v]
            if k == "a":
                stack.append(self.left[v] >> 1)
                stack.append(self.right[v] >> 1)
            elif k == "l":
                stack.append(self.latch_next[v] >> 1)
        return sorted(seen)

    def write_aig(self, path, outputs: list[tuple[str, int]], comment: str = "") -> "AigMap":
        """Write binary AIGER (version 1, latches reset to 0) with these outputs; return
        which original input/latch each file position holds."""
        vs = self.cone([lit for _, lit in outputs])
        ins = [v for v in vs if self.kind[v] == "i"]
        lats = [v for v in vs if self.kind[v] == "l"]
        ands = [v for v in vs if self.kind[v] == "a"]
        new = {0: 0}
        for i, v in enumerate(ins + lats + ands):
            new[v] = i + 1

        def lit(x: int) -> int:
            return 2 * new[x >> 1] + (x & 1)

        m = len(new) - 1
        head = f"aig {m} {len(ins)} {len(lats)} {len(outputs)} {len(ands)}\n"
        body = bytearray(head.encode())
        for v in lats:
            body += f"{lit(self.latch_next[v])}\n".encode()
        for _, o in outputs:
            body += f"{lit(o)}\n".encode()
        for v in ands:
            lhs, r0, r1 = 2 * new[v], lit(self.left[v]), lit(self.right[v])
            if r0 < r1:
                r0, r1 = r1, r0
            _encode(body, lhs - r0)
            _encode(body, r0 - r1)
        for i, v in enumerate(ins):
            body += f"i{i} {self.names.get(v, f'i{v}')}\n".encode()
        for i, v in enumerate(lats):
            body += f"l{i} {self.names.get(v, f'l{v}')}\n".encode()
        for i, (name, _) in enumerate(outputs):
            body += f"o{i} {name}\n".encode()
        if comment:
            body += b"c\n" + comment.encode() + b"\n"
        with open(path, "wb") as fh:
            fh.write(body)
        return AigMap(ins, lats, len(ands))

    # --- simulation ----------------------------------------------------------------------------
    def simulate(self, inputs: list[dict[int, bool]], upto: int | None = None) -> list[list[bool]]:
        """Values of every variable in each frame from the all-zero reset state.

        `inputs[k]` maps input variables to their value in frame k (missing: 0).
        Only variables below `upto` are evaluated (default: all)."""
        n = len(self.kind) if upto is None else upto
        kind, left, right = self.kind, self.left, self.right
        latches = [v for v in range(n) if kind[v] == "l"]
        state = {v: False for v in latches}
        frames = []
        for given in inputs:
            val = [False] * n
            for v in range(1, n):
                k = kind[v]
                if k == "a":
                    a, b = left[v], right[v]
                    val[v] = (val[a >> 1] ^ bool(a & 1)) and (val[b >> 1] ^ bool(b & 1))
                elif k == "i":
                    val[v] = bool(given.get(v, False))
                else:
                    val[v] = state[v]
            frames.append(val)
            for v in latches:
                x = self.latch_next[v]
                state[v] = val[x >> 1] ^ bool(x & 1) if (x >> 1) < n else False
        return frames


def value(frame: list[bool], lit: int) -> bool:
    return frame[lit >> 1] ^ bool(lit & 1)


class AigMap:
    """File position -> builder variable, for the inputs and latches of a written AIGER file."""

    def __init__(self, inputs: list[int], latches: list[int], n_ands: int):
        self.inputs, self.latches, self.n_ands = inputs, latches, n_ands


def _encode(buf: bytearray, x: int) -> None:
    while x & ~0x7F:
        buf.append((x & 0x7F) | 0x80)
        x >>= 7
    buf.append(x)
