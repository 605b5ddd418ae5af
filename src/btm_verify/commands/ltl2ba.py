"""`btm-verify ltl2ba -f FORMULA`: translate LTL (LTL2BA syntax) to a never claim.

`btm-verify ltl2ba --model FILE --name M` does the same for a monitor of a
model: it prints the predicate abstraction (p0, p1, … and the DSL condition
behind each) and the LTL2BA command line that the paper's pipeline would run.

With `--monitor dfa|subset` it prints the monitor built from the formula
instead: the DFA's transition table with verdicts, or the subset monitor's
Büchi states and which of them count as safe.
"""
from __future__ import annotations

import time

from ..errors import BtmError


def add_arguments(p):
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("-f", "--formula", metavar="FORMULA",
                      help="LTL formula in LTL2BA syntax, e.g. '[] (p0 -> X !p1)'")
    what.add_argument("--model", metavar="FILE", help="a .bt model; with --name, translate its monitor")
    p.add_argument("--name", metavar="M", help="the monitor of --model to translate")
    p.add_argument("--translator", choices=("builtin", "ltl2ba", "spin"), default="builtin",
                   help="LTL→Büchi translator (default: builtin)")
    p.add_argument("--translator-path", metavar="PATH", help="path of the ltl2ba / spin executable")
    p.add_argument("--monitor", choices=("dfa", "subset"),
                   help="print the runtime monitor instead of the never claim")
    p.add_argument("--stats", action="store_true", help="print sizes and time to stderr")


def model_monitor(path: str, name: str | None):
    """The monitor `name` of the model at `path`, after printing its abstraction."""
    from ..dsl import load
    from ..dsl.printer import expr_text

    model = load(path)
    if name not in model.monitors:
        raise BtmError(f"{path}: no monitor named {name!r}" if name else "--model needs --name",
                       hint=f"the model's monitors: {', '.join(model.monitors) or 'none'}")
    decl = model.monitors[name]
    if decl.formula is None:
        raise BtmError(f"monitor {name} is given as a never claim ({decl.never_file}), not as LTL")
    print(f"/* monitor {name} of {path}")
    for p, cond in decl.atoms.items():
        print(f" *   {p} = {expr_text(cond)}")
    print(f" * ltl2ba -f \"{decl.ltl2ba_input()}\"\n */")
    return decl


def run(args) -> int:
    import sys

    from ..ltl.boolean import guard_text
    from ..ltl.external import translate_with
    from ..ltl.never_claim import to_never_claim
    from ..ltl.formula import atoms as fatoms
    from ..ltl.syntax import parse_ltl2ba

    from ..dsl.model import MonitorDecl

    if args.model:
        decl, feasible = model_monitor(args.model, args.name), True
        formula, text = decl.formula, decl.ltl2ba_input()
    else:
        formula, text, feasible = parse_ltl2ba(args.formula), args.formula, False
        decl = MonitorDecl("formula", formula, {str(a.payload): None for a in fatoms(formula)})
    t0 = time.perf_counter()
    if args.monitor is None:
        b = translate_with(formula, args.translator, args.translator_path)
        dt = time.perf_counter() - t0
        sys.stdout.write(to_never_claim(b, text))
        if args.stats:
            print(f"states: {len(b.states)}, edges: {sum(len(g) for _, g, _ in b.edges)}, "
                  f"{dt:.3f} s", file=sys.stderr)
        return 0
    from ..monitors.build import build_monitor

    mon = build_monitor(decl, args.monitor, args.translator, args.translator_path, feasible=feasible)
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
        sys.stdout.write(to_never_claim(b, text))
    if args.stats:
        print(f"{dt:.3f} s", file=sys.stderr)
    return 0
