"""What the effectors can do to the attitude now: the attainable angular acceleration (from their
position limits) and angular jerk (from their rate limits), and the largest wind-angle rate from
which that authority can still stop the aircraft on its command.

On a rate-limited actuator an inversion whose outer loop asks for more than the effectors can
stop in time limit-cycles: the demanded moment reverses faster than the stabilators can slew
(the HARV's at 40 deg/s), the effectors run from limit to limit and the error grows. Bounding the
desired alpha_dot and mu_dot by the stopping rate keeps every demand one the effectors can take
back; near the command the loop's own gain rules. The numbers come from the on-board model's
effectiveness at this state, so the bound follows dynamic pressure, thrust and alpha.

Axes: body pitch for alpha (alpha_dot ~ q at small beta), the stability-axis roll
(cos(alpha) p + sin(alpha) r) for mu and the stability-axis yaw (sin(alpha) p - cos(alpha) r,
beta_dot's rate part) for beta. Attainable acceleration along an axis d: every effector moved
to whichever limit helps, ``sum_j max(g_j (lo_j - u_j), g_j (hi_j - u_j))`` with g = d . I^-1 B; the
jerk: every effector at its rate limit the helpful way, ``sum_j |g_j| rate_j``. Both ignore what
the other axes need of the same effectors, which is what the margin is for.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from controllers.compiled import jit


class Authority(NamedTuple):
    """Along one axis: attainable angular acceleration either way (rad/s^2, both >= 0) and
    angular jerk (rad/s^3)."""

    accel_up_rps2: float
    accel_down_rps2: float
    jerk_rps3: float


def attainable(effectiveness: np.ndarray, inverse_inertia: np.ndarray, u_now: Sequence[float],
               lower: Sequence[float], upper: Sequence[float], rates_rps: Sequence[float],
               alpha_rad: float) -> tuple[Authority, Authority, Authority]:
    """(pitch, stability-axis roll, stability-axis yaw) authority of effectors at ``u_now`` (rad) within the box
    ``lower``..``upper`` and moving at most ``rates_rps``, with ``effectiveness`` the model's
    d moment / d u (3 x n, N m per rad) and ``inverse_inertia`` the body inertia tensor's inverse
    (``OnboardModel.inverse_inertia``). The arithmetic is ``attainable_table`` (compiled)."""
    out = attainable_table(np.ascontiguousarray(effectiveness, dtype=float), np.asarray(inverse_inertia, dtype=float),
                      np.asarray(u_now, dtype=float), np.asarray(lower, dtype=float), np.asarray(upper, dtype=float),
                      np.asarray(rates_rps, dtype=float), float(alpha_rad)).tolist()
    return Authority._make(out[0]), Authority._make(out[1]), Authority._make(out[2])


@jit("(f8[:, :], f8[:, :], f8[:], f8[:], f8[:], f8[:], f8)")
def attainable_table(effectiveness, inverse_inertia, u_now, lower, upper, rates_rps, alpha_rad: float):
    """Rows pitch, roll, yaw; columns (accel up, accel down, jerk) of ``attainable``."""
    n = effectiveness.shape[1]
    per_effector = np.zeros((3, n))              # angular acceleration per rad of each effector
    for i in range(3):
        for j in range(n):
            total = 0.0
            for k in range(3):
                total += inverse_inertia[i, k] * effectiveness[k, j]
            per_effector[i, j] = total
    ca, sa = math.cos(alpha_rad), math.sin(alpha_rad)
    axes = ((0.0, 1.0, 0.0), (ca, 0.0, sa), (sa, 0.0, -ca))
    out = np.zeros((3, 3))
    for a in range(3):
        up_total, down_total, jerk = 0.0, 0.0, 0.0
        for j in range(n):
            g = axes[a][0] * per_effector[0, j] + axes[a][1] * per_effector[1, j] + axes[a][2] * per_effector[2, j]
            down, up = g * (lower[j] - u_now[j]), g * (upper[j] - u_now[j])
            up_total += max(down, up)
            down_total += min(down, up)
            jerk += abs(g) * rates_rps[j]
        out[a, 0], out[a, 1], out[a, 2] = up_total, -down_total, jerk
    return out


@jit
def stopping_rate(distance_rad: float, decel_rps2: float, jerk_rps3: float) -> float:
    """The largest rate (rad/s) from which a deceleration ramped at ``jerk_rps3`` up to at most
    ``decel_rps2`` stops within ``distance_rad``: triangular profile (d = r^1.5 / J^0.5) while
    sqrt(r J) <= A, trapezoidal beyond (d = r^2 / 2A + r A / 2J)."""
    if distance_rad <= 0.0 or decel_rps2 <= 0.0 or jerk_rps3 <= 0.0:
        return 0.0
    rate = distance_rad ** (2.0 / 3.0) * jerk_rps3 ** (1.0 / 3.0)
    if rate * jerk_rps3 <= decel_rps2 * decel_rps2:
        return rate
    a, j = decel_rps2, jerk_rps3
    return -a * a / (2.0 * j) + math.sqrt((a * a) * (a * a) / (4.0 * j * j) + 2.0 * distance_rad * a)


@jit
def wind_rate_bounds(pitch: Authority, roll: Authority, yaw: Authority, alpha_error_rad: float,
                     beta_error_rad: float, mu_error_rad: float, margin: float) -> tuple[float, float, float]:
    """Bounds (rad/s) of the desired (alpha_dot, beta_dot, mu_dot): ``margin`` times the rate from
    which the authority opposing the motion towards the command stops on it (compiled)."""
    alpha_decel = pitch.accel_down_rps2 if alpha_error_rad > 0.0 else pitch.accel_up_rps2
    mu_decel = roll.accel_down_rps2 if mu_error_rad > 0.0 else roll.accel_up_rps2
    beta_decel = yaw.accel_down_rps2 if beta_error_rad > 0.0 else yaw.accel_up_rps2
    return (margin * stopping_rate(abs(alpha_error_rad), alpha_decel, pitch.jerk_rps3),
            margin * stopping_rate(abs(beta_error_rad), beta_decel, yaw.jerk_rps3),
            margin * stopping_rate(abs(mu_error_rad), mu_decel, roll.jerk_rps3))
