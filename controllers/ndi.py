"""The paper's two-time-scale dynamic-inversion controller (section 4) with control allocation.

Outer loop (``controllers.outer``): alpha, beta, mu -> commanded body rates (eq. 27-28).
Inner loop (``controllers.inner``): body rates -> required moments (eq. 20-24).
Allocation (``controllers.allocation``): moments -> effector positions (eq. 25), by a registered
allocator (``controllers.allocation.ALLOCATORS``). The commands (alpha, mu, and beta and throttle
when the reference gives them) come from the reference at each step; without them beta_c = 0 (the
Herbst manoeuvre) and the throttle is ``throttle`` (1, maximum afterburner: the paper's
assumption 4).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from aircraft.model import Airframe
from controllers import inner
from controllers.allocation import MAX_WLS_ITERATIONS, Bounds
from controllers.compiled import entry, jit, record
from controllers.guidance import EXTRAS as GUIDANCE_EXTRAS
from controllers.guidance import N_PARAMS as GUIDANCE_PARAMS
from controllers.guidance import NO_ROWS, GuidanceParams, given_rows, guided_commands, record_guidance
from controllers.inversion import (AILERON_LIMITS, AILERON_MODES, ALPHA, BETA, COMMAND, P_RPS, POSITIONS, Q_RPS,
                                   QBAR, R_RPS, REFERENCE_SLOTS, THROTTLE, THRUST, V_MPS, InversionController,
                                   InversionParams, StepInput, allocation_step, fill_input, outer_step,
                                   record_commands, reference_channels)
from controllers.onboard import EFFECTORS, _loads, coefficients_at
from controllers.registry import ControllerContext, ControllerType
from controllers.types import EffectorCommands, FlightState, Row

__all__ = ["AILERON_LIMITS", "AILERON_MODES", "NDIController", "NDIParams", "PRESETS", "CONTROLLER_TYPE"]


@dataclass(frozen=True)
class NDIParams(InversionParams):
    """Gains (1/s), desired-rate clips (deg/s), allocator and modes of the controller.

    ``aileron`` "unconstrained" or "constrained" (eq. 26) chooses the paper's gain set and, unless
    ``limit_set`` is given, the limit set: "paper-free-aileron" or "paper". When constrained,
    ``aileron_limit`` says what the limit set's aileron limits (eq. 26: +-24 deg) bind:
    "total-equivalent" (the paper's delta_a, section 4.1: the aileron and the differential
    stabilator together, by their rolling moment, see
    ``controllers.allocation.equivalent_aileron_limit``) or "surface" (the aileron surface alone,
    leaving the differential stabilator free); unconstrained, it has no effect. The field defaults
    are the "unconstrained" preset. ``model_aero`` (a path, relative to the scenario file's folder
    in a mapping) makes the on-board model read another aerodynamics file than the plant flies.
    """

    @classmethod
    def presets(cls) -> Mapping[str, NDIParams]:
        return PRESETS


PRESETS = {
    "unconstrained": NDIParams(),
    "constrained": NDIParams(k_alpha=5.0, k_beta=5.0, k_mu=5.0, aileron="constrained"),
}

_EXTRA_KEYS = ("p_cmd_dps", "q_cmd_dps", "r_cmd_dps", "l_req_nm", "m_req_nm", "n_req_nm",
               "l_ach_nm", "m_ach_nm", "n_ach_nm", "alpha_ref_deg", "beta_ref_deg", "mu_ref_deg")


class NDIController(InversionController):
    """Two-time-scale dynamic inversion (``controllers.types.Controller``).

    Holds only what must persist between steps: the WLS active set (warm start), the previous
    command and its time. The WLS rate box is centred on the previous command, not on the
    measured positions: the actuators lag their command (first order, 30-40 rad/s), and a box
    around the position would hold them to a fraction of their rate limit.
    Extras: commanded rates, required and achieved (model) moments, the reference, every
    command in degrees (``<effector>_cmd_deg``), the total equivalent aileron of the command
    (``aileron_equiv_cmd_deg``, the paper's delta_a; NaN where the aileron has no roll authority,
    ``controllers.allocation.rolls``) and saturation flags, 1.0 when an effector is
    commanded to a position limit (``sat_aileron``: the surface or, when it is limited, the total
    equivalent aileron; ``sat_tv_pitch``: either nozzle; ``sat_tv_roll``: either nozzle with roll
    vectoring on). A step is one compiled call, ``ndi_step``, the table look-up included and, when
    folded in (``fold_guidance``), the guidance loop.
    """

    def __init__(self, params: NDIParams, airframe: Airframe, dt_s: float,
                 aero_scale: Mapping[str, float] | None = None):
        """``dt_s`` is the controller period (s); ``aero_scale`` ({coefficient: factor})
        multiplies the on-board model's coefficients: its errors, in an uncertainty study; the
        plant is not changed."""
        super().__init__(params, airframe, dt_s, aero_scale)
        self.extra_keys = (*_EXTRA_KEYS, *self.allocation_limits.extra_keys)
        self._input = StepInput(params.throttle)
        self._n_channels = len(self.effectors.channels)
        model, outer, limits = self.model, self.outer, self.allocation_limits
        self._looks_up = model.table[0].shape[0] > 0
        self._model = (*model.table, model.cells, model.aero_ref_from_cg_m, model.nozzles_from_cg_m,
                       model.inertia_kgm2, model.inverse_inertia)
        w_v, w_u, wls_gamma = self._wls
        self._scalars = np.array([model.span_m, model.chord_m, model.wing_area_m2, outer.margin,
                                  self.limits.aileron.min_rad, self.limits.aileron.max_rad, wls_gamma])
        self._gains = np.concatenate((*outer.arrays, self._inner_gains, np.zeros(GUIDANCE_PARAMS)))
        self._flags = np.array([outer.by_actuators, outer.feedforward, outer.integrates,
                                limits.limit_equivalent_aileron, limits.allocator.code, limits.allocator.rate_box,
                                params.roll_vectoring, False], dtype=np.int64)
        self._commands = np.empty(self._n_channels)       # ndi_step writes the channel commands here
        # a polynomial model's coefficients, which the compiled step cannot look up: at the state's
        # alpha and the guidance loop's three (``ndi_step``'s ``given``); none on tables
        self._given = NO_ROWS if self._looks_up else np.zeros((4, len(model.aero.names)))
        self._fixed = (limits.rate_array, self._column_scale, w_v, w_u, self.memory, self.active, *limits.mix,
                       self._commands, self._input.array, self._given)
        self._n_extras = len(self.extra_keys)
        self._params_for: Bounds | None = None

    def fold_guidance(self, params: GuidanceParams) -> bool:
        """Run the guidance loop ``params`` inside the compiled step (``guided_commands`` on the
        reference before the outer loop; its extras, ``controllers.guidance.EXTRAS``, after the
        DI's): a guided step is one compiled call. True: folded; False: a loop is folded in
        already (another loop around it is then a wrapper)."""
        if self._flags[GUIDED]:
            return False
        self._gains[GUIDANCE:] = params.array
        self._flags[GUIDED] = True
        self.extra_keys = (*self.extra_keys, *GUIDANCE_EXTRAS)
        self._n_extras = len(self.extra_keys)
        return True

    def _fill_given(self, state: FlightState, reference: Mapping[str, float]) -> None:
        """The coefficients of a polynomial model that the compiled step cannot look up itself
        (``ndi_step``'s ``given``), written into ``self._given``."""
        self._given[0] = self.model.coefficients(math.degrees(state.alpha_rad))
        if self._flags[GUIDED]:
            self._given[1:] = given_rows(self.model, reference["alpha_rad"])

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        limits = self.allocation_limits
        if limits.position is not self._params_for:     # the first step, or a fault or a reset since the last
            self._params_for = limits.position
            self.step_params = step_params(*self._model, *limits.arrays(), *self._fixed, self._scalars, self._gains,
                                           self._flags)
        extras = np.empty(self._n_extras)
        if not self._looks_up:
            self._fill_given(state, reference)
        # every argument is built here with the signature's types (the adapter's FlightState):
        # called past numba's dispatch
        status = _ndi_step(t_s, state, self._input.reference(reference), self.step_params, extras)
        if status:
            if status == _SINGULAR:
                raise np.linalg.LinAlgError("commanded_rates: c(x) of eq. 28 is singular")
            raise RuntimeError(f"WLS active-set allocation did not converge in {MAX_WLS_ITERATIONS} iterations")
        return _new_tuple(EffectorCommands, (tuple(self._commands.tolist()), self._input.array.item(THROTTLE),
                                             Row(self.extra_keys, extras)))    # without the NamedTuple's __new__


_SINGULAR, _NOT_CONVERGED = 1, 2      # what ndi_step returns when it fails (0: a command)

# ndi_step's fixed parameters: the on-board model's tables and geometry, the position box, the
# allocation's rate limits, known losses, weights and channel mix, what the controller remembers
# between steps (``memory``, ``active``: written in place), the channel commands the step writes
# (``commands``: read by ``NDIController.step``), the inputs refilled every step (``x``, the
# ``StepInput`` vector, by the step itself; ``given``, a polynomial model's coefficients, by the
# controller) and three arrays
# of the rest, set once:
# ``scalars`` (floats), ``gains`` (the outer loop's gains, clips and integral gains, the inner
# loop's gains, three each, and the guidance loop's ``GuidanceParams.array``) and ``flags``
# (integers: booleans and the allocator's code). One argument, where each array would cost a
# compiled call from Python its own type check (about 60 ns an argument).
StepParams = record("StepParams", __name__, (
    ("breakpoints_deg", "f8[:]"), ("values", "f8[:, :]"), ("slopes", "f8[:, :]"), ("cells", "i8[:]"),
    ("ref_arm", "f8[:]"), ("nozzle_arms", "f8[:, :]"), ("inertia", "f8[:, :]"), ("inverse_inertia", "f8[:, :]"),
    ("lower", "f8[:]"), ("upper", "f8[:]"), ("rate_limits", "f8[:]"), ("column_scale", "f8[:]"), ("w_v", "f8[:]"),
    ("w_u", "f8[:]"), ("memory", "f8[:]"), ("active", "i8[:]"), ("mix_weights", "f8[:, :]"), ("mix_direct", "i8[:]"),
    ("commands", "f8[:]"), ("x", "f8[:]"), ("given", "f8[:, :]"), ("scalars", "f8[:]"), ("gains", "f8[:]"),
    ("flags", "i8[:]")))
SPAN, CHORD, AREA, MARGIN, AILERON_MIN, AILERON_MAX, WLS_GAMMA = range(7)
OUTER_GAINS, CLIPS, INTEGRAL_GAINS, INNER_GAINS, GUIDANCE = 0, 3, 6, 9, 12
BY_ACTUATORS, FEEDFORWARD, INTEGRATES, LIMIT_EQUIVALENT_AILERON, ALLOCATOR, RATE_LIMITED, ROLL_VECTORING, GUIDED = (
    range(8))


@jit(StepParams.signature)
def step_params(breakpoints_deg, values, slopes, cells, ref_arm, nozzle_arms, inertia, inverse_inertia, lower, upper,
                rate_limits, column_scale, w_v, w_u, memory, active, mix_weights, mix_direct, commands, x, given,
                scalars, gains, flags):
    """The ``StepParams`` of these arrays (compiled: a structref that refers to them)."""
    return StepParams(breakpoints_deg, values, slopes, cells, ref_arm, nozzle_arms, inertia, inverse_inertia, lower,
                      upper, rate_limits, column_scale, w_v, w_u, memory, active, mix_weights, mix_direct, commands,
                      x, given, scalars, gains, flags)


@jit(f"(f8, FlightState, UniTuple(f8, {len(REFERENCE_SLOTS)}), StepParams, f8[:])")
def ndi_step(t_s: float, state, reference, params, extras) -> int:
    """One step of ``NDIController`` at ``state`` (a ``FlightState``) on the reference's values
    ``reference`` (``StepInput.reference``), filled into the input vector ``params.x``
    (``fill_input``): the aero
    coefficients at its alpha (``coefficients_at``: the tables, or row 0 of ``params.given``), with the
    flag GUIDED the guidance loop's commands in place of the reference's alpha, mu and throttle
    (``guidance.guided_commands``, rows 1 to 3 of ``given``), the on-board model at the measured
    positions (``_loads``), the outer loop (``outer_step``), the inner loop
    (``inner.required_moments``), the allocation (``allocation_step``) and the logged commands
    (``record_commands``); the fixed parameters in ``params`` (``StepParams``; its ``scalars``,
    ``gains`` and ``flags`` indexed by SPAN...).
    Writes the channel commands into ``params.commands`` and the extras (``NDIController.extra_keys``;
    the guidance loop's last) into ``extras``; returns 0, or _SINGULAR or _NOT_CONVERGED (then
    neither is written)."""
    x, given = params.x, params.given
    fill_input(x, state, reference)
    scalars, gains, flags, memory, active = params.scalars, params.gains, params.flags, params.memory, params.active
    span_m, chord_m, wing_area_m2 = scalars[SPAN], scalars[CHORD], scalars[AREA]
    guided, limit_equivalent_aileron, roll_vectoring = flags[GUIDED] != 0, flags[LIMIT_EQUIVALENT_AILERON] != 0, (
        flags[ROLL_VECTORING] != 0)
    table = coefficients_at(params.breakpoints_deg, params.values, params.slopes, given, 0, math.degrees(x[ALPHA]))
    if guided:
        x[COMMAND], x[COMMAND + 2], x[THROTTLE] = guided_commands(
            x, params.breakpoints_deg, params.values, params.slopes, given[1:], params.cells, span_m, chord_m,
            wing_area_m2, params.ref_arm, params.nozzle_arms, gains[GUIDANCE:])
    u_now = x[POSITIONS:POSITIONS + len(EFFECTORS)]         # a view: nothing writes the positions
    (_, force_wind_n, force_wind_rate, body_from_wind, thrust_body_n, moment_nm, effectiveness,
     surface_derivatives) = _loads(table, params.cells, span_m, chord_m, wing_area_m2, params.ref_arm,
                                   params.nozzle_arms, x[V_MPS], x[ALPHA], x[BETA], x[P_RPS], x[Q_RPS], x[R_RPS],
                                   x[QBAR], x[THRUST], x[THRUST + 1], u_now)
    command, rates, ok = outer_step(x, effectiveness, params.inverse_inertia, u_now, params.lower, params.upper,
                                    params.rate_limits, force_wind_n, body_from_wind, thrust_body_n, force_wind_rate,
                                    gains[OUTER_GAINS:CLIPS], gains[CLIPS:INTEGRAL_GAINS],
                                    gains[INTEGRAL_GAINS:INNER_GAINS], flags[BY_ACTUATORS] != 0, scalars[MARGIN],
                                    flags[FEEDFORWARD] != 0, flags[INTEGRATES] != 0, memory)
    if not ok:
        return _SINGULAR
    inertia = params.inertia
    inertia_rows = ((inertia[0, 0], inertia[0, 1], inertia[0, 2]), (inertia[1, 0], inertia[1, 1], inertia[1, 2]),
                    (inertia[2, 0], inertia[2, 1], inertia[2, 2]))
    moment_req = inner.required_moments(inertia_rows, (x[P_RPS], x[Q_RPS], x[R_RPS]), (rates[0], rates[1], rates[2]),
                                        (gains[INNER_GAINS], gains[INNER_GAINS + 1], gains[INNER_GAINS + 2]))
    required = np.array([moment_req[0], moment_req[1], moment_req[2]])
    u, achieved, rolls, row, row_lower, row_upper, converged = allocation_step(
        t_s, effectiveness, surface_derivatives, moment_nm, required, u_now, params.lower, params.upper,
        params.rate_limits, params.column_scale, scalars[AILERON_MIN], scalars[AILERON_MAX], limit_equivalent_aileron,
        flags[ALLOCATOR], flags[RATE_LIMITED] != 0, roll_vectoring, params.w_v, params.w_u, scalars[WLS_GAMMA],
        memory, active)
    if not converged:
        return _NOT_CONVERGED
    for i in range(3):
        extras[i] = math.degrees(rates[i])
        extras[3 + i] = required[i]
        extras[6 + i] = achieved[i]
        extras[9 + i] = math.degrees(x[COMMAND + i])
    record_commands(u, params.lower, params.upper, rolls, row, limit_equivalent_aileron, row_lower, row_upper,
                    roll_vectoring, params.mix_weights, params.mix_direct, params.commands, extras[len(_EXTRA_KEYS):])
    if guided:
        record_guidance(x, x[COMMAND], x[COMMAND + 2], extras[extras.shape[0] - len(GUIDANCE_EXTRAS):])
    return 0


_ndi_step = entry(ndi_step)
_new_tuple = tuple.__new__


def _build(params: NDIParams, context: ControllerContext) -> NDIController:
    return NDIController(params, context.airframe(), context.dt_s, aero_scale=context.model_factors)


CONTROLLER_TYPE = ControllerType("ndi", NDIParams, _build, needs_reference=True,
                                 limit_set=lambda params: params.resolved_limit_set, uncertain=True,
                                 summary="the paper's two-time-scale dynamic inversion with allocation",
                                 channels=reference_channels)
