"""Ctrl-C (SIGINT) around code that must not be cut in half, or that would swallow it."""

from __future__ import annotations

import contextlib
import io
import signal
import sys
import threading
from collections.abc import Iterator

INTERRUPTED = 130     # exit status after a Ctrl-C (128 + SIGINT), as a shell reports it


@contextlib.contextmanager
def sigint_held() -> Iterator[None]:
    """SIGINT blocked inside (a Ctrl-C then arrives on leaving): for the few steps that must not
    be cut in half, such as renaming a finished output into place."""
    held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)


@contextlib.contextmanager
def interrupt_kept() -> Iterator[None]:
    """Around a call into a library that catches the KeyboardInterrupt of a Ctrl-C and turns it into
    its own failure (CasADi's IPOPT: "NonIpopt_Exception_Thrown"): the Ctrl-C still stops the call,
    and KeyboardInterrupt is raised when the block ends, however the library reported it. What the
    library writes to ``sys.stderr`` meanwhile is passed on when the block ends, but for its own
    lines about the interrupt (CasADi's 'WARNING("KeyboardInterruptException")'). Nothing changes
    where SIGINT is ignored, or outside the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous in (signal.SIG_IGN, None):
        yield
        return
    hit = []

    def handler(signum, frame):
        hit.append(signum)
        raise KeyboardInterrupt

    stderr, sys.stderr = sys.stderr, io.StringIO()
    signal.signal(signal.SIGINT, handler)
    try:
        yield
    except BaseException:
        if hit:
            raise KeyboardInterrupt from None
        raise
    finally:
        signal.signal(signal.SIGINT, previous)
        written, sys.stderr = sys.stderr.getvalue(), stderr
        stderr.writelines(line for line in written.splitlines(keepends=True)
                          if not (hit and "KeyboardInterrupt" in line))
    if hit:
        raise KeyboardInterrupt
