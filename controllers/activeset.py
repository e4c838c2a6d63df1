"""The numeric core of the box- and row-constrained least-squares allocation, compiled by
``controllers.compiled.jit``: Härkegård's active-set method (2002, ``wls_alloc``) extended by one
linear row limit, a Householder least-squares solver, and the moves onto the row limit that it
and the daisy chain share.

Arrays are float64 (``active`` int64); a vector ``u`` over n allocation variables, the working
set ``active`` over n + 1 entries (-1 at the lower bound, +1 at the upper, 0 free; the last one
is the row limit's, used only when ``has_row``). ``controllers.allocation`` wraps these for the
allocators.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.compiled import jit

AT_BOUND_RAD = 1e-9


@jit
def on_bound(x: float, lower: float, upper: float) -> bool:
    """Whether ``x`` rests on the bound ``lower`` or ``upper`` (within AT_BOUND_RAD)."""
    return x <= lower + AT_BOUND_RAD or x >= upper - AT_BOUND_RAD


@jit
def dot(a, b) -> float:
    """Sum of the products, in index order."""
    total = 0.0
    for i in range(a.shape[0]):
        total += a[i] * b[i]
    return total


@jit
def least_squares(M, rhs):
    """argmin ||M z - rhs|| for M (m x k, m >= k) by Householder QR and back substitution;
    numpy's SVD solver (``lstsq``) where M has an exactly zero column left to reduce."""
    m, k = M.shape
    R = M.copy()
    y = rhs.copy()
    v = np.empty(m)
    for j in range(k):
        norm2 = 0.0
        for i in range(j, m):
            norm2 += R[i, j] * R[i, j]
        if norm2 == 0.0:
            return np.linalg.lstsq(M, rhs, rcond=-1.0)[0]
        alpha = -math.copysign(math.sqrt(norm2), R[j, j])
        v_norm2 = 0.0
        for i in range(j, m):
            v[i] = R[i, j]
            if i == j:
                v[i] -= alpha
            v_norm2 += v[i] * v[i]
        for c in range(j, k):
            s = 0.0
            for i in range(j, m):
                s += v[i] * R[i, c]
            s = 2.0 * s / v_norm2
            for i in range(j, m):
                R[i, c] -= s * v[i]
        s = 0.0
        for i in range(j, m):
            s += v[i] * y[i]
        s = 2.0 * s / v_norm2
        for i in range(j, m):
            y[i] -= s * v[i]
    z = np.empty(k)
    for j in range(k - 1, -1, -1):
        s = y[j]
        for c in range(j + 1, k):
            s -= R[j, c] * z[c]
        z[j] = s / R[j, j]
    return z


@jit("(f8[:], f8[:], f8[:], f8, f8)")
def row_limit_within(row, lower, upper, limit_lower: float, limit_upper: float):
    """(lower, upper) of ``limit_lower <= row . u <= limit_upper`` narrowed to what the box
    ``lower``..``upper`` can reach; if the two do not overlap, both the reachable value nearest
    to the limit (so the box and the limit together are never empty)."""
    low, high = 0.0, 0.0
    for i in range(row.shape[0]):
        r = row[i]
        low += r * (lower[i] if r > 0 else upper[i])
        high += r * (upper[i] if r > 0 else lower[i])
    new_lower, new_upper = max(limit_lower, low), min(limit_upper, high)
    if new_lower > new_upper:
        new_lower = new_upper = high if high < limit_lower else low
    return new_lower, new_upper


@jit
def onto_row(u, row, target: float, lower, upper, held):
    """``u`` moved within its box until ``row . u`` reaches ``target`` (or as near as the box
    allows): largest row entries first, variables not ``held`` before held ones (stable order).
    Returns the moved vector and a flag per variable that moved."""
    n = u.shape[0]
    u = u.copy()
    moved = np.zeros(n, dtype=np.bool_)
    order = np.empty(n, dtype=np.int64)
    count = 0
    for pass_held in (False, True):           # insertion sort by -|row|, stable, within each group
        start = count
        for i in range(n):
            if row[i] != 0.0 and held[i] == pass_held:
                j = count
                while j > start and abs(row[order[j - 1]]) < abs(row[i]):
                    order[j] = order[j - 1]
                    j -= 1
                order[j] = i
                count += 1
    value = dot(row, u)
    for position in range(count):
        i = order[position]
        gap = target - value
        if abs(gap) <= AT_BOUND_RAD:
            break
        x = min(max(u[i] + gap / row[i], lower[i]), upper[i])
        if x != u[i]:
            value += row[i] * (x - u[i])
            u[i] = x
            moved[i] = True
    return u, moved


@jit("(f8[:, :], f8[:], f8[:], f8[:], f8[:], f8[:], f8, f8[:], f8[:], i8[:], b1, f8[:], f8, f8, i8)")
def wls_active_set(B, v, lower, upper, w_u, w_v, gamma: float, u_pref, u_start, active_start, has_row: bool,
                   row, limit_lower: float, limit_upper: float, max_iterations: int):
    """min ||W_u (u - u_pref)||^2 + gamma ||W_v (B u - v)||^2 over lower <= u <= upper and, with
    ``has_row``, ``limit_lower <= row . u <= limit_upper`` (narrowed by ``row_limit_within``).

    Starts from the working set ``active_start`` (n + 1 entries); returns (u, active, converged).
    With the row limit in the working set the step stays on it: the free variable with the
    largest row entry is eliminated through the row. KKT check: the gradient is the bound and
    row normals times non-negative multipliers; the most negative one leaves the working set.
    """
    m, n = B.shape
    sqrt_gamma = math.sqrt(gamma)
    A = np.zeros((m + n, n))
    b = np.empty(m + n)
    for i in range(m):
        scale = sqrt_gamma * w_v[i]
        for j in range(n):
            A[i, j] = scale * B[i, j]
        b[i] = scale * v[i]
    for j in range(n):
        A[m + j, j] = w_u[j]
        b[m + j] = w_u[j] * u_pref[j]
    active = active_start.copy()
    if not has_row:
        active[n] = 0
    u = np.empty(n)
    for i in range(n):
        a = active[i]
        u[i] = lower[i] if a < 0 else upper[i] if a > 0 else min(max(u_start[i], lower[i]), upper[i])
    if has_row:
        limit_lower, limit_upper = row_limit_within(row, lower, upper, limit_lower, limit_upper)
        value = dot(row, u)
        target = (limit_lower if active[n] < 0 else limit_upper if active[n] > 0
                  else min(max(value, limit_lower), limit_upper))
        if target != value:
            u, moved = onto_row(u, row, target, lower, upper, active[:n] != 0)
            for i in range(n):
                if moved[i]:
                    active[i] = 0      # a start on the row limit; moved variables leave the working set
            if abs(dot(row, u) - target) > AT_BOUND_RAD:
                active[n] = 0
    free, step, residual = np.empty(n, dtype=np.int64), np.empty(n), np.empty(m + n)    # work arrays
    for _ in range(max_iterations):
        n_free = 0
        row_free = False
        for i in range(n):
            if active[i] == 0:
                free[n_free] = i
                n_free += 1
                row_free = row_free or row[i] != 0.0
        on_row = has_row and active[n] != 0 and row_free
        step[:] = 0.0
        if n_free:
            residual[:] = b
            for r in range(m + n):
                for j in range(n):
                    residual[r] -= A[r, j] * u[j]
            if on_row:
                k = free[0]
                for f in range(1, n_free):
                    if abs(row[free[f]]) > abs(row[k]):
                        k = free[f]
                others = np.empty(n_free - 1, dtype=np.int64)
                ratios = np.empty(n_free - 1)
                count = 0
                for f in range(n_free):
                    if free[f] != k:
                        others[count] = free[f]
                        ratios[count] = row[free[f]] / row[k]
                        count += 1
                if count:
                    reduced = np.empty((m + n, count))
                    for r in range(m + n):
                        for c in range(count):
                            reduced[r, c] = A[r, others[c]] - A[r, k] * ratios[c]
                    solution = least_squares(reduced, residual)
                    for c in range(count):
                        step[others[c]] = solution[c]
                along = 0.0
                for c in range(count):
                    along += ratios[c] * step[others[c]]
                step[k] = -along
            else:
                columns = np.empty((m + n, n_free))
                for r in range(m + n):
                    for f in range(n_free):
                        columns[r, f] = A[r, free[f]]
                solution = least_squares(columns, residual)
                for f in range(n_free):
                    step[free[f]] = solution[f]
        # the first blocking constraint: the smallest fraction of the step (ties: lowest index)
        hit, fraction = -1, 0.0
        for f in range(n_free):
            i = free[f]
            trial = u[i] + step[i]
            if step[i] != 0.0 and not lower[i] <= trial <= upper[i]:
                this = max(((lower[i] if step[i] < 0 else upper[i]) - u[i]) / step[i], 0.0)
                if hit < 0 or this < fraction:
                    hit, fraction = i, this
        if has_row and not active[n]:
            value, change = dot(row, u), dot(row, step)
            if change != 0.0 and not limit_lower <= value + change <= limit_upper:
                this = max(((limit_lower if change < 0 else limit_upper) - value) / change, 0.0)
                if hit < 0 or this < fraction:
                    hit, fraction = n, this
        if hit < 0:
            for i in range(n):
                u[i] += step[i]
            if n_free == n and not (has_row and active[n]):      # nothing held
                return u, active, True
            fitted = -b
            for r in range(m + n):
                for j in range(n):
                    fitted[r] += A[r, j] * u[j]
            gradient = np.zeros(n)
            largest = 1.0
            for j in range(n):
                for r in range(m + n):
                    gradient[j] += A[r, j] * fitted[r]
                largest = max(largest, abs(gradient[j]))
            # the row's part (mu * row) follows from the free components, where no bound acts
            mu = 0.0
            if on_row:
                along, norm2 = 0.0, 0.0
                for f in range(n_free):
                    along += row[free[f]] * gradient[free[f]]
                    norm2 += row[free[f]] * row[free[f]]
                mu = along / norm2
            worst, lowest = 0, 0.0
            for i in range(n + has_row):
                if i < n:
                    multiplier = -active[i] * (gradient[i] - mu * (row[i] if has_row else 0.0))
                else:
                    multiplier = -active[n] * mu if on_row else 0.0
                if i == 0 or multiplier < lowest:
                    worst, lowest = i, multiplier
            if lowest >= -1e-12 * largest:
                return u, active, True
            active[worst] = 0
            continue
        for i in range(n):
            u[i] = min(max(u[i] + fraction * step[i], lower[i]), upper[i])
        if hit == n:
            active[n] = -1 if dot(row, step) < 0 else 1
        else:
            u[hit] = lower[hit] if step[hit] < 0 else upper[hit]
            active[hit] = -1 if step[hit] < 0 else 1
            if has_row and active[n]:
                row_free = False
                for i in range(n):
                    row_free = row_free or (active[i] == 0 and row[i] != 0.0)
                if not row_free:
                    active[n] = 0          # every variable of the row is held: the row is implied
    return u, active, False
