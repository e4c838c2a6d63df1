"""The effectors' authority (``controllers.authority``) and the DI whose desired rates it bounds
(``[controller] command_limit = "actuators"``): the paper's gains on the HARV's rate-limited
actuators, without the limit cycle they fly into unbounded."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from aircraft.model import load_airframe
from controllers.authority import Authority, attainable, stopping_rate, wind_rate_bounds
from controllers.inversion import OuterLoop, follow_rates
from controllers.ndi import NDIController, NDIParams
from controllers.onboard import evaluate, positions
from controllers.types import Row
from harness.cli import main
from test_controllers_support import DT_S, make_state

REPO = Path(__file__).resolve().parent.parent
MIN_TIME = REPO / "runs" / "herbst" / "scenarios" / "min-time.toml"


def _stop_distance(rate, decel, jerk, dt=1e-5):
    """Distance to stop from ``rate`` with the deceleration ramped at ``jerk`` up to at most
    ``decel`` and back to zero at the stop (so that the aircraft stays on the command), integrated
    in time: up for ``ramp`` s, held for ``hold`` s, down for ``ramp`` s."""
    if rate * jerk <= decel * decel:
        ramp, hold = math.sqrt(rate / jerk), 0.0
    else:
        ramp, hold = decel / jerk, (rate - decel * decel / jerk) / decel
    x, v, t, total = 0.0, rate, 0.0, 2.0 * ramp + hold
    while t < total:
        a = jerk * min(t, ramp, total - t)
        v -= a * dt
        x += v * dt
        t += dt
    return x


@pytest.mark.parametrize("distance, decel, jerk", [(0.001, 50.0, 50.0), (0.05, 20.0, 5.0), (0.01, 2.0, 50.0), (0.2, 2.0, 50.0), (0.5, 0.5, 2.0),
                                                   (1.0, 5.0, 500.0)])
def test_the_stopping_rate_stops_within_the_distance_and_no_faster_rate_does(distance, decel, jerk):
    """Both branches (triangular and trapezoidal deceleration), against an integration of the motion."""
    rate = stopping_rate(distance, decel, jerk)
    assert _stop_distance(rate, decel, jerk) == pytest.approx(distance, rel=2e-3)
    assert _stop_distance(1.05 * rate, decel, jerk) > distance


def test_no_distance_or_no_authority_allows_no_rate():
    assert stopping_rate(0.0, 1.0, 1.0) == 0.0 and stopping_rate(0.1, 0.0, 1.0) == 0.0
    assert stopping_rate(0.1, 1.0, 0.0) == 0.0


def test_attainable_authority_is_every_effector_at_the_limit_that_helps():
    """Against a brute force over the box's corners (a linear map reaches its extremes there)."""
    rng = np.random.default_rng(3)
    inertia = np.diag([3e4, 2e5, 2.2e5])
    inertia[0, 2] = inertia[2, 0] = 2e3
    effectiveness = rng.normal(scale=1e4, size=(3, 4))
    u = rng.uniform(-0.1, 0.1, 4)
    lower, upper, rates = -0.3 * np.ones(4), 0.2 * np.ones(4), np.array([0.7, 0.7, 1.7, 1.4])
    alpha = math.radians(35.0)
    pitch, roll, yaw = attainable(effectiveness, np.linalg.inv(inertia), u, lower, upper, rates, alpha)
    corners = np.array(np.meshgrid(*[[lo, hi] for lo, hi in zip(lower, upper)])).reshape(4, -1).T
    accel = np.linalg.solve(inertia, effectiveness @ (corners - u).T)          # (3, 16)
    roll_axis = np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    yaw_axis = np.array([math.sin(alpha), 0.0, -math.cos(alpha)])     # beta_dot ~ p sin(alpha) - r cos(alpha)
    assert pitch.accel_up_rps2 == pytest.approx(accel[1].max()) and pitch.accel_down_rps2 == pytest.approx(-accel[1].min())
    assert roll.accel_up_rps2 == pytest.approx((roll_axis @ accel).max())
    assert yaw.accel_down_rps2 == pytest.approx(-(yaw_axis @ accel).min())
    g = np.linalg.solve(inertia, effectiveness)
    assert roll.jerk_rps3 == pytest.approx(np.sum(np.abs(roll_axis @ g) * rates))


def test_the_bound_uses_the_authority_that_brakes_the_motion_towards_the_command():
    """Moving up to a command above, the braking is the downward authority, and the other way."""
    pitch = Authority(accel_up_rps2=4.0, accel_down_rps2=1.0, jerk_rps3=20.0)
    roll = Authority(accel_up_rps2=2.0, accel_down_rps2=2.0, jerk_rps3=10.0)
    yaw = Authority(accel_up_rps2=3.0, accel_down_rps2=0.5, jerk_rps3=5.0)
    up, _, _ = wind_rate_bounds(pitch, roll, yaw, 0.2, 0.0, 0.0, 1.0)
    down, _, _ = wind_rate_bounds(pitch, roll, yaw, -0.2, 0.0, 0.0, 1.0)
    assert up == pytest.approx(stopping_rate(0.2, 1.0, 20.0)) and down == pytest.approx(stopping_rate(0.2, 4.0, 20.0))
    assert wind_rate_bounds(pitch, roll, yaw, 0.2, 0.0, 0.1, 0.5)[2] == pytest.approx(0.5 * stopping_rate(0.1, 2.0, 10.0))
    assert wind_rate_bounds(pitch, roll, yaw, 0.0, 0.02, 0.0, 0.5)[1] == pytest.approx(0.5 * stopping_rate(0.02, 0.5, 5.0))


def _fly(tmp_path, name, *overrides):
    out = tmp_path / name
    args = ["run", str(MIN_TIME), "--out", str(out)]
    for o in overrides:
        args += ["--set", o]
    assert main(args) == 0
    return json.loads((out / "meta.json").read_text())


@pytest.fixture(scope="module")
def bang_bang_reference(tmp_path_factory):
    """The minimum-time Herbst without moment feasibility: its roll-in and roll-out are bang-bang at
    the 30 deg/s bound of mu' from t = 0, as the shipped reference was before that default."""
    out = tmp_path_factory.mktemp("bang-bang") / "min-time.csv"
    assert main(["optimise", "herbst", "--problem", "min-time", "--no-moment-feasibility", "--out", str(out)]) == 0
    return out


def test_the_paper_s_gains_fly_the_minimum_time_herbst_on_the_harv_s_actuators_with_the_actuator_bound(
        tmp_path, bang_bang_reference):
    """On the bang-bang reference, unbounded, the paper's gains (30 / 7) limit-cycle on the 40 deg/s
    stabilators (max |beta| 12.7 deg, the heading 71 deg short); with the desired rates bounded by the
    effectors' authority the same gains fly the case to its end state: |beta| within the paper's 1 deg,
    heading, flight-path angle and speed within 5 deg, 5 deg and 5 m/s of the reference's."""
    reference = f'reference.file="{bang_bang_reference}"'
    free = _fly(tmp_path, "free", reference)["metrics"]
    bounded = _fly(tmp_path, "bounded", reference, 'controller.command_limit="actuators"')
    m = bounded["metrics"]
    assert free["max_abs_beta_deg"] > 5.0 and abs(free["heading_error_deg"]) > 30.0     # the limit cycle
    assert bounded["status"] == "completed"
    assert m["max_abs_beta_deg"] < 1.0
    assert abs(m["heading_error_deg"]) < 5.0 and abs(m["final_gamma_error_deg"]) < 5.0
    assert abs(m["final_v_error_mps"]) < 5.0
    assert m["rms_alpha_error_deg"] < 1.5


def test_the_fed_forward_rates_change_no_faster_than_the_effectors_can_follow():
    """With the actuator bound, the reference's rates are fed forward through a rate limiter at
    margin x the attainable acceleration of each axis, starting from zero (the aircraft at rest)."""
    accel = np.array([[2.0, 1.0], [4.0, 4.0], [3.0, 3.0]])   # (up, down) of pitch, yaw, roll: alpha, beta, mu
    fed, previous = np.zeros(3), 0.0
    for t_s, wanted, expected in ((0.0, (1.0, 0.0, -1.0), (0.0, 0.0, 0.0)),
                                  (0.1, (1.0, 0.0, -1.0), (0.1, 0.0, -0.15)),      # 0.5 x 2, 0.5 x 3
                                  (0.2, (-1.0, 0.0, -1.0), (0.05, 0.0, -0.3)),     # down at 0.5 x 1
                                  (10.0, (0.06, 0.0, -0.31), (0.06, 0.0, -0.31))):  # reached
        dt_s = t_s - previous
        fed = follow_rates(np.array(wanted), fed, dt_s, 0.5, accel)
        previous = t_s
        assert fed.tolist() == pytest.approx(expected)


def test_a_pinned_effector_leaves_the_outer_loop_s_authority_when_the_fault_is_told():
    """A known fault closes the effector's box; the actuator bound of the outer loop must see the
    closed box from the next step on (as a loop built on that box does), not the healthy one."""
    airframe = load_airframe()
    params = NDIParams(aileron="constrained", allocator="wls", roll_vectoring=True, command_limit="actuators",
                       command_margin=0.25)
    state = make_state(alpha_deg=30.0, beta_deg=0.0)
    reference = Row.of({"alpha_rad": state.alpha_rad + math.radians(3.0), "mu_rad": state.mu_rad + math.radians(20.0)})
    controller = NDIController(params, airframe, DT_S)
    point = evaluate(controller.model, state, positions(state))
    controller.reset(state)
    healthy = controller.outer.rates(controller.model, state, point, positions(state), reference)[1]
    for name in ("stab_left", "stab_right", "aileron", "tv_pitch_left", "tv_pitch_right"):
        controller.effector_fault(name, pinned_rad=0.0)
    told = controller.outer.rates(controller.model, state, point, positions(state), reference)[1]
    fresh = OuterLoop(params, controller.allocation_limits)       # built on the closed box
    assert told == fresh.rates(controller.model, state, point, positions(state), reference)[1]
    assert np.max(np.abs(np.subtract(told, healthy))) > 1e-3       # the closed box bounds the rates more
