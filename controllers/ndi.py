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
from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from aircraft.effectors import EffectorTable
from aircraft.errors import InputError, did_you_mean
from aircraft.model import LIMIT_SETS, Airframe, read_aero
from aircraft.units import wrap_rad
from controllers import authority, inner, outer
from controllers.allocation import (ALLOCATORS, aileron_rolls, allocate, equivalent_aileron_limit, position_bounds,
                                    rate_bounds, rate_limits)
from controllers.onboard import OnboardModel, evaluate, positions
from controllers.registry import ControllerContext, ControllerType
from controllers.types import EffectorCommands, FlightState

AILERON_MODES = ("unconstrained", "constrained")
AILERON_LIMITS = ("total-equivalent", "surface")
# "fixed": the desired-rate clips alpha_dot_max_dps, mu_dot_max_dps alone; "actuators": also the
# rate from which the effectors can stop the aircraft on its command (controllers.authority)
COMMAND_LIMITS = ("fixed", "actuators")
COMMANDS = ("alpha_rad", "beta_rad", "mu_rad")
FEEDFORWARD = ("alpha_dot_rps", "beta_dot_rps", "mu_dot_rps")
_GAIN_KEYS = ("k_p", "k_q", "k_r", "k_alpha", "k_beta", "k_mu")
_MAX_GAIN_PER_S = 1000.0
_RATE_CLIP_KEYS = ("alpha_dot_max_dps", "mu_dot_max_dps")


@dataclass(frozen=True)
class NDIParams:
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

    k_p: float = 30.0
    k_q: float = 30.0
    k_r: float = 30.0
    k_alpha: float = 7.0
    k_beta: float = 7.0
    k_mu: float = 7.0
    alpha_dot_max_dps: float = math.inf   # clip of the desired alpha_dot (not in the paper)
    mu_dot_max_dps: float = math.inf      # clip of the desired mu_dot (not in the paper)
    allocator: str = "daisy-chain"
    roll_vectoring: bool = False
    aileron: str = "unconstrained"
    aileron_limit: str = "total-equivalent"
    limit_set: str | None = None
    model_aero: str | None = None   # aero XML for the on-board model instead of the plant's (mismatch)
    throttle: float = 1.0           # unless the reference gives it (the paper's assumption 4)
    command_limit: str = "fixed"    # "actuators": desired alpha/mu rates bounded by the effectors' authority
    command_margin: float = 0.6     # the fraction of the stopping rate the "actuators" limit allows
    feedforward: bool = False       # the reference's alpha_dot, beta_dot, mu_dot added to the desired rates

    @property
    def resolved_limit_set(self) -> str:
        if self.limit_set is not None:
            return self.limit_set
        return "paper-free-aileron" if self.aileron == "unconstrained" else "paper"

    @classmethod
    def preset(cls, name: str) -> NDIParams:
        """The paper's gain sets (section 5): "unconstrained" 30 / 7, "constrained" 30 / 5."""
        return PRESETS[name]

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, object], source: str,
                     effectors: EffectorTable | None = None) -> NDIParams:
        """Parameters from a scenario's ``[controller]`` keys (other than ``type``), starting from
        the preset of its ``aileron`` mode. Bad input raises ``InputError`` naming ``source`` and
        the key."""
        where = f"{source}: [controller]"
        known = {f.name for f in fields(cls)}
        for key in mapping:
            if key not in known:
                raise InputError(f"{where} unknown key {key!r}{did_you_mean(key, sorted(known), cutoff=0.6)}; "
                                 f"expected one of {', '.join(sorted(known))}")
        aileron = _choice(mapping, "aileron", AILERON_MODES, where, PRESETS["unconstrained"].aileron)
        values: dict[str, object] = {"aileron": aileron}
        for key in _GAIN_KEYS:
            if key in mapping:
                values[key] = _positive(mapping[key], key, where, _MAX_GAIN_PER_S, "1/s")
        for key in _RATE_CLIP_KEYS:
            if key in mapping:
                values[key] = _positive(mapping[key], key, where, math.inf, "deg/s")
        if "feedforward" in mapping:
            if not isinstance(mapping["feedforward"], bool):
                raise InputError(f"{where} feedforward must be true or false, got {mapping['feedforward']!r}")
            values["feedforward"] = mapping["feedforward"]
        if "command_limit" in mapping:
            values["command_limit"] = _choice(mapping, "command_limit", COMMAND_LIMITS, where, None)
        if "command_margin" in mapping:
            values["command_margin"] = _positive(mapping["command_margin"], "command_margin", where, 1.0, "fraction")
        if "throttle" in mapping:
            value = mapping["throttle"]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
                raise InputError(f"{where} throttle must be a number in [0, 1], got {value!r}")
            values["throttle"] = float(value)
        if "allocator" in mapping:
            values["allocator"] = _choice(mapping, "allocator", tuple(ALLOCATORS), where, None)
        if "aileron_limit" in mapping:
            values["aileron_limit"] = _choice(mapping, "aileron_limit", AILERON_LIMITS, where, None)
        if "limit_set" in mapping:
            values["limit_set"] = _choice(mapping, "limit_set", LIMIT_SETS, where, None)
        if "roll_vectoring" in mapping:
            if not isinstance(mapping["roll_vectoring"], bool):
                raise InputError(f"{where} roll_vectoring must be true or false, "
                                 f"got {type(mapping['roll_vectoring']).__name__} {mapping['roll_vectoring']!r}")
            values["roll_vectoring"] = mapping["roll_vectoring"]
        if "model_aero" in mapping:
            if not isinstance(mapping["model_aero"], str):
                raise InputError(f"{where} model_aero must be a path (string), got {mapping['model_aero']!r}")
            path = Path(source).parent / mapping["model_aero"]
            if not path.is_file():
                raise InputError(f"{where} model_aero: file not found: {path}")
            values["model_aero"] = str(path.resolve())
        return replace(PRESETS[aileron], **values)

    @staticmethod
    def describe() -> list[str]:
        """One help line per key: what it expects and its default."""
        u, c = PRESETS["unconstrained"], PRESETS["constrained"]
        lines = [f"aileron            one of {', '.join(map(repr, AILERON_MODES))} (the paper's presets); "
                 f"default {u.aileron!r}"]
        for key in _GAIN_KEYS:
            lines.append(f"{key:18s} a gain in (0, {_MAX_GAIN_PER_S:g}] 1/s; default {getattr(u, key):g} "
                         f"(constrained: {getattr(c, key):g})")
        for key in _RATE_CLIP_KEYS:
            lines.append(f"{key:18s} a clip in (0, inf] deg/s of the desired rate; default inf (none)")
        lines += [f"allocator          one of {', '.join(map(repr, ALLOCATORS))}; default {u.allocator!r}",
                  f"roll_vectoring     true or false (differential nozzle pitch); default {u.roll_vectoring}",
                  f"aileron_limit      one of {', '.join(map(repr, AILERON_LIMITS))} (what a constrained aileron "
                  f"limits); default {u.aileron_limit!r}",
                  f"limit_set          one of {', '.join(map(repr, LIMIT_SETS))}; default 'paper-free-aileron' "
                  f"(unconstrained), 'paper' (constrained)",
                  "model_aero         an aero XML for the on-board model (model mismatch); default the plant's",
                  f"throttle           a number in [0, 1] unless the reference gives it; default {u.throttle:g}",
                  f"command_limit      one of {', '.join(map(repr, COMMAND_LIMITS))}: 'actuators' bounds the desired "
                  f"alpha_dot, mu_dot by the rate the effectors' position and rate limits can stop; default "
                  f"{u.command_limit!r}",
                  f"command_margin     a fraction in (0, 1] of that stopping rate; default {u.command_margin:g}",
                  f"feedforward        true or false: the reference's alpha_dot, beta_dot, mu_dot added to the "
                  f"desired rates; default {u.feedforward}"]
        return lines


def _positive(value: object, key: str, where: str, upper: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where} {key} must be a number ({unit}), got {type(value).__name__} {value!r}")
    if not 0.0 < value <= upper:
        raise InputError(f"{where} {key} must be > 0 and <= {upper:g} ({unit}), got {value!r}")
    return float(value)


def _choice(mapping: Mapping[str, object], key: str, allowed: tuple[str, ...], where: str,
            default: str | None) -> str | None:
    value = mapping.get(key, default)
    if value not in allowed:
        raise InputError(f"{where} {key} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value


PRESETS = {
    "unconstrained": NDIParams(),
    "constrained": NDIParams(k_alpha=5.0, k_beta=5.0, k_mu=5.0, aileron="constrained"),
}

_EXTRA_KEYS = ("p_cmd_dps", "q_cmd_dps", "r_cmd_dps", "l_req_nm", "m_req_nm", "n_req_nm",
               "l_ach_nm", "m_ach_nm", "n_ach_nm", "alpha_ref_deg", "beta_ref_deg", "mu_ref_deg")


class NDIController:
    """Two-time-scale dynamic inversion (``controllers.types.Controller``).

    Holds only what must persist between steps: the WLS active set (warm start), the previous
    command and its time. The WLS rate box is centred on the previous command, not on the
    measured positions: the actuators lag their command (first order, 30-40 rad/s), and a box
    around the position would hold them to a fraction of their rate limit.
    Extras: commanded rates, required and achieved (model) moments, the reference, every
    command in degrees (``<effector>_cmd_deg``), the total equivalent aileron of the command
    (``aileron_equiv_cmd_deg``, the paper's delta_a; NaN where the aileron has no roll authority,
    ``controllers.allocation.aileron_rolls``) and saturation flags, 1.0 when an effector is
    commanded to a position limit (``sat_aileron``: the surface or, when it is limited, the total
    equivalent aileron; ``sat_tv_pitch``: either nozzle; ``sat_tv_roll``: either nozzle with roll
    vectoring on).
    """

    def __init__(self, params: NDIParams, airframe: Airframe, aero_scale: Mapping[str, float] | None = None):
        """``aero_scale`` ({coefficient: factor}) multiplies the on-board model's coefficients:
        its errors, in an uncertainty study; the plant is not changed."""
        self.params = params
        aero = read_aero(params.model_aero) if params.model_aero is not None else airframe.aero
        if aero_scale:
            aero = aero.scaled(aero_scale)
        self.model = OnboardModel.from_airframe(airframe, aero)
        self.effectors = airframe.effectors
        self._extra_keys = (*_EXTRA_KEYS, *(f"{c.name}_cmd_deg" for c in self.effectors.channels),
                            "aileron_equiv_cmd_deg")
        self._allocator = ALLOCATORS[params.allocator]
        self.limits = airframe.limit_sets[params.resolved_limit_set]
        self._position_bounds = position_bounds(self.limits, self.effectors)
        self._rates = rate_limits(self.limits, self.effectors)
        self._limit_equivalent_aileron = params.aileron == "constrained" and params.aileron_limit == "total-equivalent"
        self._outer_gains = (params.k_alpha, params.k_beta, params.k_mu)
        self._inner_gains = (params.k_p, params.k_q, params.k_r)
        self._max_wind_rates = tuple(map(math.radians, (params.alpha_dot_max_dps, math.inf, params.mu_dot_max_dps)))
        self._previous: tuple[float, np.ndarray, list[float]] | None = None   # time, active set, command
        self._limit_by_actuators = params.command_limit == "actuators"

    def reset(self, initial_state: FlightState) -> None:
        self._previous = None

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        command = (reference["alpha_rad"], reference.get("beta_rad", 0.0), reference["mu_rad"])
        u_now = positions(state)
        point_now = evaluate(self.model, state, u_now)
        max_rates = self._max_wind_rates
        if self._limit_by_actuators:
            box = self._position_bounds
            pitch, roll = authority.attainable(point_now.effectiveness, self.model.inertia_kgm2, u_now, box.lower,
                                               box.upper, self._rates, state.alpha_rad)
            by_actuators = authority.wind_rate_bounds(pitch, roll, command[0] - state.alpha_rad,
                                                      wrap_rad(command[2] - state.mu_rad), self.params.command_margin)
            max_rates = tuple(map(min, max_rates, by_actuators))
        feedforward = tuple(reference.get(key, 0.0) for key in FEEDFORWARD) if self.params.feedforward else None
        rates_cmd = outer.commanded_rates(state, point_now, command, self._outer_gains, max_rates, feedforward)
        omega = (state.p_rps, state.q_rps, state.r_rps)
        moment_req = inner.required_moments(self.model.inertia_rows, omega, rates_cmd, self._inner_gains)

        surface_roll = point_now.surface_derivatives[3, :3].tolist()
        rolls = aileron_rolls(surface_roll)
        equivalent = equivalent_aileron_limit(surface_roll, self.limits.aileron.min_rad, self.limits.aileron.max_rad)
        limit = equivalent if self._limit_equivalent_aileron else None
        bounds, active = self._position_bounds, None
        if self._previous is not None:
            t_prev, active, u_prev = self._previous
            if self._allocator.rate_box and t_s > t_prev:
                bounds = rate_bounds(bounds, self._rates, u_prev, t_s - t_prev)
        result = allocate(self.model, state, moment_req, bounds, self.params.allocator,
                          self.params.roll_vectoring, u_now, point_now, active, limit=limit)
        u = result.u.tolist()
        self._previous = (t_s, result.active, u)

        commanded = self.effectors.channels_from_positions(u)
        sl, sr, ail, rud, nl, nr, yaw = self._position_bounds.at_bound(u).tolist()
        extras = dict(zip(self._extra_keys, (*map(math.degrees, rates_cmd), *moment_req, *result.moment_nm,
                                        *map(math.degrees, command), *map(math.degrees, commanded),
                                        math.degrees(equivalent.value(u)) if rolls else math.nan)))
        ail = ail or (limit is not None and rolls and limit.at_bound(u))
        extras.update(sat_stab=float(sl or sr), sat_aileron=float(ail), sat_rudder=float(rud),
                      sat_tv_pitch=float(nl or nr), sat_tv_yaw=float(yaw),
                      sat_tv_roll=float(self.params.roll_vectoring and (nl or nr)))
        return EffectorCommands(commanded, reference.get("throttle", self.params.throttle), extras)


def _build(params: NDIParams, context: ControllerContext) -> NDIController:
    return NDIController(params, context.airframe(), aero_scale=context.model_factors)


def _channels(params: NDIParams) -> tuple[str, ...]:
    return (*COMMANDS, *(FEEDFORWARD if params.feedforward else ()))


CONTROLLER_TYPE = ControllerType("ndi", NDIParams, _build, needs_reference=True,
                                 limit_set=lambda params: params.resolved_limit_set, uncertain=True,
                                 summary="the paper's two-time-scale dynamic inversion with allocation",
                                 channels=_channels)
