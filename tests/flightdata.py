"""Replay a recorded HARV flight through the JSBSim model: start from the recorded state, drive
the recorded surface and vectoring inputs, and compare the response over a short horizon."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import jsbsim
import numpy as np
import pandas as pd

from aircraft import jsbsim_root
from aircraft.model import load_airframe

FLIGHT_DIR = Path(__file__).parent / "data" / "flight"
CHANNELS = ("alpha_deg", "beta_deg", "p_dps", "q_dps", "r_dps", "vt_fps", "phi_deg", "theta_deg")
_JSBSIM = {"alpha_deg": "aero/alpha-deg", "beta_deg": "aero/beta-deg", "p_dps": "velocities/p-rad_sec",
           "q_dps": "velocities/q-rad_sec", "r_dps": "velocities/r-rad_sec", "vt_fps": "velocities/vt-fps",
           "phi_deg": "attitude/phi-rad", "theta_deg": "attitude/theta-rad"}
# Recorded input column -> (JSBSim command properties it drives).
_INPUTS = {"stab_deg": ("fcs/stab-left-cmd-rad", "fcs/stab-right-cmd-rad"), "aileron_deg": ("fcs/aileron-cmd-rad",),
           "rudder_deg": ("fcs/rudder-cmd-rad",), "tv_pitch_deg": ("fcs/tv-pitch-cmd-rad",),
           "tv_yaw_deg": ("fcs/tv-yaw-cmd-rad",), "tv_roll_deg": ("fcs/tv-roll-cmd-rad",)}


@dataclass(frozen=True)
class Replay:
    time_s: np.ndarray
    model: dict[str, np.ndarray]
    record: dict[str, np.ndarray]
    stab_offset_deg: float

    def rms_error(self, channel: str) -> float:
        return float(np.sqrt(np.mean((self.model[channel] - self.record[channel]) ** 2)))

    def max_error(self, channel: str) -> float:
        return float(np.max(np.abs(self.model[channel] - self.record[channel])))


def throttle_for_thrust(thrust_lbf: float, alt_ft: float, mach: float) -> float:
    """The f18harv throttle command (0..1) whose steady thrust is ``thrust_lbf`` per engine."""
    engine = load_airframe().engine
    ab = float(engine.max_thrust_lbf(alt_ft, mach))
    dry = ab * engine.milthrust_lbf / engine.maxthrust_lbf
    if thrust_lbf <= dry:
        return 0.5 * math.sqrt(max(thrust_lbf, 0.0) / dry)
    return min(1.0, 0.5 + 0.5 * (thrust_lbf - dry) / (ab - dry))


def _initial_qdot_dps2(rec: pd.DataFrame, window_s: float = 0.2) -> float:
    """Recorded qdot at t = 0 (deg/s^2): slope of a line fitted over ``window_s``."""
    head = rec[rec.time_s <= window_s]
    return float(np.polyfit(head.time_s, head.q_dps, 1)[0])


def replay(record_file: str, horizon_s: float, signs: dict[str, float] | None = None,
           rate_hz: float = 120.0) -> Replay:
    """Fly the first ``horizon_s`` seconds of a record; ``signs`` flips recorded input columns.

    The model's pitch trim differs from the aircraft's (the record's CG is 3.3 in aft of the
    model's, flaps are scheduled, weights differ), so, as in a proof-of-match, a constant
    stabilator offset is solved first so that the initial qdot equals the record's; the recorded
    inputs then drive the model from there. Lateral inputs get no offset."""
    rec = pd.read_csv(FLIGHT_DIR / record_file)
    rec = rec[rec.time_s <= horizon_s + 1e-9]
    signs = {k: 1.0 for k in _INPUTS} | (signs or {})
    base = _start(rec, signs, 0.0, rate_hz)[1]
    bias = (_initial_qdot_dps2(rec) - base) / (_start(rec, signs, 1.0, rate_hz)[1] - base)
    fdm, _ = _start(rec, signs, bias, rate_hz)
    return _fly(fdm, rec, signs, bias, rate_hz)


def _start(rec: pd.DataFrame, signs: dict[str, float], stab_offset_deg: float, rate_hz: float):
    """A JSBSim instance at the record's first state, and its qdot (deg/s^2)."""
    r0 = rec.iloc[0]
    fdm = jsbsim.FGFDMExec(str(jsbsim_root()))
    fdm.set_debug_level(0)
    fdm.load_model("f18harv")
    fdm.set_dt(1.0 / rate_hz)
    a, b, v = math.radians(r0.alpha_deg), math.radians(r0.beta_deg), r0.vt_fps
    fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = (
        v * math.cos(a) * math.cos(b), v * math.sin(b), v * math.sin(a) * math.cos(b))
    fdm["ic/phi-rad"], fdm["ic/theta-rad"], fdm["ic/psi-true-rad"] = (
        math.radians(r0.phi_deg), math.radians(r0.theta_deg), math.radians(r0.psi_deg))
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = (
        math.radians(r0.p_dps), math.radians(r0.q_dps), math.radians(r0.r_dps))
    fdm["ic/h-sl-ft"] = r0.alt_ft
    fdm["propulsion/tank[0]/contents-lbs"] = max(0.0, r0.weight_lbf - fdm["inertia/empty-weight-lbs"])
    for i, side in enumerate(("left", "right")):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = throttle_for_thrust(r0[f"thrust_{side}_lbf"], r0.alt_ft, r0.mach)
    _drive(fdm, rec, signs, stab_offset_deg, 0.0)
    fdm["propulsion/set-running"] = -1
    fdm.run_ic()
    fdm["propulsion/fuel_freeze"] = 1
    return fdm, math.degrees(fdm["accelerations/qdot-rad_sec2"])


def _drive(fdm, rec: pd.DataFrame, signs: dict[str, float], stab_offset_deg: float, t: float) -> None:
    """Set every command property from the record at time ``t`` (plus the stabilator offset)."""
    for column, props in _INPUTS.items():
        value = signs[column] * float(np.interp(t, rec.time_s.to_numpy(), rec[column].to_numpy()))
        value += stab_offset_deg if column == "stab_deg" else 0.0
        for prop in props:
            fdm[prop] = math.radians(value)


def _fly(fdm, rec: pd.DataFrame, signs: dict[str, float], stab_offset_deg: float, rate_hz: float) -> Replay:
    t_rec = rec.time_s.to_numpy()
    model = {c: [] for c in CHANNELS}
    for t_sample in t_rec:
        while fdm.get_sim_time() < t_sample - 0.5 / rate_hz:
            _drive(fdm, rec, signs, stab_offset_deg, fdm.get_sim_time())
            fdm.run()
        for c in CHANNELS:
            x = fdm[_JSBSIM[c]]
            model[c].append(x if c.endswith("_fps") or c in ("alpha_deg", "beta_deg") else math.degrees(x))
    return Replay(t_rec, {c: np.array(x) for c, x in model.items()},
                  {c: rec[c].to_numpy() for c in CHANNELS}, stab_offset_deg)
