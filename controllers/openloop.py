"""The open-loop controller: effector commands from constants or from a time table (CSV).

Command names are the aircraft's command channels (``aircraft.effectors``): ``<channel>_deg`` for a
channel in radians (the HARV's ``stab_left_deg``, ..., ``tv_pitch_deg``, ``tv_roll_deg``),
``<channel>_norm`` for a normalised one, and ``throttle`` (0..1). A table has a ``time_s`` column
(strictly increasing) and any of those columns; between rows it is linearly interpolated, outside
it held. Anything not commanded is held at the commands the flight starts with (the trim's after a
trim).
"""

from __future__ import annotations

import bisect
import csv
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from aircraft.effectors import EffectorTable
from aircraft.errors import InputError, did_you_mean
from aircraft.units import DEG_PER_RAD, RAD_PER_DEG
from controllers.registry import ControllerContext, ControllerType
from controllers.types import EffectorCommands, FlightState

THROTTLE = "throttle"


def command_keys(effectors: EffectorTable) -> tuple[str, ...]:
    """The keys an open-loop command may have for this aircraft: its channels' and ``throttle``."""
    return (*(c.key for c in effectors.channels), THROTTLE)


@dataclass(frozen=True)
class OpenLoopParams:
    """Constants (deg or normalised, throttle 0..1) and an optional table (columns, rows)."""

    constants: dict[str, float]
    table_file: Path | None = None
    table_columns: tuple[str, ...] = ()
    table_rows: tuple[tuple[float, ...], ...] = ()

    @classmethod
    def from_mapping(cls, mapping: Mapping, source: Path, effectors: EffectorTable) -> OpenLoopParams:
        commands = command_keys(effectors)
        constants: dict[str, float] = {}
        table_file = None
        for key, value in mapping.items():
            if key == "table":
                if not isinstance(value, str):
                    raise InputError(f"{source}: [controller] table: expected a CSV file path, got {value!r}")
                table_file = (Path(source).parent / value).resolve()
                continue
            if key not in commands:
                raise InputError(f"{source}: unknown key [controller] {key}{did_you_mean(key, commands + ('table',))}; "
                                 f"open-loop expects table, {', '.join(commands)}")
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InputError(f"{source}: [controller] {key}: expected a number, got {value!r}")
            if key == THROTTLE and not 0.0 <= value <= 1.0:
                raise InputError(f"{source}: [controller] throttle: expected a number in [0, 1], got {value!r}")
            constants[key] = float(value)
        if table_file is None:
            return cls(constants)
        columns, rows = read_table(table_file, commands)
        both = set(columns) & set(constants)
        if both:
            raise InputError(f"{source}: [controller] {sorted(both)[0]}: given both as a constant and "
                             f"as a column of {table_file}")
        return cls(constants, table_file, columns, rows)

    @staticmethod
    def describe() -> list[str]:
        return ["table              a CSV command table (time_s, then any command columns); optional",
                "<channel>_deg      a constant command of a channel in rad (the HARV's stab_left, stab_right, "
                "aileron, rudder, tv_pitch, tv_yaw, tv_roll); default: held where the flight starts",
                "<channel>_norm     a constant command of a normalised channel",
                "throttle           a number in [0, 1]; default: the throttle the flight starts with"]


def read_table(path: Path, commands: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[tuple[float, ...], ...]]:
    """(command columns, rows of (time_s, values...)) from a CSV command table whose columns are
    among ``commands``."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            lines = list(csv.reader(fh))
    except FileNotFoundError:
        raise InputError(f"{path}: command table not found") from None
    except IsADirectoryError:
        raise InputError(f"{path}: a folder, not a command table") from None
    except UnicodeDecodeError as err:
        raise InputError(f"{path}: not UTF-8 text ({err.reason} at byte {err.start})") from None
    except csv.Error as err:
        raise InputError(f"{path}: not a readable CSV table ({err})") from None
    if not lines or not lines[0] or lines[0][0].strip() != "time_s":
        raise InputError(f"{path}: line 1: expected a header starting with time_s")
    header = tuple(h.strip() for h in lines[0][1:])
    for name in header:
        if name not in commands:
            raise InputError(f"{path}: line 1: unknown column {name!r}{did_you_mean(name, commands)}")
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

    def __init__(self, params: OpenLoopParams, effectors: EffectorTable, initial: EffectorCommands):
        self._given = dict(params.constants)
        # (key, factor from the key's unit to the channel's), in channel order
        self._keys = tuple((c.key, RAD_PER_DEG if c.unit == "rad" else 1.0) for c in effectors.channels)
        start = {key: value * (DEG_PER_RAD if f != 1.0 else 1.0)
                 for (key, f), value in zip(self._keys, initial.commands)}
        self._start = start | {THROTTLE: initial.throttle}
        self._columns = params.table_columns
        self._times = [row[0] for row in params.table_rows]
        self._values = [row[1:] for row in params.table_rows]
        self._constant: dict[str, float] = {}
        self._fixed: EffectorCommands | None = None

    def _commands(self, values: Mapping[str, float]) -> EffectorCommands:
        return EffectorCommands(tuple(values[key] * f for key, f in self._keys), values[THROTTLE])

    def reset(self, initial_state: FlightState) -> None:
        """Hold what is not commanded at the commands the flight starts with."""
        self._constant = self._start | self._given
        self._fixed = None if self._columns else self._commands(self._constant)

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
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


def _build(params: OpenLoopParams, context: ControllerContext) -> OpenLoopController:
    return OpenLoopController(params, context.effectors, context.initial)


CONTROLLER_TYPE = ControllerType("open-loop", OpenLoopParams, _build,
                                 summary="commands from constants or a time table")
