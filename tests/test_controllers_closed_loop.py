"""The NDI controller flying real JSBSim through the harness: alpha steps 10 -> 30 -> 60 -> 30 -> 10
deg and a 90 deg mu step at alpha = 30 deg, from trimmed flight (Mach 0.4, 7620 m), with both
allocators. Prints the step-response table (``pytest -s``).

The gains are not the paper's: with its 30 / 7 1/s the stabilator (40 deg/s) and rudder rate limits
turn any large demand into a saturated limit cycle (the paper's Herbst reference departs too). The
set below halves the bandwidths and clips the desired alpha_dot and mu_dot (deg/s).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from aircraft.model import load_airframe
from harness.run import run_scenario
from harness.scenario import load_scenario
from trajectory.reference import COLUMNS, write_reference

STEP_GAINS = {"k_p": 10.0, "k_q": 10.0, "k_r": 10.0, "k_alpha": 3.0, "k_beta": 3.0, "k_mu": 3.0,
              "alpha_dot_max_dps": 15.0, "mu_dot_max_dps": 15.0}
ALPHA_STEPS = ((0.0, 10.0), (3.0, 30.0), (7.0, 60.0), (11.0, 30.0), (15.0, 10.0))   # (from t_s, alpha_deg)
ALPHA_END_S = 19.0
MU_STEP_S, MU_END_S = 4.0, 12.0
LIMIT_SET = "paper"                          # aileron constrained (eq. 26)
COMMANDS = {"stab_left": "stab", "stab_right": "stab", "aileron": "aileron", "rudder": "rudder",
            "tv_yaw": "tv_yaw"}


def _reference(path, segments, end_s):
    """Piecewise-constant alpha, mu (deg) on a 10 ms grid; other columns zero."""
    t = np.round(np.arange(0.0, end_s + 1e-9, 0.01), 9)
    table = pd.DataFrame({name: np.zeros_like(t) for name in COLUMNS})
    table["time_s"] = t
    for start, alpha, mu in segments:
        table.loc[t >= start - 1e-9, ["alpha_deg", "mu_deg"]] = alpha, mu
    write_reference(path, table, {"made_by": "tests/test_controllers_closed_loop.py"})


def _fly(tmp_path, name, segments, end_s, allocator, roll_vectoring=False):
    folder = tmp_path / f"{name}-{allocator}{'-roll' if roll_vectoring else ''}"
    folder.mkdir()
    _reference(folder / "reference.csv", segments, end_s)
    gains = "\n".join(f"{k} = {v}" for k, v in STEP_GAINS.items())
    (folder / "scenario.toml").write_text(f"""
[aircraft]
limit_set = "{LIMIT_SET}"
[initial]
trim = true
mach = 0.4
h_m = 7620.0
[simulation]
duration_s = {end_s}
rate_hz = 120.0
[controller]
type = "ndi"
allocator = "{allocator}"
aileron = "constrained"
roll_vectoring = {str(roll_vectoring).lower()}
{gains}
[reference]
file = "reference.csv"
""")
    meta = run_scenario(load_scenario(folder / "scenario.toml"), folder / "out")
    return meta, pd.read_csv(folder / "out" / "log.csv")


def step_response(log, column, t0, t1, start, target):
    """Rise time 10-90 % (s), overshoot (deg), final error (mean over the last second, deg); inf
    for what the flight never reached (it departed, or did not get there), so that a bad
    controller fails the expectation with its numbers rather than the set-up with an IndexError."""
    seg = log[(log.time_s >= t0) & (log.time_s < t1)]
    if seg.empty:
        return math.inf, math.inf, math.inf
    progress = (seg[column] - start) / (target - start)
    reached_10, reached_90 = seg.time_s[progress >= 0.1], seg.time_s[progress >= 0.9]
    rise = reached_90.iloc[0] - reached_10.iloc[0] if len(reached_90) else math.inf
    overshoot = max(0.0, float(((seg[column] - target) * math.copysign(1.0, target - start)).max()))
    final = seg[seg.time_s >= t1 - 1.0]
    return rise, overshoot, float((final[column] - target).abs().mean()) if len(final) else math.inf


def effort(log):
    """Travel of the commanded surfaces and nozzles (deg) and seconds each saturation flag was set."""
    dt = float(log.time_s.diff().median())
    travel = {k: float(log[f"{k}_cmd_deg"].diff().abs().sum()) for k in
              ("stab_left", "stab_right", "aileron", "rudder", "tv_pitch", "tv_yaw", "tv_roll")}
    surfaces = sum(travel[k] for k in ("stab_left", "stab_right", "aileron", "rudder"))
    nozzles = travel["tv_pitch"] + travel["tv_yaw"] + travel["tv_roll"]
    saturated = {c[4:]: float(log[c].sum() * dt) for c in log.columns if c.startswith("sat_")}
    return surfaces, nozzles, saturated


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("closed-loop")
    alpha_segments = [(t, a, 0.0) for t, a in ALPHA_STEPS]
    mu_segments = [(0.0, 30.0, 0.0), (MU_STEP_S, 30.0, 90.0)]
    runs = {}
    for allocator in ("daisy-chain", "wls"):
        runs["alpha", allocator] = _fly(tmp, "alpha", alpha_segments, ALPHA_END_S, allocator)
        runs["mu", allocator] = _fly(tmp, "mu", mu_segments, MU_END_S, allocator)
    _print_table(runs)
    runs["mu", "daisy-chain", "roll"] = _fly(tmp, "mu", mu_segments, MU_END_S, "daisy-chain", True)
    return runs


def _alpha_steps():
    ends = [t for t, _ in ALPHA_STEPS[1:]] + [ALPHA_END_S]
    return [(t0, t1, a0, a1) for (_, a0), (t0, a1), t1 in zip(ALPHA_STEPS, ALPHA_STEPS[1:], ends[1:])]


def _print_table(runs):
    print("\nstep                 allocator    rise_s  overshoot_deg  final_err_deg  max|beta|_deg")
    for allocator in ("daisy-chain", "wls"):
        _, log = runs["alpha", allocator]
        for t0, t1, a0, a1 in _alpha_steps():
            rise, over, err = step_response(log, "alpha_deg", t0, t1, a0, a1)
            beta = log[(log.time_s >= t0) & (log.time_s < t1)].beta_deg.abs().max()
            print(f"alpha {a0:4.0f} -> {a1:3.0f}     {allocator:11s}  {rise:6.2f}  {over:13.2f}  {err:13.3f}  {beta:13.3f}")
        _, log = runs["mu", allocator]
        rise, over, err = step_response(log, "mu_deg", MU_STEP_S, MU_END_S, 0.0, 90.0)
        beta = log[log.time_s >= MU_STEP_S].beta_deg.abs().max()
        print(f"mu 0 -> 90 (a=30)    {allocator:11s}  {rise:6.2f}  {over:13.2f}  {err:13.3f}  {beta:13.3f}")
    print("manoeuvre  allocator    surface_travel_deg  nozzle_travel_deg  saturated_s")
    for (name, allocator), (_, log) in sorted(runs.items()):
        surfaces, nozzles, saturated = effort(log)
        sat = ", ".join(f"{k} {v:.2f}" for k, v in saturated.items() if v > 0) or "none"
        print(f"{name:9s}  {allocator:11s}  {surfaces:18.0f}  {nozzles:17.0f}  {sat}")


@pytest.mark.parametrize("allocator", ["daisy-chain", "wls"])
def test_alpha_steps_are_tracked_with_small_sideslip(flights, allocator):
    meta, log = flights["alpha", allocator]
    assert meta["status"] == "completed", meta["reason"]
    for t0, t1, a0, a1 in _alpha_steps():
        rise, overshoot, final_error = step_response(log, "alpha_deg", t0, t1, a0, a1)
        # 15 deg/s alpha_dot clip: 30 deg steps rise (10-90 %) in about 1.6 s
        assert rise < 0.08 * abs(a1 - a0) + 0.5, (a0, a1, rise)
        assert overshoot < 0.05 * abs(a1 - a0), (a0, a1, overshoot)
        # at 60 deg the stabilators (-24 deg) and nozzles (+16 deg) saturate nose-up and alpha
        # swings by up to 2 deg while the speed bleeds off
        assert final_error < (1.5 if a1 == 60.0 else 0.5), (a0, a1, final_error)
    assert log.beta_deg.abs().max() < 1.0


# Final mu error (mean over the last second, deg) each case is held to. The constrained aileron
# is the paper's: its total equivalent aileron (aileron and differential stabilator by rolling
# moment, eq. 26) within +-24 deg. The plain daisy chain has no roll backup, so its roll is slower
# and still settling at the end (1.4 deg): the degradation the paper reports for this case. WLS
# and the daisy chain with roll vectoring have the nozzles or a better split and settle within 1.
MU_STEP_FINAL_ERROR_DEG = {("daisy-chain",): 2.0, ("wls",): 1.0, ("daisy-chain", "roll"): 1.0}


@pytest.mark.parametrize("case", sorted(MU_STEP_FINAL_ERROR_DEG))
def test_mu_step_at_30_deg_alpha_keeps_sideslip_within_one_degree(flights, case):
    meta, log = flights[("mu", *case)]
    assert meta["status"] == "completed", meta["reason"]
    rise, overshoot, final_error = step_response(log, "mu_deg", MU_STEP_S, MU_END_S, 0.0, 90.0)
    assert rise < 6.0 and overshoot < 5.0, (rise, overshoot)
    assert final_error < MU_STEP_FINAL_ERROR_DEG[case], final_error
    assert log.beta_deg.abs().max() < 1.0
    after = log[log.time_s >= MU_STEP_S]
    assert (after.alpha_deg - 30.0).abs().max() < 2.0


@pytest.mark.parametrize("run", [("alpha", "daisy-chain"), ("alpha", "wls"), ("mu", "daisy-chain"), ("mu", "wls"),
                                 ("mu", "daisy-chain", "roll")])
def test_no_command_ever_leaves_its_limits(flights, run):
    _, log = flights[run]
    limits = load_airframe().limit_sets[LIMIT_SET]
    margin_deg = 1e-6        # log.csv keeps 9 significant digits; a nozzle adds two logged columns
    for name, limit in COMMANDS.items():
        lim = getattr(limits, limit)
        assert log[f"{name}_cmd_deg"].min() >= math.degrees(lim.min_rad) - margin_deg, name
        assert log[f"{name}_cmd_deg"].max() <= math.degrees(lim.max_rad) + margin_deg, name
    # eq. 26 on the paper's delta_a, the total equivalent aileron (the constrained mode's limit)
    assert log.aileron_equiv_cmd_deg.abs().max() <= math.degrees(limits.aileron.max_rad) + margin_deg
    lim = limits.tv_pitch
    for nozzle in (log.tv_pitch_cmd_deg - log.tv_roll_cmd_deg, log.tv_pitch_cmd_deg + log.tv_roll_cmd_deg):
        assert math.degrees(lim.min_rad) - margin_deg <= nozzle.min() <= nozzle.max() <= math.degrees(lim.max_rad) + margin_deg


def test_roll_vectoring_in_flight_only_when_the_aileron_saturates(flights):
    meta, log = flights["mu", "daisy-chain", "roll"]
    assert meta["status"] == "completed", meta["reason"]
    rolling = log.tv_roll_cmd_deg.abs() > 1e-9
    assert log.tv_roll_cmd_deg.abs().max() > 5.0              # the nozzles do roll the aircraft
    assert (log.sat_aileron[rolling] == 1.0).all()           # and only with the aileron on its limit
    assert log.beta_deg.abs().max() < 1.0
