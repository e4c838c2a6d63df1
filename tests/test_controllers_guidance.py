"""The guidance loop (``controllers.guidance``) and the outer loop's integral action
(``ki_alpha``): their laws on made-up states, and what they change in closed loop when the plant's
aerodynamics differ from the on-board model's.

The closed-loop flights are the minimum-time Herbst of the ``harv`` study variant (its scenario
and overrides, sensor noise, seed 1) with the plant flying the shipped tables with CL x 1.1 and
Cm + 0.01 (built here with ``harv aero build``) and the on-board model the shipped tables.
"""

from __future__ import annotations

import csv
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aircraft import aerobuild
from aircraft.errors import InputError
from aircraft.model import load_airframe
from controllers import outer
from controllers.guidance import GuidanceParams, GuidedController, alpha_share, guided_attitude, path_forces_n
from controllers.inversion import INTEGRAL_MAX_RPS, AllocationLimits, OuterLoop, onboard_model
from controllers.indi import INDIController, INDIParams
from controllers.ndi import NDIController, NDIParams
from controllers.onboard import OnboardModel, evaluate, positions
from controllers.types import EffectorCommands, Row
from harness.batch import expand_spec
from harness.cli import main
from harness.metrics import end_state_errors
from harness.run import _load_plant, _root, build_simulation, run_scenario
from harness.scenario import load_scenario
from test_controllers_support import DT_S, make_state
from trajectory.reference import read_reference

REPO = Path(__file__).resolve().parent.parent
TABLES_CSV = REPO / "aircraft/f18harv/aero/harv_aero_alpha.csv"
TABLES_XML = REPO / "aircraft/f18harv/aero/harv_tables.xml"
POLYNOMIAL_XML = REPO / "aircraft/f18harv/aero/harv_polynomial.xml"
STUDY = REPO / "runs/herbst/study-harv.toml"
ON = GuidanceParams(enabled=True)


@pytest.fixture(scope="module")
def model():
    return OnboardModel.from_airframe(load_airframe())


def _state(alpha_deg=20.0, mu_deg=0.0, gamma_deg=5.0, chi_deg=0.0):
    state = make_state(v_mps=100.0, alpha_deg=alpha_deg, beta_deg=0.0, p_dps=0.0, q_dps=0.0, r_dps=0.0)
    return state._replace(mu_rad=math.radians(mu_deg), gamma_rad=math.radians(gamma_deg),
                          chi_rad=math.radians(chi_deg))


def normal_force_n(model, state, alpha_rad, u):
    return path_forces_n(model, state, alpha_rad, u)[1]


def _reference(state, d_gamma_deg=0.0, d_chi_deg=0.0, mu_deg=None):
    return Row.of({"alpha_rad": state.alpha_rad, "mu_rad": state.mu_rad if mu_deg is None else math.radians(mu_deg),
                   "gamma_rad": state.gamma_rad + math.radians(d_gamma_deg),
                   "chi_rad": state.chi_rad + math.radians(d_chi_deg)})


# --- the law ----------------------------------------------------------------------------------

def test_on_the_reference_path_the_commands_are_the_references(model):
    state = _state(mu_deg=30.0)
    alpha_c, mu_c, _ = guided_attitude(model, state, _reference(state), ON)
    assert alpha_c == pytest.approx(state.alpha_rad, abs=1e-12)
    assert mu_c == pytest.approx(state.mu_rad, abs=1e-12)


def test_below_the_reference_path_it_asks_for_more_normal_force_on_the_rising_lift_curve(model):
    state = _state(alpha_deg=15.0)
    u = positions(state)
    assert normal_force_n(model, state, state.alpha_rad + 0.01, u) > normal_force_n(model, state, state.alpha_rad, u)
    alpha_c, mu_c, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=2.0), ON)
    assert alpha_c > state.alpha_rad
    assert mu_c == pytest.approx(0.0, abs=1e-12)          # wings level: only the vertical force changes
    alpha_lo, _, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=-2.0), ON)
    assert alpha_lo < state.alpha_rad


def test_the_corrections_are_bounded_where_the_errors_are_large(model):
    state = _state(alpha_deg=15.0, mu_deg=20.0)
    params = GuidanceParams(enabled=True, max_alpha_correction_deg=3.0, max_mu_correction_deg=10.0)
    alpha_c, mu_c, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=40.0, d_chi_deg=60.0), params)
    assert math.degrees(alpha_c - state.alpha_rad) == pytest.approx(3.0, abs=1e-9)
    assert math.degrees(mu_c - state.mu_rad) == pytest.approx(10.0, abs=1e-9)   # banks into the turn asked for
    _, mu_left, _ = guided_attitude(model, state, _reference(state, d_chi_deg=-60.0), params)
    assert math.degrees(mu_left - state.mu_rad) == pytest.approx(-10.0, abs=1e-9)


def test_in_a_bank_the_force_change_is_split_along_and_across_the_normal_force(model):
    # banked right 30 deg: more force upwards is partly more normal force (alpha up) and partly a
    # roll towards wings level; more force to the right (a harder right turn) is partly more normal
    # force and partly more bank; each by the decomposition onto (cos mu, sin mu) and its normal
    state = _state(alpha_deg=15.0, mu_deg=30.0)
    u = positions(state)
    m, v, mu = state.mass_kg, state.v_mps, state.mu_rad
    force = normal_force_n(model, state, state.alpha_rad, u)
    for d_gamma, d_chi in ((1.0, 0.0), (0.0, 1.0)):
        up = m * v * ON.k_gamma * math.radians(d_gamma)
        side = m * v * math.cos(state.gamma_rad) * ON.k_chi * math.radians(d_chi)
        along, across = up * math.cos(mu) + side * math.sin(mu), -up * math.sin(mu) + side * math.cos(mu)
        alpha_c, mu_c, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=d_gamma, d_chi_deg=d_chi), ON)
        assert mu_c - mu == pytest.approx(math.atan2(across, force + along), rel=1e-9)
        assert alpha_c > state.alpha_rad                     # both want more normal force
        assert bool(mu_c < mu) is (d_gamma > 0.0)                # up: towards wings level; right: more bank


def test_where_the_reference_has_little_normal_force_the_bank_turns_by_what_one_g_could_do(model):
    # the push-over at alpha -3 deg: the reference's normal force is negative; a heading error
    # turns the bank by atan(across / (m g)), not towards the opposite side or to the bound
    state = _state(alpha_deg=-3.0, mu_deg=-45.0, gamma_deg=60.0)
    assert normal_force_n(model, state, state.alpha_rad, positions(state)) < 0.0
    alpha_c, mu_c, _ = guided_attitude(model, state, _reference(state, d_chi_deg=-5.0), ON)
    m, v = state.mass_kg, state.v_mps
    lateral = m * v * math.cos(state.gamma_rad) * ON.k_chi * math.radians(-5.0)
    across = lateral * math.cos(state.mu_rad)
    assert mu_c - state.mu_rad == pytest.approx(math.atan2(across, m * 9.80665), rel=1e-6)
    assert -math.radians(ON.max_mu_correction_deg) < mu_c - state.mu_rad < 0.0      # banks left, inside the bound


@pytest.mark.parametrize("aero", ["tables", "polynomial"])
@pytest.mark.parametrize("d_gamma_deg", [1.0, -1.0])
def test_the_alpha_correction_is_the_wanted_force_over_the_normal_forces_slope(aero, d_gamma_deg):
    """alpha_c - alpha_ref = share x along / (dF/dalpha), the slope and the share from the forces
    at the reference's alpha and 0.5 deg above it to add force, below it to shed force
    (``path_forces_n``), on the tables (looked up in the compiled law) and on the polynomial fit
    (its coefficients given to the law from Python)."""
    model = onboard_model(load_airframe(), str(POLYNOMIAL_XML) if aero == "polynomial" else None)
    assert model.aero.kind == ("polynomial" if aero == "polynomial" else "table")
    state = _state(alpha_deg=15.0)
    u = positions(state)
    step = math.copysign(math.radians(0.5), d_gamma_deg)
    (x0, f0), (x1, f1) = (path_forces_n(model, state, state.alpha_rad + d, u) for d in (0.0, step))
    along = state.mass_kg * state.v_mps * ON.k_gamma * math.radians(d_gamma_deg)
    expected = alpha_share((x0 - x1) / abs(f1 - f0)) * along / ((f1 - f0) / step)
    alpha_c, _, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=d_gamma_deg), ON)
    assert 0.0 < expected * d_gamma_deg < math.radians(ON.max_alpha_correction_deg)
    assert alpha_c - state.alpha_rad == pytest.approx(expected, rel=1e-9)


def test_alpha_moves_only_where_normal_force_is_cheap_in_speed(model):
    assert [alpha_share(c) for c in (0.3, 1.0, 1.5, 2.0, 5.0, -3.0)] == pytest.approx([1, 1, 0.5, 0, 0, 1])
    for alpha_deg, moved in ((15.0, True), (36.0, False)):
        # at 100 m/s a newton of normal force costs 0.4 N of axial force at 15 deg, 4.8 at 36 deg
        state = _state(alpha_deg=alpha_deg)
        u = positions(state)
        (x0, f0), (x1, f1) = (path_forces_n(model, state, a, u) for a in (state.alpha_rad, state.alpha_rad + 0.01))
        assert f1 > f0                                         # the lift curve still rises at both
        assert bool((x0 - x1) / (f1 - f0) < 1.0) is moved
        alpha_c, _, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=2.0), ON)
        assert bool(alpha_c > state.alpha_rad + 1e-6) is moved, alpha_deg
        assert alpha_c >= state.alpha_rad
        # shedding force on the front of the curve sheds drag as well: in full at both
        (x2, f2) = path_forces_n(model, state, state.alpha_rad - 0.01, u)
        assert f2 < f0 and x2 > x0
        alpha_lo, _, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=-2.0), ON)
        along = state.mass_kg * state.v_mps * ON.k_gamma * math.radians(-2.0)
        below = path_forces_n(model, state, state.alpha_rad - math.radians(0.5), u)[1]
        assert alpha_lo - state.alpha_rad == pytest.approx(
            max(-math.radians(ON.max_alpha_correction_deg), along / ((f0 - below) / math.radians(0.5))), rel=1e-9)


def test_past_the_top_of_the_lift_curve_alpha_is_left_alone(model):
    """Both ways: a lower alpha adds no force there, and a higher one would shed it at a cost
    in speed, which turns the aircraft faster on what force is left."""
    state = _state(alpha_deg=60.0)
    u = positions(state)
    here = normal_force_n(model, state, state.alpha_rad, u)
    assert normal_force_n(model, state, state.alpha_rad + 0.01, u) < here
    assert normal_force_n(model, state, state.alpha_rad - 0.01, u) > here
    for d_gamma_deg in (5.0, -5.0):
        alpha_c, _, _ = guided_attitude(model, state, _reference(state, d_gamma_deg=d_gamma_deg), ON)
        assert alpha_c == state.alpha_rad, d_gamma_deg


def _speed_reference(state, d_v_mps, d_gamma_deg):
    return Row.of({**_reference(state, d_gamma_deg=d_gamma_deg), "v_mps": state.v_mps + d_v_mps})


def test_the_throttle_comes_back_by_the_speed_error_while_the_path_wants_less_force(model):
    """Faster than the reference by dv while above its path: the thrust is taken back by
    m k_v dv (thrust taken as proportional to the throttle), down to ``min_throttle``."""
    state = _state(alpha_deg=15.0)
    thrust = sum(state.thrust_n)
    for d_v, given in ((-2.0, 1.0), (-2.0, 0.9), (-40.0, 1.0)):
        _, _, throttle = guided_attitude(model, state, _speed_reference(state, d_v, -1.0), ON, throttle=given)
        wanted = given * (1.0 + state.mass_kg * ON.k_v * d_v / thrust)
        assert wanted < given
        assert throttle == pytest.approx(max(wanted, ON.min_throttle), rel=1e-12), (d_v, given)
    assert wanted < ON.min_throttle                  # the last one rests on the floor
    # a throttle given below the floor is never raised to it
    _, _, throttle = guided_attitude(model, state, _speed_reference(state, -2.0, -1.0), ON, throttle=0.4)
    assert throttle == 0.4


def test_the_throttle_stays_when_slower_when_the_path_wants_more_force_or_without_the_loop(model):
    state = _state(alpha_deg=15.0)
    off = GuidanceParams(enabled=True, k_v=0.0)
    for d_v, d_gamma, params in ((+3.0, -1.0, ON), (-3.0, +1.0, ON), (-3.0, -1.0, off), (-3.0, 0.0, ON)):
        _, _, throttle = guided_attitude(model, state, _speed_reference(state, d_v, d_gamma), params, throttle=0.95)
        assert throttle == 0.95, (d_v, d_gamma, params.k_v)
    # a reference without a speed gives no speed error
    _, _, throttle = guided_attitude(model, state, _reference(state, d_gamma_deg=-1.0), ON, throttle=0.95)
    assert throttle == 0.95


def test_bad_guidance_keys_are_one_line_naming_the_key():
    with pytest.raises(InputError, match=r"s\.toml: \[guidance\] k_chi: expected a number in \(0, 10 1/s\]"):
        GuidanceParams.from_mapping({"k_chi": 0.0}, "s.toml")
    with pytest.raises(InputError, match=r"s\.toml: \[guidance\]: unknown key 'k_gama' \(did you mean 'k_gamma'\?\)"):
        GuidanceParams.from_mapping({"k_gama": 1.0}, "s.toml")
    with pytest.raises(InputError, match=r"s\.toml: \[guidance\] k_v: expected a number in \[0, 10 1/s\], got -1"):
        GuidanceParams.from_mapping({"k_v": -1}, "s.toml")
    with pytest.raises(InputError, match=r"s\.toml: \[guidance\] min_throttle: expected a number in \[0, 1\]"):
        GuidanceParams.from_mapping({"min_throttle": 1.5}, "s.toml")
    assert GuidanceParams.from_mapping({"k_v": 0, "min_throttle": 0.0}, "s.toml").k_v == 0.0      # 0: off
    with pytest.raises(InputError, match=r"\[guidance\] enabled: expected true or false"):
        GuidanceParams.from_mapping({"enabled": 1}, "s.toml")


# --- the outer loop's integral ------------------------------------------------------------------

def test_the_integral_grows_with_the_error_and_stops_at_its_clamp(model):
    airframe = load_airframe()
    params = NDIParams(ki_alpha=2.0)
    limits = AllocationLimits(airframe.effectors, airframe.limit_sets["paper"], "wls", True, False)
    loop = OuterLoop(params, limits)
    state = _state(alpha_deg=20.0)
    point = evaluate(model, state, positions(state))
    reference = Row.of({"alpha_rad": state.alpha_rad + math.radians(1.0), "mu_rad": 0.0})
    plain = outer.commanded_rates(state, point, (reference["alpha_rad"], 0.0, 0.0), loop.gains, loop.clips)
    dt = 1.0 / 60.0
    added = []
    for n in range(2000):
        _, rates = loop.rates(model, state._replace(t_s=n * dt), point, positions(state), reference)
        added.append(np.subtract(rates, plain))
    # the first step integrates nothing; after n steps 2 x 1 deg x n dt, until the 10 deg/s clamp
    assert np.allclose(added[0], 0.0, atol=1e-12)
    expected = [min(2.0 * math.radians(1.0) * n * dt, INTEGRAL_MAX_RPS) for n in range(2000)]
    c = outer.wind_angle_dynamics(state, point)[1]
    alpha_dot_added = [float(c[0] @ a) for a in added]
    assert alpha_dot_added == pytest.approx(expected, abs=1e-9)
    assert expected[-1] == INTEGRAL_MAX_RPS


def test_a_negative_integral_gain_is_refused(tmp_path):
    with pytest.raises(InputError, match=r"\[controller\] ki_alpha must be a number >= 0"):
        NDIParams.from_mapping({"ki_alpha": -1.0}, str(tmp_path / "s.toml"))


# --- closed loop, the plant off the on-board model -------------------------------------------------

@pytest.fixture(scope="module")
def plant_aero(tmp_path_factory):
    """The shipped tables with CL x 1.1 and Cm + 0.01, as a JSBSim aero file."""
    folder = tmp_path_factory.mktemp("plant")
    with TABLES_CSV.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    for row in rows:
        row["CL"] = repr(float(row["CL"]) * 1.1)
        row["Cm"] = repr(float(row["Cm"]) + 0.01)
    with (folder / "plant.csv").open("w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    aerobuild.build(folder / "plant.csv", folder / "plant.xml")
    return folder / "plant.xml"


def _min_time(plant_aero, **extra):
    """The study's minimum-time case with the harv overrides, the plant on ``plant_aero`` and the
    on-board model on the shipped tables, plus ``extra`` overrides."""
    run = next(r for r in expand_spec(STUDY) if "min-time" in r["id"])
    return load_scenario(run["scenario"], {**run["overrides"], "aircraft.aero": str(plant_aero),
                                           "controller.model_aero": str(TABLES_XML), **extra})


def _fly(plant_aero, out: Path, **extra):
    meta = run_scenario(_min_time(plant_aero, **extra), out)
    assert meta["status"] == "completed", meta["reason"]
    log = pd.read_csv(out / "log.csv")
    return meta, log


@pytest.fixture(scope="module")
def flights(plant_aero, tmp_path_factory):
    out = tmp_path_factory.mktemp("flights")
    return {name: _fly(plant_aero, out / name, **extra) for name, extra in {
        "plain": {"controller.ki_alpha": 0.0, "guidance.enabled": False},
        "integral": {"controller.ki_alpha": 1.0, "guidance.enabled": False},
        "guided": {"controller.ki_alpha": 1.0, "guidance.enabled": True},
        "unsped": {"controller.ki_alpha": 1.0, "guidance.enabled": True, "guidance.k_v": 0.0}}.items()}


def _rms_alpha_error_deg(log):
    return float(np.sqrt(np.mean((log["alpha_deg"] - log["alpha_ref_deg"]) ** 2)))


def test_the_integral_takes_out_the_alpha_error_the_models_lift_and_pitching_moment_leave(flights):
    """Measured: RMS alpha error 1.19 deg without, 0.92 with ki_alpha = 1; asserted at 0.85 of it, a margin the noise of one seed does not take."""
    plain, integral = (_rms_alpha_error_deg(flights[k][1]) for k in ("plain", "integral"))
    assert integral < 0.85 * plain, (plain, integral)


def _end_state_errors(flights):
    table = read_reference(REPO / "runs/optimise/min-time-collocation.csv").data
    return {k: end_state_errors({c: log[c].to_numpy() for c in log}, table) for k, (_, log) in flights.items()}


def test_the_guidance_loop_brings_the_heading_closer_to_the_references(flights):
    """The plant lifts 10 % more than the model: it turns faster and overshoots the reference's
    heading (measured -16.2 deg with ki_alpha 1); closing on chi and gamma with the harv
    variant's gains ends it -3.2 deg off (gamma +1.1 deg against +1.7, v +2.7 m/s against -1.7),
    at the price of the attitude errors against the reference (RMS alpha 4.2 deg)."""
    errors = _end_state_errors(flights)
    assert abs(errors["guided"]["heading_error_deg"]) < 0.5 * abs(errors["integral"]["heading_error_deg"]), errors
    guided = flights["guided"][1]
    for column in ("alpha_guided_deg", "mu_guided_deg", "gamma_error_deg", "chi_error_deg"):
        assert np.isfinite(guided[column]).all()
    assert "alpha_guided_deg" not in flights["integral"][1]
    # what the loop logged is what it closed on: the reference's gamma minus the flown
    t = guided["time_s"].to_numpy()
    ref = pd.read_csv(REPO / "runs/optimise/min-time-collocation.csv")
    late = t > 5.0
    gamma_ref = np.interp(t[late], ref["time_s"], ref["gamma_deg"])
    assert np.abs(guided["gamma_error_deg"].to_numpy()[late] - (gamma_ref - guided["gamma_deg"].to_numpy()[late])
                  ).max() < 0.5        # the log's gamma is measured, the loop's is the noisy copy


def test_the_speed_loop_takes_back_the_speed_the_shed_lift_would_leave(flights):
    """With 10 % more lift the loop flies a lower alpha than the reference, with less drag; the
    throttle takes the speed back (measured: down to 0.53), and the flight ends within the
    harv criteria (5 deg, 5 deg, 5 m/s: -3.2, +1.1, +2.7). Without it (k_v = 0) the aircraft
    ends fast, and on the faster path it turns too much and climbs (-8.3 deg, +8.9 deg,
    +8.9 m/s)."""
    errors = _end_state_errors(flights)
    guided, unsped = errors["guided"], errors["unsped"]
    assert all(abs(value) <= 5.0 for value in guided.values()), guided
    assert unsped["final_v_error_mps"] > 5.0 and abs(unsped["heading_error_deg"]) > abs(guided["heading_error_deg"])
    throttle = flights["guided"][1]["throttle_cmd"]
    assert throttle.min() < 0.9 and throttle.min() >= GuidanceParams().min_throttle
    assert (flights["unsped"][1]["throttle_cmd"] == 1.0).all()


def test_guidance_needs_a_controller_that_tracks_alpha_and_mu(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text((REPO / "runs/demo-level.toml").read_text(encoding="utf-8")
                        + "\n[guidance]\nenabled = true\n", encoding="utf-8")
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "[guidance] enabled" in err[0] and "s.toml" in err[0], err
    assert not (tmp_path / "out").exists()


def test_the_guidance_loop_believes_the_controllers_model_not_the_plant(plant_aero):
    """The plant flies ``plant_aero``; the loop must use the on-board model the controller was
    given (``model_aero``: the shipped tables), the same object, not the plant's aerodynamics."""
    sc = _min_time(plant_aero, **{"guidance.enabled": True})
    root = _root(sc)
    simulation, _ = build_simulation(sc, root, root, _load_plant(sc, root))
    guided = simulation.controller.controller          # inside the measurement noise
    assert isinstance(guided, GuidedController)
    assert guided.model is guided.controller.model
    state = _state(alpha_deg=20.0)
    u = positions(state)
    believed = normal_force_n(guided.model, state, state.alpha_rad, u)
    plant = normal_force_n(OnboardModel.from_airframe(load_airframe(aero_file=str(plant_aero))), state,
                           state.alpha_rad, u)
    assert believed == pytest.approx(normal_force_n(OnboardModel.from_airframe(load_airframe()), state,
                                                    state.alpha_rad, u), rel=1e-12)
    assert abs(plant / believed - 1.0) > 0.05         # the plant lifts 10 % more


class _Fixed:
    """A controller that returns fixed commands and the extras it is given (dict or Row)."""

    def __init__(self, extras):
        self.extras = extras

    def reset(self, initial_state):
        pass

    def step(self, t_s, state, reference):
        return EffectorCommands((0.0,) * 7, 1.0, self.extras)


@pytest.mark.parametrize("aero", ["tables", "polynomial"])
def test_the_dis_step_with_the_loop_folded_in_equals_the_loop_around_the_di(aero):
    """The DI runs the loop inside its one compiled call (``fold_guidance``); wrapped around a DI
    whose model is another object (not folded) the loop runs as its own compiled call before the
    DI's: the commands and every extra are the same to the bit, step after step (the rate box and
    the WLS warm start carry over), on tables (looked up inside the step) and on the polynomial
    fit (its coefficients given from Python)."""
    params = NDIParams(aileron="constrained", allocator="wls", roll_vectoring=True, command_limit="actuators",
                       feedforward=True, k_p=10.0, k_q=10.0, k_r=10.0, k_alpha=5.0, k_beta=5.0, k_mu=5.0,
                       model_aero=str(POLYNOMIAL_XML) if aero == "polynomial" else None)
    airframe = load_airframe()
    guidance = GuidanceParams(enabled=True, k_gamma=0.8, k_chi=0.6)
    di = NDIController(params, airframe, DT_S)
    folded = GuidedController(di, guidance, di.model)
    other = NDIController(params, airframe, DT_S)
    wrapped = GuidedController(other, guidance, replace(other.model))
    assert folded.folded and not wrapped.folded
    state = _state(alpha_deg=25.0, mu_deg=20.0)
    folded.reset(state)
    wrapped.reset(state)
    throttles = []
    for k, (d_gamma, d_chi) in enumerate(((2.0, -3.0), (-1.0, 10.0), (0.5, -40.0), (-3.0, 0.0), (0.0, 0.0))):
        now = state._replace(t_s=k / 120.0, alpha_rad=state.alpha_rad + 0.01 * k)
        reference = Row.of({**_reference(now, d_gamma_deg=d_gamma, d_chi_deg=d_chi), "beta_rad": 0.0,
                            "alpha_dot_rps": 0.1, "beta_dot_rps": 0.0, "mu_dot_rps": -0.2, "v_mps": now.v_mps - 5.0})
        one, two = folded.step(now.t_s, now, reference), wrapped.step(now.t_s, now, reference)
        assert one.commands == two.commands and one.throttle == two.throttle
        throttles.append(one.throttle)
        assert list(one.extras) == list(two.extras)
        assert one.extras.values.tobytes() == two.extras.values.tobytes()
        acted = (one.extras["alpha_guided_deg"], one.extras["mu_guided_deg"]) != pytest.approx(
            (math.degrees(reference["alpha_rad"]), math.degrees(reference["mu_rad"])), abs=1e-9)
        assert acted is (d_gamma != 0.0 or d_chi != 0.0)      # on the path the loop leaves the commands
    assert throttles[3] < 1.0 == throttles[0]       # 5 m/s fast and above the path: the throttle comes back


def test_a_wrapped_controller_is_sent_the_guided_throttle():
    """INDI has no compiled step to take the loop into: the wrapper's guided throttle is the one
    it commands (its own throttle, 0.9, where the reference gives none)."""
    params = INDIParams(aileron="constrained", allocator="wls", roll_vectoring=True, throttle=0.9)
    indi = INDIController(params, load_airframe(), DT_S)
    guided = GuidedController(indi, ON, indi.model)
    assert not guided.folded
    state = _state(alpha_deg=15.0)
    guided.reset(state)
    for d_v, d_gamma in ((-4.0, -1.0), (0.0, 0.0)):
        reference = Row.of({**_reference(state, d_gamma_deg=d_gamma), "beta_rad": 0.0, "v_mps": state.v_mps + d_v})
        _, _, expected = guided_attitude(indi.model, state, reference, ON, throttle=0.9)
        assert guided.step(0.0, state, reference).throttle == expected
        assert bool(expected < 0.9) is (d_v < 0.0)          # 4 m/s fast and above the path: taken back


def test_a_reference_given_as_a_dict_gives_what_its_row_gives(model):
    """The simulation hands a controller its reference as a ``Row``; a Python caller, or a plugin
    controller wrapping a built-in one, may hand a dict: the DI (the loop folded into its step),
    the loop around INDI and ``guided_attitude`` read it as its row."""
    airframe = load_airframe()
    state = _state(alpha_deg=25.0, mu_deg=20.0)
    plain = {**_reference(state, d_gamma_deg=1.0, d_chi_deg=-3.0), "beta_rad": 0.0, "v_mps": state.v_mps - 2.0}

    def di():
        inner = NDIController(NDIParams(allocator="wls", roll_vectoring=True), airframe, DT_S)
        return GuidedController(inner, ON, inner.model)

    def indi():
        inner = INDIController(INDIParams(allocator="wls", roll_vectoring=True), airframe, DT_S)
        return GuidedController(inner, ON, inner.model)

    for make in (di, indi):
        by_row, by_dict = make(), make()
        for controller in (by_row, by_dict):
            controller.reset(state)
        for t_s in (0.0, DT_S):
            now = state._replace(t_s=t_s)
            one, two = by_row.step(t_s, now, Row.of(plain)), by_dict.step(t_s, now, plain)
            assert one.commands == two.commands and one.throttle == two.throttle
            assert list(one.extras) == list(two.extras)
            np.testing.assert_array_equal([one.extras[k] for k in one.extras], [two.extras[k] for k in two.extras])
    assert guided_attitude(model, state, plain, ON) == guided_attitude(model, state, Row.of(plain), ON)


def test_the_loops_extras_follow_the_controllers_whether_a_row_or_a_dict(model):
    state = _state(mu_deg=20.0)
    reference = _reference(state, d_gamma_deg=1.0, d_chi_deg=-2.0)
    names = ("p_cmd_dps", "sat_stab")
    row = Row(names, np.array([1.5, 0.0]))
    by_row = GuidedController(_Fixed(row), ON, model)
    by_dict = GuidedController(_Fixed(dict(zip(names, (1.5, 0.0)))), ON, model)
    first, again = by_row.step(0.0, state, reference).extras, by_row.step(0.1, state, reference).extras
    plain = by_dict.step(0.0, state, reference).extras
    assert type(first) is Row and first.names is again.names      # one tuple: the log row's fast path
    assert list(first) == [*names, "alpha_guided_deg", "mu_guided_deg", "gamma_error_deg", "chi_error_deg"]
    assert dict(first) == pytest.approx(dict(plain)) and list(plain) == list(first)
    alpha_c, mu_c, _ = guided_attitude(model, state, reference, ON)
    assert first["alpha_guided_deg"] == math.degrees(alpha_c) and first["mu_guided_deg"] == math.degrees(mu_c)
    assert first["gamma_error_deg"] == pytest.approx(1.0) and first["chi_error_deg"] == pytest.approx(-2.0)
