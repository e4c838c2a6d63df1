"""Control allocation: required moments [l, m + m_T, n + n_T] -> effector positions (eq. 25).

Effectors are the physical vector of ``controllers.onboard.EFFECTORS`` (rad). The model's moment is
affine in the surfaces and smooth in the nozzle angles, so each allocator solves the linearised
problem ``B u = v`` with ``B`` the effectiveness at a linearisation point ``u0`` and
``v = M_req - M(u0) + B u0``; ``allocate`` re-linearises at the solution (``refinements`` times),
which removes the nozzles' small-angle error.

* ``daisy_chain`` -- the paper's scheme (section 4.4): surfaces first with the nozzles at zero;
  a saturated surface stays at its limit and its backup joins in: the pitch vector for a
  stabilator half, the yaw vector for the rudder and (``roll_vectoring``) the differential
  nozzle pitch for the aileron.
* ``wls`` -- weighted least squares with box limits, min ||W_u (u - u_p)||^2 +
  gamma ||W_v (B u - v)||^2, solved by Härkegård's active-set method (2002), warm-started from
  the previous active set.

Without roll vectoring the two nozzles move together (one pitch-vector variable).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dgels

from controllers.onboard import EFFECTORS, ModelPoint, OnboardModel, evaluate
from controllers.smallmat import dot, floats, solve
from controllers.types import FlightState

ALLOCATORS = ("daisy-chain", "wls")
_LIMIT_OF = ("stab", "stab", "aileron", "rudder", "tv_pitch", "tv_pitch", "tv_yaw")  # per EFFECTORS
_AT_BOUND_RAD = 1e-9


@dataclass(frozen=True)
class Bounds:
    """Box on the physical effector vector (rad), EFFECTORS order, as tuples of floats."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]

    def at_bound(self, u) -> np.ndarray:
        """True where ``u`` rests on its lower or upper bound."""
        return np.array([x <= lo + _AT_BOUND_RAD or x >= hi - _AT_BOUND_RAD
                         for x, lo, hi in zip(u, self.lower, self.upper)])


def position_bounds(limits) -> Bounds:
    """Position limits of a limit set (``af.limit_sets[name]``) as a box."""
    return Bounds(tuple(float(getattr(limits, k).min_rad) for k in _LIMIT_OF),
                  tuple(float(getattr(limits, k).max_rad) for k in _LIMIT_OF))


def rate_limits(limits) -> tuple[float, ...]:
    """Rate limits of a limit set per effector (rad/s), EFFECTORS order."""
    return tuple(float(getattr(limits, k).rate_rps) for k in _LIMIT_OF)


def rate_bounds(position: Bounds, rates_rps, u_now, dt_s: float) -> Bounds:
    """Position box intersected with what the rate limits allow in ``dt_s`` from ``u_now``:
    u_now -+ rate dt, each clipped into the position box."""
    lower, upper = [], []
    for lo, hi, u, rate in zip(position.lower, position.upper, u_now, rates_rps):
        down, up = u - rate * dt_s, u + rate * dt_s
        lower.append(lo if down < lo else hi if down > hi else down)
        upper.append(lo if up < lo else hi if up > hi else up)
    return Bounds(tuple(lower), tuple(upper))


@dataclass(frozen=True)
class WLSWeights:
    """Weights of the WLS problem (documented choice, dimensionless once scaled).

    ``W_v = diag(1 / Ixx, 1 / Iyy, 1 / Izz)`` turns moment errors into angular-acceleration errors
    (rad/s^2); ``gamma`` = 1e6 makes meeting the moment the overriding aim (a 1e-3 rad/s^2 error
    costs as much as 1 rad of deflection). ``W_u`` penalises deflection (rad): surfaces 1, each
    nozzle 5, so where surfaces and vectoring can both serve, surfaces are used. The preferred
    position ``u_p`` is zero.
    """

    gamma: float = 1e6
    surface: float = 1.0
    nozzle: float = 5.0

    def effector_weights(self) -> np.ndarray:
        return np.array([self.surface] * 4 + [self.nozzle] * 3)


def wls_active_set(B: np.ndarray, v, lower, upper, w_u: np.ndarray, w_v: np.ndarray, gamma: float,
                   u_pref: np.ndarray, u_start, active_start, max_iterations: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """Box-constrained WLS allocation by the active-set method (Härkegård 2002, ``wls_alloc``).

    Minimises ||W_u (u - u_pref)||^2 + gamma ||W_v (B u - v)||^2 over lower <= u <= upper.
    ``active_start`` (-1 lower, +1 upper, 0 free) is the working set to start from, e.g. the
    previous step's; returns the solution and its active set. ``B``, ``w_u``, ``w_v`` and
    ``u_pref`` are arrays; the matrix products stay in numpy, the per-effector logic is scalar.
    """
    n = B.shape[1]
    sqrt_gamma = math.sqrt(gamma)
    A = np.concatenate((sqrt_gamma * w_v[:, None] * B, np.diag(w_u)))
    b = np.concatenate((sqrt_gamma * w_v * np.asarray(v, dtype=float), w_u * u_pref))
    lower, upper = floats(lower), floats(upper)
    active = np.asarray(active_start, dtype=int).tolist()
    u = [lo if a < 0 else hi if a > 0 else min(max(x, lo), hi)
         for x, lo, hi, a in zip(floats(u_start), lower, upper, active)]
    for _ in range(max_iterations):
        free = [i for i in range(n) if active[i] == 0]
        step = [0.0] * n
        if free:
            for i, s in zip(free, _least_squares(A if len(free) == n else A[:, free], b - A @ np.array(u))):
                step[i] = s
        trial = [x + s for x, s in zip(u, step)]
        blocked = [i for i in free if not lower[i] <= trial[i] <= upper[i]]
        if not blocked:
            u = trial
            if len(free) == n:          # no bound held: the unconstrained optimum
                return np.array(u), np.array(active)
            gradient = (A.T @ (A @ np.array(u) - b)).tolist()
            multiplier = [-a * g for a, g in zip(active, gradient)]          # >= 0 at the optimum
            worst = min(range(n), key=multiplier.__getitem__)
            if multiplier[worst] >= -1e-12 * max(1.0, max(map(abs, gradient))):
                return np.array(u), np.array(active)
            active[worst] = 0
            continue
        fraction, hit = min((((lower[i] if step[i] < 0 else upper[i]) - u[i]) / step[i], i) for i in blocked)
        u = [x + fraction * s for x, s in zip(u, step)]
        u[hit] = lower[hit] if step[hit] < 0 else upper[hit]
        active[hit] = -1 if step[hit] < 0 else 1
    raise RuntimeError(f"WLS active-set allocation did not converge in {max_iterations} iterations")


def _least_squares(A: np.ndarray, b: np.ndarray) -> list[float]:
    """argmin ||A z - b|| by LAPACK's QR solver (``dgels``); numpy's SVD solver if dgels finds A
    exactly rank-deficient (a zero on R's diagonal)."""
    _, x, info = dgels(A, b)
    if info > 0:
        return np.linalg.lstsq(A, b, rcond=None)[0].tolist()
    return x[:A.shape[1]].tolist()


def _least_norm(columns: list, b) -> list[float]:
    """Minimum-norm least-squares solution of A z = b, A (3 x k) given by its columns."""
    try:
        if len(columns) >= 3:
            r0, r1, r2 = zip(*columns)
            g01, g02, g12 = dot(r0, r1), dot(r0, r2), dot(r1, r2)
            w0, w1, w2 = solve(((dot(r0, r0), g01, g02), (g01, dot(r1, r1), g12), (g02, g12, dot(r2, r2))), b)
            return [c0 * w0 + c1 * w1 + c2 * w2 for c0, c1, c2 in columns]      # A^T (A A^T)^-1 b
        return list(solve([[dot(c, d) for d in columns] for c in columns], [dot(c, b) for c in columns]))
    except np.linalg.LinAlgError:          # rank-deficient: fall back to the SVD
        return np.linalg.lstsq(np.array(columns).T, b, rcond=None)[0].tolist()


_BACKUP = {0: 4, 1: 4, 3: 5}                 # daisy chain: stabilator halves -> pitch, rudder -> yaw
_BACKUP_ROLL = {**_BACKUP, 2: 6}             # and aileron -> roll vector


def daisy_chain(B, v, bounds: Bounds, roll_vectoring: bool) -> np.ndarray:
    """The paper's daisy chain (section 4.4) on the linearised problem B u = v.

    Minimum-norm solution over the free controls, which are at first the four surfaces with the
    nozzles at zero. The control that overruns its limit most (as a fraction of its range) is
    held there and, if it has one, its backup joins the free set: the pitch vector (both
    nozzles) for a stabilator half, the yaw vector for the rudder, the roll vector (differential
    nozzle pitch, if ``roll_vectoring``) for the aileron. Repeats until nothing overruns; least
    squares (in the row scaling of B and v) once too few are free. ``B`` as rows (3 x 7).
    """
    lo, hi = bounds.lower, bounds.upper
    b0, b1, b2, b3, left, right, yaw = zip(*B)         # columns
    # controls: four surfaces, pitch vector, yaw vector, roll vector (left = pitch - roll, right = pitch + roll)
    controls = [b0, b1, b2, b3, [x + y for x, y in zip(left, right)], yaw, [y - x for x, y in zip(left, right)]]
    lower = [*lo[:4], max(lo[4], lo[5]), lo[6], 0.0]
    upper = [*hi[:4], min(hi[4], hi[5]), hi[6], 0.0]
    backup = _BACKUP_ROLL if roll_vectoring else _BACKUP
    z = [0.0] * 7
    free = [True] * 4 + [False] * 3
    held = [False] * 7
    while any(free):
        rhs = list(v)
        for j in range(7):
            if not free[j] and z[j]:        # held controls (the nozzles start held at zero)
                rhs = [x - c * z[j] for x, c in zip(rhs, controls[j])]
        chosen = [j for j in range(7) if free[j]]
        for j, zj in zip(chosen, _least_norm([controls[j] for j in chosen], rhs)):
            z[j] = zj
        lower[6], upper[6] = max(lo[5] - z[4], z[4] - hi[4]), min(hi[5] - z[4], z[4] - lo[4])
        i, worst = 0, 0.0
        for j in chosen:
            overrun = max(lower[j] - z[j], z[j] - upper[j]) / (upper[j] - lower[j] + 1e-12)
            if overrun > worst:
                i, worst = j, overrun
        if worst <= 0.0:
            break
        z[i] = min(max(z[i], lower[i]), upper[i])
        free[i], held[i] = False, True
        if i in backup and not held[backup[i]]:
            free[backup[i]] = True
    z[6] = min(max(z[6], lo[5] - z[4], z[4] - hi[4]), hi[5] - z[4], z[4] - lo[4])  # if pitch moved later
    return np.array([z[0], z[1], z[2], z[3], z[4] - z[6], z[4] + z[6], z[5]])


# Without roll vectoring the nozzles are one variable: allocation variable j -> EFFECTORS rows
_GANG = np.zeros((len(EFFECTORS), len(EFFECTORS) - 1))
_GANG[:5, :5] = np.eye(5)
_GANG[5, 4] = _GANG[6, 5] = 1.0
_GANG_ROWS = [0, 1, 2, 3, 4, 6]


@dataclass(frozen=True)
class Allocation:
    """Result of one allocation: positions, the WLS active set, and the model's moment at them."""

    u: np.ndarray            # EFFECTORS order, rad
    active: np.ndarray       # WLS working set over the allocation variables (zeros for daisy-chain)
    moment_nm: tuple         # (l, m + m_T, n + n_T) at u by the model linearised where last solved


def allocate(model: OnboardModel, state: FlightState, moment_req_nm: np.ndarray, bounds: Bounds,
             method: str, roll_vectoring: bool, u_lin: np.ndarray, point_lin: ModelPoint,
             active: np.ndarray | None = None, weights: WLSWeights = WLSWeights(),
             refinements: int = 0) -> Allocation:
    """Effector positions within ``bounds`` that produce ``moment_req_nm`` (or the best the
    allocator can do), starting from the model evaluated at ``u_lin`` (``point_lin``).

    Moment errors are weighed as angular-acceleration errors (rows scaled by 1 / I_ii) by both
    allocators. ``refinements`` re-linearisations at the solution remove the nozzles'
    linearisation error (second order in the nozzle move; the controller uses none, its rate
    box keeps the move within 0.7 deg a step). The returned moment is the linearised model's,
    exact in the surfaces.
    """
    inertia = model.inertia_rows
    w_v = (1.0 / inertia[0][0], 1.0 / inertia[1][1], 1.0 / inertia[2][2])
    u, point = u_lin, point_lin
    for iteration in range(refinements + 1):
        if iteration:
            u_lin, point = u, evaluate(model, state, u)
        u_lin = floats(u_lin)
        effectiveness = point.effectiveness.tolist()
        moment = point.moment_nm.tolist()
        v = [m_req - m + dot(row, u_lin) for m_req, m, row in zip(moment_req_nm, moment, effectiveness)]
        if method == "wls":
            u, active = _wls(point.effectiveness, v, bounds, roll_vectoring, u_lin, active, w_v, weights)
        elif method == "daisy-chain":
            u = daisy_chain([[w * e for e in row] for w, row in zip(w_v, effectiveness)],
                            [w * x for w, x in zip(w_v, v)], bounds, roll_vectoring)
        else:
            raise ValueError(f"allocator {method!r}: expected one of {ALLOCATORS}")
    du = [a - b for a, b in zip(u.tolist(), u_lin)]
    return Allocation(u=u, active=np.zeros(0, dtype=int) if active is None else active,
                      moment_nm=tuple(m + dot(row, du) for m, row in zip(moment, effectiveness)))


def _wls(effectiveness: np.ndarray, v, bounds: Bounds, roll_vectoring: bool, u_lin: list, active,
         w_v, weights: WLSWeights) -> tuple[np.ndarray, np.ndarray]:
    """``wls_active_set`` over the allocation variables (without roll vectoring the nozzles are
    one variable, whose box is both nozzles' boxes); the solution in EFFECTORS order."""
    B, z_start, lower, upper = effectiveness, u_lin, bounds.lower, bounds.upper
    if not roll_vectoring:
        B = effectiveness @ _GANG
        z_start = [*u_lin[:4], 0.5 * (u_lin[4] + u_lin[5]), u_lin[6]]
        lower = [*lower[:4], max(lower[4], lower[5]), lower[6]]
        upper = [*upper[:4], min(upper[4], upper[5]), upper[6]]
    n = B.shape[1]
    z, active = wls_active_set(B, v, lower, upper, _variable_weights(weights, roll_vectoring), np.array(w_v),
                               weights.gamma, np.zeros(n), z_start, np.zeros(n, dtype=int) if active is None else active)
    return (z if roll_vectoring else _GANG @ z), active


@functools.lru_cache(maxsize=None)
def _variable_weights(weights: WLSWeights, roll_vectoring: bool) -> np.ndarray:
    """W_u over the allocation variables: a tied nozzle variable moves both nozzles (sqrt 2)."""
    w_u = weights.effector_weights()
    if not roll_vectoring:
        w_u = w_u[_GANG_ROWS]
        w_u[4] *= math.sqrt(2.0)
    return w_u
