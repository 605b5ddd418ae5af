"""Spin never claims ⇄ Büchi automata.

Reader: one lark grammar for both dialects we meet.

* LTL2BA's: ``label: if :: (guard) -> goto L ... fi;``, ``accept_all: skip``,
  ``T0_init: false;`` (empty language), guards in DNF with ``&&``, ``||``,
  ``!``, ``(1)``.
* Spin's (``spin -f``): ``do ... od;``, nested parenthesised guards, a state
  with two labels (``accept_init: T0_init:``; a goto may name either), and
  ``:: atomic { (g) -> assert(!(g)) }``, Spin's shorthand for "on g, accept
  every continuation" (an edge to ``accept_all``).

Semantics: each labelled statement is one state, named by its first label;
it is accepting iff one of its labels starts with ``accept``; the first
state is initial. An option ``:: (g) -> goto L`` is an edge. ``skip`` takes
one step on any letter to the next statement; at the end of the claim Spin
reports a match, so the last ``skip`` state (``accept_all``) is accepting
with a true self-loop. An option without ``goto`` loops in ``do`` and falls
through to the next statement in ``if``. ``false;`` (or an ``if`` whose guards
all are false) has no edges. States nothing jumps to are kept.

Writer: `to_never_claim` prints LTL2BA's dialect exactly (tabs, ``fi;``,
``(1)``, ``accept_all: skip`` last, ``T0_init: false;`` for the empty
automaton).
"""
from __future__ import annotations

from lark import Lark, Transformer, exceptions as lark_exc

from ..errors import BtmError, Location
from .boolean import guard_text, simplify
from .buchi import Buchi
from .guards import FALSE_GUARD, TRUE_GUARD

_GRAMMAR = r"""
start: "never" "{" state* "}"
state: label+ body
label: NAME ":"
?body: if_stmt | do_stmt | skip_stmt | false_stmt
if_stmt: "if" option+ "fi" ";"?
do_stmt: "do" option+ "od" ";"?
skip_stmt: "skip" ";"?
false_stmt: "false" ";"
option: "::" cond "->" "goto" NAME ";"?                                -> goto_opt
      | "::" "atomic" "{" cond "->" "assert" "(" cond ")" ";"? "}" ";"? -> assert_opt
      | "::" cond ";"?                                                 -> fall_opt
?cond: or_
?or_: and_ ("||" and_)*          -> or_
?and_: not_ ("&&" not_)*         -> and_
?not_: "!" not_                  -> neg
     | "(" or_ ")"
     | "1"                       -> true
     | "true"                    -> true
     | "0"                       -> false
     | "false"                   -> false
     | NAME                      -> atom
NAME: /[A-Za-z_][A-Za-z0-9_]*/
%import common.WS
%import common.C_COMMENT
%import common.CPP_COMMENT
%ignore WS
%ignore C_COMMENT
%ignore CPP_COMMENT
"""

_PARSER = Lark(_GRAMMAR, parser="lalr", maybe_placeholders=False, propagate_positions=True)


def _dnf(node, neg=False):
    """Guard expression tree → list of cubes (DNF)."""
    k = node[0]
    if k == "c":
        return [frozenset()] if node[1] != neg else []
    if k == "a":
        return [frozenset([(node[1], not neg)])]
    if k == "!":
        return _dnf(node[1], not neg)
    conj = (k == "&") != neg
    parts = [_dnf(c, neg) for c in node[1]]
    if not conj:
        return [c for p in parts for c in p]
    out = [frozenset()]
    for p in parts:
        out = [a | b for a in out for b in p if len({x for x, _ in a | b}) == len(a | b)]
    return out


class _Tree(Transformer):
    def or_(self, items):
        return ("|", items) if len(items) > 1 else items[0]

    def and_(self, items):
        return ("&", items) if len(items) > 1 else items[0]

    def neg(self, items):
        return ("!", items[0])

    def true(self, _):
        return ("c", True)

    def false(self, _):
        return ("c", False)

    def atom(self, items):
        name = str(items[0])
        return ("a", name)

    def goto_opt(self, items):
        return ("goto", items[0], items[1])

    def assert_opt(self, items):
        return ("accept", items[0], None)

    def fall_opt(self, items):
        return ("fall", items[0], None)

    def if_stmt(self, items):
        return ("if", items)

    def do_stmt(self, items):
        return ("do", items)

    def skip_stmt(self, _):
        return ("skip", [])

    def false_stmt(self, _):
        return ("false", [])

    def label(self, items):
        return items[0]

    def state(self, items):
        return (items[:-1], items[-1])

    def start(self, items):
        return items


def parse_never_claim(text: str, atoms=None, file: str = "<never claim>") -> Buchi:
    """Read a never claim (LTL2BA's or Spin's dialect) into a Büchi automaton.

    `atoms`: the atom tuple of the result (default: the names in the guards,
    p0, p1, ... in numeric order). Malformed input raises BtmError with the line.
    """
    states = _Tree().transform(_parse(text, file))
    if not states:
        raise BtmError("never claim has no states", Location(file, 1, 1))
    names, alias, accepting = _state_names(states, file)
    edges, extra = _claim_edges(states, names, alias, accepting, file)
    for n in extra:
        names.append(n)
        accepting.add(n)
        edges[n] = [(TRUE_GUARD, n)]
    atoms = _claim_atoms(edges, atoms, file)
    out_edges = []
    for n in names:
        by_dst: dict = {}
        for cubes, d in edges[n]:
            by_dst.setdefault(d, []).extend(cubes)
        for d, cubes in by_dst.items():
            g = simplify(cubes)
            if g != FALSE_GUARD:
                out_edges.append((n, g, d))
    return Buchi(atoms=tuple(atoms), states=names, initial=names[0],
                 accepting=frozenset(accepting), edges=out_edges)


def _parse(text: str, file: str):
    """The lark tree of a never claim; a syntax error is a located BtmError."""
    try:
        return _PARSER.parse(text)
    except lark_exc.UnexpectedInput as exc:
        line = getattr(exc, "line", 1) or 1
        col = getattr(exc, "column", 1) or 1
        if line < 0:
            line, col = text.count("\n") + 1, 1
        bad = getattr(exc, "token", None)
        what = f"unexpected {str(bad)!r}" if bad is not None and str(bad) else "unexpected input"
        if isinstance(exc, lark_exc.UnexpectedCharacters):
            what = f"unexpected character {text[exc.pos_in_stream]!r}"
        raise BtmError(f"malformed never claim: {what} on line {line}", Location(file, line, col),
                       "expected LTL2BA or Spin never-claim syntax") from None


def _state_names(states, file: str):
    """(state names: each state's first label; label -> state name; accepting states)."""
    names = []
    alias = {}
    for labels, _ in states:
        for lab in labels:
            if str(lab) in alias:
                raise BtmError(f"label {lab} defined twice", Location(file, lab.line, lab.column))
        first = str(labels[0])
        names.append(first)
        for lab in labels:
            alias[str(lab)] = first
    accepting = {str(labels[0]) for labels, _ in states
                 if any(str(l).startswith("accept") for l in labels)}
    return names, alias, accepting


def _claim_edges(states, names, alias, accepting: set, file: str):
    """(state -> [(cubes, target)], synthetic accepting states to add).

    An `assert`-style option, or an `if` falling off the last state, needs a
    universal accepting state: an existing trailing `skip` accept state, else
    a fresh `accept_all`. A last `skip` state is added to `accepting`."""
    edges: dict = {n: [] for n in names}
    extra = []

    def universal():
        for (labels, body), n in zip(states, names):
            if body[0] == "skip" and n == names[-1] and n.startswith("accept"):
                return n
        name = "accept_all"
        while name in alias:
            name += "_"
        if name not in extra:
            extra.append(name)
        return name

    for i, ((labels, (kind, options)), name) in enumerate(zip(states, names)):
        nxt = names[i + 1] if i + 1 < len(names) else None
        if kind == "false":
            continue
        if kind == "skip":
            edges[name].append((TRUE_GUARD, nxt or name))
            if nxt is None:
                accepting.add(name)
            continue
        for opt, cond, target in options:
            cubes = _dnf(cond)
            if opt == "goto":
                t = str(target)
                if t not in alias:
                    raise BtmError(f"goto to undefined label {t}", Location(file, target.line, target.column))
                edges[name].append((cubes, alias[t]))
            elif opt == "accept":
                edges[name].append((cubes, universal()))
            elif kind == "do":  # no goto: `do` loops, `if` falls through
                edges[name].append((cubes, name))
            else:
                edges[name].append((cubes, nxt or universal()))
    return edges, extra


def _claim_atoms(edges: dict, atoms, file: str) -> tuple:
    """The atoms of the automaton: `atoms` (checked to cover the guards) or the guards' own."""
    found = set()
    for out in edges.values():
        for cubes, _ in out:
            for c in cubes:
                found |= {a for a, _ in c}
    if atoms is None:
        from .boolean import atom_key
        return tuple(sorted(found, key=atom_key))
    missing = found - set(atoms)
    if missing:
        raise BtmError(f"never claim uses undeclared atom(s) {', '.join(sorted(missing))}",
                       Location(file, 1, 1))
    return tuple(atoms)


def _is_accept_all(b: Buchi, s: str) -> bool:
    out = [(g, d) for src, g, d in b.edges if src == s]
    return s in b.accepting and len(out) == 1 and out[0][1] == s and out[0][0] == TRUE_GUARD


def to_never_claim(b: Buchi, comment: str = "") -> str:
    """The automaton as a never claim in LTL2BA's dialect."""
    if b.initial is None or not b.states or not b.edges:
        return f"never {{    /* {comment} */\nT0_init:\n\tfalse;\n}}\n"
    # a Spin label decides acceptance: make names agree with `accepting`
    names = {}
    taken = set(b.states)
    for s in b.states:
        ok = s.startswith("accept") == (s in b.accepting)
        if ok:
            names[s] = s
        else:
            n = ("accept_" if s in b.accepting else "T0_") + s
            while n in taken:
                n += "_"
            taken.add(n)
            names[s] = n
    order = [b.initial] + [s for s in b.states if s != b.initial]
    tail = [s for s in order if _is_accept_all(b, s) and s != b.initial]
    order = [s for s in order if s not in tail] + tail
    lines = [f"never {{ /* {comment} */"]
    for s in order:
        lines.append(f"{names[s]}:")
        if s in tail:
            lines.append("\tskip")
            continue
        out = [(g, d) for src, g, d in b.edges if src == s and g != FALSE_GUARD]
        if not out:
            lines.append("\tfalse;")
            continue
        lines.append("\tif")
        for g, d in out:
            lines.append(f"\t:: {guard_text(g)} -> goto {names[d]}")
        lines.append("\tfi;")
    lines.append("}")
    return "\n".join(lines) + "\n"
