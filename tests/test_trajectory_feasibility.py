"""Moment feasibility: the margins of a reference recomputed from its output table (numpy, linear
tables, finite differences) against the collocation's constraints (CasADi, splines), constraints
where they bind, and the shipped paper references (original and moment-feasible)."""

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd
import pytest
from pointmass_checks import resimulated

from aircraft.errors import InputError
from aircraft.model import load_airframe
from harness.cli import main
from trajectory import feasibility as fz
from trajectory import herbst_problems as hp
from trajectory import path_constraints as pc
from trajectory.herbst_solve import solve_collocation

SHIPPED = Path(__file__).resolve().parents[1] / "runs" / "optimise"
TOL = fz.TOLERANCE


@pytest.fixture(scope="module")
def airframe():
    return load_airframe()


def _solve(airframe, **overrides):
    # min-time, moment-feasible, coarse mesh (12 intervals: 5-15 s each), IPOPT's exact Hessian;
    # not refined (24 and 48 intervals take minutes: the sidecar's dense_check says where 12
    # leave a constraint)
    cfg = hp.HerbstConfig.for_problem("min-time", moment_feasibility=True, n_intervals=12,
                                      **{"hessian": "exact", "mesh_refinements": 0, **overrides})
    table, meta, sol = solve_collocation(cfg, airframe)
    margins = fz.moment_margins(table, airframe, cfg.limit_set, nozzles_free=True)
    return cfg, table, meta, sol, margins


@pytest.fixture(scope="module")
def pitch_bound(airframe):
    """Pitch margin 0.35 of the stabilator range: the end state binds it (0.31 without)."""
    return _solve(airframe, moment_margin=0.35)


@pytest.fixture(scope="module")
def lateral_bound(airframe):
    """Roll-yaw needed/available at most 0.25: binds (0.42 at the default margin)."""
    return _solve(airframe, lateral_margin=0.75)


@pytest.fixture(scope="module")
def accel_bound(airframe):
    """The pitch moment that turns alpha at most 0.1 of the authority: binds (0.25 by default)."""
    return _solve(airframe, pitch_accel_fraction=0.1)


def _node_values(cfg, sol, airframe):
    """The solver's own constraint functions at the interval midpoints: times, pitch margin
    fraction, lateral ratio (slopes and curvatures from the cubic state interpolant)."""
    model = cfg.model(airframe)
    lat = fz.MomentModel(airframe, cfg.limit_set, nozzles_free=True)
    x, xd, xdd = (ca.SX.sym(k, 10) for k in ("x", "xd", "xdd"))
    lo, hi = model.stab_limits_rad
    stab = model.trim_stab_rad(x)
    needed, up, down = lat.pitch_terms(model, x, xd, xdd)
    f = ca.Function("f", [x, xd, xdd], [ca.fmin(stab - lo, hi - stab) / (hi - lo),
                                        lat.ratio(model, x, xd, xdd, stab),
                                        ca.fmax(needed / up, needed / down)])
    t, pitch, ratio, accel = [], [], [], []
    for ph in sol.phases:
        n, h = ph.phase.n_intervals, ph.duration_s / ph.phase.n_intervals
        for k in range(n):
            x0, x1, f0, f1 = ph.x[2 * k], ph.x[2 * k + 2], ph.xdot[2 * k], ph.xdot[2 * k + 2]
            # the interval's midpoint, where the curvature is continuous (it jumps at nodes)
            xm = 0.5 * (x0 + x1) + h / 8 * (f0 - f1)
            slope = 1.5 * (x1 - x0) / h - 0.25 * (f0 + f1)
            p, r, a = (float(v) for v in f(xm, slope, (f1 - f0) / h))
            t.append(ph.t_s[2 * k + 1])
            pitch.append(p)
            ratio.append(r)
            accel.append(a)
    return np.array(t), np.array(pitch), np.array(ratio), np.array(accel)


def test_margins_from_the_table_agree_with_the_solver_constraints(pitch_bound, airframe):
    # recomputed from the output table (linear tables, exact ISA, finite differences) against
    # the solver's functions at the interval midpoints (splines through the same breakpoints,
    # smooth ISA, the collocation's own derivatives): pitch within 0.012 of the range (0.4 deg,
    # the Cm spline's fit error; 0.008 seen), the lateral ratio within 0.02 (0.005 seen)
    # and the pitch-acceleration ratio within 0.02 (0.008 seen)
    cfg, table, _, sol, margins = pitch_bound
    t, pitch, ratio, accel = _node_values(cfg, sol, airframe)
    inner = (t > 0.3) & (t < t[-1] - 0.3)   # finite differences are one-sided at the ends
    tab_pitch = np.interp(t, margins["time_s"], margins["pitch_margin_frac"])
    tab_ratio = np.interp(t, margins["time_s"], margins["lateral_ratio"])
    tab_accel = np.interp(t, margins["time_s"], margins["pitch_accel_ratio"])
    assert np.max(np.abs(tab_pitch - pitch)) < 0.012
    assert np.max(np.abs(tab_ratio - ratio)[inner]) < 0.02
    assert np.max(np.abs(tab_accel - accel)[inner]) < 0.02
    assert ratio.max() > 0.1 and accel.max() > 0.05       # not trivially small demands


def test_pitch_margin_constraint_binds_and_the_table_sits_on_it(pitch_bound):
    _, _, meta, _, margins = pitch_bound
    worst = margins["pitch_margin_frac"].min()
    assert worst == pytest.approx(0.35, abs=0.01)
    # the sidecar's summary is the same recomputation
    assert meta["moment_margins"]["summary"]["pitch_stab"]["worst"] == pytest.approx(worst, abs=1e-3)


def test_lateral_constraint_binds_and_the_table_sits_on_it(lateral_bound):
    # between the constrained points (interval ends and midpoints, 1.2 s apart on this coarse
    # mesh) the table's ratio rises up to 0.03 above the bound where the roll sets in from rest
    # (0.024 seen at the start and at the roll-out)
    _, _, meta, _, margins = lateral_bound
    assert margins["lateral_ratio"].max() == pytest.approx(0.25, abs=0.03)
    assert meta["constraint_violations"]["mu_rate_rps"] <= 1e-6


def test_pitch_accel_constraint_binds_and_the_turn_starts_at_rest(accel_bound, pitch_bound, airframe):
    cfg, table, meta, sol, margins = accel_bound
    t, _, _, accel = _node_values(cfg, sol, airframe)
    assert accel.max() == pytest.approx(0.1, abs=1e-3)              # the solver sits on the bound
    assert margins["pitch_accel_ratio"].max() == pytest.approx(0.1, abs=0.03)
    assert meta["moment_margins"]["summary"]["pitch_accel"]["worst"] == pytest.approx(
        margins["pitch_accel_ratio"].max(), abs=1e-3)
    assert meta["dense_check"]["constraints"]["pitch_accel_ratio"]["bounds"][1] == pytest.approx(0.1)
    # the trimmed start has no body rates: alpha and mu start at rest (the controls at t = 0)
    for name in ("alpha_rate_rps", "mu_rate_rps"):
        assert sol.phases[0].u[0, hp.CONTROLS.index(name)] == pytest.approx(0.0, abs=1e-9), name
    # and alpha is turned more slowly with less of the authority: later at 20 deg
    def reach(tab):
        return float(tab["time_s"][tab["alpha_deg"] >= 20.0].iloc[0])
    assert reach(table) > reach(pitch_bound[1]) + 0.1


def _resimulated_margins(cfg, table, airframe):
    """The margins of the table re-simulated by solve_ivp under its own controls
    (tests/pointmass_checks.py)."""
    return fz.moment_margins(resimulated(table, cfg, airframe), airframe, cfg.limit_set,
                             nozzles_free=True)


def test_pitch_margin_holds_on_the_resimulation_and_the_sidecar_says_by_how_much(pitch_bound,
                                                                                 airframe):
    # the re-simulated flight (the states from the table's alpha and mu) keeps the 0.35 margin
    # within the table's 0.01 plus the transcription error of 12 intervals; the sidecar's dense
    # check (the optimiser's splines on the table) agrees with the recomputation (linear tables)
    # to their fit, 0.012 of the range
    cfg, table, meta, _, margins = pitch_bound
    resim = _resimulated_margins(cfg, table, airframe)
    assert resim["pitch_margin_frac"].min() > 0.35 - 0.02
    recorded = meta["dense_check"]["constraints"]["pitch_trim_share"]
    assert recorded["bounds"][0] == 0.35
    assert recorded["excess"] == pytest.approx(max(0.35 - margins["pitch_margin_frac"].min(), 0.0),
                                               abs=0.012)


def test_lateral_ratio_holds_on_the_resimulation_and_the_sidecar_says_by_how_much(lateral_bound,
                                                                                  airframe):
    cfg, table, meta, _, margins = lateral_bound
    resim = _resimulated_margins(cfg, table, airframe)
    assert resim["lateral_ratio"].max() < 0.25 + 0.03
    recorded = meta["dense_check"]["constraints"]["lateral_ratio"]
    assert recorded["bounds"][1] == pytest.approx(0.25)
    assert recorded["excess"] == pytest.approx(max(margins["lateral_ratio"].max() - 0.25, 0.0),
                                               abs=1e-9)


def test_feasible_solve_reports_no_infeasibility(pitch_bound, lateral_bound, accel_bound):
    for _, table, meta, _, margins in (pitch_bound, lateral_bound, accel_bound):
        s = fz.summary(margins, nozzles_free=True)
        for axis in ("pitch_stab", "lateral", "roll", "yaw", "pitch_accel"):
            assert s[axis]["infeasible_fraction"] == 0.0, axis
        assert table[["tv_pitch_deg", "tv_yaw_deg"]].abs().to_numpy().max() < 1e-9
        assert meta["config"]["moment_feasibility"] is True


def test_paper_original_is_untrimmable_for_most_of_its_length(airframe):
    # the shipped paper reference, re-annotated from its table: the notes' 92 %
    table = pd.read_csv(SHIPPED / "paper-collocation.csv")
    margins = fz.moment_margins(table, airframe, "paper", nozzles_free=False)
    s = fz.summary(margins, nozzles_free=False)
    assert 0.85 < s["pitch_stab"]["infeasible_fraction"] < 0.97
    assert s["lateral"]["infeasible_fraction"] > 0.5      # the yaw vector used as a force


def test_paper_feasible_reference_reports_no_infeasibility(airframe):
    # the shipped moment-feasible paper reference, recomputed from its table (its solve takes
    # minutes: not repeated here), keeps the paper's stage targets
    table = pd.read_csv(SHIPPED / "paper-feasible-collocation.csv")
    meta = json.loads((SHIPPED / "paper-feasible-collocation.json").read_text())
    assert meta["config"]["moment_feasibility"] is True
    margins = fz.moment_margins(table, airframe, "paper", nozzles_free=True)
    s = fz.summary(margins, nozzles_free=True)
    for axis in ("pitch_stab", "lateral", "pitch_accel"):
        assert s[axis]["infeasible_fraction"] == 0.0, axis
    assert s["pitch_stab"]["worst"] > meta["config"]["moment_margin"] - 0.015
    # at rest at the start: the paper's formulation turns alpha at 22 deg/s from t = 0
    def start_rate_dps(tab):
        return float(np.diff(tab["alpha_deg"].iloc[:2]).item() / np.diff(tab["time_s"].iloc[:2]).item())
    assert abs(start_rate_dps(table)) < 1.0 < 20.0 < start_rate_dps(pd.read_csv(SHIPPED / "paper-collocation.csv"))
    ends = meta["stage_end_states"]
    assert ends[0]["v_mps"] == pytest.approx(30.0) and ends[1]["v_mps"] == pytest.approx(32.0)
    assert np.degrees(ends[0]["gamma_rad"]) == pytest.approx(60.0, abs=0.01)
    # alpha kept 10 deg inside the tables: the bound binds (the paper's formulation pushes to -10 deg)
    assert meta["config"]["alpha_bounds_deg"][0] == hp.FEASIBLE_ALPHA_MIN_DEG
    assert table["alpha_deg"].min() == pytest.approx(hp.FEASIBLE_ALPHA_MIN_DEG, abs=0.01)


def test_gauge_is_the_scaling_to_the_zonotope_boundary():
    # effectors (1, 0) in [-1, 2] and (1, 1) in [-1, 1]: n = 0 needs e2 = 0, so along (1, 0)
    # the attainable set ends at (2, 0): the demand (1, 0) is half of it
    cols, boxes = [(1.0, 0.0), (1.0, 1.0)], [(-1.0, 2.0), (-1.0, 1.0)]
    terms = fz._gauge_terms((1.0, 0.0), cols, boxes, abs)
    assert max(p / h for p, h in terms) == pytest.approx(0.5)
    terms = fz._gauge_terms((3.0, 1.0), cols, boxes, abs)       # a corner: e1 = 2, e2 = 1
    assert max(p / h for p, h in terms) == pytest.approx(1.0)


def test_moment_feasibility_needs_the_flyable_formulation():
    with pytest.raises(InputError, match="vector_force"):
        hp.HerbstConfig.for_problem("paper", moment_feasibility=True, vector_force=True).validate()
    with pytest.raises(InputError, match="moment_margin"):
        hp.HerbstConfig.for_problem("paper", moment_feasibility=True, moment_margin=0.6).validate()
    assert hp.HerbstConfig.for_problem("paper").moment_feasibility is False
    assert hp.HerbstConfig.for_problem("paper", moment_feasibility=True).alpha_bounds_deg == (
        hp.FEASIBLE_ALPHA_MIN_DEG, 90.0)
    assert hp.HerbstConfig.for_problem("min-time", moment_feasibility=True).alpha_bounds_deg == (-14.0, 70.0)


@pytest.mark.parametrize("problem", hp.PROBLEMS)
def test_moment_feasible_reference_keeps_a_load_factor_margin_inside_eq5(problem):
    # the tracking's share of eq. 5: the reference's own bounds are inside the flown criterion's
    lo, hi = hp.NZ_BOUNDS_G
    assert hp.HerbstConfig.for_problem(problem, moment_feasibility=False).nz_bounds_g == (lo, hi)
    # moment-feasible by default: the min-time problem (its roll-in from rest), not the paper's
    assert hp.HerbstConfig.for_problem(problem).moment_feasibility is (problem == "min-time")
    feasible = hp.HerbstConfig.for_problem(problem, moment_feasibility=True)
    assert feasible.nz_bounds_g == (lo + hp.FEASIBLE_NZ_MARGIN_G, hi - hp.FEASIBLE_NZ_MARGIN_G)
    assert 0.0 < hp.FEASIBLE_NZ_MARGIN_G < hi - 1.0
    # the collocation's path constraint and the table's check take the reference's bounds
    bounds = {c.name: (c.lower, c.upper) for c in pc.constraints(feasible, load_airframe().limit_sets["paper"])}
    assert bounds["nz_g"] == feasible.nz_bounds_g


def test_cli_annotate_writes_margins_next_to_the_table(tmp_path):
    (tmp_path / "min-time.csv").write_bytes((SHIPPED / "min-time-collocation.csv").read_bytes())
    shipped = json.loads((SHIPPED / "min-time-collocation.json").read_text())
    del shipped["dense_check"]                    # as a sidecar written before the check existed
    (tmp_path / "min-time.json").write_text(json.dumps(shipped))
    assert main(["optimise", "annotate", str(tmp_path / "min-time.csv")]) == 0
    margins = pd.read_csv(tmp_path / "min-time.margins.csv")
    meta = json.loads((tmp_path / "min-time.json").read_text())
    assert list(margins.columns) == list(fz.MARGIN_COLUMNS)
    assert len(margins) == len(pd.read_csv(tmp_path / "min-time.csv"))
    assert meta["moment_margins"]["nozzles_free_for_moment"] is True
    assert meta["solver"]["status"] == "Solve_Succeeded"          # the rest kept
    assert meta["moment_margins"]["summary"]["pitch_stab"]["infeasible_fraction"] == 0.0
    check = meta["dense_check"]                   # the path constraints on the table
    assert check["within_tolerance"] and check["mesh_intervals_per_stage"] == [40]
    assert check["constraints"]["mu_rate_dps"]["range"][1] > 30.0      # the mu rate binds


def test_the_moment_feasible_problem_solves_with_lbfgs_to_the_exact_hessians_optimum(pitch_bound, airframe):
    """The moment-feasible problems default to IPOPT's limited-memory Hessian (the exact one of the
    paper problem costs 0.5 s an iteration, 283 s a solve); the optimum is the same."""
    _, exact_table, exact_meta, _, _ = pitch_bound
    assert hp.HerbstConfig.for_problem("min-time", moment_feasibility=True).hessian == "limited-memory"
    cfg, table, meta, _, _ = _solve(airframe, moment_margin=0.35, hessian="limited-memory")
    assert meta["config"]["hessian"] == "limited-memory"
    built = hp.build(cfg, cfg.model(airframe), airframe.limit_sets[cfg.limit_set],
                     fz.MomentModel(airframe, cfg.limit_set, nozzles_free=True))
    assert built.ipopt_options["ipopt.hessian_approximation"] == "limited-memory"
    assert exact_meta["cost"]["objective"] == pytest.approx(meta["cost"]["objective"], rel=1e-5)
    assert exact_table["time_s"].iloc[-1] == pytest.approx(table["time_s"].iloc[-1], abs=1e-3)
    assert hp.HerbstConfig.for_problem("paper").hessian == "exact"      # the paper's problems as before
    with pytest.raises(InputError, match=r"hessian = 'newton': expected one of exact, limited-memory"):
        hp.HerbstConfig.for_problem("paper", hessian="newton").validate()
