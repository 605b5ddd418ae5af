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
from ..pipeline import add_model_arguments, build_monitors, load_model


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("--target", choices=["python"], default="python", help="target (python: py_trees)")
    p.add_argument("--package", metavar="NAME", help="package name (default <model>_bt)")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")


def run(args) -> int:
    from ..runtime.pytrees_build import build_package, grid_view, used_monitors

    model = load_model(args)
    if args.package is not None and not args.package.isidentifier():
        raise BtmError(f"--package {args.package!r} is not a Python identifier")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise BtmError(f"{out} exists and is not a directory")
    monitors = build_monitors(model, args, used_monitors(model))
    d = build_package(model, monitors, out, package=args.package)
    n_nodes = len(model.nodes())
    print(f"built {d} ({n_nodes} nodes, monitors: {', '.join(monitors) or 'none'}, "
          f"environment: {'grid + random' if grid_view(model) else 'random'})")
    print(f"  run it:  cd {out} && python -m {d.name} --ticks 20 --seed 1")
    print(f"  use it:  from {d.name} import Tree, RandomEnvironment; Tree(RandomEnvironment(1)).tick()")
    return 0
