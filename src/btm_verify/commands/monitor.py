"""`btm-verify monitor FILE --name M --lang python|c -o DIR`: a standalone runtime monitor.

The monitor is built from the same automaton the model checker sees
(monitors.build.build_monitor, same encoding and translator options as
`check`), and its predicates are compiled from the DSL conditions.
Python: `<name>_monitor.py` (one class, no dependencies). C99:
`<name>_monitor.h` + `<name>_monitor.c` (no heap; constant time per step for
the dfa encoding), and with --driver a stdin test driver `<name>_driver.c`.
"""
from __future__ import annotations

from ..errors import BtmError
from ..outputs import Outputs
from ..pipeline import build_monitors, load_model
from ._shared import add_force_argument, add_model_arguments, monitor_options


def add_arguments(p):
    add_model_arguments(p, without=False)
    p.add_argument("--name", required=True, metavar="M", help="the monitor to generate")
    p.add_argument("--lang", choices=["python", "c"], required=True, help="target language")
    p.add_argument("--driver", action="store_true", help="C: also write a stdin test driver")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    add_force_argument(p)


def load_monitor(args):
    model = load_model(args.file)
    if args.name not in model.monitors:
        known = ", ".join(model.monitors) or "none"
        raise BtmError(f"no monitor named {args.name!r}", hint=f"the model's monitors: {known}")
    decl = model.monitors[args.name]
    mon = build_monitors(model, monitor_options(args), [args.name])[args.name]
    return model, decl, mon


def run(args) -> int:
    from ..runtime.c_monitor import generate_c_driver, generate_c_monitor
    from ..runtime.predicates import c_ident
    from ..runtime.python_monitor import class_name, generate_python_monitor, monitor_variables

    model, decl, mon = load_monitor(args)
    outputs = Outputs.for_model(model, force=args.force)
    out = outputs.directory(args.output, "-o")
    p = c_ident(decl.name)
    if args.lang == "python":
        files = {f"{p}_monitor.py": lambda: generate_python_monitor(decl, mon, model)}
        api = f"class {class_name(decl.name)}: reset(), step(values), test(values), state, verdict"
    else:
        h, c = generate_c_monitor(decl, mon, model)
        files = {f"{p}_monitor.h": lambda: h, f"{p}_monitor.c": lambda: c}
        if args.driver:
            files[f"{p}_driver.c"] = lambda: generate_c_driver(decl, mon, model)
        api = f"{p}_reset / {p}_step / {p}_test / {p}_verdict on {p}_monitor_t"
    written = [outputs.file(out / name, f"-o ({name})") for name in files]
    texts = [make() for make in files.values()]
    checked = check_generated(args.lang, dict(zip(files, texts)), class_name(decl.name))
    for path, text in zip(written, texts):
        outputs.write_text(path, text)
    n_states = mon.n_states if mon.encoding == "dfa" else len(mon.buchi.states)
    print(f"monitor {decl.name}: {mon.encoding} encoding, {n_states} states, {len(mon.atoms)} predicates, "
          f"reads {', '.join(monitor_variables(decl, mon, model)) or 'nothing'}")
    for path in written:
        print(f"  wrote {path} ({path.stat().st_size} bytes)")
    print(f"  API: {api}")
    print(f"  checked: {checked}")
    return 0


def check_generated(lang: str, texts: dict, cls: str) -> str:
    """Compile (C) or load (Python) the generated files before they are written; broken
    output is an InternalError (exit 2), never a silent exit 0."""
    from ..runtime.c_monitor import C_CHECK_FLAGS, check_c_sources
    from ..runtime.python_monitor import check_python_monitor

    if lang == "python":
        check_python_monitor(next(iter(texts.values())), cls)
        return "the module imports and the class runs"
    cc = check_c_sources(texts)
    return f"compiles with {cc} {' '.join(C_CHECK_FLAGS[:-1])}" if cc else \
        "not compiled (no C compiler found; set CC)"
