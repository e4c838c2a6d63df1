"""What the inversion controllers (``controllers.ndi``, ``controllers.indi``) share: the keys of
their parameters and how they are read, the on-board model, and the allocation's limits and
logged commands.

* Parameters: the gains (``k_p, k_q, k_r`` inner, ``k_alpha, k_beta, k_mu`` outer, 1/s), the clips
  of the desired alpha_dot and mu_dot, the allocator, roll vectoring, the aileron mode and what a
  constrained aileron limits, the limit set, an on-board aero file and the throttle.
  ``inversion_values`` validates them from a scenario's ``[controller]`` mapping, ``describe_lines``
  gives their help lines.
* ``onboard_model``: the airframe's on-board model, reading ``model_aero`` instead of the plant's
  aerodynamics when given and scaled by the drawn errors.
* ``AllocationLimits``: the position box, the WLS rate box, the total equivalent aileron limit and
  the logged commands and saturation flags of one allocation.
* ``OuterLoop``: the commands from the reference and the commanded body rates (eq. 27-28) with
  the desired rates clipped, bounded by the effectors' authority (``command_limit``) and the
  reference's own rates fed forward (``feedforward``).
"""

from __future__ import annotations

import math
import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from aircraft.effectors import EffectorTable
from aircraft.errors import InputError, reject_unknown_keys
from aircraft.model import LIMIT_SETS, Airframe, Limits, read_aero
from controllers.allocation import (ALLOCATORS, MAX_WLS_ITERATIONS, Allocator, Bounds, RowLimit, WLSWeights,
                                    equivalent_aileron, linearised_allocation, position_bounds, rate_box, rate_limits,
                                    variable_weights, wls_row_weights)
from controllers import activeset, authority, outer
from controllers.activeset import on_bound
from controllers.compiled import entry, jit, named_tuple, wrap_rad
from controllers.onboard import EFFECTORS, ModelPoint, OnboardModel
from controllers.types import FlightState, as_row

AILERON_MODES = ("unconstrained", "constrained")
AILERON_LIMITS = ("total-equivalent", "surface")
GAIN_KEYS = ("k_p", "k_q", "k_r", "k_alpha", "k_beta", "k_mu")
INTEGRAL_KEYS = ("ki_alpha", "ki_beta", "ki_mu")       # 1/s^2, 0 = off
INTEGRAL_MAX_RPS = math.radians(10.0)      # the largest rate error the integrators may take out
MAX_GAIN_PER_S = 1000.0
RATE_CLIP_KEYS = ("alpha_dot_max_dps", "mu_dot_max_dps")
# "fixed": the desired-rate clips alone; "actuators": also the rate from which the effectors can
# stop the aircraft on its command (controllers.authority)
COMMAND_LIMITS = ("fixed", "actuators")
COMMANDS = ("alpha_rad", "beta_rad", "mu_rad")                  # what the outer loop tracks
FEEDFORWARD = ("alpha_dot_rps", "beta_dot_rps", "mu_dot_rps")    # and, fed forward, their rates
SATURATION_FLAGS = ("sat_stab", "sat_aileron", "sat_rudder", "sat_tv_pitch", "sat_tv_yaw", "sat_tv_roll")

# The compiled steps' input vector (``StepInput``): the FlightState's scalars in its field order, the
# two engines' thrust (N), the effector positions (rad, EFFECTORS order), then the reference: the
# commands (COMMANDS, beta 0 where it gives none), the rates fed forward (FEEDFORWARD, 0 where none) and
# the flight path the guidance loop closes on (PATH: gamma, chi, v; 0, 0, NaN where none) and the throttle
# (THROTTLE: the reference's, else the controller's; the guidance loop's speed loop lowers it).
_FIELD = FlightState._fields.index
T_S, V_MPS, ALPHA, BETA, MU, GAMMA, CHI = (_FIELD(f) for f in ("t_s", "v_mps", "alpha_rad", "beta_rad", "mu_rad",
                                                               "gamma_rad", "chi_rad"))
P_RPS, Q_RPS, R_RPS, QBAR, MASS = (_FIELD(f) for f in ("p_rps", "q_rps", "r_rps", "qbar_pa", "mass_kg"))
N_SCALARS = _FIELD("thrust_n")
THRUST = N_SCALARS                        # left, right engine
POSITIONS = THRUST + 2
COMMAND = POSITIONS + len(EFFECTORS)      # alpha_c, beta_c, mu_c
FED = COMMAND + 3                         # the reference's alpha_dot, beta_dot, mu_dot
PATH = FED + 3                            # the reference's gamma, chi, v
THROTTLE = PATH + 3
INPUT_SIZE = THROTTLE + 1
# The reference's part of the vector, from COMMAND on: the channels it is filled from, in its order,
# and the values of those a reference does not give (alpha and mu it must give; the throttle is then
# the controller's, given to ``StepInput``).
REFERENCE_SLOTS = (*COMMANDS, *FEEDFORWARD, "gamma_rad", "chi_rad", "v_mps", "throttle")
ABSENT = {"beta_rad": 0.0, "alpha_dot_rps": 0.0, "beta_dot_rps": 0.0, "mu_dot_rps": 0.0, "gamma_rad": 0.0,
          "chi_rad": 0.0, "v_mps": math.nan}
assert len(REFERENCE_SLOTS) == INPUT_SIZE - COMMAND and REFERENCE_SLOTS[THROTTLE - COMMAND] == "throttle"
# the FlightState the compiled steps take as it is: its scalars, two engines, the on-board model's effectors
named_tuple("FlightState", FlightState, ("f8",) * N_SCALARS + ("UniTuple(f8, 2)", f"UniTuple(f8, {len(EFFECTORS)})"))

# What a controller remembers between compiled steps, one float array (``InversionController.memory``):
# the previous command (flag, time, positions) and the outer loop's fed-forward rates and integrated
# errors (flag, time, three values each).
HAS_PREVIOUS, PREVIOUS_T, PREVIOUS_U = 0, 1, 2
HAS_FED, FED_T, FED_RATES = 9, 10, 11
HAS_INTEGRAL, INTEGRAL_T, INTEGRAL = 14, 15, 16
MEMORY_SIZE = 19



def resolved_limit_set(limit_set: str | None, aileron: str) -> str:
    """The limit set flown: ``limit_set`` if given, else the aileron mode's."""
    if limit_set is not None:
        return limit_set
    return "paper-free-aileron" if aileron == "unconstrained" else "paper"


def positive(value: object, key: str, where: str, upper: float, unit: str) -> float:
    """``value`` as a float in (0, upper], else InputError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where} {key} must be a number ({unit}), got {type(value).__name__} {value!r}")
    if not 0.0 < value <= upper:
        raise InputError(f"{where} {key} must be > 0 and <= {upper:g} ({unit}), got {value!r}")
    return float(value)


def non_negative(value: object, key: str, where: str, upper: float, unit: str) -> float:
    """``value`` as a float in [0, upper], else InputError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= upper:
        raise InputError(f"{where} {key} must be a number >= 0 and <= {upper:g} ({unit}), got {value!r}")
    return float(value)


def choice(mapping: Mapping[str, object], key: str, allowed: tuple[str, ...], where: str,
           default: str | None) -> str | None:
    """``mapping[key]`` (or ``default``) if it is one of ``allowed``, else InputError."""
    value = mapping.get(key, default)
    if value not in allowed:
        raise InputError(f"{where} {key} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value


def inversion_values(mapping: Mapping[str, object], source: str, where: str) -> dict[str, object]:
    """The shared keys of ``mapping`` that are given (all but ``aileron``), validated, as
    {field: value}; ``model_aero`` resolved against the folder of ``source``."""
    values: dict[str, object] = {}
    for key in GAIN_KEYS:
        if key in mapping:
            values[key] = positive(mapping[key], key, where, MAX_GAIN_PER_S, "1/s")
    for key in INTEGRAL_KEYS:
        if key in mapping:
            values[key] = non_negative(mapping[key], key, where, MAX_GAIN_PER_S, "1/s^2")
    for key in RATE_CLIP_KEYS:
        if key in mapping:
            values[key] = positive(mapping[key], key, where, math.inf, "deg/s")
    if "feedforward" in mapping:
        if not isinstance(mapping["feedforward"], bool):
            raise InputError(f"{where} feedforward must be true or false, got {mapping['feedforward']!r}")
        values["feedforward"] = mapping["feedforward"]
    if "command_limit" in mapping:
        values["command_limit"] = choice(mapping, "command_limit", COMMAND_LIMITS, where, None)
    if "command_margin" in mapping:
        values["command_margin"] = positive(mapping["command_margin"], "command_margin", where, 1.0, "fraction")
    if "throttle" in mapping:
        value = mapping["throttle"]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
            raise InputError(f"{where} throttle must be a number in [0, 1], got {value!r}")
        values["throttle"] = float(value)
    if "allocator" in mapping:
        values["allocator"] = choice(mapping, "allocator", tuple(ALLOCATORS), where, None)
    if "aileron_limit" in mapping:
        values["aileron_limit"] = choice(mapping, "aileron_limit", AILERON_LIMITS, where, None)
    if "limit_set" in mapping:
        values["limit_set"] = choice(mapping, "limit_set", LIMIT_SETS, where, None)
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
    return values


def describe_lines(unconstrained: InversionParams, constrained: InversionParams) -> list[str]:
    """Help lines of the shared keys, with the defaults of the two presets."""
    u, c = unconstrained, constrained
    lines = [f"aileron            one of {', '.join(map(repr, AILERON_MODES))} (the paper's presets); "
             f"default {u.aileron!r}"]
    for key in GAIN_KEYS:
        lines.append(f"{key:18s} a gain in (0, {MAX_GAIN_PER_S:g}] 1/s; default {getattr(u, key):g} "
                     f"(constrained: {getattr(c, key):g})")
    for key in INTEGRAL_KEYS:
        lines.append(f"{key:18s} an integral gain in [0, {MAX_GAIN_PER_S:g}] 1/s^2 on the {key[3:]} error (0: none); "
                     f"default {getattr(u, key):g}")
    for key in RATE_CLIP_KEYS:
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
              f"alpha_dot, beta_dot, mu_dot by the rate the effectors' position and rate limits can stop; default "
              f"{u.command_limit!r}",
              f"command_margin     a fraction in (0, 1] of that stopping rate; default {u.command_margin:g}",
              f"feedforward        true or false: the reference's alpha_dot, beta_dot, mu_dot added to the "
              f"desired rates; default {u.feedforward}"]
    return lines


@dataclass(frozen=True)
class InversionParams:
    """The parameters the inversion controllers share (see ``controllers.ndi.NDIParams``): gains
    (1/s), desired-rate clips (deg/s), allocator and modes. A controller's parameters subclass it
    with their presets (``presets()``: "unconstrained" and "constrained") and their own keys
    (``own_values``, ``own_describe``)."""

    k_p: float = 30.0
    k_q: float = 30.0
    k_r: float = 30.0
    k_alpha: float = 7.0
    k_beta: float = 7.0
    k_mu: float = 7.0
    ki_alpha: float = 0.0     # integral gains of the outer loop (not in the paper), 1/s^2
    ki_beta: float = 0.0
    ki_mu: float = 0.0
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
        return resolved_limit_set(self.limit_set, self.aileron)

    @property
    def limits_equivalent_aileron(self) -> bool:
        """Whether the allocation limits the total equivalent aileron (constrained, "total-equivalent")."""
        return self.aileron == "constrained" and self.aileron_limit == "total-equivalent"

    @classmethod
    def presets(cls) -> Mapping[str, InversionParams]:
        """{"unconstrained": ..., "constrained": ...}: the parameters each aileron mode starts from."""
        raise NotImplementedError

    @classmethod
    def preset(cls, name: str) -> InversionParams:
        """The paper's gain sets (section 5): "unconstrained" 30 / 7, "constrained" 30 / 5."""
        return cls.presets()[name]

    @classmethod
    def own_values(cls, mapping: Mapping[str, object], where: str) -> dict[str, object]:
        """The subclass's own keys of ``mapping``, validated (none here)."""
        return {}

    @classmethod
    def own_describe(cls) -> list[str]:
        """Help lines of the subclass's own keys (none here)."""
        return []

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, object], source: str,
                     effectors: EffectorTable | None = None) -> InversionParams:
        """Parameters from a scenario's ``[controller]`` keys (other than ``type``), starting from
        the preset of its ``aileron`` mode. Bad input raises ``InputError`` naming ``source`` and
        the key."""
        where = f"{source}: [controller]"
        presets = cls.presets()
        known = sorted(f.name for f in fields(cls))
        reject_unknown_keys(mapping, known, where, "one of " + ", ".join(known))
        aileron = choice(mapping, "aileron", AILERON_MODES, where, presets["unconstrained"].aileron)
        values: dict[str, object] = {"aileron": aileron, **inversion_values(mapping, source, where),
                                     **cls.own_values(mapping, where)}
        return replace(presets[aileron], **values)

    @classmethod
    def describe(cls) -> list[str]:
        """One help line per key: what it expects and its default."""
        return describe_lines(cls.preset("unconstrained"), cls.preset("constrained")) + cls.own_describe()


def onboard_model(airframe: Airframe, model_aero: str | None,
                  aero_scale: Mapping[str, float] | None = None) -> OnboardModel:
    """The on-board model: the airframe's, with ``model_aero``'s aerodynamics instead of the
    plant's when given, its coefficients multiplied by ``aero_scale`` ({coefficient: factor})."""
    aero = read_aero(model_aero) if model_aero is not None else airframe.aero
    if aero_scale:
        aero = aero.scaled(aero_scale)
    return OnboardModel.from_airframe(airframe, aero)


@dataclass(frozen=True)
class AileronLimit:
    """The total equivalent aileron at one model point: whether the aileron rolls at all, the
    equivalent-aileron row, and the limit the allocation gets (None when it is not limited)."""

    rolls: bool
    equivalent: RowLimit
    limit: RowLimit | None


class AllocationLimits:
    """The limits one inversion controller allocates within, built once from its parameters.

    ``position`` is the position box (a known fault closes an effector's; the compiled
    ``allocation_step`` narrows it, for an allocator with a rate box, to what the rates allow from
    the previous command); ``command_extras`` the logged commands (``<channel>_cmd_deg``), the
    total equivalent aileron of the command (``aileron_equiv_cmd_deg``) and the saturation flags
    (``sat_*``). ``arrays()`` is the box as arrays (lower, upper) for the compiled steps, ``mix``
    the channel mix (``record_commands``).
    """

    def __init__(self, effectors: EffectorTable, limits: Limits, allocator: str, roll_vectoring: bool,
                 limit_equivalent_aileron: bool):
        self.effectors = effectors
        self.limits = limits
        self.allocator: Allocator = ALLOCATORS[allocator]
        self.roll_vectoring = roll_vectoring
        self.position = position_bounds(limits, effectors)
        self.rates = rate_limits(limits, effectors)
        self.rate_array = np.array(self.rates, dtype=float)
        self.limit_equivalent_aileron = limit_equivalent_aileron
        self.extra_keys = (*(f"{c.name}_cmd_deg" for c in effectors.channels), "aileron_equiv_cmd_deg",
                           *SATURATION_FLAGS)
        self.mix = channel_mix(effectors)
        self._box: Bounds | None = None

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """The position box as arrays (lower, upper), rebuilt when a fault has replaced it."""
        if self.position is not self._box:
            self._box = self.position
            self._arrays = np.array(self.position.lower, dtype=float), np.array(self.position.upper, dtype=float)
        return self._arrays

    def command_extras(self, u: Sequence[float], aileron: AileronLimit) -> tuple[tuple[float, ...], dict[str, float]]:
        """The channel commands of the effector positions ``u`` and their logged extras
        (``record_commands``, compiled)."""
        commands, extras = np.empty(len(self.effectors.channels)), np.empty(len(self.extra_keys))
        limit = aileron.equivalent
        record_commands(np.array(u, dtype=float), *self.arrays(), aileron.rolls, np.array(limit.row, dtype=float),
                        self.limit_equivalent_aileron, limit.lower, limit.upper, self.roll_vectoring, *self.mix,
                        commands, extras)
        return tuple(commands.tolist()), dict(zip(self.extra_keys, extras.tolist()))


def channel_mix(effectors: EffectorTable) -> tuple[np.ndarray, np.ndarray]:
    """``effectors.channel_mix`` as arrays: the weights (channel x effector) and, for a channel
    that is one effector at weight 1, that effector's index (else -1)."""
    weights = np.zeros((len(effectors.channel_mix), len(effectors.effectors)))
    direct = np.full(len(effectors.channel_mix), -1, dtype=np.int64)
    for c, terms in enumerate(effectors.channel_mix):
        for j, w in terms:
            weights[c, j] = w
        if len(terms) == 1 and terms[0][1] == 1.0:
            direct[c] = terms[0][0]
    return weights, direct


@jit("(f8[:], f8[:], f8[:], b1, f8[:], b1, f8, f8, b1, f8[:, :], i8[:], f8[:], f8[:])", inline=True)
def record_commands(u, lower, upper, rolls: bool, equivalent_row, limited: bool, limit_lower: float,
                    limit_upper: float, roll_vectoring: bool, mix_weights, mix_direct, commands, extras):
    """The channel commands of the effector positions ``u`` into ``commands`` (the sums of
    ``EffectorTable.channels_from_positions``, in its order), and into ``extras`` the logged ones:
    the commands in degrees, the total equivalent aileron of ``u`` (deg; NaN where the aileron does
    not roll) and the saturation flags (SATURATION_FLAGS: 1.0 where a command rests on the box
    ``lower``..``upper``; the aileron's also on the equivalent-aileron limit when ``limited``;
    ``sat_tv_pitch`` either nozzle; ``sat_tv_roll`` either nozzle with ``roll_vectoring``)."""
    n_channels = commands.shape[0]
    for c in range(n_channels):
        j = mix_direct[c]
        if j >= 0:
            value = u[j]
        else:
            value = 0.0
            for k in range(u.shape[0]):
                if mix_weights[c, k] != 0.0:
                    value += mix_weights[c, k] * u[k]
        commands[c] = value
        extras[c] = math.degrees(value)
    equivalent = activeset.dot(equivalent_row, u)
    extras[n_channels] = math.degrees(equivalent) if rolls else math.nan
    aileron = on_bound(u[2], lower[2], upper[2]) or (limited and rolls and on_bound(equivalent, limit_lower,
                                                                                      limit_upper))
    nozzle = on_bound(u[4], lower[4], upper[4]) or on_bound(u[5], lower[5], upper[5])
    flags = (on_bound(u[0], lower[0], upper[0]) or on_bound(u[1], lower[1], upper[1]), aileron,
             on_bound(u[3], lower[3], upper[3]), nozzle, on_bound(u[6], lower[6], upper[6]), roll_vectoring and nozzle)
    for k in range(6):
        extras[n_channels + 1 + k] = 1.0 if flags[k] else 0.0


class StepInput:
    """The input vector of the compiled steps (INPUT_SIZE floats, see ``T_S``...), refilled from a
    state and a reference row in place (``fill``); ``reference(row)`` is the row's part of it
    (REFERENCE_SLOTS), what a compiled step that fills the vector itself (``fill_input``) takes.
    ``throttle`` (fixed at construction) is the controller's, where the reference gives none."""

    def __init__(self, throttle: float = 1.0):
        self.array = np.zeros(INPUT_SIZE)
        self._throttle = throttle
        self._names: tuple[str, ...] | None = None

    def reference(self, row: Mapping[str, float]) -> tuple[float, ...]:
        """The values of REFERENCE_SLOTS in ``row`` (a ``controllers.types.Row``, as the simulation
        hands it; any other mapping is made one), ABSENT's (and the throttle) where it has none:
        picked by positions found once per tuple of names."""
        row = as_row(row)
        names = row.names
        if names is not self._names:
            values = {**ABSENT, "throttle": self._throttle}
            absent = [name for name in REFERENCE_SLOTS if name not in names]
            self._absent = tuple(values[name] for name in absent)      # KeyError: alpha_rad or mu_rad
            self._pick = operator.itemgetter(*(names.index(name) if name in names else len(names) + absent.index(name)
                                               for name in REFERENCE_SLOTS))
            self._names = names
        return self._pick((*row.values, *self._absent))

    def fill(self, state: FlightState, row: Mapping[str, float]) -> np.ndarray:
        """The vector of ``state`` and the reference ``row``."""
        _fill_input(self.array, state, self.reference(row))
        return self.array


@jit(f"(f8[:], FlightState, UniTuple(f8, {INPUT_SIZE - COMMAND}))", inline=True)
def fill_input(x, state, reference) -> None:
    """The input vector ``x`` (``T_S``...) of ``state``, a ``FlightState`` (its scalars, the two
    engines' thrust, the effector positions), and of ``reference``, the values of REFERENCE_SLOTS
    (``StepInput.reference``): copies, the same floats."""
    scalars, thrust, positions = state[:N_SCALARS], state.thrust_n, state.effectors_rad
    for i in range(N_SCALARS):
        x[i] = scalars[i]
    x[THRUST], x[THRUST + 1] = thrust[0], thrust[1]
    for j in range(len(EFFECTORS)):
        x[POSITIONS + j] = positions[j]
    for k in range(INPUT_SIZE - COMMAND):
        x[COMMAND + k] = reference[k]


_fill_input = entry(fill_input)


def reference_channels(params: InversionParams) -> tuple[str, ...]:
    """The reference channels an inversion reads: the commands and, fed forward, their rates."""
    return (*COMMANDS, *(FEEDFORWARD if params.feedforward else ()))


class OuterLoop:
    """The outer loop of both inversions: (alpha, beta, mu) commands from the reference (beta 0
    where it gives none), desired rates k (y_c - y) (eq. 27) clipped by the fixed clips and, with
    ``command_limit = "actuators"``, by the rate the effectors can stop (``controllers.authority``),
    plus the reference's own rates when fed forward, inverted to body rates (eq. 28). What it
    remembers between steps (the fed-forward rates, the integrated errors) is in ``memory``
    (MEMORY_SIZE floats, the controller's when it is given one)."""

    def __init__(self, params: InversionParams, limits: AllocationLimits, memory: np.ndarray | None = None):
        self.limits = limits
        self.gains = (params.k_alpha, params.k_beta, params.k_mu)
        self.integral_gains = (params.ki_alpha, params.ki_beta, params.ki_mu)
        self.integrates = any(self.integral_gains)
        self.clips = tuple(map(math.radians, (params.alpha_dot_max_dps, math.inf, params.mu_dot_max_dps)))
        self.by_actuators = params.command_limit == "actuators"
        self.margin = params.command_margin
        self.feedforward = params.feedforward
        self.arrays = tuple(np.array(x, dtype=float) for x in (self.gains, self.clips, self.integral_gains))
        self.memory = np.zeros(MEMORY_SIZE) if memory is None else memory
        self._input = StepInput()
        self.reset()

    def rates(self, model: OnboardModel, state: FlightState, point: ModelPoint, u_now: Sequence[float],
              reference: Mapping[str, float]) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(the commands (rad), the commanded body rates (rad/s)) at ``state``, the model evaluated
        at the effector positions ``u_now`` (``point``). The arithmetic is ``outer_step`` (compiled)."""
        command, rates, ok = outer_step(
            self._input.fill(state, reference), point.effectiveness, model.inverse_inertia,
            np.asarray(u_now, dtype=float), *self.limits.arrays(), self.limits.rate_array, point.force_wind_n,
            point.body_from_wind, point.thrust_body_n, point.force_wind_rate, *self.arrays, self.by_actuators,
            self.margin, self.feedforward, self.integrates, self.memory)
        if not ok:
            raise np.linalg.LinAlgError("commanded_rates: c(x) of eq. 28 is singular")
        return tuple(command.tolist()), tuple(rates.tolist())

    def reset(self) -> None:
        self.memory[HAS_FED:] = 0.0


@jit
def follow_rates(wanted, fed, dt_s: float, margin: float, accel) -> np.ndarray:
    """The fed-forward rates moved towards ``wanted`` by at most margin x the attainable
    acceleration of each axis (``accel`` rows alpha, beta, mu: pitch, yaw, roll; columns up,
    down) in ``dt_s``; from zero, the aircraft's rates at the start."""
    out = np.empty(3)
    for i in range(3):
        up, down = margin * accel[i, 0] * dt_s, margin * accel[i, 1] * dt_s
        out[i] = fed[i] + min(max(wanted[i] - fed[i], -down), up)
    return out


@jit
def _integrate(error_rad, total, dt_s: float, gains) -> tuple[np.ndarray, np.ndarray]:
    """(errors integrated by the rectangle rule (rad s), each held to INTEGRAL_MAX_RPS / k_i,
    and k_i times them (rad/s))."""
    grown, out = np.empty(3), np.empty(3)
    for i in range(3):
        x = total[i] + error_rad[i] * dt_s
        if gains[i] * abs(x) > INTEGRAL_MAX_RPS:
            x = math.copysign(INTEGRAL_MAX_RPS / gains[i], x)
        grown[i], out[i] = x, gains[i] * x
    return grown, out


@jit("(f8[:], f8[:, :], f8[:, :], f8[:], f8[:], f8[:], f8[:], f8[:], f8[:, :], f8[:], f8[:, :], f8[:], f8[:], "
     "f8[:], b1, f8, b1, b1, f8[:])", inline=True)
def outer_step(x, effectiveness, inverse_inertia, u_now, lower, upper, rate_limits, force_wind_n, body_from_wind,
               thrust_body_n, force_wind_rate, gains, clips, integral_gains, by_actuators: bool, margin: float,
               feedforward: bool, integrates: bool, memory):
    """``OuterLoop.rates`` on the input vector ``x`` (``StepInput``): the errors (the mu error the
    short way round); the desired-rate clips bounded, with ``by_actuators``, by the stopping rates
    of the effectors' authority (``authority``); the reference's rates fed forward (moved by
    ``follow_rates`` from the fed-forward rates that ``memory`` holds when bounded by the
    actuators); the integral of the errors (``_integrate``, from the integrated errors that
    ``memory`` holds); the inversion (eq. 28, ``outer.inverted_rates``); and ``memory`` updated.
    Returns (the commands (a view of ``x``), the commanded rates, c(x) regular); on a singular
    c(x) ``memory`` is left as it was."""
    t = x[T_S]
    command = x[COMMAND:COMMAND + 3]          # a view: the commands are not written after this
    error = (command[0] - x[ALPHA], command[1] - x[BETA], wrap_rad(command[2] - x[MU]))      # a tuple: no array
    reference_rates = x[FED:FED + 3]
    max_rates = (clips[0], clips[1], clips[2])
    if by_actuators:
        a = authority.attainable_table(effectiveness, inverse_inertia, u_now, lower, upper, rate_limits, x[ALPHA])
        pitch = authority.Authority(a[0, 0], a[0, 1], a[0, 2])
        roll, yaw = authority.Authority(a[1, 0], a[1, 1], a[1, 2]), authority.Authority(a[2, 0], a[2, 1], a[2, 2])
        bound = authority.wind_rate_bounds(pitch, roll, yaw, error[0], error[1], error[2], margin)
        max_rates = (min(clips[0], bound[0]), min(clips[1], bound[1]), min(clips[2], bound[2]))
        if feedforward:
            follow = np.empty((3, 2))
            follow[0, 0], follow[0, 1] = a[0, 0], a[0, 1]         # alpha: pitch
            follow[1, 0], follow[1, 1] = a[2, 0], a[2, 1]         # beta: yaw
            follow[2, 0], follow[2, 1] = a[1, 0], a[1, 1]         # mu: roll
            fed_t = memory[FED_T] if memory[HAS_FED] != 0.0 else t
            fed = follow_rates(reference_rates, memory[FED_RATES:FED_RATES + 3], t - fed_t, margin, follow)
        else:
            fed = np.zeros(3)
    else:
        fed = reference_rates.copy() if feedforward else np.zeros(3)
    if integrates:
        integral_t = memory[INTEGRAL_T] if memory[HAS_INTEGRAL] != 0.0 else t
        integral, integral_rates = _integrate(error, memory[INTEGRAL:INTEGRAL + 3], t - integral_t, integral_gains)
    else:
        integral = integral_rates = np.zeros(3)       # not written: one array for both
    rates, ok = outer.inverted_rates(x[ALPHA], x[BETA], x[GAMMA], x[MU], x[V_MPS], x[MASS], x[P_RPS], x[Q_RPS],
                                     x[R_RPS], force_wind_n, body_from_wind, thrust_body_n, force_wind_rate, error,
                                     gains, max_rates, fed, integral_rates)
    if ok and feedforward and by_actuators:
        memory[HAS_FED], memory[FED_T] = 1.0, t
        memory[FED_RATES:FED_RATES + 3] = fed
    if ok and integrates:
        memory[HAS_INTEGRAL], memory[INTEGRAL_T] = 1.0, t
        memory[INTEGRAL:INTEGRAL + 3] = integral
    return command, rates, ok


class InversionController:
    """What the DI and INDI controllers hold alike: their parameters, the on-board model (with
    ``model_aero`` and the drawn errors), the effector table, the allocation's limits, the outer
    loop, and in ``memory`` (MEMORY_SIZE floats) and ``active`` (the WLS working set) what the
    compiled steps carry from one step to the next: the previous command and its time, which
    bound and warm-start the next allocation, and the outer loop's memory. ``dt_s`` is the
    controller period: at a reset the previous command is the actuators' positions one period
    before the start, so that the first command is bounded by their rates too."""

    def __init__(self, params: InversionParams, airframe: Airframe, dt_s: float,
                 aero_scale: Mapping[str, float] | None = None):
        self.params = params
        self.dt_s = dt_s
        self.model = onboard_model(airframe, params.model_aero, aero_scale)
        self.effectors = airframe.effectors
        self.allocation_limits = AllocationLimits(
            self.effectors, airframe.limit_sets[params.resolved_limit_set], params.allocator, params.roll_vectoring,
            params.limits_equivalent_aileron)
        self.limits = self.allocation_limits.limits
        self.memory = np.zeros(MEMORY_SIZE)
        n_variables = len(EFFECTORS) if params.roll_vectoring else len(EFFECTORS) - 1
        self.active = np.zeros(n_variables + 1, dtype=np.int64)
        self.outer = OuterLoop(params, self.allocation_limits, self.memory)
        self._inner_gains = (params.k_p, params.k_q, params.k_r)
        self._healthy_box = self.allocation_limits.position
        self._column_scale = np.ones(len(self.effectors.effectors))    # known losses of effectiveness
        weights = WLSWeights()
        self._wls = (wls_row_weights(self.model.inertia_kgm2), variable_weights(weights, params.roll_vectoring),
                     weights.gamma)
        self._arguments_box: Bounds | None = None

    def reset(self, initial_state: FlightState) -> None:
        """Forget the flight so far; the next command starts from where the actuators are in
        ``initial_state`` (without it the first command could be anywhere in the position box,
        and the actuators would chase it at their rate limits while later commands, each
        bounded around it, held them there)."""
        self.memory[:] = 0.0
        self.active[:] = 0
        n = len(initial_state.effectors_rad)
        self.memory[HAS_PREVIOUS], self.memory[PREVIOUS_T] = 1.0, initial_state.t_s - self.dt_s
        self.memory[PREVIOUS_U:PREVIOUS_U + n] = initial_state.effectors_rad
        self.outer.reset()
        self.allocation_limits.position = self._healthy_box     # faults are told again after a reset
        self._column_scale[:] = 1.0

    def effector_fault(self, name: str, pinned_rad: float | None = None, effectiveness: float = 1.0) -> None:
        """Told of a fault on effector ``name`` (a known fault): a stuck, hard-over or floating one
        is pinned at ``pinned_rad`` (its box closes there, so the allocation and the outer loop's
        authority count it as fixed); a loss of effectiveness multiplies its column of the
        on-board effectiveness by ``effectiveness`` (0..1) in the allocation."""
        j = self.effectors.index(name)
        if pinned_rad is not None:
            box = self.allocation_limits.position
            lower, upper = list(box.lower), list(box.upper)
            lower[j] = upper[j] = min(max(pinned_rad, self._healthy_box.lower[j]), self._healthy_box.upper[j])
            self.allocation_limits.position = Bounds(tuple(lower), tuple(upper))
        if effectiveness != 1.0:
            self._column_scale[j] *= effectiveness

    def allocation_arguments(self) -> tuple:
        """What ``allocation_step`` takes besides the step's own values: the box and rate limits,
        the known losses of effectiveness, the aileron limits, the allocator and its weights, the
        memory; the same tuple until a fault or a reset replaces the box."""
        limits = self.allocation_limits
        if limits.position is not self._arguments_box:
            self._arguments_box = limits.position
            self._arguments = (*limits.arrays(), limits.rate_array, self._column_scale, self.limits.aileron.min_rad,
                               self.limits.aileron.max_rad, limits.limit_equivalent_aileron, limits.allocator.code,
                               limits.allocator.rate_box, self.params.roll_vectoring, *self._wls, self.memory,
                               self.active)
        return self._arguments

    def allocate(self, t_s: float, point: ModelPoint, moment_req_nm, u_lin: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, AileronLimit]:
        """Allocate ``moment_req_nm`` from the linearisation point ``u_lin`` (``point``) within the
        position box, the rate box from the previous command and the total equivalent aileron limit,
        warm-started from the previous working set; remembers this command (``allocation_step``,
        compiled). Returns the command, the moment it achieves in the linearised model and the
        aileron limit at ``point``."""
        u, achieved, rolls, row, lower, upper, converged = allocation_step(
            t_s, point.effectiveness, point.surface_derivatives, point.moment_nm,
            np.asarray(moment_req_nm, dtype=float), np.asarray(u_lin, dtype=float), *self.allocation_arguments())
        if not converged:
            raise RuntimeError(f"WLS active-set allocation did not converge in {MAX_WLS_ITERATIONS} iterations")
        equivalent = RowLimit(tuple(row.tolist()), lower, upper)
        return u, achieved, AileronLimit(rolls, equivalent,
                                         equivalent if self.allocation_limits.limit_equivalent_aileron else None)


@jit("(f8, f8[:, :], f8[:, :], f8[:], f8[:], f8[:], f8[:], f8[:], f8[:], f8[:], f8, f8, b1, i8, b1, b1, f8[:], "
     "f8[:], f8, f8[:], i8[:])", inline=True)
def allocation_step(t_s: float, effectiveness, surface_derivatives, moment_nm, moment_req_nm, u_lin, lower, upper,
                    rate_limits, column_scale, aileron_min_rad: float, aileron_max_rad: float,
                    limit_equivalent_aileron: bool, code: int, rate_limited: bool, roll_vectoring: bool, w_v, w_u,
                    gamma: float, memory, active):
    """``InversionController.allocate`` on arrays: the effectiveness times the known losses
    (``column_scale``), the total equivalent aileron at this point (``equivalent_aileron``), the
    box narrowed by the rates from the previous command in ``memory`` (``rate_limited``), then
    ``linearised_allocation`` warm-started from ``active``; the command and the working set are
    remembered. Returns (u, achieved moment, the aileron rolls, its row, lower, upper, converged)."""
    m, n = effectiveness.shape
    scaled = np.empty((m, n))
    for i in range(m):
        for j in range(n):
            scaled[i, j] = effectiveness[i, j] * column_scale[j]
    rolls, row, row_lower, row_upper = equivalent_aileron(surface_derivatives[3, 0], surface_derivatives[3, 1],
                                                          surface_derivatives[3, 2], aileron_min_rad, aileron_max_rad)
    lo, hi = lower, upper
    t_prev = memory[PREVIOUS_T]
    if rate_limited and memory[HAS_PREVIOUS] != 0.0 and t_s > t_prev:
        lo, hi = rate_box(lower, upper, rate_limits, memory[PREVIOUS_U:PREVIOUS_U + n], t_s - t_prev)
    limit_row = row if limit_equivalent_aileron else np.zeros(n)
    u, working, achieved, converged = linearised_allocation(
        code, scaled, moment_nm, moment_req_nm, u_lin, lo, hi, w_v, roll_vectoring, active, limit_equivalent_aileron,
        limit_row, row_lower if limit_equivalent_aileron else 0.0, row_upper if limit_equivalent_aileron else 0.0,
        w_u, gamma)
    if converged:
        memory[HAS_PREVIOUS], memory[PREVIOUS_T] = 1.0, t_s
        memory[PREVIOUS_U:PREVIOUS_U + n] = u
        active[:] = working
    return u, achieved, rolls, row, row_lower, row_upper, converged
