"""The fixed-rate simulation: JSBSim every step, the controller every k-th step, timed events on
their exact step, one log row per controller step, and departure detection that ends the flight
cleanly.

``Simulation`` is the seam everything flies through: ``reset(seed)``, ``step()`` (one controller
period), ``run()`` (to the end), ``state``. ``harness.run`` builds one from a scenario; a learning
agent or a fault campaign can drive ``step()`` itself.

Log rows go into a preallocated numpy array in the order and units they are read in (the adapter's
``logged_fields``, the reference's channels and the throttle; rad, rad/s, SI); ``FlightLog.table()``
puts them in column order and converts the angle columns to degrees once, at the end. Controller
``extras`` follow the base columns; one that repeats a base column's name is logged as
``ctrl_<name>``.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from aircraft.effectors import EffectorTable
from aircraft.units import DEG_PER_RAD
from controllers.types import Controller, EffectorCommands, FlightState, Reference
from harness.adapter import JSBSimAdapter, Sample

# The harness's own columns: (column, logged quantity), in the order a log without an aircraft
# column order has them.
CORE_COLUMNS = (
    ("time_s", "t_s"), ("v_mps", "v_mps"), ("alpha_deg", "alpha_rad"), ("beta_deg", "beta_rad"),
    ("mu_deg", "mu_rad"), ("gamma_deg", "gamma_rad"), ("chi_deg", "chi_rad"), ("p_dps", "p_rps"),
    ("q_dps", "q_rps"), ("r_dps", "r_rps"), ("x_m", "x_m"), ("y_m", "y_m"), ("h_m", "h_m"),
    ("nz_g", "nz_g"), ("thrust_lbf", "thrust_lbf"), ("phi_deg", "phi_rad"), ("theta_deg", "theta_rad"),
    ("psi_deg", "psi_rad"), ("qbar_pa", "qbar_pa"), ("mach", "mach"), ("mass_kg", "mass_kg"),
    ("pdot_dps2", "pdot_rps2"), ("qdot_dps2", "qdot_rps2"), ("rdot_dps2", "rdot_rps2"),
)
THROTTLE_COLUMN = "throttle_cmd"
# unit suffix of a logged quantity -> (suffix of its column, factor)
_UNITS = {"rad": ("deg", DEG_PER_RAD), "rps": ("dps", DEG_PER_RAD), "rps2": ("dps2", DEG_PER_RAD)}


def reference_column(channel: str) -> str:
    """The log column of a reference channel: ``alpha_rad`` -> ``alpha_ref_deg``, ``v_mps`` ->
    ``v_ref_mps``, ``throttle`` -> ``throttle_ref``."""
    quantity, _, unit = channel.rpartition("_")
    if not quantity:
        return f"{channel}_ref"
    return f"{quantity}_ref_{_UNITS.get(unit, (unit,))[0]}"


def _factor(stored: str) -> float:
    return _UNITS.get(stored.rpartition("_")[2], ("", 1.0))[1]


@dataclass(frozen=True)
class LogLayout:
    """Which stored quantity each column holds and the factor to its logged unit."""

    columns: tuple[str, ...]
    order: tuple[int, ...]         # stored index per column
    scales: tuple[float, ...]

    @classmethod
    def build(cls, logged_fields: Sequence[str], table: EffectorTable, ref_channels: Sequence[str]) -> LogLayout:
        """Columns of a log: the core's, the effectors', the aircraft's signals, the reference's
        and the throttle command, in this order; or, when the aircraft's table gives a column
        order, the columns it lists (that the run has) in its order, then the reference's
        columns it does not list. A column the order leaves out is not logged (the HARV's order
        keeps the columns of its first golden logs, without the angular accelerations)."""
        stored = (*logged_fields, *(f"reference {c}" for c in ref_channels), THROTTLE_COLUMN)
        pairs = [*CORE_COLUMNS, *((e.column, f"{e.name}_rad") for e in table.effectors),
                 *((column, column) for column, _ in table.signals),
                 *((reference_column(c), f"reference {c}") for c in ref_channels), (THROTTLE_COLUMN, THROTTLE_COLUMN)]
        source = dict(pairs)
        signal_props = dict(table.signals)
        if table.log_columns is not None:
            listed = [c for c in table.log_columns if c in source]
            names = listed + [reference_column(c) for c in ref_channels if reference_column(c) not in listed]
        else:
            names = [c for c, _ in pairs]
        scales = []
        for column in names:
            if column in signal_props:      # a logged signal: its property's unit to the column's
                rad_to_deg = signal_props[column].endswith("-rad") and column.endswith("_deg")
                scales.append(DEG_PER_RAD if rad_to_deg else 1.0)
            else:
                scales.append(_factor(source[column]))
        return cls(tuple(names), tuple(stored.index(source[c]) for c in names), tuple(scales))


@dataclass(frozen=True)
class DepartureLimits:
    """The flight ends when the state leaves these bounds (rad, m/s) or touches the ground."""

    alpha_min_rad: float
    alpha_max_rad: float
    beta_max_rad: float
    v_min_mps: float


@dataclass(frozen=True)
class SimulationConfig:
    duration_s: float
    controller_every: int
    limits: DepartureLimits


@dataclass(frozen=True)
class Event:
    """JSBSim properties set at ``at_s`` (on the step at that time, whatever the decimation)."""

    at_s: float
    properties: Mapping[str, float]


@dataclass
class FlightLog:
    """The rows flown (stored units), their columns and how the flight ended."""

    layout: LogLayout
    rows: np.ndarray          # (n_rows, stored + extras) as stored, only the first n_rows are valid
    extras: tuple[str, ...]
    n_rows: int
    status: str               # "completed" or "departed"
    reason: str
    jsbsim_steps: int
    events: list[dict] = field(default_factory=list)   # what was set, on which step and time

    @property
    def columns(self) -> tuple[str, ...]:
        base = self.layout.columns
        return base + tuple(f"ctrl_{key}" if key in base else key for key in self.extras)

    def table(self) -> np.ndarray:
        """The valid rows in column order and logged units (degrees for angles)."""
        n_stored = self.rows.shape[1] - len(self.extras)
        order = list(self.layout.order) + list(range(n_stored, self.rows.shape[1]))
        scales = np.array([*self.layout.scales, *([1.0] * len(self.extras))])
        return self.rows[: self.n_rows, order] * scales


def departure_reason(sample: Sample, limits: DepartureLimits) -> str | None:
    """Why this state is a departure, or None. Checks NaN, the aero-table α range, |β|, speed, ground."""
    s = sample.state
    if not math.isfinite(s.v_mps + s.alpha_rad + s.beta_rad + s.p_rps + s.q_rps + s.r_rps + s.h_m):  # NaN/inf propagate
        return "state is not finite (NaN or inf)"
    if not limits.alpha_min_rad <= s.alpha_rad <= limits.alpha_max_rad:
        return (f"alpha {math.degrees(s.alpha_rad):.1f} deg outside the aero tables "
                f"[{math.degrees(limits.alpha_min_rad):g}, {math.degrees(limits.alpha_max_rad):g}] deg")
    if abs(s.beta_rad) > limits.beta_max_rad:
        return f"|beta| {abs(math.degrees(s.beta_rad)):.1f} deg above {math.degrees(limits.beta_max_rad):g} deg"
    if s.v_mps < limits.v_min_mps:
        return f"airspeed {s.v_mps:.1f} m/s below the floor {limits.v_min_mps:g} m/s"
    if sample.on_ground or sample.h_agl_m < 0.0:
        return f"ground contact (CG {sample.h_agl_m:.1f} m above ground)"
    return None


_NO_REFERENCE: Mapping[str, float] = {}


class Simulation:
    """One aircraft, one controller, an optional reference and timed events, stepped at a fixed rate.

    ``initialise(adapter)`` puts the aircraft at its initial condition; ``reset`` calls it, except
    on the first reset of an adapter that ``initialised`` says is there already (a fresh JSBSim
    starts its engines' spool lags at steady state, a reset one from rest: the first start of a
    run is the one every log so far was flown from).
    Rows are logged at t = 0, k·dt, ..., duration (k = ``controller_every``). An event at ``at_s``
    is applied on step ``round(at_s / dt)``, before that step's controller call (when there is
    one) and before JSBSim runs it.
    """

    def __init__(self, adapter: JSBSimAdapter, controller: Controller, reference: Reference | None,
                 config: SimulationConfig, initialise: Callable[[JSBSimAdapter], None],
                 events: Sequence[Event] = (), initialised: bool = False):
        self.adapter, self.controller, self.reference, self.config = adapter, controller, reference, config
        self._initialise = initialise
        self._initialised = initialised
        self._events = sorted(((int(round(e.at_s / adapter.dt_s)), i, e) for i, e in enumerate(events)),
                              key=lambda x: x[:2])
        self._ref_channels = tuple(reference.channels) if reference is not None else ()
        self._nan_ref = (math.nan,) * len(self._ref_channels)
        self.layout = LogLayout.build(adapter.logged_fields, adapter.effectors, self._ref_channels)
        self._n_base = len(adapter.logged_fields) + len(self._ref_channels) + 1
        self._n_ticks = int(round(config.duration_s / (adapter.dt_s * config.controller_every)))
        self.sample: Sample | None = None

    @property
    def state(self) -> FlightState:
        """The FlightState last read."""
        return self.sample.state

    def reset(self, seed: int | None = None) -> Sample:
        """Back to the initial condition at t = 0 with an empty log; ``seed`` reseeds a controller
        that draws random numbers (one with ``reseed(seed)``, such as measurement noise)."""
        if not self._initialised:
            self._initialise(self.adapter)
        self._initialised = False
        if seed is not None and hasattr(self.controller, "reseed"):
            self.controller.reseed(seed)
        self._tick, self._step_index, self._next_event = 0, 0, 0
        self._status, self._reason, self._steps = "completed", "", 0
        self._rows = self._extras = None
        self._cmd = self._written = None
        self._applied: list[dict] = []
        self._apply_events()                  # those at t = 0, before the first read
        self.sample = self.adapter.read()
        self.controller.reset(self.sample.state)
        self._done = False
        return self.sample

    def _apply_events(self) -> None:
        """Set the properties of the events due on the current step."""
        events, fdm = self._events, self.adapter.fdm
        while self._next_event < len(events) and events[self._next_event][0] <= self._step_index:
            step, _, event = events[self._next_event]
            for prop, value in event.properties.items():
                fdm[prop] = value
            self._applied.append({"at_s": event.at_s, "step": step, "t_s": fdm["simulation/sim-time-sec"],
                                  "properties": dict(event.properties)})
            self._next_event += 1

    def _start_log(self, cmd: EffectorCommands) -> None:
        """The log's array, once the first commands say which extras the controller logs."""
        self._extras = tuple(cmd.extras)
        self._rows = np.empty((self._n_ticks + 1, self._n_base + len(self._extras)))
        # rows are packed straight into the array's memory: a third of the cost of rows[i] = ...
        self._row_bytes, self._buffer = self._rows.shape[1] * 8, memoryview(self._rows).cast("B")
        self._pack_base = struct.Struct(f"={self._n_base}d").pack_into
        self._pack_extras = struct.Struct(f"={len(self._extras)}d").pack_into

    def step(self) -> bool:
        """One controller period: events due, read, departure check, controller, log row, then
        JSBSim's steps up to the next controller call. False once the flight has ended."""
        if self._done:
            return False
        tick = self._tick
        if tick:
            self.sample = self.adapter.read()
        smp = self.sample
        state = smp.state
        ref = self.reference.at(state.t_s) if self.reference is not None else self._nan_ref
        why = departure_reason(smp, self.config.limits)
        if why is not None:
            self._status, self._reason = "departed", f"t={state.t_s:.3f} s: {why}"
            if self._rows is not None:
                self._rows[tick, :self._n_base] = (*smp.logged, *ref, self._cmd.throttle)
                self._rows[tick, self._n_base:] = math.nan
                self._tick += 1
            return self._finish()
        reference = dict(zip(self._ref_channels, ref)) if self._ref_channels else _NO_REFERENCE
        cmd = self.controller.step(state.t_s, state, reference)
        if self._rows is None:
            self._start_log(cmd)
        if cmd is not self._written:          # a controller may return the same commands object again
            self.adapter.write(cmd)
            self._written = cmd
        self._cmd = cmd
        offset = tick * self._row_bytes
        self._pack_base(self._buffer, offset, *smp.logged, *ref, cmd.throttle)
        extras = self._extras
        if extras:
            try:                              # the usual case: the same keys every step
                self._pack_extras(self._buffer, offset + self._n_base * 8, *map(cmd.extras.__getitem__, extras))
            except KeyError:
                self._pack_extras(self._buffer, offset + self._n_base * 8,
                                  *[cmd.extras.get(key, math.nan) for key in extras])
        self._tick = tick + 1
        if tick == self._n_ticks:
            return self._finish()
        run = self.adapter.fdm.run
        next_event = self._events[self._next_event][0] if self._next_event < len(self._events) else -1
        for _ in range(self.config.controller_every):
            if next_event == self._step_index:
                self._apply_events()
                next_event = self._events[self._next_event][0] if self._next_event < len(self._events) else -1
            run()
            self._step_index += 1
        self._steps += self.config.controller_every
        if next_event == self._step_index:    # due where the next controller call is: before its read
            self._apply_events()
        return True

    def _finish(self) -> bool:
        self._done = True
        return False

    def run(self) -> FlightLog:
        """Fly to the end (or the departure) from where the simulation is; reset first if it never was."""
        if self.sample is None:
            self.reset()
        while self.step():
            pass
        return self.log()

    def log(self) -> FlightLog:
        """What has been flown so far."""
        rows, extras, n = self._rows, self._extras, self._tick
        if rows is None:      # departed before the first controller step
            ref = self.reference.at(self.state.t_s) if self.reference is not None else self._nan_ref
            extras, rows = (), np.full((1, self._n_base), math.nan)
            rows[0] = (*self.sample.logged, *ref, math.nan)
            n = 1
        return FlightLog(self.layout, rows, extras, n, self._status, self._reason, self._steps, list(self._applied))
