"""The open-loop controller: effector commands from constants or from a time table (CSV).

Command names are the ``EffectorCommands`` fields in degrees (``stab_left_deg``, ...,
``tv_roll_deg``) and ``throttle`` (0..1). A table has a ``time_s`` column (strictly increasing)
and any of those columns; between rows it is linearly interpolated, outside it held. Anything not
commanded is held where the flight starts (the trim's positions and throttle after a trim).
"""

from __future__ import annotations

import bisect
import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from aircraft.errors import InputError
from controllers.types import EffectorCommands, FlightState
from harness.scenario import nearest_hint

COMMANDS_DEG = ("stab_left_deg", "stab_right_deg", "aileron_deg", "rudder_deg",
                "tv_pitch_deg", "tv_yaw_deg", "tv_roll_deg")
COMMANDS = COMMANDS_DEG + ("throttle",)


@dataclass(frozen=True)
class OpenLoopParams:
    """Constants (deg, throttle 0..1 or None = initial) and an optional table (columns, rows)."""

    constants: dict[str, float]
    table_file: Path | None = None
    table_columns: tuple[str, ...] = ()
    table_rows: tuple[tuple[float, ...], ...] = ()

    @classmethod
    def from_mapping(cls, mapping: Mapping, source: Path) -> "OpenLoopParams":
        constants: dict[str, float] = {}
        table_file = None
        for key, value in mapping.items():
            if key == "table":
                if not isinstance(value, str):
                    raise InputError(f"{source}: [controller] table: expected a CSV file path, got {value!r}")
                table_file = (Path(source).parent / value).resolve()
                continue
            if key not in COMMANDS:
                raise InputError(f"{source}: unknown key [controller] {key}{nearest_hint(key, COMMANDS + ('table',))}; "
                                 f"open-loop expects table, {', '.join(COMMANDS)}")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InputError(f"{source}: [controller] {key}: expected a number, got {value!r}")
            if key == "throttle" and not 0.0 <= value <= 1.0:
                raise InputError(f"{source}: [controller] throttle: expected a number in [0, 1], got {value!r}")
            constants[key] = float(value)
        if table_file is None:
            return cls(constants)
        columns, rows = read_table(table_file)
        both = set(columns) & set(constants)
        if both:
            raise InputError(f"{source}: [controller] {sorted(both)[0]}: given both as a constant and "
                             f"as a column of {table_file}")
        return cls(constants, table_file, columns, rows)


def read_table(path: Path) -> tuple[tuple[str, ...], tuple[tuple[float, ...], ...]]:
    """(command columns, rows of (time_s, values...)) from a CSV command table."""
    try:
        with open(path, newline="") as fh:
            lines = list(csv.reader(fh))
    except FileNotFoundError:
        raise InputError(f"{path}: command table not found") from None
    if not lines or not lines[0] or lines[0][0].strip() != "time_s":
        raise InputError(f"{path}: line 1: expected a header starting with time_s")
    header = tuple(h.strip() for h in lines[0][1:])
    for name in header:
        if name not in COMMANDS:
            raise InputError(f"{path}: line 1: unknown column {name!r}{nearest_hint(name, COMMANDS)}")
    rows = []
    for n, line in enumerate(lines[1:], start=2):
        if not line:
            continue
        if len(line) != len(header) + 1:
            raise InputError(f"{path}: line {n}: expected {len(header) + 1} values, got {len(line)}")
        try:
            row = tuple(float(x) for x in line)
        except ValueError:
            raise InputError(f"{path}: line {n}: expected numbers, got {','.join(line)}") from None
        if not all(math.isfinite(x) for x in row):
            raise InputError(f"{path}: line {n}: expected finite numbers")
        if "throttle" in header and not 0.0 <= row[1 + header.index("throttle")] <= 1.0:
            raise InputError(f"{path}: line {n}, column throttle: expected a number in [0, 1]")
        if rows and row[0] <= rows[-1][0]:
            raise InputError(f"{path}: line {n}: time_s must increase, {row[0]:g} after {rows[-1][0]:g}")
        rows.append(row)
    if not rows:
        raise InputError(f"{path}: expected at least one data row")
    return header, tuple(rows)


class OpenLoopController:
    """Replays commands; ``step`` is a table look-up, independent of the state."""

    def __init__(self, params: OpenLoopParams, initial_throttle: float = 1.0):
        self._given = dict(params.constants)
        self._initial_throttle = initial_throttle
        self._columns = params.table_columns
        self._times = [row[0] for row in params.table_rows]
        self._values = [row[1:] for row in params.table_rows]
        self._constant: dict[str, float] = {}
        self._fixed: EffectorCommands | None = None

    @staticmethod
    def _commands(values: Mapping[str, float]) -> EffectorCommands:
        r = math.pi / 180.0
        return EffectorCommands(values["stab_left_deg"] * r, values["stab_right_deg"] * r,
                                values["aileron_deg"] * r, values["rudder_deg"] * r,
                                values["tv_pitch_deg"] * r, values["tv_yaw_deg"] * r,
                                values["tv_roll_deg"] * r, values["throttle"])

    def reset(self, initial_state: FlightState) -> None:
        """Hold what is not commanded at the initial positions (deg) and throttle."""
        s, d = initial_state, 180.0 / math.pi
        start = {"stab_left_deg": s.stab_left_rad * d, "stab_right_deg": s.stab_right_rad * d,
                 "aileron_deg": s.aileron_rad * d, "rudder_deg": s.rudder_rad * d,
                 "tv_pitch_deg": s.tv_pitch_rad * d,
                 "tv_yaw_deg": s.tv_yaw_rad * d,
                 "tv_roll_deg": s.tv_roll_rad * d,
                 "throttle": self._initial_throttle}
        self._constant = start | self._given
        self._fixed = None if self._columns else self._commands(self._constant)

    def step(self, t_s: float, state: FlightState) -> EffectorCommands:
        """Commands at time t (s): table interpolated linearly, held beyond its ends."""
        if self._fixed is not None:
            return self._fixed
        times = self._times
        i = bisect.bisect_right(times, t_s)
        if i == 0:
            row = self._values[0]
        elif i == len(times):
            row = self._values[-1]
        else:
            w = (t_s - times[i - 1]) / (times[i] - times[i - 1])
            row = [a + w * (b - a) for a, b in zip(self._values[i - 1], self._values[i])]
        values = dict(self._constant)
        values.update(zip(self._columns, row))
        return self._commands(values)
