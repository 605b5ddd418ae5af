"""`btm-verify build FILE --target python -o DIR`: the tree as a runnable py_trees package.

Writes DIR/<model>_bt/ (see runtime/pytrees_build.py): one py_trees behaviour
per check and action, the generated monitors wired in where the model uses
them (replaceable by any object with reset/step/test), an Environment
interface, a random environment and, for models with a grid view, a
grid-world environment. Run it with `python -m <model>_bt` inside DIR.
py_trees is an optional dependency (`pip install 'btm-verify[pytrees]'`):
without it this command stops with a one-line error before writing anything.
"""
from __future__ import annotations

import importlib.util
import keyword

from ..errors import BtmError
from ..outputs import Outputs, os_error
from ..pipeline import build_monitors, load_model
from ._shared import add_force_argument, add_model_arguments, monitor_options

PACKAGE_FILES = ("_support.py", "monitors.py", "tree.py", "__init__.py", "__main__.py")


def add_arguments(p):
    add_model_arguments(p)
    p.add_argument("--target", choices=["python"], default="python", help="target (python: py_trees)")
    p.add_argument("--package", metavar="NAME", help="package name (default <model>_bt)")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    add_force_argument(p)


def require_py_trees():
    if importlib.util.find_spec("py_trees") is None:
        raise BtmError("build --target python needs the py_trees package, which is not installed",
                       hint="pip install 'btm-verify[pytrees]'")


def run(args) -> int:
    from ..runtime.pytrees_build import build_package, grid_view, package_name, used_monitors

    require_py_trees()
    model = load_model(args.file, args.without_monitor)
    if args.package is not None and (not args.package.isidentifier() or keyword.iskeyword(args.package)):
        raise BtmError(f"--package {args.package!r} is not a Python identifier that can be imported",
                       hint="use letters, digits and _, not a Python keyword")
    outputs = Outputs.for_model(model, force=args.force)
    pkg = args.package or package_name(model)
    out = outputs.directory(args.output, "-o")
    outputs.directory(out / pkg, f"-o ({pkg}/)")
    for name in PACKAGE_FILES:  # claim (and check) every file build_package writes
        outputs.file(out / pkg / name, f"-o ({pkg}/{name})")
    monitors = build_monitors(model, monitor_options(args), used_monitors(model))
    try:
        d = build_package(model, monitors, out, package=args.package)
    except OSError as exc:
        raise os_error(exc, exc.filename or out) from None
    n_nodes = len(model.nodes())
    print(f"built {d} ({n_nodes} nodes, monitors: {', '.join(monitors) or 'none'}, "
          f"environment: {'grid + random' if grid_view(model) else 'random'})")
    print(f"  run it:  cd {out} && python -m {d.name} --ticks 20 --seed 1")
    print(f"  use it:  from {d.name} import Tree, RandomEnvironment; Tree(RandomEnvironment(1)).tick()")
    return 0
