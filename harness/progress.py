"""Progress bars on stderr for the long commands (``run``, ``batch``, ``herbst``): shown when stderr
is a terminal (and ``CI`` is not set), quiet otherwise, so that logs and pipes get no bar."""

from __future__ import annotations

import os
import sys

import tqdm as tqdm_module
from tqdm import tqdm

tqdm_module.tqdm.monitor_interval = 0     # no monitor thread in a process that forks (harv batch)


def shown() -> bool:
    """Whether a progress bar is drawn: stderr is a terminal and ``CI`` is not set."""
    return sys.stderr.isatty() and not os.environ.get("CI")


def bar(total: float, desc: str, unit: str) -> tqdm:
    """A tqdm bar on stderr, disabled unless ``shown()``; it leaves no line behind when closed."""
    return tqdm(total=total, desc=desc, unit=unit, disable=not shown(), leave=False, file=sys.stderr)
