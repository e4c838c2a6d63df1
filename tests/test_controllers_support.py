"""Builders shared by the controller tests: a small airframe with explicit, made-up numbers, and
flight states with a consistent attitude (gamma, chi, mu derived from the Euler angles).

The airframe's aerodynamics are linear in alpha with coefficients chosen here (plausible signs and
magnitudes, not the HARV tables), so the pure-function tests do not depend on the aircraft XML.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from aircraft import aircraft_dir
from aircraft.effectors import effector_table_path, read_effectors
from aircraft.model import EffectorLimits as Limit, Limits
from controllers.types import FlightState

# the HARV's effector table (the on-board model's effector order)
HARV_EFFECTORS = read_effectors(effector_table_path(aircraft_dir("f18harv")))

G_MPS2 = 9.80665
DT_S = 1.0 / 120.0      # the controller period of the tests' controllers (s), 120 Hz

# name: (value at alpha = 0, slope per degree of alpha); per-degree derivatives as the data README
_AERO = {
    "CL": (0.1, 0.05), "CL_q": (0.08, 0.0005), "CL_dsl": (0.005, -0.00002), "CL_dsr": (0.005, -0.00002),
    "CD0": (0.03, 0.004), "CD_q": (0.01, 0.0001), "CD_dsl": (0.0004, 0.00001), "CD_dsr": (0.0004, 0.00001),
    "Cm": (0.01, -0.002), "Cm_q": (-0.08, 0.0002), "Cm_dsl": (-0.0065, 0.00002), "Cm_dsr": (-0.0065, 0.00002),
    "CY_beta": (-0.017, 0.0001), "CY_p": (-0.001, 0.00002), "CY_r": (0.003, -0.00003),
    "CY_dsl": (-0.0012, 0.00001), "CY_dsr": (0.0012, -0.00001), "CY_da": (-0.0006, 0.00001),
    "CY_dr": (0.0035, -0.00003),
    "Cl_beta": (-0.0004, -0.00002), "Cl_p": (-0.007, 0.00005), "Cl_r": (0.0002, 0.00003),
    "Cl_dsl": (0.0006, -0.000005), "Cl_dsr": (-0.0006, 0.000005), "Cl_da": (0.0012, -0.00001),
    "Cl_dr": (0.0003, -0.000002),
    "Cn_beta": (0.0014, -0.00003), "Cn_p": (-0.0013, 0.00002), "Cn_r": (-0.003, 0.00001),
    "Cn_dsl": (0.0004, -0.000003), "Cn_dsr": (-0.0004, 0.000003), "Cn_da": (-0.00001, 0.000001),
    "Cn_dr": (-0.0012, 0.00001),
}


class LinearAero:
    """AeroModel-like: every coefficient linear in alpha, one vectorised evaluation."""

    def __init__(self):
        self.names = tuple(_AERO)
        self.index = {name: j for j, name in enumerate(self.names)}
        self._value = np.array([v for v, _ in _AERO.values()])
        self._slope = np.array([s for _, s in _AERO.values()])
        self.alpha_range_deg = (-14.0, 90.0)
        self.kind = "polynomial"

    def coefficients(self, alpha_deg):
        alpha = np.clip(np.asarray(alpha_deg, dtype=float), *self.alpha_range_deg)
        return self._value + self._slope * alpha[..., None]



def _limits(aileron_deg: tuple[float, float]) -> Limits:
    r = math.radians
    return Limits(index=0, by_key=dict(
        stab=Limit(r(-24), r(10), r(40)), aileron=Limit(r(aileron_deg[0]), r(aileron_deg[1]), r(100)),
        rudder=Limit(r(-30), r(30), r(82)), tv_pitch=Limit(r(-25), r(16), r(80)),
        tv_yaw=Limit(r(-20), r(11), r(80))))


@dataclass
class SmallAirframe:
    """Airframe-like object with the attributes the controller reads (SI)."""

    wing_area_m2: float = 37.0
    span_m: float = 11.4
    chord_m: float = 3.5
    mass_kg: float = 16000.0
    ixx_kgm2: float = 31000.0
    iyy_kgm2: float = 240000.0
    izz_kgm2: float = 260000.0
    ixz_kgm2: float = -3100.0
    aero_ref_from_cg_m: np.ndarray = field(default_factory=lambda: np.array([-0.06, 0.0, -0.14]))
    nozzle_left_from_cg_m: np.ndarray = field(default_factory=lambda: np.array([-5.0, -0.54, -0.17]))
    nozzle_right_from_cg_m: np.ndarray = field(default_factory=lambda: np.array([-5.0, 0.54, -0.17]))
    aero: LinearAero = field(default_factory=LinearAero)
    limit_sets: dict = field(default_factory=lambda: {
        "paper": _limits((-24, 24)), "aircraft": _limits((-25, 42)),
        "paper-free-aileron": _limits((-90, 90))})
    effectors: object = HARV_EFFECTORS

    @property
    def inertia_kgm2(self) -> np.ndarray:
        return np.array([[self.ixx_kgm2, 0.0, -self.ixz_kgm2], [0.0, self.iyy_kgm2, 0.0],
                         [-self.ixz_kgm2, 0.0, self.izz_kgm2]])


def dcm_body_from_ned(phi: float, theta: float, psi: float) -> np.ndarray:
    """Rotation taking NED components to body components (3-2-1 Euler angles)."""
    cf, sf, ct, st, cs, ss = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    return np.array([[ct * cs, ct * ss, -st],
                     [sf * st * cs - cf * ss, sf * st * ss + cf * cs, sf * ct],
                     [cf * st * cs + sf * ss, cf * st * ss - sf * cs, cf * ct]])


def wind_angles(c_bn: np.ndarray, v_body: np.ndarray) -> tuple[float, float, float, float, float]:
    """(alpha, beta, gamma, chi, mu) from the attitude and the body-axis airspeed vector."""
    u, v, w = v_body
    alpha, beta = math.atan2(w, u), math.asin(v / np.linalg.norm(v_body))
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    c_bw = np.array([[ca * cb, -ca * sb, -sa], [sb, cb, 0.0], [sa * cb, -sa * sb, ca]])
    c_wn = c_bw.T @ c_bn                       # NED -> wind, 3-2-1 angles (chi, gamma, mu)
    gamma = -math.asin(c_wn[0, 2])
    chi = math.atan2(c_wn[0, 1], c_wn[0, 0])
    mu = math.atan2(c_wn[1, 2], c_wn[2, 2])
    return alpha, beta, gamma, chi, mu


def make_state(v_mps=120.0, alpha_deg=20.0, beta_deg=2.0, phi_deg=25.0, theta_deg=15.0, psi_deg=40.0,
               p_dps=10.0, q_dps=5.0, r_dps=-4.0, thrust_n=(60000.0, 58000.0), positions_deg=None,
               qbar_pa=None, mass_kg=16000.0, t_s=0.0) -> FlightState:
    """A FlightState whose gamma, chi, mu are consistent with its Euler angles, alpha and beta."""
    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    v_body = v_mps * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
    phi, theta, psi = (math.radians(x) for x in (phi_deg, theta_deg, psi_deg))
    _, _, gamma, chi, mu = wind_angles(dcm_body_from_ned(phi, theta, psi), v_body)
    # effector positions in effector-table order: stab_left, stab_right, aileron, rudder,
    # tv_pitch_left, tv_pitch_right, tv_yaw
    pos = (-0.05, -0.07, 0.02, -0.01, 0.03, 0.01, 0.02)
    if positions_deg is not None:
        pos = tuple(math.radians(d) for _, d in zip(pos, positions_deg))
    rho = 0.55
    return FlightState(
        t_s=t_s, v_mps=v_mps, alpha_rad=a, beta_rad=b, mu_rad=mu, gamma_rad=gamma, chi_rad=chi,
        p_rps=math.radians(p_dps), q_rps=math.radians(q_dps), r_rps=math.radians(r_dps),
        x_m=0.0, y_m=0.0, h_m=7000.0, phi_rad=phi, theta_rad=theta, psi_rad=psi,
        qbar_pa=0.5 * rho * v_mps**2 if qbar_pa is None else qbar_pa, mach=v_mps / 310.0,
        mass_kg=mass_kg, thrust_n=(thrust_n[0], thrust_n[1]), effectors_rad=pos)


def paper_rate_dynamics(airframe, omega_rps, moment_nm) -> np.ndarray:
    """p_dot, q_dot, r_dot of eq. set 1 written out (independent of controllers.inner)."""
    ix, iy, iz, ixz = airframe.ixx_kgm2, airframe.iyy_kgm2, airframe.izz_kgm2, airframe.ixz_kgm2
    p, q, r = omega_rps
    l, m, n = moment_nm  # noqa: E741  (the paper's names: rolling, pitching, yawing moment)
    den = ix * iz - ixz**2
    return np.array([
        (iz * l + ixz * n + ixz * (ix - iy + iz) * p * q + (iz * (iy - iz) - ixz**2) * q * r) / den,
        (m + (iz - ix) * p * r + ixz * (r**2 - p**2)) / iy,
        (ixz * l + ix * n + (ix * (ix - iy) + ixz**2) * p * q - ixz * (ix - iy + iz) * q * r) / den])
