"""The harness is not HARV-bound: the stock F-16 of the jsbsim package flies from a scenario in
``runs/`` with nothing but its XML and an effector table (``runs/f16/effectors.toml``)."""

import json
import math
from pathlib import Path

import numpy as np

from harness.cli import main
from harness.runlog import read_log

REPO = Path(__file__).resolve().parent.parent


def test_harv_run_flies_the_jsbsim_f16_open_loop_from_its_effector_table(tmp_path):
    out = tmp_path / "f16"
    assert main(["run", str(REPO / "runs" / "f16-open-loop.toml"), "--out", str(out)]) == 0
    meta = json.loads((out / "meta.json").read_text())
    assert meta["status"] == "completed"
    assert meta["aircraft"]["engines"] == 1                  # from the F-16's XML, not assumed
    assert meta["aircraft"]["limit_set"] is None             # it has none; the HARV's are not forced on it
    columns, table = read_log(out)
    col = {c: table[:, i] for i, c in enumerate(columns)}
    assert {"elevator_deg", "aileron_deg", "rudder_deg"} <= set(columns)
    assert not {"stab_left_deg", "tv_pitch_deg", "alpha_ref_deg"} & set(columns)
    t = col["time_s"]
    before = t < 1.0
    # trimmed: level and steady until the doublet starts at 1 s (q within 0.01 deg/s, h within 0.1 m)
    assert np.max(np.abs(col["q_dps"][before])) < 0.01
    assert np.ptp(col["h_m"][before]) < 0.1
    # the doublet's normalised elevator command moves the surface (the F-16's own FCS then feeds
    # pitch rate back into it) and pitches the aircraft both ways
    hold = col["elevator_deg"][0]
    assert np.min(col["elevator_deg"][(t > 1.0) & (t < 2.0)]) < hold - 1.0
    assert np.max(col["elevator_deg"][(t > 2.0) & (t < 3.0)]) > hold + 1.0
    assert np.max(col["q_dps"]) > 0.5 and np.min(col["q_dps"]) < -0.5
    # and back at the trim command afterwards: the surface returns within 0.05 deg
    assert math.isclose(col["elevator_deg"][-1], hold, abs_tol=0.05)
