"""On-board model of the F-18 HARV: forces, moments and effector effectiveness at one state.

Built from an airframe read out of the aircraft XML (``aircraft.model.load_airframe``), so the
controller and the plant share one source of truth. Frames: body axes x forward, y right, z down;
wind axes x along the airspeed, z in the aircraft's plane of symmetry (the stability z axis).
Forces in N, moments in N·m about the CG, angles in rad, rates in rad/s.

The effector vector ``u`` of this model is physical (what the actuators hold), ``EFFECTORS``:
stabilator halves, aileron, rudder (paper signs, see ``controllers.types.EffectorCommands``), the
pitch angle of each nozzle and the common yaw angle of the nozzles. Each nozzle's thrust is
``T_i [cos dp_i cos dy, cos dp_i sin dy, sin dp_i]`` in body axes (the paper's eq. 2; its eq. 15,
T_y = T dy, T_z = T dz, is the small-angle view) acting at the nozzle exit, so the thrust moment
``sum r_i x F_i`` follows from geometry: a nozzle aft of the CG pushing along +y yaws the nose left
(negative n), whereas the paper's eq. 25 writes +T dy l_xT.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.types import FlightState

EFFECTORS = (
    "stab_left", "stab_right", "aileron", "rudder",
    "nozzle_pitch_left", "nozzle_pitch_right", "tv_yaw",
)

# Coefficient names are "<axis>[_<variable>]" (CD0 is the static drag), as in the data README.
AXES = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
VARIABLES = ("", "beta", "p", "q", "r", "dsl", "dsr", "da", "dr")
# VARIABLES[5:9] are the surfaces in EFFECTORS order, VARIABLES[2:5] the rates p, q, r

_DEG = 180.0 / math.pi


def _parse_names(names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Axis selector (6 x n) and the variable index of every coefficient name."""
    selector = np.zeros((len(AXES), len(names)))
    variable = np.zeros(len(names), dtype=int)
    for j, name in enumerate(names):
        head, _, tail = name.partition("_")
        head = "CD" if head == "CD0" else head
        if head not in AXES or tail not in VARIABLES:
            raise ValueError(f"aerodynamic coefficient {name!r}: not '<axis>[_<variable>]' with "
                             f"axis in {AXES} and variable in {VARIABLES[1:]}")
        selector[AXES.index(head), j] = 1.0
        variable[j] = VARIABLES.index(tail)
    return selector, variable


def _variable_mask(variable: np.ndarray, wanted: tuple[str, ...]) -> np.ndarray:
    """(n x len(wanted)) 0/1 matrix picking the coefficients that multiply each wanted variable."""
    return (variable[:, None] == np.array([VARIABLES.index(w) for w in wanted])[None, :]).astype(float)


def _skew(r: np.ndarray) -> np.ndarray:
    """Matrix of r x (.): skew(r) @ f == np.cross(r, f)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True, eq=False)
class OnboardModel:
    """Geometry, inertia and aerodynamic tables of the airframe, arranged for fast evaluation."""

    wing_area_m2: float
    span_m: float
    chord_m: float
    inertia_kgm2: np.ndarray        # 3x3 body-axis tensor, Ixz as in eq. 21-22
    aero_ref_from_cg_m: np.ndarray  # (3,)
    nozzles_from_cg_m: np.ndarray   # (2, 3): left, right nozzle exit
    aero: object                    # AeroModel: .names, .coefficients(alpha_deg)
    selector: np.ndarray            # (6, 33) axis of each coefficient
    variable_mask: np.ndarray       # (33, 9) which of VARIABLES each coefficient multiplies
    ref_cross: np.ndarray           # (3, 3) skew(aero_ref_from_cg_m)
    nozzle_cross: np.ndarray        # (2, 3, 3) skew of each nozzle arm

    @classmethod
    def from_airframe(cls, airframe, aero=None) -> "OnboardModel":
        """The model of ``airframe``; ``aero`` (an AeroModel) replaces its aerodynamics."""
        aero = airframe.aero if aero is None else aero
        selector, variable = _parse_names(tuple(aero.names))
        r_ref = np.asarray(airframe.aero_ref_from_cg_m, dtype=float)
        nozzles = np.array([airframe.nozzle_left_from_cg_m, airframe.nozzle_right_from_cg_m], dtype=float)
        return cls(
            wing_area_m2=float(airframe.wing_area_m2),
            span_m=float(airframe.span_m),
            chord_m=float(airframe.chord_m),
            inertia_kgm2=np.asarray(airframe.inertia_kgm2, dtype=float),
            aero_ref_from_cg_m=r_ref,
            nozzles_from_cg_m=nozzles,
            aero=aero,
            selector=selector,
            variable_mask=_variable_mask(variable, VARIABLES),
            ref_cross=_skew(r_ref),
            nozzle_cross=np.array([_skew(r) for r in nozzles]),
        )


@dataclass(frozen=True)
class ModelPoint:
    """The model evaluated at one state and effector vector (SI, body axes unless named wind)."""

    coefficients: np.ndarray       # (6,) CL, CD, CY, Cl, Cm, Cn (moments about the reference point)
    force_wind_n: np.ndarray       # (3,) aerodynamic force in wind axes: (-D, Y, -L)
    force_wind_rate: np.ndarray    # (3, 3) d force_wind / d (p, q, r), N per rad/s
    body_from_wind: np.ndarray     # (3, 3) rotation, wind-axis vector -> body-axis vector
    thrust_body_n: np.ndarray      # (3,) total thrust (T_x, T_y, T_z)
    moment_nm: np.ndarray          # (3,) total (l, m + m_T, n + n_T) about the CG
    effectiveness: np.ndarray      # (3, 7) d moment_nm / d u, N·m per rad, columns as EFFECTORS

    @property
    def lift_n(self) -> float:
        return -float(self.force_wind_n[2])


def body_from_wind(alpha_rad: float, beta_rad: float) -> np.ndarray:
    """Rotation taking wind-axis components to body-axis components (columns: wind axes in body)."""
    ca, sa, cb, sb = math.cos(alpha_rad), math.sin(alpha_rad), math.cos(beta_rad), math.sin(beta_rad)
    return np.array([[ca * cb, -ca * sb, -sa],
                     [sb, cb, 0.0],
                     [sa * cb, -sa * sb, ca]])


def positions(state: FlightState) -> np.ndarray:
    """The effector vector ``u`` (EFFECTORS order, rad) the actuators hold in ``state``."""
    return np.array([state.stab_left_rad, state.stab_right_rad, state.aileron_rad,
                     state.rudder_rad, state.tv_pitch_left_rad, state.tv_pitch_right_rad,
                     state.tv_yaw_rad])


def evaluate(model: OnboardModel, state: FlightState, u: np.ndarray) -> ModelPoint:
    """Forces, moments and effectiveness at ``state`` with effectors at ``u`` (EFFECTORS order).

    Aerodynamics as in eq. 25 generalised to every tabulated term: all 33 coefficients at alpha
    in one table look-up, derivatives per degree of beta, of the non-dimensional rates
    (p b/2V, q c/2V, r b/2V) and of each surface. Moments are transferred from the reference point
    to the CG by M_cg = M_ref + r x F_body.
    """
    v = state.v_mps
    half_span_s, half_chord_s = model.span_m / (2.0 * v), model.chord_m / (2.0 * v)
    table = model.aero.coefficients(math.degrees(state.alpha_rad))
    x = np.array([1.0, state.beta_rad, state.p_rps * half_span_s, state.q_rps * half_chord_s,
                  state.r_rps * half_span_s, u[0], u[1], u[2], u[3]])
    x[1:] *= _DEG
    per_variable = (model.selector * table) @ model.variable_mask   # (6, 9): axis x variable
    coefficients = per_variable @ x                                 # (6,)
    per_surface = per_variable[:, 5:] * _DEG                        # (6, 4) per rad
    per_rate = per_variable[:, 2:5] * (_DEG * np.array([half_span_s, half_chord_s, half_span_s]))

    qs = state.qbar_pa * model.wing_area_m2
    to_wind_force = np.array([[0.0, -qs, 0.0], [0.0, 0.0, qs], [-qs, 0.0, 0.0]])  # (CL,CD,CY)->F_w
    to_moment = qs * np.array([[model.span_m], [model.chord_m], [model.span_m]])
    c_bw = body_from_wind(state.alpha_rad, state.beta_rad)
    ref_cross_c_bw = model.ref_cross @ c_bw

    force_wind = to_wind_force @ coefficients[:3]
    d_force_wind = to_wind_force @ per_surface[:3]                                   # (3, 4)
    moment = to_moment[:, 0] * coefficients[3:] + ref_cross_c_bw @ force_wind
    d_moment_surface = to_moment * per_surface[3:] + ref_cross_c_bw @ d_force_wind

    t_left, t_right = state.thrust_left_n, state.thrust_right_n
    cy, sy = math.cos(u[6]), math.sin(u[6])
    cl, sl, cr, sr = math.cos(u[4]), math.sin(u[4]), math.cos(u[5]), math.sin(u[5])
    # columns: force, d force / d pitch, d force / d yaw; left nozzle then right nozzle
    nozzle = np.array([[cl * cy, -sl * cy, -cl * sy, cr * cy, -sr * cy, -cr * sy],
                       [cl * sy, -sl * sy, cl * cy, cr * sy, -sr * sy, cr * cy],
                       [sl, cl, 0.0, sr, cr, 0.0]])
    nozzle[:, :3] *= t_left
    nozzle[:, 3:] *= t_right
    left = model.nozzle_cross[0] @ nozzle[:, :3]           # r x (.) of the three columns
    right = model.nozzle_cross[1] @ nozzle[:, 3:]

    effectiveness = np.empty((3, 7))
    effectiveness[:, :4] = d_moment_surface
    effectiveness[:, 4] = left[:, 1]
    effectiveness[:, 5] = right[:, 1]
    effectiveness[:, 6] = left[:, 2] + right[:, 2]
    return ModelPoint(
        coefficients=coefficients,
        force_wind_n=force_wind,
        force_wind_rate=to_wind_force @ per_rate[:3],
        body_from_wind=c_bw,
        thrust_body_n=nozzle[:, 0] + nozzle[:, 3],
        moment_nm=moment + left[:, 0] + right[:, 0],
        effectiveness=effectiveness,
    )
