"""``[plant]``: the plant JSBSim flies scattered from the seed (a copy of the aircraft, the shipped
XML untouched), and the sensor bias and delay of ``[uncertainty]``."""

import hashlib
import json
import math
from pathlib import Path

import jsbsim
import numpy as np
import pytest

from aircraft.effectors import read_effectors
from harness.cli import main
from harness.plant import PlantScatter, actuator_properties, draw_plant, scattered_root
from harness.runlog import read_log
from harness.uncertainty import NoisyMeasurements, Uncertainty

REPO = Path(__file__).resolve().parent.parent
AIRCRAFT = REPO / "aircraft" / "f18harv"
SCATTER = {"control_sd": 0.2, "stability_sd": 0.1, "damping_sd": 0.1, "mass_sd": 0.05, "inertia_sd": 0.1,
           "cg_x_sd_m": 0.05, "thrust_sd": 0.05, "bandwidth_sd": 0.2, "rate_sd": 0.1}


def _load(root: Path) -> jsbsim.FGFDMExec:
    fdm = jsbsim.FGFDMExec(str(root), None)
    fdm.set_debug_level(0)
    assert fdm.load_model("f18harv")
    fdm["ic/vt-fps"], fdm["ic/h-sl-ft"], fdm["ic/alpha-deg"] = 500.0, 10000.0, 20.0
    fdm.run_ic()
    return fdm


def test_the_scattered_copy_flies_the_drawn_factors_and_the_shipped_xml_is_untouched(tmp_path):
    """JSBSim loaded from the copy: each coefficient is its factor times the shipped one (same
    state), the empty weight and inertias their factors, the CG moved by the drawn metres."""
    shipped = {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in AIRCRAFT.rglob("*.xml")}
    draw = draw_plant(PlantScatter.from_mapping(SCATTER, "test"), seed=5)
    root = scattered_root(draw, "f18harv", REPO, None, tmp_path)
    assert {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in AIRCRAFT.rglob("*.xml")} == shipped
    plain, scattered = _load(REPO), _load(root)
    for name in ("Cm", "Cl_da", "Cn_beta", "CL_dsl"):
        assert scattered[f"aero/harv/{name}"] == pytest.approx(draw["aero"][name] * plain[f"aero/harv/{name}"],
                                                               rel=1e-12)
    for key, prop in (("ixx", "inertia/ixx-slugs_ft2"), ("iyy", "inertia/iyy-slugs_ft2")):
        # rel 1e-5: the fuel, a point mass left at the shipped CG, adds m d^2 about the moved one
        # (186 slug x (0.04 ft)^2, 0.3 slug ft^2 of 1.7e5)
        assert scattered[prop] == pytest.approx(draw[key] * plain[prop], rel=1e-5)
    fuel_lbs = plain["propulsion/total-fuel-lbs"]
    assert scattered["inertia/weight-lbs"] - fuel_lbs == pytest.approx(
        draw["mass"] * (plain["inertia/weight-lbs"] - fuel_lbs), rel=1e-9)
    moved_in = (scattered["inertia/cg-x-in"] - plain["inertia/cg-x-in"])
    assert moved_in != 0.0 and abs(moved_in) < abs(draw["cg_x_m"]) / 0.0254      # the fuel at the old CG damps it


def test_actuator_scatter_reaches_jsbsim_not_the_controller(tmp_path):
    draw = {"bandwidth": 0.5, "rate": 2.0}
    props = actuator_properties(draw, AIRCRAFT, read_effectors(AIRCRAFT / "effectors.toml"),
                                {"fcs/limits/stab-rate-dps": 30.0})
    assert props["fcs/actuators/surface-bandwidth-rps"] == pytest.approx(20.0)     # 40 declared
    assert props["fcs/actuators/nozzle-bandwidth-rps"] == pytest.approx(15.0)      # 30 declared
    assert props["fcs/limits/stab-rate-dps"] == pytest.approx(60.0)                # the scenario's 30
    assert props["fcs/limits/rudder-rate-dps"] == pytest.approx(164.0)             # 82 declared


def _min_time(tmp_path, extra: str, name: str, seed: int = 3) -> tuple[dict, dict]:
    text = (REPO / "runs" / "herbst" / "scenarios" / "min-time.toml").read_text().replace(
        "../../optimise/", str(REPO / "runs" / "optimise") + "/")
    scenario = tmp_path / f"{name}.toml"
    scenario.write_text(text + "\n" + extra)
    out = tmp_path / name
    assert main(["run", str(scenario), "--out", str(out), "--set", "simulation.duration_s=2.0",
                 "--set", f"simulation.seed={seed}"]) == 0
    columns, table = read_log(out)
    return json.loads((out / "meta.json").read_text()), {c: table[:, i] for i, c in enumerate(columns)}


def test_a_scattered_run_records_its_draws_and_reruns_byte_identically(tmp_path):
    section = "[plant]\n" + "".join(f"{k} = {v}\n" for k, v in SCATTER.items())
    meta, col = _min_time(tmp_path, section, "a")
    _, again = _min_time(tmp_path, section, "b")
    _, plain = _min_time(tmp_path, "", "plain")
    assert (tmp_path / "a" / "log.csv").read_bytes() == (tmp_path / "b" / "log.csv").read_bytes()
    drawn = meta["plant"]["drawn"]
    assert set(drawn) >= {"aero", "mass", "ixx", "cg_x_m", "thrust", "bandwidth", "rate"}
    assert col["mass_kg"][0] != plain["mass_kg"][0]
    assert meta["plant"]["actuator_properties"]["fcs/limits/stab-rate-dps"] == pytest.approx(40.0 * drawn["rate"])


def test_bad_plant_key_is_one_line(tmp_path, capsys):
    scenario = tmp_path / "bad.toml"
    scenario.write_text((REPO / "runs" / "demo-level.toml").read_text() + "\n[plant]\nmass_sd = 2.0\n")
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "[plant] mass_sd" in err and str(scenario) in err


class _Recorder:
    """A controller that records what it is shown."""

    def reset(self, state):
        self.seen = []

    def step(self, t_s, state, reference):
        self.seen.append(state)
        return None


def test_sensor_delay_and_bias_shift_what_the_controller_sees():
    from controllers.types import FlightState
    states = [FlightState(*([float(i)] * len(FlightState._fields))) for i in range(6)]
    inner = _Recorder()
    sensed = NoisyMeasurements(inner, Uncertainty({}, alpha_bias_sd_deg=1.0, delay_steps=2), seed=4)
    sensed.reset(states[0])
    for s in states[1:]:
        sensed.step(s.t_s, s, {})
    assert [s.t_s for s in inner.seen] == [0.0, 0.0, 1.0, 2.0, 3.0]          # two steps late
    bias = sensed.bias_rad[0]
    assert bias != 0.0 and abs(bias) < math.radians(5.0)                     # one 1-deg sd draw
    assert np.allclose([s.alpha_rad - s.t_s for s in inner.seen], bias)      # the same every step
    assert [s.beta_rad for s in inner.seen] == [s.t_s for s in inner.seen]   # no bias where none is asked
