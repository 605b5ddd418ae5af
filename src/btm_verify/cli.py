"""The `btm-verify` command line: argument parsing and error reporting only.

Each subcommand lives in `btm_verify.commands.<name>` and exposes
`add_arguments(parser)` and `run(args) -> int`. Exit codes: 0 all checked specs
hold, 1 some spec is violated, 2 usage, input or engine error.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from .errors import BtmError, InternalError

SUBCOMMANDS = {
    "check": "verify specs of a .bt model with the model checker",
    "replay": "show a saved counterexample (JSON) again, tick by tick",
    "engine": "install or inspect the model-checking engines",
    "ltl2ba": "translate an LTL formula to a Spin never claim",
    "monitor": "generate a standalone Python or C monitor",
    "build": "generate a runnable Python (py_trees) implementation of the tree",
    "simulate": "run the model's interpreter with a random environment",
    "smv": "write the .smv model of a .bt file",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors: one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="btm-verify", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, help_text in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        try:
            module = importlib.import_module(f".commands.{name}", __package__)
        except ModuleNotFoundError as exc:
            if exc.name != f"{__package__}.commands.{name}":
                raise
            p.set_defaults(_module=None)
            continue
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args._module is None:
        print(f"btm-verify: error: '{args.command}' is not available in this build", file=sys.stderr)
        return 2
    try:
        return args._module.run(args)
    except BtmError as exc:
        print(exc.one_line(), file=sys.stderr)
        return 2
    except InternalError as exc:
        print(f"btm-verify: internal error (a bug in btm-verify, please report it): {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. piped into `head`
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print("btm-verify: interrupted", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
