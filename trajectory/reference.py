"""The reference table the controller tracks: writing it (CSV + JSON sidecar) and reading it.

Columns, in this order, on a uniform time grid: ``COLUMNS``. Angles in degrees, SI otherwise;
``stage`` counts from 1. The sidecar ``FILE.json`` next to ``FILE.csv`` records how the table was
made (problem, method, solver status, cost, constraint violations, wall time, model file hashes).
Both files are written to a temporary file in the target folder first, then moved into place.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft.errors import InputError
from aircraft.files import atomic_write
from aircraft.interrupts import sigint_held
from controllers.compiled import entry, jit, wrap_rad

COLUMNS = ("time_s", "alpha_deg", "mu_deg", "beta_deg", "v_mps", "gamma_deg", "chi_deg", "x_m",
           "y_m", "h_m", "tv_pitch_deg", "tv_yaw_deg", "nz_g", "stage")
THROTTLE_COLUMN = "throttle"      # optional: a table may give the throttle (0..1) too
# What a table can give the controller (``controllers.types.Reference``): channel -> its column.
REFERENCE_CHANNELS = {
    "alpha_rad": "alpha_deg", "beta_rad": "beta_deg", "mu_rad": "mu_deg", "gamma_rad": "gamma_deg",
    "chi_rad": "chi_deg", "v_mps": "v_mps", "throttle": THROTTLE_COLUMN, "tv_pitch_rad": "tv_pitch_deg",
    "tv_yaw_rad": "tv_yaw_deg",
}
_WRAPPED = ("mu_rad", "chi_rad")      # interpolated the short way across +-180 deg
# Rates of the angles, from the table by central differences (np.gradient) of the (unwrapped) angle:
# a controller's feed-forward. Channel -> the angle channel it is the rate of.
RATE_CHANNELS = {"alpha_dot_rps": "alpha_rad", "beta_dot_rps": "beta_rad", "mu_dot_rps": "mu_rad",
                 "gamma_dot_rps": "gamma_rad", "chi_dot_rps": "chi_rad"}


def sidecar_path(csv_path: str | os.PathLike) -> Path:
    return Path(csv_path).with_suffix(".json")


def write_reference(path: str | os.PathLike, table: pd.DataFrame, meta: dict) -> None:
    """Write ``table`` (exactly ``COLUMNS``) to ``path`` and ``meta`` to its JSON sidecar."""
    path = Path(path)
    if tuple(table.columns) != COLUMNS:
        raise ValueError(f"reference table columns {tuple(table.columns)} != {COLUMNS}")
    if not path.parent.is_dir():
        raise InputError(f"{path}: folder {path.parent} does not exist")
    text = json.dumps(meta, indent=2, default=_json_default) + "\n"
    with sigint_held():     # both files or neither (each is written whole, through a temporary file)
        atomic_write(sidecar_path(path), lambda fh: fh.write(text))
        try:
            atomic_write(path, lambda fh: table.to_csv(fh, index=False, float_format="%.9g", lineterminator="\n"))
        except BaseException:
            sidecar_path(path).unlink(missing_ok=True)
            raise


def _json_default(obj):
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


@dataclass(frozen=True)
class ReferenceTable:
    """A read reference: the columns as arrays (``data[name]``) and the interpolation of its
    ``channels`` (``REFERENCE_CHANNELS`` and their rates, ``RATE_CHANNELS``) that the controller
    receives."""

    path: Path
    data: dict[str, np.ndarray]
    channels: tuple[str, ...] = ("alpha_rad", "beta_rad", "mu_rad")
    _times: np.ndarray = field(init=False, repr=False, compare=False)
    _rows: np.ndarray = field(init=False, repr=False, compare=False)
    _wrapped: np.ndarray = field(init=False, repr=False, compare=False)
    _out: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # the controller's look-up, once a step (``interpolate``, compiled): angles in rad; mu and
        # chi crossing +-180 deg are interpolated the short way round
        columns = []
        for channel in self.channels:
            angle = RATE_CHANNELS.get(channel, channel)
            x = self.data[REFERENCE_CHANNELS[angle]]
            if angle in _WRAPPED:
                x = np.degrees(np.unwrap(np.radians(x)))
            x = np.radians(x) if angle.endswith("_rad") else x
            columns.append(np.gradient(x, self.time_s) if channel in RATE_CHANNELS else x)
        object.__setattr__(self, "_times", np.array(self.time_s, dtype=float))   # a writable copy
        object.__setattr__(self, "_rows", np.array(np.column_stack(columns), dtype=float))
        object.__setattr__(self, "_wrapped", np.array([i for i, c in enumerate(self.channels) if c in _WRAPPED],
                                                      dtype=np.int64))
        object.__setattr__(self, "_out", np.empty(len(self.channels)))

    @property
    def time_s(self) -> np.ndarray:
        return self.data["time_s"]

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    def at(self, t_s: float) -> tuple[float, ...]:
        """The channels' values at ``t_s``: linear interpolation, held at the ends; mu and chi
        interpolated across +-180 deg the short way and returned within [-pi, pi)."""
        out = self._out
        _interpolate(self._times, self._rows, self._wrapped, float(t_s), out)
        return tuple(out.tolist())

    def at_times(self, times_s: np.ndarray) -> np.ndarray:
        """``at`` at each of ``times_s``, one row each (the same arithmetic), in one compiled call:
        the simulation's look-ups of a whole flight."""
        out = np.empty((len(times_s), len(self.channels)))
        interpolate_times(self._times, self._rows, self._wrapped, np.array(times_s, dtype=float), out)
        return out


@jit("(f8[:], f8[:, :], i8[:], f8, f8[:])")
def interpolate(times, rows, wrapped, t_s: float, out) -> None:
    """Row ``t_s`` of the table ``rows`` (one row per time of ``times``, increasing) into
    ``out``: a + w (b - a) between the rows around it (found as ``bisect.bisect_right`` does),
    the first or last row outside them; the columns ``wrapped`` then wrapped to [-pi, pi)."""
    n = times.shape[0]
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if t_s < times[mid]:
            hi = mid
        else:
            lo = mid + 1
    if lo == 0 or lo == n:
        row = 0 if lo == 0 else n - 1
        for j in range(rows.shape[1]):
            out[j] = rows[row, j]
    else:
        w = (t_s - times[lo - 1]) / (times[lo] - times[lo - 1])
        for j in range(rows.shape[1]):
            a, b = rows[lo - 1, j], rows[lo, j]
            out[j] = a + w * (b - a)
    for j in wrapped:
        out[j] = wrap_rad(out[j])


@jit("(f8[:], f8[:, :], i8[:], f8[:], f8[:, :])")
def interpolate_times(times, rows, wrapped, times_s, out) -> None:
    """``interpolate`` at each of ``times_s`` into the rows of ``out``."""
    for i in range(times_s.shape[0]):
        interpolate(times, rows, wrapped, times_s[i], out[i])


# ``interpolate`` called past numba's dispatcher: ``at`` gives it the arrays it made and a float
_interpolate = entry(interpolate)

# columns a controller takes as they are: a speed the guidance loop closes on, a throttle the
# engines are sent
_RANGES = {"v_mps": (0.0, np.inf, "a speed (>= 0)"), THROTTLE_COLUMN: (0.0, 1.0, "in [0, 1]")}


def read_reference(path: str | os.PathLike, channels: tuple[str, ...] = ("alpha_rad", "beta_rad", "mu_rad")
                   ) -> ReferenceTable:
    """Read and validate a reference CSV that is to give ``channels``; InputError (naming the file)
    if it is unusable."""
    path = Path(path)
    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise InputError(f"{path}: reference table not found") from None
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not a readable CSV table ({str(err).splitlines()[0]})") from None
    missing = [c for c in COLUMNS if c not in frame.columns]
    if THROTTLE_COLUMN in channels and THROTTLE_COLUMN not in frame.columns:
        missing.append(THROTTLE_COLUMN)
    if missing:
        raise InputError(f"{path}: missing columns {', '.join(missing)}")
    data = {}
    for name in (*COLUMNS, *([THROTTLE_COLUMN] if THROTTLE_COLUMN in frame.columns else [])):
        values = pd.to_numeric(frame[name], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise InputError(f"{path}: line {bad[0] + 2}, column {name}: not a finite number")
        low, high, what = _RANGES.get(name, (-np.inf, np.inf, ""))
        outside = np.flatnonzero((values < low) | (values > high))
        if outside.size:
            raise InputError(f"{path}: line {outside[0] + 2}, column {name}: {values[outside[0]]:g} is not {what}")
        data[name] = values
    if len(data["time_s"]) < 2:
        raise InputError(f"{path}: needs at least two rows, has {len(data['time_s'])}")
    if np.any(np.diff(data["time_s"]) <= 0.0):
        line = int(np.flatnonzero(np.diff(data["time_s"]) <= 0.0)[0]) + 3
        raise InputError(f"{path}: line {line}, column time_s: times must increase")
    return ReferenceTable(path=path, data=data, channels=tuple(channels))
