"""Independent checks of a Herbst reference table (tests' support): n_z from the on-board model
(``controllers.onboard``: the XML tables interpolated linearly, as JSBSim does; exact ISA; the
engine table), not the optimiser's B-splines, and a solve_ivp re-simulation of the point mass from
the table's first row, driven by cubic splines through the table's alpha, mu and vector angles
(the paper's controls, section 3.2)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from aircraft.units import G0_MPS2
from controllers.onboard import OnboardModel, evaluate
from controllers.types import FlightState
from trajectory import atmosphere
from trajectory import feasibility as fz


def onboard_nz(table: pd.DataFrame, cfg, af) -> np.ndarray:
    """n_z = (L cos a + D sin a - T_z) / (m g) per row from the on-board model, the symmetric
    stabilator at its pitch trim (from the table's moment margins) when the formulation has trim
    forces, else at 0 (the paper's CL and CD0)."""
    onboard = OnboardModel.from_airframe(af)
    n_eng = af.engine.n_engines
    stab = np.radians(fz.moment_margins(table, af, cfg.limit_set)["stab_trim_deg"].to_numpy())
    out = np.empty(len(table))
    for i, row in enumerate(table.itertuples(index=False)):
        h, v, alpha = float(row.h_m), float(row.v_mps), math.radians(row.alpha_deg)
        rho = float(atmosphere.density_kgm3(h))
        mach = v / float(atmosphere.speed_of_sound_mps(h))
        thrust = float(af.engine.max_thrust_n(h, mach)) / n_eng
        state = FlightState(t_s=0.0, v_mps=v, alpha_rad=alpha, beta_rad=0.0, mu_rad=0.0,
                            gamma_rad=0.0, chi_rad=0.0, p_rps=0.0, q_rps=0.0, r_rps=0.0, x_m=0.0,
                            y_m=0.0, h_m=h, phi_rad=0.0, theta_rad=0.0, psi_rad=0.0,
                            qbar_pa=0.5 * rho * v * v, mach=mach, mass_kg=af.mass_kg,
                            thrust_n=(thrust,) * n_eng)
        s = stab[i] if cfg.stabilator_trim_forces else 0.0
        tvp, tvy = math.radians(row.tv_pitch_deg), math.radians(row.tv_yaw_deg)
        pt = evaluate(onboard, state, (s, s, 0.0, 0.0, tvp, tvp, tvy))
        drag, lift = -pt.force_wind_n[0], -pt.force_wind_n[2]
        out[i] = (lift * math.cos(alpha) + drag * math.sin(alpha) - pt.thrust_body_n[2]) \
            / (af.mass_kg * G0_MPS2)
    return out


def resimulated(table: pd.DataFrame, cfg, af) -> pd.DataFrame:
    """The table with v, gamma, chi, x, y, h replaced by solve_ivp (DOP853) of the point mass from
    the first row, driven by cubic splines through the table's alpha, mu and vector angles."""
    model = cfg.model(af)
    xs = ca.MX.sym("x", 10)
    f = ca.Function("f", [xs], [model.dynamics(xs, ca.DM.zeros(4))[:6]])
    t = table["time_s"].to_numpy()
    mu = np.unwrap(np.radians(table["mu_deg"].to_numpy()))
    controls = CubicSpline(t, np.column_stack([np.radians(table["alpha_deg"]), mu,
                                               np.radians(table["tv_pitch_deg"]),
                                               np.radians(table["tv_yaw_deg"])]))
    cols = ("v_mps", "gamma_deg", "chi_deg", "x_m", "y_m", "h_m")
    x0 = [table[c].iloc[0] * (math.pi / 180.0 if c.endswith("_deg") else 1.0) for c in cols]

    def rhs(time_s, y):
        a, m, p, w = controls(time_s)
        return np.asarray(f(np.r_[y, a, m, p, w])).ravel()

    sol = solve_ivp(rhs, (t[0], t[-1]), x0, method="DOP853", rtol=1e-8, atol=1e-8, t_eval=t)
    assert sol.success, sol.message
    out = table.copy()
    for c, y in zip(cols, sol.y):
        out[c] = np.degrees(y) if c.endswith("_deg") else y
    return out
