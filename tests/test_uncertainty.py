"""``[uncertainty]``: on-board model errors and measurement noise drawn from the seed, in real
flights (same seed, same bytes; another seed, another flight; zero spread, the plain flight)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from aircraft.aerobuild import COEFFICIENTS
from aircraft.errors import InputError
from aircraft.model import load_airframe
from controllers.ndi import NDIController, NDIParams
from harness.cli import main
from harness.run import run_scenario
from harness.scenario import load_scenario
from harness.uncertainty import NoisyMeasurements, Uncertainty, _streams, draw_model_factors
from test_controllers_support import DT_S, make_state

REPO = Path(__file__).resolve().parent.parent
CASE = REPO / "runs" / "herbst" / "scenarios" / "paper-roll-vectoring.toml"
SHORT = {"simulation.duration_s": 2.0, "controller.k_p": 10.0, "controller.k_q": 10.0, "controller.k_r": 10.0,
         "controller.k_alpha": 3.0, "controller.k_beta": 3.0, "controller.k_mu": 3.0}
SPREAD = {"uncertainty.control_sd": 0.2, "uncertainty.stability_sd": 0.1, "uncertainty.alpha_noise_sd_deg": 0.2,
          "uncertainty.rate_noise_sd_dps": 0.5}


def test_groups_cover_every_coefficient_once_and_a_coefficient_key_overrides_its_group():
    u = Uncertainty.from_mapping({"control_sd": 0.2, "damping_sd": 0.05, "stability_sd": 0.1, "Cl_da_sd": 0.3,
                                  "Cm_sd": 0.0}, "s.toml")
    assert u.model_sd["Cm_dsl"] == 0.2 and u.model_sd["Cn_dr"] == 0.2 and u.model_sd["Cl_da"] == 0.3
    assert u.model_sd["Cl_p"] == 0.05 and u.model_sd["CY_beta"] == 0.1 and u.model_sd["CD0"] == 0.1
    assert "Cm" not in u.model_sd                                   # zero: left exact
    assert set(u.model_sd) == set(COEFFICIENTS) - {"Cm"}
    assert not u.noisy and u.active


@pytest.mark.parametrize("mapping, expected", [
    ({"Cm_sdd": 0.1}, "[uncertainty] Cm_sdd: unknown key (did you mean 'Cm_sd'?)"),
    ({"control_sd": -0.1}, "[uncertainty] control_sd: expected a standard deviation in [0, 1], got -0.1"),
    ({"alpha_noise_sd_deg": True}, "[uncertainty] alpha_noise_sd_deg: expected a standard deviation in [0, 10], got True"),
    ({"rate_noise_sd_dps": "0.5"}, "[uncertainty] rate_noise_sd_dps: expected a standard deviation in [0, 100], got '0.5'"),
])
def test_bad_uncertainty_keys_are_one_line_errors(mapping, expected):
    with pytest.raises(InputError) as err:
        Uncertainty.from_mapping(mapping, "s.toml")
    assert str(err.value).startswith("s.toml: ") and expected in str(err.value) and "\n" not in str(err.value)


def test_an_open_loop_scenario_with_uncertainty_is_refused_and_nothing_written(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text('[initial]\ntrim = true\nmach = 0.5\n[uncertainty]\ncontrol_sd = 0.1\n')
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "[uncertainty] control_sd: the open-loop controller has no on-board model" in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_factors_are_the_seeds_and_have_the_asked_spread():
    u = Uncertainty.from_mapping({"control_sd": 0.2, "Cm_sd": 0.1}, "s.toml")
    assert draw_model_factors(u, 7) == draw_model_factors(u, 7)
    assert draw_model_factors(u, 7) != draw_model_factors(u, 8)
    draws = np.array([[f[name] for name in ("Cm", "Cl_da")] for f in (draw_model_factors(u, s) for s in range(4000))])
    np.testing.assert_allclose(draws.mean(axis=0), [1.0, 1.0], atol=0.01)
    np.testing.assert_allclose(draws.std(axis=0), [0.1, 0.2], rtol=0.05)
    # another key does not move the draws of the others
    wider = Uncertainty.from_mapping({"control_sd": 0.2, "Cm_sd": 0.1, "damping_sd": 0.3}, "s.toml")
    assert draw_model_factors(wider, 7)["Cl_da"] == draw_model_factors(u, 7)["Cl_da"]


@pytest.mark.parametrize("aero_file", [None, "harv_polynomial.xml"])
def test_scaled_aero_multiplies_only_the_named_coefficients(aero_file):
    from aircraft.model import read_aero
    harv = load_airframe()
    aero = harv.aero if aero_file is None else read_aero(REPO / "aircraft" / "f18harv" / "aero" / aero_file)
    scaled = aero.scaled({"Cm_dsl": 1.25, "Cl_da": 0.5})
    alpha = np.array([-10.0, 12.5, 47.0, 69.0])
    before, after = aero.coefficients(alpha), scaled.coefficients(alpha)
    ratio = np.ones(len(aero.names))
    ratio[aero.index["Cm_dsl"]], ratio[aero.index["Cl_da"]] = 1.25, 0.5
    np.testing.assert_allclose(after, before * ratio, rtol=1e-12, atol=0.0)      # polynomial: summed in another order
    assert scaled.coefficients(30.0)[aero.index["Cl_da"]] == pytest.approx(0.5 * aero.coefficients(30.0)[aero.index["Cl_da"]])


def test_the_controllers_model_carries_the_factors_and_the_plant_does_not():
    harv = load_airframe()
    controller = NDIController(NDIParams(), harv, DT_S, aero_scale={"Cn_dr": 0.8})
    i = harv.aero.index["Cn_dr"]
    assert controller.model.aero.coefficients(25.0)[i] == pytest.approx(0.8 * harv.aero.coefficients(25.0)[i])
    assert harv.aero.coefficients(25.0)[i] != controller.model.aero.coefficients(25.0)[i]


def _fly(tmp_path: Path, name: str, **overrides) -> tuple[bytes, dict]:
    meta = run_scenario(load_scenario(CASE, {**SHORT, **overrides}), tmp_path / name)
    assert meta["status"] == "completed", meta["reason"]
    return (tmp_path / name / "log.csv").read_bytes(), meta


def test_same_seed_same_bytes_another_seed_another_flight_zero_spread_the_plain_flight(tmp_path):
    plain, _ = _fly(tmp_path, "plain")
    zero, _ = _fly(tmp_path, "zero", **{k: 0.0 for k in SPREAD}, **{"simulation.seed": 3})
    first, meta = _fly(tmp_path, "first", **SPREAD, **{"simulation.seed": 3})
    again, _ = _fly(tmp_path, "again", **SPREAD, **{"simulation.seed": 3})
    other, other_meta = _fly(tmp_path, "other", **SPREAD, **{"simulation.seed": 4})
    assert zero == plain
    assert first == again and first != other and first != plain
    factors = meta["uncertainty"]["model_factors"]
    assert set(factors) == {n for n in COEFFICIENTS if n.partition("_")[2] in ("", "beta", "dsl", "dsr", "da", "dr")}
    assert factors != other_meta["uncertainty"]["model_factors"]
    assert meta["uncertainty"]["noise_sd"]["alpha_noise_sd_deg"] == 0.2
    assert json.loads((tmp_path / "first" / "meta.json").read_text())["seed"] == 3


def test_noise_reaches_the_controller_not_the_log(tmp_path):
    """The log's alpha is the plant's: with noise only, the flight differs (the controller saw
    noise) but the logged alpha moves smoothly (no sample-to-sample noise of 0.2 deg in it)."""
    plain, _ = _fly(tmp_path, "plain")
    noisy, _ = _fly(tmp_path, "noisy", **{"uncertainty.alpha_noise_sd_deg": 0.5, "simulation.seed": 1})
    assert noisy != plain
    from harness import runlog
    columns, table = runlog.read_log(tmp_path / "noisy")
    alpha = table[:, columns.index("alpha_deg")]
    assert np.abs(np.diff(alpha, 2)).max() < 0.05          # a 0.5 deg white noise would show here


def test_the_shipped_monte_carlo_spec_expands_to_one_run_per_seed():
    from harness.batch import expand_spec
    runs = expand_spec(REPO / "runs" / "herbst" / "montecarlo.toml")
    assert [r["overrides"]["simulation.seed"] for r in runs] == list(range(1, 9))
    assert all(r["overrides"]["uncertainty.control_sd"] == 0.2 for r in runs)


def test_a_bad_uncertainty_key_from_set_or_a_batch_names_where_it_came_from(tmp_path, capsys):
    assert main(["run", str(CASE), "--out", str(tmp_path / "out"), "--set", "uncertainty.control_sdd=0.2"]) == 2
    assert "paper-roll-vectoring.toml: --set [uncertainty] control_sdd: unknown key (did you mean 'control_sd'?)" \
        in capsys.readouterr().err
    spec = tmp_path / "spec.toml"
    spec.write_text(f'scenarios = ["{CASE}"]\n[[overrides]]\nuncertainty.control_sd = 2.0\n')
    assert main(["batch", str(spec), "--out", str(tmp_path / "batch")]) == 2
    err = capsys.readouterr().err
    assert "spec.toml run 0001-paper-roll-vectoring [uncertainty] control_sd: expected a standard deviation" in err
    assert not (tmp_path / "out").exists() and not (tmp_path / "batch").exists()


class _Seen:
    """A controller that keeps the states it is given."""

    def __init__(self):
        self.states = []

    def reset(self, initial_state):
        pass

    def step(self, t_s, state, reference):
        self.states.append(state)


def test_each_measured_channel_gets_its_own_draw_and_the_rest_of_the_state_is_the_truth():
    """alpha, beta, mu, p, q, r each moved by sd x its own standard normal + its bias, in that
    order, from the seed's noise stream; every other field as the plant's."""
    sd = {"alpha_noise_sd_deg": 0.2, "beta_noise_sd_deg": 0.3, "mu_noise_sd_deg": 0.5, "rate_noise_sd_dps": 0.7,
          "alpha_bias_sd_deg": 0.1, "rate_bias_sd_dps": 0.4}
    seen = _Seen()
    noisy = NoisyMeasurements(seen, Uncertainty({}, **sd), seed=7)
    truth = make_state()
    noisy.reset(truth)
    for _ in range(3):
        noisy.step(truth.t_s, truth, {})
    streams = _streams(7)
    scale = np.radians([0.2, 0.3, 0.5, 0.7, 0.7, 0.7])
    bias = np.radians([0.1, 0.0, 0.0, 0.4, 0.4, 0.4]) * streams[3].standard_normal(6)
    fields = ("alpha_rad", "beta_rad", "mu_rad", "p_rps", "q_rps", "r_rps")
    for state in seen.states:
        expected = scale * streams[1].standard_normal(6) + bias
        assert [getattr(state, f) - getattr(truth, f) for f in fields] == pytest.approx(expected.tolist(), abs=1e-15)
        assert type(state) is type(truth)
        assert {f: getattr(state, f) for f in state._fields if f not in fields} == \
            {f: getattr(truth, f) for f in truth._fields if f not in fields}
