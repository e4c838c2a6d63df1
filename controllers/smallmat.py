"""Linear algebra on 3-vectors and small matrices as plain Python floats.

The controller's per-step work is on 3x3 to 3x7 matrices, where one numpy call costs more than
the arithmetic it does; these helpers take sequences (tuples, lists, rows of a matrix) and
return tuples. ``cramer`` is Cramer's rule on arrays, for the well-conditioned 1x1 to 3x3 systems of the
control laws (compiled, as ``cross``: the compiled cores call them).
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

import numpy as np

from controllers.compiled import jit

Vec = Sequence[float]


def floats(x: np.ndarray | Vec) -> list[float]:
    """A vector (numpy array or sequence) as a list of Python floats."""
    return x.tolist() if isinstance(x, np.ndarray) else [float(e) for e in x]


def dot(a: Vec, b: Vec) -> float:
    """Sum of the products, in order."""
    return sum(map(operator.mul, a, b))


@jit
def cross(a: Vec, b: Vec) -> tuple[float, float, float]:
    """a x b (compiled: also inside the compiled cores)."""
    a0, a1, a2 = a[0], a[1], a[2]
    b0, b1, b2 = b[0], b[1], b[2]
    return (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


@jit("(f8[:, :], f8[:])")
def cramer(a, b):
    """(x, True) with a x = b for a square array ``a`` of size 1, 2 or 3, by Cramer's rule (its
    cofactors are the cheapest exact inverse at this size); (zeros, False) if ``a`` is exactly
    singular or of another size."""
    n = b.shape[0]
    x = np.zeros(n)
    if n == 3:
        a00, a01, a02, a10, a11, a12 = a[0, 0], a[0, 1], a[0, 2], a[1, 0], a[1, 1], a[1, 2]
        a20, a21, a22 = a[2, 0], a[2, 1], a[2, 2]
        b0, b1, b2 = b[0], b[1], b[2]
        c00, c01, c02 = a11 * a22 - a12 * a21, a12 * a20 - a10 * a22, a10 * a21 - a11 * a20
        det = a00 * c00 + a01 * c01 + a02 * c02
        if det == 0.0:
            return x, False
        x[0] = (b0 * c00 + b1 * (a02 * a21 - a01 * a22) + b2 * (a01 * a12 - a02 * a11)) / det
        x[1] = (b0 * c01 + b1 * (a00 * a22 - a02 * a20) + b2 * (a02 * a10 - a00 * a12)) / det
        x[2] = (b0 * c02 + b1 * (a01 * a20 - a00 * a21) + b2 * (a00 * a11 - a01 * a10)) / det
        return x, True
    if n == 2:
        det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
        if det == 0.0:
            return x, False
        x[0], x[1] = (a[1, 1] * b[0] - a[0, 1] * b[1]) / det, (a[0, 0] * b[1] - a[1, 0] * b[0]) / det
        return x, True
    if n == 1 and a[0, 0] != 0.0:
        x[0] = b[0] / a[0, 0]
        return x, True
    return x, False
