"""The JSBSim adapter flying f18harv: initial conditions, trim, state read-out and commands."""

import math

import pytest

import aircraft
from aircraft.effectors import effector_table_path, read_effectors
from controllers.types import EffectorCommands, FlightState
from harness.adapter import FT_M, STATE_FIELDS, InitialCondition, JSBSimAdapter

HARV = read_effectors(effector_table_path(aircraft.aircraft_dir("f18harv")))


def commands(throttle=1.0, **rad):
    """EffectorCommands from HARV channel values by name (rad); the others zero."""
    return EffectorCommands(tuple(rad.get(c.name, 0.0) for c in HARV.channels), throttle)


@pytest.fixture(scope="module")
def adapter():
    return JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, HARV)


@pytest.mark.parametrize("alpha_deg", [0.0, 20.0, 40.0, 60.0])
def test_initial_condition_round_trip_up_to_60_deg_alpha(adapter, alpha_deg):
    """What JSBSim holds after run_ic is the request, read from JSBSim's own properties."""
    ic = InitialCondition(v_mps=90.0, h_m=4000.0, alpha_rad=math.radians(alpha_deg), beta_rad=math.radians(-8),
                          mu_rad=math.radians(35), gamma_rad=math.radians(12), chi_rad=math.radians(-120),
                          p_rps=0.2, q_rps=-0.1, r_rps=0.05)
    adapter.set_initial(ic)
    f = adapter.fdm
    assert f["aero/alpha-rad"] == pytest.approx(ic.alpha_rad, abs=1e-9)
    assert f["aero/beta-rad"] == pytest.approx(ic.beta_rad, abs=1e-9)
    assert f["velocities/vt-fps"] * FT_M == pytest.approx(ic.v_mps, rel=1e-9)
    assert f["flight-path/gamma-rad"] == pytest.approx(ic.gamma_rad, abs=1e-9)
    assert math.remainder(f["flight-path/psi-gt-rad"] - ic.chi_rad, 2 * math.pi) == pytest.approx(0, abs=1e-9)
    assert [f["velocities/p-rad_sec"], f["velocities/q-rad_sec"], f["velocities/r-rad_sec"]] == \
        pytest.approx([0.2, -0.1, 0.05], abs=1e-9)
    s = adapter.read().state
    assert s.mu_rad == pytest.approx(ic.mu_rad, abs=1e-9)
    assert s.h_m == pytest.approx(4000.0, abs=1e-6) and s.x_m == 0.0 and s.y_m == 0.0


def test_state_is_the_named_tuple_built_normally(adapter):
    adapter.set_initial(InitialCondition(v_mps=120.0, h_m=3000.0, alpha_rad=0.2))
    adapter.step(10)
    s = adapter.read().state
    assert type(s) is FlightState
    assert s == FlightState(**{name: getattr(s, name) for name in FlightState._fields})
    assert len(s.effectors_rad) == len(adapter.effectors.effectors) and len(s.thrust_n) == adapter.n_engines
    assert s.mass_kg == pytest.approx(adapter.fdm["inertia/mass-slugs"] * 14.593902937)


def test_logged_values_are_the_state_and_sample_quantities_they_name(adapter):
    """The log stores ``Sample.logged`` by position: each value is the field ``logged_fields`` names
    (a state field, a thrust per engine, an effector position, a Sample quantity or, for the
    aircraft's signals, the JSBSim property the effector table gives)."""
    adapter.set_initial(InitialCondition(v_mps=120.0, h_m=3000.0, alpha_rad=0.2, beta_rad=0.05, p_rps=0.1))
    adapter.write(commands(stab_left=0.05, stab_right=-0.03, tv_pitch=0.1, tv_roll=0.02))
    adapter.step(30)
    smp = adapter.read()
    fields = adapter.logged_fields
    assert len(smp.logged) == len(fields)
    signals = dict(HARV.signals)
    thrust = {f"thrust_{i}_n": x for i, x in enumerate(smp.state.thrust_n)}
    positions = {f"{e.name}_rad": x for e, x in zip(HARV.effectors, smp.state.effectors_rad)}
    assert len(thrust) == 2 and len(positions) == len(HARV.effectors)
    for name, value in zip(fields, smp.logged):
        if name in STATE_FIELDS:
            expected = getattr(smp.state, name)
        elif name in thrust:
            expected = thrust[name]
        elif name in positions:
            expected = positions[name]
        elif name in signals:
            expected = adapter.fdm[signals[name]]
        else:
            expected = getattr(smp, name)
        assert value == expected, name


def test_position_is_north_east_of_the_start(adapter):
    adapter.set_initial(InitialCondition(v_mps=150.0, h_m=3000.0, alpha_rad=0.1, chi_rad=math.radians(135)))
    adapter.step(240)                           # 2 s heading south-east
    s = adapter.read().state
    dist = math.hypot(s.x_m, s.y_m)
    assert s.x_m < 0.0 < s.y_m
    assert dist == pytest.approx(adapter.fdm["position/distance-from-start-mag-mt"], rel=1e-3)


def test_trim_holds_level_flight(adapter):
    adapter.trim(v_mps=124.0, h_m=7620.0)
    s0 = adapter.read().state
    assert 5.0 < math.degrees(s0.alpha_rad) < 20.0 and 0.0 < adapter.throttle <= 1.0
    adapter.step(600)                           # 5 s untouched
    s1 = adapter.read().state
    # a trim leaves residual accelerations of order 1e-4 ft/s^2: drift over 5 s well under these
    assert abs(s1.h_m - s0.h_m) < 1.0 and abs(s1.v_mps - s0.v_mps) < 0.05
    assert abs(math.degrees(s1.alpha_rad - s0.alpha_rad)) < 0.05


def test_commands_reach_the_effectors_with_their_signs(adapter):
    adapter.set_initial(InitialCondition(v_mps=150.0, h_m=5000.0, alpha_rad=0.1))
    cmd = commands(stab_left=0.05, stab_right=-0.03, aileron=0.1, rudder=-0.1, tv_pitch=0.1, tv_yaw=-0.05,
                   tv_roll=0.02, throttle=0.7)
    adapter.write(cmd)
    adapter.step(240)                           # 2 s: actuators have settled
    smp = adapter.read()
    s = smp.state
    pos = dict(zip(HARV.names, s.effectors_rad))
    assert [pos["stab_left"], pos["stab_right"], pos["aileron"], pos["rudder"], pos["tv_yaw"]] == \
        pytest.approx([0.05, -0.03, 0.1, -0.1, -0.05], abs=1e-4)
    assert [pos["tv_pitch_left"], pos["tv_pitch_right"]] == pytest.approx([0.08, 0.12], abs=1e-4)
    elevator_rad = smp.logged[adapter.logged_fields.index("de_deg")]      # logged in rad
    stab_diff_rad = smp.logged[adapter.logged_fields.index("dsd_deg")]
    assert elevator_rad == pytest.approx(0.01, abs=1e-4) and stab_diff_rad == pytest.approx(0.04, abs=1e-4)
    assert adapter.fdm["fcs/throttle-cmd-norm[1]"] == 0.7


def test_each_start_is_independent_of_earlier_flights(adapter):
    """Time restarts at 0, fuel is refilled, actuators and engines start at rest: same start, same state."""
    adapter.trim(v_mps=124.0, h_m=7620.0)
    first = adapter.read()
    adapter.write(commands(stab_left=-0.2, rudder=0.3, throttle=1.0))
    adapter.step(600)
    assert adapter.read().state.mass_kg < first.state.mass_kg        # fuel burnt
    adapter.trim(v_mps=124.0, h_m=7620.0)
    assert adapter.read() == first and first.state.t_s == 0.0
