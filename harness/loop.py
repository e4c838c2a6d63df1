"""The fixed-rate loop: JSBSim every step, the controller every k-th step, one log row per
controller step, and departure detection that ends the flight cleanly.

Log rows go into a preallocated numpy array in the order and units they are read in (the
FlightState fields, then the Sample's logged quantities, the reference and the throttle; rad,
rad/s, SI); ``FlightLog.table()`` puts them in column order and converts the angle columns to
degrees once, at the end. Controller ``extras`` follow the base columns; one that repeats a base
column's name is logged as ``ctrl_<name>``.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from controllers.types import Controller, EffectorCommands
from harness.adapter import LOGGED_FIELDS, JSBSimAdapter, Sample

R2D = 180.0 / math.pi

# A stored row: what _row() packs, in this order.
STORED = (*LOGGED_FIELDS, "alpha_ref_rad", "beta_ref_rad", "mu_ref_rad", "throttle_cmd")

# (column, stored quantity, factor from the stored unit to the logged one), in column order.
_LOGGED: tuple[tuple[str, str, float], ...] = (
    ("time_s", "t_s", 1.0), ("v_mps", "v_mps", 1.0), ("alpha_deg", "alpha_rad", R2D),
    ("beta_deg", "beta_rad", R2D), ("mu_deg", "mu_rad", R2D), ("gamma_deg", "gamma_rad", R2D),
    ("chi_deg", "chi_rad", R2D), ("p_dps", "p_rps", R2D), ("q_dps", "q_rps", R2D), ("r_dps", "r_rps", R2D),
    ("x_m", "x_m", 1.0), ("y_m", "y_m", 1.0), ("h_m", "h_m", 1.0), ("nz_g", "nz_g", 1.0),
    ("de_deg", "elevator_rad", R2D), ("da_deg", "aileron_rad", R2D), ("dr_deg", "rudder_rad", R2D),
    ("stab_left_deg", "stab_left_rad", R2D), ("stab_right_deg", "stab_right_rad", R2D),
    ("tv_pitch_deg", "tv_pitch_rad", R2D), ("tv_yaw_deg", "tv_yaw_rad", R2D), ("thrust_lbf", "thrust_lbf", 1.0),
    ("alpha_ref_deg", "alpha_ref_rad", R2D), ("beta_ref_deg", "beta_ref_rad", R2D),
    ("mu_ref_deg", "mu_ref_rad", R2D), ("phi_deg", "phi_rad", R2D), ("theta_deg", "theta_rad", R2D),
    ("psi_deg", "psi_rad", R2D), ("dsd_deg", "stab_diff_rad", R2D),
    ("tv_pitch_left_deg", "tv_pitch_left_rad", R2D), ("tv_pitch_right_deg", "tv_pitch_right_rad", R2D),
    ("tv_roll_deg", "tv_roll_rad", R2D), ("qbar_pa", "qbar_pa", 1.0), ("mach", "mach", 1.0),
    ("mass_kg", "mass_kg", 1.0), ("throttle_cmd", "throttle_cmd", 1.0),
)
# (column, factor), in column order
BASE_COLUMNS: tuple[tuple[str, float], ...] = tuple((column, factor) for column, _, factor in _LOGGED)
_BASE_ORDER = tuple(STORED.index(stored) for _, stored, _ in _LOGGED)
NAN3 = (math.nan, math.nan, math.nan)


class Reference(Protocol):
    """A reference trajectory: ``at(t_s) -> (alpha_rad, beta_rad, mu_rad)``."""

    duration_s: float

    def at(self, t_s: float) -> tuple[float, float, float]: ...


@dataclass(frozen=True)
class DepartureLimits:
    """The flight ends when the state leaves these bounds (rad, m/s) or touches the ground."""

    alpha_min_rad: float
    alpha_max_rad: float
    beta_max_rad: float
    v_min_mps: float


@dataclass(frozen=True)
class LoopConfig:
    duration_s: float
    controller_every: int
    limits: DepartureLimits


@dataclass
class FlightLog:
    """The rows flown (stored units), their columns and how the flight ended."""

    columns: tuple[str, ...]
    scales: np.ndarray
    rows: np.ndarray          # (n_rows, len(STORED) + extras) as stored, only the first n_rows are valid
    n_rows: int
    status: str               # "completed" or "departed"
    reason: str
    jsbsim_steps: int

    def table(self) -> np.ndarray:
        """The valid rows in column order and logged units (degrees for angles)."""
        order = list(_BASE_ORDER) + list(range(len(STORED), self.rows.shape[1]))
        return self.rows[: self.n_rows, order] * self.scales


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


def _row(smp: Sample, ref: tuple[float, float, float], cmd: EffectorCommands) -> tuple[float, ...]:
    """The stored row (``STORED``); the loop packs the same values straight into the log."""
    return (*smp.logged, *ref, cmd.throttle)


def fly(adapter: JSBSimAdapter, controller: Controller, reference: Reference | None,
        config: LoopConfig) -> FlightLog:
    """Fly from the adapter's current state for ``duration_s``; rows at t = 0, k·dt, ..., duration."""
    k = config.controller_every
    n_ticks = int(round(config.duration_s / (adapter.dt_s * k)))
    smp = adapter.read()
    controller.reset(smp.state)
    n_base = len(STORED)
    rows = extras_keys = None
    status, reason, steps = "completed", "", 0
    ref_at = reference.at if reference is not None else None
    cmd = written = None
    read, run, limits = adapter.read, adapter.fdm.run, config.limits
    for tick in range(n_ticks + 1):
        if tick:
            smp = read()
        state = smp.state
        why = departure_reason(smp, limits)
        ref = ref_at(state.t_s) if ref_at is not None else NAN3
        if why is not None:
            status, reason = "departed", f"t={state.t_s:.3f} s: {why}"
            if rows is not None:
                rows[tick, :n_base] = _row(smp, ref, cmd)
                rows[tick, n_base:] = math.nan
                tick += 1
            break
        cmd = controller.step(state.t_s, state)
        if rows is None:
            extras_keys = tuple(cmd.extras)
            rows = np.empty((n_ticks + 1, n_base + len(extras_keys)))
            # rows are packed straight into the array's memory: a third of the cost of rows[i] = ...
            row_bytes, buffer = rows.shape[1] * 8, memoryview(rows).cast("B")
            pack_base = struct.Struct(f"={n_base}d").pack_into
            pack_extras = struct.Struct(f"={len(extras_keys)}d").pack_into
        if cmd is not written:          # a controller may return the same commands object again
            adapter.write(cmd)
            written = cmd
        offset = tick * row_bytes
        pack_base(buffer, offset, *smp.logged, *ref, cmd.throttle)     # _row(smp, ref, cmd), without a call
        if extras_keys:
            try:                        # the usual case: the same keys every step
                pack_extras(buffer, offset + n_base * 8, *map(cmd.extras.__getitem__, extras_keys))
            except KeyError:
                pack_extras(buffer, offset + n_base * 8, *[cmd.extras.get(key, math.nan) for key in extras_keys])
        if tick < n_ticks:
            if k == 1:
                run()
            else:
                adapter.step(k)
            steps += k
    else:
        tick = n_ticks + 1
    if rows is None:      # departed before the first controller step
        extras_keys, rows = (), np.full((1, n_base), math.nan)
        rows[0] = _row(smp, ref, EffectorCommands(throttle=math.nan))
        tick = 1
    base_names = tuple(c for c, _ in BASE_COLUMNS)
    columns = base_names + tuple(f"ctrl_{key}" if key in base_names else key for key in extras_keys)
    scales = np.array([f for _, f in BASE_COLUMNS] + [1.0] * len(extras_keys))
    return FlightLog(columns, scales, rows, tick, status, reason, steps)
