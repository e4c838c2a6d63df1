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
from typing import NamedTuple

import numpy as np

from aircraft.units import DEG_PER_RAD
from aircraft.model import AeroModel, Airframe
from controllers.smallmat import Vec, cross, floats
from controllers.types import FlightState

EFFECTORS = ("stab_left", "stab_right", "aileron", "rudder", "tv_pitch_left", "tv_pitch_right", "tv_yaw")

# Coefficient names are "<axis>[_<variable>]" (CD0 is the static drag), as in the data README.
AXES = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
VARIABLES = ("", "beta", "p", "q", "r", "dsl", "dsr", "da", "dr")
# VARIABLES[5:9] are the surfaces in EFFECTORS order, VARIABLES[2:5] the rates p, q, r

_DEG = DEG_PER_RAD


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


def _term_map(names: tuple[str, ...]) -> np.ndarray:
    """(n x 54) 0/1 matrix: ``table @ it`` is the (axis, variable) grid of AXES x VARIABLES, flat."""
    selector, variable = _parse_names(names)
    mask = (variable[:, None] == np.arange(len(VARIABLES))[None, :]).astype(float)
    return (selector.T[:, :, None] * mask[:, None, :]).reshape(len(names), -1)


def _derivative_map() -> np.ndarray:
    """(9 x 8) map from VARIABLES to the columns of ``evaluate``'s grid: column 0 the value (set
    per state), 1-4 d/d surface (per rad, constant), 5-7 d/d (p, q, r) (per rad/s, set per state)."""
    m = np.zeros((len(VARIABLES), 8))
    for k in range(4):
        m[5 + k, 1 + k] = _DEG
    return m


@dataclass(frozen=True, eq=False)
class OnboardModel:
    """Geometry, inertia and aerodynamic tables of the airframe, arranged for fast evaluation."""

    wing_area_m2: float
    span_m: float
    chord_m: float
    inertia_kgm2: np.ndarray        # 3x3 body-axis tensor, Ixz as in eq. 21-22
    aero_ref_from_cg_m: np.ndarray  # (3,)
    nozzles_from_cg_m: np.ndarray   # (2, 3): left, right nozzle exit
    aero: AeroModel                 # .names, .coefficients(alpha_deg)
    term_map: np.ndarray            # (33, 54) coefficients -> (axis, variable) grid, see _term_map
    derivative_map: np.ndarray      # (9, 8) variables -> (value, 4 surfaces, 3 rates), see evaluate
    inertia_rows: tuple             # inertia_kgm2 as rows of floats
    ref_arm: tuple                  # aero_ref_from_cg_m as floats
    nozzle_arms: tuple              # nozzles_from_cg_m as two triples of floats

    @classmethod
    def from_airframe(cls, airframe: Airframe, aero: AeroModel | None = None) -> OnboardModel:
        """The model of ``airframe``; ``aero`` (an AeroModel) replaces its aerodynamics."""
        if airframe.effectors.names != EFFECTORS:
            raise ValueError(f"{airframe.effectors.source}: the on-board model is the HARV's and needs the "
                             f"effectors {EFFECTORS} in this order, the table has {airframe.effectors.names}")
        aero = airframe.aero if aero is None else aero
        r_ref = np.asarray(airframe.aero_ref_from_cg_m, dtype=float)
        nozzles = np.array([airframe.nozzle_left_from_cg_m, airframe.nozzle_right_from_cg_m], dtype=float)
        inertia = np.asarray(airframe.inertia_kgm2, dtype=float)
        return cls(
            wing_area_m2=float(airframe.wing_area_m2),
            span_m=float(airframe.span_m),
            chord_m=float(airframe.chord_m),
            inertia_kgm2=inertia,
            aero_ref_from_cg_m=r_ref,
            nozzles_from_cg_m=nozzles,
            aero=aero,
            term_map=_term_map(tuple(aero.names)),
            derivative_map=_derivative_map(),
            inertia_rows=tuple(map(tuple, inertia.tolist())),
            ref_arm=tuple(r_ref.tolist()),
            nozzle_arms=tuple(map(tuple, nozzles.tolist())),
        )


class ModelPoint(NamedTuple):
    """The model evaluated at one state and effector vector (SI, body axes unless named wind)."""

    coefficients: np.ndarray       # (6,) CL, CD, CY, Cl, Cm, Cn (moments about the reference point)
    force_wind_n: np.ndarray       # (3,) aerodynamic force in wind axes: (-D, Y, -L)
    force_wind_rate: np.ndarray    # (3, 3) d force_wind / d (p, q, r), N per rad/s
    body_from_wind: np.ndarray     # (3, 3) rotation, wind-axis vector -> body-axis vector
    thrust_body_n: np.ndarray      # (3,) total thrust (T_x, T_y, T_z)
    moment_nm: np.ndarray          # (3,) total (l, m + m_T, n + n_T) about the CG
    effectiveness: np.ndarray      # (3, 7) d moment_nm / d u, N·m per rad, columns as EFFECTORS
    surface_derivatives: np.ndarray  # (6, 4) d coefficients / d (stab_left, stab_right, aileron, rudder), per rad

    @property
    def lift_n(self) -> float:
        return -float(self.force_wind_n[2])


def body_from_wind(alpha_rad: float, beta_rad: float) -> tuple[tuple[float, float, float], ...]:
    """Rotation (rows) taking wind-axis components to body-axis components (columns: wind axes in body)."""
    ca, sa, cb, sb = math.cos(alpha_rad), math.sin(alpha_rad), math.cos(beta_rad), math.sin(beta_rad)
    return ((ca * cb, -ca * sb, -sa),
            (sb, cb, 0.0),
            (sa * cb, -sa * sb, ca))


def positions(state: FlightState) -> np.ndarray:
    """The effector vector ``u`` (EFFECTORS order, rad) the actuators hold in ``state``."""
    return np.array(state.effectors_rad)


def _nozzle(thrust_n: float, pitch_rad: float, cos_yaw: float, sin_yaw: float, arm_m):
    """One nozzle's thrust ``T [cos dp cos dy, cos dp sin dy, sin dp]`` (body axes, N) and the
    moments r x F, r x dF/d(pitch), r x dF/d(yaw) about the CG of its exit at ``arm_m``."""
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    force = (cp * cos_yaw * thrust_n, cp * sin_yaw * thrust_n, sp * thrust_n)
    d_pitch = (-sp * cos_yaw * thrust_n, -sp * sin_yaw * thrust_n, cp * thrust_n)
    d_yaw = (-cp * sin_yaw * thrust_n, cp * cos_yaw * thrust_n, 0.0)
    return force, cross(arm_m, force), cross(arm_m, d_pitch), cross(arm_m, d_yaw)


def evaluate(model: OnboardModel, state: FlightState, u: Vec) -> ModelPoint:
    """Forces, moments and effectiveness at ``state`` with effectors at ``u`` (EFFECTORS order).

    Aerodynamics as in eq. 25 generalised to every tabulated term: all 33 coefficients at alpha
    in one table look-up, derivatives per degree of beta, of the non-dimensional rates
    (p b/2V, q c/2V, r b/2V) and of each surface. Moments are transferred from the reference point
    to the CG by M_cg = M_ref + r x F_body.

    Two matrix products do the aerodynamics: the (axis x variable) table times the variables and
    their derivative scales gives every coefficient with its surface and rate derivatives (6 x 8),
    and one linear map (6 x 6) turns those into wind-axis forces and CG moments. The nozzles are
    scalar arithmetic.
    """
    u0, u1, u2, u3, u4, u5, u6 = floats(u)
    v = state.v_mps
    half_span_s, half_chord_s = model.span_m / (2.0 * v), model.chord_m / (2.0 * v)
    table = model.aero.coefficients(math.degrees(state.alpha_rad))
    per_variable = (table @ model.term_map).reshape(len(AXES), len(VARIABLES))
    scales = model.derivative_map.copy()
    scales[:, 0] = (1.0, state.beta_rad * _DEG, state.p_rps * half_span_s * _DEG,
                    state.q_rps * half_chord_s * _DEG, state.r_rps * half_span_s * _DEG,
                    u0 * _DEG, u1 * _DEG, u2 * _DEG, u3 * _DEG)
    scales[2, 5], scales[3, 6], scales[4, 7] = _DEG * half_span_s, _DEG * half_chord_s, _DEG * half_span_s
    grid = per_variable @ scales        # rows AXES; columns value, d/d surfaces (rad), d/d p, q, r

    qs = state.qbar_pa * model.wing_area_m2
    c_bw = body_from_wind(state.alpha_rad, state.beta_rad)
    r_x, r_y, r_z = (cross(model.ref_arm, axis) for axis in zip(*c_bw))   # r x (wind axes in body)
    qsb, qsc = qs * model.span_m, qs * model.chord_m
    # (CL, CD, CY, Cl, Cm, Cn) -> ((-D, Y, -L) wind axes, (l, m, n) about the CG)
    to_loads = np.array([0.0, -qs, 0.0, 0.0, 0.0, 0.0,           # flat: a nested list converts slower
                         0.0, 0.0, qs, 0.0, 0.0, 0.0,
                         -qs, 0.0, 0.0, 0.0, 0.0, 0.0,
                         -qs * r_z[0], -qs * r_x[0], qs * r_y[0], qsb, 0.0, 0.0,
                         -qs * r_z[1], -qs * r_x[1], qs * r_y[1], 0.0, qsc, 0.0,
                         -qs * r_z[2], -qs * r_x[2], qs * r_y[2], 0.0, 0.0, qsb]).reshape(6, 6)
    loads = to_loads @ grid

    cos_yaw, sin_yaw = math.cos(u6), math.sin(u6)
    arm_left, arm_right = model.nozzle_arms
    f_left, m_left, dp_left, dy_left = _nozzle(state.thrust_n[0], u4, cos_yaw, sin_yaw, arm_left)
    f_right, m_right, dp_right, dy_right = _nozzle(state.thrust_n[1], u5, cos_yaw, sin_yaw, arm_right)
    # columns: moment, d/d left pitch, d/d right pitch, d/d yaw (both nozzles)
    nozzle = np.array([[a + b for a, b in zip(m_left, m_right)], dp_left, dp_right,
                       [a + b for a, b in zip(dy_left, dy_right)]]).T
    return ModelPoint(grid[:, 0], loads[:3, 0], loads[:3, 5:], np.array(c_bw),
                      np.array([a + b for a, b in zip(f_left, f_right)]), loads[3:, 0] + nozzle[:, 0],
                      np.concatenate((loads[3:, 1:5], nozzle[:, 1:]), axis=1), grid[:, 1:5])
