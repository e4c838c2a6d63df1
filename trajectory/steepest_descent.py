"""The paper's method: steepest descent on the control history, stage by stage (section 3.2-3.3).

Per stage: states X = (v, gamma, chi, x, y, h) of the point-mass model, controls
u = (alpha, mu, d_pv, d_yv) (section 3.2; p, q, r are outputs here, computed from the kinematics),
free final time t_f with the normalisation of eq. 14: t = t_f s, dX/ds = t_f f(X, u), 0 <= s <= 1.
The cost is eq. 6, J = (X(1) - r)^T K (X(1) - r) on the stage's two target states (K: 1 per
(m/s)^2 and 1 per deg^2), plus an exterior quadratic penalty on the n_z limits of eq. 5. The
vector and alpha limits (eq. 3) are kept by clipping, the rate limits (eq. 4 and the alpha/mu rate
bounds) by clipping each control node to the reach of the one before it, so every iterate stays
admissible, as section 3.3 asks.

Discretisation: u piecewise linear on N intervals of s, RK4 per interval. The costates are
integrated backwards (eq. 9) in the discrete form exact for this scheme: lambda_N = dJ/dX(1)
(eq. 12), lambda_k = A_k^T lambda_k+1 + dP_k/dX_k with A_k the step's state Jacobian; the
gradient dH/du of eq. 10 at each node and dJ/dt_f (the free-final-time condition, eq. 13) follow
from the same sweep. Steepest descent with a backtracking (Armijo) step then moves u and t_f
downhill until J falls below ``tol`` or the step stalls. The first guess is admissible: the
rate-limited simulated turn of ``herbst_problems.simulated_turn``. Stages are solved in turn,
each starting at the end state and end controls of the previous one (continuity, section 3.3).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from aircraft.units import RAD_PER_DEG
from trajectory import herbst_problems as hp
from trajectory import path_constraints as pc
from trajectory.herbst_model import IX, STATES, PointMassModel
from trajectory.herbst_solve import (SolverFailure, Trajectory, constraint_report, make_table,
                                     stage_end_states)

if TYPE_CHECKING:
    import pandas as pd

    from aircraft.model import Airframe, Limits

N_X = 6
CONTROL_STATES = ("alpha_rad", "mu_rad", "tv_pitch_rad", "tv_yaw_rad")


@dataclass
class StageResult:
    """One stage's converged history: node times, states (N+1, 6), controls (N+1, 4)."""

    t_f_s: float
    x: np.ndarray
    u: np.ndarray
    cost: float
    iterations: int
    evaluations: int


@dataclass(frozen=True)
class DescentSettings:
    n_intervals: int = 100
    max_iterations: int = 3000
    tol: float = 1e-6                 # J of eq. 6 in (m/s)^2 + deg^2: 0.001 m/s, 0.001 deg
    penalty: float = 1e3
    time_scale_s: float = 5.0


class StageProblem:
    """The discretised stage: forward sweep, cost, and the backward costate sweep."""

    def __init__(self, model: PointMassModel, cfg: hp.HerbstConfig, limits: Limits,
                 targets: Sequence[tuple[int, float]], settings: DescentSettings):
        self.n = settings.n_intervals
        n = self.n
        h = 1.0 / n
        X = ca.MX.sym("X", N_X)
        U = ca.MX.sym("U", 4)
        U1 = ca.MX.sym("U1", 4)
        tf = ca.MX.sym("tf")

        def full(X, U):
            return ca.vertcat(X, U)

        def f(X, U):
            return model.dynamics(full(X, U), ca.DM.zeros(4))[:N_X]

        um = 0.5 * (U + U1)
        k1 = tf * f(X, U)
        k2 = tf * f(X + h / 2 * k1, um)
        k3 = tf * f(X + h / 2 * k2, um)
        k4 = tf * f(X + h * k3, U1)
        x_next = X + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        step = ca.Function("step", [X, ca.vertcat(U, U1, tf)], [x_next])
        self.forward = step.mapaccum("forward", n)

        lo, hi = cfg.nz_bounds_g
        nz = model.load_factor(full(X, U))
        rho = settings.penalty
        node_pen = rho * h * (ca.fmax(nz - hi, 0) ** 2 + ca.fmax(lo - nz, 0) ** 2)
        self.rate_max = np.array([cfg.alpha_rate_max_dps * RAD_PER_DEG,
                                  cfg.mu_rate_max_dps * RAD_PER_DEG,
                                  limits.tv_pitch.rate_rps, limits.tv_yaw.rate_rps])
        self.node_penalty = ca.Function("P", [X, U], [node_pen]).map(n + 1)
        w = ca.vertcat(U, U1, tf)
        self.step_jac = ca.Function("J", [X, w], [ca.jacobian(x_next, X), ca.jacobian(x_next, w)]
                                    ).map(n)
        self.node_pen_grad = ca.Function("dP", [X, U], [ca.gradient(node_pen, X),
                                                        ca.gradient(node_pen, U)]).map(n + 1)
        (i1, r1), (i2, r2) = targets
        self.target_idx = np.array([i1, i2])
        self.target_val = np.array([r1, r2])
        self.k_weight = np.array([1.0 if i == IX["v_mps"] else 1.0 / RAD_PER_DEG**2
                                  for i in (i1, i2)])

    def _w(self, u, tf):
        return np.vstack([u[:-1].T, u[1:].T, np.full((1, self.n), tf)])

    def trajectory(self, x0: np.ndarray, u: np.ndarray, tf: float) -> np.ndarray:
        xs = np.asarray(self.forward(x0, self._w(u, tf)))
        return np.column_stack([x0, xs]).T

    def cost(self, x0: np.ndarray, u: np.ndarray, tf: float) -> tuple[float, float, np.ndarray]:
        """(total J with penalties, eq. 6 part alone, states)."""
        x = self.trajectory(x0, u, tf)
        err = x[-1, self.target_idx] - self.target_val
        terminal = float(np.sum(self.k_weight * err**2))
        pen = float(np.sum(np.asarray(self.node_penalty(x.T, u.T))))
        return terminal + pen, terminal, x

    def gradient(self, x: np.ndarray, u: np.ndarray, tf: float) -> tuple[np.ndarray, float]:
        """dJ/du (N+1, 4) and dJ/dt_f by the backward costate sweep along states ``x``."""
        n = self.n
        w = self._w(u, tf)
        a_all, b_all = (np.asarray(m) for m in self.step_jac(x[:-1].T, w))
        a = a_all.reshape(N_X, n, N_X).transpose(1, 0, 2)        # (n, 6, 6)
        b = b_all.reshape(N_X, n, 9).transpose(1, 0, 2)          # (n, 6, 9)
        dpx, dpu = (np.asarray(m).T for m in self.node_pen_grad(x.T, u.T))
        lam = np.zeros(N_X)
        lam[self.target_idx] = 2.0 * self.k_weight * (x[-1, self.target_idx] - self.target_val)
        lam += dpx[-1]                                           # eq. 12 (+ penalty)
        g_u = dpu.copy()
        g_t = 0.0
        for k in range(n - 1, -1, -1):
            gw = b[k].T @ lam                                    # dH/dw of step k
            g_u[k] += gw[:4]
            g_u[k + 1] += gw[4:8]
            g_t += gw[8]
            lam = a[k].T @ lam + dpx[k]                          # costate, eq. 9 discrete
        return g_u, g_t


def _project(u, lb, ub, max_step=None):
    """Controls within their bounds (eq. 3, alpha) and, given ``max_step`` (the largest change per
    interval of each control), within their rate limits: each node is clipped to the reach of
    the previous one, from the fixed first node on."""
    u = np.clip(u, lb, ub)
    if max_step is not None:
        for k in range(1, u.shape[0]):
            u[k] = np.clip(u[k], u[k - 1] - max_step, u[k - 1] + max_step)
    return u


def descend(stage: StageProblem, x0: np.ndarray, u: np.ndarray, tf: float, lb: np.ndarray,
            ub: np.ndarray, settings: DescentSettings, fix_first: bool) -> StageResult:
    """Projected steepest descent with Armijo backtracking from the admissible (u, tf)."""
    scale_t = settings.time_scale_s
    j, terminal, x = stage.cost(x0, u, tf)
    step = 1e-3
    evals = 1
    it = 0
    for it in range(1, settings.max_iterations + 1):  # noqa: B007 (the count is read after the loop)
        if terminal < settings.tol and j - terminal < settings.tol:
            break
        g_u, g_t = stage.gradient(x, u, tf)
        if fix_first:
            g_u[0] = 0.0
        g_z = g_t * scale_t
        gnorm2 = float(np.sum(g_u**2) + g_z**2)
        if gnorm2 < 1e-24:
            break
        step *= 2.0
        while True:
            tf_new = float(np.clip(tf - step * scale_t * g_z, 0.5, 120.0))
            u_new = _project(u - step * g_u, lb, ub, stage.rate_max * tf_new / stage.n)
            j_new, term_new, x_new = stage.cost(x0, u_new, tf_new)
            evals += 1
            decrease = np.sum(g_u * (u - u_new)) + g_t * (tf - tf_new)
            if j_new <= j - 1e-4 * decrease and j_new < j:
                break
            step *= 0.5
            if step < 1e-14:
                break
        if step < 1e-14:
            break
        u, tf, j, terminal, x = u_new, tf_new, j_new, term_new, x_new
    return StageResult(t_f_s=tf, x=x, u=u, cost=terminal, iterations=it, evaluations=evals)


def solve_paper(cfg: hp.HerbstConfig, model: PointMassModel, limits: Limits,
                settings: DescentSettings = DescentSettings()) -> tuple[list[StageResult], float]:
    """The three stages of section 3.3 by steepest descent. Returns (stages, wall time)."""
    start = time.perf_counter()
    x0_full = hp.initial_state(cfg, model)
    (v1, g1), (v2, c2) = cfg.stage1_target, cfg.stage2_target
    bounds = hp.state_bounds(cfg, limits)
    targets = [((IX["v_mps"], v1), (IX["gamma_rad"], g1 * RAD_PER_DEG)),
               ((IX["v_mps"], v2), (IX["chi_rad"], c2 * RAD_PER_DEG)),
               ((IX["v_mps"], cfg.final_speed_mps), (IX["chi_rad"], -np.pi))]
    ci = [IX[k] for k in CONTROL_STATES]
    lb, ub = bounds[0][ci], bounds[1][ci]
    x_full = x0_full.copy()
    results = []
    for guess_stage, target in zip(hp.guess_stages(cfg, x0_full), targets):
        stage = StageProblem(model, cfg, limits, target, settings)
        g = hp.simulated_turn(cfg, model, x_full, [guess_stage])[0]     # admissible guess
        s = np.linspace(0.0, 1.0, settings.n_intervals + 1)
        u = np.column_stack([np.interp(s, g.tau, g.x[:, i]) for i in ci])
        res = descend(stage, x_full[:N_X], _project(u, lb, ub), g.duration_s, lb, ub, settings,
                      fix_first=True)
        results.append(res)
        x_full = np.concatenate([res.x[-1], res.u[-1]])
    return results, time.perf_counter() - start


def to_trajectory(results: list[StageResult], dt_s: float = 0.05) -> Trajectory:
    """Dense samples: states by cubic Hermite through the RK4 nodes, controls linear."""
    t_all, x_all, u_all, st_all = [], [], [], []
    t0 = 0.0
    for i, r in enumerate(results):
        n = r.x.shape[0] - 1
        t_nodes = t0 + r.t_f_s * np.linspace(0.0, 1.0, n + 1)
        t = np.arange(t0 if i == 0 else t_all[-1][-1] + dt_s, t_nodes[-1], dt_s)
        if i == len(results) - 1:
            t = np.append(t, t_nodes[-1])
        x6 = np.column_stack([np.interp(t, t_nodes, r.x[:, j]) for j in range(N_X)])
        uc = np.column_stack([np.interp(t, t_nodes, r.u[:, j]) for j in range(4)])
        slopes = np.diff(r.u, axis=0) / np.diff(t_nodes)[:, None]
        k = np.clip(np.searchsorted(t_nodes, t, side="right") - 1, 0, n - 1)
        t_all.append(t)
        x_all.append(np.column_stack([x6, uc]))
        u_all.append(slopes[k])
        st_all.append(np.full(t.size, i + 1))
        t0 = t_nodes[-1]
    return Trajectory(np.concatenate(t_all), np.vstack(x_all), np.vstack(u_all),
                      np.concatenate(st_all))


def _linear_control_rhs(f: ca.Function, t_nodes: np.ndarray, u: np.ndarray):
    """xdot(t, x) of ``f`` under the controls ``u`` (one row per node), linear between the nodes."""
    def rhs(t, x):
        u_t = np.array([np.interp(t, t_nodes, u[:, j]) for j in range(4)])
        return np.asarray(f(x, u_t)).ravel()

    return rhs


def resimulation_error(model: PointMassModel, results: list[StageResult]) -> dict[str, float]:
    """Largest |solve_ivp - RK4 nodes| per state, integrating each stage from its first node
    under the same piecewise-linear controls."""
    X, U = ca.MX.sym("X", N_X), ca.MX.sym("U", 4)
    f = ca.Function("f", [X, U], [model.dynamics(ca.vertcat(X, U), ca.DM.zeros(4))[:N_X]])
    worst = np.zeros(N_X)
    for r in results:
        t_nodes = r.t_f_s * np.linspace(0.0, 1.0, r.x.shape[0])
        sol = solve_ivp(_linear_control_rhs(f, t_nodes, r.u), (0.0, r.t_f_s), r.x[0],
                        method="DOP853", rtol=1e-9, atol=1e-9, t_eval=t_nodes)
        worst = np.maximum(worst, np.max(np.abs(sol.y.T - r.x), axis=0))
    return dict(zip(STATES[:N_X], worst.tolist()))


def solve_steepest_descent(cfg: hp.HerbstConfig, af: Airframe, dt_s: float = 0.05,
                           settings: DescentSettings = DescentSettings()
                           ) -> tuple[pd.DataFrame, dict, list[StageResult]]:
    """The paper problem by steepest descent. Returns (table, meta, results); raises
    SolverFailure if a stage ends with J above ``settings.tol`` x 100 (status "Acceptable"
    when a stage ends between tol and 100 tol)."""
    if cfg.problem != "paper":
        raise SolverFailure("unsupported", "steepest descent solves the paper problem only")
    if not cfg.vector_force or cfg.stabilator_trim_forces:
        raise SolverFailure("unsupported", "steepest descent solves the paper's formulation only "
                            "(vector_force true, stabilator_trim_forces false)")
    model = PointMassModel.from_airframe(af, cfg.limit_set)
    limits = af.limit_sets[cfg.limit_set]
    results, wall = solve_paper(cfg, model, limits, settings)
    costs = [r.cost for r in results]
    converged = all(c < settings.tol for c in costs)
    if max(costs) > 100 * settings.tol:
        raise SolverFailure("Stalled" if max(r.iterations for r in results) <
                            settings.max_iterations else "Maximum_Iterations_Exceeded",
                            f"stage costs {', '.join(f'{c:.3g}' for c in costs)}")
    traj = to_trajectory(results, dt_s)
    table = make_table(model, traj)
    check = pc.dense_check(table, cfg, af)
    warning = None if check["within_tolerance"] else (
        f"the table leaves its path constraints beyond tolerance (steepest descent does not "
        f"refine its mesh; its n_z bound is a penalty): {pc.describe(check)}")
    ends_x = [np.concatenate([r.x[-1], r.u[-1]]) for r in results]
    slopes = [(r.u[-1] - r.u[-2]) / (r.t_f_s / (r.x.shape[0] - 1)) for r in results]
    meta = {
        "problem": cfg.problem, "method": "steepest-descent",
        "solver": {"name": "steepest descent (eq. 6-14)",
                   "status": "Converged" if converged else "Acceptable",
                   "iterations": [r.iterations for r in results],
                   "cost_evaluations": [r.evaluations for r in results],
                   "intervals_per_stage": settings.n_intervals, "tol": settings.tol},
        "cost": {"eq6_terminal_cost": float(sum(costs)), "stage_costs": costs,
                 "final_time_s": float(sum(r.t_f_s for r in results))},
        "stage_durations_s": [round(r.t_f_s, 4) for r in results],
        "stage_end_states": stage_end_states(ends_x, slopes, model),
        "paper_stage_end_states": hp.PAPER_STAGE_ENDS,
        "constraint_violations": constraint_report(cfg, model, limits, traj),
        "dense_check": {**check, "mesh_intervals_per_stage": None, "warning": warning},
        "resimulation_max_abs_error": resimulation_error(model, results),
        "wall_time_s": {"total": wall},
        "config": dict(cfg.__dict__), "model_fit_error": model.fit_error,
        "model_files": model.files, "dt_s": dt_s,
    }
    return table, meta, results
