"""Bryson's minimum-time-to-climb (F-4), the correctness check of the collocation layer.

Set up exactly as ``shared/data/bryson/README.md``: flat Earth point mass in the vertical plane,
states (r_m, h_m, v_mps, gamma_rad, m_kg), control alpha_rad in [-8, 8] deg, full throttle from the
two-engine thrust table (lbf over altitude ft x Mach, shipped as ``data/bryson_max_thrust_lbf.csv``,
here a cubic B-spline through it), Isp 1600 s, US Standard Atmosphere 1976.

Published optimum t_f = 321.0 s (dymos); this set-up converges to 324.57 s (1.1 % above), and that
difference is real, not an error here. dymos's own model (dymos 1.15.1 with SLSQP, its ODE with the
same table, the same natural-cubic thrust interpolant — equal to this spline to 1e-8 lbf — and the
1976 atmosphere on geometric altitude) converges to 324.64-324.65 s (Radau 30x3, Gauss-Lobatto
60x3); its test mesh (GL 12x3) gives 325.78 s, which passes only its 2 % check. 321.0 s dates from
2018, when dymos's example used a two-layer approximate atmosphere (rho = p/(288 T), altitude as
geopotential): that atmosphere in this layer gives 321.12 s with this table (R = 288 alone -2.2 s,
geopotential alone -1.2 s), 322.15 s with dymos's earlier table. Meshes of 40-160 intervals, IPOPT
tolerances 1e-5-1e-10, other scalings and 15 initial guesses all give 324.57-324.58 s; a bilinear
thrust table changes it by -0.1 s.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from aircraft.errors import InputError
from aircraft.units import FT_M, G0_MPS2, LBF_N
from trajectory import collocation as col
from trajectory.atmosphere import SmoothAtmosphere
from trajectory.tables import Expr, linear_fit_error_2d, spline_2d

WING_AREA_M2 = 49.2386
ISP_S = 1600.0
STATES = ("r_m", "h_m", "v_mps", "gamma_rad", "m_kg")
CONTROLS = ("alpha_rad",)
PUBLISHED_TF_S = 321.0


@dataclass(frozen=True)
class ThrustTable:
    """Total maximum thrust (lbf) over altitude (ft, rows) and Mach (columns)."""

    alt_ft: np.ndarray
    mach: np.ndarray
    thrust_lbf: np.ndarray

    @classmethod
    def read(cls, path: str | Path) -> ThrustTable:
        path = Path(path)
        try:
            with path.open(encoding="utf-8") as fh:
                header = fh.readline().strip().split(",")
            mach = np.array([float(name.lstrip("M")) for name in header[1:]])
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, encoding="utf-8")
        except (UnicodeDecodeError, ValueError) as err:
            raise InputError(f"{path}: not a thrust table (altitude, then M<mach> columns): "
                             f"{str(err).splitlines()[0]}") from None
        if data.shape[1] != len(mach) + 1 or len(mach) < 2 or len(data) < 2:
            raise InputError(f"{path}: not a thrust table: expected at least 2 rows and 2 M<mach> columns, "
                             f"one value per column")
        return cls(alt_ft=data[:, 0], mach=mach, thrust_lbf=data[:, 1:])


def aero_coefficients(mach: Expr, alpha_rad: Expr) -> tuple[Expr, Expr]:
    """CL and CD of the F-4 model of the README (alpha in rad); works on CasADi symbols."""
    sub = mach < 1.15
    cla = ca.if_else(sub, 3.44 + 1.0 / ca.cosh((mach - 1.0) / 0.06) ** 2,
                     3.44 + 1.0 / np.cosh(0.15 / 0.06) ** 2 - 0.96 / 0.63 * (mach - 1.15))
    cd0 = ca.if_else(sub, 0.013 + 0.0144 * (1.0 + ca.tanh((mach - 0.98) / 0.06)),
                     0.013 + 0.0144 * (1.0 + np.tanh(0.17 / 0.06)) - 0.011 * (mach - 1.15))
    kappa = ca.if_else(sub, 0.54 + 0.15 * (1.0 + ca.tanh((mach - 0.9) / 0.06)),
                       0.54 + 0.15 * (1.0 + np.tanh(0.25 / 0.06)) + 0.14 * (mach - 1.15))
    return cla * alpha_rad, cd0 + kappa * cla * alpha_rad**2


def make_dynamics(table: ThrustTable, atmosphere: SmoothAtmosphere) -> tuple[col.Dynamics, ca.Function]:
    """xdot = f(x, u) of the README's equations (physical units)."""
    thrust = spline_2d("thrust_lbf", table.alt_ft, table.mach, table.thrust_lbf)

    def dynamics(x, u):
        h, v, gamma, m = x[1], x[2], x[3], x[4]
        alpha = u[0]
        mach = v / atmosphere.speed_of_sound(h)
        qbar = 0.5 * atmosphere.density(h) * v**2
        cl, cd = aero_coefficients(mach, alpha)
        lift, drag = qbar * WING_AREA_M2 * cl, qbar * WING_AREA_M2 * cd
        t = thrust(ca.vertcat(h / FT_M, mach)) * LBF_N
        return ca.vertcat(
            v * ca.cos(gamma),
            v * ca.sin(gamma),
            (t * ca.cos(alpha) - drag) / m - G0_MPS2 * ca.sin(gamma),
            (t * ca.sin(alpha) + lift) / (m * v) - G0_MPS2 * ca.cos(gamma) / v,
            -t / (G0_MPS2 * ISP_S),
        )

    return dynamics, thrust


def problem(table: ThrustTable, n_intervals: int = 40) -> tuple[col.Problem, dict]:
    """The minimum-time-to-climb problem; also returns the fit errors of its smooth interpolants."""
    atmosphere = SmoothAtmosphere(h_min_m=-2000.0, h_max_m=24000.0)
    dynamics, thrust = make_dynamics(table, atmosphere)
    x0 = np.array([0.0, 100.0, 135.964, 0.0, 19030.468])
    xf = np.array([111e3, 20000.0, 295.1, 0.0, 16800.0])   # guess only (M = 1 at 20 km)
    guess = col.PhaseGuess(duration_s=350.0, tau=np.array([0.0, 1.0]), x=np.vstack([x0, xf]),
                           u=np.zeros((2, 1)))
    phase = col.Phase(
        name="climb", states=STATES, controls=CONTROLS, dynamics=dynamics,
        n_intervals=n_intervals, guess=guess,
        state_scale=[1e5, 1e4, 300.0, 1.0, 2e4], control_scale=[0.1],
        duration_bounds_s=(50.0, 1000.0),
        state_lb=[0.0, 100.0, 10.0, -1.5, 1e3], state_ub=[1e6, 20000.0, 1e3, 1.5, 2e5],
        control_lb=[np.radians(-8.0)], control_ub=[np.radians(8.0)],
        path=lambda x, u: x[2] / atmosphere.speed_of_sound(x[1]), path_lb=[0.1], path_ub=[1.8],
    )

    def boundary(ends):
        e = ends[0]
        return [
            (e.x0 - ca.DM(x0), 0.0, 0.0),
            (e.xf[1] / 1e4, 2.0, 2.0),
            (e.xf[2] / atmosphere.speed_of_sound(e.xf[1]), 1.0, 1.0),
            (e.xf[3], 0.0, 0.0),
        ]

    prob = col.Problem(phases=[phase], objective=lambda ends: ends[0].duration / 100.0,
                       boundary=boundary)
    fit = {"thrust_lbf_max_abs": linear_fit_error_2d(thrust, table.alt_ft, table.mach,
                                                     table.thrust_lbf),
           **atmosphere.fit_error()}
    return prob, fit


def default_table_path() -> Path:
    """The README's thrust table, shipped with the package (a copy of shared/data/bryson's)."""
    return Path(__file__).resolve().parent / "data" / "bryson_max_thrust_lbf.csv"
