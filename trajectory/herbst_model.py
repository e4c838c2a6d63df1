"""Point-mass model of the Herbst manoeuvre (paper eq. set 1 with beta = 0, thrust eq. 2).

Frames. Flat Earth, local level axes x north, y east, z down (h = -z up). The velocity (wind)
frame W is reached from local level by the heading chi (about z), the flight-path angle gamma
(about the new y) and the wind-axis bank mu (about x_W, along the velocity). With beta = 0 the
body frame B is W pitched up by alpha about y_W.

Derivation of the wind-axis equations. Let K be the frame after the chi and gamma rotations only:
x_K = e_v = (cos g cos c, cos g sin c, -sin g), y_K = (-sin c, cos c, 0),
z_K = (sin g cos c, sin g sin c, cos g). Differentiating V = v e_v with d e_v/d gamma = -z_K and
d e_v/d chi = cos(gamma) y_K gives the inertial acceleration

    dV/dt = v' x_K + v cos(gamma) chi' y_K - v gamma' z_K.

Gravity in K is m g (-sin gamma, 0, cos gamma). A force with wind components (F_x, F_y, F_z) has
K components (F_x, F_y cos mu - F_z sin mu, F_y sin mu + F_z cos mu) (W is K rolled by mu).
Body to wind with beta = 0: F_x = F_xb cos a + F_zb sin a, F_y = F_yb, F_z = -F_xb sin a +
F_zb cos a. The forces are lift L along -z_W, drag D along -x_W and the thrust T with body
components (eq. 2)

    T_x = T cos(d_pv) cos(d_yv),  T_y = T cos(d_pv) sin(d_yv),  T_z = T sin(d_pv)

(positive d_pv puts thrust along +z body, nose up; see controllers.types). Newton's law in K then
gives, with the side force Y = 0 at beta = 0 and fixed surfaces (assumptions 2-3):

    m v'              = -D + T_x cos a + T_z sin a - m g sin(gamma)
    m v cos(gamma) c' = (L + T_x sin a - T_z cos a) sin mu + T_y cos mu
    m v gamma'        = (L + T_x sin a - T_z cos a) cos mu - T_y sin mu - m g cos(gamma)
    x' = v cos(gamma) cos(chi),  y' = v cos(gamma) sin(chi),  h' = v sin(gamma)

These are eq. set 1 at beta = 0 once its v' typo (the second T_x is T_z) is corrected.

Model data, all from ``aircraft.model.load_airframe``: CL and CD0 (the drag at zero control)
versus alpha, as cubic B-splines through the XML table breakpoints (``fit_error`` against the
linear interpolation JSBSim uses); maximum-afterburner thrust of both engines from the engine
table at (h, Mach), assumption 4; mass; ISA (US 1976) atmosphere. State and control vectors of
the optimiser (``STATES``, ``CONTROLS``) carry alpha, mu and the vector angles as states whose
rates are the controls, so the rate limits of eq. 4 and the alpha/mu rate bounds are plain bounds.

Checks on a trajectory: the load factor of eq. 5, the body rates that the trajectory implies
(p, q, r from alpha', mu', gamma', chi'), and the quasi-static pitch-moment balance: with the
trajectory's pitch vector, the symmetric stabilator needed for zero pitching moment about the CG
must lie within its limits (moment from Cm, Cm_dsl + Cm_dsr about the aero reference point,
transferred to the CG with r x F, plus the thrust of both nozzles r_n x T).

Stabilator trim forces (``stabilator_trim_forces``, off by default: the paper keeps the surfaces
fixed, assumption 3, and its point mass has no control forces). On, the symmetric stabilator
that trims the pitching moment, delta_e(x) in degrees, adds its lift and drag to the point-mass
forces,

    L = q S (CL + (CL_dsl + CL_dsr) delta_e),   D = q S (CD0 + (CD_dsl + CD_dsr) delta_e),

the tables JSBSim's LIFT and DRAG axes sum (``aero/harv_tables.xml``). The same forces enter the
moment transfer r x F, so the moment stays linear in the stabilator and delta_e is its root,
exact: M(delta_e) = 0 with M(d) = M(0) + d (M(1 deg) - M(0)). The deflection is unbounded here;
the problem keeps it within the stabilator limits by the pitch-trim constraint.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from aircraft.units import FT_M, G0_MPS2, LBF_N
from trajectory.atmosphere import SmoothAtmosphere
from trajectory.tables import Expr, linear_fit_error_2d, spline_1d, spline_2d

if TYPE_CHECKING:
    from aircraft.model import Airframe

STATES = ("v_mps", "gamma_rad", "chi_rad", "x_m", "y_m", "h_m",
          "alpha_rad", "mu_rad", "tv_pitch_rad", "tv_yaw_rad")
CONTROLS = ("alpha_rate_rps", "mu_rate_rps", "tv_pitch_rate_rps", "tv_yaw_rate_rps")
IX = {name: i for i, name in enumerate(STATES)}


@dataclass(frozen=True)
class PointMassModel:
    """The aircraft as the Herbst optimiser sees it (SI units, radians)."""

    mass_kg: float
    wing_area_m2: float
    chord_m: float
    aero_ref_from_cg_m: np.ndarray
    nozzles_from_cg_m: tuple[np.ndarray, ...]
    stab_limits_rad: tuple[float, float]
    cl: ca.Function               # alpha_deg -> CL
    cd: ca.Function               # alpha_deg -> CD0
    cm: ca.Function               # alpha_deg -> (Cm, Cm_dsl + Cm_dsr) (per degree of stabilator)
    stab_force: ca.Function       # alpha_deg -> (CL_dsl + CL_dsr, CD_dsl + CD_dsr) (per degree)
    thrust_lbf: ca.Function       # (alt_ft, mach) -> thrust of one engine, lbf
    n_engines: int
    atmosphere: SmoothAtmosphere
    stabilator_trim_forces: bool = False
    fit_error: dict = field(default_factory=dict)
    files: dict = field(default_factory=dict)

    @classmethod
    def from_airframe(cls, af: Airframe, limit_set: str = "paper",
                      stabilator_trim_forces: bool = False) -> PointMassModel:
        """Build from an ``aircraft.model.Airframe``; ``limit_set`` names the stabilator limits,
        ``stabilator_trim_forces`` adds the trimming stabilator's lift and drag (module docstring)."""
        aero = af.aero
        if aero.kind == "table":
            alpha = np.asarray(aero.breakpoints_deg, dtype=float)
        else:   # polynomial aero: sample it densely, the spline then reproduces the polynomial
            alpha = np.arange(aero.alpha_range_deg[0], aero.alpha_range_deg[1] + 0.5, 1.0)
        c = np.asarray(aero.coefficients(alpha))
        col = aero.index
        cl_y, cd_y = c[:, col["CL"]], c[:, col["CD0"]]

        def both(name):
            return c[:, col[f"{name}_dsl"]] + c[:, col[f"{name}_dsr"]]

        cm_y = np.column_stack([c[:, col["Cm"]], both("Cm")])
        eng = af.engine
        model = cls(
            mass_kg=float(af.mass_kg), wing_area_m2=float(af.wing_area_m2), chord_m=float(af.chord_m),
            aero_ref_from_cg_m=np.asarray(af.aero_ref_from_cg_m, dtype=float),
            nozzles_from_cg_m=(np.asarray(af.nozzle_left_from_cg_m, dtype=float),
                               np.asarray(af.nozzle_right_from_cg_m, dtype=float)),
            stab_limits_rad=(af.limit_sets[limit_set].stab.min_rad,
                             af.limit_sets[limit_set].stab.max_rad),
            cl=spline_1d("CL", alpha, cl_y), cd=spline_1d("CD0", alpha, cd_y),
            cm=spline_1d("Cm", alpha, cm_y),
            stab_force=spline_1d("stab_force", alpha, np.column_stack([both("CL"), both("CD")])),
            thrust_lbf=spline_2d("thrust_lbf", eng.alt_ft, eng.mach, eng.table_lbf),
            n_engines=int(eng.n_engines), atmosphere=SmoothAtmosphere(-2000.0, 20000.0, 250.0),
            stabilator_trim_forces=bool(stabilator_trim_forces), files=dict(af.files),
        )
        fine = np.linspace(alpha[0], alpha[-1], 1041)     # 0.1 deg
        true = np.asarray(aero.coefficients(fine))          # what JSBSim interpolates

        def spline(f):
            return np.asarray(f(fine[None])).reshape(-1, fine.size)[0]

        fit = {f"{name}_max_abs": float(np.max(np.abs(spline(f) - true[:, col[name]])))
               for name, f in (("CL", model.cl), ("CD0", model.cd), ("Cm", model.cm))}
        stab_true = [true[:, col[f"{n}_dsl"]] + true[:, col[f"{n}_dsr"]] for n in ("CL", "CD")]
        stab_fit = np.asarray(model.stab_force(fine[None]))
        fit.update({f"{n}_ds_max_abs": float(np.max(np.abs(stab_fit[i] - stab_true[i])))
                    for i, n in enumerate(("CL", "CD"))})
        fit["thrust_lbf_max_abs"] = linear_fit_error_2d(model.thrust_lbf, eng.alt_ft, eng.mach,
                                                        eng.table_lbf)
        fit.update({f"atmosphere_{k}": v for k, v in model.atmosphere.fit_error().items()})
        object.__setattr__(model, "fit_error", fit)
        return model

    # --- forces -------------------------------------------------------------------------------
    def _flow(self, x) -> dict:
        """Dynamic pressure (Pa), Mach, q S (N), alpha (deg) and the thrust components (N, eq. 2)."""
        v, h, alpha = x[IX["v_mps"]], x[IX["h_m"]], x[IX["alpha_rad"]]
        d_pv, d_yv = x[IX["tv_pitch_rad"]], x[IX["tv_yaw_rad"]]
        qbar = 0.5 * self.atmosphere.density(h) * v**2
        mach = v / self.atmosphere.speed_of_sound(h)
        thrust = self.n_engines * LBF_N * self.thrust_lbf(ca.vertcat(h / FT_M, mach))
        return dict(qbar=qbar, mach=mach, qs=qbar * self.wing_area_m2,
                    alpha_deg=alpha * (180.0 / np.pi), thrust=thrust,
                    t_x=thrust * ca.cos(d_pv) * ca.cos(d_yv),                 # eq. 2
                    t_y=thrust * ca.cos(d_pv) * ca.sin(d_yv),
                    t_z=thrust * ca.sin(d_pv))

    def _lift_drag(self, flow: dict, stab_rad):
        """Lift and drag (N) at symmetric stabilator ``stab_rad``; the stabilator's share only
        with ``stabilator_trim_forces`` (else the paper's CL, CD0 alone)."""
        cl, cd = self.cl(flow["alpha_deg"]), self.cd(flow["alpha_deg"])
        if self.stabilator_trim_forces:
            per_deg = self.stab_force(flow["alpha_deg"])
            cl = cl + per_deg[0] * stab_rad * (180.0 / np.pi)
            cd = cd + per_deg[1] * stab_rad * (180.0 / np.pi)
        return flow["qs"] * cl, flow["qs"] * cd

    def _moment(self, x, flow: dict, stab_rad):
        """Pitching moment about the CG (N m, nose up +) at symmetric stabilator ``stab_rad``."""
        alpha = x[IX["alpha_rad"]]
        lift, drag = self._lift_drag(flow, stab_rad)
        cm = self.cm(flow["alpha_deg"])
        m_ref = flow["qs"] * self.chord_m * (cm[0] + cm[1] * stab_rad * 180.0 / np.pi)
        f_xb = -drag * ca.cos(alpha) + lift * ca.sin(alpha)                # body axes, aero
        f_zb = -drag * ca.sin(alpha) - lift * ca.cos(alpha)
        r = self.aero_ref_from_cg_m
        moment = m_ref + r[2] * f_xb - r[0] * f_zb
        per_engine = 1.0 / len(self.nozzles_from_cg_m)
        for rn in self.nozzles_from_cg_m:
            moment = moment + per_engine * (rn[2] * flow["t_x"] - rn[0] * flow["t_z"])
        return moment

    def _trim(self, x, flow: dict):
        """Root of the moment, linear in the stabilator (rad, unbounded)."""
        m0 = self._moment(x, flow, 0.0)
        m1 = self._moment(x, flow, np.pi / 180.0)
        return -m0 / (m1 - m0) * (np.pi / 180.0)

    def forces(self, x: Expr) -> dict[str, Expr]:
        """Lift, drag, thrust components (N), dynamic pressure (Pa) and Mach of state ``x``; with
        ``stabilator_trim_forces`` lift and drag include the trimming stabilator's."""
        flow = self._flow(x)
        stab_rad = self._trim(x, flow) if self.stabilator_trim_forces else 0.0
        lift, drag = self._lift_drag(flow, stab_rad)
        return dict(lift=lift, drag=drag, thrust=flow["thrust"], t_x=flow["t_x"],
                    t_y=flow["t_y"], t_z=flow["t_z"], qbar=flow["qbar"], mach=flow["mach"])

    def path_rates(self, x: Expr) -> tuple[Expr, Expr, Expr]:
        """(v', gamma', chi') of the corrected eq. set 1 at beta = 0 (see module docstring)."""
        f = self.forces(x)
        v, gamma, alpha, mu = (x[IX[k]] for k in ("v_mps", "gamma_rad", "alpha_rad", "mu_rad"))
        m, g = self.mass_kg, G0_MPS2
        normal = f["lift"] + f["t_x"] * ca.sin(alpha) - f["t_z"] * ca.cos(alpha)
        v_dot = (-f["drag"] + f["t_x"] * ca.cos(alpha) + f["t_z"] * ca.sin(alpha)) / m \
            - g * ca.sin(gamma)
        gamma_dot = (normal * ca.cos(mu) - f["t_y"] * ca.sin(mu)) / (m * v) - g * ca.cos(gamma) / v
        chi_dot = (normal * ca.sin(mu) + f["t_y"] * ca.cos(mu)) / (m * v * ca.cos(gamma))
        return v_dot, gamma_dot, chi_dot

    def dynamics(self, x: Expr, u: Expr) -> Expr:
        """xdot for ``STATES`` under control rates ``CONTROLS``."""
        v, gamma, chi = x[IX["v_mps"]], x[IX["gamma_rad"]], x[IX["chi_rad"]]
        v_dot, gamma_dot, chi_dot = self.path_rates(x)
        return ca.vertcat(v_dot, gamma_dot, chi_dot,
                          v * ca.cos(gamma) * ca.cos(chi), v * ca.cos(gamma) * ca.sin(chi),
                          v * ca.sin(gamma), u[0], u[1], u[2], u[3])

    # --- checks -------------------------------------------------------------------------------
    def load_factor(self, x: Expr) -> Expr:
        """n_z of eq. 5: (L cos a + D sin a - T_z) / (m g)."""
        f = self.forces(x)
        alpha = x[IX["alpha_rad"]]
        return (f["lift"] * ca.cos(alpha) + f["drag"] * ca.sin(alpha) - f["t_z"]) \
            / (self.mass_kg * G0_MPS2)

    def pitch_moment_nm(self, x: Expr, stab_rad: Expr) -> Expr:
        """Pitching moment about the CG (N m, nose up +) at symmetric stabilator ``stab_rad``."""
        return self._moment(x, self._flow(x), stab_rad)

    def trim_margins(self, x: Expr, margin: float = 0.0) -> Expr:
        """(M(stab_min), -M(stab_max)) / (m g c): both >= 0 iff a stabilator within its limits
        balances the pitching moment at the trajectory's alpha, speed and pitch vector. With
        ``margin`` (a fraction of the stabilator's range) the limits move inwards by that share:
        both >= 0 iff the trimming stabilator keeps ``margin`` of the range to either limit
        (the moment is affine in the stabilator, so this is exact)."""
        ref = self.mass_kg * G0_MPS2 * self.chord_m
        lo, hi = self.stab_limits_rad
        lo, hi = lo + margin * (hi - lo), hi - margin * (hi - lo)
        flow = self._flow(x)
        return ca.vertcat(self._moment(x, flow, lo) / ref, -self._moment(x, flow, hi) / ref)

    def trim_stab_rad(self, x: Expr) -> Expr:
        """Symmetric stabilator (rad) that zeroes the pitching moment (unbounded)."""
        return self._trim(x, self._flow(x))

    def body_rates(self, x: Expr, u: Expr) -> Expr:
        """Body rates (p, q, r) in rad/s implied by the trajectory at beta = 0: wind-frame rates
        from mu', gamma', chi' (Euler kinematics of chi, gamma, mu), then rotated by alpha, plus
        alpha' about y."""
        gamma, alpha, mu = x[IX["gamma_rad"]], x[IX["alpha_rad"]], x[IX["mu_rad"]]
        _, gamma_dot, chi_dot = self.path_rates(x)
        p_w = u[1] - chi_dot * ca.sin(gamma)
        q_w = gamma_dot * ca.cos(mu) + chi_dot * ca.cos(gamma) * ca.sin(mu)
        r_w = -gamma_dot * ca.sin(mu) + chi_dot * ca.cos(gamma) * ca.cos(mu)
        return ca.vertcat(p_w * ca.cos(alpha) - r_w * ca.sin(alpha), q_w + u[0],
                          p_w * ca.sin(alpha) + r_w * ca.cos(alpha))

    def diagnostics(self) -> ca.Function:
        """Function (x, u) -> [n_z, trim margin lo, trim margin hi, stab_trim_rad, p, q, r, Mach,
        qbar_pa], for evaluating a finished trajectory (map it over columns)."""
        x, u = ca.MX.sym("x", len(STATES)), ca.MX.sym("u", len(CONTROLS))
        f = self.forces(x)
        return ca.Function("diagnostics", [x, u], [ca.vertcat(
            self.load_factor(x), self.trim_margins(x), self.trim_stab_rad(x),
            self.body_rates(x, u), f["mach"], f["qbar"])])

    def evaluate(self, x: np.ndarray, u: np.ndarray) -> dict[str, np.ndarray]:
        """Diagnostics of samples x (n, 10), u (n, 4), as named numpy arrays."""
        out = np.asarray(self.diagnostics().map(x.shape[0])(x.T, u.T))
        names = ("nz_g", "trim_margin_lo", "trim_margin_hi", "stab_trim_rad", "p_rps", "q_rps",
                 "r_rps", "mach", "qbar_pa")
        return {k: out[i] for i, k in enumerate(names)}
