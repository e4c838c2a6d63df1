"""End-state errors against the reference (``harness.metrics.end_state_errors``), on hand-made
logs whose answers are known."""

import numpy as np
import pytest

from harness.metrics import end_state_errors

T = np.linspace(0.0, 10.0, 101)
# the reference reverses the heading, its chi column wrapped to (-180, 180] as tables store it
REFERENCE = {"time_s": T, "chi_deg": (-18.0 * T + 180.0) % 360.0 - 180.0, "gamma_deg": 10.0 - T, "v_mps": 100.0 - 4.0 * T}


def _log(chi_end_deg, gamma_end_deg=0.0, v_end_mps=60.0, t_end=10.0):
    t = T[T <= t_end]
    chi = np.linspace(0.0, chi_end_deg, len(t))
    return {"time_s": t, "chi_deg": (chi + 180.0) % 360.0 - 180.0, "gamma_deg": np.linspace(10.0, gamma_end_deg, len(t)),
            "v_mps": np.linspace(100.0, v_end_mps, len(t))}


@pytest.mark.parametrize("chi_end, expected", [(-175.0, 5.0), (-185.0, -5.0), (-180.0, 0.0), (-130.0, 50.0)])
def test_the_heading_error_is_the_turn_flown_minus_the_reference_s_across_plus_minus_180(chi_end, expected):
    assert end_state_errors(_log(chi_end), REFERENCE)["heading_error_deg"] == pytest.approx(expected, abs=1e-9)


def test_final_gamma_and_speed_errors_are_against_the_reference_at_the_log_s_last_time():
    errors = end_state_errors(_log(-180.0, gamma_end_deg=2.0, v_end_mps=57.0), REFERENCE)
    assert errors["final_gamma_error_deg"] == pytest.approx(2.0 - 0.0, abs=1e-9)   # the reference ends at gamma 0
    assert errors["final_v_error_mps"] == pytest.approx(57.0 - 60.0, abs=1e-9)
    early = end_state_errors(_log(-90.0, gamma_end_deg=5.0, v_end_mps=80.0, t_end=5.0), REFERENCE)
    assert early["heading_error_deg"] == pytest.approx(0.0, abs=1e-9)             # on track at 5 s
    assert early["final_gamma_error_deg"] == pytest.approx(0.0, abs=1e-9)
    assert early["final_v_error_mps"] == pytest.approx(0.0, abs=1e-9)
