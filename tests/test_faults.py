"""Faults through the timed events and JSBSim's own actuator malfunctions: an unknown stuck rudder
(``fcs/rudder-actuator/malfunction/fail_stuck``) on the minimum-time Herbst, flown with the headline
variant's controller (runs/herbst/study-harv.toml, without its sensor noise)."""

import json
from pathlib import Path

import numpy as np
import pytest

from harness.cli import main
from harness.runlog import read_log

REPO = Path(__file__).resolve().parent.parent
HARV = ["controller.k_p=10.0", "controller.k_q=10.0", "controller.k_r=10.0", "controller.k_alpha=5.0",
        "controller.k_beta=5.0", "controller.k_mu=5.0", 'controller.command_limit="actuators"',
        "controller.command_margin=0.25", "controller.feedforward=true"]


@pytest.mark.parametrize("onset_s", [2.0, 6.0])
def test_the_recommended_controller_survives_a_rudder_stuck_at_its_onset(tmp_path, onset_s):
    """The rudder freezes where it is on the event's step and the case is still flown: |beta| within
    the paper's 1 deg and the heading within 5 deg of the reference's (measured 0.86 / 0.27 deg and
    -2.5 / -2.6 deg for onsets at 2 and 6 s), the yaw vector and the differential surfaces doing the
    rudder's work."""
    text = (REPO / "runs" / "herbst" / "scenarios" / "min-time.toml").read_text().replace(
        "../../optimise/", str(REPO / "runs" / "optimise") + "/")
    text += f'\n[[events]]\nat_s = {onset_s}\nproperties = {{ "fcs/rudder-actuator/malfunction/fail_stuck" = 1.0 }}\n'
    scenario = tmp_path / "stuck.toml"
    scenario.write_text(text)
    args = ["run", str(scenario), "--out", str(tmp_path / "out")]
    for key_value in HARV:
        args += ["--set", key_value]
    assert main(args) == 0
    meta = json.loads((tmp_path / "out" / "meta.json").read_text())
    assert meta["events"][0]["step"] == int(onset_s * 120)
    columns, table = read_log(tmp_path / "out")
    col = {c: table[:, i] for i, c in enumerate(columns)}
    after = col["time_s"] > onset_s + 0.01
    assert np.ptp(col["dr_deg"][after]) == 0.0                    # stuck: JSBSim holds the actuator
    assert np.ptp(col["rudder_cmd_deg"][after]) > 5.0             # while the controller, not told, commands it
    assert meta["status"] == "completed"
    assert meta["metrics"]["max_abs_beta_deg"] < 1.0
    assert abs(meta["metrics"]["heading_error_deg"]) < 5.0
