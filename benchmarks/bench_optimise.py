"""Wall time of each optimisation method on each problem, in one run, with the comparison table.

    .venv/bin/python benchmarks/bench_optimise.py [--repeat N]

Rows: collocation on the paper and min-time Herbst problems and on Bryson's climb, steepest
descent on the paper problem (the only one it solves). Columns: wall time (best of N for the
collocation solves, one run of steepest descent), cost, final time, worst constraint violation;
then the stage end states and the speed ratio steepest descent / collocation on the paper problem.
"""

from __future__ import annotations

import argparse
import math
import time

from aircraft.model import load_airframe
from trajectory import bryson
from trajectory import collocation as col
from trajectory import herbst_problems as hp
from trajectory.herbst_solve import solve_collocation
from trajectory.steepest_descent import solve_steepest_descent

VIOLATION_KEYS = ("eq3_tv_pitch_rad", "eq3_tv_yaw_rad", "eq4_tv_pitch_rate_rps",
                  "eq4_tv_yaw_rate_rps", "eq5_nz_g", "alpha_rate_rps", "mu_rate_rps", "alpha_rad")


def _herbst(method, problem, af, repeat):
    cfg = hp.HerbstConfig.for_problem(problem)
    solve = solve_collocation if method == "collocation" else solve_steepest_descent
    best, meta = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        _, meta, _ = solve(cfg, af)
        best = min(best, time.perf_counter() - start)
    violation = max(meta["constraint_violations"][k] for k in VIOLATION_KEYS)
    return dict(method=method, problem=problem, wall_s=best, cost=meta["cost"]["eq6_terminal_cost"],
                final_time_s=meta["cost"]["final_time_s"], violation=violation,
                status=meta["solver"]["status"], meta=meta)


def _bryson(repeat):
    table = bryson.ThrustTable.read(bryson.default_table_path())
    best, sol = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        sol = col.solve(bryson.problem(table, n_intervals=40)[0])
        best = min(best, time.perf_counter() - start)
    return dict(method="collocation", problem="bryson", wall_s=best, cost=sol.duration_s,
                final_time_s=sol.duration_s, violation=sol.max_constraint_violation,
                status=sol.status, meta=None)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="collocation repeats (best of)")
    args = parser.parse_args()
    af = load_airframe()
    rows = [_herbst("collocation", "paper", af, args.repeat),
            _herbst("collocation", "min-time", af, args.repeat),
            _bryson(args.repeat),
            _herbst("steepest-descent", "paper", af, 1)]
    print(f"{'method':17s} {'problem':9s} {'status':20s} {'wall_s':>8s} {'cost':>10s} "
          f"{'t_f_s':>8s} {'violation':>10s}")
    for r in rows:
        print(f"{r['method']:17s} {r['problem']:9s} {r['status']:20s} {r['wall_s']:8.2f} "
              f"{r['cost']:10.3g} {r['final_time_s']:8.3f} {r['violation']:10.2e}")
    print("(cost: eq. 6 terminal cost, K = 1 per (m/s)^2 and per deg^2; bryson: t_f)")
    print("\nstage end states (v m/s, chi deg, gamma deg, x, y, h m):")
    for r in rows:
        if r["meta"] is None:
            continue
        for i, s in enumerate(r["meta"]["stage_end_states"]):
            print(f"  {r['method']:17s} {r['problem']:9s} stage {i + 1}: {s['v_mps']:7.2f} "
                  f"{math.degrees(s['chi_rad']):8.2f} {math.degrees(s['gamma_rad']):7.2f} "
                  f"{s['x_m']:8.1f} {s['y_m']:8.1f} {s['h_m']:8.1f}")
    for i, s in enumerate(hp.PAPER_STAGE_ENDS):
        print(f"  {'paper (sec. 3.3)':17s} {'paper':9s} stage {i + 1}: {s['v_mps']:7.2f} "
              f"{math.degrees(s['chi_rad']):8.2f} {math.degrees(s['gamma_rad']):7.2f} "
              f"{s['x_m']:8.1f} {s['y_m']:8.1f} {s['h_m']:8.1f}")
    ratio = rows[3]["wall_s"] / rows[0]["wall_s"]
    print(f"\nsteepest descent / collocation wall time, paper problem: {ratio:.1f}x")


if __name__ == "__main__":
    main()
