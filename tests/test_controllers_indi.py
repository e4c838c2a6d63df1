"""The INDI controller (``controllers.indi``): its filter, its incremental law on a made-up state
sequence, and closed-loop flights in real JSBSim against the dynamic inversion with the same gains.

The closed-loop flights start trimmed at Mach 0.4, 7620 m (as tests/test_controllers_closed_loop.py)
and step alpha 10 -> 30 deg at 1 s and mu 0 -> 60 deg at 6 s (held to 14 s), with the gains the
actuators can follow (10 / 3 1/s, alpha_dot and mu_dot clipped at 15 deg/s), the constrained
aileron and WLS allocation. Prints its comparison table with ``pytest -s``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aircraft.aerobuild import COEFFICIENTS
from aircraft.errors import InputError
from aircraft.model import load_airframe
from controllers import outer, registry
from controllers.indi import FILTER_HZ, INDIController, INDIParams, LowPass2
from controllers.ndi import NDIController, NDIParams
from controllers.onboard import evaluate
from controllers.types import Row
from harness.cli import main
from harness.run import _load_plant, _root, build_simulation, run_scenario
from harness.scenario import load_scenario
from test_controllers_closed_loop import STEP_GAINS, _reference, step_response
from test_controllers_support import DT_S, make_state

REPO = Path(__file__).resolve().parent.parent
POLYNOMIAL_AERO = "aircraft/f18harv/aero/harv_polynomial.xml"   # the tables' least-squares fit
SEGMENTS = [(0.0, 10.0, 0.0), (1.0, 30.0, 0.0), (6.0, 30.0, 60.0)]   # (from t_s, alpha_deg, mu_deg)
END_S = 14.0
ALPHA_SETTLED_S = (4.0, 5.9)        # alpha at 30 deg, mu still 0 (its step is on the 5.99 s row): settled
MU_SETTLED_S = (11.0, END_S)        # after the mu step
# the on-board model's control and damping derivatives at 0.7 of the plant's
SCALE_07 = {name: 0.7 for name in COEFFICIENTS if name.partition("_")[2] in ("dsl", "dsr", "da", "dr", "p", "q", "r")}


# --- the filter -------------------------------------------------------------------------------

def _sine_gain(filt: LowPass2, f_hz: float, periods: int = 40) -> float:
    """Steady-state amplitude ratio of ``filt`` for a unit sine at ``f_hz``: a least-squares fit
    of sin and cos over the last 10 periods (not the sampled peak, which misses the true one)."""
    t = np.arange(int(periods / (f_hz * filt.dt_s))) * filt.dt_s
    filt.reset([0.0] * filt.size)
    y = np.array([filt([math.sin(2 * math.pi * f_hz * tk)] * filt.size)[0] for tk in t])
    last = t >= t[-1] - 10.0 / f_hz
    basis = np.column_stack((np.sin(2 * math.pi * f_hz * t[last]), np.cos(2 * math.pi * f_hz * t[last])))
    a, b = np.linalg.lstsq(basis, y[last], rcond=None)[0]
    return float(math.hypot(a, b))


def test_the_filter_passes_dc_and_is_3_db_down_at_its_cutoff():
    filt = LowPass2(10.0, DT_S, 2)
    filt.reset([1.5, -2.0])
    for _ in range(50):                     # at rest where it was reset: the output stays put
        assert filt([1.5, -2.0]) == pytest.approx([1.5, -2.0], abs=1e-12)
    # pre-warped bilinear transform: the discrete Butterworth is 1/sqrt(2) at the cutoff exactly
    # (to the fit's few 1e-4: 40 periods leave a start-up transient of e^-40 and less)
    assert _sine_gain(filt, 10.0) == pytest.approx(1.0 / math.sqrt(2.0), rel=1e-3)
    assert _sine_gain(filt, 1.0) == pytest.approx(1.0, abs=2e-3)   # 1/sqrt(1 + 0.1^4) in the band
    assert _sine_gain(filt, 30.0) < 0.12     # analogue 1/sqrt(1 + 3^4) = 0.11; the warping lowers it


def test_the_filters_step_response_is_a_butterworths():
    filt = LowPass2(10.0, DT_S, 1)
    filt.reset([0.0])
    y = np.array([filt([1.0])[0] for _ in range(120)])
    # damping 1/sqrt(2): 4.3 % overshoot, peak at pi / (omega_n sqrt(1 - zeta^2)) = 71 ms
    assert 1.035 < y.max() < 1.05
    assert abs(np.argmax(y) * DT_S - 0.0707) < 2 * DT_S
    assert y[-1] == pytest.approx(1.0, abs=1e-4)


def test_every_channel_of_the_filter_is_filtered_alike():
    """The INDI's accelerations and positions share one filter: a signal scaled per channel comes
    out scaled the same, sample by sample (same coefficients, same delay)."""
    filt = LowPass2(FILTER_HZ, DT_S, 10)
    scale = np.array([1.0, -3.0, 0.5, 2.0, 1e-3, 7.0, -1.0, 0.2, 4.0, -0.01])
    filt.reset(list(scale * 0.3))
    rng = np.random.default_rng(1)
    for s in 0.3 + np.cumsum(rng.normal(size=200)):
        y = np.array(filt(list(scale * s)))
        assert y == pytest.approx(scale * y[0], rel=1e-12, abs=1e-15)


def test_a_cutoff_at_or_above_nyquist_is_refused():
    with pytest.raises(ValueError, match="Nyquist"):
        LowPass2(60.0, DT_S, 3)
    with pytest.raises(InputError, match=r"filter_hz must be > 0"):
        INDIParams.from_mapping({"filter_hz": 0.0}, "runs/x.toml")


# --- the incremental law, no JSBSim -------------------------------------------------------------

@pytest.fixture(scope="module")
def harv():
    return load_airframe()


def _states():
    """A short sequence, wings level at alpha 25 deg, with changing accelerations and positions
    (the stabilators move 0.3-0.4 deg a step, so that the filtered positions lag the measured
    ones) and demands small enough that nothing saturates."""
    out = []
    for k in range(6):
        pos = [-3.0 - 0.4 * k, -3.5 - 0.3 * k, 2.0 + 0.3 * k, -1.0, 1.0 + 0.3 * k, 0.5 + 0.3 * k, 0.8 - 0.2 * k]
        s = make_state(alpha_deg=25.0, beta_deg=0.0, phi_deg=0.0, theta_deg=20.0, p_dps=1.0, q_dps=0.5, r_dps=-0.3,
                       positions_deg=pos, qbar_pa=6000.0, thrust_n=(20000.0, 20000.0), t_s=k * DT_S)
        out.append(s._replace(pdot_rps2=0.01 * k - 0.01, qdot_rps2=-0.01 * k, rdot_rps2=0.005 * k))
    return out


SMALL_GAINS = {"k_p": 2.0, "k_q": 2.0, "k_r": 2.0, "k_alpha": 1.0, "k_beta": 1.0, "k_mu": 1.0}


def _command(state):
    return Row.of({"alpha_rad": state.alpha_rad + 0.005, "mu_rad": state.mu_rad + 0.01})


def _positions_from_commands(commands):
    """The HARV's channels -> EFFECTORS positions (tv-roll is differential nozzle pitch)."""
    sl, sr, ail, rud, pitch, yaw, roll = commands
    return np.array([sl, sr, ail, rud, pitch - roll, pitch + roll, yaw])


def test_omega_dot_and_u_go_through_one_filter_and_the_allocation_meets_dm_from_u_f(harv):
    params = INDIParams.from_mapping(SMALL_GAINS, "runs/x.toml")       # daisy chain: no rate box
    controller = INDIController(params, harv, DT_S)
    assert controller.filter.size == 10        # p, q, r accelerations and the seven positions: one filter
    states = _states()
    reference_filter = LowPass2(params.filter_hz, DT_S, 10)
    controller.reset(states[0])
    reference_filter.reset(INDIController.measured(states[0]))
    for state in states[1:]:
        command = _command(state)
        cmd = controller.step(state.t_s, state, command)
        expected = reference_filter(INDIController.measured(state))
        assert controller.filtered == pytest.approx(expected, rel=1e-12, abs=1e-15)
        omega_dot_f, u_f = np.array(expected[:3]), np.array(expected[3:])
        assert np.abs(u_f - np.array(state.effectors_rad)).max() > math.radians(0.1)   # lagging: it is filtered
        assert [cmd.extras[f"{a}dot_f_dps2"] for a in "pqr"] == pytest.approx(np.degrees(omega_dot_f).tolist())
        # dM = I (nu - omega_dot_f), nu = k_omega (omega_c - omega), omega_c from the DI's outer loop
        point_now = evaluate(controller.model, state, np.array(state.effectors_rad))
        omega_c = outer.commanded_rates(state, point_now, (command["alpha_rad"], 0.0, command["mu_rad"]),
                                        (params.k_alpha, params.k_beta, params.k_mu))
        nu = SMALL_GAINS["k_p"] * (np.array(omega_c) - np.array((state.p_rps, state.q_rps, state.r_rps)))
        d_moment = controller.model.inertia_kgm2 @ (nu - omega_dot_f)
        assert [cmd.extras[k] for k in ("dl_req_nm", "dm_req_nm", "dn_req_nm")] == pytest.approx(d_moment.tolist())
        # B(u_f) (u - u_f) = dM: the increment from the filtered positions, in the model's
        # effectiveness there (unsaturated here: no saturation flag, so it is met exactly)
        assert not any(v for k, v in cmd.extras.items() if k.startswith("sat_"))
        u = _positions_from_commands(cmd.commands)
        b_f = evaluate(controller.model, state, u_f).effectiveness
        assert b_f @ (u - u_f) == pytest.approx(d_moment, rel=1e-6, abs=1.0)     # N m, of 1e4-1e5
        assert [cmd.extras[k] for k in ("dl_ach_nm", "dm_ach_nm", "dn_ach_nm")] == pytest.approx(d_moment, rel=1e-6,
                                                                                                 abs=1.0)


def test_the_increment_needs_only_the_effectiveness_not_the_models_moment(harv):
    """Scaling every static and damping moment term of the on-board model (Cl, Cm, Cn and their
    beta, p, q, r derivatives) by 2 leaves INDI's command unchanged: the measured acceleration
    stands for them. The DI's command moves with them."""
    moment_terms = {name: 2.0 for name in COEFFICIENTS
                    if name.partition("_")[0] in ("Cl", "Cm", "Cn") and name.partition("_")[2] in ("", "beta", "p", "q", "r")}
    states = _states()
    cmds = {}
    for label, scale in (("exact", None), ("wrong", moment_terms)):
        for kind in ("indi", "ndi"):
            params = (INDIParams if kind == "indi" else NDIParams).from_mapping(SMALL_GAINS, "x.toml")
            controller = (INDIController(params, harv, DT_S, aero_scale=scale) if kind == "indi"
                          else NDIController(params, harv, DT_S, aero_scale=scale))
            controller.reset(states[0])
            cmds[label, kind] = [controller.step(s.t_s, s, _command(s)).commands for s in states[1:]]
    # the outer loop sees only forces (unscaled here), so INDI's commands agree to rounding
    assert np.array(cmds["wrong", "indi"]) == pytest.approx(np.array(cmds["exact", "indi"]), abs=1e-9)
    assert np.abs(np.array(cmds["wrong", "ndi"]) - np.array(cmds["exact", "ndi"])).max() > math.radians(1.0)


def test_parameters_are_the_dis_with_a_filter_cutoff_and_the_type_is_registered():
    params = INDIParams.from_mapping({"aileron": "constrained", "k_q": 25, "allocator": "wls", "filter_hz": 8},
                                     "runs/x.toml")
    assert (params.k_q, params.k_alpha, params.allocator, params.filter_hz) == (25.0, 5.0, "wls", 8.0)
    assert params.resolved_limit_set == "paper"
    assert INDIParams.from_mapping({}, "runs/x.toml").filter_hz == FILTER_HZ
    with pytest.raises(InputError, match=r"runs/x.toml: \[controller\]: unknown key 'filter_h' \(did you mean 'filter_hz'\?\)"):
        INDIParams.from_mapping({"filter_h": 8}, "runs/x.toml")
    assert any(line.startswith("filter_hz") for line in INDIParams.describe())
    assert not any(line.startswith("filter_hz") for line in NDIParams.describe())
    indi = registry.types()["indi"]
    assert indi.params is INDIParams and indi.needs_reference and indi.uncertain


# --- closed loop in JSBSim ----------------------------------------------------------------------

def _scenario(folder, controller_type, extra=""):
    folder.mkdir(parents=True, exist_ok=True)
    _reference(folder / "reference.csv", SEGMENTS, END_S)
    gains = "\n".join(f"{k} = {v}" for k, v in STEP_GAINS.items())
    path = folder / "scenario.toml"
    path.write_text(f"""
[aircraft]
limit_set = "paper"
[initial]
trim = true
mach = 0.4
h_m = 7620.0
[simulation]
duration_s = {END_S}
rate_hz = 120.0
[controller]
type = "{controller_type}"
allocator = "wls"
aileron = "constrained"
{gains}
{extra}
[reference]
file = "reference.csv"
""")
    return path


def _fly(path, replace_controller=None):
    """Fly the scenario in memory; ``replace_controller(simulation)`` may swap its controller
    (built from the scenario) before the start. Returns (status, log as a DataFrame)."""
    sc = load_scenario(path)
    root = _root(sc)
    simulation, _ = build_simulation(sc, root, root, _load_plant(sc, root))
    if replace_controller is not None:
        simulation.controller = replace_controller(simulation)
    log = simulation.run()
    return log.status, pd.DataFrame(log.table(), columns=log.columns)


def _errors(log):
    """Mean |alpha error| with the alpha step settled, mean |mu error| after the mu step (deg), max |beta|."""
    alpha_err = (log.alpha_deg - log.alpha_ref_deg).abs()
    mu_err = ((log.mu_deg - log.mu_ref_deg + 180.0) % 360.0 - 180.0).abs()
    a = (log.time_s >= ALPHA_SETTLED_S[0]) & (log.time_s < ALPHA_SETTLED_S[1])
    m = (log.time_s >= MU_SETTLED_S[0]) & (log.time_s <= MU_SETTLED_S[1])
    return float(alpha_err[a].mean()), float(mu_err[m].mean()), float(log.beta_deg.abs().max())


def _with_scaled_model(kind):
    def build(simulation):
        params = simulation.controller.params
        if kind == "indi":
            return INDIController(params, load_airframe(), DT_S, aero_scale=SCALE_07)
        return NDIController(params, load_airframe(), DT_S, aero_scale=SCALE_07)
    return build


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("indi")
    poly = f'model_aero = "{(REPO / POLYNOMIAL_AERO).as_posix()}"'
    runs = {}
    for kind in ("ndi", "indi"):
        runs["exact", kind] = _fly(_scenario(tmp / f"exact-{kind}", kind))
        runs["polynomial", kind] = _fly(_scenario(tmp / f"poly-{kind}", kind, poly))
        runs["scaled-0.7", kind] = _fly(_scenario(tmp / f"scaled-{kind}", kind), _with_scaled_model(kind))
    print("\non-board model  controller  status     alpha_err_deg  mu_err_deg  max|beta|_deg")
    for (model, kind), (status, log) in runs.items():
        print(f"{model:15s} {kind:10s}  {status:9s}  " + "  ".join(f"{x:12.3f}" for x in _errors(log)))
    return runs


def test_indi_tracks_alpha_and_mu_steps_on_the_shipped_model(flights):
    status, log = flights["exact", "indi"]
    assert status == "completed"
    rise, overshoot, final = step_response(log, "alpha_deg", 1.0, 6.0, 10.0, 30.0)
    # the 15 deg/s alpha_dot clip: 20 deg rise (10-90 %) in about 1.1 s; as the DI's step test
    assert rise < 0.08 * 20.0 + 0.5 and overshoot < 0.05 * 20.0, (rise, overshoot)
    alpha_err, mu_err, beta = _errors(log)
    # the DI with the exact model settles to 0.006 deg (alpha) and 0.21 deg (mu, still converging
    # at 3 1/s) with max |beta| 0.46 deg; INDI flies the same loop and must do as well
    assert alpha_err < 0.05 and mu_err < 0.5 and beta < 1.0, (alpha_err, mu_err, beta)
    # and it is incremental around the filtered state: settled, where neither the position nor the
    # rate box binds, the allocation meets the required increment dM (to the WLS's 1e-6 weight
    # on deflection: 0.05 N m of dM up to 20 N m here; during the steps the rate box holds it back)
    settled = (log.time_s >= ALPHA_SETTLED_S[0]) & (log.time_s < ALPHA_SETTLED_S[1])
    dm = log.loc[settled, ["dl_req_nm", "dm_req_nm", "dn_req_nm"]].to_numpy()
    ach = log.loc[settled, ["dl_ach_nm", "dm_ach_nm", "dn_ach_nm"]].to_numpy()
    assert np.abs(ach - dm).max() < 1.0


@pytest.mark.parametrize("model", ["polynomial", "scaled-0.7"])
def test_under_model_mismatch_indi_tracks_better_than_the_di_with_the_same_gains(flights, model):
    """The plant flies the tables; the on-board model is the polynomial fit (model_aero) or the
    tables with control and damping derivatives at 0.7. The DI inverts the model's moments and
    has no integral action, so the moment error leaves a steady alpha error; INDI replaces the
    model's moments by the measured acceleration and only its B is wrong."""
    (s_di, di), (s_indi, indi) = flights[model, "ndi"], flights[model, "indi"]
    assert s_di == s_indi == "completed"
    (a_di, mu_di, _), (a_indi, mu_indi, beta_indi) = _errors(di), _errors(indi)
    # the mismatch is felt: the DI's settled alpha error is 0.11 (polynomial) / 0.24 deg (0.7),
    # against 0.006 deg with the exact model
    assert a_di > 0.08, a_di
    # INDI: 0.002 / 0.054 deg (the rest is the outer loop's force model, which both share)
    assert a_indi < 0.5 * a_di and a_indi < 0.1, (a_indi, a_di)
    assert mu_indi < mu_di + 0.05, (mu_indi, mu_di)       # mu: 0.19 vs 0.20, 0.22 vs 0.25 deg
    assert beta_indi < 1.0


class _OmegaDotOnlyFilter(LowPass2):
    """The bug the filter's sharing prevents: the accelerations filtered, the positions not."""

    def __call__(self, x):
        y = super().__call__(x)
        return y[:3] + [float(v) for v in x[3:]]


def _roughness(log):
    """RMS second difference of the left stabilator command (deg per step^2): chatter."""
    return float(np.sqrt(np.mean(np.diff(log.stab_left_cmd_deg.to_numpy(), 2) ** 2)))


def test_filtering_u_with_omega_dot_keeps_the_commands_smooth_at_a_low_cutoff(tmp_path):
    """At 5 Hz the filter delays omega_dot by about 45 ms. Incremented from the same delayed
    positions, the command stays as smooth as the DI's; incremented from the measured positions
    (out of step with the acceleration), it chatters: about 3 times rougher."""
    path = _scenario(tmp_path / "f5", "indi", "filter_hz = 5.0")
    status, in_step = _fly(path)

    def desynchronised(simulation):
        simulation.controller.filter = _OmegaDotOnlyFilter(5.0, DT_S, simulation.controller.filter.size)
        return simulation.controller
    status_bad, out_of_step = _fly(path, desynchronised)
    assert status == status_bad == "completed"
    # measured: 0.044 in step (the DI, 0.042), 0.13 out of step
    assert _roughness(in_step) < 0.07, _roughness(in_step)
    assert _roughness(out_of_step) > 2.0 * _roughness(in_step)


def test_harv_run_flies_an_indi_scenario_and_logs_its_own_extras(tmp_path):
    path = _scenario(tmp_path / "cli", "indi")
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--set", "simulation.duration_s=2.0"]) == 0
    header = (tmp_path / "out" / "log.csv").read_text().splitlines()[0].split(",")
    for column in ("p_cmd_dps", "pdot_des_dps2", "pdot_f_dps2", "dl_req_nm", "dl_ach_nm", "stab_left_cmd_deg",
                   "aileron_equiv_cmd_deg", "sat_aileron"):
        assert column in header, column
    assert "l_req_nm" not in header         # the DI's total moment: not what INDI computes
    # a cutoff the controller period cannot carry: one line, exit 2
    every4 = _scenario(tmp_path / "slow", "indi", "filter_hz = 20.0")
    assert main(["run", str(every4), "--out", str(tmp_path / "slow-out"), "--set",
                 "simulation.controller_every=4"]) == 2


def test_indi_flies_the_herbst_roll_vectoring_case_as_the_di_does(tmp_path):
    """The paper's remedy case (constrained aileron, WLS, roll vectoring) on the paper's Herbst
    reference with the tuned gains of runs/herbst/study-tuned-gains.toml. The DI: max |beta|
    0.08 deg, RMS alpha / mu error 2.16 / 1.55 deg, heading change -135 deg of the reference's
    -180 (the reference's own infeasibility, README); INDI with the exact model must match it."""
    case = (REPO / "runs/herbst/scenarios/paper-roll-vectoring.toml").read_text()
    assert 'type = "ndi"' in case and "\n[reference]" in case
    gains = "\n".join(f"{k} = {v}" for k, v in STEP_GAINS.items())
    text = (case.replace('type = "ndi"', 'type = "indi"')
            .replace("../../optimise/", (REPO / "runs/optimise").as_posix() + "/")
            .replace("\n[reference]", f"\n{gains}\n\n[reference]"))
    (tmp_path / "case.toml").write_text(text)
    meta = run_scenario(load_scenario(tmp_path / "case.toml"), tmp_path / "out")
    m = meta["metrics"]
    assert meta["status"] == "completed", meta["reason"]
    # INDI measured: 0.08, 2.17, 1.55 deg, -135 deg; bounds a little above the DI's
    assert m["max_abs_beta_deg"] < 0.2 and m["rms_alpha_error_deg"] < 2.4 and m["rms_mu_error_deg"] < 1.8, m
    assert abs(m["heading_change_deg"] - (-135.0)) < 5.0, m["heading_change_deg"]
