"""HARV flight records (NASA Dryden's SIDPAC demonstration data as CSV): their format, read and checked.

A record is a CSV table, one row per sample, time increasing; its columns are named with their
units (README, "Flight-record replay"). ``read_record`` turns a malformed one (not a CSV file, a
missing column, a cell that is not a finite number, time that does not increase) into one
``InputError`` line naming the file and the column or line.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft.errors import InputError
from aircraft.swap import MassProperties

# the response compared with the model: body-axis wind angles (deg), body rates (deg/s), true airspeed
# (ft/s) and the Euler angles (deg)
CHANNELS = ("alpha_deg", "beta_deg", "p_dps", "q_dps", "r_dps", "vt_fps", "phi_deg", "theta_deg")
# the recorded inputs: symmetric stabilator, aileron, rudder (deg), the thrust-vectoring commands
# (deg), the thrust of each engine, left then right (lbf)
INPUTS = ("stab_deg", "aileron_deg", "rudder_deg", "tv_pitch_deg", "tv_yaw_deg", "tv_roll_deg")
THRUST = ("thrust_left_lbf", "thrust_right_lbf")
# the air data the atmosphere is matched to, and where the flight starts
AIR = ("mach", "qbar_psf", "alt_ft", "psi_deg")
REQUIRED = ("time_s", *CHANNELS, *INPUTS, *THRUST, *AIR)
# weight (lbf), CG (fuselage station, butt line, water line; in) and inertia (slug ft^2): used when
# the record has all of them
MASS = ("weight_lbf", "cg_x_in", "cg_y_in", "cg_z_in", "ixx_slugft2", "iyy_slugft2", "izz_slugft2", "ixz_slugft2")
# columns that must be above zero on every line (the atmosphere match divides by them)
POSITIVE = ("vt_fps", "mach", "qbar_psf", "weight_lbf")


@dataclass(frozen=True)
class FlightRecord:
    """A checked record: ``data`` maps each column used to its samples (float, time from 0 s)."""

    path: Path
    data: dict[str, np.ndarray]
    sha256: str

    @property
    def time_s(self) -> np.ndarray:
        return self.data["time_s"]

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def mass(self) -> MassProperties | None:
        """The mass properties at the first sample, or None when the record lacks them."""
        if not all(c in self.data for c in MASS):
            return None
        w, x, y, z, ixx, iyy, izz, ixz = (float(self.data[c][0]) for c in MASS)
        return MassProperties(w, (x, y, z), ixx, iyy, izz, ixz)

    def first(self, column: str) -> float:
        return float(self.data[column][0])


def read_record(path: str | os.PathLike) -> FlightRecord:
    """Read and check the flight record at ``path``; InputError (one line naming it) if unusable."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: flight record not found") from None
    except IsADirectoryError:
        raise InputError(f"{path}: a folder, not a flight record") from None
    if b"\0" in raw:
        raise InputError(f"{path}: a binary file, not a CSV flight record")
    try:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not a CSV flight record ({str(err).splitlines()[0]})") from None
    missing = [c for c in REQUIRED if c not in frame.columns]
    if missing:
        raise InputError(f"{path}: missing columns {', '.join(missing)}")
    if len(frame) < 2:
        raise InputError(f"{path}: needs at least two samples, has {len(frame)}")
    given = [c for c in MASS if c in frame.columns]
    if given and len(given) < len(MASS):
        raise InputError(f"{path}: mass columns are all or none: has {', '.join(given)} but not "
                         f"{', '.join(c for c in MASS if c not in frame.columns)}")
    data = {}
    for name in (*REQUIRED, *(c for c in MASS if c in frame.columns)):
        values = pd.to_numeric(frame[name].str.strip(), errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise InputError(f"{path}: line {bad[0] + 2}, column {name}: not a finite number "
                             f"({frame[name].iloc[bad[0]]!r})")
        if name in POSITIVE and np.any(values <= 0.0):
            line = int(np.flatnonzero(values <= 0.0)[0]) + 2
            raise InputError(f"{path}: line {line}, column {name}: must be above zero, got {values[line - 2]:g}")
        data[name] = values
    step = np.diff(data["time_s"])
    if np.any(step <= 0.0):
        raise InputError(f"{path}: line {int(np.flatnonzero(step <= 0.0)[0]) + 3}, column time_s: "
                         "time must increase")
    data["time_s"] = data["time_s"] - data["time_s"][0]
    return FlightRecord(path, data, hashlib.sha256(raw).hexdigest())
