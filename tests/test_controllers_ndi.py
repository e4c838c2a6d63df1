"""The NDI controller object and its parameters (no JSBSim)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import aircraft
from aircraft.errors import InputError
from aircraft.model import load_airframe
from controllers import inner
from controllers.inversion import channel_mix, record_commands
from controllers.indi import INDIController, INDIParams
from controllers.ndi import NDIController, NDIParams
from controllers.onboard import evaluate, positions
from controllers.outer import commanded_rates
from controllers.types import EffectorCommands, Row
from harness.cli import main
from test_controllers_support import DT_S, HARV_EFFECTORS, make_state

SOURCE = "runs/step.toml"
MIN_TIME = Path(__file__).resolve().parent.parent / "runs" / "herbst" / "scenarios" / "min-time.toml"


class StepReference:
    """(alpha_c, beta_c, mu_c) in rad, stepping from ``before`` to ``after`` at ``t_step_s``."""

    channels = ("alpha_rad", "beta_rad", "mu_rad")
    duration_s = math.inf

    def __init__(self, before, after, t_step_s=1.0):
        self.before, self.after, self.t_step_s = before, after, t_step_s

    def at(self, t_s):
        return self.after if t_s >= self.t_step_s else self.before


def _step(controller, reference, t_s, state):
    """One controller step with the reference's values at ``t_s``, as the simulation passes them."""
    return controller.step(t_s, state, Row(reference.channels, reference.at(t_s)))


def _channel(cmd, name):
    """The command of one HARV channel (rad)."""
    return cmd.commands[HARV_EFFECTORS.channel_index(name)]


@pytest.fixture(scope="module")
def harv():
    return load_airframe()


def test_presets_are_the_papers_gain_sets():
    free, constrained = NDIParams.preset("unconstrained"), NDIParams.preset("constrained")
    assert (free.k_p, free.k_q, free.k_r, free.k_alpha, free.k_beta, free.k_mu) == (30, 30, 30, 7, 7, 7)
    assert (constrained.k_p, constrained.k_alpha, constrained.k_beta, constrained.k_mu) == (30, 5, 5, 5)
    assert free.resolved_limit_set == "paper-free-aileron" and constrained.resolved_limit_set == "paper"


def test_mapping_starts_from_the_aileron_modes_preset_and_overrides_gains():
    params = NDIParams.from_mapping({"aileron": "constrained", "k_q": 25, "allocator": "wls",
                                     "roll_vectoring": True, "limit_set": "aircraft"}, SOURCE)
    assert (params.k_q, params.k_alpha, params.allocator, params.roll_vectoring) == (25.0, 5.0, "wls", True)
    assert params.resolved_limit_set == "aircraft"


@pytest.mark.parametrize("mapping, expected", [
    ({"k_alfa": 7.0}, ": unknown key 'k_alfa' (did you mean 'k_alpha'?)"),
    ({"k_p": "fast"}, "k_p must be a number (1/s), got str 'fast'"),
    ({"k_mu": True}, "k_mu must be a number (1/s), got bool True"),
    ({"k_r": -3.0}, "k_r must be > 0 and <= 1000 (1/s), got -3.0"),
    ({"alpha_dot_max_dps": 0}, "alpha_dot_max_dps must be > 0 and <= inf (deg/s), got 0"),
    ({"allocator": "pseudo-inverse"}, "allocator must be one of 'daisy-chain', 'wls', got 'pseudo-inverse'"),
    ({"aileron": "free"}, "aileron must be one of 'unconstrained', 'constrained', got 'free'"),
    ({"limit_set": "x31"}, "limit_set must be one of 'paper', 'aircraft', 'paper-free-aileron', got 'x31'"),
    ({"roll_vectoring": 1}, "roll_vectoring must be true or false, got int 1"),
    ({"aileron_limit": "total"}, "aileron_limit must be one of 'total-equivalent', 'surface', got 'total'"),
    ({"model_aero": "no/such/aero.xml"}, "model_aero: file not found: runs/no/such/aero.xml"),
])
def test_bad_parameters_are_one_line_errors_naming_file_and_key(mapping, expected):
    with pytest.raises(InputError) as err:
        NDIParams.from_mapping(mapping, SOURCE)
    message = str(err.value)
    assert message.startswith(f"{SOURCE}: [controller]") and expected in message
    assert "\n" not in message


@pytest.mark.parametrize("allocator", ["daisy-chain", "wls"])
@pytest.mark.parametrize("roll_vectoring", [False, True])
def test_commands_never_leave_the_limits(harv, allocator, roll_vectoring):
    params = NDIParams(allocator=allocator, roll_vectoring=roll_vectoring, aileron="constrained")
    reference = StepReference((math.radians(10.0), 0.0, 0.0), (math.radians(70.0), 0.0, math.radians(170.0)))
    controller = NDIController(params, harv, DT_S)
    limits = harv.limit_sets["paper"]
    rng = np.random.default_rng(4)
    controller.reset(make_state())
    for k in range(60):
        state = make_state(v_mps=rng.uniform(40, 200), alpha_deg=rng.uniform(-5, 80), beta_deg=rng.uniform(-5, 5),
                           p_dps=rng.uniform(-60, 60), q_dps=rng.uniform(-30, 30), r_dps=rng.uniform(-30, 30),
                           t_s=k / 30.0)
        cmd = _step(controller, reference, state.t_s, state)
        assert isinstance(cmd, EffectorCommands) and cmd.throttle == 1.0
        for value, name in _effectors(cmd):
            lim = getattr(limits, name)
            assert lim.min_rad - 1e-12 <= value <= lim.max_rad + 1e-12, name
        if not roll_vectoring:
            assert _channel(cmd, "tv_roll") == 0.0 and cmd.extras["sat_tv_roll"] == 0.0
        assert abs(cmd.extras["aileron_equiv_cmd_deg"]) <= 24.0 + 1e-9      # eq. 26 on the total equivalent


@pytest.mark.parametrize("allocator", ["daisy-chain", "wls"])
def test_the_constrained_aileron_limits_the_total_equivalent_unless_told_the_surface(harv, allocator):
    """A hard roll demand at alpha 40 deg, held for 0.8 s (the rate box opens from the reset's
    positions): the differential stabilator, free under "surface", takes the total equivalent
    aileron far past 24 deg; "total-equivalent" (the default) holds it."""
    reference = StepReference((math.radians(40.0), 0.0, math.radians(170.0)), (math.radians(40.0), 0.0, 0.0))
    state = make_state(v_mps=80.0, alpha_deg=40.0, beta_deg=0.0, p_dps=0.0, q_dps=0.0, r_dps=0.0)
    equivalent = {}
    for mode in ("total-equivalent", "surface"):
        params = NDIParams.from_mapping({"aileron": "constrained", "allocator": allocator, "aileron_limit": mode}, SOURCE)
        controller = NDIController(params, harv, DT_S)
        controller.reset(state)
        for k in range(100):          # 0.83 s, before the reference's step
            cmd = _step(controller, reference, k * DT_S, state._replace(t_s=k * DT_S))
        equivalent[mode] = cmd.extras["aileron_equiv_cmd_deg"]
        assert cmd.extras["sat_aileron"] == 1.0
    assert equivalent["total-equivalent"] == pytest.approx(24.0, abs=1e-6)
    assert equivalent["surface"] > 40.0


def test_extras_log_rates_moments_references_and_saturation(harv):
    reference = StepReference((math.radians(20.0), 0.0, 0.0), (math.radians(20.0), 0.0, 0.0))
    controller = NDIController(NDIParams(allocator="wls"), harv, DT_S)
    state = make_state(alpha_deg=20.0, beta_deg=0.0, p_dps=0.0, q_dps=0.0, r_dps=0.0)
    controller.reset(state)
    extras = _step(controller, reference, 0.0, state).extras
    expected = {"p_cmd_dps", "q_cmd_dps", "r_cmd_dps", "l_req_nm", "m_req_nm", "n_req_nm", "l_ach_nm",
                "m_ach_nm", "n_ach_nm", "alpha_ref_deg", "beta_ref_deg", "mu_ref_deg", "sat_stab",
                "sat_aileron", "sat_rudder", "sat_tv_pitch", "sat_tv_yaw", "sat_tv_roll", "stab_left_cmd_deg",
                "stab_right_cmd_deg", "aileron_cmd_deg", "rudder_cmd_deg", "tv_pitch_cmd_deg", "tv_yaw_cmd_deg",
                "tv_roll_cmd_deg", "aileron_equiv_cmd_deg"}
    assert set(extras) == expected
    assert extras["alpha_ref_deg"] == pytest.approx(20.0) and extras["beta_ref_deg"] == 0.0
    assert all(extras[k] in (0.0, 1.0) for k in expected if k.startswith("sat_"))


def _effectors(cmd):
    """(value, limit name) of every effector the plant sees, nozzles one by one."""
    c = {name: _channel(cmd, name) for name in ("stab_left", "stab_right", "aileron", "rudder", "tv_pitch",
                                                 "tv_yaw", "tv_roll")}
    return [(c["stab_left"], "stab"), (c["stab_right"], "stab"), (c["aileron"], "aileron"),
            (c["rudder"], "rudder"), (c["tv_pitch"] - c["tv_roll"], "tv_pitch"),
            (c["tv_pitch"] + c["tv_roll"], "tv_pitch"), (c["tv_yaw"], "tv_yaw")]


def test_wls_commands_move_at_most_one_rate_step_from_the_previous_command(harv):
    params = NDIParams(allocator="wls", roll_vectoring=True)
    dt = 1.0 / 120.0
    reference = StepReference((math.radians(60.0), 0.0, 1.5), (math.radians(-10.0), 0.0, -1.5), t_step_s=dt)
    controller = NDIController(params, harv, DT_S)       # full demand one way, then the other
    state = make_state(alpha_deg=20.0)
    controller.reset(state)
    first = _step(controller, reference, 0.0, state)
    second = _step(controller, reference, dt, make_state(alpha_deg=20.0, t_s=dt))
    limits = harv.limit_sets[params.resolved_limit_set]
    moves = [(b - a, k) for (a, k), (b, _) in zip(_effectors(first), _effectors(second))]
    assert all(abs(m) <= getattr(limits, k).rate_rps * dt + 1e-12 for m, k in moves)
    assert any(abs(m) == pytest.approx(getattr(limits, k).rate_rps * dt) for m, k in moves)  # a rate limit bites


@pytest.mark.parametrize("kind", ["ndi", "indi"])
def test_the_first_command_after_a_reset_moves_at_most_one_rate_step_from_the_positions(harv, kind):
    """The reset's state says where the actuators are; the first command is bounded by their rates
    from there, one controller period, as every later one is from the command before (without
    it a noisy first sample could send the 82 deg/s rudder 23 deg away, and the bound around that
    command would then hold it there while the actuator chased it)."""
    params = (INDIParams if kind == "indi" else NDIParams)(allocator="wls", roll_vectoring=True)
    controller = (INDIController if kind == "indi" else NDIController)(params, harv, DT_S)
    reference = StepReference((math.radians(60.0), 0.0, 1.5), (math.radians(60.0), 0.0, 1.5))
    state = make_state(alpha_deg=20.0, positions_deg=(-6.0, -2.0, 5.0, -8.0, 4.0, -3.0, 6.0))
    controller.reset(state)
    first = _step(controller, reference, 0.0, state)
    limits = harv.limit_sets[params.resolved_limit_set]
    moves = [(value - held, name) for (value, name), held in zip(_effectors(first), state.effectors_rad)]
    assert all(abs(m) <= getattr(limits, k).rate_rps * DT_S + 1e-12 for m, k in moves)
    assert any(abs(m) == pytest.approx(getattr(limits, k).rate_rps * DT_S) for m, k in moves)  # a rate limit bites


@pytest.mark.parametrize("every", [1, 4])
def test_a_flight_s_first_command_moves_one_controller_period_at_the_rates(harv, tmp_path, every):
    """Flown through ``harv run`` with the controller every ``every`` JSBSim steps: the first
    command is bounded by the rates over the controller period the harness gives (every / rate),
    and the demand at the start of the min-time Herbst reaches that bound."""
    out = tmp_path / "out"
    assert main(["run", str(MIN_TIME), "--out", str(out), "--set", "simulation.duration_s=0.1",
                 "--set", f"simulation.controller_every={every}"]) == 0
    first = pd.read_csv(out / "log.csv").iloc[0]
    limits = harv.limit_sets["paper"]
    period_s = every / 120.0
    moves = [(abs(first[f"{command}_cmd_deg"] - first[f"{position}_deg"]), getattr(limits, name).rate_rps)
             for command, position, name in (("stab_left", "stab_left", "stab"), ("aileron", "da", "aileron"),
                                             ("rudder", "dr", "rudder"), ("tv_yaw", "tv_yaw", "tv_yaw"))]
    assert all(move <= math.degrees(rate * period_s) + 1e-9 for move, rate in moves), moves
    assert any(move == pytest.approx(math.degrees(rate * period_s)) for move, rate in moves), moves


@pytest.mark.parametrize("allocator", ["daisy-chain", "wls"])
def test_saturation_flags_mark_commands_on_a_position_limit(harv, allocator):
    reference = StepReference((math.radians(80.0), 0.0, 2.5), (math.radians(80.0), 0.0, 2.5))
    controller = NDIController(NDIParams(allocator=allocator, aileron="constrained"), harv, DT_S)
    state = make_state(v_mps=60.0, alpha_deg=20.0)
    controller.reset(state)
    for k in range(110):              # 0.9 s: the effectors reach their limits from the reset
        cmd = _step(controller, reference, k * DT_S, state._replace(t_s=k * DT_S))
    limits = harv.limit_sets["paper"]
    flags = 0.0
    for flag, value, name in (("sat_aileron", _channel(cmd, "aileron"), "aileron"),
                              ("sat_rudder", _channel(cmd, "rudder"), "rudder"),
                              ("sat_tv_yaw", _channel(cmd, "tv_yaw"), "tv_yaw"),
                              ("sat_stab", _channel(cmd, "stab_left"), "stab")):
        lim = getattr(limits, name)
        on_limit = min(abs(value - lim.min_rad), abs(value - lim.max_rad)) < 1e-9
        if flag != "sat_stab":           # one stabilator half on its limit is enough for the flag
            assert cmd.extras[flag] == float(on_limit), flag
        flags += cmd.extras[flag]
    assert flags > 0.0                    # the demand is far beyond what the effectors make


def test_onboard_model_can_read_another_aero_file_than_the_plant(harv):
    aero_dir = Path(aircraft.aircraft_dir()) / "aero"
    params = NDIParams.from_mapping({"model_aero": "harv_polynomial.xml"}, str(aero_dir / "scenario.toml"))
    assert params.model_aero == str((aero_dir / "harv_polynomial.xml").resolve())
    reference = StepReference((math.radians(20.0), 0.0, 0.0), (math.radians(20.0), 0.0, 0.0))
    mismatched = NDIController(params, harv, DT_S)
    matched = NDIController(NDIParams(), harv, DT_S)
    assert mismatched.model.aero.kind == "polynomial" and matched.model.aero.kind == "table"
    state = make_state(alpha_deg=37.0)
    for controller in (mismatched, matched):
        controller.reset(state)
    assert (_step(mismatched, reference, 0.0, state).extras["m_req_nm"]
            != _step(matched, reference, 0.0, state).extras["m_req_nm"])


def _by_pieces(controller, t_s, state, reference):
    """One DI step composed from the controller's pieces as Python calls (the model, the outer
    loop, the inner loop, the allocation, the logged commands): what ``ndi_step`` does in one call."""
    u_now = positions(state)
    point = evaluate(controller.model, state, u_now)
    command, rates = controller.outer.rates(controller.model, state, point, u_now, reference)
    moment = inner.required_moments(controller.model.inertia_rows, (state.p_rps, state.q_rps, state.r_rps), rates,
                                    controller._inner_gains)
    u, achieved, aileron = controller.allocate(t_s, point, moment, u_now)
    commanded, extras = controller.allocation_limits.command_extras(u, aileron)
    logged = (*map(math.degrees, rates), *moment, *achieved.tolist(), *map(math.degrees, command), *extras.values())
    return commanded, logged


@pytest.mark.parametrize("allocator, roll_vectoring, aileron", [("wls", True, "constrained"),
                                                                ("wls", False, "unconstrained"),
                                                                ("daisy-chain", True, "constrained")])
def test_the_one_call_step_is_its_pieces_called_one_by_one(harv, allocator, roll_vectoring, aileron):
    """NDIController.step (one compiled call) gives, to the bit, what the model, the outer loop,
    the inner loop, the allocation and the logged commands give called one by one from Python,
    step after step (the memory of both: rate box, warm start, fed-forward rates, integral), with
    a known fault told halfway."""
    params = NDIParams(allocator=allocator, roll_vectoring=roll_vectoring, aileron=aileron, k_p=10.0, k_q=10.0,
                       k_r=10.0, command_limit="actuators", command_margin=0.25, feedforward=True, ki_alpha=1.0)
    whole, pieces = NDIController(params, harv, DT_S), NDIController(params, harv, DT_S)
    reference = Row.of({"alpha_rad": math.radians(45.0), "mu_rad": math.radians(30.0), "alpha_dot_rps": 0.2,
                        "mu_dot_rps": -0.1})
    dt = 1.0 / 120.0
    state = make_state(alpha_deg=25.0)
    for controller in (whole, pieces):
        controller.reset(state)
    for n in range(12):
        if n == 6:
            for controller in (whole, pieces):
                controller.effector_fault("rudder", pinned_rad=math.radians(3.0), effectiveness=0.5)
        state = make_state(alpha_deg=25.0 + n, p_dps=10.0 - 2.0 * n, t_s=n * dt)
        cmd = whole.step(state.t_s, state, reference)
        commanded, logged = _by_pieces(pieces, state.t_s, state, reference)
        assert cmd.commands == commanded
        assert list(cmd.extras) == list(whole.extra_keys) and len(logged) == len(whole.extra_keys)
        np.testing.assert_array_equal(np.array([cmd.extras[k] for k in whole.extra_keys]), np.array(logged))


def test_without_the_actuator_bound_the_reference_rates_are_fed_forward_as_they_are(harv):
    """feedforward with command_limit "fixed": the desired rates are k (y_c - y) plus the
    reference's own rates, unmoved (eq. 27 with y_dot_ref, inverted by eq. 28), step after step."""
    controller = NDIController(NDIParams(feedforward=True), harv, DT_S)
    reference = Row.of({"alpha_rad": math.radians(40.0), "beta_rad": 0.0, "mu_rad": math.radians(20.0),
                        "alpha_dot_rps": 0.3, "beta_dot_rps": 0.0, "mu_dot_rps": -0.2})
    state = make_state(alpha_deg=30.0)
    controller.reset(state)
    command = (reference["alpha_rad"], 0.0, reference["mu_rad"])
    gains = (controller.params.k_alpha, controller.params.k_beta, controller.params.k_mu)
    for n in range(3):
        state = make_state(alpha_deg=30.0 + n, t_s=n / 120.0)
        u_now = positions(state)
        point = evaluate(controller.model, state, u_now)
        _, rates = controller.outer.rates(controller.model, state, point, u_now, reference)
        fed = commanded_rates(state, point, command, gains, controller.outer.clips, feedforward_rps=(0.3, 0.0, -0.2))
        assert rates == fed and rates != commanded_rates(state, point, command, gains, controller.outer.clips)


def test_the_extras_row_is_a_mapping_of_the_names_to_the_values():
    names = ("a_deg", "b_nm", "sat_x")
    row = Row(names, np.array([1.5, -2.0, math.nan]))
    assert list(row) == list(names) and len(row) == 3 and row["b_nm"] == -2.0 and math.isnan(row["sat_x"])
    assert dict(row).keys() == set(names) and "c" not in row
    with pytest.raises(KeyError):
        row["c"]


@pytest.mark.parametrize("limited, flagged", [(True, 1.0), (False, 0.0)])
def test_the_aileron_flag_marks_the_equivalent_aileron_on_its_limit_when_it_is_limited(limited, flagged):
    """sat_aileron is 1 where the total equivalent aileron of the command rests on its limit
    (the surface itself inside its box), when the allocation limits it; not otherwise."""
    lower, upper = np.full(7, -0.5), np.full(7, 0.5)
    row = np.array([0.5, -0.5, 1.0, 0.0, 0.0, 0.0, 0.0])        # the equivalent aileron of u: 0.4 rad
    u = np.array([0.2, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0])
    weights, direct = channel_mix(HARV_EFFECTORS)
    commands, extras = np.empty(7), np.empty(14)
    record_commands(u, lower, upper, True, row, limited, -0.4, 0.4, False, weights, direct, commands, extras)
    assert extras[7] == pytest.approx(math.degrees(0.4))              # aileron_equiv_cmd_deg
    assert extras[8:].tolist() == [0.0, flagged, 0.0, 0.0, 0.0, 0.0]  # sat_stab, sat_aileron, ...


# which saturation flags (SATURATION_FLAGS order) an effector alone on a bound raises, with roll vectoring
_FLAGS_OF = {0: (1, 0, 0, 0, 0, 0), 1: (1, 0, 0, 0, 0, 0), 2: (0, 1, 0, 0, 0, 0), 3: (0, 0, 1, 0, 0, 0),
             4: (0, 0, 0, 1, 0, 1), 5: (0, 0, 0, 1, 0, 1), 6: (0, 0, 0, 0, 1, 0)}


@pytest.mark.parametrize("roll_vectoring", [True, False])
@pytest.mark.parametrize("side", [-1, 1])
@pytest.mark.parametrize("j", range(7))
def test_each_effector_on_a_bound_raises_its_own_saturation_flags(j, side, roll_vectoring):
    """One effector on its lower or upper bound (the rest inside the box) raises its flag: a
    stabilator half sat_stab, either nozzle sat_tv_pitch and, with roll vectoring, sat_tv_roll;
    nothing else (the equivalent aileron is not limited here)."""
    lower, upper = np.full(7, -0.5), np.full(7, 0.5)
    u = np.full(7, 0.1)
    u[j] = lower[j] if side < 0 else upper[j]
    weights, direct = channel_mix(HARV_EFFECTORS)
    commands, extras = np.empty(7), np.empty(14)
    record_commands(u, lower, upper, True, np.zeros(7), False, 0.0, 0.0, roll_vectoring, weights, direct, commands,
                    extras)
    expected = list(map(float, _FLAGS_OF[j]))
    expected[5] *= roll_vectoring
    assert extras[8:].tolist() == expected
