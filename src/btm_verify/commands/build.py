"""`btm-verify build FILE --target python -o DIR`: the tree as a runnable py_trees package.

Writes DIR/<model>_bt/ (see runtime/pytrees_build.py): one py_trees behaviour
per check and action, the generated monitors wired in where the model uses
them (replaceable by any object with reset/step/test), an Environment
interface, a random environment and, for models with a grid view, a
grid-world environment. Run it with `python -m <model>_bt` inside DIR.
"""
from __future__ import annotations

from pathlib import Path

from ..errors import BtmError


def add_arguments(p):
    p.add_argument("file", help="the .bt model")
    p.add_argument("--target", choices=["python"], default="python", help="target (python: py_trees)")
    p.add_argument("--encoding", choices=["dfa", "subset"], default="dfa", help="monitor encoding (default dfa)")
    p.add_argument("--translator", choices=["builtin", "ltl2ba", "spin"], default="builtin",
                   help="LTL to Büchi translator (default builtin)")
    p.add_argument("--translator-path", metavar="PATH", help="path of the ltl2ba or spin binary")
    p.add_argument("--without-monitor", action="append", default=[], metavar="NAME",
                   help="remove this monitor's statements from the tree (repeatable)")
    p.add_argument("--package", metavar="NAME", help="package name (default <model>_bt)")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")


def run(args) -> int:
    from ..dsl import load
    from ..monitors.build import build_monitor
    from ..runtime.pytrees_build import build_package, grid_view, used_monitors

    model = load(args.file)
    unknown = [n for n in args.without_monitor if n not in model.monitors]
    if unknown:
        raise BtmError(f"no monitor named {unknown[0]!r}", hint=f"the model's monitors: {', '.join(model.monitors)}")
    if args.without_monitor:
        model = model.without_monitors(args.without_monitor)
    if args.package is not None and not args.package.isidentifier():
        raise BtmError(f"--package {args.package!r} is not a Python identifier")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise BtmError(f"{out} exists and is not a directory")
    monitors = {n: build_monitor(model.monitors[n], encoding=args.encoding, translator=args.translator,
                                 translator_path=args.translator_path) for n in used_monitors(model)}
    d = build_package(model, monitors, out, package=args.package)
    n_nodes = len(model.nodes())
    print(f"built {d} ({n_nodes} nodes, monitors: {', '.join(monitors) or 'none'}, "
          f"environment: {'grid + random' if grid_view(model) else 'random'})")
    print(f"  run it:  cd {out} && python -m {d.name} --ticks 20 --seed 1")
    print(f"  use it:  from {d.name} import Tree, RandomEnvironment; Tree(RandomEnvironment(1)).tick()")
    return 0
