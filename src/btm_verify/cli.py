"""The `btm-verify` command line: argument parsing and error reporting only.

Each subcommand lives in `btm_verify.commands.<name>` (imported here by name,
so tools see the whole command layer) and exposes `add_arguments(parser)` and
`run(args) -> int`; the commands are thin parsers over `btm_verify.api`.
Exit codes: 0 all checked specs hold, 1 some spec is violated, 2 usage, input
or engine error.
"""
from __future__ import annotations

import argparse
import sys

from . import __version__
from .commands import build, check, engine, export, import_, ltl2ba, matrix, monitor, replay, simulate, smv
from .errors import BtmError, InternalError

SUBCOMMANDS = {
    "check": (check, "verify specs of a .bt model with the model checker"),
    "replay": (replay, "show a saved counterexample (JSON) again, tick by tick"),
    "engine": (engine, "install or inspect the model-checking engines"),
    "ltl2ba": (ltl2ba, "translate an LTL formula to a Spin never claim"),
    "monitor": (monitor, "generate a standalone Python or C monitor"),
    "build": (build, "generate a runnable Python (py_trees) implementation of the tree"),
    "simulate": (simulate, "run the model's interpreter with a random environment"),
    "smv": (smv, "write the .smv model of a .bt file"),
    "import": (import_, "import a BehaviorTree.CPP XML tree as a .bt model"),
    "export": (export, "export a .bt model's tree as BehaviorTree.CPP 4 XML"),
    "matrix": (matrix, "run a verification campaign (PLAN.toml) on Dask, with a result cache"),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors: one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="btm-verify", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"btm-verify {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (module, help_text) in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


# Models hold table-shaped definitions (a policy `case` of hundreds of arms) that
# the recursive expression visitors walk one nesting level per arm.
RECURSION_LIMIT = 20000


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from .engines.processes import interrupted, unwind_on_signals
    sys.setrecursionlimit(max(sys.getrecursionlimit(), RECURSION_LIMIT))
    try:
        with unwind_on_signals():  # SIGINT/SIGTERM/SIGHUP: engines killed, temp files removed
            return args._module.run(args)
    except BtmError as exc:
        print(exc.one_line(), file=sys.stderr)
        return 2
    except InternalError as exc:
        print(f"btm-verify: internal error (a bug in btm-verify, please report it): {exc}", file=sys.stderr)
        return 2
    except RecursionError:
        print("btm-verify: error: the model nests expressions or trees too deeply for this build "
              "(split deep expressions into defines or tables)", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. piped into `head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt as exc:  # also engines.processes.Interrupted
        return interrupted(exc)  # 128 + the signal number


if __name__ == "__main__":
    sys.exit(main())
