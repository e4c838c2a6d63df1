"""The ``harv`` command line: one sub-command per job, each registered by the module that owns it.

Every module in ``SUBCOMMAND_MODULES`` has ``register(subparsers)``, which adds its sub-commands
and sets ``func(args) -> int`` on each. Bad input (``InputError``) becomes one line on stderr and
exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from aircraft.errors import InputError

SUBCOMMAND_MODULES = ("aircraft.cli", "harness.commands", "trajectory.cli", "harness.compare", "harness.herbst")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="harv", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except InputError as err:
        print(f"harv: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
