"""The guidance loop: the slowest of three time scales (Snell, Enns & Garrard, "Nonlinear
inversion flight control for a supermaneuverable aircraft", JGCD 1992), closed on the reference's
flight path (gamma, chi) by correcting the alpha and mu commands that the attitude loops track,
and on its speed by taking the throttle back.

Point mass in wind axes at beta = 0 (eq. set 1): the normal force F (lift and the thrust's
component normal to the velocity, in the plane of symmetry) turns the velocity vector,

    m v gamma_dot          = F cos(mu) - m g cos(gamma)
    m v cos(gamma) chi_dot = F sin(mu)

so a change of gamma_dot and chi_dot is a change of the normal-force vector (F cos mu, F sin mu).
The reference's alpha and mu are the feed-forward: at the reference's alpha the on-board model
gives F_ref, and the loop wants m v k_gamma (gamma_ref - gamma) more of it upwards and
m v cos(gamma) k_chi (chi_ref - chi) more sideways. That change is split along the reference's
normal force and across it. Across turns the vector: mu_c = mu_ref + atan(across / F), F the
force after the change along it but at least the weight m g, so that where the reference has
little or negative normal force (the push-over at alpha near 0) the bank moves by what one g
could do, not by the bound. Along changes the size: alpha_c = alpha_ref + along / (dF/dalpha)
where the normal force still changes that way (alpha above alpha_ref to add force, below it to
shed force: on the front of the curve that sheds drag too), in full where a newton of normal
force costs at most one newton of axial force (thrust less drag, -dX/dF along alpha), not at all
from two on (``alpha_share``): on the flat top of the curve the force would be bought with speed.
Past the top alpha is left alone both ways: a higher alpha would shed force there at a cost in
speed, and the slower aircraft turns faster on the same force (gamma_dot = F cos(mu) / (m v) ...).
Both corrections are bounded, so the slow loop can never ask the attitude loops for more than a
few degrees away from the optimised path.

Speed: the throttle is the reference's (else the controller's: the paper's assumption 4, maximum
afterburner), taken back when the aircraft is faster than the reference: times
1 - m k_v (v - v_ref) / T, T the thrust the engines make now (taken as proportional to the
throttle, so that m k_v (v - v_ref) is the thrust taken off where T is the given throttle's;
once the throttle is down, T is smaller and the cut larger), down to ``min_throttle``, and
only while the path loop wants less normal force (along < 0): at high alpha the thrust is a good
part of the normal force (T sin alpha), and an aircraft short of its turn is often fast because it
turns too little. A plant with more lift than the model turns too much at the reference's alpha;
the loop sheds that force by a lower alpha, which sheds drag too, and the throttle takes back the
speed it would gain.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from aircraft.errors import InputError, reject_unknown_keys
from aircraft.units import G0_MPS2
from controllers.compiled import jit, wrap_rad
from controllers.inversion import (BETA, CHI, COMMAND, GAMMA, MASS, P_RPS, PATH, POSITIONS, Q_RPS, QBAR,
                                   R_RPS, THROTTLE, THRUST, V_MPS, StepInput)
from controllers.onboard import (EFFECTORS, OnboardModel, body_from_wind, coefficient_grid, coefficients_at,
                                 loads_product, nozzles, to_loads)
from controllers.types import Controller, EffectorCommands, FlightState, Row, as_row

CHANNELS = ("gamma_rad", "chi_rad", "v_mps")     # what the loop needs of the reference, besides alpha and mu
_DALPHA_RAD = math.radians(0.5)         # the step of the numerical dF/dalpha
_MIN_SLOPE_N_PER_RAD = 1.0              # below it (the lift curve's top and beyond) alpha is not moved
# alpha is moved in full where a newton of normal force costs at most one newton of axial force,
# not at all from two on: on the flat top of the lift curve the force would be bought with the
# speed the rest of the turn needs (the minimum-time turn from 80 m/s ended 6 m/s slow and 6 deg
# low with the full correction); the moment-feasible paper turn corrects at 0.4-0.9 N per N
_FULL_SHARE_COST, _NO_SHARE_COST = 1.0, 2.0


@dataclass(frozen=True)
class GuidanceParams:
    """Gains (1/s) and the bounds of the corrections (deg). The defaults put the loop a factor of
    3 to 6 below the attitude loop (3 1/s on the HARV's rate-limited stabilators)."""

    enabled: bool = False
    k_gamma: float = 0.5
    k_chi: float = 0.5
    max_alpha_correction_deg: float = 5.0
    max_mu_correction_deg: float = 30.0
    k_v: float = 0.75               # 1/s; 0: the speed is not closed
    min_throttle: float = 0.5       # the HARV's military power: below it the afterburner is out

    KEYS = ("enabled", "k_gamma", "k_chi", "max_alpha_correction_deg", "max_mu_correction_deg", "k_v",
            "min_throttle")

    @property
    def array(self) -> np.ndarray:
        """The gains and bounds (rad) as ``guided_commands`` takes them (K_GAMMA...)."""
        return np.array([self.k_gamma, self.k_chi, math.radians(self.max_alpha_correction_deg),
                         math.radians(self.max_mu_correction_deg), self.k_v, self.min_throttle])

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, object], source: str, via: Mapping[str, str] | None = None
                     ) -> GuidanceParams:
        """From a scenario's ``[guidance]``; bad input is one InputError line naming ``source`` and the key."""
        values: dict[str, object] = {}
        for key, value in mapping.items():
            section = f"{source}: {(via or {}).get(key, '')}[guidance]"
            reject_unknown_keys({key: value}, cls.KEYS, section, "one of " + ", ".join(cls.KEYS))
            where = f"{section} {key}"
            if key == "enabled":
                if not isinstance(value, bool):
                    raise InputError(f"{where}: expected true or false, got {value!r}")
            elif isinstance(value, bool) or not isinstance(value, (int, float)) or not _RANGES[key][0](value):
                raise InputError(f"{where}: expected a number in {_RANGES[key][1]}, got {value!r}")
            values[key] = value if key == "enabled" else float(value)
        return cls(**values)

    @classmethod
    def describe(cls) -> list[str]:
        d = cls()
        return [f"enabled            true or false: the guidance loop on (the reference must give gamma, chi and v; "
                f"added to [reference] channels); default {d.enabled}",
                f"k_gamma            a gain in (0, 10] 1/s on the flight-path angle error; default {d.k_gamma:g}",
                f"k_chi              a gain in (0, 10] 1/s on the heading error; default {d.k_chi:g}",
                f"max_alpha_correction_deg   the largest change of the alpha command (deg); default "
                f"{d.max_alpha_correction_deg:g}",
                f"max_mu_correction_deg      the largest change of the mu command (deg); default "
                f"{d.max_mu_correction_deg:g}",
                f"k_v                a gain in [0, 10] 1/s on the speed error, by the throttle (0: off); default "
                f"{d.k_v:g}",
                f"min_throttle       the lowest throttle the speed loop commands, in [0, 1]; default "
                f"{d.min_throttle:g}"]


# what each number key of [guidance] may be: (test, as the error line shows it)
_RANGES = {"k_gamma": (lambda x: 0.0 < x <= 10.0, "(0, 10 1/s]"), "k_chi": (lambda x: 0.0 < x <= 10.0, "(0, 10 1/s]"),
           "k_v": (lambda x: 0.0 <= x <= 10.0, "[0, 10 1/s]"),
           "max_alpha_correction_deg": (lambda x: 0.0 < x <= 90.0, "(0, 90 deg]"),
           "max_mu_correction_deg": (lambda x: 0.0 < x <= 90.0, "(0, 90 deg]"),
           "min_throttle": (lambda x: 0.0 <= x <= 1.0, "[0, 1]")}


def path_forces_n(model: OnboardModel, state: FlightState, alpha_rad: float, u) -> tuple[float, float]:
    """The on-board model's (axial, normal) force (N) at ``alpha_rad``, the rest of ``state`` and
    effectors ``u``: along the velocity (thrust less drag) and along the lift direction (wind -z:
    lift plus the thrust's component). The arithmetic is ``_path_forces`` (compiled)."""
    return _path_forces(model.coefficients(math.degrees(alpha_rad)), model.cells, model.span_m, model.chord_m,
                        model.wing_area_m2, model.aero_ref_from_cg_m, model.nozzles_from_cg_m, state.v_mps, alpha_rad,
                        state.beta_rad, state.p_rps, state.q_rps, state.r_rps, state.qbar_pa, state.thrust_n[0],
                        state.thrust_n[1], np.asarray(u, dtype=float))


@jit("(f8[:], i8[:], f8, f8, f8, f8[:], f8[:, :], f8, f8, f8, f8, f8, f8, f8, f8, f8, f8[:])")
def _path_forces(table, cells, span_m: float, chord_m: float, wing_area_m2: float, ref_arm, nozzle_arms,
                 v_mps: float, alpha_rad: float, beta_rad: float, p_rps: float, q_rps: float, r_rps: float,
                 qbar_pa: float, thrust_left_n: float, thrust_right_n: float, u) -> tuple[float, float]:
    """``path_forces_n`` on the model's arithmetic (the pieces of ``onboard._loads`` that give the
    forces: the coefficients' values, their wind-axis forces and the nozzles' thrust): the
    wind-axis aerodynamic force and the thrust turned into wind axes."""
    grid = coefficient_grid(table, cells, span_m, chord_m, v_mps, beta_rad, p_rps, q_rps, r_rps, u, 1)
    c_bw = body_from_wind(alpha_rad, beta_rad)
    force_wind = loads_product(to_loads(qbar_pa, wing_area_m2, span_m, chord_m, ref_arm, c_bw), grid, 3)
    left, right = nozzles(thrust_left_n, thrust_right_n, u, nozzle_arms)
    thrust_wind_x, thrust_wind_z = 0.0, 0.0
    for i in range(3):
        thrust_i = left[0][i] + right[0][i]
        thrust_wind_x += c_bw[i, 0] * thrust_i
        thrust_wind_z += c_bw[i, 2] * thrust_i
    return force_wind[0, 0] + thrust_wind_x, -force_wind[2, 0] - thrust_wind_z


@jit
def alpha_share(axial_cost: float) -> float:
    """How much of the wanted alpha change is made (0..1) when a newton of normal force costs
    ``axial_cost`` newtons of axial force (-dX/dF along alpha): all of it up to
    ``_FULL_SHARE_COST``, none from ``_NO_SHARE_COST`` on, linear between."""
    return min(1.0, max(0.0, (_NO_SHARE_COST - axial_cost) / (_NO_SHARE_COST - _FULL_SHARE_COST)))


# the guidance loop's parameters as the compiled law takes them (``GuidanceParams.array``)
K_GAMMA, K_CHI, MAX_ALPHA_RAD, MAX_MU_RAD, K_V, MIN_THROTTLE = range(6)
N_PARAMS = 6


@jit("(f8[:], f8[:], f8[:, :], f8[:, :], f8[:, :], i8[:], f8, f8, f8, f8[:], f8[:, :], f8[:])")
def guided_commands(x, breakpoints_deg, values, slopes, given, cells, span_m: float, chord_m: float,
                    wing_area_m2: float, ref_arm, nozzle_arms, guidance) -> tuple[float, float, float]:
    """(alpha_c (rad), mu_c (rad), throttle_c): the reference's alpha and mu of the input vector
    ``x`` (``controllers.inversion.StepInput``) corrected so that the normal force turns the
    flight path towards its gamma and chi, and its throttle taken back towards its speed (module
    docstring), with the gains and bounds ``guidance`` (K_GAMMA...). The forces are the on-board
    model's (``_path_forces``) at the reference's alpha and 0.5 deg above it (to add force) or
    below it (to shed it), its coefficients looked up in the tables (``table_coefficients``) or,
    where there are none (a polynomial model), the rows of ``given`` at those three alphas."""
    alpha_ref, mu_ref = x[COMMAND], x[COMMAND + 2]
    u = x[POSITIONS:POSITIONS + len(EFFECTORS)]
    m, v, gamma = x[MASS], x[V_MPS], x[GAMMA]
    axial_ref, force_ref = _path_forces(
        coefficients_at(breakpoints_deg, values, slopes, given, 0, math.degrees(alpha_ref)), cells, span_m, chord_m,
        wing_area_m2, ref_arm, nozzle_arms, v, alpha_ref, x[BETA], x[P_RPS], x[Q_RPS], x[R_RPS], x[QBAR], x[THRUST],
        x[THRUST + 1], u)
    d_vertical = m * v * guidance[K_GAMMA] * (x[PATH] - gamma)
    d_lateral = m * v * math.cos(gamma) * guidance[K_CHI] * wrap_rad(x[PATH + 1] - x[CHI])
    # the wanted force change along the reference's normal force (its size: alpha) and across it
    # (its direction: mu), the vector turned by at least one weight's worth of normal force
    along = d_vertical * math.cos(mu_ref) + d_lateral * math.sin(mu_ref)
    across = -d_vertical * math.sin(mu_ref) + d_lateral * math.cos(mu_ref)
    max_mu = guidance[MAX_MU_RAD]
    mu_c = mu_ref + max(-max_mu, min(max_mu, math.atan2(across, max(force_ref + along, m * G0_MPS2))))
    # the slope on the side the force is to change: above alpha_ref to add, below to shed
    sheds = along < 0.0
    d_step = -_DALPHA_RAD if sheds else _DALPHA_RAD
    alpha_step = alpha_ref + d_step
    axial, force = _path_forces(
        coefficients_at(breakpoints_deg, values, slopes, given, 2 if sheds else 1, math.degrees(alpha_step)), cells,
        span_m, chord_m, wing_area_m2, ref_arm, nozzle_arms, v, alpha_step, x[BETA], x[P_RPS], x[Q_RPS], x[R_RPS],
        x[QBAR], x[THRUST], x[THRUST + 1], u)
    slope = (force - force_ref) / d_step
    d_alpha = 0.0
    if slope > _MIN_SLOPE_N_PER_RAD:
        max_alpha = guidance[MAX_ALPHA_RAD]
        share = alpha_share((axial_ref - axial) / abs(force - force_ref))
        d_alpha = max(-max_alpha, min(max_alpha, share * along / slope))
    throttle, thrust = x[THROTTLE], x[THRUST] + x[THRUST + 1]
    if sheds and thrust > 0.0 and v > x[PATH + 2]:
        wanted = throttle * (1.0 - m * guidance[K_V] * (v - x[PATH + 2]) / thrust)
        throttle = max(wanted, min(throttle, guidance[MIN_THROTTLE]))
    return alpha_ref + d_alpha, wrap_rad(mu_c), throttle


@jit
def record_guidance(x, alpha_c: float, mu_c: float, own) -> None:
    """The loop's logged extras (``EXTRAS``, deg) into ``own``: the guided commands and the
    flight-path errors of the input vector ``x`` (``StepInput``) it closes on."""
    own[0], own[1] = math.degrees(alpha_c), math.degrees(mu_c)
    own[2], own[3] = math.degrees(x[PATH] - x[GAMMA]), math.degrees(wrap_rad(x[PATH + 1] - x[CHI]))


def guidance_arguments(model: OnboardModel, alpha_ref_rad: float) -> tuple:
    """What ``guided_commands`` takes of the on-board model after ``x``: its tables, the given
    coefficients at the reference's alpha (``given_rows``) and its geometry."""
    return (*model.table, given_rows(model, alpha_ref_rad), model.cells, model.span_m, model.chord_m,
            model.wing_area_m2, model.aero_ref_from_cg_m, model.nozzles_from_cg_m)


NO_ROWS = np.zeros((0, 0))      # given_rows on tables: none


def given_rows(model: OnboardModel, alpha_ref_rad: float) -> np.ndarray:
    """The coefficients the compiled loop cannot look up itself (a polynomial model's: rows at the
    reference's alpha and 0.5 deg above and below it); none on tables."""
    if model.table[0].shape[0]:
        return NO_ROWS
    return np.array([model.coefficients(math.degrees(a))
                     for a in (alpha_ref_rad, alpha_ref_rad + _DALPHA_RAD, alpha_ref_rad - _DALPHA_RAD)])


def guided_attitude(model: OnboardModel, state: FlightState, reference: Mapping[str, float],
                    params: GuidanceParams, throttle: float = 1.0) -> tuple[float, float, float]:
    """(alpha_c (rad), mu_c (rad), throttle_c): the reference's alpha and mu (``reference``, a
    ``Row`` or any mapping) corrected so that the normal force turns the flight path towards the
    reference's gamma and chi, and its throttle (else ``throttle``) taken back towards its speed
    (``guided_commands``, compiled)."""
    x = StepInput(throttle).fill(state, reference)
    return guided_commands(x, *guidance_arguments(model, x[COMMAND]), params.array)


class GuidedController:
    """A controller whose alpha and mu commands come through the guidance loop (``Controller``).

    Logged extras: the guided commands and the flight-path errors it closes on (deg)."""

    def __init__(self, controller: Controller, params: GuidanceParams, model: OnboardModel):
        """A controller that can run the loop inside its own compiled step (``fold_guidance``: the
        DI) is given it there, when ``model`` is its own; any other is wrapped."""
        self.controller, self.params, self.model = controller, params, model
        fold = getattr(controller, "fold_guidance", None)
        self.folded = fold is not None and getattr(controller, "model", None) is model and fold(params)
        # the throttle of the controller it wraps where the reference gives none
        self._input = StepInput(getattr(getattr(controller, "params", None), "throttle", 1.0))
        self._array = params.array
        if self.folded:         # the controller's own step is the loop's: called without this layer
            self.step = controller.step

    def reset(self, initial_state: FlightState) -> None:
        self.controller.reset(initial_state)

    def effector_fault(self, name: str, pinned_rad: float | None = None, effectiveness: float = 1.0) -> None:
        """A known fault, told to the controller the loop commands."""
        self.controller.effector_fault(name, pinned_rad, effectiveness)

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        reference = as_row(reference)
        x = self._input.fill(state, reference)
        alpha_c, mu_c, throttle_c = guided_commands(x, *guidance_arguments(self.model, x[COMMAND]), self._array)
        own = np.empty(len(EXTRAS))
        record_guidance(x, alpha_c, mu_c, own)
        # the reference with the guided commands: the throttle appended where it gives none
        names, i_alpha, i_mu, i_throttle = _guided_names(reference.names)
        values = [*reference.values, throttle_c][:len(names)]
        values[i_alpha], values[i_mu], values[i_throttle] = alpha_c, mu_c, throttle_c
        cmd = self.controller.step(t_s, state, Row(names, values))
        given = cmd.extras
        if type(given) is Row:      # the controller's row and the loop's four, as one row
            extras = Row(_joined_names(given.names), np.concatenate((given.values, own)))
        else:
            extras = {**given, **dict(zip(EXTRAS, own.tolist()))}
        return EffectorCommands(cmd.commands, cmd.throttle, extras)


EXTRAS = ("alpha_guided_deg", "mu_guided_deg", "gamma_error_deg", "chi_error_deg")   # the loop's logged extras


@functools.lru_cache(maxsize=16)
def _guided_names(names: tuple[str, ...]) -> tuple[tuple[str, ...], int, int, int]:
    """(the names of the reference row the loop hands its controller: ``names``, and the throttle
    where they have none; the positions of alpha, mu and the throttle in it): one tuple object
    per reference, so that the controller maps it to its input once."""
    guided = names if "throttle" in names else (*names, "throttle")
    return guided, guided.index("alpha_rad"), guided.index("mu_rad"), guided.index("throttle")


@functools.lru_cache(maxsize=16)
def _joined_names(names: tuple[str, ...]) -> tuple[str, ...]:
    """The controller's extras followed by the loop's: one tuple object per controller, as the
    simulation's log row expects of a ``Row``."""
    return (*names, *EXTRAS)
