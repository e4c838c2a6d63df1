"""The ``[uncertainty]`` of a scenario: errors of the controller's on-board aerodynamic model and
noise on the state it measures, drawn from ``[simulation] seed`` (the plant is never changed).

On-board model errors are multiplicative, one factor per coefficient of ``aircraft.aerobuild.
COEFFICIENTS``, ``1 + sd * N(0, 1)``, drawn once per run: ``control_sd`` for every control
derivative (``*_dsl, *_dsr, *_da, *_dr``), ``damping_sd`` for the rate derivatives (``*_p, *_q,
*_r``), ``stability_sd`` for the static and sideslip terms (``CL, CD0, Cm, *_beta``), and
``<coefficient>_sd`` (``Cm_sd``, ``Cl_da_sd``, ...) for one coefficient, overriding its group.
Measurement noise is white and Gaussian, drawn at every controller step: ``alpha_noise_sd_deg``,
``beta_noise_sd_deg``, ``mu_noise_sd_deg`` on the wind angles and ``rate_noise_sd_dps`` on each of
p, q, r. Sensor biases (``alpha_bias_sd_deg``, ``beta_bias_sd_deg``, ``mu_bias_sd_deg``,
``rate_bias_sd_dps``) are drawn once per run and added to every measurement; ``delay_steps``
delays what the controller sees by that many controller steps (the first steps see the initial
state). Same seed, same draws: a Monte-Carlo batch sweeps ``simulation.seed``.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from collections.abc import Iterator, Mapping

import numpy as np

from aircraft.aerobuild import COEFFICIENTS
from aircraft.errors import InputError, did_you_mean
from controllers.types import Controller, EffectorCommands, FlightState

GROUPS = {
    "control_sd": ("dsl", "dsr", "da", "dr"),
    "damping_sd": ("p", "q", "r"),
    "stability_sd": ("", "beta"),
}
NOISE_KEYS = ("alpha_noise_sd_deg", "beta_noise_sd_deg", "mu_noise_sd_deg", "rate_noise_sd_dps")
BIAS_KEYS = ("alpha_bias_sd_deg", "beta_bias_sd_deg", "mu_bias_sd_deg", "rate_bias_sd_dps")
DELAY_KEY = "delay_steps"
MAX_DELAY_STEPS = 100
COEFFICIENT_KEYS = tuple(f"{name}_sd" for name in COEFFICIENTS)
KEYS = (*GROUPS, *NOISE_KEYS, *BIAS_KEYS, DELAY_KEY, *COEFFICIENT_KEYS)
_MAX_SD = {"rate_noise_sd_dps": 100.0, "rate_bias_sd_dps": 100.0}      # others: 1 (relative) or 10 deg


def _group(name: str) -> str:
    """The group key of a coefficient name (``Cl_da`` -> ``control_sd``)."""
    suffix = name.partition("_")[2]
    return next(key for key, suffixes in GROUPS.items() if suffix in suffixes)


@dataclass(frozen=True)
class Uncertainty:
    """Standard deviations: relative per coefficient (``model_sd``, zeros left out) and of the
    measurement noise (deg, deg/s)."""

    model_sd: dict[str, float]
    alpha_noise_sd_deg: float = 0.0
    beta_noise_sd_deg: float = 0.0
    mu_noise_sd_deg: float = 0.0
    rate_noise_sd_dps: float = 0.0
    alpha_bias_sd_deg: float = 0.0
    beta_bias_sd_deg: float = 0.0
    mu_bias_sd_deg: float = 0.0
    rate_bias_sd_dps: float = 0.0
    delay_steps: int = 0

    @property
    def noisy(self) -> bool:
        """Whether the controller's measurements differ from the truth (noise, bias or delay)."""
        return any(getattr(self, key) > 0.0 for key in (*NOISE_KEYS, *BIAS_KEYS, DELAY_KEY))

    @property
    def active(self) -> bool:
        return bool(self.model_sd) or self.noisy

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, object], source: str,
                     via: Mapping[str, str] | None = None) -> Uncertainty:
        """From a scenario's ``[uncertainty]`` keys; bad input raises one-line ``InputError``
        naming ``source`` and, for a key given elsewhere, ``via[key]`` (such as '--set ')."""
        values: dict[str, float] = {}
        for key, value in mapping.items():
            where = f"{source}: {(via or {}).get(key, '')}[uncertainty] {key}"
            if key not in KEYS:
                raise InputError(f"{where}: unknown key{did_you_mean(key, KEYS)}; expected a group "
                                 f"({', '.join(GROUPS)}), a noise ({', '.join(NOISE_KEYS)}) or <coefficient>_sd "
                                 f"for a coefficient of the aero tables")
            if key == DELAY_KEY:
                if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_DELAY_STEPS:
                    raise InputError(f"{where}: expected a whole number of controller steps in "
                                     f"[0, {MAX_DELAY_STEPS}], got {value!r}")
                values[key] = value
                continue
            values[key] = standard_deviation(where, value, _MAX_SD.get(key, 10.0 if key.endswith("_deg") else 1.0))
        return cls(coefficient_sds(values), **{key: values.get(key, 0.0) for key in (*NOISE_KEYS, *BIAS_KEYS)},
                   delay_steps=int(values.get(DELAY_KEY, 0)))


def standard_deviation(where: str, value: object, upper: float) -> float:
    """A standard deviation in [0, upper], else one-line InputError at ``where``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= upper:
        raise InputError(f"{where}: expected a standard deviation in [0, {upper:g}], got {value!r}")
    return float(value)


def coefficient_sds(values: Mapping[str, float]) -> dict[str, float]:
    """The standard deviation per coefficient (zeros left out) from group keys and
    ``<coefficient>_sd`` keys, the latter overriding their group."""
    out = {}
    for name in COEFFICIENTS:
        sd = values.get(f"{name}_sd", values.get(_group(name), 0.0))
        if sd > 0.0:
            out[name] = sd
    return out


def _streams(seed: int) -> tuple[np.random.Generator, ...]:
    """Independent generators from one seed: the model errors, the noise, the plant's scatter
    (``harness.plant``) and the sensor biases (SeedSequence children 0..3: adding one leaves the
    others' draws as they were)."""
    return tuple(np.random.default_rng(child) for child in np.random.SeedSequence(seed).spawn(4))


def plant_stream(seed: int) -> np.random.Generator:
    """The generator of the plant's scatter."""
    return _streams(seed)[2]


def draw_model_factors(uncertainty: Uncertainty, seed: int) -> dict[str, float]:
    """The on-board model's factor per uncertain coefficient, ``1 + sd * N(0, 1)``, in
    COEFFICIENTS order (so a seed gives the same factors whatever else the scenario says)."""
    draws = _streams(seed)[0].standard_normal(len(COEFFICIENTS))
    return {name: 1.0 + uncertainty.model_sd[name] * z
            for name, z in zip(COEFFICIENTS, draws.tolist()) if name in uncertainty.model_sd}


class NoisyMeasurements:
    """A controller that sees the state with measurement noise added (``Controller`` protocol);
    the plant and the log keep the true state."""

    def __init__(self, controller: Controller, uncertainty: Uncertainty, seed: int):
        self.controller = controller
        self._sd = tuple(map(math.radians, (uncertainty.alpha_noise_sd_deg, uncertainty.beta_noise_sd_deg,
                                            uncertainty.mu_noise_sd_deg, uncertainty.rate_noise_sd_dps,
                                            uncertainty.rate_noise_sd_dps, uncertainty.rate_noise_sd_dps)))
        self._bias_sd = tuple(map(math.radians, (uncertainty.alpha_bias_sd_deg, uncertainty.beta_bias_sd_deg,
                                                 uncertainty.mu_bias_sd_deg, uncertainty.rate_bias_sd_dps,
                                                 uncertainty.rate_bias_sd_dps, uncertainty.rate_bias_sd_dps)))
        self._delay = uncertainty.delay_steps
        self._seed = seed
        self._rng: np.random.Generator | None = None     # drawn afresh at every reset
        self.bias_rad: tuple[float, ...] = (0.0,) * 6     # alpha, beta, mu (rad), p, q, r (rad/s)
        self._past: deque[FlightState] = deque()
        self._errors: Iterator[list[float]] = iter(())

    def reseed(self, seed: int) -> None:
        """Draw from ``seed`` from the next reset on."""
        self._seed = seed

    def reset(self, initial_state: FlightState) -> None:
        streams = _streams(self._seed)
        self._rng = streams[1]
        self.bias_rad = tuple(s * z for s, z in zip(self._bias_sd, streams[3].standard_normal(6).tolist()))
        self._past = deque([initial_state] * self._delay)
        self._errors = self._draws()
        self.controller.reset(initial_state)

    def _draws(self) -> Iterator[list[float]]:
        """Each step's measurement errors (alpha, beta, mu (rad), p, q, r (rad/s)): noise plus bias,
        drawn _BLOCK steps at a time (the same numbers, in the same order, as six draws a step; a
        draw a step cost more than the rest of the step's noise)."""
        sd, bias = np.array(self._sd), np.array(self.bias_rad)
        while True:
            yield from (sd * self._rng.standard_normal((_BLOCK, 6)) + bias).tolist()

    def effector_fault(self, name: str, pinned_rad: float | None = None, effectiveness: float = 1.0) -> None:
        """A known fault, told to the controller behind the measurements."""
        self.controller.effector_fault(name, pinned_rad, effectiveness)

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        if self._delay:
            self._past.append(state)
            state = self._past.popleft()
        da, db, dm, dp, dq, dr = next(self._errors)
        alpha, beta, mu = state[_WIND:_WIND + 3]
        p, q, r = state[_RATES:_RATES + 3]
        # state._replace(alpha_rad=alpha + da, ...), built as a tuple: a third of _replace's cost
        measured = _new_tuple(FlightState, (*state[:_WIND], alpha + da, beta + db, mu + dm, *state[_WIND + 3:_RATES],
                                            p + dp, q + dq, r + dr, *state[_RATES + 3:]))
        return self.controller.step(t_s, measured, reference)


_BLOCK = 1024                                       # steps of measurement errors drawn at once
_WIND = FlightState._fields.index("alpha_rad")      # alpha_rad, beta_rad, mu_rad: three fields in a row
_RATES = FlightState._fields.index("p_rps")         # p_rps, q_rps, r_rps
assert FlightState._fields[_WIND:_WIND + 3] == ("alpha_rad", "beta_rad", "mu_rad")
assert FlightState._fields[_RATES:_RATES + 3] == ("p_rps", "q_rps", "r_rps")
_new_tuple = tuple.__new__
