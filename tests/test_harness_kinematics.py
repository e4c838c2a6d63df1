"""Wind-axis angles μ, γ, χ: against the closed-form expressions and against JSBSim's own γ and χ."""

import math

import numpy as np
import pytest

import aircraft
from harness import kinematics as kin
from controllers.types import EffectorCommands
from aircraft.model import load_plant
from harness.adapter import FT_M, LBF_N, InitialCondition, JSBSimAdapter

HARV = load_plant().effectors

RNG = np.random.default_rng(7)
# α up to 80°, |β| to 30°, any bank and heading, |θ| below 80° (away from the Euler singularity).
CASES = [tuple(x) for x in np.column_stack([
    RNG.uniform(-np.pi, np.pi, 40), RNG.uniform(-1.4, 1.4, 40), RNG.uniform(-np.pi, np.pi, 40),
    RNG.uniform(-0.2, 1.4, 40), RNG.uniform(-0.5, 0.5, 40)])]


def closed_form(phi, theta, psi, alpha, beta):
    """Stevens & Lewis: sin γ, and sin μ cos γ, cos μ cos γ from the Euler angles, α and β."""
    sa, ca, sb, cb = math.sin(alpha), math.cos(alpha), math.sin(beta), math.cos(beta)
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    sin_gamma = ca * cb * st - sb * sf * ct - sa * cb * cf * ct
    sin_mu_cg = st * ca * sb + sf * ct * cb - sa * sb * cf * ct
    cos_mu_cg = st * sa + ca * cf * ct
    return math.atan2(sin_mu_cg, cos_mu_cg), math.asin(sin_gamma)


@pytest.mark.parametrize("phi,theta,psi,alpha,beta", CASES[:20])
def test_mu_and_gamma_equal_the_closed_form(phi, theta, psi, alpha, beta):
    mu, gamma, _ = kin.wind_angles(phi, theta, psi, alpha, beta)
    mu_cf, gamma_cf = closed_form(phi, theta, psi, alpha, beta)
    assert gamma == pytest.approx(gamma_cf, abs=1e-12)
    assert math.remainder(mu - mu_cf, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("phi,theta,psi,alpha,beta", CASES)
def test_wind_angles_are_the_euler_angles_of_the_full_product(phi, theta, psi, alpha, beta):
    full = kin.euler_321(kin.matmul3(kin.wind_from_body(alpha, beta), kin.body_from_local(phi, theta, psi)))
    assert kin.wind_angles(phi, theta, psi, alpha, beta) == pytest.approx(full, abs=1e-12)


@pytest.mark.parametrize("phi,theta,psi,alpha,beta", CASES)
def test_euler_from_wind_inverts_wind_angles(phi, theta, psi, alpha, beta):
    mu, gamma, chi = kin.wind_angles(phi, theta, psi, alpha, beta)
    back = kin.euler_from_wind(mu, gamma, chi, alpha, beta)
    assert [math.remainder(a - b, 2 * math.pi) for a, b in zip(back, (phi, theta, psi))] == \
        pytest.approx([0, 0, 0], abs=1e-9)


def test_velocity_in_the_wind_frame_is_along_x():
    u, v, w = kin.body_velocity(100.0, 0.7, -0.3)
    c_wb = np.array(kin.wind_from_body(0.7, -0.3))
    assert c_wb @ np.array([u, v, w]) == pytest.approx([100.0, 0.0, 0.0], abs=1e-12)


def test_flight_path_and_heading_match_jsbsim_in_a_tumbling_flight():
    """JSBSim computes γ and χ from the NED velocity; with no wind they are the wind-axis angles."""
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, HARV)
    adapter.set_initial(InitialCondition(v_mps=150.0, h_m=6000.0, alpha_rad=0.6, beta_rad=0.15,
                                         mu_rad=0.8, gamma_rad=0.3, chi_rad=-2.0, p_rps=0.8, q_rps=0.3,
                                         r_rps=-0.2))
    worst_gamma = worst_chi = 0.0
    for _ in range(60):
        adapter.step(4)
        s = adapter.read().state
        worst_gamma = max(worst_gamma, abs(s.gamma_rad - adapter.fdm["flight-path/gamma-rad"]))
        worst_chi = max(worst_chi, abs(math.remainder(s.chi_rad - adapter.fdm["flight-path/psi-gt-rad"],
                                                      2 * math.pi)))
        v_ned = [adapter.fdm[f"velocities/v-{d}-fps"] * FT_M for d in ("north", "east", "down")]
        assert math.hypot(*v_ned) == pytest.approx(s.v_mps, rel=1e-9)
    # JSBSim's flight-path angles come from the same velocity; agreement to rounding, not to a model.
    assert worst_gamma < 1e-9 and worst_chi < 1e-9


def test_load_factor_is_eq5_with_jsbsim_lift_drag_and_thrust():
    """n_z = (L cos α + D sin α − T_z)/(m g) (eq. 5), L and D from JSBSim's wind-axis forces, at β = 0."""
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", 120.0, HARV)
    adapter.set_initial(InitialCondition(v_mps=180.0, h_m=5000.0, alpha_rad=0.25, q_rps=0.1))
    tv_pitch = tuple(0.2 if c.name == "tv_pitch" else 0.0 for c in HARV.channels)
    adapter.write(EffectorCommands(tv_pitch, throttle=1.0))   # a thrust component along z
    adapter.step(60)
    f, smp = adapter.fdm, adapter.read()
    assert abs(smp.state.beta_rad) < 1e-6 and f["forces/fbz-prop-lbs"] > 100.0
    # JSBSim keeps the wind-axis aero forces as (D, Y, L), drag and lift positive.
    lift, drag, alpha = f["forces/fwz-aero-lbs"], f["forces/fwx-aero-lbs"], f["aero/alpha-rad"]
    eq5 = (lift * math.cos(alpha) + drag * math.sin(alpha) - f["forces/fbz-prop-lbs"]) * LBF_N \
        / (smp.state.mass_kg * kin.G0_MPS2)
    assert smp.nz_g > 2.0
    assert smp.nz_g == pytest.approx(eq5, rel=1e-6)
