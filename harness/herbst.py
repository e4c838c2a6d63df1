"""``harv herbst``: the Herbst study end to end, on embedded defaults.

1. The optimal references are computed again (``trajectory``, collocation) with the settings
   recorded in the sidecars of the references the study's scenarios name, up to ``--jobs`` at a
   time in forked processes.
2. The cases (``runs/herbst/scenarios/*.toml``) are flown, the DI controller in the loop, as one
   batch per variant (``VARIANTS``): with the project's recommended controller and sensor noise
   (``study-harv.toml``, the headline), as the paper sets them (its gains on the HARV's actuator
   rates, ``study.toml``), with ideal actuators, and with gains the actuators can follow.
3. Each run gets its figures (the paper's figs. 2-16); each variant a side-by-side figure of its
   cases; ``summary.csv`` / ``summary.md`` have one row per case and variant, and the paper's
   claims checked for each variant.

Layout of ``--out DIR``: ``spec/herbst/`` (the study folder, copied as a record), ``spec/optimise/``
(the references computed now), ``runs/<variant>/`` (one batch: a folder per case,
``runs/<variant>/0001-<case>/``, numbered in the spec's order), ``summary.csv``, ``summary.md`` (with
the aero file each case flew), ``cases-<variant>.png``. On a terminal, stderr shows the progress of
the references and of each variant's flights. The flights fly the study's own scenario files, so that
their relative paths (aero files, effector tables, ...) mean what they mean to ``harv run``; only
their ``[reference] file`` is replaced by the reference computed now (an override each run's
``meta.json`` and the batch's ``batch.json`` record). A reference must have the JSON sidecar that
``harv optimise`` writes beside it (the study solves that problem again).

``DIR`` must not exist or be empty; ``--force`` removes it first. Ctrl-C stops the study with exit
status 130 and keeps what had finished (the references solved, the runs flown); a rerun then needs
``--force``.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import math
import multiprocessing
import os
import shutil
import signal
import sys
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd

import aircraft
from aircraft.errors import InputError
from aircraft.files import atomic_write, check_out_dir, make_dirs, staged_dir
from aircraft.interrupts import INTERRUPTED
from aircraft.model import load_airframe
from harness import progress, runlog
from harness.batch import BATCH_FILE, expand_spec, run_batch
from trajectory.herbst_problems import NZ_BOUNDS_G
from trajectory.herbst_solve import SolverFailure, solve_collocation
from trajectory.path_constraints import recorded_config
from trajectory.reference import read_reference, sidecar_path, write_reference

STUDY_SPEC = "study.toml"
# (variant, batch spec in the study folder, what it is)
VARIANTS = (
    ("harv", "study-harv.toml", "the recommended controller with its guidance loop, HARV actuators, sensor noise"),
    ("paper", STUDY_SPEC, "the paper's gains on the HARV's actuator rates"),
    ("ideal-actuators", "study-ideal-actuators.toml", "the paper's gains, actuators without rate limits or lag"),
    ("tuned-gains", "study-tuned-gains.toml", "gains 10 / 3 1/s with rate clips, HARV actuators"),
)
BETA_CLAIM_DEG = 1.0           # the paper's conclusion: beta within one degree
# The end state a case must reach to have flown its reference (issue criteria): |error| at most
END_STATE_TOLERANCES = (("heading_error_deg", 5.0, "χ", "°"), ("final_gamma_error_deg", 5.0, "γ", "°"),
                        ("final_v_error_mps", 5.0, "v", " m/s"))

# Summary columns, in order: (name, text for summary.md).
COLUMNS = (
    ("variant", "variant"), ("case", "case"), ("status", "status"), ("manoeuvre_time_s", "time (s)"),
    ("max_abs_beta_deg", "max abs β (deg)"),
    ("rms_alpha_error_deg", "RMS α err (deg)"), ("max_alpha_error_deg", "max α err (deg)"),
    ("rms_mu_error_deg", "RMS μ err (deg)"), ("max_mu_error_deg", "max μ err (deg)"),
    ("nz_min_g", "n_z min"), ("nz_max_g", "n_z max"),
    ("heading_change_deg", "Δχ (deg)"), ("heading_change_ref_deg", "Δχ ref (deg)"),
    ("final_speed_mps", "final v (m/s)"), ("altitude_change_m", "Δh (m)"),
    ("heading_error_deg", "χ err (deg)"), ("final_gamma_error_deg", "final γ err (deg)"),
    ("final_v_error_mps", "final v err (m/s)"),
    ("saturated_stab_s", "sat. stab (s)"), ("saturated_aileron_s", "sat. aileron (s)"),
    ("saturated_rudder_s", "sat. rudder (s)"), ("saturated_tv_pitch_s", "sat. δz (s)"),
    ("saturated_tv_yaw_s", "sat. δy (s)"),
)


NOTES = (
    "- The eq. 26 aileron limit (±24°) binds the paper's δa, the total equivalent aileron (section 4.1): the "
    "aileron and the differential stabilator by their rolling moment, δa + (Cl_dsl δsl + Cl_dsr δsr) / Cl_da. "
    "From α 20° to 60° a degree of differential stabilator rolls 2 to 4 times as hard as a degree of aileron, so "
    "the limit takes most of the roll authority there. `[controller] aileron_limit = \"surface\"` binds the aileron "
    "surface alone instead. The unconstrained case has no limit on it.",
    "- The DI controller tracks α, β and μ; speed and path follow from the forces. The paper-problem "
    "reference uses the thrust vector as a force (pitch vector down to −25°, yaw vector to −20°), as the "
    "paper's formulation does, and its point-mass model has no stabilator lift: the flown aircraft uses the "
    "nozzles for moment and trims with the stabilator, so it turns less (about two thirds of the shortfall "
    "from the nozzles, one third from the stabilator's lift and drag). The minimum-time reference is "
    "optimised without vector force, with the trimming stabilator's lift and drag and moment-feasible "
    "(`vector_force = false`, `stabilator_trim_forces = true`, `moment_feasibility = true` in its sidecar: "
    "it starts at rest and rolls within the lateral authority), and is flown to its heading.",
    "- 'ideal-actuators' removes the rate limits and the lag of every effector (the paper's model has no "
    "actuator dynamics); the allocation then switches between limits from step to step (bang-bang), "
    "visible in the effector figures.",
)


def default_study_dir() -> Path:
    """``runs/herbst`` of the checkout the package runs from."""
    return aircraft.jsbsim_root() / "runs" / "herbst"


def case_metrics(run_dir: Path, variant: str) -> dict:
    """The summary row of one flown case, from its log and meta."""
    meta = runlog.read_meta(run_dir) or {}
    row = {"variant": variant, "case": run_dir.name.split("-", 1)[-1], "status": meta.get("status", "missing"),
           "reason": meta.get("reason") or "", "aero_file": aero_flown(meta),
           "guided": bool(meta.get("scenario", {}).get("guidance", {}).get("enabled"))}
    if not (run_dir / runlog.LOG_NAME).is_file():
        return row
    reference = meta.get("scenario", {}).get("reference", {}).get("file")
    if reference:
        ref_chi = np.degrees(np.unwrap(np.radians(read_reference(reference).data["chi_deg"])))
        row["heading_change_ref_deg"] = float(ref_chi[-1] - ref_chi[0])
    metrics = meta.get("metrics", {})
    row["manoeuvre_time_s"] = metrics.get("duration_s")
    row.update({k: v for k, v in metrics.items() if k in dict(COLUMNS)})
    return row


def aero_flown(meta: dict) -> str | None:
    """The aerodynamics file a run flew: its ``[aircraft] aero``, else the one its aircraft's XML
    names (the aircraft files ``meta.json`` hashes, under ``aero/``); None for a run that never
    started."""
    flown = meta.get("aircraft", {})
    if flown.get("aero_file"):
        return flown["aero_file"]
    own = [path for path in flown.get("files_sha256", {}) if Path(path).parent.name == "aero"]
    return own[0] if own else None


def aero_lines(rows: list[dict]) -> list[str]:
    """One line per aerodynamics file flown, with the cases that flew it."""
    flown: dict[str, list[str]] = {}
    for row in rows:
        flown.setdefault(row.get("aero_file") or "(not flown)", []).append(f"{row['variant']}/{row['case']}")
    if len(flown) == 1:
        return [f"- `{next(iter(flown))}`: every case"]
    return [f"- `{aero}`: {', '.join(cases)}" for aero, cases in flown.items()]


def claims(rows: dict[str, dict]) -> list[str]:
    """The paper's claims for one variant's cases, each stated with what was measured. A claim
    that does not hold is said so plainly; one that cannot be judged (its baseline departed) too."""
    out = []

    def verdict(flag: bool) -> str:
        return "HOLDS" if flag else "DOES NOT HOLD"

    def tracked(row: dict) -> tuple[bool, str]:
        """|beta| <= 1 deg and n_z within eq. 5 over a completed flight (the paper's criterion)."""
        if row.get("status") != "completed":
            return False, f"the run {row.get('status')}: {row.get('reason', '')}"
        beta, lo, hi = row["max_abs_beta_deg"], row["nz_min_g"], row["nz_max_g"]
        ok = beta <= BETA_CLAIM_DEG and NZ_BOUNDS_G[0] <= lo and hi <= NZ_BOUNDS_G[1]
        return ok, (f"max |β| {beta:.2f}°, RMS α/μ error {row['rms_alpha_error_deg']:.2f}°/"
                    f"{row['rms_mu_error_deg']:.2f}°, n_z {lo:.2f}..{hi:.2f} g")

    def change(before: dict, after: dict) -> str:
        """How tracking moved from one completed case to another: max |beta|, RMS alpha and mu errors."""
        parts = []
        for key, name in (("max_abs_beta_deg", "max |β|"), ("rms_alpha_error_deg", "RMS α error"),
                          ("rms_mu_error_deg", "RMS μ error")):
            x, y = before[key], after[key]
            ratio = f" (×{y / x:.1f})" if x > 0 else ""
            parts.append(f"{name} {x:.2f}° → {y:.2f}°{ratio}")
        return ", ".join(parts)

    def reversal(row: dict) -> str:
        if row.get("heading_change_ref_deg") is None or row.get("heading_change_deg") is None:
            return "no heading"
        return f"{row['heading_change_deg']:.0f}° of the reference's {row['heading_change_ref_deg']:.0f}°"

    free, tied = rows.get("paper-unconstrained"), rows.get("paper-constrained")
    remedy, fast = rows.get("paper-roll-vectoring"), rows.get("min-time")
    flyable = rows.get("paper-feasible")
    if free:
        ok, text = tracked(free)
        out.append(f"Unconstrained aileron (daisy chain): |β| ≤ 1° and n_z within eq. 5 over the whole "
                   f"manoeuvre, the paper's measure of tracking: {verdict(ok)} ({text}).")
    if free and tied:
        tied_ok, text = tracked(tied)
        if not tracked(free)[0]:
            out.append(f"Constraining the aileron (eq. 26) takes tracking outside |β| ≤ 1°: CANNOT BE JUDGED, "
                       f"the unconstrained case itself is not tracked (constrained: {text}).")
        else:
            out.append(f"Constraining the aileron (eq. 26) takes tracking outside |β| ≤ 1°: {verdict(not tied_ok)} "
                       f"({text})" + (f". Against the unconstrained case: {change(free, tied)}."
                                      if tied.get("status") == "completed" else "."))
    if remedy:
        ok, text = tracked(remedy)
        both = tied and tied.get("status") == remedy.get("status") == "completed"
        against = f". Against the constrained case: {change(tied, remedy)}" if both else ""
        out.append(f"Roll vectoring with WLS allocation, constrained aileron: |β| ≤ 1° and n_z within eq. 5: "
                   f"{verdict(ok)} ({text}){against}.")
    if fast:
        ok, text = tracked(fast)
        out.append(f"Minimum-time Herbst (WLS, roll vectoring): |β| ≤ 1° and n_z within eq. 5: {verdict(ok)} ({text}).")
    if flyable:
        ok, text = tracked(flyable)
        out.append(f"The paper's stage targets on a moment-feasible reference (WLS, roll vectoring): |β| ≤ 1° and "
                   f"n_z within eq. 5: {verdict(ok)} ({text}).")
    for case, row in rows.items():
        errors = [(row.get(key), tol, name, unit) for key, tol, name, unit in END_STATE_TOLERANCES]
        if any(e is None for e, *_ in errors):
            continue
        reached = row.get("status") == "completed" and all(abs(e) <= tol for e, tol, *_ in errors)
        bounds = ", ".join(f"|{name} error| ≤ {tol:g}{unit}" for _, tol, name, unit in errors)
        measured = ", ".join(f"{name} {e:+.1f}{unit}" for e, _, name, unit in errors)
        how = "the guidance loop closes on γ and χ" if row.get("guided") else \
            "the controller tracks α, β, μ, not the path"
        out.append(f"{case} ends where its reference ends ({bounds}; {how}): {verdict(reached)} "
                   f"({measured}; {reversal(row)}).")
    return out


def _fmt(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.2f}"
    return "" if value is None else str(value)


def reference_lines(optimise_dir: Path) -> list[str]:
    """One line per reference table: what the controller was asked to fly."""
    lines = []
    for table in sorted(optimise_dir.glob("*.csv")):
        if table.name.endswith(".margins.csv"):         # a table's per-row moment margins
            continue
        meta = json.loads(table.with_suffix(".json").read_text())
        ref = pd.read_csv(table)
        chi = np.degrees(np.unwrap(np.radians(ref["chi_deg"].to_numpy())))
        trim = meta.get("constraint_violations", {}).get("pitch_trim", {})
        lines.append(f"- `{table.name}` ({meta['problem']}, {meta['method']}, {meta['solver']['status']}): "
                     f"{ref.time_s.iloc[-1]:.2f} s, Δχ {chi[-1] - chi[0]:.0f}°, v {ref.v_mps.iloc[0]:.0f} → "
                     f"{ref.v_mps.iloc[-1]:.1f} m/s, α up to {ref.alpha_deg.max():.1f}°, h {ref.h_m.min():.0f}.."
                     f"{ref.h_m.max():.0f} m; pitch not trimmable by stabilator + pitch vector for "
                     f"{100 * trim.get('untrimmable_fraction', float('nan')):.0f} % of it")
    return lines


def write_summary(out_dir: Path, rows: list[dict], references: list[str]) -> tuple[Path, Path]:
    """``summary.csv`` (all columns) and ``summary.md`` (table, references, claims)."""
    names = [c for c, _ in COLUMNS] + ["reason", "aero_file"]

    def write_csv(fh) -> None:
        w = csv.DictWriter(fh, fieldnames=names, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in names})

    lines = ["# Herbst study", "", "| " + " | ".join(t for _, t in COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(row.get(c)) for c, _ in COLUMNS) + " |" for row in rows]
    lines += ["", "## References flown", ""] + references
    lines += ["", "## Aerodynamics flown", ""] + aero_lines(rows)
    lines += ["", "## How to read it", "", *NOTES]
    lines += ["", "## The paper's claims", ""]
    for variant, _, text in VARIANTS:
        cases = {r["case"]: r for r in rows if r["variant"] == variant}
        if cases:
            lines += [f"{variant} ({text}):", ""] + [f"- {c}" for c in claims(cases)] + [""]
    atomic_write(out_dir / "summary.csv", write_csv)
    atomic_write(out_dir / "summary.md", lambda fh: fh.write("\n".join(lines) + "\n"))
    return out_dir / "summary.csv", out_dir / "summary.md"


def plot_cases(path: Path, run_dirs: list[Path], title: str) -> Path:
    """Side by side: α and μ against their references, β, and the ground track, every case."""
    from harness.plots import plt, save_png     # matplotlib: loaded only when figures are drawn

    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    for run_dir in run_dirs:
        if not (run_dir / runlog.LOG_NAME).is_file():
            continue
        columns, table = runlog.read_log(run_dir)
        col = {name: table[:, i] for i, name in enumerate(columns)}
        label = run_dir.name.split("-", 1)[-1]
        line, = axes[0, 0].plot(col["time_s"], col["alpha_deg"], label=label)
        axes[0, 0].plot(col["time_s"], col["alpha_ref_deg"], "--", color=line.get_color(), linewidth=0.8)
        axes[0, 1].plot(col["time_s"], col["mu_deg"], color=line.get_color())
        axes[0, 1].plot(col["time_s"], col["mu_ref_deg"], "--", color=line.get_color(), linewidth=0.8)
        axes[1, 0].plot(col["time_s"], col["beta_deg"], color=line.get_color())
        axes[1, 1].plot(col["y_m"], col["x_m"], color=line.get_color())
    labels = (("t (s)", "α (deg), dashed: reference"), ("t (s)", "μ (deg), dashed: reference"),
              ("t (s)", "β (deg)"), ("y (m, east)", "x (m, north)"))
    for ax, (xl, yl) in zip(axes.flat, labels):
        ax.set(xlabel=xl, ylabel=yl)
        ax.grid(True, alpha=0.3)
    for bound in (-BETA_CLAIM_DEG, BETA_CLAIM_DEG):
        axes[1, 0].axhline(bound, color="grey", linestyle=":")
    axes[0, 0].legend()
    fig.suptitle(title)
    fig.tight_layout()
    return save_png(fig, path)


def _references(scenarios: list[Path]) -> dict[Path, str]:
    """{reference file (absolute) -> its name under spec/optimise/}: the references the study's
    scenarios name, relative to each scenario file as ``harv run`` reads them."""
    refs: dict[Path, str] = {}
    for path in scenarios:
        ref = tomllib.loads(path.read_text(encoding="utf-8")).get("reference", {}).get("file")
        if not isinstance(ref, str):
            raise InputError(f"{path}: [reference] file: the study's scenarios fly a reference, found {ref!r}")
        ref_path = (path.parent / ref).resolve()
        clash = [other for other, name in refs.items() if name == ref_path.name and other != ref_path]
        if clash:
            raise InputError(f"{path}: [reference] file: {ref_path} and {clash[0]} have the same name; "
                             f"the study computes each reference afresh under one name")
        if not sidecar_path(ref_path).is_file():
            raise InputError(f"{path}: [reference] file: {ref_path} has no sidecar {sidecar_path(ref_path).name} "
                             f"recording how it was solved")
        refs[ref_path] = ref_path.name
    return refs


def compute_reference(sidecar: Path, out_csv: Path) -> dict:
    """Solve again the problem a reference sidecar records, into ``out_csv`` (+ its sidecar)."""
    try:
        recorded = json.loads(sidecar.read_text(encoding="utf-8"))
        cfg = recorded_config(recorded)
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as err:
        raise InputError(f"{sidecar}: not a reference sidecar harv wrote ({type(err).__name__}: {err})") from None
    if recorded.get("method") != "collocation":
        raise InputError(f"{sidecar}: method {recorded.get('method')!r}: the study recomputes collocation "
                         f"references only")
    cfg.validate(str(sidecar))
    table, meta, _ = solve_collocation(cfg, load_airframe(), dt_s=recorded.get("dt_s", 0.05))
    write_reference(out_csv, table, meta)
    return meta


def _solve_into(job: tuple[Path, Path]) -> dict:
    """``compute_reference`` of (shipped reference, table to write): one reference of the study."""
    shipped, out_csv = job
    return compute_reference(sidecar_path(shipped), out_csv)


def _quiet_on_ctrl_c() -> None:
    """A reference worker's Ctrl-C ends it with status 130 and nothing on stderr (as a
    KeyboardInterrupt, multiprocessing would print the worker's name and a traceback under the
    study's one line): a SystemExit, which unwinds the solve and any half-written file as the
    interrupt did. Ignored where the study was started with it ignored."""
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
        signal.signal(signal.SIGINT, _exit_interrupted)


def _exit_interrupted(signum, frame) -> None:
    raise SystemExit(INTERRUPTED)


def solve_references(references: dict[Path, str], optimise_dir: Path, jobs: int | None) -> None:
    """Solve the study's references again into ``optimise_dir``, up to ``jobs`` at a time in
    forked processes (each solve is one process's arithmetic, so a table is the same bytes either
    way); a line each, in the study's order. A Ctrl-C ends the workers quietly
    (``_quiet_on_ctrl_c``; the pool's exit terminates them) and keeps the references already
    written (each is written whole)."""
    todo = [(shipped, optimise_dir / name) for shipped, name in references.items()]
    n = min(len(todo), jobs or os.cpu_count() or 1)
    with progress.bar(len(todo), "harv herbst: references", "ref") as bar, \
            (multiprocessing.get_context("fork").Pool(n, initializer=_quiet_on_ctrl_c) if n > 1
             else contextlib.nullcontext()) as pool:
        metas = pool.imap(_solve_into, todo) if pool is not None else map(_solve_into, todo)
        for (_, out_csv), meta in zip(todo, metas):
            bar.clear()
            print(f"harv herbst: reference {out_csv.name}: {meta['solver']['status']}, "
                  f"{meta['cost']['final_time_s']:.2f} s manoeuvre, solved in {meta['wall_time_s']['total']:.1f} s")
            bar.update()


def run_study(out_dir: Path, jobs: int | None = None, executor: str = "local",
              study_dir: Path | None = None, force: bool = False) -> list[dict]:
    """Run the whole study into ``out_dir``; returns the summary rows. ``out_dir`` must not hold
    files (``aircraft.files.check_out_dir``) unless ``force``: then it is removed once the study's
    inputs are checked, and the study starts afresh."""
    from harness.plots import plot_run     # matplotlib: loaded only when figures are drawn

    if jobs is not None and jobs < 1:
        raise InputError(f"harv herbst: --jobs {jobs}: expected a positive number of parallel runs")
    study_dir = Path(study_dir or default_study_dir())
    if not study_dir.is_dir():
        raise InputError(f"{study_dir}: --study: not a folder")
    out_dir = Path(out_dir)
    try:
        check_out_dir(out_dir, force)
    except InputError:
        if out_dir.is_dir() and not force:
            raise InputError(f"{out_dir}: already holds files (an earlier study?); --force to replace it, "
                             f"or another --out") from None
        raise
    if Path(study_dir).resolve().is_relative_to(out_dir.resolve()):
        raise InputError(f"{out_dir}: --out holds the study folder {study_dir}")
    scenarios = [Path(r["scenario"]) for _, spec, _ in VARIANTS for r in expand_spec(study_dir / spec)]
    references = _references(scenarios)
    if force and out_dir.is_dir():
        shutil.rmtree(out_dir)
    optimise_dir = out_dir / "spec" / "optimise"
    with staged_dir(out_dir / "spec" / "herbst") as spec_copy:    # a record of the study, as given
        shutil.copytree(study_dir, spec_copy, ignore=shutil.ignore_patterns("out"), dirs_exist_ok=True)
    make_dirs(optimise_dir)
    solve_references(references, optimise_dir, jobs)

    def fresh_reference(scenario: Path) -> dict:
        """The flights read the references computed now; every other path of a scenario is its own."""
        ref = tomllib.loads(scenario.read_text(encoding="utf-8"))["reference"]["file"]
        return {"reference.file": str(optimise_dir.resolve() / references[(scenario.parent / ref).resolve()])}

    rows = []
    for variant, spec, text in VARIANTS:
        runs_dir = out_dir / "runs" / variant
        run_batch(study_dir / spec, runs_dir, jobs=jobs, executor=executor, extra_overrides=fresh_reference,
                  reraise=True, desc=f"harv herbst: {variant}")
        run_dirs = [runs_dir / r["id"] for r in json.loads((runs_dir / BATCH_FILE).read_text())["runs"]]
        for run_dir in run_dirs:
            if (run_dir / runlog.LOG_NAME).is_file():
                plot_run(run_dir)
        rows += [case_metrics(d, variant) for d in run_dirs]
        plot_cases(out_dir / f"cases-{variant}.png", run_dirs, f"{variant}: {text}")
    write_summary(out_dir, rows, reference_lines(optimise_dir))
    return rows


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("herbst", help="the Herbst study: optimal references, closed-loop flights, summary",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="runs/out/herbst", metavar="DIR",
                   help="output folder (default runs/out/herbst): must not exist or be empty, unless --force")
    p.add_argument("--force", action="store_true",
                   help="remove DIR first if it already holds files (an earlier or interrupted study), "
                        "and start afresh")
    p.add_argument("--jobs", type=int, default=None, metavar="N", help="parallel runs (default: CPU cores)")
    p.add_argument("--executor", choices=("local", "dask"), default="local", help="batch executor")
    p.add_argument("--study", default=None, metavar="DIR", help="study folder (default: runs/herbst of the checkout)")
    p.set_defaults(func=_herbst)


def _herbst(args: argparse.Namespace) -> int:
    out = Path(args.out)
    try:
        rows = run_study(out, args.jobs, args.executor, Path(args.study) if args.study else None, args.force)
    except SolverFailure as err:
        print(f"harv herbst: a reference could not be computed: {err}; {out} holds what was done "
              f"(--force to start again)", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"harv herbst: interrupted; {out} holds what had finished (--force to start again)", file=sys.stderr)
        return INTERRUPTED
    print((out / "summary.md").read_text())
    print(f"harv herbst: results in {out} (summary.md, summary.csv, cases-<variant>.png, "
          f"runs/<variant>/0001-<case>/ ...)")
    return 0 if all(r["status"] != "failed" for r in rows) else 1
