"""The reference table the controller tracks: writing it (CSV + JSON sidecar) and reading it.

Columns, in this order, on a uniform time grid: ``COLUMNS``. Angles in degrees, SI otherwise;
``stage`` counts from 1. The sidecar ``FILE.json`` next to ``FILE.csv`` records how the table was
made (problem, method, solver status, cost, constraint violations, wall time, model file hashes).
Both files are written to a temporary file in the target folder first, then moved into place.
"""

from __future__ import annotations

import bisect
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft.errors import InputError
from aircraft.files import atomic_write
from aircraft.units import wrap_rad

COLUMNS = ("time_s", "alpha_deg", "mu_deg", "beta_deg", "v_mps", "gamma_deg", "chi_deg", "x_m",
           "y_m", "h_m", "tv_pitch_deg", "tv_yaw_deg", "nz_g", "stage")


def sidecar_path(csv_path: str | os.PathLike) -> Path:
    return Path(csv_path).with_suffix(".json")


def write_reference(path: str | os.PathLike, table: pd.DataFrame, meta: dict) -> None:
    """Write ``table`` (exactly ``COLUMNS``) to ``path`` and ``meta`` to its JSON sidecar."""
    path = Path(path)
    if tuple(table.columns) != COLUMNS:
        raise ValueError(f"reference table columns {tuple(table.columns)} != {COLUMNS}")
    if not path.parent.is_dir():
        raise InputError(f"{path}: folder {path.parent} does not exist")
    atomic_write(sidecar_path(path), lambda fh: fh.write(json.dumps(meta, indent=2, default=_json_default) + "\n"))
    atomic_write(path, lambda fh: table.to_csv(fh, index=False, float_format="%.9g", lineterminator="\n"))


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
    """A read reference: the columns as arrays (``data[name]``) and the interpolation the
    controller uses."""

    path: Path
    data: dict[str, np.ndarray]
    _times: list = field(init=False, repr=False, compare=False)
    _rows_rad: list = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # the controller's look-up, once or twice a step: plain lists; a mu crossing +-180 deg is
        # interpolated the short way round
        mu = np.degrees(np.unwrap(np.radians(self.data["mu_deg"])))
        rows = np.radians(np.column_stack([self.data["alpha_deg"], self.data["beta_deg"], mu]))
        object.__setattr__(self, "_times", self.time_s.tolist())
        object.__setattr__(self, "_rows_rad", rows.tolist())

    @property
    def time_s(self) -> np.ndarray:
        return self.data["time_s"]

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    def at(self, t_s: float) -> tuple[float, float, float]:
        """(alpha_rad, beta_rad, mu_rad) at ``t_s``: linear interpolation, held at the ends; mu
        interpolated across +-180 deg the short way and returned within [-pi, pi)."""
        times, rows = self._times, self._rows_rad
        i = bisect.bisect_right(times, t_s)
        if i == 0:
            alpha, beta, mu = rows[0]
        elif i == len(times):
            alpha, beta, mu = rows[-1]
        else:
            w = (t_s - times[i - 1]) / (times[i] - times[i - 1])
            (a0, b0, m0), (a1, b1, m1) = rows[i - 1], rows[i]
            alpha, beta, mu = a0 + w * (a1 - a0), b0 + w * (b1 - b0), m0 + w * (m1 - m0)
        return alpha, beta, wrap_rad(mu)


def read_reference(path: str | os.PathLike) -> ReferenceTable:
    """Read and validate a reference CSV; InputError (naming the file) if it is unusable."""
    path = Path(path)
    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise InputError(f"{path}: reference table not found") from None
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not a readable CSV table ({str(err).splitlines()[0]})") from None
    missing = [c for c in COLUMNS if c not in frame.columns]
    if missing:
        raise InputError(f"{path}: missing columns {', '.join(missing)}")
    data = {}
    for name in COLUMNS:
        values = pd.to_numeric(frame[name], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise InputError(f"{path}: line {bad[0] + 2}, column {name}: not a finite number")
        data[name] = values
    if len(data["time_s"]) < 2:
        raise InputError(f"{path}: needs at least two rows, has {len(data['time_s'])}")
    if np.any(np.diff(data["time_s"]) <= 0.0):
        line = int(np.flatnonzero(np.diff(data["time_s"]) <= 0.0)[0]) + 3
        raise InputError(f"{path}: line {line}, column time_s: times must increase")
    return ReferenceTable(path=path, data=data)
