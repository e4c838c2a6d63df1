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
from controllers.smallmat import solve
from controllers.types import FlightState



def _wind_angle_terms(state: FlightState, point: ModelPoint):
    """h(x) (3,) and c(x) (3 rows of 3) as tuples of floats: the arithmetic of ``wind_angle_dynamics``."""
    ca, sa = math.cos(state.alpha_rad), math.sin(state.alpha_rad)
    cb, tb = math.cos(state.beta_rad), math.tan(state.beta_rad)
    cg, tg = math.cos(state.gamma_rad), math.tan(state.gamma_rad)
    cm, sm = math.cos(state.mu_rad), math.sin(state.mu_rad)
    v, m = state.v_mps, state.mass_kg
    p, q, r = state.p_rps, state.q_rps, state.r_rps
    # force map, rows alpha, beta, mu; columns a_wy, a_wz (a_wx does not enter)
    alpha_z, beta_y = 1.0 / (v * cb), 1.0 / v
    mu_y, mu_z = tg * cm / v, -(tb + tg * sm) / v
    _, f_y, f_z = point.force_wind_n.tolist()
    (_, c01, c02), (_, c11, c12), (_, c21, c22) = point.body_from_wind.tolist()   # wind y, z axes
    t_x, t_y, t_z = point.thrust_body_n.tolist()
    _, (y_p, y_q, y_r), (z_p, z_q, z_r) = point.force_wind_rate.tolist()
    y_p, y_q, y_r = y_p / m, y_q / m, y_r / m                       # d a_wy / d omega
    z_p, z_q, z_r = z_p / m, z_q / m, z_r / m                       # d a_wz / d omega
    # specific force (aerodynamic, thrust, gravity) at zero rates, wind y and z
    a_y = (f_y + (c01 * t_x + c11 * t_y + c21 * t_z)) / m + G0_MPS2 * (cg * sm) - (y_p * p + y_q * q + y_r * r)
    a_z = (f_z + (c02 * t_x + c12 * t_y + c22 * t_z)) / m + G0_MPS2 * (cg * cm) - (z_p * p + z_q * q + z_r * r)
    h = (alpha_z * a_z, beta_y * a_y, mu_y * a_y + mu_z * a_z)
    c = ((-tb * ca + alpha_z * z_p, 1.0 + alpha_z * z_q, -tb * sa + alpha_z * z_r),
         (sa + beta_y * y_p, beta_y * y_q, -ca + beta_y * y_r),
         (ca / cb + (mu_y * y_p + mu_z * z_p), mu_y * y_q + mu_z * z_q, sa / cb + (mu_y * y_r + mu_z * z_r)))
    return h, c


def wind_angle_dynamics(state: FlightState, point: ModelPoint) -> tuple[np.ndarray, np.ndarray]:
    """h(x) (rad/s) and c(x) (3x3) with [alpha_dot, beta_dot, mu_dot] = h + c [p, q, r]."""
    h, c = _wind_angle_terms(state, point)
    return np.array(h), np.array(c)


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
    the integrated error, not in the paper) is added before the clip: it takes out the steady error
    that a model whose forces or moments differ from the plant's leaves.
    """
    desired = errors(state, command_rad)
    desired = [k * e for k, e in zip(gains_per_s, desired)]
    if max_rate_rps is not None:
        desired = [-limit if d < -limit else limit if d > limit else d for d, limit in zip(desired, max_rate_rps)]
    if feedforward_rps is not None:
        desired = [d + f for d, f in zip(desired, feedforward_rps)]
    if integral_rps is not None:
        desired = [d + i for d, i in zip(desired, integral_rps)]
    (h0, h1, h2), c = _wind_angle_terms(state, point)
    return solve(c, (desired[0] - h0, desired[1] - h1, desired[2] - h2))
