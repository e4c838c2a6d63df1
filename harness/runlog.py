"""Run outputs: ``DIR/log.csv`` (fixed ``%.9g`` formatting, so equal runs give equal bytes) and
``DIR/meta.json``, each written to a temporary name in DIR and renamed into place."""

from __future__ import annotations

import functools
import json
import math
import platform
import subprocess
from importlib import metadata
from pathlib import Path

import numpy as np

from aircraft.errors import InputError
from aircraft.files import atomic_write

LOG_NAME = "log.csv"
META_NAME = "meta.json"
FLOAT_FORMAT = "%.9g"


def write_log(out_dir: Path, columns: tuple[str, ...], table: np.ndarray) -> Path:
    """``log.csv``: a header of column names, then one row per controller step, each number
    ``FLOAT_FORMAT`` (the bytes ``np.savetxt`` writes, in about half its time: one format string
    a row, on Python floats)."""
    path = Path(out_dir) / LOG_NAME
    row = ",".join([FLOAT_FORMAT] * table.shape[1]) + "\n"
    text = ",".join(columns) + "\n" + "".join([row % values for values in map(tuple, table.tolist())])
    atomic_write(path, lambda fh: fh.write(text))
    return path


def read_log(run_dir: Path) -> tuple[tuple[str, ...], np.ndarray]:
    """(columns, table) of a run's ``log.csv``."""
    path = Path(run_dir) / LOG_NAME
    try:
        with open(path, encoding="utf-8") as fh:
            columns = tuple(fh.readline().strip().split(","))
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, encoding="utf-8")
        return columns, table.reshape(-1, len(columns))
    except FileNotFoundError:
        raise InputError(f"{path}: run log not found") from None
    except (UnicodeDecodeError, ValueError) as err:
        raise InputError(f"{path}: not a run log harv wrote ({str(err).splitlines()[0]})") from None


def _jsonable(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, Path):
        return str(x)
    return x


def write_meta(out_dir: Path, meta: dict) -> Path:
    """``meta.json`` (NaN written as null)."""
    path = Path(out_dir) / META_NAME
    atomic_write(path, lambda fh: json.dump(_jsonable(meta), fh, indent=2, sort_keys=False) or fh.write("\n"))
    return path


def read_meta(run_dir: Path) -> dict | None:
    """A run's ``meta.json``, or None if it is missing or unreadable (an unfinished run)."""
    try:
        with open(Path(run_dir) / META_NAME) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


@functools.lru_cache(maxsize=1)
def versions() -> dict:
    """Versions of Python, JSBSim and the packages a run depends on."""
    out = {"python": platform.python_version()}
    for pkg in ("harv", "jsbsim", "numpy", "scipy", "casadi", "dask", "distributed"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


@functools.lru_cache(maxsize=1)
def git_commit() -> dict:
    """The checkout's commit and whether it has uncommitted changes (None outside a git checkout)."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}
    return {"commit": head, "dirty": bool(dirty)}


def code_versions() -> dict:
    """``versions()`` and the git commit: what a Dask worker must share with the client for the
    same bytes (importing this module on a worker loads no JSBSim)."""
    return {**versions(), "git commit": git_commit()["commit"]}
