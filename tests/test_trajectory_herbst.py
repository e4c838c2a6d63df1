"""Herbst collocation problems on the real aircraft XML: constraints, re-simulation, stages."""

import numpy as np
import pytest

from aircraft.errors import InputError
from aircraft.model import load_airframe
from trajectory import herbst_problems as hp
from trajectory.herbst_model import IX, PointMassModel
from trajectory.herbst_solve import solve_collocation

DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def airframe():
    return load_airframe()


@pytest.fixture(scope="module")
def model(airframe):
    return PointMassModel.from_airframe(airframe)


@pytest.fixture(scope="module", params=["paper", "min-time"])
def solved(request, airframe):
    """Each problem solved once, on a coarse mesh (16 intervals per stage, 24 for min-time)."""
    cfg = hp.HerbstConfig.for_problem(request.param,
                                      n_intervals=16 if request.param == "paper" else 24)
    table, meta, sol = solve_collocation(cfg, airframe)
    return cfg, table, meta, sol


def test_solution_converges(solved):
    _, _, meta, sol = solved
    assert sol.success, sol.status
    assert meta["solver"]["nlp_max_constraint_violation"] < 1e-6


def test_solution_satisfies_eq3_to_5_and_rate_bounds(solved):
    # on the dense 0.05 s table, not only at the collocation points; 1e-6 is the solver's tolerance
    _, _, meta, _ = solved
    report = meta["constraint_violations"]
    for key in ("eq3_tv_pitch_rad", "eq3_tv_yaw_rad", "eq4_tv_pitch_rate_rps",
                "eq4_tv_yaw_rate_rps", "alpha_rate_rps", "mu_rate_rps", "alpha_rad"):
        assert report[key] <= 1e-6, key
    # n_z between collocation points follows the cubic state interpolation: 0.01 g margin
    assert report["eq5_nz_g"] <= 1e-2


def test_min_time_reference_is_pitch_trimmable(solved):
    cfg, _, meta, _ = solved
    trim = meta["constraint_violations"]["pitch_trim"]
    if cfg.problem == "min-time":
        assert trim["constrained"]
        # dense samples between the constrained collocation points: 0.5 % of m g c-bar
        assert trim["worst_margin"] >= -5e-3
    else:
        # the paper's formulation (vector angles chosen for force alone) is not trimmable
        assert not trim["constrained"]
        assert trim["untrimmable_fraction"] > 0.5


def test_formulation_defaults_are_recorded(solved):
    # paper: the paper's formulation; min-time: the flyable one (module docstring of herbst_problems)
    cfg, _, meta, _ = solved
    recorded = meta["config"]
    flyable = cfg.problem == "min-time"
    assert recorded["vector_force"] is (not flyable)
    assert recorded["stabilator_trim_forces"] is flyable
    assert meta["constraint_violations"]["pitch_trim"]["stabilator_trim_forces"] is flyable


def test_thrust_turns_only_with_vector_force(solved, airframe):
    # vector_force false: both vector angles stay 0 and the thrust of the model the solution was
    # found with lies along body x at every collocation point; true: the paper's solution uses them
    cfg, table, meta, sol = solved
    vectors = table[["tv_pitch_deg", "tv_yaw_deg"]].abs().to_numpy().max()
    if cfg.vector_force:
        assert vectors > 5.0
        assert meta["constraint_violations"]["vector_held_at_zero_rad"] is None
        return
    assert vectors < 1e-9
    assert meta["constraint_violations"]["vector_held_at_zero_rad"] < 1e-9
    import casadi as ca
    model = cfg.model(airframe)
    xs = ca.MX.sym("x", 10)
    f = model.forces(xs)
    fn = ca.Function("t", [xs], [ca.vertcat(f["thrust"], f["t_x"], f["t_y"], f["t_z"])])
    x = np.vstack([p.x for p in sol.phases])
    thrust, t_x, t_y, t_z = np.asarray(fn.map(x.shape[0])(x.T))
    assert np.all(thrust > 1e5)                                      # both engines, N
    assert np.allclose(t_x, thrust, rtol=1e-12)
    assert np.max(np.abs(t_y) + np.abs(t_z)) < 1e-9 * thrust.max()


@pytest.mark.parametrize("alpha_deg", (10.0, 30.0, 42.0))       # aero table breakpoints
def test_trim_force_term_is_qs_times_stabilator_tables_times_trim_deflection(airframe, model,
                                                                            alpha_deg):
    # the lift and drag the trim-force model adds are q S (CL_dsl + CL_dsr) de and
    # q S (CD_dsl + CD_dsr) de, coefficients read from the tables here, de the stabilator that
    # zeroes the model's pitching moment (at a state with every angle and both vectors non-zero)
    import casadi as ca
    trimmed = PointMassModel.from_airframe(airframe, stabilator_trim_forces=True)
    x = np.array([80.0, 0.2, -0.7, 0, 0, 500.0, np.radians(alpha_deg), -0.5, -0.1, 0.05])
    xs = ca.MX.sym("x", 10)
    def out(m):
        return ca.Function("f", [xs], [ca.vertcat(
            m.forces(xs)["lift"], m.forces(xs)["drag"], m.forces(xs)["qbar"], m.trim_stab_rad(xs))])(x)
    lift_on, drag_on, qbar, stab_rad = np.asarray(out(trimmed)).ravel()
    lift_off, drag_off, _, _ = np.asarray(out(model)).ravel()
    row = airframe.aero.coefficients(np.array([alpha_deg]))[0]
    ix = airframe.aero.index
    qs = qbar * airframe.wing_area_m2
    de_deg = np.degrees(stab_rad)
    assert abs(de_deg) > 1.0                  # unbounded here; the trim constraint bounds it
    assert lift_on - lift_off == pytest.approx(qs * (row[ix["CL_dsl"]] + row[ix["CL_dsr"]]) * de_deg,
                                               rel=1e-9)
    assert drag_on - drag_off == pytest.approx(qs * (row[ix["CD_dsl"]] + row[ix["CD_dsr"]]) * de_deg,
                                               rel=1e-9)
    moment = ca.Function("m", [xs], [trimmed.pitch_moment_nm(xs, stab_rad)])(x)
    assert abs(float(moment)) < 1e-9 * qs * airframe.chord_m


def test_trim_forces_need_the_trim_constraint():
    cfg = hp.HerbstConfig.for_problem("min-time", moment_feasibility=False, trim_constraint=False)
    with pytest.raises(InputError, match="stabilator_trim_forces needs the pitch-trim constraint"):
        cfg.validate()


def test_resimulation_matches_collocation(solved):
    # solve_ivp from the collocated controls: the Hermite-Simpson error on 16-24 intervals per stage
    # of a few seconds is well below the tracking tolerances that matter (1 m, 0.1 m/s, 0.1 deg)
    _, _, meta, _ = solved
    err = meta["resimulation_max_abs_error"]
    assert err["v_mps"] < 0.1
    assert err["h_m"] < 1.0 and err["x_m"] < 1.0 and err["y_m"] < 1.0
    assert err["gamma_rad"] < 0.1 * DEG and err["chi_rad"] < 0.1 * DEG


def test_stages_are_continuous_and_hit_their_targets(solved):
    cfg, table, _, sol = solved
    for a, b in zip(sol.phases, sol.phases[1:]):
        assert np.allclose(a.x[-1], b.x[0], atol=1e-6)
        assert a.t_s[-1] == pytest.approx(b.t_s[0])
    ends = [p.x[-1] for p in sol.phases]
    if cfg.problem == "paper":
        assert ends[0][IX["v_mps"]] == pytest.approx(30.0, abs=1e-6)
        assert ends[0][IX["gamma_rad"]] == pytest.approx(60 * DEG, abs=1e-6)
        assert ends[1][IX["v_mps"]] == pytest.approx(32.0, abs=1e-6)
        assert ends[1][IX["chi_rad"]] == pytest.approx(-150 * DEG, abs=1e-6)
        assert ends[2][IX["v_mps"]] == pytest.approx(cfg.final_speed_mps, abs=1e-6)
        assert ends[2][IX["chi_rad"]] == pytest.approx(-np.pi, abs=1e-6)
        assert list(np.unique(table["stage"])) == [1, 2, 3]
    else:
        assert ends[0][IX["chi_rad"]] == pytest.approx(-np.pi, abs=1e-6)
        assert ends[0][IX["gamma_rad"]] == pytest.approx(0.0, abs=1e-6)
        assert ends[0][IX["v_mps"]] >= cfg.min_end_speed_mps - 1e-6
        assert table["h_m"].min() >= cfg.h0_m - 1e-3
        assert table["alpha_deg"].max() <= 70.0 + 1e-6
    # the table's time grid is uniform and spans the solution
    dt = np.diff(table["time_s"].to_numpy())
    assert np.allclose(dt[:-1], 0.05) and 0 < dt[-1] <= 0.05 + 1e-9
    assert table["time_s"].iloc[-1] == pytest.approx(sol.duration_s)


def test_starts_in_level_equilibrium(solved, airframe):
    cfg, table, _, sol = solved
    model = cfg.model(airframe)                # with its formulation's forces
    x0 = sol.phases[0].x[0]
    assert x0[IX["v_mps"]] == pytest.approx(100.0) and x0[IX["h_m"]] == pytest.approx(0.0)
    import casadi as ca
    xs = ca.MX.sym("x", 10)
    gamma_dot = ca.Function("g", [xs], [model.path_rates(xs)[1]])
    assert abs(float(gamma_dot(x0))) < 1e-8


def test_wind_axis_equations_match_a_direct_newton_evaluation(model):
    # v', gamma', chi' against the force balance written in local-level axes, at a state with
    # every angle non-zero (catches sign errors in the derivation)
    import casadi as ca
    x = np.array([60.0, 0.3, -0.7, 0, 0, 500.0, 0.6, -0.5, 0.2, -0.15])
    xs = ca.MX.sym("x", 10)
    f = ca.Function("f", [xs], [ca.vertcat(*model.path_rates(xs))])
    forces = ca.Function("F", [xs], [ca.vertcat(*[model.forces(xs)[k] for k in
                                                   ("lift", "drag", "t_x", "t_y", "t_z")])])
    lift, drag, tx, ty, tz = np.asarray(forces(x)).ravel()
    v, g, c, a, mu = x[0], x[1], x[2], x[6], x[7]

    def rot(axis, ang):
        cs, sn = np.cos(ang), np.sin(ang)
        return {"z": np.array([[cs, -sn, 0], [sn, cs, 0], [0, 0, 1]]),
                "y": np.array([[cs, 0, sn], [0, 1, 0], [-sn, 0, cs]]),
                "x": np.array([[1, 0, 0], [0, cs, -sn], [0, sn, cs]])}[axis]
    wind_to_ned = rot("z", c) @ rot("y", g) @ rot("x", mu)
    body_to_wind = rot("y", a)          # body axes = wind axes pitched up by alpha
    f_wind = np.array([-drag, 0.0, -lift]) + body_to_wind @ np.array([tx, ty, tz])
    acc = wind_to_ned @ f_wind / model.mass_kg + np.array([0, 0, 9.80665])
    vel = v * np.array([np.cos(g) * np.cos(c), np.cos(g) * np.sin(c), -np.sin(g)])
    dt = 1e-6
    vel2 = vel + acc * dt
    v2 = np.linalg.norm(vel2)
    g2 = np.arcsin(-vel2[2] / v2)
    c2 = np.arctan2(vel2[1], vel2[0])
    expected = np.array([(v2 - v) / dt, (g2 - g) / dt, (c2 - c) / dt])
    assert np.allclose(np.asarray(f(x)).ravel(), expected, rtol=1e-4, atol=1e-5)


def test_aero_splines_reproduce_the_xml_table_at_breakpoints(airframe, model):
    alpha = np.asarray(airframe.aero.breakpoints_deg)
    table = airframe.aero.coefficients(alpha)
    cl = np.asarray(model.cl(alpha[None])).ravel()
    assert np.allclose(cl, table[:, airframe.aero.index["CL"]], atol=1e-9)
    # between breakpoints the cubic leaves the linear interpolation by a little
    assert model.fit_error["CL_max_abs"] < 0.05
    assert model.fit_error["CD0_max_abs"] < 0.05


@pytest.mark.parametrize("overrides, key", [
    ({"nz_bounds_g": (4.3, -2.0)}, "nz_bounds_g"),
    ({"alpha_bounds_deg": (-14.0, 95.0)}, "alpha_bounds_deg"),
    ({"alpha_rate_max_dps": 0.0}, "alpha_rate_max_dps"),
    ({"n_intervals": 1}, "n_intervals"),
    ({"gamma_max_deg": 90.0}, "gamma_max_deg"),
    ({"gamma_max_deg": 55.0}, "gamma_max_deg"),         # below the stage-1 target's 60 deg
    ({"gamma_max_deg": "75"}, "gamma_max_deg"),          # a sidecar's value that is no number
    ({"v0_mps": None}, "v0_mps"),
    ({"nz_bounds_g": (4.3,)}, "nz_bounds_g"),
    ({"lateral_margin": "0.1"}, "lateral_margin"),
])
def test_infeasible_bounds_are_input_errors(overrides, key):
    cfg = hp.HerbstConfig.for_problem("paper", **overrides)
    with pytest.raises(InputError, match=key):
        cfg.validate()


def test_unknown_problem_is_an_input_error():
    with pytest.raises(InputError, match="unknown"):
        hp.HerbstConfig.for_problem("cobra")


@pytest.mark.parametrize("solved", ["paper"], indirect=True)
def test_the_gamma_bound_holds_where_it_binds(solved, airframe):
    """The paper problem's stage 1 overshoots its 60 deg target; a bound just above the target
    holds the whole table under it (the moment-feasible default, 75 deg, is this state bound)."""
    _, table, _, _ = solved
    free_peak = table["gamma_deg"].max()
    bound = 61.0
    assert free_peak > bound + 0.5          # without it the table goes past it
    bounded = hp.HerbstConfig.for_problem("paper", n_intervals=16, gamma_max_deg=bound)
    table_b, meta_b, sol_b = solve_collocation(bounded, airframe)
    gamma = table_b["gamma_deg"]
    assert sol_b.success and gamma.max() <= bound + 0.05 and gamma.max() > bound - 0.5
    assert meta_b["config"]["gamma_max_deg"] == bound
    assert hp.HerbstConfig.for_problem("paper", moment_feasibility=True).gamma_max_deg == hp.FEASIBLE_GAMMA_MAX_DEG
    assert hp.HerbstConfig.for_problem("paper").gamma_max_deg == hp.GAMMA_MAX_DEG
