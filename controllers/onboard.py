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
from controllers.compiled import jit
from controllers.smallmat import Vec, cross
from controllers.types import FlightState

EFFECTORS = ("stab_left", "stab_right", "aileron", "rudder", "tv_pitch_left", "tv_pitch_right", "tv_yaw")

# Coefficient names are "<axis>[_<variable>]" (CD0 is the static drag), as in the data README.
AXES = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
VARIABLES = ("", "beta", "p", "q", "r", "dsl", "dsr", "da", "dr")
# VARIABLES[5:9] are the surfaces in EFFECTORS order, VARIABLES[2:5] the rates p, q, r

_DEG = DEG_PER_RAD
_N_AXES, _N_VARIABLES = len(AXES), len(VARIABLES)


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


def _cells(names: tuple[str, ...]) -> np.ndarray:
    """The cell of every coefficient in the (axis, variable) grid of AXES x VARIABLES, flat
    (``axis * len(VARIABLES) + variable``)."""
    selector, variable = _parse_names(names)
    return (np.argmax(selector, axis=0) * len(VARIABLES) + variable).astype(np.int64)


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
    cells: np.ndarray               # (33,) int: each coefficient's cell of the (axis, variable) grid, see _cells
    inertia_rows: tuple             # inertia_kgm2 as rows of floats
    inverse_inertia: np.ndarray     # 3x3, 1/(kg m^2)
    table: tuple                    # the aero tables for ``table_coefficients``, see ``look_up_table``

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
            cells=_cells(tuple(aero.names)),
            inertia_rows=tuple(map(tuple, inertia.tolist())),
            inverse_inertia=np.linalg.inv(inertia),
            table=look_up_table(aero),
        )

    def coefficients(self, alpha_deg: float) -> np.ndarray:
        """The 33 coefficients (``aero.names``) at ``alpha_deg``: ``table_coefficients`` (compiled)
        on tables, the aero model's own evaluation on polynomials."""
        if self.table[0].shape[0]:
            return table_coefficients(*self.table, alpha_deg)
        return self.aero.coefficients(alpha_deg)


def look_up_table(aero: AeroModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(breakpoints (deg), values (breakpoint x coefficient), slopes per degree of each interval)
    of a table aero model, for ``table_coefficients``; empty arrays for a polynomial one (its
    coefficients come from ``AeroModel.coefficients``)."""
    if aero.kind != "table":
        return np.zeros(0), np.zeros((0, len(aero.names))), np.zeros((0, len(aero.names)))
    breakpoints = np.asarray(aero.breakpoints_deg, dtype=float)
    return breakpoints, aero.values, np.diff(aero.values, axis=0) / np.diff(breakpoints)[:, None]


@jit("(f8[:], f8[:, :], f8[:, :], f8)")
def table_coefficients(breakpoints_deg, values, slopes, alpha_deg: float) -> np.ndarray:
    """The coefficients at ``alpha_deg`` of a table aero model (``look_up_table``): linear between
    breakpoints, alpha held at the ends (as JSBSim's tables): values[i] + (alpha - bp[i]) slopes[i]
    in the interval bp[i] <= alpha < bp[i + 1] (the last one closed)."""
    n = breakpoints_deg.shape[0]
    lo, hi = breakpoints_deg[0], breakpoints_deg[n - 1]
    a = lo if alpha_deg < lo else hi if alpha_deg > hi else alpha_deg
    i = 0
    while i < n - 2 and breakpoints_deg[i + 1] <= a:
        i += 1
    out = np.empty(values.shape[1])
    offset = a - breakpoints_deg[i]
    for k in range(values.shape[1]):
        out[k] = values[i, k] + offset * slopes[i, k]
    return out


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


@jit
def body_from_wind(alpha_rad: float, beta_rad: float) -> np.ndarray:
    """Rotation (3 x 3) taking wind-axis components to body-axis components (columns: wind axes in body)."""
    ca, sa, cb, sb = math.cos(alpha_rad), math.sin(alpha_rad), math.cos(beta_rad), math.sin(beta_rad)
    c = np.empty((3, 3))
    c[0, 0], c[0, 1], c[0, 2] = ca * cb, -ca * sb, -sa
    c[1, 0], c[1, 1], c[1, 2] = sb, cb, 0.0
    c[2, 0], c[2, 1], c[2, 2] = sa * cb, -sa * sb, ca
    return c


def positions(state: FlightState) -> np.ndarray:
    """The effector vector ``u`` (EFFECTORS order, rad) the actuators hold in ``state``."""
    return np.array(state.effectors_rad)


@jit
def _nozzle(thrust_n: float, pitch_rad: float, cos_yaw: float, sin_yaw: float, arm_m):
    """One nozzle's thrust ``T [cos dp cos dy, cos dp sin dy, sin dp]`` (body axes, N) and the
    moments r x F, r x dF/d(pitch), r x dF/d(yaw) about the CG of its exit at ``arm_m``."""
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    force = (cp * cos_yaw * thrust_n, cp * sin_yaw * thrust_n, sp * thrust_n)
    d_pitch = (-sp * cos_yaw * thrust_n, -sp * sin_yaw * thrust_n, cp * thrust_n)
    d_yaw = (-cp * sin_yaw * thrust_n, cp * cos_yaw * thrust_n, 0.0)
    return force, cross(arm_m, force), cross(arm_m, d_pitch), cross(arm_m, d_yaw)


@jit
def coefficients_at(breakpoints_deg, values, slopes, given, row: int, alpha_deg: float) -> np.ndarray:
    """The coefficients at ``alpha_deg``: ``table_coefficients`` on the tables of ``look_up_table``;
    without them (a polynomial model) row ``row`` of ``given``, evaluated in Python at that alpha."""
    if breakpoints_deg.shape[0]:
        return table_coefficients(breakpoints_deg, values, slopes, alpha_deg)
    return given[row].copy()


@jit
def nozzles(thrust_left_n: float, thrust_right_n: float, u, nozzle_arms):
    """``_nozzle`` of the left and the right nozzle at the effector positions ``u`` (EFFECTORS)."""
    cos_yaw, sin_yaw = math.cos(u[6]), math.sin(u[6])
    return (_nozzle(thrust_left_n, u[4], cos_yaw, sin_yaw, nozzle_arms[0]),
            _nozzle(thrust_right_n, u[5], cos_yaw, sin_yaw, nozzle_arms[1]))


def evaluate(model: OnboardModel, state: FlightState, u: Vec) -> ModelPoint:
    """Forces, moments and effectiveness at ``state`` with effectors at ``u`` (EFFECTORS order).

    Aerodynamics as in eq. 25 generalised to every tabulated term: all 33 coefficients at alpha
    in one table look-up (``OnboardModel.coefficients``), derivatives per degree of beta, of the
    non-dimensional rates (p b/2V, q c/2V, r b/2V) and of each surface. Moments are transferred
    from the reference point to the CG by M_cg = M_ref + r x F_body. The arithmetic is
    ``_loads`` (compiled).
    """
    table = model.coefficients(math.degrees(state.alpha_rad))
    return ModelPoint._make(_loads(
        table, model.cells, model.span_m, model.chord_m, model.wing_area_m2, model.aero_ref_from_cg_m,
        model.nozzles_from_cg_m, state.v_mps, state.alpha_rad, state.beta_rad, state.p_rps, state.q_rps, state.r_rps,
        state.qbar_pa, state.thrust_n[0], state.thrust_n[1], np.asarray(u, dtype=float)))


@jit
def coefficient_grid(table, cells, span_m: float, chord_m: float, v_mps: float, beta_rad: float, p_rps: float,
                     q_rps: float, r_rps: float, u, n_columns: int) -> np.ndarray:
    """The first ``n_columns`` columns of the coefficients' grid (``_loads``): rows AXES, columns
    the value, d/d surfaces (rad), d/d p, q, r (rad/s), from the (axis x variable) table times the
    variables and their derivative scales."""
    n_var = _N_VARIABLES
    per_variable = np.zeros((_N_AXES, n_var))
    for j in range(table.shape[0]):
        per_variable[cells[j] // n_var, cells[j] % n_var] += table[j]
    half_span_s, half_chord_s = span_m / (2.0 * v_mps), chord_m / (2.0 * v_mps)
    scales = np.zeros((n_var, 8))
    scales[0, 0], scales[1, 0] = 1.0, beta_rad * _DEG
    scales[2, 0], scales[3, 0] = p_rps * half_span_s * _DEG, q_rps * half_chord_s * _DEG
    scales[4, 0] = r_rps * half_span_s * _DEG
    for k in range(4):                  # the surfaces: value and d/d surface (per rad)
        scales[5 + k, 0], scales[5 + k, 1 + k] = u[k] * _DEG, _DEG
    scales[2, 5], scales[3, 6], scales[4, 7] = _DEG * half_span_s, _DEG * half_chord_s, _DEG * half_span_s
    grid = np.zeros((_N_AXES, n_columns))
    for a in range(_N_AXES):
        for c in range(n_columns):
            total = 0.0
            for k in range(n_var):
                total += per_variable[a, k] * scales[k, c]
            grid[a, c] = total
    return grid


@jit
def to_loads(qbar_pa: float, wing_area_m2: float, span_m: float, chord_m: float, ref_arm, c_bw) -> np.ndarray:
    """The linear map (6 x 6) from (CL, CD, CY, Cl, Cm, Cn) to ((-D, Y, -L) wind axes, (l, m, n)
    about the CG), the moments moved from the reference point ``ref_arm`` by M_cg = M_ref + r x F."""
    qs = qbar_pa * wing_area_m2
    r_x, r_y, r_z = cross(ref_arm, c_bw[:, 0]), cross(ref_arm, c_bw[:, 1]), cross(ref_arm, c_bw[:, 2])
    qsb, qsc = qs * span_m, qs * chord_m
    out = np.zeros((6, 6))
    out[0, 1], out[1, 2], out[2, 0] = -qs, qs, -qs
    for i in range(3):
        out[3 + i, 0], out[3 + i, 1], out[3 + i, 2] = -qs * r_z[i], -qs * r_x[i], qs * r_y[i]
    out[3, 3], out[4, 4], out[5, 5] = qsb, qsc, qsb
    return out


@jit
def loads_product(linear_map, grid, n_rows: int) -> np.ndarray:
    """The first ``n_rows`` rows of ``linear_map`` (``to_loads``) times ``grid``
    (``coefficient_grid``): the forces (rows 0-2) and moments (3-5) and their derivatives."""
    out = np.zeros((n_rows, grid.shape[1]))
    for a in range(n_rows):
        for c in range(grid.shape[1]):
            total = 0.0
            for k in range(6):
                total += linear_map[a, k] * grid[k, c]
            out[a, c] = total
    return out


@jit("(f8[:], i8[:], f8, f8, f8, f8[:], f8[:, :], f8, f8, f8, f8, f8, f8, f8, f8, f8, f8[:])", inline=True)
def _loads(table, cells, span_m: float, chord_m: float, wing_area_m2: float, ref_arm, nozzle_arms, v_mps: float,
           alpha_rad: float, beta_rad: float, p_rps: float, q_rps: float, r_rps: float, qbar_pa: float,
           thrust_left_n: float, thrust_right_n: float, u):
    """``evaluate``'s arithmetic: the ModelPoint fields as a tuple of arrays (some are views of the
    work arrays: columns of the grid and of the loads), from the coefficient
    ``table`` at alpha.

    Two matrix products do the aerodynamics: the (axis x variable) table times the variables and
    their derivative scales gives every coefficient with its surface and rate derivatives
    (``coefficient_grid``: 6 x 8, columns value, d/d surfaces (rad), d/d p, q, r (rad/s)), and one
    linear map (``to_loads``, 6 x 6) turns those into wind-axis forces and CG moments
    (``loads_product``). The nozzles are scalar arithmetic (``_nozzle``).
    """
    grid = coefficient_grid(table, cells, span_m, chord_m, v_mps, beta_rad, p_rps, q_rps, r_rps, u, 8)
    c_bw = body_from_wind(alpha_rad, beta_rad)
    loads = loads_product(to_loads(qbar_pa, wing_area_m2, span_m, chord_m, ref_arm, c_bw), grid, 6)

    (f_left, m_left, dp_left, dy_left), (f_right, m_right, dp_right, dy_right) = nozzles(
        thrust_left_n, thrust_right_n, u, nozzle_arms)
    thrust, moment, effectiveness = np.empty(3), np.empty(3), np.empty((3, 7))
    for i in range(3):
        thrust[i] = f_left[i] + f_right[i]
        moment[i] = loads[3 + i, 0] + (m_left[i] + m_right[i])
        for k in range(4):
            effectiveness[i, k] = loads[3 + i, 1 + k]
        effectiveness[i, 4], effectiveness[i, 5] = dp_left[i], dp_right[i]
        effectiveness[i, 6] = dy_left[i] + dy_right[i]
    return grid[:, 0], loads[:3, 0], loads[:3, 5:], c_bw, thrust, moment, effectiveness, grid[:, 1:5]   # views
