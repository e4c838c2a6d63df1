"""Outer (slow) loop of the two-time-scale dynamic inversion: alpha, beta, mu -> body rates.

The alpha, beta, mu equations of eq. set 1 are affine in the body rates, y_dot = h(x) + c(x) omega
(eq. 18), once the forces are written as their value at the current rates plus the aerodynamic
rate derivatives (CL_q, CD_q, CY_p, CY_r). With a_w the specific force (aerodynamic, thrust and
gravity) in wind axes:

    alpha_dot = q - tan(beta) (p cos(alpha) + r sin(alpha)) + a_wz / (v cos(beta))
    beta_dot  = p sin(alpha) - r cos(alpha) + a_wy / v
    mu_dot    = (p cos(alpha) + r sin(alpha)) / cos(beta)
                - (tan(beta) + tan(gamma) sin(mu)) a_wz / v + tan(gamma) cos(mu) a_wy / v

which is eq. set 1 with a_wz = (-L + m g cos(gamma) cos(mu) - T_x sin(alpha) + T_z cos(alpha))/m,
a_wy = (Y + m g cos(gamma) sin(mu) - T_x cos(alpha) sin(beta) + T_y cos(beta)
- T_z sin(alpha) sin(beta))/m, derived from the body-axis equations. Two printed terms of the
paper differ and are not used: alpha_dot's tan(alpha) p (it is cos(alpha) p) and beta_dot's
sign of the T_z term; Y is the wind-axis side force, so it enters without cos(beta).
"""

from __future__ import annotations

from collections.abc import Sequence

import math

import numpy as np

from aircraft.units import G0_MPS2, wrap_rad
from controllers.onboard import ModelPoint
from controllers.compiled import jit
from controllers.smallmat import cramer
from controllers.types import FlightState



@jit("(f8, f8, f8, f8, f8, f8, f8, f8, f8, f8[:], f8[:, :], f8[:], f8[:, :])", inline=True)
def _wind_angle_terms(alpha_rad: float, beta_rad: float, gamma_rad: float, mu_rad: float, v_mps: float,
                      mass_kg: float, p_rps: float, q_rps: float, r_rps: float, force_wind_n, body_from_wind,
                      thrust_body_n, force_wind_rate):
    """h(x) (3,) and c(x) (3 x 3) as arrays: the arithmetic of ``wind_angle_dynamics`` (compiled)."""
    ca, sa = math.cos(alpha_rad), math.sin(alpha_rad)
    cb, tb = math.cos(beta_rad), math.tan(beta_rad)
    cg, tg = math.cos(gamma_rad), math.tan(gamma_rad)
    cm, sm = math.cos(mu_rad), math.sin(mu_rad)
    v, m = v_mps, mass_kg
    p, q, r = p_rps, q_rps, r_rps
    # force map, rows alpha, beta, mu; columns a_wy, a_wz (a_wx does not enter)
    alpha_z, beta_y = 1.0 / (v * cb), 1.0 / v
    mu_y, mu_z = tg * cm / v, -(tb + tg * sm) / v
    f_y, f_z = force_wind_n[1], force_wind_n[2]
    c01, c02, c11, c12, c21, c22 = (body_from_wind[0, 1], body_from_wind[0, 2], body_from_wind[1, 1],
                                    body_from_wind[1, 2], body_from_wind[2, 1], body_from_wind[2, 2])  # wind y, z
    t_x, t_y, t_z = thrust_body_n[0], thrust_body_n[1], thrust_body_n[2]
    y_p, y_q, y_r = force_wind_rate[1, 0] / m, force_wind_rate[1, 1] / m, force_wind_rate[1, 2] / m  # d a_wy / d omega
    z_p, z_q, z_r = force_wind_rate[2, 0] / m, force_wind_rate[2, 1] / m, force_wind_rate[2, 2] / m  # d a_wz / d omega
    # specific force (aerodynamic, thrust, gravity) at zero rates, wind y and z
    a_y = (f_y + (c01 * t_x + c11 * t_y + c21 * t_z)) / m + G0_MPS2 * (cg * sm) - (y_p * p + y_q * q + y_r * r)
    a_z = (f_z + (c02 * t_x + c12 * t_y + c22 * t_z)) / m + G0_MPS2 * (cg * cm) - (z_p * p + z_q * q + z_r * r)
    h, c = np.empty(3), np.empty((3, 3))       # filled element by element: no lists built in compiled code
    h[0], h[1], h[2] = alpha_z * a_z, beta_y * a_y, mu_y * a_y + mu_z * a_z
    c[0, 0], c[0, 1], c[0, 2] = -tb * ca + alpha_z * z_p, 1.0 + alpha_z * z_q, -tb * sa + alpha_z * z_r
    c[1, 0], c[1, 1], c[1, 2] = sa + beta_y * y_p, beta_y * y_q, -ca + beta_y * y_r
    c[2, 0], c[2, 1], c[2, 2] = (ca / cb + (mu_y * y_p + mu_z * z_p), mu_y * y_q + mu_z * z_q,
                                 sa / cb + (mu_y * y_r + mu_z * z_r))
    return h, c


def wind_angle_dynamics(state: FlightState, point: ModelPoint) -> tuple[np.ndarray, np.ndarray]:
    """h(x) (rad/s) and c(x) (3x3) with [alpha_dot, beta_dot, mu_dot] = h + c [p, q, r]."""
    return _wind_angle_terms(state.alpha_rad, state.beta_rad, state.gamma_rad, state.mu_rad, state.v_mps,
                             state.mass_kg, state.p_rps, state.q_rps, state.r_rps, point.force_wind_n,
                             point.body_from_wind, point.thrust_body_n, point.force_wind_rate)


def errors(state: FlightState, command_rad: Sequence[float]) -> tuple[float, float, float]:
    """(alpha_c - alpha, beta_c - beta, mu_c - mu) (rad), the mu error the short way round."""
    alpha_c, beta_c, mu_c = command_rad
    return alpha_c - state.alpha_rad, beta_c - state.beta_rad, wrap_rad(mu_c - state.mu_rad)


def commanded_rates(state: FlightState, point: ModelPoint, command_rad: Sequence[float], gains_per_s: Sequence[float],
                    max_rate_rps: Sequence[float] | None = None,
                    feedforward_rps: Sequence[float] | None = None,
                    integral_rps: Sequence[float] | None = None) -> tuple[float, float, float]:
    """(p_c, q_c, r_c) (rad/s) from eq. 27 (desired alpha, beta, mu dynamics) inverted by eq. 28.

    ``command_rad`` is (alpha_c, beta_c, mu_c); the mu error is taken the short way round. With
    ``max_rate_rps`` the desired (alpha_dot, beta_dot, mu_dot) are clipped to +-that (not in the
    paper: it keeps a large step from asking for rates the effectors cannot stop in time).
    ``feedforward_rps`` (the reference's own alpha_dot, beta_dot, mu_dot) is added after the clip:
    the desired dynamics become y_dot_d = y_dot_ref + k (y_c - y), which follows a moving
    reference without the lag k^-1 y_dot_ref of the proportional law. ``integral_rps`` (k_i times
    the integrated error, clamped; not in the paper) is added after the clip, beside the
    feed-forward: it estimates the rate error that a model whose forces or moments differ from the
    plant's leaves, which the actuator-derived clip would otherwise cap.
    """
    none = np.zeros(3)
    rates, ok = inverted_rates(
        state.alpha_rad, state.beta_rad, state.gamma_rad, state.mu_rad, state.v_mps, state.mass_kg, state.p_rps,
        state.q_rps, state.r_rps, point.force_wind_n, point.body_from_wind, point.thrust_body_n,
        point.force_wind_rate, np.array(errors(state, command_rad)), np.array(gains_per_s, dtype=float),
        np.full(3, np.inf) if max_rate_rps is None else np.array(max_rate_rps, dtype=float),
        none if feedforward_rps is None else np.array(feedforward_rps, dtype=float),
        none if integral_rps is None else np.array(integral_rps, dtype=float))
    if not ok:
        raise np.linalg.LinAlgError("commanded_rates: c(x) of eq. 28 is singular")
    return tuple(rates.tolist())


@jit("(f8, f8, f8, f8, f8, f8, f8, f8, f8, f8[:], f8[:, :], f8[:], f8[:, :], f8[:], f8[:], f8[:], f8[:], f8[:])",
     inline=True)
def inverted_rates(alpha_rad: float, beta_rad: float, gamma_rad: float, mu_rad: float, v_mps: float, mass_kg: float,
                   p_rps: float, q_rps: float, r_rps: float, force_wind_n, body_from_wind, thrust_body_n,
                   force_wind_rate, error_rad, gains_per_s, max_rate_rps, feedforward_rps, integral_rps):
    """``commanded_rates``' arithmetic (compiled): the desired rates k e clipped to +-``max_rate_rps``,
    plus the feedforward and the integral (zeros when there are none), inverted through eq. 28;
    (rates, False) if c(x) is singular."""
    h, c = _wind_angle_terms(alpha_rad, beta_rad, gamma_rad, mu_rad, v_mps, mass_kg, p_rps, q_rps, r_rps,
                             force_wind_n, body_from_wind, thrust_body_n, force_wind_rate)
    rhs = np.empty(3)         # the desired rates less h
    for i in range(3):
        d, limit = gains_per_s[i] * error_rad[i], max_rate_rps[i]
        rhs[i] = ((-limit if d < -limit else limit if d > limit else d) + feedforward_rps[i] + integral_rps[i]) - h[i]
    return cramer(c, rhs)
