"""``harv compare RUN_DIR GOLDEN_DIR``: a run's log against a golden log, channel by channel.

A golden folder holds ``log.csv`` (a decimated copy of a reference run's log: ``time_s`` and the
channels kept) and ``tolerances.toml``, one table per channel::

    [channels.alpha_deg]
    abs = 0.05        # degrees; why this value, in a comment
    rel = 0.0         # fraction of |golden|
    wrap = 360.0      # optional: differences taken modulo this (angles such as chi, mu)

The run's log is interpolated (linearly) onto the golden times; a sample passes when
``|run - golden| <= abs + rel * |golden|``. The report gives, per channel, the largest and RMS
difference and the time of the worst sample. Exit status: 0 all within tolerance, 1 some outside
(or the run ends before the golden log does), 2 bad input (missing files or columns, a time base
that cannot be aligned).
"""

from __future__ import annotations

import argparse
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft.errors import InputError
from aircraft.files import atomic_write

LOG = "log.csv"
TOLERANCES = "tolerances.toml"


@dataclass(frozen=True)
class Tolerance:
    abs: float
    rel: float = 0.0
    wrap: float | None = None


@dataclass(frozen=True)
class ChannelResult:
    channel: str
    max_diff: float
    rms_diff: float
    worst_time_s: float
    worst_allowed: float
    passed: bool


@dataclass(frozen=True)
class Comparison:
    channels: list[ChannelResult]
    run_end_s: float
    golden_end_s: float

    @property
    def covers(self) -> bool:
        """The run lasts at least as long as the golden log (to within half a golden step)."""
        return self.run_end_s >= self.golden_end_s - 1e-6

    @property
    def passed(self) -> bool:
        return self.covers and all(c.passed for c in self.channels)

    def report(self) -> str:
        lines = [f"{'channel':16s} {'max_diff':>12s} {'rms_diff':>12s} {'worst_at_s':>10s} {'allowed':>10s}  result"]
        for c in self.channels:
            lines.append(f"{c.channel:16s} {c.max_diff:12.6g} {c.rms_diff:12.6g} {c.worst_time_s:10.3f} "
                         f"{c.worst_allowed:10.4g}  {'ok' if c.passed else 'OUTSIDE'}")
        if not self.covers:
            lines.append(f"time_s: the run ends at {self.run_end_s:.3f} s, the golden log at {self.golden_end_s:.3f} s")
        lines.append("within tolerance" if self.passed else "OUTSIDE tolerance")
        return "\n".join(lines)


def _read_log(path: Path) -> pd.DataFrame:
    if not path.is_file():
        raise InputError(f"{path}: log not found")
    try:
        log = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: not a CSV log ({str(err).splitlines()[0]})") from None
    if "time_s" not in log.columns:
        raise InputError(f"{path}: no time_s column")
    t = log["time_s"].to_numpy(dtype=float)
    if len(t) < 2 or not np.all(np.diff(t) > 0):
        raise InputError(f"{path}: time_s must be increasing, with two or more rows")
    return log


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


def compare(run_dir: str | Path, golden_dir: str | Path) -> Comparison:
    """Compare ``run_dir/log.csv`` with ``golden_dir/log.csv`` under ``golden_dir/tolerances.toml``."""
    run_dir, golden_dir = Path(run_dir), Path(golden_dir)
    run, golden = _read_log(run_dir / LOG), _read_log(golden_dir / LOG)
    tolerances = read_tolerances(golden_dir / TOLERANCES)
    for name in tolerances:
        for where, log in ((golden_dir / LOG, golden), (run_dir / LOG, run)):
            if name not in log.columns:
                raise InputError(f"{where}: missing column {name} (named in {golden_dir / TOLERANCES})")
    t_run, t_gold = run["time_s"].to_numpy(float), golden["time_s"].to_numpy(float)
    if t_gold[0] < t_run[0] - 1e-9 or t_run[-1] < t_gold[0]:
        raise InputError(f"{run_dir / LOG}: time base {t_run[0]:g}..{t_run[-1]:g} s cannot be aligned with "
                         f"the golden {t_gold[0]:g}..{t_gold[-1]:g} s")
    inside = t_gold <= t_run[-1] + 1e-9
    t = t_gold[inside]
    results = []
    for name, tol in tolerances.items():
        g = golden[name].to_numpy(float)[inside]
        r = np.interp(t, t_run, run[name].to_numpy(float))
        diff = r - g
        if tol.wrap:
            diff = (diff + tol.wrap / 2) % tol.wrap - tol.wrap / 2
        diff = np.where(np.isnan(r) & np.isnan(g), 0.0, np.abs(diff))
        allowed = tol.abs + tol.rel * np.abs(np.nan_to_num(g))
        bad = ~(diff <= allowed)  # NaN on one side only is outside
        excess = np.where(np.isnan(diff), np.inf, diff - allowed)
        worst = int(np.argmax(excess))
        finite = diff[np.isfinite(diff)]
        results.append(ChannelResult(name, float(np.nanmax(diff)) if finite.size else math.nan,
                                     float(np.sqrt(np.mean(finite ** 2))) if finite.size else math.nan,
                                     float(t[worst]), float(allowed[worst]), not bool(bad.any())))
    return Comparison(results, float(t_run[-1]), float(t_gold[-1]))


def write_golden(run_dir: str | Path, golden_dir: str | Path, tolerances_text: str, every_s: float) -> Path:
    """A golden folder from a run: its log decimated to one row every ``every_s`` seconds, only
    the channels ``tolerances_text`` (the TOML of ``tolerances.toml``) names."""
    run_dir, golden_dir = Path(run_dir), Path(golden_dir)
    log = _read_log(run_dir / LOG)
    channels = list(parse_tolerances(tolerances_text, golden_dir / TOLERANCES))
    missing = [c for c in channels if c not in log.columns]
    if missing:
        raise InputError(f"{run_dir / LOG}: missing columns {', '.join(missing)}")
    atomic_write(golden_dir / TOLERANCES, lambda fh: fh.write(tolerances_text))
    t = log["time_s"].to_numpy(float)
    keep = np.unique(np.searchsorted(t, np.arange(0.0, t[-1] + 1e-9, every_s) - 1e-9))
    table = log.iloc[keep][["time_s", *channels]]
    atomic_write(golden_dir / LOG, lambda fh: table.to_csv(fh, index=False, float_format="%.9g", lineterminator="\n"))
    return golden_dir


def register(subparsers: argparse._SubParsersAction) -> None:
    cmp = subparsers.add_parser("compare", help="compare a run's log with a golden log, per channel",
                                description=__doc__.split("\n\n")[0])
    cmp.add_argument("run_dir", metavar="RUN_DIR", help="a run folder (log.csv)")
    cmp.add_argument("golden_dir", metavar="GOLDEN_DIR", help="a golden folder (log.csv, tolerances.toml)")
    cmp.set_defaults(func=_compare)


def _compare(args: argparse.Namespace) -> int:
    result = compare(args.run_dir, args.golden_dir)
    print(result.report())
    return 0 if result.passed else 1
