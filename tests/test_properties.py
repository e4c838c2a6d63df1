"""``[properties]``: JSBSim properties set on the plant from a scenario (e.g. actuator rate
limits), validated against the aircraft, and known to the controller's on-board limits."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from aircraft.model import load_airframe, with_property_overrides

STEP_SCENARIO = """
[initial]
v_mps = 150.0
h_m = 3000.0
[simulation]
duration_s = 0.5
[controller]
type = "open-loop"
stab_left_deg = -20.0
stab_right_deg = -20.0
"""


def harv(*args):
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True)


def stab_rate_dps(tmp_path, extra: str) -> float:
    tmp_path.mkdir()
    (tmp_path / "s.toml").write_text(STEP_SCENARIO + extra)
    result = harv("run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out"))
    assert result.returncode == 0, result.stderr
    log = pd.read_csv(tmp_path / "out" / "log.csv")
    return float(np.max(np.abs(np.diff(log.stab_left_deg)) / np.diff(log.time_s)))


def test_a_rate_limit_set_from_the_scenario_changes_the_plant(tmp_path):
    default = stab_rate_dps(tmp_path / "a", "")
    faster = stab_rate_dps(tmp_path / "b", '[properties]\n"fcs/limits/stab-rate-dps" = 400.0\n')
    assert default == pytest.approx(40.0, rel=1e-6)  # the HARV's stabilator rate
    assert faster == pytest.approx(400.0, rel=1e-6)  # the new limit binds (log rounding: 9 digits)


@pytest.mark.parametrize("extra,message", [
    ('[properties]\n"fcs/limits/stab-rate" = 400.0\n', "[properties] fcs/limits/stab-rate: aircraft 'f18harv' has no such"),
    ('[properties]\n"fcs/limits/stab-rate-dps" = "fast"\n', "[properties] fcs/limits/stab-rate-dps: expected a number"),
])
def test_bad_properties_are_one_line_exit_2_and_nothing_written(tmp_path, extra, message):
    (tmp_path / "s.toml").write_text(STEP_SCENARIO + extra)
    result = harv("run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out"))
    assert result.returncode == 2
    assert message in result.stderr and str(tmp_path / "s.toml") in result.stderr
    assert result.stderr.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_limit_properties_reach_the_airframe_the_controller_sees():
    af = load_airframe()
    changed = with_property_overrides(af, {"fcs/limits/stab-rate-dps": 400.0,
                                           "fcs/limits/paper/aileron-max-deg": 30.0,
                                           "fcs/actuators/surface-bandwidth-rps": 100.0})
    for name, limits in changed.limit_sets.items():
        assert limits.stab.rate_rps == pytest.approx(math.radians(400.0))
        assert limits.rudder == af.limit_sets[name].rudder
    assert changed.limit_sets["paper"].aileron.max_rad == pytest.approx(math.radians(30.0))
    assert changed.limit_sets["aircraft"].aileron == af.limit_sets["aircraft"].aileron
    assert with_property_overrides(af, {}).limit_sets == af.limit_sets


def test_a_misspelt_property_in_a_batch_spec_stops_the_batch_before_any_run(tmp_path):
    (tmp_path / "s.toml").write_text(STEP_SCENARIO)
    (tmp_path / "spec.toml").write_text('scenarios = ["s.toml"]\n[[overrides]]\n'
                                        'properties."fcs/limits/stab-rate-dpss" = 10.0\n')
    result = harv("batch", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "out"))
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert "spec.toml: run 0001-s: [properties] fcs/limits/stab-rate-dpss" in result.stderr
    assert "did you mean 'fcs/limits/stab-rate-dps'?" in result.stderr
    assert not (tmp_path / "out").exists()
