"""Linear algebra on 3-vectors and small matrices as plain Python floats.

The controller's per-step work is on 3x3 to 3x7 matrices, where one numpy call costs more than
the arithmetic it does; these helpers take sequences (tuples, lists, rows of a matrix) and
return tuples. ``solve`` is Cramer's rule, for the well-conditioned 1x1 to 3x3 systems of the control laws (it
raises only on an exactly zero determinant).
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

import numpy as np

Vec = Sequence[float]


def floats(x: np.ndarray | Vec) -> list[float]:
    """A vector (numpy array or sequence) as a list of Python floats."""
    return x.tolist() if isinstance(x, np.ndarray) else [float(e) for e in x]


def dot(a: Vec, b: Vec) -> float:
    """Sum of the products, in order."""
    return sum(map(operator.mul, a, b))


def cross(a: Vec, b: Vec) -> tuple[float, float, float]:
    """a x b."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


def solve(a: Sequence[Vec], b: Vec) -> tuple[float, ...]:
    """x with a x = b for a square ``a`` (rows) of size 1, 2 or 3, by Cramer's rule (its cofactors
    are the cheapest exact inverse at this size); np.linalg.LinAlgError if ``a`` is singular."""
    n = len(b)
    if n == 3:
        (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a
        b0, b1, b2 = b
        c00, c01, c02 = a11 * a22 - a12 * a21, a12 * a20 - a10 * a22, a10 * a21 - a11 * a20
        det = a00 * c00 + a01 * c01 + a02 * c02
        if det == 0.0:
            raise np.linalg.LinAlgError("Singular matrix")
        return ((b0 * c00 + b1 * (a02 * a21 - a01 * a22) + b2 * (a01 * a12 - a02 * a11)) / det,
                (b0 * c01 + b1 * (a00 * a22 - a02 * a20) + b2 * (a02 * a10 - a00 * a12)) / det,
                (b0 * c02 + b1 * (a01 * a20 - a00 * a21) + b2 * (a00 * a11 - a01 * a10)) / det)
    if n == 2:
        (a00, a01), (a10, a11) = a
        det = a00 * a11 - a01 * a10
        if det == 0.0:
            raise np.linalg.LinAlgError("Singular matrix")
        return ((a11 * b[0] - a01 * b[1]) / det, (a00 * b[1] - a10 * b[0]) / det)
    if n == 1 and a[0][0] != 0.0:
        return (b[0] / a[0][0],)
    raise np.linalg.LinAlgError("Singular matrix" if n == 1 else f"solve: size {n}, expected 1, 2 or 3")
