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
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from aircraft.effectors import EffectorTable
from aircraft.units import DEG_PER_RAD
from controllers.types import Controller, Row, FlightState, Reference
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
    """JSBSim properties set at ``at_s`` (on the step at that time, whatever the decimation);
    a fault's event (``harness.faults``) also carries its description and, when the controller
    is told of it, ``tell(fdm, controller) -> what it was told``."""

    at_s: float
    properties: Mapping[str, float]
    tell: Callable[[object, Controller], dict] | None = None
    fault: Mapping[str, object] | None = None


PSI_WRAP_DEG = 360.0 - 5e-7      # from here up, psi_deg prints as 360 at the log's 9 significant digits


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
        table = self.rows[: self.n_rows, order] * scales
        if "psi_deg" in self.layout.columns:
            # JSBSim's psi is in [0, 2 pi): a heading a round-off below north reads 2 pi, which the
            # log's 9 digits print as 360; it is written as 0, so that the column is in [0, 360)
            psi = table[:, self.layout.columns.index("psi_deg")]
            psi[psi >= PSI_WRAP_DEG] = 0.0
        return table


def _shown_past(value: float, limit: float, below: bool) -> str:
    """``value`` with the fewest decimals (one at least) that still show it on the failing side of
    ``limit`` as printed (``:g``): 14.96 below 15 is '14.96', not '15.0'."""
    shown = float(f"{limit:g}")
    for decimals in range(1, 13):
        text = f"{value:.{decimals}f}"
        if (float(text) < shown) if below else (float(text) > shown):
            return text
    return repr(value)


def departure_reason(sample: Sample, limits: DepartureLimits) -> str | None:
    """Why this state is a departure, or None. Checks NaN, the aero-table α range, |β|, speed, ground."""
    s = sample.state
    if not math.isfinite(s.v_mps + s.alpha_rad + s.beta_rad + s.p_rps + s.q_rps + s.r_rps + s.h_m):  # NaN/inf propagate
        return "state is not finite (NaN or inf)"
    if not limits.alpha_min_rad <= s.alpha_rad <= limits.alpha_max_rad:
        low = s.alpha_rad < limits.alpha_min_rad
        edge_deg = math.degrees(limits.alpha_min_rad if low else limits.alpha_max_rad)
        alpha = _shown_past(math.degrees(s.alpha_rad), edge_deg, low)
        return (f"alpha {alpha} deg outside the aero tables "
                f"[{math.degrees(limits.alpha_min_rad):g}, {math.degrees(limits.alpha_max_rad):g}] deg")
    if abs(s.beta_rad) > limits.beta_max_rad:
        beta_max_deg = math.degrees(limits.beta_max_rad)
        beta = _shown_past(abs(math.degrees(s.beta_rad)), beta_max_deg, False)
        return f"|beta| {beta} deg above {beta_max_deg:g} deg"
    if s.v_mps < limits.v_min_mps:
        return f"airspeed {_shown_past(s.v_mps, limits.v_min_mps, True)} m/s below the floor {limits.v_min_mps:g} m/s"
    if sample.on_ground or sample.h_agl_m < 0.0:
        agl = _shown_past(sample.h_agl_m, 0.0, True) if sample.h_agl_m < 0.0 else f"{sample.h_agl_m:.1f}"
        return f"ground contact (CG {agl} m above ground)"
    return None


def tick_times(t0_s: float, dt_s: float, every: int, n_ticks: int) -> list[float]:
    """The times JSBSim's clock reads at ticks 0..n_ticks of a flight from ``t0_s``, ``every``
    steps of ``dt_s`` apart: it adds dt at each step (``FGFDMExec::IncrTime``), so the same sums
    in the same order."""
    times, t_s = [t0_s], t0_s
    for _ in range(n_ticks):
        for _ in range(every):
            t_s += dt_s
        times.append(t_s)
    return times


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
        self._nan_ref = (math.nan,) * len(self._ref_channels)     # () without a reference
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
        self._tick, self._next_event = 0, 0
        self._status, self._reason, self._steps = "completed", "", 0
        self._rows = self._extras = None
        self._applied: list[dict] = []
        told_later: list = []
        self._apply_events(0, told_later)     # those at t = 0, before the first read
        self.sample = self.adapter.read()
        self.controller.reset(self.sample.state)
        for applied, tell in told_later:      # a known fault at t = 0 is told to the reset controller
            applied["told"] = tell(self.adapter.fdm, self.controller)
        self._ticks = self._fly()
        return self.sample

    def _apply_events(self, step_index: int, told_later: list | None = None) -> int:
        """Set the properties of the events due on step ``step_index`` and tell the controller of
        known faults (or, with ``told_later``, list (record, tell) to do so); the step of the next
        one (-1: none left)."""
        events, fdm = self._events, self.adapter.fdm
        while self._next_event < len(events) and events[self._next_event][0] <= step_index:
            step, _, event = events[self._next_event]
            for prop, value in event.properties.items():
                fdm[prop] = value
            applied = {"at_s": event.at_s, "step": step, "t_s": fdm["simulation/sim-time-sec"],
                       "properties": dict(event.properties)}
            if event.fault is not None:
                applied["fault"] = dict(event.fault)
            if event.tell is not None and told_later is not None:
                told_later.append((applied, event.tell))
            elif event.tell is not None:
                applied["told"] = event.tell(fdm, self.controller)
            self._applied.append(applied)
            self._next_event += 1
        return events[self._next_event][0] if self._next_event < len(events) else -1

    def step(self) -> bool:
        """One controller period: read, departure check, controller, log row, then JSBSim's steps
        (and the events due on them) up to the next controller call. False once the flight has
        ended (then nothing more happens)."""
        return next(self._ticks, False)

    def run(self) -> FlightLog:
        """Fly to the end (or the departure) from where the simulation is; reset first if it never was."""
        if self.sample is None:
            self.reset()
        for _ in self._ticks:
            pass
        return self.log()

    def _fly(self) -> Iterator[bool]:
        """The flight as a generator: one controller period per ``next``. Everything a step needs
        is a local here, which keeps a step's overhead at a few attribute-free operations."""
        adapter, controller, reference = self.adapter, self.controller, self.reference
        read, write, run = adapter.read, adapter.write, adapter.fdm.run
        limits, k, n_ticks, n_base = self.config.limits, self.config.controller_every, self._n_ticks, self._n_base
        channels, nan_ref = self._ref_channels, self._nan_ref
        next_event = self._apply_events(0)       # the step of the first event after t = 0 (reset applied those at 0)
        smp, cmd, written, step_index = self.sample, None, None, 0
        # the reference at every tick's time, looked up in one call; a tick whose time is not the
        # one foreseen (JSBSim's clock moved from outside the simulation) looks it up itself
        times = tick_times(smp.state.t_s, adapter.dt_s, k, n_ticks)
        if reference is not None:
            ref_at, refs = reference.at, reference.at_times(times).tolist()
        else:
            ref_at, refs = (lambda t_s: nan_ref), [nan_ref] * len(times)
        rows = None
        for tick in range(n_ticks + 1):
            if tick:
                smp = self.sample = read()
            state = smp.state
            ref = refs[tick] if state.t_s == times[tick] else ref_at(state.t_s)
            why = departure_reason(smp, limits)
            if why is not None:
                self._status, self._reason = "departed", f"t={state.t_s:.3f} s: {why}"
                if rows is not None:
                    rows[tick, :n_base] = (*smp.logged, *ref, cmd.throttle)
                    rows[tick, n_base:] = math.nan
                    self._tick = tick + 1
                return
            cmd = controller.step(state.t_s, state, Row(channels, ref))      # read as {channel: value}
            if rows is None:
                given = cmd.extras
                self._extras = extras = given.names if type(given) is Row else tuple(given)
                self._rows = rows = np.empty((n_ticks + 1, n_base + len(extras)))
                # rows are packed straight into the array's memory: a third of the cost of rows[i] = ...
                row_bytes, buffer = rows.shape[1] * 8, memoryview(rows).cast("B")
                pack_base = struct.Struct(f"={n_base}d").pack_into
                pack_extras = struct.Struct(f"={len(extras)}d").pack_into
                extras_rows = rows[:, n_base:]          # a compiled step's row is copied in here
            if cmd is not written:            # a controller may return the same commands object again
                write(cmd)
                written = cmd
            offset = tick * row_bytes
            pack_base(buffer, offset, *smp.logged, *ref, cmd.throttle)
            if extras:
                given = cmd.extras
                if type(given) is Row and given.names is extras:    # a compiled step's row, in order
                    extras_rows[tick] = given.values
                else:
                    try:                      # the usual case: the same keys every step
                        pack_extras(buffer, offset + n_base * 8, *map(given.__getitem__, extras))
                    except KeyError:
                        pack_extras(buffer, offset + n_base * 8, *[given.get(key, math.nan) for key in extras])
            self._tick = tick + 1
            if tick == n_ticks:
                return
            if k == 1 and next_event != step_index:    # the usual case, one step, without a loop
                run()
                step_index += 1
            elif next_event < 0 or next_event >= step_index + k:     # no event in this period
                for _ in range(k):
                    run()
                step_index += k
            else:
                for _ in range(k):
                    if next_event == step_index:
                        next_event = self._apply_events(step_index)
                    run()
                    step_index += 1
            self._steps = step_index
            if next_event == step_index:      # due where the next controller call is: before its read
                next_event = self._apply_events(step_index)
            yield True

    def log(self) -> FlightLog:
        """What has been flown so far."""
        rows, extras, n = self._rows, self._extras, self._tick
        if rows is None:      # departed before the first controller step
            ref = self.reference.at(self.state.t_s) if self.reference is not None else self._nan_ref
            extras, rows = (), np.full((1, self._n_base), math.nan)
            rows[0] = (*self.sample.logged, *ref, math.nan)
            n = 1
        return FlightLog(self.layout, rows, extras, n, self._status, self._reason, self._steps, list(self._applied))

