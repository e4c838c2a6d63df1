"""The switch that compiles the control laws' numeric cores with numba.

A core is written once, as a plain function on floats and numpy arrays (loops, no numpy calls
whose result depends on how they sum), and marked ``@jit``. With compilation on (the default)
``jit`` is ``numba.njit(cache=True)``: machine code, cached on disk beside the module (its
``__pycache__``, or numba's user cache when that folder cannot be written), so a later process
loads it instead of compiling it again. ``HARV_NUMBA=0`` in the environment leaves every core
the plain Python function it is; the two paths run the same arithmetic in the same order
(IEEE operations and libm, no fast-math), so their logs are the same to the last bit.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from aircraft.errors import InputError

SWITCH = "HARV_NUMBA"


def _enabled() -> bool:
    """Whether the cores are compiled: ``HARV_NUMBA`` unset, empty or "1"; "0" turns it off."""
    value = os.environ.get(SWITCH, "1")
    if value not in ("", "0", "1"):
        raise InputError(f"environment variable {SWITCH}={value!r}: expected 0 (plain Python) or 1 (compiled)")
    return value != "0"


ENABLED = _enabled()

if ENABLED:
    import numba


def jit(function_or_signature: Callable | str) -> Callable:
    """``@jit``: the function compiled (numba, nopython, cached on disk) at its first call, when
    ``ENABLED``; else the function itself. ``@jit("(f8[:], i8)")``: compiled at import for these
    argument types (an entry point called from Python): loaded from the disk cache by the process
    that imports it, so that a batch's forked workers inherit it instead of each loading it."""
    if callable(function_or_signature):
        return numba.njit(cache=True)(function_or_signature) if ENABLED else function_or_signature
    signature = function_or_signature

    def decorate(function: Callable) -> Callable:
        return numba.njit(signature, cache=True)(function) if ENABLED else function
    return decorate
