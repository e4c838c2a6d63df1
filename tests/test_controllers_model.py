"""On-board model, inner loop and outer loop as pure functions (no JSBSim): each matrix of the
inversion against a finite-difference linearisation of an independent evaluation."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.linalg import expm

from aircraft.model import load_airframe
from controllers import inner, outer
from controllers.onboard import OnboardModel, evaluate, positions
from test_controllers_support import G_MPS2, SmallAirframe, dcm_body_from_ned, make_state, wind_angles


@pytest.fixture
def model():
    return OnboardModel.from_airframe(SmallAirframe())


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def test_coefficients_come_from_one_vectorised_lookup(model):
    calls = []
    original = model.aero.coefficients
    model.aero.coefficients = lambda alpha_deg: calls.append(alpha_deg) or original(alpha_deg)
    evaluate(model, make_state(), positions(make_state()))
    assert len(calls) == 1


def test_the_compiled_table_look_up_interpolates_between_breakpoints_and_holds_at_the_ends():
    """``OnboardModel.coefficients`` on the HARV's tables (``table_coefficients``, compiled) against
    the aero model's vectorised interpolation: the rows themselves at the breakpoints (the last
    is the end of the last interval: to round-off), the same line between them (to round-off:
    the two write the interpolation differently), alpha held at the ends outside the range."""
    harv = OnboardModel.from_airframe(load_airframe())
    aero = harv.aero
    assert aero.kind == "table" and harv.table[0].shape[0] == len(aero.breakpoints_deg)
    for i, alpha in enumerate(aero.breakpoints_deg[:-1]):
        assert np.array_equal(harv.coefficients(float(alpha)), aero.values[i])
    lo, hi = aero.alpha_range_deg
    sweep = np.linspace(lo - 5.0, hi + 5.0, 397)
    looked_up = np.array([harv.coefficients(float(a)) for a in sweep])
    assert np.allclose(looked_up, aero.coefficients(sweep), rtol=1e-12, atol=1e-14)
    assert np.array_equal(looked_up[0], aero.values[0])
    assert np.array_equal(looked_up[-1], harv.coefficients(hi))
    assert np.allclose(looked_up[-1], aero.values[-1], rtol=1e-12, atol=1e-14)


def test_lift_and_yawing_coefficients_sum_every_tabulated_term(model):
    state = make_state(alpha_deg=33.0)
    u = positions(state)
    c = dict(zip(model.aero.names, model.aero.coefficients(33.0)))
    deg = math.degrees
    q_hat, r_hat, p_hat = (deg(state.q_rps * model.chord_m / (2 * state.v_mps)),
                           deg(state.r_rps * model.span_m / (2 * state.v_mps)),
                           deg(state.p_rps * model.span_m / (2 * state.v_mps)))
    cl = c["CL"] + c["CL_q"] * q_hat + c["CL_dsl"] * deg(u[0]) + c["CL_dsr"] * deg(u[1])
    cn = (c["Cn_beta"] * deg(state.beta_rad) + c["Cn_p"] * p_hat + c["Cn_r"] * r_hat
          + c["Cn_dsl"] * deg(u[0]) + c["Cn_dsr"] * deg(u[1]) + c["Cn_da"] * deg(u[2]) + c["Cn_dr"] * deg(u[3]))
    point = evaluate(model, state, u)
    np.testing.assert_allclose(point.coefficients[[0, 5]], [cl, cn], rtol=1e-12)
    assert point.lift_n == pytest.approx(state.qbar_pa * model.wing_area_m2 * cl, rel=1e-12)


def test_moment_transfer_to_cg_adds_r_cross_body_force():
    airframe = SmallAirframe()
    state = make_state()
    u = positions(state)
    at_ref = evaluate(OnboardModel.from_airframe(replace(airframe, aero_ref_from_cg_m=np.zeros(3))), state, u)
    at_cg = evaluate(OnboardModel.from_airframe(airframe), state, u)
    force_body = at_ref.body_from_wind @ at_ref.force_wind_n
    np.testing.assert_allclose(at_cg.moment_nm - at_ref.moment_nm,
                               np.cross(airframe.aero_ref_from_cg_m, force_body), rtol=1e-10)


def test_effectiveness_equals_finite_difference_of_moments(model):
    state = make_state()
    u = positions(state)
    point = evaluate(model, state, u)
    step = 1e-6
    for j in range(u.size):
        du = np.zeros(u.size)
        du[j] = step
        fd = (evaluate(model, state, u + du).moment_nm - evaluate(model, state, u - du).moment_nm) / (2 * step)
        # central difference of smooth trig terms: truncation ~ step^2, rounding ~ 1e-16 M / step
        np.testing.assert_allclose(point.effectiveness[:, j], fd, rtol=1e-6, atol=1e-4)


def test_thrust_vector_moments_follow_nozzle_geometry(model):
    state = make_state(positions_deg=[0.0] * 7)
    u = np.zeros(7)
    b = evaluate(model, state, u).effectiveness
    thrust = state.thrust_n[0] + state.thrust_n[1]
    arm_x = -model.nozzles_from_cg_m[0, 0]           # nozzles aft of the CG
    assert b[1, 4] + b[1, 5] == pytest.approx(thrust * arm_x, rel=1e-12)      # +pitch: nose up
    assert b[2, 6] == pytest.approx(-thrust * arm_x, rel=1e-12)               # +yaw: nose LEFT


def _body_rates_of_wind_angles(model, state, step_s=1e-5):
    """alpha, beta, mu rates by integrating the rigid-body equations forward and back by a step.

    Independent of controllers.outer: body-axis velocity and attitude are propagated from the
    model's forces, and the angles re-derived from them."""
    point = evaluate(model, state, positions(state))
    a, b = state.alpha_rad, state.beta_rad
    v_body = state.v_mps * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
    c_bn = dcm_body_from_ned(state.phi_rad, state.theta_rad, state.psi_rad)
    omega = np.array([state.p_rps, state.q_rps, state.r_rps])
    force_body = point.body_from_wind @ point.force_wind_n + point.thrust_body_n
    accel = force_body / state.mass_kg + c_bn @ np.array([0.0, 0.0, G_MPS2]) - np.cross(omega, v_body)
    ends = []
    for sign in (1.0, -1.0):
        c_bn_t = expm(-_skew(omega) * sign * step_s) @ c_bn
        alpha, beta, _, _, mu = wind_angles(c_bn_t, v_body + accel * sign * step_s)
        ends.append(np.array([alpha, beta, mu]))
    return (ends[0] - ends[1]) / (2 * step_s)


def test_wind_angle_equations_match_rigid_body_motion(model):
    state = make_state(alpha_deg=35.0, beta_deg=3.0, phi_deg=50.0, theta_deg=20.0)
    h, c = outer.wind_angle_dynamics(state, evaluate(model, state, positions(state)))
    omega = np.array([state.p_rps, state.q_rps, state.r_rps])
    np.testing.assert_allclose(h + c @ omega, _body_rates_of_wind_angles(model, state), rtol=1e-6, atol=1e-8)


def test_outer_inversion_matrix_equals_finite_difference_linearisation(model):
    state = make_state(alpha_deg=55.0, beta_deg=-2.0, phi_deg=-30.0)
    _, c = outer.wind_angle_dynamics(state, evaluate(model, state, positions(state)))
    step = 1e-4
    for j, name in enumerate(("p_rps", "q_rps", "r_rps")):
        plus = state._replace(**{name: getattr(state, name) + step})
        minus = state._replace(**{name: getattr(state, name) - step})
        fd = (_body_rates_of_wind_angles(model, plus) - _body_rates_of_wind_angles(model, minus)) / (2 * step)
        np.testing.assert_allclose(c[:, j], fd, rtol=1e-5, atol=1e-7)


def test_commanded_rates_give_the_desired_wind_angle_rates(model):
    state = make_state(alpha_deg=30.0)
    point = evaluate(model, state, positions(state))
    gains = np.array([7.0, 7.0, 7.0])
    command = np.array([math.radians(60.0), 0.0, state.mu_rad + math.radians(90.0)])
    rates = outer.commanded_rates(state, point, command, gains)
    at_command = state._replace(p_rps=rates[0], q_rps=rates[1], r_rps=rates[2])
    desired = gains * (command - np.array([state.alpha_rad, state.beta_rad, state.mu_rad]))
    np.testing.assert_allclose(_body_rates_of_wind_angles(model, at_command), desired, rtol=1e-6)


def test_mu_error_goes_the_short_way_round(model):
    state = make_state(alpha_deg=30.0)
    point = evaluate(model, state, positions(state))
    gains = np.array([7.0, 7.0, 7.0])
    near = np.array([state.alpha_rad, 0.0, state.mu_rad - math.radians(10.0)])
    wrapped = near + np.array([0.0, 0.0, 2 * math.pi])
    np.testing.assert_allclose(outer.commanded_rates(state, point, wrapped, gains),
                               outer.commanded_rates(state, point, near, gains), rtol=1e-9)


def test_inner_h_and_c_match_eq_21_and_22():
    af = SmallAirframe()
    ix, iy, iz, ixz = af.ixx_kgm2, af.iyy_kgm2, af.izz_kgm2, af.ixz_kgm2
    p, q, r = 0.4, -0.2, 0.3
    h, c = inner.rate_dynamics(af.inertia_kgm2, np.array([p, q, r]))
    den = ix * iz - ixz**2
    h_paper = [(ixz * (ix - iy + iz) * p * q + (iz * (iy - iz) - ixz**2) * q * r) / den,
               ((iz - ix) * p * r + ixz * (r**2 - p**2)) / iy,
               ((ix * (ix - iy) + ixz**2) * p * q - ixz * (ix - iy + iz) * q * r) / den]
    c_paper = [[iz / den, 0, ixz / den], [0, 1 / iy, 0], [ixz / den, 0, ix / den]]
    np.testing.assert_allclose(h, h_paper, rtol=1e-12)
    np.testing.assert_allclose(c, c_paper, rtol=1e-12)


def test_inner_matrix_equals_finite_difference_of_rate_dynamics():
    inertia = SmallAirframe().inertia_kgm2
    omega = np.array([0.4, -0.2, 0.3])

    def omega_dot(moment):
        return np.linalg.solve(inertia, moment - np.cross(omega, inertia @ omega))

    _, c = inner.rate_dynamics(inertia, omega)
    step = 10.0
    fd = np.column_stack([(omega_dot(step * e) - omega_dot(-step * e)) / (2 * step) for e in np.eye(3)])
    np.testing.assert_allclose(c, fd, rtol=1e-9)


def test_required_moments_produce_the_desired_rate_dynamics():
    inertia = SmallAirframe().inertia_kgm2
    omega, omega_cmd, gains = np.array([0.4, -0.2, 0.3]), np.array([0.1, 0.5, -0.2]), np.array([30.0, 30.0, 30.0])
    moment = inner.required_moments(inertia, omega, omega_cmd, gains)
    h, c = inner.rate_dynamics(inertia, omega)
    np.testing.assert_allclose(h + c @ moment, gains * (omega_cmd - omega), rtol=1e-12)
