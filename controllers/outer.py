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

import math

import numpy as np

from controllers.onboard import ModelPoint
from controllers.smallmat import dot, solve
from controllers.types import FlightState

G_MPS2 = 9.80665


def _wind_angle_terms(state: FlightState, point: ModelPoint):
    """h(x) (3,) and c(x) (3 rows of 3) as tuples of floats: the arithmetic of ``wind_angle_dynamics``."""
    ca, sa = math.cos(state.alpha_rad), math.sin(state.alpha_rad)
    cb, tb = math.cos(state.beta_rad), math.tan(state.beta_rad)
    cg, tg = math.cos(state.gamma_rad), math.tan(state.gamma_rad)
    cm, sm = math.cos(state.mu_rad), math.sin(state.mu_rad)
    v, m = state.v_mps, state.mass_kg
    kinematic = ((-tb * ca, 1.0, -tb * sa),
                 (sa, 0.0, -ca),
                 (ca / cb, 0.0, sa / cb))
    # rows: alpha, beta, mu; columns: a_wy, a_wz (a_wx does not enter)
    force_map = ((0.0, 1.0 / (v * cb)),
                 (1.0 / v, 0.0),
                 (tg * cm / v, -(tb + tg * sm) / v))
    _, fy, fz = point.force_wind_n.tolist()
    _, c_y, c_z = zip(*point.body_from_wind.tolist())          # wind y, z axes in body axes
    thrust = point.thrust_body_n.tolist()
    _, rate_y, rate_z = point.force_wind_rate.tolist()
    rate_part = ([d / m for d in rate_y], [d / m for d in rate_z])     # d a_w(y,z) / d omega
    omega = (state.p_rps, state.q_rps, state.r_rps)
    accel = ((fy + dot(c_y, thrust)) / m + G_MPS2 * (cg * sm) - dot(rate_part[0], omega),
             (fz + dot(c_z, thrust)) / m + G_MPS2 * (cg * cm) - dot(rate_part[1], omega))
    h = tuple(dot(row, accel) for row in force_map)
    c = tuple(tuple(k + row[0] * dy + row[1] * dz for k, dy, dz in zip(kin_row, *rate_part))
              for kin_row, row in zip(kinematic, force_map))
    return h, c


def wind_angle_dynamics(state: FlightState, point: ModelPoint) -> tuple[np.ndarray, np.ndarray]:
    """h(x) (rad/s) and c(x) (3x3) with [alpha_dot, beta_dot, mu_dot] = h + c [p, q, r]."""
    h, c = _wind_angle_terms(state, point)
    return np.array(h), np.array(c)


def wrap_angle_rad(angle: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def commanded_rates(state: FlightState, point: ModelPoint, command_rad, gains_per_s,
                    max_rate_rps=None) -> tuple[float, float, float]:
    """(p_c, q_c, r_c) (rad/s) from eq. 27 (desired alpha, beta, mu dynamics) inverted by eq. 28.

    ``command_rad`` is (alpha_c, beta_c, mu_c); the mu error is taken the short way round. With
    ``max_rate_rps`` the desired (alpha_dot, beta_dot, mu_dot) are clipped to +-that (not in the
    paper: it keeps a large step from asking for rates the effectors cannot stop in time).
    """
    alpha_c, beta_c, mu_c = command_rad
    error = (alpha_c - state.alpha_rad, beta_c - state.beta_rad, wrap_angle_rad(mu_c - state.mu_rad))
    desired = [k * e for k, e in zip(gains_per_s, error)]
    if max_rate_rps is not None:
        desired = [min(max(d, -limit), limit) for d, limit in zip(desired, max_rate_rps)]
    h, c = _wind_angle_terms(state, point)
    return solve(c, [d - hi for d, hi in zip(desired, h)])
