"""Control allocation (no JSBSim): WLS against an independent solver, the daisy chain's order of
activation, roll vectoring's sign, and the required acceleration reproduced when nothing saturates."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from aircraft.model import load_airframe
from controllers import inner
from controllers.allocation import (RowLimit, WLSWeights, allocate, daisy_chain, equivalent_aileron_limit,
                                    position_bounds, rate_bounds, rate_limits, wls_active_set)
from controllers.onboard import OnboardModel, evaluate, positions
from test_controllers_support import HARV_EFFECTORS, SmallAirframe, make_state, paper_rate_dynamics

ZERO_POSITIONS = [0.0] * 7


@pytest.fixture(scope="module")
def harv():
    return load_airframe()


@pytest.fixture
def small():
    return SmallAirframe()


def _setup(airframe, **state_kw):
    model = OnboardModel.from_airframe(airframe)
    state = make_state(**state_kw)
    u0 = positions(state)
    return model, state, u0, evaluate(model, state, u0)


@pytest.mark.parametrize("case", range(40))
def test_wls_equals_bounded_least_squares_oracle_and_respects_bounds(harv, case):
    rng = np.random.default_rng(case)
    model, state, u0, point = _setup(harv, v_mps=rng.uniform(40, 200), alpha_deg=rng.uniform(0, 70),
                                     beta_deg=rng.uniform(-3, 3))
    B = point.effectiveness
    bounds = position_bounds(harv.limit_sets[("paper", "aircraft", "paper-free-aileron")[case % 3]], HARV_EFFECTORS)
    if case % 2:
        bounds = rate_bounds(bounds, rate_limits(harv.limit_sets["paper"], HARV_EFFECTORS), u0, 1.0 / 30.0)
    # demands from well inside the attainable set to far outside it
    v = B @ rng.uniform(bounds.lower, bounds.upper) * rng.uniform(0.2, 3.0)
    w_u, w_v, gamma = rng.uniform(0.5, 5.0, 7), 1.0 / np.diag(harv.inertia_kgm2), 1e6
    u_pref = np.zeros(7)
    warm = rng.integers(-1, 2, 7)
    u, active = wls_active_set(B, v, bounds.lower, bounds.upper, w_u, w_v, gamma, u_pref, u0, warm)
    A = np.vstack([math.sqrt(gamma) * w_v[:, None] * B, np.diag(w_u)])
    b = np.concatenate([math.sqrt(gamma) * w_v * v, w_u * u_pref])
    oracle = lsq_linear(A, b, bounds=(bounds.lower, bounds.upper), method="bvls", tol=1e-15).x
    np.testing.assert_allclose(u, oracle, rtol=0, atol=1e-8)
    assert np.all(u >= bounds.lower) and np.all(u <= bounds.upper)
    assert np.array_equal(active != 0, bounds.at_bound(u) & (active != 0))


def test_wls_warm_start_from_the_optimal_set_returns_at_once(harv):
    model, state, u0, point = _setup(harv, v_mps=60.0, alpha_deg=50.0)
    bounds = position_bounds(harv.limit_sets["paper"], HARV_EFFECTORS)
    args = (point.effectiveness, point.effectiveness @ bounds.upper * 2, bounds.lower, bounds.upper,
            np.ones(7), 1.0 / np.diag(harv.inertia_kgm2), 1e6, np.zeros(7))
    u, active = wls_active_set(*args, u0, np.zeros(7, dtype=int))
    assert np.any(active != 0)                          # the demand saturates something
    again, active_again = wls_active_set(*args, u, active, max_iterations=1)
    np.testing.assert_allclose(again, u, atol=1e-12)
    assert np.array_equal(active_again, active)


def test_wls_solves_a_rank_deficient_problem(harv):
    """Nozzles without thrust and without weight: their columns of the LS matrix vanish (the QR
    solver refuses, the SVD takes over) and the surfaces still solve the problem."""
    model, state, u0, point = _setup(harv, v_mps=110.0, alpha_deg=25.0)
    B = point.effectiveness.copy()
    B[:, 4:] = 0.0
    bounds = position_bounds(harv.limit_sets["paper"], HARV_EFFECTORS)
    v = B[:, :4] @ np.radians([-4.0, -2.0, 3.0, 5.0])
    w_u, w_v, gamma = np.array([1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]), 1.0 / np.diag(harv.inertia_kgm2), 1e6
    u, _ = wls_active_set(B, v, bounds.lower, bounds.upper, w_u, w_v, gamma, np.zeros(7), u0, np.zeros(7, dtype=int))
    A = np.vstack([math.sqrt(gamma) * w_v[:, None] * B[:, :4], np.diag(w_u[:4])])
    b = np.concatenate([math.sqrt(gamma) * w_v * v, np.zeros(4)])
    oracle = lsq_linear(A, b, bounds=(bounds.lower[:4], bounds.upper[:4]), method="bvls", tol=1e-15).x
    np.testing.assert_allclose(u[:4], oracle, rtol=0, atol=1e-8)
    assert np.all(u >= bounds.lower) and np.all(u <= bounds.upper)


def test_daisy_chain_uses_surfaces_only_when_they_suffice(small):
    model, state, u0, point = _setup(small, positions_deg=ZERO_POSITIONS)
    bounds = position_bounds(small.limit_sets["paper"], HARV_EFFECTORS)
    v = point.effectiveness[:, :4] @ np.radians([-5.0, -3.0, 4.0, 6.0])
    u = daisy_chain(point.effectiveness, v, bounds, roll_vectoring=True)
    assert np.all(u[4:] == 0.0)
    np.testing.assert_allclose(point.effectiveness @ u, v, rtol=1e-10)


def test_daisy_chain_pitch_vector_only_after_a_stabilator_saturates(small):
    model, state, u0, point = _setup(small, positions_deg=ZERO_POSITIONS)
    bounds = position_bounds(small.limit_sets["paper"], HARV_EFFECTORS)
    B = point.effectiveness
    for fraction, stab_saturated in ((0.5, False), (1.3, True)):
        v = np.array([0.0, fraction * B[1, :2].sum() * bounds.lower[0], 0.0])   # full-down stab = nose up
        u = daisy_chain(B, v, bounds, roll_vectoring=False)
        assert bool(bounds.at_bound(u)[:2].any()) == stab_saturated
        assert (u[4] != 0.0) == stab_saturated and u[4] == u[5]
        assert u[6] == 0.0 and not bounds.at_bound(u)[3]
    assert u[4] > 0.0                              # nose-up: thrust along +z
    np.testing.assert_allclose(B @ u, v, rtol=1e-9, atol=1e-6)


def test_daisy_chain_yaw_vector_only_after_the_rudder_saturates(small):
    model, state, u0, point = _setup(small, positions_deg=ZERO_POSITIONS)
    bounds = position_bounds(small.limit_sets["paper"], HARV_EFFECTORS)
    B = point.effectiveness
    for fraction, rudder_saturated in ((0.5, False), (1.5, True)):
        v = np.array([0.0, 0.0, fraction * B[2, 3] * bounds.upper[3]])           # nose-left
        u = daisy_chain(B, v, bounds, roll_vectoring=False)
        assert bool(bounds.at_bound(u)[3]) == rudder_saturated
        assert (u[6] != 0.0) == rudder_saturated
        assert u[4] == u[5] == 0.0
    assert u[6] > 0.0                              # nose-left: thrust along +y
    np.testing.assert_allclose(B @ u, v, rtol=1e-9, atol=1e-6)


def test_roll_vectoring_moment_has_the_geometric_sign(small):
    model, state, u0, point = _setup(small, positions_deg=ZERO_POSITIONS)
    B = point.effectiveness
    roll_column = B[:, 5] - B[:, 4]            # +tv_roll: right nozzle +z, left nozzle -z
    y_right, y_left = model.nozzles_from_cg_m[1, 1], model.nozzles_from_cg_m[0, 1]
    expected_l = state.thrust_n[1] * y_right - state.thrust_n[0] * y_left   # l = y F_z per nozzle
    assert expected_l > 0.0
    assert roll_column[0] == pytest.approx(expected_l, rel=1e-12)


def test_daisy_chain_rolls_with_the_nozzles_once_the_aileron_saturates(small):
    model, state, u0, point = _setup(small, v_mps=70.0, alpha_deg=45.0, positions_deg=ZERO_POSITIONS)
    bounds = position_bounds(small.limit_sets["paper"], HARV_EFFECTORS)
    B = point.effectiveness
    v = np.array([5.0 * B[0, :4] @ np.array(bounds.upper[:4]), 0.0, 0.0])
    without = daisy_chain(B, v, bounds, roll_vectoring=False)
    with_roll = daisy_chain(B, v, bounds, roll_vectoring=True)
    assert bounds.at_bound(with_roll)[2]
    assert with_roll[5] - with_roll[4] > 0.0           # tv_roll > 0 rolls right
    assert (B @ with_roll)[0] > (B @ without)[0] > 0.0
    assert np.all(with_roll >= bounds.lower) and np.all(with_roll <= bounds.upper)


@pytest.mark.parametrize("method", ["daisy-chain", "wls"])
@pytest.mark.parametrize("roll_vectoring", [False, True])
def test_desired_acceleration_is_reproduced_when_nothing_saturates(harv, method, roll_vectoring):
    model, state, u0, point, moment = _trimmed(harv)
    omega = np.array([state.p_rps, state.q_rps, state.r_rps])
    omega_cmd, gains = omega + np.radians([0.5, 0.3, -0.1]), np.array([30.0, 30.0, 30.0])
    bounds = position_bounds(harv.limit_sets["paper"], HARV_EFFECTORS)
    result = allocate(model, state, moment, bounds, method, roll_vectoring, u0, point, refinements=2)
    assert not bounds.at_bound(result.u).any()
    achieved = paper_rate_dynamics(harv, omega, evaluate(model, state, result.u).moment_nm)
    # daisy chain solves exactly; WLS trades 1 rad of deflection for 1e-3 rad/s^2 (gamma = 1e6)
    tolerance = 1e-9 if method == "daisy-chain" else 1e-4
    np.testing.assert_allclose(achieved, gains * (omega_cmd - omega), rtol=0, atol=tolerance)


def _trimmed(harv, v_mps=110.0, alpha_deg=25.0, rates_dps=(0.5, 0.3, -0.1)):
    """Model, state and a moment demand the surfaces alone can meet."""
    model, state, u0, point = _setup(harv, v_mps=v_mps, alpha_deg=alpha_deg)
    omega = np.array([state.p_rps, state.q_rps, state.r_rps])
    moment = inner.required_moments(harv.inertia_kgm2, omega, omega + np.radians(rates_dps),
                                    np.array([30.0, 30.0, 30.0]))
    return model, state, u0, point, moment


def test_wls_allocation_stays_inside_the_rate_box(harv):
    model, state, u0, point, moment = _trimmed(harv)
    limits = harv.limit_sets["paper"]
    bounds = position_bounds(limits, HARV_EFFECTORS)
    solution = allocate(model, state, moment, bounds, "wls", True, u0, point).u
    start = np.clip(solution + np.radians([-2.0, 2.0, -2.0, 2.0, 1.0, -1.0, 1.0]), bounds.lower, bounds.upper)
    box = rate_bounds(bounds, rate_limits(limits, HARV_EFFECTORS), start, 1.0 / 120.0)
    result = allocate(model, state, moment, box, "wls", True, start, evaluate(model, state, start))
    assert np.all(result.u >= box.lower) and np.all(result.u <= box.upper)
    assert np.all(np.abs(result.u - start) <= np.array([40, 40, 100, 82, 80, 80, 80]) * math.pi / 180 / 120 + 1e-15)
    assert np.linalg.norm(result.u - solution) < np.linalg.norm(start - solution)   # moved toward it


def test_wls_weights_prefer_surfaces_to_vectoring(harv):
    model, state, u0, point, moment = _trimmed(harv)
    bounds = position_bounds(harv.limit_sets["paper"], HARV_EFFECTORS)
    default = allocate(model, state, moment, bounds, "wls", True, u0, point).u
    swapped = allocate(model, state, moment, bounds, "wls", True, u0, point,
                       weights=WLSWeights(surface=5.0, nozzle=1.0)).u
    assert np.abs(default[4:]).max() < 0.2 * np.abs(swapped[4:]).max()


def _equivalent_aileron(model, state, point, limits) -> RowLimit:
    return equivalent_aileron_limit(point.surface_derivatives[3, :3].tolist(), limits.aileron.min_rad,
                                    limits.aileron.max_rad)


@pytest.mark.parametrize("alpha_deg", [5.0, 30.0, 60.0])
def test_total_equivalent_aileron_is_the_surfaces_rolling_moment_over_cl_da(harv, alpha_deg):
    """Section 4.1's definition, checked on the aero table itself: Cl_da times the equivalent
    aileron is the rolling-moment coefficient the two stabilator halves and the aileron make."""
    model, state, u0, point = _setup(harv, alpha_deg=alpha_deg)
    limit = _equivalent_aileron(model, state, point, harv.limit_sets["paper"])
    c = harv.aero.coefficients(alpha_deg)
    cl = {name: c[harv.aero.index[name]] for name in ("Cl_dsl", "Cl_dsr", "Cl_da")}
    u_deg = np.array([-8.0, 4.0, 10.0, 3.0, 2.0, -1.0, 5.0])
    surfaces_cl = cl["Cl_dsl"] * u_deg[0] + cl["Cl_dsr"] * u_deg[1] + cl["Cl_da"] * u_deg[2]
    assert math.degrees(limit.value(np.radians(u_deg))) == pytest.approx(surfaces_cl / cl["Cl_da"], rel=1e-12)
    assert (limit.lower, limit.upper) == (math.radians(-24.0), math.radians(24.0))      # eq. 26
    assert limit.value(np.radians([5.0, -5.0, 0, 0, 0, 0, 0])) > math.radians(5.0)      # da alone counts


def _row_wls_oracle(A, b, lower, upper, row, row_lower, row_upper):
    """The convex QP min ||A u - b|| over the box and the row limit by enumeration: every choice of
    bounds and row held at a limit or not, each an equality-constrained least squares (KKT
    system); the best feasible one is the optimum."""
    n, best, best_cost = len(lower), None, math.inf
    for choice in itertools.product((0, -1, 1), repeat=n):
        fixed = np.array([lower[i] if c < 0 else upper[i] if c > 0 else 0.0 for i, c in enumerate(choice)])
        free = [i for i, c in enumerate(choice) if c == 0]
        A_free, rhs = A[:, free], b - A @ fixed
        for target in (None, row_lower, row_upper):
            if target is None:
                x = np.linalg.lstsq(A_free, rhs, rcond=None)[0] if free else np.zeros(0)
            else:
                r = row[free]
                if not free or not r.any():
                    continue
                kkt = np.block([[A_free.T @ A_free, r[:, None]], [r[None, :], np.zeros((1, 1))]])
                x = np.linalg.solve(kkt, np.concatenate([A_free.T @ rhs, [target - row @ fixed]]))[:-1]
            u = fixed.copy()
            u[free] = x
            if np.all(u >= lower - 1e-12) and np.all(u <= upper + 1e-12) and \
                    row_lower - 1e-12 <= row @ u <= row_upper + 1e-12:
                cost = float(np.sum((A @ u - b) ** 2))
                if cost < best_cost:
                    best, best_cost = u, cost
    return best


def test_wls_with_the_equivalent_aileron_limit_equals_the_enumerated_optimum(harv):
    binding = 0
    for case in range(12):
        rng = np.random.default_rng(100 + case)
        model, state, u0, point = _setup(harv, v_mps=rng.uniform(40, 150), alpha_deg=rng.uniform(10, 65))
        limits = harv.limit_sets["paper"]
        bounds = position_bounds(limits, HARV_EFFECTORS)
        if case % 2:
            bounds = rate_bounds(bounds, rate_limits(limits, HARV_EFFECTORS), u0, 1.0 / 10.0)
        limit = _equivalent_aileron(model, state, point, limits).within(bounds)
        B = point.effectiveness
        # roll demands up to what the surfaces make at full differential deflection
        v = B @ rng.uniform(bounds.lower, bounds.upper) * rng.uniform(0.5, 2.0)
        v[0] += rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 2.0) * abs(B[0, :3]) @ np.radians([20.0, 20.0, 24.0])
        w_u, w_v, gamma = rng.uniform(0.5, 5.0, 7), 1.0 / np.diag(harv.inertia_kgm2), 1e6
        warm = rng.integers(-1, 2, 8)
        u, active = wls_active_set(B, v, bounds.lower, bounds.upper, w_u, w_v, gamma, np.zeros(7), u0, warm,
                                   limit=limit)
        A = np.vstack([math.sqrt(gamma) * w_v[:, None] * B, np.diag(w_u)])
        b = np.concatenate([math.sqrt(gamma) * w_v * v, np.zeros(7)])
        oracle = _row_wls_oracle(A, b, np.array(bounds.lower), np.array(bounds.upper), np.array(limit.row),
                                 limit.lower, limit.upper)
        np.testing.assert_allclose(u, oracle, rtol=0, atol=1e-8)
        assert np.all(u >= bounds.lower) and np.all(u <= bounds.upper)
        assert limit.lower - 1e-12 <= limit.value(u) <= limit.upper + 1e-12
        binding += bool(active[7])
    assert binding >= 4             # the row limit is what shapes several of these solutions


@pytest.mark.parametrize("roll_vectoring", [False, True])
def test_daisy_chain_holds_the_total_equivalent_aileron_at_its_limit(harv, roll_vectoring):
    model, state, u0, point = _setup(harv, v_mps=70.0, alpha_deg=40.0, positions_deg=ZERO_POSITIONS)
    limits = harv.limit_sets["paper"]
    bounds = position_bounds(limits, HARV_EFFECTORS)
    limit = _equivalent_aileron(model, state, point, limits)
    B = point.effectiveness * (1.0 / np.diag(harv.inertia_kgm2))[:, None]
    # a roll the surfaces alone can make only past the limit, with some pitch and yaw
    v = B[:, :4] @ np.radians([-1.0, -9.0, 20.0, 4.0])
    free = daisy_chain(B, v, bounds, roll_vectoring)
    assert limit.value(free) > limit.upper                 # the surface-only chain passes it
    held = daisy_chain(B, v, bounds, roll_vectoring, limit)
    assert limit.value(held) == pytest.approx(limit.upper, abs=1e-12)
    assert np.all(held >= bounds.lower) and np.all(held <= bounds.upper)
    if roll_vectoring:
        assert held[5] - held[4] > 0.0                     # the roll vector makes up the rest
        np.testing.assert_allclose(B @ held, v, rtol=1e-9, atol=1e-9)
    else:
        # four equations (three moments and the held row) in the four surfaces, of which the row
        # takes the surfaces' roll: the rudder's own roll is all that is left, so least squares
        assert held[4] == held[5] and (B @ held)[0] < v[0]    # the roll deficit the paper reports


@pytest.mark.parametrize("alpha_deg", [86.0, 88.0, 90.0])
def test_wls_where_the_aileron_has_no_roll_authority_is_the_optimum(harv, alpha_deg):
    """The tables hold Cl_da at -7e-23 from 86 deg up: the limit then holds the stabilators'
    roll at zero and leaves the aileron out of the row; warm and cold starts agree with the
    enumerated optimum."""
    model, state, u0, point = _setup(harv, v_mps=60.0, alpha_deg=alpha_deg)
    limits = harv.limit_sets["paper"]
    surface_roll = point.surface_derivatives[3, :3].tolist()
    limit = _equivalent_aileron(model, state, point, limits)
    assert limit.row[2] == 0.0 and (limit.lower, limit.upper) == (0.0, 0.0)
    bounds = rate_bounds(position_bounds(limits, HARV_EFFECTORS), rate_limits(limits, HARV_EFFECTORS), u0, 1.0 / 10.0)
    B = point.effectiveness
    v = B @ np.radians([-6.0, 4.0, 10.0, 8.0, 3.0, -2.0, 4.0])
    w_u, w_v, gamma = np.ones(7), 1.0 / np.diag(harv.inertia_kgm2), 1e6
    A = np.vstack([math.sqrt(gamma) * w_v[:, None] * B, np.diag(w_u)])
    b = np.concatenate([math.sqrt(gamma) * w_v * v, np.zeros(7)])
    narrowed = limit.within(bounds)
    oracle = _row_wls_oracle(A, b, np.array(bounds.lower), np.array(bounds.upper), np.array(narrowed.row),
                             narrowed.lower, narrowed.upper)
    for warm in (np.zeros(8, dtype=int), np.array([1, -1, 1, 0, 1, 0, -1, 1])):
        u, _ = wls_active_set(B, v, bounds.lower, bounds.upper, w_u, w_v, gamma, np.zeros(7), u0, warm, limit=limit)
        np.testing.assert_allclose(u, oracle, rtol=0, atol=1e-8)
    assert abs(surface_roll[2]) < 1e-12
