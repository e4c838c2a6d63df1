"""The effector table (``aircraft/<name>/effectors.toml``): what it declares reaches the adapter,
the on-board model and the log; a malformed table is one line naming the file and the entry."""

import math
from pathlib import Path

import numpy as np
import pytest

import aircraft
from aircraft.effectors import effector_table_path, read_effectors
from aircraft.errors import InputError
from aircraft.model import load_airframe
from controllers.onboard import EFFECTORS
from harness.adapter import InitialCondition, JSBSimAdapter

HARV_TABLE = effector_table_path(aircraft.aircraft_dir("f18harv"))


def test_the_harv_table_is_the_on_board_model_s_effector_order_and_limit_keys():
    table = read_effectors(HARV_TABLE)
    assert table.names == EFFECTORS
    assert table.limit_keys == tuple(load_airframe().limit_sets["paper"].by_key)
    assert [c.name for c in table.channels] == ["stab_left", "stab_right", "aileron", "rudder", "tv_pitch",
                                                "tv_yaw", "tv_roll"]


def test_channels_from_positions_inverts_the_fcs_mixing_exactly():
    """The nozzles' demands are tv_pitch -+ tv_roll; the channels that put them at (a, b) are the mean
    and half the difference, to the last bit."""
    table = read_effectors(HARV_TABLE)
    rng = np.random.default_rng(1)
    for u in rng.uniform(-0.4, 0.4, size=(200, 7)).tolist():
        c = dict(zip([ch.name for ch in table.channels], table.channels_from_positions(u)))
        assert c["tv_pitch"] == 0.5 * (u[4] + u[5]) and c["tv_roll"] == 0.5 * (u[5] - u[4])
        assert c["tv_pitch"] - c["tv_roll"] == pytest.approx(u[4], abs=1e-15)
        assert (c["stab_left"], c["aileron"], c["tv_yaw"]) == (u[0], u[2], u[6])


def test_commands_reach_each_actuator_through_its_channels():
    """Channel commands that the table computes for given positions put every actuator there."""
    table = read_effectors(HARV_TABLE)
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, table, "aircraft")
    adapter.set_initial(InitialCondition(v_mps=150.0, h_m=3000.0, alpha_rad=0.1))
    wanted = (-0.05, 0.03, 0.1, -0.08, 0.06, 0.12, -0.04)
    from controllers.types import EffectorCommands
    adapter.write(EffectorCommands(table.channels_from_positions(wanted), 1.0))
    adapter.step(240)                                    # 2 s: every actuator has arrived
    assert np.allclose(adapter.read().state.effectors_rad, wanted, atol=1e-6)


def test_the_state_carries_jsbsim_s_body_angular_accelerations():
    """pdot, qdot, rdot are JSBSim's, and agree with the rates' change over the next step."""
    table = read_effectors(HARV_TABLE)
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, table, "aircraft")
    adapter.set_initial(InitialCondition(v_mps=150.0, h_m=3000.0, alpha_rad=0.3, beta_rad=0.05, p_rps=0.3))
    adapter.step(5)
    before = adapter.read().state
    assert before.pdot_rps2 == adapter.fdm["accelerations/pdot-rad_sec2"]
    adapter.step(1)
    after = adapter.read().state
    for rate, accel in (("p_rps", "pdot_rps2"), ("q_rps", "qdot_rps2"), ("r_rps", "rdot_rps2")):
        mean = 0.5 * (getattr(before, accel) + getattr(after, accel))
        finite = (getattr(after, rate) - getattr(before, rate)) * 120.0
        assert finite == pytest.approx(mean, rel=0.05, abs=1e-3), rate
    assert math.isfinite(after.qdot_rps2) and abs(after.pdot_rps2) > 0.01   # the roll rate is changing


@pytest.mark.parametrize("text, message", [
    ("[channels]\na = 'fcs/a-cmd-rad'\n", r"expected \[\[effectors\]\] entries"),
    ("[[effectors]]\nname = 'a'\ncommand = 'a'\nposition = 'fcs/a-pos-rad'\ncolumn = 'a_deg'\n",
     r"\[channels\]: expected name = \"jsbsim/property\" entries"),
    ("[channels]\nelev = 'fcs/e-cmd-rad'\n[[effectors]]\nname = 'e'\ncommand = 'elevator'\n"
     "position = 'fcs/e-pos-rad'\ncolumn = 'e_deg'\n",
     r"\[\[effectors\]\] #1 command: channel 'elevator' is not in \[channels\]"),
    ("[channels]\ne = 'fcs/e-cmd-rad'\n[[effectors]]\nname = 'e'\ncommand = 'e'\npositon = 'fcs/e-pos-rad'\n"
     "column = 'e_deg'\n", r"\[\[effectors\]\] #1: unknown key 'positon' \(did you mean 'position'\?\)"),
    ("[channels]\np = 'fcs/p-cmd-rad'\nr = 'fcs/r-cmd-rad'\n"
     "[[effectors]]\nname = 'a'\ncommand = {p = 1.0, r = 1.0}\nposition = 'fcs/a-pos-rad'\ncolumn = 'a_deg'\n"
     "[[effectors]]\nname = 'b'\ncommand = {p = 2.0, r = 2.0}\nposition = 'fcs/b-pos-rad'\ncolumn = 'b_deg'\n",
     "cannot be inverted"),
    ("[channels]\np = 'fcs/p-cmd-rad'\nr = 'fcs/r-cmd-rad'\n"
     "[[effectors]]\nname = 'a'\ncommand = 'p'\nposition = 'fcs/a-pos-rad'\ncolumn = 'a_deg'\n",
     "1 effectors need as many \\[channels\\], the table gives 2"),
    ("\x00\x81binary", "not valid TOML"),
])
def test_a_malformed_effector_table_is_one_line_naming_the_file(tmp_path, text, message):
    path = tmp_path / "effectors.toml"
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(InputError, match=message) as err:
        read_effectors(path)
    assert str(err.value).startswith(str(path)) and "\n" not in str(err.value)


def test_an_aircraft_whose_table_names_a_property_it_lacks_is_refused_with_the_property(tmp_path):
    text = Path(HARV_TABLE).read_text().replace('"fcs/tv-yaw-pos-rad"', '"fcs/tv-yaw-position-rad"')
    (tmp_path / "effectors.toml").write_text(text)
    with pytest.raises(RuntimeError, match="lacks JSBSim properties: fcs/tv-yaw-position-rad"):
        JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, read_effectors(tmp_path / "effectors.toml"))


def test_after_a_trim_the_commands_hold_the_trim_positions_and_the_pilot_inputs_are_zero():
    """JSBSim's trim moves its pilot inputs; the adapter folds them into the channels, so that a
    controller's command is an absolute position and no trim offset sits on top of it."""
    table = read_effectors(HARV_TABLE)
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, table, "paper")
    adapter.trim(150.0, 3000.0)
    positions = adapter.read().state.effectors_rad
    assert adapter.commands().commands == table.channels_from_positions(positions)
    assert adapter.commands().commands[table.channel_index("tv_pitch")] != 0.0    # the trim uses the nozzles
    for prop in ("fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm"):
        assert adapter.fdm[prop] == 0.0, prop
