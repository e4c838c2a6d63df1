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
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from aircraft.effectors import EffectorTable
from aircraft.model import Limits
from controllers import activeset
from controllers.onboard import EFFECTORS, ModelPoint, OnboardModel, evaluate
from controllers.compiled import jit
from controllers.smallmat import Vec, cramer, dot, floats
from controllers.types import FlightState


@dataclass(frozen=True)
class Bounds:
    """Box on the physical effector vector (rad), EFFECTORS order, as tuples of floats."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]

    def at_bound(self, u: Vec) -> np.ndarray:
        """True where ``u`` rests on its lower or upper bound."""
        return np.array([activeset.on_bound(x, lo, hi) for x, lo, hi in zip(u, self.lower, self.upper)])


def position_bounds(limits: Limits, effectors: EffectorTable) -> Bounds:
    """Position limits of a limit set (``af.limit_sets[name]``) as a box over the effectors."""
    return Bounds(tuple(float(limits[e.limit].min_rad) for e in effectors.effectors),
                  tuple(float(limits[e.limit].max_rad) for e in effectors.effectors))


def rate_limits(limits: Limits, effectors: EffectorTable) -> tuple[float, ...]:
    """Rate limits of a limit set per effector (rad/s), in effector order."""
    return tuple(float(limits[e.limit].rate_rps) for e in effectors.effectors)


def rate_bounds(position: Bounds, rates_rps: Vec, u_now: Vec, dt_s: float) -> Bounds:
    """Position box intersected with what the rate limits allow in ``dt_s`` from ``u_now``:
    u_now -+ rate dt, each clipped into the position box (``rate_box``, compiled)."""
    lower, upper = rate_box(np.array(position.lower, dtype=float), np.array(position.upper, dtype=float),
                            np.array(rates_rps, dtype=float), np.array(u_now, dtype=float), float(dt_s))
    return Bounds(tuple(lower.tolist()), tuple(upper.tolist()))


@jit("(f8[:], f8[:], f8[:], f8[:], f8)", inline=True)
def rate_box(lower, upper, rates_rps, u_now, dt_s: float):
    """``rate_bounds`` on arrays: (lower, upper)."""
    n = lower.shape[0]
    out_lower, out_upper = np.empty(n), np.empty(n)
    for i in range(n):
        lo, hi = lower[i], upper[i]
        down, up = u_now[i] - rates_rps[i] * dt_s, u_now[i] + rates_rps[i] * dt_s
        out_lower[i] = lo if down < lo else hi if down > hi else down
        out_upper[i] = lo if up < lo else hi if up > hi else up
    return out_lower, out_upper


@dataclass(frozen=True)
class RowLimit:
    """One linear limit ``lower <= row . u <= upper`` on the effector vector (EFFECTORS order)."""

    row: tuple[float, ...]
    lower: float
    upper: float

    def value(self, u: Vec) -> float:
        return dot(self.row, floats(u))

    def at_bound(self, u: Vec) -> bool:
        return activeset.on_bound(self.value(u), self.lower, self.upper)

    def within(self, bounds: Bounds) -> RowLimit:
        """This limit narrowed to what the box can reach; if the two do not overlap, pinned to the
        reachable value nearest to them (so the box and the limit together are never empty)."""
        lower, upper = activeset.row_limit_within(np.array(self.row, dtype=float), np.array(bounds.lower, dtype=float),
                                                  np.array(bounds.upper, dtype=float), self.lower, self.upper)
        return RowLimit(self.row, lower, upper)


def equivalent_aileron_limit(surface_roll_per_rad: Vec, lower_rad: float, upper_rad: float) -> RowLimit:
    """``lower_rad <= total equivalent aileron <= upper_rad`` as a RowLimit over EFFECTORS.

    The total equivalent aileron is the rolling moment of the stabilator halves and the aileron,
    ``Cl_dsl dsl + Cl_dsr dsr + Cl_da da``, divided by the aileron's own ``Cl_da`` (the paper's
    section 4.1: "calculated by adding the aerodynamic contribution of aileron to the aerodynamic
    contribution of da"); ``surface_roll_per_rad`` is dCl/d(stab_left, stab_right, aileron) per rad
    at the current alpha. It needs an aileron with roll authority (``rolls``; the HARV's
    tables: alpha -14 to 80 deg); without it there is nothing to be equivalent to, and the limit
    holds the stabilators' rolling moment at zero (the aileron, which makes none, is free of it).
    The arithmetic is ``equivalent_aileron`` (compiled).
    """
    cl_dsl, cl_dsr, cl_da = map(float, surface_roll_per_rad)
    _, row, lower, upper = equivalent_aileron(cl_dsl, cl_dsr, cl_da, float(lower_rad), float(upper_rad))
    return RowLimit(tuple(row.tolist()), lower, upper)


@jit("(f8, f8, f8)")
def rolls(cl_dsl: float, cl_dsr: float, cl_da: float) -> bool:
    """Cl_da positive and above 1e-6 of the stabilators' (the HARV's tables store -7e-23 from
    86 deg up; just above a zero crossing the equivalent angle grows as 1 / Cl_da)."""
    return cl_da > 1e-6 * max(abs(cl_dsl), abs(cl_dsr), 1e-300)


@jit("(f8, f8, f8, f8, f8)", inline=True)
def equivalent_aileron(cl_dsl: float, cl_dsr: float, cl_da: float, lower_rad: float, upper_rad: float):
    """``equivalent_aileron_limit`` on floats: (whether the aileron rolls, the row (7,), lower, upper)."""
    row = np.zeros(7)
    if rolls(cl_dsl, cl_dsr, cl_da):
        row[0], row[1], row[2] = cl_dsl / cl_da, cl_dsr / cl_da, 1.0
        return True, row, lower_rad, upper_rad
    row[0], row[1] = cl_dsl, cl_dsr
    return False, row, 0.0, 0.0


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


def wls_active_set(B: np.ndarray, v: Vec, lower: Vec, upper: Vec, w_u: np.ndarray, w_v: np.ndarray, gamma: float,
                   u_pref: np.ndarray, u_start: Vec, active_start: Vec, max_iterations: int = 100,
                   limit: RowLimit | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Box-constrained WLS allocation by the active-set method (Härkegård 2002, ``wls_alloc``).

    Minimises ||W_u (u - u_pref)||^2 + gamma ||W_v (B u - v)||^2 over lower <= u <= upper and,
    with ``limit``, ``limit.lower <= limit.row . u <= limit.upper`` (narrowed to what the box can
    reach, ``RowLimit.within``). ``active_start`` (-1 lower, +1 upper, 0 free; one more entry for
    the limit) is the working set to start from, e.g. the previous step's; returns the solution
    and its active set. With the limit in the working set the step stays on it: one free
    variable is eliminated through the row. The iteration is ``controllers.activeset.
    wls_active_set`` (compiled).
    """
    n = B.shape[1]
    has_row = limit is not None
    active = np.zeros(n + 1, dtype=np.int64)
    start = np.asarray(active_start, dtype=np.int64)[:n + has_row]
    active[:start.shape[0]] = start
    row = np.array(limit.row[:n], dtype=float) if has_row else np.zeros(n)
    u, active, converged = activeset.wls_active_set(
        np.ascontiguousarray(B, dtype=float), np.asarray(v, dtype=float), np.asarray(lower, dtype=float),
        np.asarray(upper, dtype=float), np.asarray(w_u, dtype=float), np.asarray(w_v, dtype=float), float(gamma),
        np.asarray(u_pref, dtype=float), np.asarray(u_start, dtype=float), active, has_row, row,
        limit.lower if has_row else 0.0, limit.upper if has_row else 0.0, max_iterations)
    if not converged:
        raise RuntimeError(f"WLS active-set allocation did not converge in {max_iterations} iterations")
    return u, active[:n + has_row]


@jit
def _least_norm(A, b):
    """Minimum-norm least-squares solution of A z = b, A (3 x k): A^T (A A^T)^-1 b from three
    columns on, the normal equations below; numpy's SVD solver where those are singular."""
    m, k = A.shape
    if k >= m:
        gram = np.zeros((m, m))
        for i in range(m):
            for j in range(m):
                gram[i, j] = activeset.dot(A[i], A[j])
        w, ok = cramer(gram, b)
        if ok:
            z = np.zeros(k)
            for c in range(k):
                for i in range(m):
                    z[c] += A[i, c] * w[i]
            return z
    else:
        gram, rhs = np.zeros((k, k)), np.zeros(k)
        for c in range(k):
            for d in range(k):
                gram[c, d] = activeset.dot(A[:, c], A[:, d])
            rhs[c] = activeset.dot(A[:, c], b)
        z, ok = cramer(gram, rhs)
        if ok:
            return z
    return np.linalg.lstsq(np.ascontiguousarray(A), b, rcond=-1.0)[0]      # rank-deficient


@jit
def _least_norm_on_row(A, b, row, value: float):
    """``_least_norm`` restricted to ``row . z = value``: z = z0 + N y with z0 the row's own
    minimum-norm solution and N an orthonormal basis of its null space (the columns but the
    first of the Householder reflection that takes ``row`` onto the first axis), y the
    minimum-norm least-squares solution of A N y = b - A z0 (so z is the minimum-norm one where
    A z = b can be met on the row)."""
    m, k = A.shape
    norm2 = activeset.dot(row, row)
    z = row * (value / norm2)
    if k == 1:
        return z
    w = row.copy()
    w[0] += math.copysign(math.sqrt(norm2), row[0])
    scale = 2.0 / activeset.dot(w, w)
    null = np.zeros((k, k - 1))            # columns 1.. of I - scale w w^T
    for i in range(k):
        for c in range(1, k):
            null[i, c - 1] = (1.0 if i == c else 0.0) - scale * w[i] * w[c]
    reduced, rhs = np.zeros((m, k - 1)), b.copy()
    for i in range(m):
        for c in range(k - 1):
            for j in range(k):
                reduced[i, c] += A[i, j] * null[j, c]
        for j in range(k):
            rhs[i] -= A[i, j] * z[j]
    y = _least_norm(reduced, rhs)
    for i in range(k):
        for c in range(k - 1):
            z[i] += null[i, c] * y[c]
    return z


# daisy chain: the backup control of each (-1: none): stabilator halves -> pitch vector, rudder ->
# yaw vector and, with roll vectoring, aileron -> roll vector
_BACKUP = np.array([4, 4, -1, 5, -1, -1, -1])
_BACKUP_ROLL = np.array([4, 4, 6, 5, -1, -1, -1])


def daisy_chain(B: Sequence[Vec], v: Vec, bounds: Bounds, roll_vectoring: bool,
                limit: RowLimit | None = None) -> np.ndarray:
    """The paper's daisy chain (section 4.4) on the linearised problem B u = v.

    Minimum-norm solution over the free controls, which are at first the four surfaces with the
    nozzles at zero. The control that overruns its limit most (as a fraction of its range) is
    held there and, if it has one, its backup joins the free set: the pitch vector (both
    nozzles) for a stabilator half, the yaw vector for the rudder, the roll vector (differential
    nozzle pitch, if ``roll_vectoring``) for the aileron. ``limit`` (the total equivalent
    aileron) counts as one more control: when it overruns most it is held at its limit (the
    solution stays on the row from then on) and the roll vector is its backup too. Repeats until
    nothing overruns; least squares (in the row scaling of B and v) once too few are free.
    ``B`` as rows (3 x 7). The iteration is ``_daisy_chain`` (compiled).
    """
    has_row = limit is not None
    row = np.array(limit.row, dtype=float) if has_row else np.zeros(len(bounds.lower))
    return _daisy_chain(np.array(B, dtype=float), np.array(v, dtype=float), np.array(bounds.lower, dtype=float),
                        np.array(bounds.upper, dtype=float), roll_vectoring, has_row, row,
                        limit.lower if has_row else 0.0, limit.upper if has_row else 0.0)


@jit("(f8[:, :], f8[:], f8[:], f8[:], b1, b1, f8[:], f8, f8)")
def _daisy_chain(B, v, lo, hi, roll_vectoring: bool, has_row: bool, effector_row, limit_lower: float,
                 limit_upper: float):
    """``daisy_chain`` on arrays: the effector box ``lo``..``hi`` and, with ``has_row``, the row
    limit over the effectors."""
    if has_row:
        limit_lower, limit_upper = activeset.row_limit_within(effector_row, lo, hi, limit_lower, limit_upper)
    # controls: four surfaces, pitch vector, yaw vector, roll vector (left = pitch - roll, right = pitch + roll)
    controls = np.empty((3, 7))
    for i in range(3):
        for j in range(4):
            controls[i, j] = B[i, j]
        controls[i, 4], controls[i, 5], controls[i, 6] = B[i, 4] + B[i, 5], B[i, 6], B[i, 5] - B[i, 4]
    lower = np.array([lo[0], lo[1], lo[2], lo[3], max(lo[4], lo[5]), lo[6], 0.0])
    upper = np.array([hi[0], hi[1], hi[2], hi[3], min(hi[4], hi[5]), hi[6], 0.0])
    row = np.zeros(7)                       # the row over the controls: surfaces only
    if has_row:
        row[:4] = effector_row[:4]
    backup = _BACKUP_ROLL if roll_vectoring else _BACKUP
    z = np.zeros(7)
    free = np.array([True, True, True, True, False, False, False])
    held = np.zeros(7, dtype=np.bool_)
    on_row, on_row_value = False, 0.0        # whether the row is held, and at which value
    while free.any():
        rhs = v.copy()
        for j in range(7):
            if not free[j] and z[j] != 0.0:     # held controls (the nozzles start held at zero)
                for i in range(3):
                    rhs[i] -= controls[i, j] * z[j]
        chosen = np.flatnonzero(free)
        columns = np.empty((3, chosen.shape[0]))
        row_chosen = np.empty(chosen.shape[0])
        for c in range(chosen.shape[0]):
            columns[:, c] = controls[:, chosen[c]]
            row_chosen[c] = row[chosen[c]]
        if on_row and (row_chosen != 0.0).any():
            held_part = 0.0
            for j in range(7):
                if not free[j]:
                    held_part += row[j] * z[j]
            solution = _least_norm_on_row(columns, rhs, row_chosen, on_row_value - held_part)
        else:
            solution = _least_norm(columns, rhs)
        for c in range(chosen.shape[0]):
            z[chosen[c]] = solution[c]
        lower[6], upper[6] = max(lo[5] - z[4], z[4] - hi[4]), min(hi[5] - z[4], z[4] - lo[4])
        i, worst = 0, 0.0
        for j in chosen:
            overrun = max(lower[j] - z[j], z[j] - upper[j]) / (upper[j] - lower[j] + 1e-12)
            if overrun > worst:
                i, worst = j, overrun
        if has_row and not on_row:
            value = activeset.dot(row, z)
            overrun = max(limit_lower - value, value - limit_upper) / (limit_upper - limit_lower + 1e-12)
            if overrun > worst:
                on_row, on_row_value = True, limit_lower if value < limit_lower else limit_upper
                if roll_vectoring and not held[6]:
                    free[6] = True
                continue
        if worst <= 0.0:
            break
        z[i] = min(max(z[i], lower[i]), upper[i])
        free[i], held[i] = False, True
        if backup[i] >= 0 and not held[backup[i]]:
            free[backup[i]] = True
    z[6] = min(max(z[6], lo[5] - z[4], z[4] - hi[4]), hi[5] - z[4], z[4] - lo[4])  # if pitch moved later
    if has_row:       # the last of the row's surfaces held at its box may have left the row
        value = activeset.dot(row, z)
        z, _ = activeset.onto_row(z, row, min(max(value, limit_lower), limit_upper), lower, upper, held)
    return np.array([z[0], z[1], z[2], z[3], z[4] - z[6], z[4] + z[6], z[5]])


# Without roll vectoring the nozzles are one variable: allocation variable j -> EFFECTORS rows
_GANG_ROWS = [0, 1, 2, 3, 4, 6]
DAISY_CHAIN, WLS = 0, 1           # the allocators' codes in ``linearised_allocation``
MAX_WLS_ITERATIONS = 100


@dataclass(frozen=True)
class Allocation:
    """Result of one allocation: positions, the WLS active set, and the model's moment at them."""

    u: np.ndarray            # EFFECTORS order, rad
    active: np.ndarray       # WLS working set over the allocation variables (zeros for daisy-chain)
    moment_nm: tuple         # (l, m + m_T, n + n_T) at u by the model linearised where last solved


def allocate(model: OnboardModel, state: FlightState, moment_req_nm: np.ndarray, bounds: Bounds,
             method: str, roll_vectoring: bool, u_lin: np.ndarray, point_lin: ModelPoint,
             active: np.ndarray | None = None, weights: WLSWeights = WLSWeights(),
             refinements: int = 0, limit: RowLimit | None = None) -> Allocation:
    """Effector positions within ``bounds`` (and ``limit``) that produce ``moment_req_nm`` (or
    the best the allocator can do), starting from the model evaluated at ``u_lin`` (``point_lin``).

    Moment errors are weighed as angular-acceleration errors (rows scaled by 1 / I_ii) by both
    allocators. ``refinements`` re-linearisations at the solution remove the nozzles'
    linearisation error (second order in the nozzle move; the controller uses none, its rate
    box keeps the move within 0.7 deg a step). The returned moment is the linearised model's,
    exact in the surfaces. Each linearisation is ``linearised_allocation`` (compiled).
    """
    if method not in ALLOCATORS:
        raise ValueError(f"allocator {method!r}: expected one of {tuple(ALLOCATORS)}")
    code = ALLOCATORS[method].code
    n = len(EFFECTORS) if roll_vectoring else len(EFFECTORS) - 1
    has_row = limit is not None
    working = np.zeros(n + 1, dtype=np.int64)
    if active is not None:
        start = np.asarray(active, dtype=np.int64)[:n + has_row]
        working[:start.shape[0]] = start
    row = np.array(limit.row, dtype=float) if has_row else np.zeros(len(EFFECTORS))
    lower, upper = np.array(bounds.lower, dtype=float), np.array(bounds.upper, dtype=float)
    w_v = wls_row_weights(model.inertia_kgm2)
    u, point = np.asarray(u_lin, dtype=float), point_lin
    for iteration in range(refinements + 1):
        if iteration:
            u_lin, point = u, evaluate(model, state, u)
        u, working, moment, converged = linearised_allocation(
            code, point.effectiveness, point.moment_nm, np.asarray(moment_req_nm, dtype=float),
            np.asarray(u_lin, dtype=float), lower, upper, w_v, roll_vectoring, working, has_row, row,
            limit.lower if has_row else 0.0, limit.upper if has_row else 0.0, variable_weights(weights, roll_vectoring),
            weights.gamma)
        if not converged:
            raise RuntimeError(f"WLS active-set allocation did not converge in {MAX_WLS_ITERATIONS} iterations")
    if code == DAISY_CHAIN:
        working = np.zeros(0, dtype=int) if active is None else active
    else:
        working = working[:n + has_row]
    return Allocation(u=u, active=working, moment_nm=tuple(moment.tolist()))


@jit("(f8[:, :],)")
def wls_row_weights(inertia_kgm2):
    """W_v = (1 / Ixx, 1 / Iyy, 1 / Izz): moment errors weighed as angular-acceleration errors."""
    return np.array([1.0 / inertia_kgm2[0, 0], 1.0 / inertia_kgm2[1, 1], 1.0 / inertia_kgm2[2, 2]])


@jit
def _wls(effectiveness, v, lower, upper, roll_vectoring: bool, u_lin, active, w_v, w_u, gamma: float,
         has_row: bool, row, limit_lower: float, limit_upper: float):
    """``activeset.wls_active_set`` over the allocation variables (without roll vectoring the
    nozzles are one variable, whose box is both nozzles' boxes); the solution in EFFECTORS order."""
    if roll_vectoring:
        return activeset.wls_active_set(effectiveness, v, lower, upper, w_u, w_v, gamma, np.zeros(u_lin.shape[0]),
                                        u_lin, active, has_row, row, limit_lower, limit_upper, MAX_WLS_ITERATIONS)
    m = effectiveness.shape[0]
    B = np.empty((m, 6))
    for i in range(m):
        for j in range(5):
            B[i, j] = effectiveness[i, j]
        B[i, 4] += effectiveness[i, 5]
        B[i, 5] = effectiveness[i, 6]
    z_start = np.array([u_lin[0], u_lin[1], u_lin[2], u_lin[3], 0.5 * (u_lin[4] + u_lin[5]), u_lin[6]])
    lo = np.array([lower[0], lower[1], lower[2], lower[3], max(lower[4], lower[5]), lower[6]])
    hi = np.array([upper[0], upper[1], upper[2], upper[3], min(upper[4], upper[5]), upper[6]])
    tied_row = np.array([row[0], row[1], row[2], row[3], row[4] + row[5], row[6]])
    z, active, converged = activeset.wls_active_set(B, v, lo, hi, w_u, w_v, gamma, np.zeros(6), z_start, active,
                                                    has_row, tied_row, limit_lower, limit_upper, MAX_WLS_ITERATIONS)
    return np.array([z[0], z[1], z[2], z[3], z[4], z[4], z[5]]), active, converged


@jit("(i8, f8[:, :], f8[:], f8[:], f8[:], f8[:], f8[:], f8[:], b1, i8[:], b1, f8[:], f8, f8, f8[:], f8)")
def linearised_allocation(code: int, effectiveness, moment_nm, moment_req_nm, u_lin, lower, upper, w_v,
                          roll_vectoring: bool, active, has_row: bool, row, limit_lower: float, limit_upper: float,
                          w_u, gamma: float):
    """One allocation of ``allocate`` on arrays: ``B u = v`` with B the ``effectiveness`` at
    ``u_lin`` and v = M_req - M(u_lin) + B u_lin, solved by the allocator ``code`` (DAISY_CHAIN
    on the rows scaled by ``w_v``; WLS over the allocation variables, warm-started from the
    working set ``active``, n + 1 entries) within ``lower``..``upper`` and, with ``has_row``, the
    row limit. Returns (u, working set, the linearised moment at u, converged)."""
    m, n_eff = effectiveness.shape
    v = np.empty(m)
    for i in range(m):
        v[i] = moment_req_nm[i] - moment_nm[i] + activeset.dot(effectiveness[i], u_lin)
    converged = True
    if code == DAISY_CHAIN:
        scaled, scaled_v = np.empty((m, n_eff)), np.empty(m)
        for i in range(m):
            for j in range(n_eff):
                scaled[i, j] = w_v[i] * effectiveness[i, j]
            scaled_v[i] = w_v[i] * v[i]
        u = _daisy_chain(scaled, scaled_v, lower, upper, roll_vectoring, has_row, row, limit_lower, limit_upper)
    else:
        u, active, converged = _wls(effectiveness, v, lower, upper, roll_vectoring, u_lin, active, w_v, w_u, gamma,
                                    has_row, row, limit_lower, limit_upper)
    achieved = np.empty(m)
    for i in range(m):
        change = 0.0          # effectiveness[i] . (u - u_lin), in index order
        for j in range(n_eff):
            change += effectiveness[i, j] * (u[j] - u_lin[j])
        achieved[i] = moment_nm[i] + change
    return u, active, achieved, converged


@dataclass(frozen=True)
class Allocator:
    """A registered allocator: ``code``, its branch in ``linearised_allocation``; ``rate_box``:
    the controller narrows its position box to what the rate limits allow in one period (an
    allocator that warm-starts and moves from the previous command; the daisy chain re-solves from
    the box alone)."""

    code: int
    rate_box: bool


# The allocators a controller can name, in one place.
ALLOCATORS: dict[str, Allocator] = {
    "daisy-chain": Allocator(DAISY_CHAIN, rate_box=False),
    "wls": Allocator(WLS, rate_box=True),
}


@functools.cache
def variable_weights(weights: WLSWeights, roll_vectoring: bool) -> np.ndarray:
    """W_u over the allocation variables: a tied nozzle variable moves both nozzles (sqrt 2)."""
    w_u = weights.effector_weights()
    if not roll_vectoring:
        w_u = w_u[_GANG_ROWS]
        w_u[4] *= math.sqrt(2.0)
    return w_u
