"""The Herbst problems' path constraints, declared once, and their check on the output table.

The collocation imposes its path constraints at the collocation points only (interval ends and
midpoints); the reference table a controller tracks samples the interpolant between them every
``dt_s``. ``constraints(cfg, limits)`` lists every path constraint a ``HerbstConfig`` imposes, each
with its bounds in the unit of the table; ``dense_check(table, cfg, airframe, margins)`` evaluates
them on every row of the table (the rates by central differences of its angles, as a controller's
feed-forward sees them; n_z and the pitch trim from the table's states with the optimiser's point
mass; the roll-yaw ratio from the table's moment margins, ``trajectory.feasibility``) and says by how
much each leaves its bounds. ``herbst_solve.solve_collocation`` refines the mesh while a constraint
leaves its bounds by more than its tolerance (``TOLERANCE``); ``annotate_reference`` writes the
check of a table written before into its sidecar (``harv optimise annotate``).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from aircraft.errors import InputError
from aircraft.files import atomic_write

from trajectory.herbst_model import CONTROLS, IX, STATES
from trajectory.herbst_problems import (GAMMA_MAX_DEG, HerbstConfig, lateral_margin, pitch_margin, rate_limits,
                                        state_bounds)

if TYPE_CHECKING:
    from aircraft.model import Airframe, Limits

# How far a constraint may leave its bounds on the table before the mesh is refined:
# - state bounds: the table is clipped to them (``herbst_solve.clip_to_bounds``), so only the
#   CSV's 9 significant digits remain;
# - n_z: 0.01 g, the cubic state interpolation between constrained points (0.0002 g seen on the
#   paper problem at 2.5 g on 32 intervals per stage);
# - rates: 10 % of the bound: the quadratic control interpolant between nodes where the bound
#   is active overshoots it (up to 25 % in theory), and a finer mesh narrows the overshoot in
#   time more than in size (the min-time mu rate: 8.6, 7.8, 1.4 % on 12, 24, 40 intervals);
# - pitch trim: 0.01 of the stabilator range (0.34 deg for -24..10): the trimming stabilator
#   between constrained points on 20 intervals per stage (0.0052 on the moment-feasible paper
#   reference the study solves; 0.012 on 16 and 0.018 on 8 intervals of the trimmed paper problem);
# - roll-yaw needed/available: 0.02, the table's finite differences against the solver's
#   interpolant derivatives (tests/test_trajectory_feasibility.py);
# - pitch acceleration needed/available: 0.1, the same finite differences where alpha arrives at
#   a state bound between collocation points and the table is clipped to it (a kink: 0.31 against
#   0.25 for 0.1 s on the moment-feasible paper reference, where alpha reaches -4 deg).
STATE_TOLERANCE = 1e-6
TOLERANCE = {"nz_g": 0.01, "rate_share": 0.1, "pitch_trim_share": 0.01, "lateral_ratio": 0.02,
             "pitch_accel_ratio": 0.1}


@dataclass(frozen=True)
class PathConstraint:
    """lower <= column <= upper on every row (``unit`` the column's), within ``tolerance``."""

    name: str
    lower: float
    upper: float
    unit: str
    tolerance: float
    what: str


def _rate_of(column: str) -> str:
    return column.replace("_deg", "_rate_dps")


def constraints(cfg: HerbstConfig, limits: Limits) -> list[PathConstraint]:
    """Every path constraint ``cfg`` imposes (``herbst_problems.build``): state bounds, n_z
    (eq. 5), the vector angles (eq. 3) and rates (eq. 4, 0 when held), the alpha and mu rates,
    the pitch trim and the roll-yaw moments when constrained."""
    lb, ub = state_bounds(cfg, limits)
    deg = np.degrees
    held = not cfg.vector_force
    out = [PathConstraint("v_mps", lb[IX["v_mps"]], ub[IX["v_mps"]], "m/s", STATE_TOLERANCE,
                          "speed bounds"),
           PathConstraint("gamma_deg", deg(lb[IX["gamma_rad"]]), deg(ub[IX["gamma_rad"]]), "deg",
                          STATE_TOLERANCE, "flight-path angle bounds"),
           PathConstraint("h_m", lb[IX["h_m"]], ub[IX["h_m"]], "m", STATE_TOLERANCE,
                          "altitude at least the start's"),
           PathConstraint("alpha_deg", *cfg.alpha_bounds_deg, "deg", STATE_TOLERANCE, "alpha range"),
           PathConstraint("nz_g", *cfg.nz_bounds_g, "g", TOLERANCE["nz_g"], "load factor, eq. 5")]
    for name, state in (("tv_pitch_deg", "tv_pitch_rad"), ("tv_yaw_deg", "tv_yaw_rad")):
        lo, hi = (0.0, 0.0) if held else (deg(lb[IX[state]]), deg(ub[IX[state]]))
        out.append(PathConstraint(name, lo, hi, "deg", STATE_TOLERANCE,
                                  "vector held at 0" if held else "vector angle limits, eq. 3"))
    rates = rate_limits(cfg, limits)
    for column, control, rate in zip(("alpha_deg", "mu_deg", "tv_pitch_deg", "tv_yaw_deg"),
                                     CONTROLS, rates):
        bound = 0.0 if held and column.startswith("tv_") else deg(rate)
        out.append(PathConstraint(_rate_of(column), -bound, bound, "deg/s",
                                  max(TOLERANCE["rate_share"] * bound, STATE_TOLERANCE),
                                  f"{control} bound (finite differences of the table)"))
    if cfg.use_trim_constraint:
        out.append(PathConstraint("pitch_trim_share", pitch_margin(cfg), np.inf, "of range",
                                  TOLERANCE["pitch_trim_share"],
                                  "trimming stabilator's distance to its nearer limit"))
    if cfg.moment_feasibility:
        out.append(PathConstraint("lateral_ratio", -np.inf, 1.0 - lateral_margin(cfg), "",
                                  TOLERANCE["lateral_ratio"],
                                  "roll-yaw moment needed / available (feasibility.py)"))
        out.append(PathConstraint("pitch_accel_ratio", -np.inf, cfg.pitch_accel_fraction, "",
                                  TOLERANCE["pitch_accel_ratio"],
                                  "pitch moment needed to turn alpha / available (feasibility.py)"))
    return out


def table_states(table: pd.DataFrame) -> np.ndarray:
    """The point-mass states (n, 10) of a reference table's rows."""
    x = np.empty((len(table), len(STATES)))
    for name in STATES:
        column = name.replace("_rad", "_deg")
        values = table[column].to_numpy(float)
        x[:, IX[name]] = np.radians(values) if name.endswith("_rad") else values
    return x


def column_values(table: pd.DataFrame, cfg: HerbstConfig, airframe: Airframe,
                  margins: pd.DataFrame | None = None) -> dict[str, np.ndarray]:
    """The constrained quantities on every row of ``table`` (keys: ``PathConstraint.name``)."""
    t = table["time_s"].to_numpy(float)
    out = {c: table[c].to_numpy(float) for c in ("v_mps", "gamma_deg", "h_m", "alpha_deg",
                                                 "tv_pitch_deg", "tv_yaw_deg")}
    for column in ("alpha_deg", "mu_deg", "tv_pitch_deg", "tv_yaw_deg"):
        angle = table[column].to_numpy(float)
        if column == "mu_deg":
            angle = np.degrees(np.unwrap(np.radians(angle)))
        out[_rate_of(column)] = np.gradient(angle, t)
    model = cfg.model(airframe)
    d = model.evaluate(table_states(table), np.zeros((len(table), len(CONTROLS))))
    out["nz_g"] = d["nz_g"]
    lo, hi = model.stab_limits_rad
    stab = d["stab_trim_rad"]
    out["pitch_trim_share"] = np.minimum(stab - lo, hi - stab) / (hi - lo)
    if margins is not None:
        out["lateral_ratio"] = margins["lateral_ratio"].to_numpy(float)
        out["pitch_accel_ratio"] = margins["pitch_accel_ratio"].to_numpy(float)
    return out


def dense_check(table: pd.DataFrame, cfg: HerbstConfig, airframe: Airframe,
                margins: pd.DataFrame | None = None) -> dict:
    """Each path constraint of ``cfg`` on every row of ``table``: its bounds, the range of its
    values, the largest excess beyond the bounds (0 within) and where, its tolerance; and
    ``within_tolerance`` for all (``margins``: the table's moment margins, for the roll-yaw)."""
    values = column_values(table, cfg, airframe, margins)
    t = table["time_s"].to_numpy(float)
    entry, exceeding = {}, []
    for c in constraints(cfg, airframe.limit_sets[cfg.limit_set]):
        v = values[c.name]
        excess = np.maximum(np.maximum(c.lower - v, v - c.upper), 0.0)
        i = int(np.argmax(excess))
        ok = bool(excess[i] <= c.tolerance)
        entry[c.name] = {"bounds": [_finite(c.lower), _finite(c.upper)], "unit": c.unit,
                         "range": [round(float(v.min()), 6), round(float(v.max()), 6)],
                         "excess": float(excess[i]), "at_s": round(float(t[i]), 3),
                         "tolerance": c.tolerance, "within_tolerance": ok, "what": c.what}
        if not ok:
            exceeding.append(c.name)
    return {"rows": len(table), "dt_s": round(float(np.median(np.diff(t))), 6),
            "constraints": entry, "exceeding": exceeding, "within_tolerance": not exceeding}


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def describe(check: dict) -> str:
    """One line: the constraints beyond tolerance, by how much and where."""
    parts = []
    for name in check["exceeding"]:
        c = check["constraints"][name]
        parts.append(f"{name} by {c['excess']:.4g} {c['unit']} at {c['at_s']} s "
                     f"(tolerance {c['tolerance']:.3g})".replace("  ", " "))
    return "; ".join(parts) if parts else "every path constraint within tolerance"


def recorded_config(meta: dict) -> HerbstConfig:
    """The ``HerbstConfig`` a reference sidecar records (lists back to tuples; keys a sidecar
    written before a setting existed take its default, except ``moment_feasibility`` and
    ``gamma_max_deg``: a sidecar without them predates them, so it was solved without that
    formulation and with the point mass's own gamma bound, though the moment-feasible default is
    on for min-time now and bounds gamma closer)."""
    config = {k: tuple(v) if isinstance(v, list) else v for k, v in meta["config"].items()}
    config.setdefault("moment_feasibility", False)
    config.setdefault("gamma_max_deg", GAMMA_MAX_DEG)
    return HerbstConfig.for_problem(config.pop("problem"), **config)


def annotate_reference(csv_path: str | os.PathLike, airframe: Airframe) -> dict:
    """The dense check of a written reference (its CSV, its sidecar's config and, when the roll-yaw
    is constrained, its FILE.margins.csv), written into the sidecar's ``dense_check`` (the meshes it
    was solved on kept, else the sidecar's ``intervals_per_stage``). Returns the entry."""
    path = Path(csv_path)
    side = path.with_suffix(".json")
    try:
        meta = json.loads(side.read_text())
        cfg = recorded_config(meta)
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as err:
        raise InputError(f"{side}: not a reference sidecar harv wrote ({type(err).__name__}: {err})") \
            from None
    margins_file = path.with_name(path.stem + ".margins.csv")
    margins = pd.read_csv(margins_file) if cfg.moment_feasibility else None
    check = dense_check(pd.read_csv(path), cfg, airframe, margins)
    before = meta.get("dense_check") or {}
    meshes = before.get("mesh_intervals_per_stage", (
        [meta["solver"]["intervals_per_stage"]] if meta.get("method") == "collocation" else None))
    warning = None if check["within_tolerance"] else (
        f"the table leaves its path constraints beyond tolerance: {describe(check)}")
    meta["dense_check"] = {**check, "mesh_intervals_per_stage": meshes, "warning": warning}
    atomic_write(side, lambda fh: fh.write(json.dumps(meta, indent=2) + "\n"))
    return meta["dense_check"]
