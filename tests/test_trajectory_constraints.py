"""Every path constraint of the Herbst optimiser on a small problem where it binds, with the
violation recomputed from the CSV the optimiser writes and from a solve_ivp re-simulation of the
point mass under the table's controls (``pointmass_checks``), not read from the solver's report;
the angle rates by central differences of the table's columns.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from pointmass_checks import onboard_nz, resimulated

from aircraft.model import load_airframe, with_property_overrides
from harness.cli import main
from trajectory import feasibility as fz
from trajectory import herbst_problems as hp
from trajectory import path_constraints as pc
from trajectory.herbst_solve import solve_collocation
from trajectory.reference import write_reference

# n_z from the on-board model's linear tables against the optimiser's cubic splines through the
# same breakpoints (CL fit error up to 0.05 between breakpoints, at high alpha and low qbar):
# 0.03 g seen on these problems; 0.06 g keeps margin and is a tenth of the 0.57 g the paper
# problem leaves a 2.5 g bound by on a coarse mesh
NZ_MODELS_G = 0.06
# re-simulation against the table: the Hermite-Simpson transcription error on 8-32 intervals
# per stage (0.1 m/s and 0.1 deg in tests/test_trajectory_herbst.py) moves n_z by ~0.01 g
NZ_RESIM_G = 0.03


@pytest.fixture(scope="module")
def airframe():
    return load_airframe()


def _written(tmp_path_factory, name, cfg, af):
    """Solve ``cfg`` on ``af``, write the reference as the CLI does, and read the CSV back."""
    table, meta, _ = solve_collocation(cfg, af)
    path = tmp_path_factory.mktemp(name) / f"{name}.csv"
    write_reference(path, table, meta)
    return cfg, af, pd.read_csv(path), json.loads(path.with_suffix(".json").read_text())


@pytest.fixture(scope="module")
def nz_upper(tmp_path_factory, airframe):
    """Paper problem, n_z <= 2.5 g (the references peak at 3.15 g), from 16 intervals per stage."""
    cfg = hp.HerbstConfig.for_problem("paper", n_intervals=16, nz_bounds_g=(-2.0, 2.5))
    return _written(tmp_path_factory, "nz-upper", cfg, airframe)


@pytest.fixture(scope="module")
def nz_lower(tmp_path_factory, airframe):
    """Paper problem, n_z >= 0.3 g (stage 3 unloads to 0 g without)."""
    cfg = hp.HerbstConfig.for_problem("paper", n_intervals=8, nz_bounds_g=(0.3, 4.3))
    return _written(tmp_path_factory, "nz-lower", cfg, airframe)


@pytest.fixture(scope="module")
def narrow(tmp_path_factory, airframe):
    """Paper problem, alpha <= 35 deg (43 without) on the aircraft's nozzle limits (+-12.5 deg
    for pitch and yaw where the paper's are -25..16 and -20..11)."""
    cfg = hp.HerbstConfig.for_problem("paper", n_intervals=8, alpha_bounds_deg=(-14.0, 35.0),
                                      limit_set="aircraft")
    return _written(tmp_path_factory, "narrow", cfg, airframe)


@pytest.fixture(scope="module")
def slow_nozzles(tmp_path_factory, airframe):
    """Paper problem, nozzle rates 20 deg/s (80 without), a rate penalty of 0.05 (1 without):
    the pitch vector rate and the alpha rate bind."""
    af = with_property_overrides(airframe, {"fcs/limits/tv-pitch-rate-dps": 20.0,
                                            "fcs/limits/tv-yaw-rate-dps": 20.0})
    cfg = hp.HerbstConfig.for_problem("paper", n_intervals=8, rate_weight=0.05)
    return _written(tmp_path_factory, "slow-nozzles", cfg, af)


@pytest.fixture(scope="module")
def min_time(tmp_path_factory, airframe):
    """The shipped min-time problem (40 intervals): the mu rate binds, the altitude floor binds at
    the end, both vectors are held at 0 and the pitch trim is constrained."""
    return _written(tmp_path_factory, "min-time", hp.HerbstConfig.for_problem("min-time"), airframe)


@pytest.fixture(scope="module")
def trimmed(tmp_path_factory, airframe):
    """Paper problem with the pitch-trim constraint (the trimming stabilator reaches both of its
    limits) on 8 intervals per stage, not refined (16 and 32 intervals take 15 s more)."""
    cfg = hp.HerbstConfig.for_problem("paper", n_intervals=8, trim_constraint=True,
                                      mesh_refinements=0)
    return _written(tmp_path_factory, "trimmed", cfg, airframe)


def _excess(values, lower=-np.inf, upper=np.inf) -> float:
    return float(np.max(np.maximum(np.maximum(lower - values, values - upper), 0.0)))


def _rate_dps(table: pd.DataFrame, column: str) -> np.ndarray:
    angle = table[column].to_numpy()
    if column == "mu_deg":
        angle = np.degrees(np.unwrap(np.radians(angle)))
    return np.gradient(angle, table["time_s"].to_numpy())


def _recorded(meta, name):
    return meta["dense_check"]["constraints"][name]


# --- n_z (eq. 5) ----------------------------------------------------------------------------
def test_nz_upper_bound_binds_and_holds_on_the_table_and_the_resimulation(nz_upper):
    cfg, af, table, meta = nz_upper
    hi = cfg.nz_bounds_g[1]
    from_table = onboard_nz(table, cfg, af)
    assert np.max(np.abs(from_table - table["nz_g"])) < NZ_MODELS_G      # the two models agree
    assert from_table.max() > hi - NZ_MODELS_G                            # the bound binds
    assert _excess(from_table, upper=hi) < NZ_MODELS_G
    resim = onboard_nz(resimulated(table, cfg, af), cfg, af)
    assert np.max(np.abs(resim - from_table)) < NZ_RESIM_G
    assert _excess(resim, upper=hi) < NZ_MODELS_G
    # the sidecar's dense check is the table's own n_z column against the bound
    assert _recorded(meta, "nz_g")["excess"] == pytest.approx(_excess(table["nz_g"], upper=hi),
                                                              abs=1e-6)
    assert _recorded(meta, "nz_g")["excess"] <= 0.01


def test_a_coarse_mesh_that_leaves_the_nz_bound_is_refined(nz_upper):
    # on 16 intervals per stage the solve meets 2.5 g at the collocation points only (the table
    # reaches 3.07 g, a 40.6 s manoeuvre at alpha 74 deg); refined once, it is met on the table
    # and the manoeuvre is the 16.9 s one of the fine meshes
    _, _, table, meta = nz_upper
    assert meta["dense_check"]["mesh_intervals_per_stage"] == [16, 32]
    assert meta["solver"]["intervals_per_stage"] == 32
    assert meta["dense_check"]["within_tolerance"] and meta["dense_check"]["warning"] is None
    assert table["time_s"].iloc[-1] < 20.0


def test_nz_lower_bound_binds_and_holds_on_the_table_and_the_resimulation(nz_lower):
    cfg, af, table, meta = nz_lower
    lo = cfg.nz_bounds_g[0]
    from_table = onboard_nz(table, cfg, af)
    assert from_table.min() < lo + NZ_MODELS_G
    assert _excess(from_table, lower=lo) < NZ_MODELS_G
    resim = onboard_nz(resimulated(table, cfg, af), cfg, af)
    assert _excess(resim, lower=lo) < NZ_MODELS_G
    assert _excess(table["nz_g"], lower=lo) <= 0.01
    assert meta["dense_check"]["within_tolerance"]


def test_could_not_refine_is_a_warning_line_and_a_sidecar_field(tmp_path, capsys, airframe):
    # the case (the paper problem at 2.5 g leaves the bound by 0.57 g between the
    # collocation points on its 20 intervals, by 0.40 g on 8); with no refinement allowed the
    # table is written and says so
    out = tmp_path / "nz.csv"
    assert main(["optimise", "herbst", "--problem", "paper", "--nz-max-g", "2.5", "--intervals", "8",
                 "--mesh-refinements", "0", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning" in err and "nz_g" in err and str(out) in err
    meta = json.loads(out.with_suffix(".json").read_text())
    check = meta["dense_check"]
    assert not check["within_tolerance"] and "nz_g" in check["exceeding"]
    assert check["mesh_intervals_per_stage"] == [8] and "nz_g" in check["warning"]
    assert meta["solver"]["status"] == "Solve_Succeeded"     # what the solver alone would say
    cfg = hp.HerbstConfig.for_problem("paper", nz_bounds_g=(-2.0, 2.5))
    table = pd.read_csv(out)
    recomputed = _excess(onboard_nz(table, cfg, airframe), upper=2.5)
    assert recomputed > 0.3
    assert check["constraints"]["nz_g"]["excess"] == pytest.approx(recomputed, abs=NZ_MODELS_G)


# --- alpha and the vector angles (state bounds, eq. 3) ----------------------------------------
def test_alpha_bound_binds_and_holds(narrow):
    cfg, af, table, meta = narrow
    hi = cfg.alpha_bounds_deg[1]
    assert table["alpha_deg"].max() == pytest.approx(hi, abs=1e-6)
    assert _excess(table["alpha_deg"], upper=hi) < 1e-6
    assert _recorded(meta, "alpha_deg")["range"][1] == pytest.approx(table["alpha_deg"].max())


def test_nozzle_angle_limits_bind_at_both_ends_and_hold(narrow):
    cfg, af, table, meta = narrow
    limits = af.limit_sets[cfg.limit_set]
    for column, lim in (("tv_pitch_deg", limits.tv_pitch), ("tv_yaw_deg", limits.tv_yaw)):
        lo, hi = np.degrees(lim.min_rad), np.degrees(lim.max_rad)
        assert (lo, hi) == (-12.5, 12.5)
        assert table[column].min() == pytest.approx(lo, abs=1e-6), column
        assert table[column].max() == pytest.approx(hi, abs=1e-6), column
        assert _excess(table[column], lo, hi) < 1e-6
        assert _recorded(meta, column)["within_tolerance"]


# --- rates (eq. 4, the alpha and mu bounds) -------------------------------------------------
# the table's rates by central differences: the quadratic control interpolant between nodes
# where a bound is active may overshoot it (path_constraints.TOLERANCE); 10 % is that tolerance
RATE_SHARE = 0.1


def test_nozzle_and_alpha_rates_bind_and_hold(slow_nozzles):
    cfg, af, table, meta = slow_nozzles
    limits = af.limit_sets[cfg.limit_set]
    for column, bound in (("tv_pitch_deg", np.degrees(limits.tv_pitch.rate_rps)),
                          ("alpha_deg", cfg.alpha_rate_max_dps)):
        rate = np.abs(_rate_dps(table, column))
        assert rate.max() > 0.97 * bound, column                  # binds
        assert rate.max() < (1 + RATE_SHARE) * bound, column
        name = column.replace("_deg", "_rate_dps")
        assert _recorded(meta, name)["range"][1] == pytest.approx(_rate_dps(table, column).max(),
                                                                  abs=1e-4)
    assert np.degrees(limits.tv_pitch.rate_rps) == pytest.approx(20.0)


def test_mu_rate_binds_and_holds(min_time):
    cfg, _, table, meta = min_time
    rate = np.abs(_rate_dps(table, "mu_deg"))
    assert rate.max() > 0.99 * cfg.mu_rate_max_dps
    assert rate.max() < (1 + RATE_SHARE) * cfg.mu_rate_max_dps
    assert _recorded(meta, "mu_rate_dps")["excess"] == pytest.approx(
        _excess(_rate_dps(table, "mu_deg"), -30.0, 30.0), abs=1e-4)


# --- altitude floor, held vectors (min-time) -------------------------------------------------
def test_altitude_floor_binds_and_holds_on_the_table_and_the_resimulation(min_time):
    cfg, af, table, _ = min_time
    assert table["h_m"].min() >= cfg.h0_m - 1e-6
    late = table["time_s"] > 0.5 * table["time_s"].iloc[-1]
    assert table.loc[late, "h_m"].min() < cfg.h0_m + 0.5         # binds at the end, not only at the start
    resim = resimulated(table, cfg, af)
    assert resim["h_m"].min() > cfg.h0_m - 1.0                    # the transcription's metre


def test_vectors_are_held_at_zero_without_vector_force(min_time):
    cfg, _, table, meta = min_time
    assert not cfg.vector_force
    assert table[["tv_pitch_deg", "tv_yaw_deg"]].abs().to_numpy().max() < 1e-9
    assert _recorded(meta, "tv_pitch_deg")["bounds"] == [0.0, 0.0]


# --- the pitch trim -------------------------------------------------------------------------
def test_pitch_trim_binds_at_both_stabilator_limits_and_holds_within_what_the_sidecar_says(trimmed):
    cfg, af, table, meta = trimmed
    margins = fz.moment_margins(table, af, cfg.limit_set, nozzles_free=False)
    share = margins["pitch_margin_frac"].to_numpy()
    stab = margins["stab_trim_deg"].to_numpy()
    limits = af.limit_sets[cfg.limit_set].stab
    assert stab.min() < np.degrees(limits.min_rad) + 0.5 and stab.max() > np.degrees(limits.max_rad) - 0.5
    # 8 intervals leave the trim by 0.018 of the stabilator range between the points (0.6 deg):
    # beyond the 0.01 tolerance, and the sidecar says so; the on-board model's linear tables
    # give the same within 0.012 of the range (their fit to the splines,
    # tests/test_trajectory_feasibility.py)
    recorded = _recorded(meta, "pitch_trim_share")
    assert not recorded["within_tolerance"] and "pitch_trim_share" in meta["dense_check"]["warning"]
    assert recorded["excess"] < 0.025
    assert _excess(share, lower=0.0) == pytest.approx(recorded["excess"], abs=0.012)
    resim = fz.moment_margins(resimulated(table, cfg, af), af, cfg.limit_set, nozzles_free=False)
    assert _excess(resim["pitch_margin_frac"].to_numpy(), lower=0.0) < 0.04


# --- the shipped references --------------------------------------------------------------------
SHIPPED = Path(__file__).resolve().parents[1] / "runs" / "optimise"


def test_a_sidecar_older_than_moment_feasibility_records_the_formulation_without_it():
    """The min-time problem is moment-feasible by default, but a sidecar written before the
    setting existed (no ``moment_feasibility`` key) was solved without it: the study must solve
    that problem again, not today's default."""
    meta = json.loads((SHIPPED / "min-time-collocation.json").read_text())
    assert meta["config"]["moment_feasibility"] is True and pc.recorded_config(meta).moment_feasibility
    del meta["config"]["moment_feasibility"]
    old = pc.recorded_config(meta)
    assert old.moment_feasibility is False and old.nz_bounds_g == tuple(meta["config"]["nz_bounds_g"])


def test_a_sidecar_older_than_the_gamma_bound_records_the_point_mass_bound():
    """A moment-feasible sidecar written before ``gamma_max_deg`` existed was solved with |gamma|
    up to 85 deg, not the moment-feasible default of 75 deg."""
    meta = json.loads((SHIPPED / "min-time-collocation.json").read_text())
    meta["config"].pop("gamma_max_deg", None)
    assert pc.recorded_config(meta).gamma_max_deg == hp.GAMMA_MAX_DEG
    meta["config"]["gamma_max_deg"] = hp.FEASIBLE_GAMMA_MAX_DEG
    assert pc.recorded_config(meta).gamma_max_deg == hp.FEASIBLE_GAMMA_MAX_DEG


@pytest.mark.parametrize("name", sorted(p.stem for p in SHIPPED.glob("*.csv")
                                        if not p.name.endswith(".margins.csv")))
def test_shipped_sidecar_reports_the_check_of_its_own_table(name, airframe):
    meta = json.loads((SHIPPED / f"{name}.json").read_text())
    cfg = pc.recorded_config(meta)
    margins = pd.read_csv(SHIPPED / f"{name}.margins.csv")
    check = pc.dense_check(pd.read_csv(SHIPPED / f"{name}.csv"), cfg, airframe, margins)
    recorded = meta["dense_check"]
    assert recorded["exceeding"] == check["exceeding"]
    for key, entry in check["constraints"].items():     # the CSV keeps 9 digits; a rate is a difference of two
        assert recorded["constraints"][key]["excess"] == pytest.approx(entry["excess"], rel=1e-6, abs=1e-9), key
    # the references the study flies are within tolerance on their own meshes (so the study's
    # recomputation is not refined and gives the same tables)
    if name in ("paper-collocation", "min-time-collocation", "paper-feasible-collocation"):
        assert check["within_tolerance"] and recorded["mesh_intervals_per_stage"] == [cfg.n_intervals]
