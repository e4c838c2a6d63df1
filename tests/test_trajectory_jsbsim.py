"""The optimiser's point-mass model against the JSBSim plant it plans for (same XML)."""

import math

import casadi as ca
import jsbsim
import numpy as np
import pytest

from aircraft import jsbsim_root
from aircraft.model import load_airframe
from trajectory.herbst_model import IX, STATES, PointMassModel

from aircraft.units import FT_M as FT, LBF_N as LBF


@pytest.fixture(scope="module")
def model():
    return PointMassModel.from_airframe(load_airframe())


def _jsbsim_at(alpha_deg, v_mps, h_m, stab_rad=0.0):
    """f18harv after run_ic at alpha (wings level, theta = alpha) with both stabilators at stab_rad."""
    fdm = jsbsim.FGFDMExec(str(jsbsim_root()))
    fdm.set_debug_level(0)
    assert fdm.load_model("f18harv")
    fdm["fcs/stab-left-cmd-rad"] = stab_rad
    fdm["fcs/stab-right-cmd-rad"] = stab_rad
    a = math.radians(alpha_deg)
    fdm["ic/u-fps"] = v_mps / FT * math.cos(a)
    fdm["ic/w-fps"] = v_mps / FT * math.sin(a)
    fdm["ic/theta-rad"] = a
    fdm["ic/h-sl-ft"] = h_m / FT
    assert fdm.run_ic()
    return fdm


@pytest.mark.parametrize("alpha_deg", (10.0, 30.0, 50.0, 70.0))   # table breakpoints
def test_lift_drag_and_static_pitch_moment_equal_jsbsims(model, alpha_deg):
    # at a breakpoint the spline equals the table JSBSim interpolates; the remaining difference is
    # the atmosphere fit (< 0.06 % in density) -> 0.1 % tolerance on forces and moments
    v, h = 60.0, 1000.0
    fdm = _jsbsim_at(alpha_deg, v, h)
    x = np.zeros(len(STATES))
    x[IX["v_mps"]], x[IX["h_m"]], x[IX["alpha_rad"]] = v, h, math.radians(alpha_deg)
    xs = ca.MX.sym("x", len(STATES))
    f = model.forces(xs)
    fn = ca.Function("f", [xs], [f["lift"], f["drag"], f["qbar"], f["thrust"],
                                 model.pitch_moment_nm(xs, 0.0)])
    lift, drag, qbar, thrust, moment = (float(v_) for v_ in fn(x))
    assert qbar == pytest.approx(fdm["aero/qbar-psf"] * LBF / FT**2, rel=1e-3)
    assert lift == pytest.approx(fdm["forces/fwz-aero-lbs"] * LBF, rel=1e-3)
    assert drag == pytest.approx(fdm["forces/fwx-aero-lbs"] * LBF, rel=1e-3)
    # model moment = aero about the CG + thrust of both nozzles (neutral vectors: r_z * T)
    nozzle_z = model.nozzles_from_cg_m[0][2]
    aero_moment = moment - nozzle_z * thrust
    assert aero_moment == pytest.approx(fdm["moments/m-aero-lbsft"] * LBF * FT, rel=1e-3, abs=1.0)


def test_trim_stabilator_balances_jsbsims_aero_moment(model):
    # the stabilator the trim check finds (thrust off in JSBSim and in the model's balance)
    # zeroes JSBSim's aerodynamic pitching moment, up to the stabilator's lift and drag that the
    # point-mass model leaves out (their r x F is under 2 % of the stabilator moment)
    alpha_deg, v, h = 30.0, 60.0, 1000.0
    x = np.zeros(len(STATES))
    x[IX["v_mps"]], x[IX["h_m"]], x[IX["alpha_rad"]] = v, h, math.radians(alpha_deg)
    xs, stab = ca.MX.sym("x", len(STATES)), ca.MX.sym("s")
    f = model.forces(xs)
    aero = model.pitch_moment_nm(xs, stab) - model.nozzles_from_cg_m[0][2] * f["thrust"]
    m_at = ca.Function("m", [xs, stab], [aero])
    m0, m1 = float(m_at(x, 0.0)), float(m_at(x, math.radians(1.0)))
    stab_rad = -m0 / (m1 - m0) * math.radians(1.0)
    clean = _jsbsim_at(alpha_deg, v, h)
    fdm = _jsbsim_at(alpha_deg, v, h, stab_rad)
    assert fdm["fcs/stab-left-pos-rad"] == pytest.approx(stab_rad, abs=1e-6)
    assert abs(fdm["moments/m-aero-lbsft"]) < 0.02 * abs(clean["moments/m-aero-lbsft"])


@pytest.mark.parametrize("alpha_deg", (10.0, 30.0))   # breakpoints, trim within the stab limits
def test_trim_force_model_matches_jsbsim_at_its_trim_stabilator(alpha_deg):
    # with the stabilator trim forces the model's lift and drag are JSBSim's at the model's trim
    # stabilator, and that stabilator balances JSBSim's aerodynamic moment against the model's
    # nozzle thrust moment (JSBSim's engines are off at run_ic): the stabilator's r x F is inside
    # the balance now, so the residual is the atmosphere fit's (0.1 %), not the 2 % above
    model = PointMassModel.from_airframe(load_airframe(), stabilator_trim_forces=True)
    v, h = 60.0, 1000.0
    x = np.zeros(len(STATES))
    x[IX["v_mps"]], x[IX["h_m"]], x[IX["alpha_rad"]] = v, h, math.radians(alpha_deg)
    xs = ca.MX.sym("x", len(STATES))
    f = model.forces(xs)
    fn = ca.Function("f", [xs], [f["lift"], f["drag"], f["thrust"], model.trim_stab_rad(xs)])
    lift, drag, thrust, stab_rad = (float(v_) for v_ in fn(x))
    assert math.radians(-24.0) < stab_rad < 0.0
    fdm = _jsbsim_at(alpha_deg, v, h, stab_rad)
    assert fdm["fcs/stab-left-pos-rad"] == pytest.approx(stab_rad, abs=1e-6)
    assert lift == pytest.approx(fdm["forces/fwz-aero-lbs"] * LBF, rel=1e-3)
    assert drag == pytest.approx(fdm["forces/fwx-aero-lbs"] * LBF, rel=1e-3)
    aero_moment = fdm["moments/m-aero-lbsft"] * LBF * FT
    nozzle_moment = model.nozzles_from_cg_m[0][2] * thrust
    assert abs(aero_moment + nozzle_moment) < 1e-3 * abs(aero_moment)
