"""`btm-verify ltl2ba -f FORMULA`: translate LTL (LTL2BA syntax) to a never claim.

With `--monitor dfa|subset` it prints the monitor built from the formula
instead: the DFA's transition table with verdicts, or the subset monitor's
Büchi states and which of them count as safe.
"""
from __future__ import annotations

import time

from ..errors import BtmError


def add_arguments(p):
    p.add_argument("-f", "--formula", required=True, metavar="FORMULA",
                   help="LTL formula in LTL2BA syntax, e.g. '[] (p0 -> X !p1)'")
    p.add_argument("--translator", choices=("builtin", "ltl2ba", "spin"), default="builtin",
                   help="LTL→Büchi translator (default: builtin)")
    p.add_argument("--translator-path", metavar="PATH", help="path of the ltl2ba / spin executable")
    p.add_argument("--monitor", choices=("dfa", "subset"),
                   help="print the runtime monitor instead of the never claim")
    p.add_argument("--stats", action="store_true", help="print sizes and time to stderr")


def run(args) -> int:
    import sys

    from ..ltl.boolean import guard_text
    from ..ltl.external import translate_with
    from ..ltl.never_claim import to_never_claim
    from ..ltl.syntax import parse_ltl2ba

    formula = parse_ltl2ba(args.formula)
    t0 = time.perf_counter()
    if args.monitor is None:
        b = translate_with(formula, args.translator, args.translator_path)
        dt = time.perf_counter() - t0
        sys.stdout.write(to_never_claim(b, args.formula))
        if args.stats:
            print(f"states: {len(b.states)}, edges: {sum(len(g) for _, g, _ in b.edges)}, "
                  f"{dt:.3f} s", file=sys.stderr)
        return 0
    from ..monitors.build import build_monitor

    class _Decl:  # a formula-only monitor declaration (atoms are free booleans)
        name = "monitor"
        never_file = None
        loc = None

    decl = _Decl()
    decl.formula = formula
    from ..ltl.formula import atoms as fatoms
    decl.atoms = {str(a.payload): None for a in fatoms(formula)}
    mon = build_monitor(decl, args.monitor, args.translator, args.translator_path, feasible=False)
    dt = time.perf_counter() - t0
    if args.monitor == "dfa":
        print(f"dfa monitor: {mon.n_states} states, initial {mon.initial}, atoms {' '.join(mon.atoms)}")
        for s in range(mon.n_states):
            print(f"state {s}: {mon.verdicts[s]}")
            for src, g, dst in mon.delta:
                if src == s:
                    print(f"\t{guard_text(g)} -> {dst}")
    else:
        b = mon.buchi
        safe = mon.safe_states()
        print(f"subset monitor: {len(b.states)} Büchi states, initial {{{b.initial or ''}}}, "
              f"atoms {' '.join(mon.atoms)}")
        print("verdict: unsafe on the empty set; safe when the set holds "
              + (", ".join(sorted(safe)) if safe else "(no such state: never safe)")
              + "; else unknown")
        sys.stdout.write(to_never_claim(b, args.formula))
    if args.stats:
        print(f"{dt:.3f} s", file=sys.stderr)
    return 0
