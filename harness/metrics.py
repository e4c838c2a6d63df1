"""Summary metrics of one flight, from its log table (logged units: degrees, seconds, g)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from aircraft.effectors import EffectorTable
from aircraft.model import Limits
from aircraft.units import wrap_deg

SATURATION_TOL_DEG = 0.01   # an actuator clipped at its limit sits exactly on it; this is float slack
# The metrics of every flight; the saturation times follow, one per limit key of the aircraft's
# effectors (saturation_names).
METRIC_NAMES = ("duration_s", "max_abs_beta_deg", "rms_alpha_error_deg", "max_alpha_error_deg",
                "rms_mu_error_deg", "max_mu_error_deg", "nz_min_g", "nz_max_g", "heading_change_deg",
                "final_speed_mps", "altitude_change_m", "heading_error_deg", "final_gamma_error_deg",
                "final_v_error_mps")


def end_state_errors(col: dict[str, np.ndarray], reference: Mapping[str, np.ndarray]) -> dict[str, float | None]:
    """Where the flight ends against where its reference is at that time (the reference table's
    columns, ``trajectory.reference``): the change of heading flown minus the reference's over the
    same time, wrapped to [-180, 180) deg (``heading_error_deg``); final flight-path angle (deg)
    and speed (m/s) minus the reference's."""
    t_ref = reference["time_s"]
    t_end = float(col["time_s"][-1])
    chi = np.degrees(np.unwrap(np.radians(col["chi_deg"])))
    chi_ref = np.degrees(np.unwrap(np.radians(reference["chi_deg"])))
    turned_ref = float(np.interp(t_end, t_ref, chi_ref) - np.interp(float(col["time_s"][0]), t_ref, chi_ref))
    return {"heading_error_deg": _finite_or_none(float(wrap_deg((chi[-1] - chi[0]) - turned_ref))),
            "final_gamma_error_deg": _finite_or_none(float(col["gamma_deg"][-1] - np.interp(t_end, t_ref,
                                                                                            reference["gamma_deg"]))),
            "final_v_error_mps": _finite_or_none(float(col["v_mps"][-1] - np.interp(t_end, t_ref, reference["v_mps"])))}


def saturation_names(effectors: EffectorTable) -> tuple[str, ...]:
    """``saturated_<limit key>_s`` per limit key of the effector table (the HARV's: stab, aileron,
    rudder, tv_pitch, tv_yaw)."""
    return tuple(f"saturated_{key}_s" for key in effectors.limit_keys)


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _rms(err: np.ndarray) -> float | None:
    err = err[np.isfinite(err)]
    return _finite_or_none(float(np.sqrt(np.mean(err ** 2)))) if err.size else None


def _max_abs(err: np.ndarray) -> float | None:
    err = err[np.isfinite(err)]
    return float(np.max(np.abs(err))) if err.size else None


def summarise(columns: tuple[str, ...], table: np.ndarray, period_s: float, limits: Limits | None,
              effectors: EffectorTable, reference: Mapping[str, np.ndarray] | None = None) -> dict:
    """max |β|, RMS and largest α and μ tracking errors (deg; None without a reference that gives
    them), n_z range, heading change (deg, unwrapped), final speed (m/s), altitude change (m) and
    the time (s) the effectors of each limit key spent at a position limit (``limits``: a limit set
    of ``aircraft.model``; None skips saturation), and with a ``reference`` (its table's columns)
    the end state against it (``end_state_errors``; None without one)."""
    col = {name: table[:, i] for i, name in enumerate(columns)}
    missing = np.full(len(table), np.nan)
    alpha_ref, mu_ref = col.get("alpha_ref_deg", missing), col.get("mu_ref_deg", missing)
    mu_err = wrap_deg(col["mu_deg"] - mu_ref)
    nz = col["nz_g"][np.isfinite(col["nz_g"])]
    beta = np.abs(col["beta_deg"][np.isfinite(col["beta_deg"])])
    out = {
        "duration_s": _finite_or_none(float(col["time_s"][-1])) if len(table) else None,
        "max_abs_beta_deg": _finite_or_none(float(beta.max())) if beta.size else None,
        "rms_alpha_error_deg": _rms(col["alpha_deg"] - alpha_ref),
        "max_alpha_error_deg": _max_abs(col["alpha_deg"] - alpha_ref),
        "rms_mu_error_deg": _rms(mu_err),
        "max_mu_error_deg": _max_abs(mu_err),
        "nz_min_g": _finite_or_none(float(nz.min())) if nz.size else None,
        "nz_max_g": _finite_or_none(float(nz.max())) if nz.size else None,
        "heading_change_deg": None, "final_speed_mps": None, "altitude_change_m": None,
        "heading_error_deg": None, "final_gamma_error_deg": None, "final_v_error_mps": None,
    }
    if len(table):
        chi = np.degrees(np.unwrap(np.radians(col["chi_deg"])))
        out.update(heading_change_deg=_finite_or_none(float(chi[-1] - chi[0])),
                   final_speed_mps=_finite_or_none(float(col["v_mps"][-1])),
                   altitude_change_m=_finite_or_none(float(col["h_m"][-1] - col["h_m"][0])))
        if reference is not None:
            out.update(end_state_errors(col, reference))
    if limits is not None:
        for key, name in zip(effectors.limit_keys, saturation_names(effectors)):
            lim = limits[key]
            lo, hi = math.degrees(lim.min_rad), math.degrees(lim.max_rad)
            at_limit = np.zeros(len(table), dtype=bool)
            for effector in effectors.effectors:
                if effector.limit == key:
                    x = col[effector.column]
                    at_limit |= (x <= lo + SATURATION_TOL_DEG) | (x >= hi - SATURATION_TOL_DEG)
            out[name] = float(np.count_nonzero(at_limit) * period_s)
    return out
