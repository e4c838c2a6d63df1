"""``harv export acmi RUN_DIR|BATCH_DIR --out FILE.acmi``: a run (or every run of a batch) as a
Tacview flight recording, ACMI 2.2 text.

What the file holds:

* the header: ``FileType=text/acmi/tacview``, ``FileVersion=2.2``, then global properties on object
  ``0``: ``ReferenceTime=2000-01-01T00:00:00Z`` (a fixed epoch, so the same run gives the same
  bytes; ``#t`` is the log's ``time_s`` after it), ``ReferenceLongitude=0,ReferenceLatitude=0``
  (so object coordinates are plain degrees), ``DataSource=harv``, ``Title`` (the folder's name);
* one frame ``#t`` per kept time, the log decimated to ``--rate-hz`` (default 30): a row is kept
  when it is the first in its ``1/rate`` interval of ``time_s`` (its ``floor(t * rate)`` differs from
  the previous row's; times taken 1e-6 s later, as the log rounds them), and the last row always
  is; frame times are written as the log writes them (9 significant digits); a rate above the log's keeps every row;
* per run, the aircraft: id ``0x100 * n + 1`` (hex, n = 1, 2, ... in run order),
  ``T=lon|lat|alt|roll|pitch|yaw`` from ``y_m``, ``x_m``, ``h_m`` (metres above the origin, written
  as the altitude) and ``phi_deg|theta_deg|psi_deg``; the first line also gives
  ``Type=Air+FixedWing,Name=F-18 HARV,Pilot=<run folder>,Color=Blue``. Every line gives ``AOA``
  (``alpha_deg``), ``AOS`` (``beta_deg``), ``TAS`` (``v_mps``) and ``Mach`` when logged, and custom
  properties named as the log's columns: ``mu_deg`` and every effector and signal column of the
  aircraft's effector table (``meta.json`` "aircraft"."effectors_file") that the log has;
* per run whose ``meta.json`` names a reference table (``scenario.reference.file``) with ``x_m,
  y_m, h_m``: the reference path, id ``0x100 * n + 2``, ``Type=Air+FixedWing,Name=Reference path,
  Pilot=<run folder> reference,Color=Green`` on its first line, its
  position interpolated linearly onto the kept times (inside its time range only) and its
  attitude ``mu|gamma|chi`` (the wind-axis angles, standing in for roll, pitch and yaw; chi
  unwrapped before interpolating). A table without positions gives no reference object.

Positions: the log's flat-Earth metres (x north, y east, from the run's origin) become degrees about
latitude 0, longitude 0 with the WGS84 radii there: ``lat = x / M0``, ``lon = y / (N0 cos lat)``
(radians; M0 = a (1 - e^2) = 6335439.327 m the meridian radius, N0 = a = 6378137 m the prime
vertical radius at the equator). Written with 10 decimals of a degree (about 0.01 mm), altitude
and angles with 3 and 4 decimals.

A BATCH_DIR (no ``log.csv`` of its own) gives one file with every run folder in it that has a
``log.csv`` (in name order; folders without one, unfinished or failed runs, are left out and
counted): all runs share the timeline, each with its own ids. Bad input (no ``log.csv``, a malformed
log or meta.json, a missing column or table, an --out that exists without --force) is one line,
exit 2, and nothing written.
"""

from __future__ import annotations

import argparse
import math
from collections import defaultdict
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft.effectors import read_effectors
from aircraft.errors import InputError
from aircraft.files import atomic_write, check_out_file
from harness.runlog import LOG_NAME, read_log, read_meta

REFERENCE_TIME = "2000-01-01T00:00:00Z"
WGS84_A_M = 6378137.0
WGS84_E2 = 6.69437999014e-3
MERIDIAN_RADIUS_M = WGS84_A_M * (1.0 - WGS84_E2)      # M at latitude 0
PRIME_VERTICAL_RADIUS_M = WGS84_A_M                   # N at latitude 0
DEFAULT_RATE_HZ = 30.0
TIME_EPS_S = 1e-6     # logs keep 9 significant digits: 4/120 s is 0.0333333333, in the interval from 1/30 s
REQUIRED = ("time_s", "x_m", "y_m", "h_m", "phi_deg", "theta_deg", "psi_deg", "alpha_deg", "beta_deg")
STANDARD = (("AOA", "alpha_deg"), ("AOS", "beta_deg"), ("TAS", "v_mps"), ("Mach", "mach"))
DEG_DIGITS, ALT_DIGITS, ANGLE_DIGITS = 10, 3, 4


def register(subparsers: argparse._SubParsersAction) -> None:
    export = subparsers.add_parser("export", help="write runs in another program's format")
    formats = export.add_subparsers(dest="format", required=True, metavar="FORMAT")
    acmi = formats.add_parser("acmi", help="a run or a batch as a Tacview recording (ACMI 2.2 text)",
                              formatter_class=argparse.RawDescriptionHelpFormatter, description=__doc__)
    acmi.add_argument("source", metavar="RUN_DIR|BATCH_DIR",
                      help="a run folder (log.csv, meta.json) or a folder of run folders")
    acmi.add_argument("--out", required=True, metavar="FILE.acmi",
                      help="the recording: must not exist (unless --force); written whole, through a temporary file")
    acmi.add_argument("--force", action="store_true", help="replace FILE.acmi if it exists")
    acmi.add_argument("--rate-hz", type=float, default=DEFAULT_RATE_HZ, metavar="HZ",
                      help=f"frames per second kept from the log (default {DEFAULT_RATE_HZ:g})")
    acmi.set_defaults(func=_export)


def _export(args: argparse.Namespace) -> int:
    out = check_out_file(args.out, args.force)
    text, runs, skipped = export_acmi(Path(args.source), args.rate_hz)
    atomic_write(out, lambda fh: fh.write(text))
    note = f" ({skipped} folder(s) without {LOG_NAME} left out)" if skipped else ""
    print(f"wrote {out}: {runs} run(s){note}")
    return 0


def to_lon_lat(x_m, y_m):
    """(lon_deg, lat_deg) of flat-Earth metres north (x) and east (y) of latitude 0, longitude 0."""
    lat = np.asarray(x_m, dtype=float) / MERIDIAN_RADIUS_M
    lon = np.asarray(y_m, dtype=float) / (PRIME_VERTICAL_RADIUS_M * np.cos(lat))
    return np.degrees(lon), np.degrees(lat)


def from_lon_lat(lon_deg, lat_deg):
    """(x_m, y_m): the inverse of ``to_lon_lat``."""
    lat = np.radians(np.asarray(lat_deg, dtype=float))
    return lat * MERIDIAN_RADIUS_M, np.radians(np.asarray(lon_deg, dtype=float)) * PRIME_VERTICAL_RADIUS_M * np.cos(lat)


def decimate(time_s: np.ndarray, rate_hz: float) -> np.ndarray:
    """Indices of the rows kept: the first of each ``1/rate_hz`` interval of time, and the last."""
    if len(time_s) == 0:
        return np.zeros(0, dtype=int)
    bins = np.floor((np.asarray(time_s) + TIME_EPS_S) * rate_hz)
    keep = np.concatenate(([True], bins[1:] != bins[:-1]))
    keep[-1] = True
    return np.flatnonzero(keep)


def _num(value: float, digits: int) -> str:
    text = f"{value:.{digits}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace(",", "\\,").replace("\n", " ")


def _run_dirs(source: Path) -> tuple[list[Path], int]:
    if (source / LOG_NAME).is_file():
        return [source], 0
    if not source.is_dir():
        raise InputError(f"{source}: no such run or batch folder")
    subs = sorted(p for p in source.iterdir() if p.is_dir() and not p.name.startswith("."))
    runs = [p for p in subs if (p / LOG_NAME).is_file()]
    if not runs:
        raise InputError(f"{source}: no {LOG_NAME} here nor in any folder inside (not a run or batch folder)")
    return runs, len(subs) - len(runs)


def _extra_columns(run_dir: Path, meta: dict, columns: tuple[str, ...]) -> list[str]:
    """mu_deg, then the effector and signal columns of the run's effector table that the log has."""
    try:
        table_path = meta["aircraft"]["effectors_file"]
    except (KeyError, TypeError):
        raise InputError(f"{run_dir / 'meta.json'}: no \"aircraft\".\"effectors_file\"") from None
    if not isinstance(table_path, str):
        raise InputError(f"{run_dir / 'meta.json'}: \"aircraft\".\"effectors_file\" is not a file name")
    table = read_effectors(table_path)
    wanted = ["mu_deg", *(e.column for e in table.effectors), *(c for c, _ in table.signals)]
    return [c for c in dict.fromkeys(wanted) if c in columns]


def _reference(run_dir: Path, meta: dict) -> pd.DataFrame | None:
    """The run's reference table as (time_s, x_m, y_m, h_m, roll, pitch, yaw in degrees), or None."""
    ref = (meta.get("scenario") or {}).get("reference") or {}
    file = ref.get("file") if isinstance(ref, dict) else None
    if not file:
        return None
    path = Path(file)
    try:
        frame = pd.read_csv(path)
    except FileNotFoundError:
        raise InputError(f"{path}: reference table of {run_dir} not found") from None
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError, IsADirectoryError) as err:
        raise InputError(f"{path}: not a readable CSV table ({str(err).splitlines()[0]})") from None
    if not all(c in frame.columns for c in ("time_s", "x_m", "y_m", "h_m")):
        return None
    out = pd.DataFrame({c: pd.to_numeric(frame[c], errors="coerce") for c in ("time_s", "x_m", "y_m", "h_m")})
    for name, angle in (("roll", "mu"), ("pitch", "gamma"), ("yaw", "chi")):
        if f"{angle}_deg" in frame.columns:
            out[name] = pd.to_numeric(frame[f"{angle}_deg"], errors="coerce")
        elif f"{angle}_rad" in frame.columns:
            out[name] = np.degrees(pd.to_numeric(frame[f"{angle}_rad"], errors="coerce"))
        else:
            out[name] = 0.0
    out = out.dropna()
    if len(out) == 0 or not np.all(np.diff(out["time_s"].to_numpy()) > 0):
        raise InputError(f"{path}: reference time_s must increase, with numbers in time_s, x_m, y_m, h_m")
    out["yaw"] = np.degrees(np.unwrap(np.radians(out["yaw"].to_numpy())))
    return out


def _t_field(lon, lat, alt, roll, pitch, yaw) -> str:
    return "T=" + "|".join((_num(lon, DEG_DIGITS), _num(lat, DEG_DIGITS), _num(alt, ALT_DIGITS),
                            _num(roll, ANGLE_DIGITS), _num(pitch, ANGLE_DIGITS), _num(yaw, ANGLE_DIGITS)))


def _run_lines(n: int, run_dir: Path, rate_hz: float) -> list[tuple[float, str]]:
    """(time, object line) of the aircraft and reference of run ``n`` (1-based), in frame order."""
    columns, table = read_log(run_dir)
    meta = read_meta(run_dir)
    if meta is None:
        raise InputError(f"{run_dir / 'meta.json'}: missing or not valid JSON (not a finished run)")
    missing = [c for c in REQUIRED if c not in columns]
    if missing:
        raise InputError(f"{run_dir / LOG_NAME}: no column {missing[0]!r}")
    col = {c: table[:, i] for i, c in enumerate(columns)}
    time_s = col["time_s"]
    if len(time_s) == 0 or not np.all(np.isfinite(time_s)) or np.any(np.diff(time_s) <= 0):
        raise InputError(f"{run_dir / LOG_NAME}: time_s must be finite numbers that increase")
    extras = _extra_columns(run_dir, meta, columns)
    standard = [(k, c) for k, c in STANDARD if c in columns]
    rows = decimate(time_s, rate_hz)
    lon, lat = to_lon_lat(col["x_m"], col["y_m"])
    label = _escape(run_dir.name)
    aircraft_id = f"{0x100 * n + 1:x}"
    lines: list[tuple[float, str]] = []
    first = True
    for i in rows:
        pose = (lon[i], lat[i], col["h_m"][i], col["phi_deg"][i], col["theta_deg"][i], col["psi_deg"][i])
        if not all(math.isfinite(v) for v in pose):
            continue
        fields = [aircraft_id, _t_field(*pose)]
        if first:
            fields += ["Type=Air+FixedWing", "Name=F-18 HARV", f"Pilot={label}", "Color=Blue"]
            first = False
        fields += [f"{k}={_num(col[c][i], ANGLE_DIGITS)}" for k, c in standard if math.isfinite(col[c][i])]
        fields += [f"{c}={_num(col[c][i], ANGLE_DIGITS)}" for c in extras if math.isfinite(col[c][i])]
        lines.append((float(time_s[i]), ",".join(fields)))
    ref = _reference(run_dir, meta)
    if ref is not None:
        rt = ref["time_s"].to_numpy()
        times = time_s[rows]
        times = times[(times >= rt[0] - 1e-9) & (times <= rt[-1] + 1e-9)]
        values = {c: np.interp(times, rt, ref[c].to_numpy()) for c in ("x_m", "y_m", "h_m", "roll", "pitch", "yaw")}
        rlon, rlat = to_lon_lat(values["x_m"], values["y_m"])
        ref_id = f"{0x100 * n + 2:x}"
        for k, t in enumerate(times):
            fields = [ref_id, _t_field(rlon[k], rlat[k], values["h_m"][k], values["roll"][k],
                                       values["pitch"][k], values["yaw"][k])]
            if k == 0:
                fields += ["Type=Air+FixedWing", "Name=Reference path", f"Pilot={label} reference", "Color=Green"]
            lines.append((float(t), ",".join(fields)))
    return lines


def export_acmi(source: Path, rate_hz: float = DEFAULT_RATE_HZ) -> tuple[str, int, int]:
    """(ACMI text, runs exported, folders left out) of a run or batch folder."""
    if not (math.isfinite(rate_hz) and rate_hz > 0):
        raise InputError(f"--rate-hz: expected a positive number, got {rate_hz:g}")
    runs, skipped = _run_dirs(source)
    frames: dict[str, list[str]] = defaultdict(list)
    order: dict[str, float] = {}
    for n, run_dir in enumerate(runs, start=1):
        for t, line in _run_lines(n, run_dir, rate_hz):
            key = f"{t:.9g}"       # as the log writes it
            frames[key].append(line)
            order.setdefault(key, t)
    title = _escape(source.resolve().name)
    out = ["FileType=text/acmi/tacview", "FileVersion=2.2",
           f"0,ReferenceTime={REFERENCE_TIME}", "0,ReferenceLongitude=0,ReferenceLatitude=0",
           "0,DataSource=harv,DataRecorder=harv export acmi", f"0,Title={title}"]
    for key in sorted(frames, key=lambda k: order[k]):
        out.append(f"#{key}")
        out.extend(frames[key])
    return "\n".join(out) + "\n", len(runs), skipped
