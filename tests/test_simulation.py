"""The Simulation: reset / step / run, timed ``[[events]]`` on their exact step whatever the
controller decimation (recorded in meta.json), and the reference channels the log records."""

import json
import re
import textwrap
from pathlib import Path

import numpy as np
import pytest

from aircraft.errors import InputError
from aircraft.units import DEG_PER_RAD
from controllers.types import EffectorCommands
from harness.cli import main
from harness.run import _load_plant, _root, build_simulation
from harness.runlog import read_log
from harness.simulation import reference_column
from harness.scenario import load_scenario

REPO = Path(__file__).resolve().parent.parent
REFERENCE = REPO / "runs" / "optimise" / "min-time-collocation.csv"

# Free flight, open loop, both stabilators commanded to -4 deg from the start (they get there at
# 40 deg/s in about 0.1 s); an event that puts their rate limit to zero freezes them where they are.
FREE = """
[initial]
v_mps = 150.0
h_m = 3000.0
alpha_deg = 6.0
[simulation]
duration_s = 3.0
rate_hz = 120.0
controller_every = {every}
[controller]
type = "open-loop"
stab_left_deg = -4.0
stab_right_deg = -4.0
"""
EVENT = """
[[events]]
at_s = {at_s}
properties = {{ "fcs/limits/stab-rate-dps" = 0.0 }}
"""


def _fly(tmp_path, name, every=1, at_s=None, extra=""):
    folder = tmp_path / name
    folder.mkdir()
    text = FREE.format(every=every) + (EVENT.format(at_s=at_s) if at_s is not None else "") + extra
    (folder / "s.toml").write_text(text)
    code = main(["run", str(folder / "s.toml"), "--out", str(folder / "out")])
    columns, table = read_log(folder / "out")
    return code, {c: table[:, i] for i, c in enumerate(columns)}, json.loads((folder / "out" / "meta.json").read_text())


@pytest.mark.parametrize("every", [1, 7])
def test_an_event_lands_on_its_exact_step_whatever_the_decimation(tmp_path, every):
    """Frozen at 0.05 s (step 6; with every = 7 between two controller steps) the stabilator stops
    where six steps of motion took it, and stays there."""
    code, col, meta = _fly(tmp_path, f"every{every}", every=every, at_s=0.05)
    assert code == 0 and meta["status"] == "completed"
    assert meta["events"] == [{"at_s": 0.05, "step": 6, "t_s": pytest.approx(6 / 120.0, abs=1e-12),
                               "properties": {"fcs/limits/stab-rate-dps": 0.0}}]
    held = col["stab_left_deg"][col["time_s"] > 0.06]
    assert np.ptp(held) == 0.0                                   # frozen from the event on
    assert -2.5 < held[0] < -0.5                                 # part of the way: 6 steps at <= 40 deg/s
    _, free, _ = _fly(tmp_path, f"free{every}", every=every)
    assert free["stab_left_deg"][-1] == pytest.approx(-4.0, abs=1e-3)   # without the event it gets there


def test_where_an_event_lands_does_not_depend_on_the_decimation(tmp_path):
    """With the same (constant) commands the plant is the same flight whatever the controller
    rate: the frozen position agrees to the last digit with every = 1 and every = 7."""
    _, one, _ = _fly(tmp_path, "one", every=1, at_s=0.05)
    _, seven, _ = _fly(tmp_path, "seven", every=7, at_s=0.05)
    assert one["stab_left_deg"][-1] == seven["stab_left_deg"][-1]
    _, late, _ = _fly(tmp_path, "late", every=7, at_s=0.075)   # one step later (step 9): further on
    assert late["stab_left_deg"][-1] < seven["stab_left_deg"][-1] - 0.1


@pytest.mark.parametrize("entry, message", [
    ('[[events]]\nat_s = 5.0\nproperties = { "fcs/limits/stab-rate-dps" = 0.0 }\n',
     r"\[\[events\]\] #1 at_s: expected a number in \[0, 3\], got 5.0"),
    ('[[events]]\nat_s = -1\nproperties = { "fcs/limits/stab-rate-dps" = 0.0 }\n',
     r"\[\[events\]\] #1 at_s: expected a number in \[0, 3\]"),
    ('[[events]]\nat_s = 1.0\nproperties = { "fcs/limits/stab-rate-dsp" = 0.0 }\n',
     r"\[\[events\]\] #1 properties fcs/limits/stab-rate-dsp: aircraft 'f18harv' has no such JSBSim property "
     r"\(did you mean 'fcs/limits/stab-rate-dps'\?\)"),
    ('[[events]]\nat_s = 1.0\nproperties = { "fcs/limits/stab-rate-dps" = "fast" }\n',
     r"\[\[events\]\] #1 properties fcs/limits/stab-rate-dps: expected a number"),
    ('[[events]]\nat = 1.0\nproperties = { "fcs/limits/stab-rate-dps" = 0.0 }\n',
     r"\[\[events\]\] #1: unknown key 'at' \(did you mean 'at_s'\?\)"),
])
def test_a_bad_event_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, entry, message):
    (tmp_path / "s.toml").write_text(FREE.format(every=1) + entry)
    assert main(["run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(tmp_path / "s.toml") in err
    assert re.search(message, err), err
    assert not (tmp_path / "out").exists()


def test_reset_step_and_state_drive_a_flight_one_controller_period_at_a_time(tmp_path):
    (tmp_path / "s.toml").write_text(FREE.format(every=4))
    sc = load_scenario(tmp_path / "s.toml")
    root = _root(sc)
    simulation, _ = build_simulation(sc, root, root, _load_plant(sc, root))
    assert simulation.reset(0).state.t_s == 0.0
    times = []
    while simulation.step():                           # each call: one row, then 4 JSBSim steps
        times.append(simulation.state.t_s)
    assert np.allclose(np.diff(times), 4 / 120.0) and simulation.state.t_s == pytest.approx(3.0)
    log = simulation.log()
    assert log.status == "completed" and log.n_rows == 91 and log.jsbsim_steps == 360
    assert not simulation.step()                       # the flight has ended


def _on_reference(duration_s: float, reference_keys: str = "") -> str:
    """A DI scenario flying the min-time reference from its start for ``duration_s``."""
    return textwrap.dedent(f"""
        [initial]
        from_reference = true
        [simulation]
        duration_s = {duration_s}
        ground_h_m = -2000.0
        [controller]
        type = "ndi"
        [reference]
        file = "{REFERENCE}"
    """) + reference_keys + "\n"


def test_the_log_records_the_channels_the_reference_gives(tmp_path):
    (tmp_path / "s.toml").write_text(_on_reference(1.0, 'channels = ["alpha_rad", "mu_rad", "chi_rad", "v_mps"]'))
    assert main(["run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out")]) == 0
    assert json.loads((tmp_path / "out" / "meta.json").read_text())["status"] == "completed"
    columns, table = read_log(tmp_path / "out")
    assert {"alpha_ref_deg", "mu_ref_deg", "chi_ref_deg", "v_ref_mps"} <= set(columns)
    # beta joins: the DI reads it (its type names the channels it reads); gamma nobody asked for
    assert "beta_ref_deg" in columns and "gamma_ref_deg" not in columns
    meta = json.loads((tmp_path / "out" / "meta.json").read_text())
    assert meta["scenario"]["reference"]["channels"] == ["alpha_rad", "mu_rad", "chi_rad", "v_mps", "beta_rad"]
    col = {c: table[:, i] for i, c in enumerate(columns)}
    ref = np.genfromtxt(REFERENCE, delimiter=",", names=True)
    assert col["v_ref_mps"][0] == pytest.approx(ref["v_mps"][0], rel=1e-9)
    assert col["chi_ref_deg"][-1] == pytest.approx(np.interp(1.0, ref["time_s"], ref["chi_deg"]), abs=1e-6)


def test_a_reference_channel_the_table_lacks_is_one_line(tmp_path):
    (tmp_path / "s.toml").write_text(f'[reference]\nfile = "{REFERENCE}"\nchannels = ["alpha_rad", "throttle"]\n'
                                     '[initial]\nv_mps = 100.0\n')
    with pytest.raises(InputError, match="missing columns throttle"):
        load_scenario(tmp_path / "s.toml")


class _Recorded:
    """A controller that keeps every step's extras, and hands them on as they are or as a dict."""

    def __init__(self, inner, as_dict):
        self.inner, self.as_dict, self.extras = inner, as_dict, []

    def reset(self, initial_state):
        self.inner.reset(initial_state)

    def step(self, t_s, state, reference):
        cmd = self.inner.step(t_s, state, reference)
        self.extras.append(dict(cmd.extras))
        return EffectorCommands(cmd.commands, cmd.throttle, dict(cmd.extras)) if self.as_dict else cmd


def test_each_row_logs_its_own_steps_extras_whether_a_row_of_values_or_a_dict(tmp_path):
    """The DI returns its extras as a Row, which the simulation copies into the log row as
    it is: every row holds the extras of its own step, and the log is the one a dict gives."""
    (tmp_path / "s.toml").write_text(_on_reference(0.5))
    sc = load_scenario(tmp_path / "s.toml")
    root = _root(sc)
    logs = []
    for as_dict in (False, True):
        simulation, _ = build_simulation(sc, root, root, _load_plant(sc, root))
        simulation.controller = recorded = _Recorded(simulation.controller, as_dict)
        log = simulation.run()
        assert log.status == "completed" and log.n_rows == len(recorded.extras) == 61
        table = log.table()
        assert isinstance(recorded.extras[0], dict) and len(recorded.extras[0]) > 20
        for key in recorded.extras[0]:
            column = table[:, log.columns.index(key if key not in log.layout.columns else f"ctrl_{key}")]
            np.testing.assert_array_equal(column, [extras[key] for extras in recorded.extras])
        logs.append((log.columns, table))
    assert logs[0][0] == logs[1][0]
    np.testing.assert_array_equal(logs[0][1], logs[1][1])


class _CountedReference:
    """A reference that counts its look-ups: one ``at_times`` a flight, ``at`` for each tick
    whose time the simulation did not foresee."""

    def __init__(self, inner):
        self.inner, self.channels, self.duration_s = inner, inner.channels, inner.duration_s
        self.at_calls, self.at_times_calls = [], 0

    def at(self, t_s):
        self.at_calls.append(t_s)
        return self.inner.at(t_s)

    def at_times(self, times_s):
        self.at_times_calls += 1
        return self.inner.at_times(times_s)


@pytest.mark.parametrize("every", [1, 3])
def test_the_reference_of_a_flight_is_looked_up_once_and_logged_at_each_rows_time(tmp_path, every):
    """JSBSim's clock reads the tick times the simulation foresees (``tick_times``), so the
    reference is looked up once a flight; a tick at another time (here: an extra JSBSim step from
    outside, midway) is looked up at its own time. Every row logs the reference at its time."""
    (tmp_path / "s.toml").write_text(_on_reference(0.5).replace("[simulation]", f"[simulation]\ncontroller_every = {every}"))
    sc = load_scenario(tmp_path / "s.toml")
    root = _root(sc)
    for nudge in (False, True):
        simulation, _ = build_simulation(sc, root, root, _load_plant(sc, root))
        simulation.reference = counted = _CountedReference(simulation.reference)
        simulation.reset()
        ticks = 0
        while simulation.step():
            ticks += 1
            if nudge and ticks == 10:      # rows 0-9 flown: the clock one step ahead from row 10 on
                simulation.adapter.fdm.run()
        log = simulation.log()
        assert log.status == "completed" and counted.at_times_calls == 1
        assert len(counted.at_calls) == (log.n_rows - 10 if nudge else 0)
        table = log.table()
        times = table[:, log.columns.index("time_s")]
        for channel in counted.channels:
            column = table[:, log.columns.index(reference_column(channel))]
            factor = DEG_PER_RAD if channel.endswith("_rad") else 1.0
            i = counted.channels.index(channel)
            np.testing.assert_array_equal(column, [counted.inner.at(t)[i] * factor for t in times])
