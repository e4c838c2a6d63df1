"""``harv optimise herbst|bryson``: the optimal Herbst reference table, and the collocation check.

``herbst`` writes FILE.csv (``trajectory.reference.COLUMNS``) and FILE.json (both or neither; an
existing FILE is replaced only with ``--force``, and where they go is checked before the solve); bad
input exits 2 with one line, a solver failure exits 1 with the solver's status and writes nothing,
Ctrl-C exits 130 and writes nothing.
``--[no-]vector-force`` and ``--[no-]trim-forces`` choose the point-mass formulation
(``HerbstConfig.vector_force``, ``stabilator_trim_forces``; defaults per problem);
``--moment-feasibility`` the moment-feasible one (``trajectory.feasibility``). Every table gets
its moment margins: FILE.margins.csv per row, the summary in FILE.json (``moment_margins``);
``annotate FILE.csv ...`` adds them, and the path-constraint check, to tables written before.
Every path constraint is checked on the table as written (FILE.json's ``dense_check``); one
beyond its tolerance after the mesh refinements is a warning line on stderr (exit status 0: the
table is written, and says so).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from aircraft.errors import InputError
from aircraft.files import check_out_file, check_writable
from aircraft.interrupts import INTERRUPTED
from aircraft.model import load_airframe
from trajectory import bryson
from trajectory import collocation as col
from trajectory import path_constraints as pc
from trajectory.feasibility import annotate_reference
from trajectory.herbst_problems import HESSIANS, PROBLEMS, HerbstConfig
from trajectory.herbst_solve import SolverFailure, solve_collocation
from trajectory.reference import sidecar_path, write_reference
from trajectory.steepest_descent import DescentSettings, solve_steepest_descent

METHODS = ("collocation", "steepest-descent")
# the options (dests) a method does not use: given with it, they are refused
METHOD_OPTIONS = {"collocation": ("sd_intervals",),
                  "steepest-descent": ("hessian", "intervals", "mesh_refinements", "gamma_max_deg")}


def register(subparsers: argparse._SubParsersAction) -> None:
    opt = subparsers.add_parser("optimise", help="trajectory optimisation (reference tables)")
    sub = opt.add_subparsers(dest="optimise_command", required=True, metavar="PROBLEM")
    herbst = sub.add_parser("herbst", help="the optimal Herbst manoeuvre -> reference table",
                            description="Solve a Herbst problem and write its reference table.")
    herbst.add_argument("--method", default="collocation",
                        help=f"solution method: {', '.join(METHODS)} (default collocation)")
    herbst.add_argument("--problem", default="paper",
                        help=f"{' or '.join(PROBLEMS)} (default paper)")
    herbst.add_argument("--out", required=True, metavar="FILE.csv",
                        help="reference table to write (and FILE.json beside it); must not exist, unless --force")
    herbst.add_argument("--force", action="store_true", help="replace FILE.csv and FILE.json if they exist")
    herbst.add_argument("--h0-m", type=float, default=0.0, help="start altitude, m (0 = sea level)")
    herbst.add_argument("--v0-mps", type=float, default=100.0, help="start speed, m/s")
    herbst.add_argument("--final-speed-mps", type=float, default=None,
                        help="paper stage-3 target speed, m/s (default 60)")
    herbst.add_argument("--min-end-speed-mps", type=float, default=None,
                        help="min-time end speed floor, m/s (default 50)")
    herbst.add_argument("--alpha-min-deg", type=float, default=None,
                        help="smallest alpha, deg (-14, the tables' edge; paper with --moment-feasibility -4)")
    herbst.add_argument("--alpha-max-deg", type=float, default=None,
                        help="largest alpha, deg (paper 90, min-time 70)")
    herbst.add_argument("--gamma-max-deg", type=float, default=None,
                        help="largest |gamma|, deg (85; moment-feasible 75: the tracked wind-axis attitude "
                             "is singular in the vertical)")
    herbst.add_argument("--nz-max-g", type=float, default=None,
                        help="largest load factor n_z, g (eq. 5; default 4.3, moment-feasible (min-time's "
                             "default) 3.8: the tracking's margin; the smallest is then -1.5)")
    herbst.add_argument("--intervals", type=int, default=None,
                        help="collocation intervals per stage (paper 20, min-time 40)")
    herbst.add_argument("--mesh-refinements", type=int, default=None,
                        help="collocation: at most this many doublings of the intervals while "
                             "the table leaves a path constraint beyond tolerance (default 2)")
    herbst.add_argument("--trim-constraint", choices=("on", "off"), default=None,
                        help="pitch-trim path constraint (default: on for min-time only)")
    herbst.add_argument("--vector-force", action=argparse.BooleanOptionalAction, default=None,
                        help="thrust vector angles as controls that turn the thrust (eq. 2); "
                             "--no-vector-force holds them at 0 (default: paper on, min-time off)")
    herbst.add_argument("--trim-forces", action=argparse.BooleanOptionalAction, default=None,
                        help="lift and drag of the trimming stabilator in the point-mass forces; "
                             "needs the trim constraint (default: paper off, min-time on)")
    herbst.add_argument("--moment-feasibility", action=argparse.BooleanOptionalAction,
                        default=None,
                        help="moment-feasible reference: pitch trimmable by the stabilator with "
                             "margin, roll and yaw moments of the mu profile attainable, thrust "
                             "along body x, trim forces (default: on for min-time; off for "
                             "paper, the paper's formulation)")
    herbst.add_argument("--moment-margin", type=float, default=None,
                        help="margin of --moment-feasibility: stabilator-range share kept to "
                             "either limit, 1 - largest needed/available roll-yaw (default 0.1)")
    herbst.add_argument("--pitch-accel-fraction", type=float, default=None,
                        help="with --moment-feasibility: the largest share of the pitch authority "
                             "the reference may use to turn alpha (default 0.25)")
    herbst.add_argument("--stage1-target", type=float, nargs=2, default=None,
                        metavar=("V_MPS", "GAMMA_DEG"), help="paper stage-1 target (30 60)")
    herbst.add_argument("--hessian", choices=HESSIANS, default=None,
                        help="IPOPT's Hessian: exact or limited-memory (L-BFGS; default: "
                             "limited-memory when moment-feasible, min-time's default, else exact)")
    herbst.add_argument("--max-iter", type=int, default=3000,
                        help="iteration limit: IPOPT's, or per stage for steepest descent")
    herbst.add_argument("--sd-intervals", type=int, default=None,
                        help=f"steepest descent: RK4 intervals per stage (default {DescentSettings.n_intervals})")
    herbst.add_argument("--dt-s", type=float, default=0.05, help="output time step, s")
    herbst.set_defaults(func=_herbst)

    annotate = sub.add_parser("annotate", help="moment margins of written reference tables",
                              description="Write FILE.margins.csv and the sidecar's "
                                          "moment_margins for each reference FILE.csv.")
    annotate.add_argument("tables", nargs="+", help="reference tables (FILE.csv)")
    annotate.set_defaults(func=_annotate)

    bryson = sub.add_parser("bryson", help="Bryson's minimum-time-to-climb (collocation check)")
    bryson.add_argument("--intervals", type=int, default=40, help="collocation intervals")
    bryson.add_argument("--table", default=None, help="thrust table CSV (default: the one shipped in trajectory/data)")
    bryson.set_defaults(func=_bryson)


# The HerbstConfig field each option sets (dest -> field): the options' bad values are named by
# the option in HerbstConfig.validate's lines (OPTION_NAMES), not by the field
OPTION_FIELDS = {"h0_m": "h0_m", "v0_mps": "v0_mps", "max_iter": "max_iterations",
                 "final_speed_mps": "final_speed_mps", "min_end_speed_mps": "min_end_speed_mps",
                 "intervals": "n_intervals", "vector_force": "vector_force",
                 "mesh_refinements": "mesh_refinements", "trim_forces": "stabilator_trim_forces",
                 "moment_feasibility": "moment_feasibility", "moment_margin": "moment_margin",
                 "hessian": "hessian", "stage1_target": "stage1_target", "trim_constraint": "trim_constraint",
                 "pitch_accel_fraction": "pitch_accel_fraction", "gamma_max_deg": "gamma_max_deg"}
OPTION_NAMES = {**{field: "--" + dest.replace("_", "-") for dest, field in OPTION_FIELDS.items()},
                "lateral_margin": "--moment-margin",     # the lateral margin is the moment margin here
                "alpha_bounds_deg": "--alpha-min-deg/--alpha-max-deg",
                "alpha_bounds_deg[0]": "--alpha-min-deg", "alpha_bounds_deg[1]": "--alpha-max-deg",
                "nz_bounds_g": "--nz-max-g"}


def _config(args: argparse.Namespace) -> HerbstConfig:
    overrides = {field: getattr(args, dest) for dest, field in OPTION_FIELDS.items()
                 if getattr(args, dest) is not None}
    if args.stage1_target is not None:
        overrides["stage1_target"] = tuple(args.stage1_target)
    if args.trim_constraint is not None:
        overrides["trim_constraint"] = args.trim_constraint == "on"
    cfg = HerbstConfig.for_problem(args.problem, **overrides)
    if args.alpha_min_deg is not None:
        cfg = replace(cfg, alpha_bounds_deg=(args.alpha_min_deg, cfg.alpha_bounds_deg[1]))
    if args.alpha_max_deg is not None:
        cfg = replace(cfg, alpha_bounds_deg=(cfg.alpha_bounds_deg[0], args.alpha_max_deg))
    if args.nz_max_g is not None:
        cfg = replace(cfg, nz_bounds_g=(cfg.nz_bounds_g[0], args.nz_max_g))
    cfg.validate("harv optimise herbst", OPTION_NAMES)
    return cfg


def _herbst(args: argparse.Namespace) -> int:
    if args.method not in METHODS:
        raise InputError(f"harv optimise herbst: --method {args.method!r} unknown, expected one of "
                         f"{', '.join(METHODS)}")
    other = next(m for m in METHODS if m != args.method)
    for dest in METHOD_OPTIONS[args.method]:        # the other method's options: refused, not ignored
        if getattr(args, dest) is not None:
            raise InputError(f"harv optimise herbst: --{dest.replace('_', '-')}: an option of --method {other}; "
                             f"--method {args.method} does not use it")
    if args.problem not in PROBLEMS:
        raise InputError(f"harv optimise herbst: --problem {args.problem!r} unknown, expected one of "
                         f"{', '.join(PROBLEMS)}")
    out = Path(args.out)
    if out.suffix != ".csv":
        raise InputError(f"{out}: --out must name a .csv file")
    if not out.parent.is_dir():
        raise InputError(f"{out}: folder {out.parent} does not exist")
    check_out_file(out, args.force)
    check_out_file(sidecar_path(out), args.force, "--out's sidecar")
    check_writable(out.parent, out)     # before the solve, not after it
    if not 0.0 < args.dt_s <= 1.0:
        raise InputError(f"harv optimise herbst: --dt-s {args.dt_s}: expected 0 < dt <= 1")
    cfg = _config(args)
    if args.method == "steepest-descent" and cfg.problem != "paper":
        raise InputError("harv optimise herbst: --method steepest-descent solves --problem paper "
                         "only (the paper's three-stage terminal-cost problem)")
    if args.method == "steepest-descent" and (not cfg.vector_force or cfg.stabilator_trim_forces):
        raise InputError("harv optimise herbst: --method steepest-descent solves the paper's "
                         "formulation only (--vector-force, --no-trim-forces)")
    if args.method == "steepest-descent" and cfg.use_trim_constraint:
        raise InputError("harv optimise herbst: --method steepest-descent does not enforce the pitch-trim "
                         "constraint (it reports it); use --trim-constraint off or the collocation")
    sd_intervals = DescentSettings.n_intervals if args.sd_intervals is None else args.sd_intervals
    if not 4 <= sd_intervals <= 2000:
        raise InputError(f"harv optimise herbst: --sd-intervals {sd_intervals}: expected 4..2000")
    try:
        if args.method == "collocation":
            table, meta, _ = solve_collocation(cfg, load_airframe(), dt_s=args.dt_s)
        else:
            settings = DescentSettings(n_intervals=sd_intervals,
                                       max_iterations=args.max_iter)
            table, meta, _ = solve_steepest_descent(cfg, load_airframe(), args.dt_s, settings)
    except SolverFailure as err:
        print(f"harv: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"harv optimise: interrupted; nothing written to {out}", file=sys.stderr)
        return INTERRUPTED
    write_reference(out, table, meta)
    margins = annotate_reference(out)     # FILE.margins.csv, from the table as written
    cost = meta["cost"]
    print(f"wrote {out} ({len(table)} rows) and {out.with_suffix('.json').name}: "
          f"{meta['solver']['status']}, final time {cost['final_time_s']:.3f} s, "
          f"wall {meta['wall_time_s']['total']:.2f} s")
    print(_margin_line(margins))
    check = meta["dense_check"]
    if len(check["mesh_intervals_per_stage"] or ()) > 1:
        print("mesh refined: " + " -> ".join(map(str, check["mesh_intervals_per_stage"])) +
              " intervals per stage")
    if check["warning"]:
        print(f"harv optimise: warning: {out}: {check['warning']}", file=sys.stderr)
    return 0


def _margin_line(entry: dict) -> str:
    s = entry["summary"]
    return (f"moment margins (per row: FILE.margins.csv): pitch (stabilator) worst "
            f"{s['pitch_stab']['worst']:+.3f} of the range, infeasible "
            f"{100 * s['pitch_stab']['infeasible_fraction']:.1f} % of the time; lateral "
            f"needed/available worst {s['lateral']['worst']:.2f}, infeasible "
            f"{100 * s['lateral']['infeasible_fraction']:.1f} %; pitch acceleration needed/available "
            f"worst {s['pitch_accel']['worst']:.2f}, infeasible {100 * s['pitch_accel']['infeasible_fraction']:.1f} %")


def _annotate(args: argparse.Namespace) -> int:
    airframe = load_airframe()
    for name in args.tables:
        path = Path(name)
        if path.suffix != ".csv":
            raise InputError(f"{path}: expected a reference table FILE.csv")
        entry = annotate_reference(path)
        print(f"{path}: " + _margin_line(entry))
        check = pc.annotate_reference(path, airframe)
        print(f"{path}: path constraints on the table: {pc.describe(check)}")
    return 0


def _bryson(args: argparse.Namespace) -> int:
    path = Path(args.table) if args.table else bryson.default_table_path()
    if not path.is_file():
        raise InputError(f"{path}: thrust table not found")
    if not 2 <= args.intervals <= 1000:
        raise InputError(f"harv optimise bryson: --intervals {args.intervals}: expected 2..1000")
    problem, fit = bryson.problem(bryson.ThrustTable.read(path), n_intervals=args.intervals)
    sol = col.solve(problem)
    if not sol.success:
        print(f"harv: solver failed: {sol.status}", file=sys.stderr)
        return 1
    _, x_sim = col.resimulate(sol.phases[0])
    err = np.max(np.abs(x_sim - sol.phases[0].x), axis=0)
    print(f"t_f = {sol.duration_s:.3f} s (published {bryson.PUBLISHED_TF_S} s, "
          f"{100 * (sol.duration_s / bryson.PUBLISHED_TF_S - 1):+.2f} %), {sol.status}, "
          f"{sol.iterations} iterations, IPOPT {sol.wall_time_s:.2f} s")
    print("re-simulation max |error|: " + ", ".join(
        f"{n} {e:.3g}" for n, e in zip(bryson.STATES, err)))
    print("interpolant fit: " + ", ".join(f"{k} {v:.3g}" for k, v in fit.items()))
    return 0
