"""An aircraft's effectors, declared once as data: ``<aircraft folder>/effectors.toml``.

Each effector is one physical actuator: its JSBSim position property (rad), its key in the limit
sets, its log column and how it is commanded: by one of the FCS's command *channels*, or by a
weighted sum of channels that several effectors share (the HARV's nozzles take a mean and a
differential pitch). Everything that orders, names, commands or limits effectors reads this
table: the harness adapter and log, the open-loop controller, the on-board model, the allocators,
the metrics and the plots. The file format is described in the HARV's table.

Commands travel as channel values (``EffectorCommands.commands``, in ``channels`` order); a
controller that thinks in effector positions (an allocator's ``u``) turns them into channel values
with ``channels_from_positions``, the exact inverse of the FCS's mixing (weights inverted in
rational arithmetic, so a mean of two nozzles is ``0.5 a + 0.5 b`` and nothing else).
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from aircraft.errors import InputError, did_you_mean, reject_unknown_keys

TABLE_NAME = "effectors.toml"
_EFFECTOR_KEYS = ("name", "command", "position", "limit", "column", "actuator", "effectiveness", "parts")
_PART_KEYS = ("name", "actuator", "effectiveness", "share")
_ENGINE_KEYS = ("thrust_factor", "flameout")


@dataclass(frozen=True)
class Channel:
    """One command input of the FCS: ``name`` (for ``<name>_deg`` / ``<name>_norm`` keys) and its
    JSBSim property, whose name says its unit (``-rad`` or ``-norm``)."""

    name: str
    command: str

    @property
    def unit(self) -> str:
        """"rad" or "norm", from the property's suffix."""
        return "rad" if self.command.endswith("-rad") else "norm"

    @property
    def key(self) -> str:
        """The name a user gives it in degrees (rad channels) or as a fraction (normalised)."""
        return f"{self.name}_deg" if self.unit == "rad" else f"{self.name}_norm"


@dataclass(frozen=True)
class Part:
    """A piece of an effector that can fail alone (one nozzle's yaw vane of a shared yaw
    actuator): its JSBSim actuator, its effectiveness property and its share of the effector's
    effect (0..1)."""

    name: str
    actuator: str | None
    effectiveness: str | None
    share: float


@dataclass(frozen=True)
class Effector:
    """One actuator: its position property (rad), limit-set key (None: no limits), log column,
    its demand as weights of command channels (channel name, weight), and what faults act on:
    its JSBSim actuator component (``<actuator>/malfunction/fail_*``), the property multiplying
    its effect (default 1) and the parts that can fail alone (None / () when the aircraft has
    none)."""

    name: str
    position: str
    limit: str | None
    column: str
    demand: tuple[tuple[str, float], ...]
    actuator: str | None = None
    effectiveness: str | None = None
    parts: tuple[Part, ...] = ()


@dataclass(frozen=True)
class EngineFaults:
    """The properties engine faults set, with ``{engine}`` for the engine's index: the one
    multiplying its thrust, and those that flame it out (the spools' ``fail_zero``)."""

    thrust_factor: str | None
    flameout: tuple[str, ...]


@dataclass(frozen=True)
class EffectorTable:
    """The effectors and command channels of one aircraft, and the logged signals it adds."""

    source: Path
    effectors: tuple[Effector, ...]
    channels: tuple[Channel, ...]
    signals: tuple[tuple[str, str], ...]          # (log column, JSBSim property)
    log_columns: tuple[str, ...] | None           # the aircraft's log column order, if it gives one
    # channel value = sum of weight * effector position, per channel: ((effector index, weight), ...)
    channel_mix: tuple[tuple[tuple[int, float], ...], ...]
    engine_faults: EngineFaults = EngineFaults(None, ())

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(e.name for e in self.effectors)

    @property
    def limit_keys(self) -> tuple[str, ...]:
        """The limit-set keys the effectors use, each once, in effector order."""
        return tuple(dict.fromkeys(e.limit for e in self.effectors if e.limit is not None))

    def index(self, name: str) -> int:
        return self.names.index(name)

    def channel_index(self, name: str) -> int:
        return [c.name for c in self.channels].index(name)

    def channels_from_positions(self, positions: Sequence[float]) -> tuple[float, ...]:
        """Channel values that put the effectors at ``positions`` (effector order, rad)."""
        return tuple(_mix(terms, positions) for terms in self.channel_mix)


def _mix(terms: tuple[tuple[int, float], ...], positions: Sequence[float]) -> float:
    if len(terms) == 1 and terms[0][1] == 1.0:
        return positions[terms[0][0]]
    total = 0.0
    for i, w in terms:
        total += w * positions[i]
    return total


def _inverse(matrix: list[list[Fraction]], source: Path) -> list[list[Fraction]]:
    """The exact inverse of a square rational matrix (Gauss-Jordan); InputError if singular."""
    n = len(matrix)
    rows = [row[:] + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(matrix)]
    for col in range(n):
        pivot = next((r for r in range(col, n) if rows[r][col] != 0), None)
        if pivot is None:
            raise InputError(f"{source}: the effectors' command weights cannot be inverted (two effectors "
                             f"that no channel tells apart)")
        rows[col], rows[pivot] = rows[pivot], rows[col]
        p = rows[col][col]
        rows[col] = [x / p for x in rows[col]]
        for r in range(n):
            if r != col and rows[r][col] != 0:
                f = rows[r][col]
                rows[r] = [a - f * b for a, b in zip(rows[r], rows[col])]
    return [row[n:] for row in rows]


def _string(entry: dict, key: str, where: str) -> str:
    value = entry.get(key)
    if not isinstance(value, str) or not value:
        raise InputError(f"{where} {key}: expected a string, got {value!r}")
    return value


def _optional_string(entry: dict, key: str, where: str) -> str | None:
    return _string(entry, key, where) if key in entry else None


def _parts(entry: dict, where: str) -> tuple[Part, ...]:
    """An effector's ``[[effectors.parts]]``: name, actuator, effectiveness, share in (0, 1]."""
    entries = entry.get("parts", [])
    if not isinstance(entries, list):
        raise InputError(f"{where} parts: expected [[effectors.parts]] entries")
    parts = []
    for n, part in enumerate(entries, start=1):
        at = f"{where} parts #{n}"
        reject_unknown_keys(part, _PART_KEYS, at)
        share = part.get("share")
        if isinstance(share, bool) or not isinstance(share, (int, float)) or not 0.0 < share <= 1.0:
            raise InputError(f"{at} share: expected a number in (0, 1], got {share!r}")
        parts.append(Part(_string(part, "name", at), _optional_string(part, "actuator", at),
                          _optional_string(part, "effectiveness", at), float(share)))
    return tuple(parts)


def _engine_faults(doc: dict, path: Path) -> EngineFaults:
    """``[engines]``: thrust_factor and flameout property patterns with ``{engine}``."""
    table = doc.get("engines", {})
    where = f"{path}: [engines]"
    reject_unknown_keys(table, _ENGINE_KEYS, where)
    flameout = table.get("flameout", [])
    if not isinstance(flameout, list) or not all(isinstance(p, str) and "{engine}" in p for p in flameout):
        raise InputError(f"{where} flameout: expected a list of \"jsbsim/property\" with {{engine}}")
    factor = _optional_string(table, "thrust_factor", where)
    if factor is not None and "{engine}" not in factor:
        raise InputError(f"{where} thrust_factor: expected a \"jsbsim/property\" with {{engine}}, got {factor!r}")
    return EngineFaults(factor, tuple(flameout))


def read_effectors(path: str | Path) -> EffectorTable:
    """Read and check an effector table (TOML); InputError naming the file and the entry."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            doc = tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(f"{path}: effector table not found") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not valid TOML: {err}") from None
    shared = doc.get("channels")
    if not isinstance(shared, dict) or not shared or not all(isinstance(v, str) for v in shared.values()):
        raise InputError(f"{path}: [channels]: expected name = \"jsbsim/property\" entries")
    entries = doc.get("effectors")
    if not isinstance(entries, list) or not entries:
        raise InputError(f"{path}: expected [[effectors]] entries")
    channels = tuple(Channel(name, prop) for name, prop in shared.items())
    effectors = []
    for n, entry in enumerate(entries, start=1):
        where = f"{path}: [[effectors]] #{n}"
        reject_unknown_keys(entry, _EFFECTOR_KEYS, where)
        name = _string(entry, "name", where)
        command = entry.get("command")
        weights = {command: 1.0} if isinstance(command, str) else command
        if not isinstance(weights, dict) or not weights:
            raise InputError(f"{where} command: expected a channel name or a table {{channel = weight}}")
        for channel, weight in weights.items():
            if channel not in shared:
                raise InputError(f"{where} command: channel {channel!r} is not in [channels]"
                                 f"{did_you_mean(channel, shared)}")
            if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not math.isfinite(weight):
                raise InputError(f"{where} command: weight of {channel!r} must be a number, got {weight!r}")
        limit = entry.get("limit")
        if limit is not None and not isinstance(limit, str):
            raise InputError(f"{where} limit: expected a limit-set key (string), got {limit!r}")
        effectors.append(Effector(name, _string(entry, "position", where), limit, _string(entry, "column", where),
                                  tuple((c, float(w)) for c, w in weights.items()),
                                  _optional_string(entry, "actuator", where),
                                  _optional_string(entry, "effectiveness", where), _parts(entry, where)))
    names = [e.name for e in effectors] + [p.name for e in effectors for p in e.parts]
    if len(set(names)) != len(names):
        raise InputError(f"{path}: effector and part names must differ, got {names}")
    if len(channels) != len(effectors):
        raise InputError(f"{path}: {len(effectors)} effectors need as many [channels], the table "
                         f"gives {len(channels)}")
    order = [c.name for c in channels]
    demand = [[Fraction(0)] * len(order) for _ in effectors]       # effector = demand @ channels
    for i, e in enumerate(effectors):
        for channel, weight in e.demand:
            demand[i][order.index(channel)] = Fraction(weight)
    inverse = _inverse(demand, path)                                # channels = inverse @ effectors
    mix = tuple(tuple((j, float(w)) for j, w in enumerate(row) if w != 0) for row in inverse)
    signals = doc.get("signals", {})
    if not isinstance(signals, dict) or not all(isinstance(v, str) for v in signals.values()):
        raise InputError(f"{path}: [signals]: expected column = \"jsbsim/property\" entries")
    log_columns = doc.get("log", {}).get("columns")
    if log_columns is not None and not (isinstance(log_columns, list) and all(isinstance(c, str) for c in log_columns)):
        raise InputError(f"{path}: [log] columns: expected a list of column names")
    return EffectorTable(path, tuple(effectors), channels, tuple(signals.items()),
                         tuple(log_columns) if log_columns is not None else None, mix, _engine_faults(doc, path))


def effector_table_path(aircraft_folder: str | Path) -> Path:
    """Where an aircraft keeps its effector table: beside its XML."""
    return Path(aircraft_folder) / TABLE_NAME
