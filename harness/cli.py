"""The ``harv`` command line: one sub-command per job, each registered by the module that owns it.

Every module in ``SUBCOMMAND_MODULES`` has ``register(subparsers)``, which adds its sub-commands
and sets ``func(args) -> int`` on each. Bad input (``InputError``, or a file that cannot be read or
written) becomes one line on stderr and exit status 2; Ctrl-C one line, "interrupted", and exit status
130 (a command writes its files whole, through temporary files renamed into place, so what it had
finished is kept and nothing is half-written).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys

from aircraft.errors import InputError
from aircraft.interrupts import INTERRUPTED, sigint_held

SUBCOMMAND_MODULES = ("aircraft.cli", "harness.commands", "trajectory.cli", "harness.compare", "harness.herbst",
                      "harness.acmi", "harness.replay_report")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="harv", description=__doc__.splitlines()[0])
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    try:
        with sigint_held():     # a Ctrl-C inside an extension's import would be "ImportError: initialization failed"
            parser = build_parser()
        args = parser.parse_args(argv)
        return int(args.func(args) or 0)
    except InputError as err:
        print(f"harv: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:     # a file or folder the user named that cannot be read or written
        where = f"{err.filename}: " if err.filename else ""
        print(f"harv: error: {where}{err.strerror or err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("harv: interrupted", file=sys.stderr)
        _forget_unhandled_interrupt()
        return INTERRUPTED


def _forget_unhandled_interrupt() -> None:
    """A Ctrl-C that lands while an extension module runs Python code through ``PyRun_String`` (as
    some do while they are imported) makes CPython note an "unhandled" KeyboardInterrupt, even once
    it is caught here, and end the process by SIGINT instead of with our status. The next
    ``PyRun_String`` clears the note; this is one that does nothing else."""
    with contextlib.suppress(Exception):
        import ctypes
        ctypes.pythonapi.PyRun_SimpleString(b"")


if __name__ == "__main__":
    sys.exit(main())
