"""``harv compare RUN_DIR GOLDEN_DIR``: every row of a run's log against a golden log, channel by channel.

A golden folder holds

* ``log.csv``: a decimated copy of a reference run's log (``time_s`` and the channels kept; one
  row every ``every_s`` seconds and always the reference's last row);
* ``interp_bound.csv``: for each interval between two consecutive golden rows (``t_from_s``,
  ``t_to_s``) and each channel, how far the reference's full-rate log strays from the golden's
  linear interpolation on that interval (both ends included), rounded up to two significant digits;
* ``meta.json``: the reference's ``status``, ``reason``, ``rate_hz`` and the ``every_s`` kept;
* ``tolerances.toml``, one table per channel::

    [channels.alpha_deg]
    abs = 0.05        # degrees; why this value, in a comment
    rel = 0.0         # fraction of |golden|
    wrap = 360.0      # optional: differences taken modulo this (angles such as chi, mu)

Every row of the run (up to the golden's last time) is compared with the golden interpolated
(linearly; a wrapped channel unwrapped first) onto the run's time. A row passes when
``|run - golden| <= abs + rel * |golden| + bound``, ``bound`` being the interval's value in
``interp_bound.csv``: a run equal to the reference at the reference's times then passes exactly,
and one within ``abs + rel * |golden|`` of the reference at every row passes too (triangle
inequality). A NaN or infinity anywhere in a compared channel of the run fails, named with its
row (0-based, data rows of ``log.csv``) and time. The run's ``status`` and ``reason``
(``meta.json``) must equal the golden's, and the run must end when the golden log ends (to 1e-6 s).
The report gives, per channel, the largest and RMS difference and the time of the worst row.
"""

from __future__ import annotations

import argparse
import io
import json
import math
import tomllib
from dataclasses import dataclass
from decimal import ROUND_CEILING, Context, Decimal
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft.errors import InputError
from aircraft.files import atomic_write

LOG = "log.csv"
TOLERANCES = "tolerances.toml"
BOUNDS = "interp_bound.csv"
META = "meta.json"
TIME_EPS_S = 1e-6   # two times closer than this are the same time (logs keep 9 significant digits)
FLOAT_FORMAT = "%.9g"

EXIT_STATUS = """exit status:
  0  every row of every channel within tolerance, same status and reason, same end time
  1  outside: a row outside tolerance, a NaN or inf in a compared channel, status or reason
     differing from the golden's, or the run ending before or after the golden log
  2  bad input: missing or malformed files or columns, a golden log with NaN or inf, a time
     base that cannot be aligned (different start time or rate_hz)"""


@dataclass(frozen=True)
class Tolerance:
    abs: float
    rel: float = 0.0
    wrap: float | None = None


@dataclass(frozen=True)
class NonFinite:
    """The first NaN or infinity of a run's channel, and how many rows have one."""
    row: int
    time_s: float
    value: float
    count: int


@dataclass(frozen=True)
class ChannelResult:
    channel: str
    max_diff: float           # over the finite rows compared
    rms_diff: float
    worst_time_s: float       # the row furthest beyond (or least inside) its allowance
    worst_allowed: float      # abs + rel * |golden| + bound at that row
    passed: bool
    non_finite: NonFinite | None = None


@dataclass(frozen=True)
class Comparison:
    channels: list[ChannelResult]
    run_end_s: float
    golden_end_s: float
    status: tuple[str, str] = ("", "")          # the run's (status, reason)
    golden_status: tuple[str, str] = ("", "")   # the golden's

    @property
    def ends_match(self) -> bool:
        """The run ends when the golden log does (neither shorter nor longer)."""
        return abs(self.run_end_s - self.golden_end_s) <= TIME_EPS_S

    @property
    def status_matches(self) -> bool:
        return self.status == self.golden_status

    @property
    def passed(self) -> bool:
        return self.ends_match and self.status_matches and all(c.passed for c in self.channels)

    def report(self) -> str:
        lines = [f"{'channel':16s} {'max_diff':>12s} {'rms_diff':>12s} {'worst_at_s':>10s} {'allowed':>10s}  result"]
        for c in self.channels:
            result = "ok" if c.passed else "OUTSIDE"
            if c.non_finite:
                nf = c.non_finite
                result = (f"NON-FINITE: {nf.value} at row {nf.row} (t={nf.time_s:.3f} s)"
                          + (f", {nf.count} rows in all" if nf.count > 1 else ""))
            lines.append(f"{c.channel:16s} {c.max_diff:12.6g} {c.rms_diff:12.6g} {c.worst_time_s:10.3f} "
                         f"{c.worst_allowed:10.4g}  {result}")
        if self.status_matches:
            lines.append(f"status: {_status_text(self.status)}, as in the golden")
        else:
            lines.append(f"status: the run {_status_text(self.status)}, the golden {_status_text(self.golden_status)}")
        if not self.ends_match:
            lines.append(f"time_s: the run ends at {self.run_end_s:.3f} s, the golden log at {self.golden_end_s:.3f} s")
        lines.append("within tolerance" if self.passed else "OUTSIDE tolerance")
        return "\n".join(lines)


def _status_text(status: tuple[str, str]) -> str:
    return f"{status[0]} ({status[1]})" if status[1] else status[0]


def _read_csv(path: Path, what: str) -> pd.DataFrame:
    """``path`` read as CSV; InputError naming it as not ``what`` when it cannot be."""
    try:
        return pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not {what} ({str(err).splitlines()[0]})") from None


def _read_log(path: Path) -> pd.DataFrame:
    if not path.is_file():
        raise InputError(f"{path}: log not found")
    log = _read_csv(path, "a CSV log")
    if "time_s" not in log.columns:
        raise InputError(f"{path}: no time_s column")
    t = log["time_s"].to_numpy(dtype=float)
    if len(t) < 2 or not np.all(np.diff(t) > 0):
        raise InputError(f"{path}: time_s must be increasing, with two or more rows")
    return log


def _column(log: pd.DataFrame, name: str, path: Path) -> np.ndarray:
    try:
        return log[name].to_numpy(dtype=float)
    except ValueError:
        raise InputError(f"{path}: column {name} is not numeric") from None


def _read_meta(path: Path) -> dict:
    try:
        meta = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{path}: not found (the status and reason of the run are compared)") from None
    except (ValueError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not valid JSON ({err})") from None
    if not isinstance(meta, dict) or not isinstance(meta.get("status"), str):
        raise InputError(f"{path}: expected an object with a status string")
    if not isinstance(meta.get("reason") or "", str):
        raise InputError(f"{path}: reason must be a string or null")
    return meta


def _status(meta: dict) -> tuple[str, str]:
    return meta["status"], meta.get("reason") or ""


def read_tolerances(path: Path) -> dict[str, Tolerance]:
    """The per-channel tolerances of a golden folder."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError(f"{path}: tolerance file not found") from None
    return parse_tolerances(text, path)


def parse_tolerances(text: str, path: Path) -> dict[str, Tolerance]:
    """Tolerances from the TOML ``text`` of a tolerance file (``path`` names it in errors)."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"{path}: not valid TOML: {err}") from None
    channels = doc.get("channels")
    if not isinstance(channels, dict) or not channels or set(doc) != {"channels"}:
        raise InputError(f"{path}: expected only [channels.<name>] tables")
    out = {}
    for name, entry in channels.items():
        unknown = set(entry) - {"abs", "rel", "wrap"}
        if unknown or "abs" not in entry:
            raise InputError(f"{path}: channels.{name}: expected keys abs (required), rel, wrap"
                             + (f"; unknown {', '.join(sorted(unknown))}" if unknown else ""))
        values = {k: entry[k] for k in ("abs", "rel", "wrap") if k in entry}
        for key, value in values.items():
            if not isinstance(value, (int, float)) or isinstance(value, bool) or value < 0 or not math.isfinite(value):
                raise InputError(f"{path}: channels.{name}.{key}: expected a non-negative number, got {value!r}")
        out[name] = Tolerance(**{k: float(v) for k, v in values.items()})
    return out


def _wrapped(diff: np.ndarray, wrap: float | None) -> np.ndarray:
    return (diff + wrap / 2) % wrap - wrap / 2 if wrap else diff


def _interpolate(t: np.ndarray, t_gold: np.ndarray, g: np.ndarray, wrap: float | None) -> np.ndarray:
    """The golden ``g`` interpolated linearly onto ``t``; a wrapped channel unwrapped first, so that
    a step from +179 to -179 degrees is 2 degrees, not 358."""
    return np.interp(t, t_gold, np.unwrap(g, period=wrap) if wrap else g)


def _interval(t: np.ndarray, t_gold: np.ndarray) -> np.ndarray:
    """The golden interval (row of ``interp_bound.csv``) of each time: ``t_gold[k] <= t <= t_gold[k+1]``."""
    return np.clip(np.searchsorted(t_gold, t + TIME_EPS_S, side="right") - 1, 0, len(t_gold) - 2)


def _first_non_finite(values: np.ndarray, t: np.ndarray) -> NonFinite | None:
    bad = np.flatnonzero(~np.isfinite(values))
    if not bad.size:
        return None
    return NonFinite(int(bad[0]), float(t[bad[0]]), float(values[bad[0]]), int(bad.size))


def _read_bounds(golden_dir: Path, t_gold: np.ndarray, channels: list[str]) -> dict[str, np.ndarray]:
    path = golden_dir / BOUNDS
    if not path.is_file():
        raise InputError(f"{path}: not found (the golden's interpolation bounds; regenerate the golden)")
    table = _read_csv(path, "a CSV file")
    missing = [c for c in ("t_from_s", "t_to_s", *channels) if c not in table.columns]
    if missing:
        raise InputError(f"{path}: missing columns {', '.join(missing)}")
    t_from, t_to = _column(table, "t_from_s", path), _column(table, "t_to_s", path)
    if (len(table) != len(t_gold) - 1 or np.any(np.abs(t_from - t_gold[:-1]) > TIME_EPS_S)
            or np.any(np.abs(t_to - t_gold[1:]) > TIME_EPS_S)):
        raise InputError(f"{path}: intervals do not match the times of {golden_dir / LOG}")
    bounds = {}
    for name in channels:
        b = _column(table, name, path)
        if not np.all(np.isfinite(b) & (b >= 0)):
            raise InputError(f"{path}: {name}: bounds must be finite and non-negative")
        bounds[name] = b
    return bounds


def compare(run_dir: str | Path, golden_dir: str | Path) -> Comparison:
    """Compare ``run_dir/log.csv`` and ``meta.json`` with the golden folder ``golden_dir``."""
    run_dir, golden_dir = Path(run_dir), Path(golden_dir)
    run, golden = _read_log(run_dir / LOG), _read_log(golden_dir / LOG)
    tolerances = read_tolerances(golden_dir / TOLERANCES)
    run_meta, golden_meta = _read_meta(run_dir / META), _read_meta(golden_dir / META)
    for name in tolerances:
        for where, log in ((golden_dir / LOG, golden), (run_dir / LOG, run)):
            if name not in log.columns:
                raise InputError(f"{where}: missing column {name} (named in {golden_dir / TOLERANCES})")
    t_run, t_gold = _column(run, "time_s", run_dir / LOG), _column(golden, "time_s", golden_dir / LOG)
    if abs(t_run[0] - t_gold[0]) > TIME_EPS_S or t_run[0] > t_gold[-1]:
        raise InputError(f"{run_dir / LOG}: time base {t_run[0]:g}..{t_run[-1]:g} s cannot be aligned with "
                         f"the golden {t_gold[0]:g}..{t_gold[-1]:g} s (the logs must start at the same time)")
    rates = run_meta.get("rate_hz"), golden_meta.get("rate_hz")
    if None not in rates and rates[0] != rates[1]:
        raise InputError(f"{run_dir / META}: rate_hz {rates[0]:g}, the golden's {rates[1]:g}: the golden's "
                         "interpolation bounds hold for its own rate only")
    bounds = _read_bounds(golden_dir, t_gold, list(tolerances))
    n = int(np.searchsorted(t_run, t_gold[-1] + TIME_EPS_S, side="right"))  # rows up to the golden's end
    t = t_run[:n]
    interval = _interval(t, t_gold)
    results = []
    for name, tol in tolerances.items():
        g = _column(golden, name, golden_dir / LOG)
        if not np.all(np.isfinite(g)):
            raise InputError(f"{golden_dir / LOG}: {name}: a golden log must be finite "
                             f"(row {int(np.flatnonzero(~np.isfinite(g))[0])})")
        values = _column(run, name, run_dir / LOG)
        non_finite = _first_non_finite(values, t_run)   # anywhere in the run, compared rows or not
        r = values[:n]
        gi = _interpolate(t, t_gold, g, tol.wrap)
        diff = np.abs(_wrapped(r - gi, tol.wrap))
        allowed = tol.abs + tol.rel * np.abs(_wrapped(gi, tol.wrap)) + bounds[name][interval]
        finite = np.isfinite(diff)
        if finite.any():
            d, a, tf = diff[finite], allowed[finite], t[finite]
            worst = int(np.argmax(d - a))
            stats = float(d.max()), float(np.sqrt(np.mean(d ** 2))), float(tf[worst]), float(a[worst])
            inside = bool(np.all(d <= a))
        else:
            stats, inside = (math.nan, math.nan, math.nan, math.nan), True
        results.append(ChannelResult(name, *stats, passed=inside and non_finite is None, non_finite=non_finite))
    return Comparison(results, float(t_run[-1]), float(t_gold[-1]), _status(run_meta), _status(golden_meta))


def _round_up(value: float) -> str:
    """``value`` rounded up to two significant digits, as text that reads back as no less than it."""
    up = Context(prec=2, rounding=ROUND_CEILING).plus(Decimal(value))   # exact: Decimal(float) is exact
    return f"{float(up):.2g}"   # the float nearest to ``up`` is >= value, as value <= up


def write_golden(run_dir: str | Path, golden_dir: str | Path, tolerances_text: str, every_s: float) -> Path:
    """A golden folder from a run: its log decimated to one row every ``every_s`` seconds (and its
    last row), only the channels ``tolerances_text`` (the TOML of ``tolerances.toml``) names; the
    interpolation bounds of each interval; the run's status, reason and rate."""
    run_dir, golden_dir = Path(run_dir), Path(golden_dir)
    log = _read_log(run_dir / LOG)
    meta = _read_meta(run_dir / META)
    tolerances = parse_tolerances(tolerances_text, golden_dir / TOLERANCES)
    channels = list(tolerances)
    missing = [c for c in channels if c not in log.columns]
    if missing:
        raise InputError(f"{run_dir / LOG}: missing columns {', '.join(missing)}")
    t = _column(log, "time_s", run_dir / LOG)
    for name in channels:
        non_finite = _first_non_finite(_column(log, name, run_dir / LOG), t)
        if non_finite:
            raise InputError(f"{run_dir / LOG}: {name}: {non_finite.value} at row {non_finite.row} "
                             f"(t={non_finite.time_s:.3f} s); a golden log must be finite")
    keep = np.unique(np.append(np.searchsorted(t, np.arange(0.0, t[-1] + 1e-9, every_s) - 1e-9), len(t) - 1))
    text = log.iloc[keep][["time_s", *channels]].to_csv(index=False, float_format=FLOAT_FORMAT, lineterminator="\n")
    stored = pd.read_csv(io.StringIO(text))   # the bounds are of the golden as stored (9 digits)
    t_gold = stored["time_s"].to_numpy(float)
    bounds = {"t_from_s": [FLOAT_FORMAT % v for v in t_gold[:-1]], "t_to_s": [FLOAT_FORMAT % v for v in t_gold[1:]]}
    for name, tol in tolerances.items():
        dev = np.abs(_wrapped(log[name].to_numpy(float) - _interpolate(t, t_gold, stored[name].to_numpy(float),
                                                                      tol.wrap), tol.wrap))
        per_interval = np.maximum(np.maximum.reduceat(dev, keep[:-1]), dev[keep[1:]])  # both ends included
        bounds[name] = [_round_up(float(v)) for v in per_interval]
    golden_meta = {"status": meta["status"], "reason": meta.get("reason") or "",
                   "rate_hz": meta.get("rate_hz"), "every_s": every_s}
    atomic_write(golden_dir / TOLERANCES, lambda fh: fh.write(tolerances_text))
    atomic_write(golden_dir / LOG, lambda fh: fh.write(text))
    atomic_write(golden_dir / BOUNDS, lambda fh: pd.DataFrame(bounds).to_csv(fh, index=False, lineterminator="\n"))
    atomic_write(golden_dir / META, lambda fh: fh.write(json.dumps(golden_meta, indent=2) + "\n"))
    return golden_dir


def register(subparsers: argparse._SubParsersAction) -> None:
    cmp = subparsers.add_parser("compare", help="compare a run's log with a golden log, per channel",
                                description=__doc__.split("\n\n")[0],
                                epilog=next(p for p in __doc__.split("\n\n") if p.startswith("Every row"))
                                + "\n\n" + EXIT_STATUS, formatter_class=argparse.RawDescriptionHelpFormatter)
    cmp.add_argument("run_dir", metavar="RUN_DIR", help="a run folder (log.csv, meta.json)")
    cmp.add_argument("golden_dir", metavar="GOLDEN_DIR",
                     help="a golden folder (log.csv, interp_bound.csv, meta.json, tolerances.toml)")
    cmp.set_defaults(func=_compare)


def _compare(args: argparse.Namespace) -> int:
    result = compare(args.run_dir, args.golden_dir)
    print(result.report())
    return 0 if result.passed else 1
