"""The switch that compiles the control laws' numeric cores with numba.

A core is written once, as a plain function on floats and numpy arrays (loops, no numpy calls
whose result depends on how they sum), and marked ``@jit``. With compilation on (the default)
``jit`` is ``numba.njit(cache=True)``: machine code, cached on disk beside the module (its
``__pycache__``, or numba's user cache when that folder cannot be written), so a later process
loads it instead of compiling it again. ``HARV_NUMBA=0`` in the environment leaves every core
the plain Python function it is; the two paths run the same arithmetic in the same order
(IEEE operations and libm, no fast-math), so their logs are the same to the last bit.

``record`` declares a class of named fields (arrays) that a compiled core takes as one argument: a
numba structref when compiled (passing it costs one argument, where each array costs its own
type check and unboxing), a named tuple otherwise.
"""

from __future__ import annotations

import collections
import functools
import os
import sys
from collections.abc import Callable, Sequence

from aircraft import units

SWITCH = "HARV_NUMBA"


def _switch() -> tuple[bool, str | None]:
    """(whether the cores are compiled, what is wrong with the switch): ``HARV_NUMBA`` unset, empty
    or "1" compiles them; "0" turns it off; anything else is refused when a core is first called,
    so that what needs no core (``harv --help``) still works."""
    value = os.environ.get(SWITCH, "1")
    if value not in ("", "0", "1"):
        return False, f"environment variable {SWITCH}={value!r}: expected 0 (plain Python) or 1 (compiled)"
    return value != "0", None


ENABLED, PROBLEM = _switch()

if ENABLED:
    import numba
    from numba.experimental import structref

_RECORDS: dict[str, object] = {}     # record or tuple name -> its numba type, for the signatures of ``jit``


def _refused(function: Callable) -> Callable:
    """``function`` in place of a core while the switch is bad: its call prints the one line that
    says so and exits with status 2 (in the CLI as outside it: no traceback)."""
    @functools.wraps(function)
    def refuse(*args, **kwargs):
        print(f"harv: error: {PROBLEM}", file=sys.stderr)
        raise SystemExit(2)
    return refuse


def jit(function_or_signature: Callable | str, inline: bool = False) -> Callable:
    """``@jit``: the function compiled (numba, nopython, cached on disk) at its first call, when
    ``ENABLED``, and inlined into the compiled functions that call it (numba's IR inlining: the
    same operations without the call and the reference counts of its array arguments; a DI
    step's compiled arithmetic 5.7 -> 5.2 us); else the function itself.
    ``@jit("(f8[:], i8)")``: compiled at import for these argument types (an entry point called
    from Python; called, not inlined, from compiled code): loaded from the disk cache by the
    process that imports it, so that a batch's forked workers inherit it instead of each
    loading it. ``@jit("(f8[:], i8)", inline=True)``: the same, and inlined into its compiled
    callers too (for the thin cores of a step, each called once: inlined, its array arguments
    cost no reference counts; every inlined copy is compiled again, so not for the large ones,
    and not where a call passes more than 30 arguments: CPython passes those as ``*args``,
    which numba cannot inline)."""
    if callable(function_or_signature):
        return _decorate(function_or_signature, None)
    return functools.partial(_decorate, signature=function_or_signature, inline=inline)


def _decorate(function: Callable, signature: str | None, inline: bool = True) -> Callable:
    if PROBLEM is not None:
        return _refused(function)
    if not ENABLED:
        return function
    if signature is None:
        return numba.njit(cache=True, inline="always")(function)
    return numba.njit(eval(signature, {}, {**vars(numba.types), **_RECORDS}), cache=True,
                      inline="always" if inline else "never")(function)


def entry(function: Callable) -> Callable:
    """The machine code of the ``jit`` entry point ``function`` (one explicit signature), called
    without numba's dispatch: the dispatcher types every argument (a structref through Python:
    about 0.5 us) to choose the overload whose wrapper it then calls; this is that wrapper.
    Only for calls whose arguments the caller builds itself with exactly the signature's types:
    the wrapper does not check them, and a wrong one may crash the process. Plain (or refused):
    the function itself."""
    if not ENABLED or PROBLEM is not None:
        return function
    (signature,) = function.signatures
    return function.overloads[signature].entry_point


def record(name: str, module: str, fields: Sequence[tuple[str, str]]) -> type:
    """A class of the named ``fields`` ((name, numba type as in a signature: "f8[:]", ...)),
    built from them in this order, that a compiled core takes as one argument and reads by name
    (``params.lower``); ``name`` is its type's name in the signatures of ``jit``, and the class
    must be bound to ``name`` in ``module`` (the disk cache finds it there). Compiled: a numba
    structref (its fields refer to the arrays given, which compiled code writes in place), made
    by a compiled constructor that the defining module declares with ``jit(cls.signature)``
    (the fields in, the record out); plain: a named tuple."""
    names = tuple(field for field, _ in fields)
    if not ENABLED:
        cls = collections.namedtuple(name, names, module=module)
    else:
        cls = type(name, (structref.StructRefProxy,), {"__module__": module, "__slots__": ()})
        cls.numba_type = type("numba_type", (numba.types.StructRef,),
                              {"__module__": module, "__qualname__": f"{name}.numba_type"})
        structref.register(cls.numba_type)
        structref.define_proxy(cls, cls.numba_type, list(names))
        kinds = (eval(kind, {}, vars(numba.types)) for _, kind in fields)
        _RECORDS[name] = cls.numba_type(list(zip(names, kinds)))
    cls.signature = f"{name}({', '.join(kind for _, kind in fields)})"
    return cls


def named_tuple(name: str, cls: type, kinds: Sequence[str]) -> None:
    """Declare ``name`` in the signatures of ``jit``: the named-tuple class ``cls`` with its fields'
    numba types ``kinds`` (as in a signature: "f8", "UniTuple(f8, 2)", ...), so that a compiled entry
    point takes one as it is (its wrapper unboxes a tuple's floats in C: a FlightState in about
    0.2 us, where packing it into an array from Python costs 0.6). Plain: nothing to declare."""
    if ENABLED:
        _RECORDS[name] = numba.types.NamedTuple([eval(kind, {}, vars(numba.types)) for kind in kinds], cls)


# ``aircraft.units.wrap_rad`` compiled, the one copy the compiled cores call (the control laws'
# mu and chi errors, the reference look-up's wrapped channels)
wrap_rad = jit(units.wrap_rad)
