"""Linear algebra on 3-vectors and small matrices as plain Python floats.

The controller's per-step work is on 3x3 to 3x7 matrices, where one numpy call costs more than
the arithmetic it does; these helpers take sequences (tuples, lists, rows of a matrix) and
return tuples. ``solve`` is Gaussian elimination with partial pivoting, as LAPACK's ``gesv``.
"""

from __future__ import annotations

import operator
from typing import Sequence

import numpy as np

Vec = Sequence[float]


def floats(x) -> list[float]:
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
    """x with a x = b for a square ``a`` (rows); np.linalg.LinAlgError if it is singular."""
    n = len(b)
    rows = [[*row, rhs] for row, rhs in zip(a, b)]
    for k in range(n):
        pivot = k
        for i in range(k + 1, n):
            if abs(rows[i][k]) > abs(rows[pivot][k]):
                pivot = i
        rows[k], rows[pivot] = rows[pivot], rows[k]
        top = rows[k]
        if top[k] == 0.0:
            raise np.linalg.LinAlgError("Singular matrix")
        for row in rows[k + 1:]:
            f = row[k] / top[k]
            for j in range(k + 1, n + 1):
                row[j] -= f * top[j]
    x = [0.0] * n
    for k in range(n - 1, -1, -1):
        row = rows[k]
        x[k] = (row[n] - dot(row[k + 1:n], x[k + 1:])) / row[k]
    return tuple(x)
