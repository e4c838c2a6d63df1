"""The paper's steepest-descent method: costate gradient, descent, stage continuity."""

import numpy as np
import pytest

from aircraft.model import load_airframe
from trajectory import herbst_problems as hp
from trajectory import steepest_descent as sd
from trajectory.herbst_model import IX, PointMassModel

DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def setup():
    af = load_airframe()
    cfg = hp.HerbstConfig.for_problem("paper")
    return cfg, PointMassModel.from_airframe(af), af.limit_sets["paper"]


def test_costate_gradient_matches_finite_differences(setup):
    # the backward sweep (eq. 9, 12) must give the exact gradient of the discretised cost,
    # penalties included: central differences agree to 1e-5 relative
    cfg, model, limits = setup
    settings = sd.DescentSettings(n_intervals=20)
    stage = sd.StageProblem(model, cfg, limits, ((IX["v_mps"], 30.0), (IX["gamma_rad"], 60 * DEG)),
                            settings)
    x_full = hp.initial_state(cfg, model)
    guess = hp.simulated_turn(cfg, model, x_full, hp.guess_stages(cfg, x_full)[:1])[0]
    s = np.linspace(0.0, 1.0, 21)
    u = np.column_stack([np.interp(s, guess.tau, guess.x[:, IX[k]]) for k in sd.CONTROL_STATES])
    u[:, 0] += 0.8 * s * (1 - s)           # far from optimal
    tf = guess.duration_s
    x0 = x_full[:6].copy()
    x0[IX["v_mps"]] = 200.0                 # fast enough for the pull to break n_z <= 4.3
    j, terminal, x = stage.cost(x0, u, tf)
    assert j - terminal > 1e-3               # the n_z penalty takes part in the check
    g_u, g_t = stage.gradient(x, u, tf)
    eps = 1e-6
    for k, i in [(0, 0), (7, 0), (12, 1), (20, 2), (15, 3)]:
        up, um = u.copy(), u.copy()
        up[k, i] += eps
        um[k, i] -= eps
        fd = (stage.cost(x0, up, tf)[0] - stage.cost(x0, um, tf)[0]) / (2 * eps)
        assert g_u[k, i] == pytest.approx(fd, rel=1e-5, abs=1e-6)
    fd_t = (stage.cost(x0, u, tf + eps)[0] - stage.cost(x0, u, tf - eps)[0]) / (2 * eps)
    assert g_t == pytest.approx(fd_t, rel=1e-5)


@pytest.fixture(scope="module")
def short_run(setup):
    """A short descent (coarse grid, 60 iterations per stage): enough to test its behaviour."""
    cfg, model, limits = setup
    settings = sd.DescentSettings(n_intervals=30, max_iterations=60)
    results, _ = sd.solve_paper(cfg, model, limits, settings)
    return results


def test_descent_reduces_the_stage_costs_from_the_admissible_guess(setup, short_run):
    cfg, model, limits = setup
    settings = sd.DescentSettings(n_intervals=30, max_iterations=0)
    guess_only, _ = sd.solve_paper(cfg, model, limits, settings)
    assert guess_only[0].cost > 1.0          # the simulated turn misses the stage-1 target
    assert short_run[0].cost < 1e-2 * guess_only[0].cost
    for r in short_run:
        assert r.iterations >= 1


def test_stages_join_continuously(short_run):
    for a, b in zip(short_run, short_run[1:]):
        assert np.allclose(a.x[-1], b.x[0])
        assert np.allclose(a.u[-1], b.u[0])
    traj = sd.to_trajectory(short_run, 0.05)
    assert np.all(np.diff(traj.t_s) > 0)
    assert list(np.unique(traj.stage)) == [1, 2, 3]
    # no jump in any state at the joins: steps there are as small as elsewhere
    jumps = np.max(np.abs(np.diff(traj.x, axis=0)), axis=0)
    joins = np.flatnonzero(np.diff(traj.stage))
    assert np.all(np.abs(traj.x[joins + 1] - traj.x[joins]) <= jumps + 1e-12)


def test_iterates_stay_admissible_eq3_eq4_and_rate_bounds(setup, short_run):
    cfg, model, limits = setup
    rate_max = np.array([cfg.alpha_rate_max_dps * DEG, cfg.mu_rate_max_dps * DEG,
                         limits.tv_pitch.rate_rps, limits.tv_yaw.rate_rps])
    for r in short_run:
        dt = r.t_f_s / (r.u.shape[0] - 1)
        assert np.all(np.abs(np.diff(r.u, axis=0)) <= rate_max * dt * (1 + 1e-9))
        assert np.all(r.u[:, 2] >= limits.tv_pitch.min_rad - 1e-12)
        assert np.all(r.u[:, 2] <= limits.tv_pitch.max_rad + 1e-12)
        assert np.all(r.u[:, 3] >= limits.tv_yaw.min_rad - 1e-12)
        assert np.all(r.u[:, 3] <= limits.tv_yaw.max_rad + 1e-12)
