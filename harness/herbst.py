"""``harv herbst``: the Herbst study end to end, on embedded defaults.

1. The optimal references are computed again (``trajectory``, collocation) with the settings
   recorded in the sidecars of the references the study's scenarios name.
2. The cases (``runs/herbst/scenarios/*.toml``, listed by ``runs/herbst/study.toml``) are flown
   as one batch, the DI controller in the loop.
3. Each run gets its figures (the paper's figs. 2-16); the study gets a side-by-side figure and
   ``summary.csv`` / ``summary.md`` with one row per case and the paper's claims checked.

Layout of ``--out DIR``: ``spec/herbst/`` (the spec and scenarios, copied), ``spec/optimise/``
(the references computed now; the scenarios name them as ``../../optimise/<file>``), ``runs/``
(the batch: one folder per case), ``summary.csv``, ``summary.md``, ``cases.png``.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import tomllib
from pathlib import Path

import numpy as np

import aircraft
from aircraft.errors import InputError
from harness import runlog

STUDY_SPEC = "study.toml"
BETA_CLAIM_DEG = 1.0           # the paper's conclusion: beta within one degree
NZ_BOUNDS_G = (-2.0, 4.3)      # eq. 5

# Summary columns, in order: (name, text for summary.md).
COLUMNS = (
    ("case", "case"), ("status", "status"), ("manoeuvre_time_s", "time (s)"),
    ("max_abs_beta_deg", "max abs β (deg)"),
    ("rms_alpha_error_deg", "RMS α err (deg)"), ("max_alpha_error_deg", "max α err (deg)"),
    ("rms_mu_error_deg", "RMS μ err (deg)"), ("max_mu_error_deg", "max μ err (deg)"),
    ("nz_min_g", "n_z min"), ("nz_max_g", "n_z max"),
    ("heading_change_deg", "Δχ (deg)"), ("final_speed_mps", "final v (m/s)"), ("altitude_change_m", "Δh (m)"),
    ("saturated_stab_s", "sat. stab (s)"), ("saturated_aileron_s", "sat. aileron (s)"),
    ("saturated_rudder_s", "sat. rudder (s)"), ("saturated_tv_pitch_s", "sat. δz (s)"),
    ("saturated_tv_yaw_s", "sat. δy (s)"),
)


def default_study_dir() -> Path:
    """``runs/herbst`` of the checkout the package runs from."""
    return aircraft.jsbsim_root() / "runs" / "herbst"


def _wrap_deg(x: np.ndarray) -> np.ndarray:
    return (x + 180.0) % 360.0 - 180.0


def case_metrics(run_dir: Path) -> dict:
    """The summary row of one flown case, from its log and meta."""
    meta = runlog.read_meta(run_dir) or {}
    row = {"case": run_dir.name.split("-", 1)[-1], "status": meta.get("status", "missing"),
           "reason": meta.get("reason") or ""}
    if not (run_dir / runlog.LOG_NAME).is_file():
        return row
    columns, table = runlog.read_log(run_dir)
    col = {name: table[:, i] for i, name in enumerate(columns)}
    chi = np.degrees(np.unwrap(np.radians(col["chi_deg"])))
    row.update({
        "manoeuvre_time_s": float(col["time_s"][-1]),
        "max_alpha_error_deg": float(np.nanmax(np.abs(col["alpha_deg"] - col["alpha_ref_deg"]))),
        "max_mu_error_deg": float(np.nanmax(np.abs(_wrap_deg(col["mu_deg"] - col["mu_ref_deg"])))),
        "heading_change_deg": float(chi[-1] - chi[0]),
        "final_speed_mps": float(col["v_mps"][-1]),
        "altitude_change_m": float(col["h_m"][-1] - col["h_m"][0]),
    })
    row.update({k: v for k, v in meta.get("metrics", {}).items() if k in dict(COLUMNS)})
    return row


def claims(rows: dict[str, dict]) -> list[str]:
    """The paper's claims, each stated with what this study measured; a claim that does not hold
    is said to fail, plainly."""
    out = []

    def held(flag: bool) -> str:
        return "HOLDS" if flag else "DOES NOT HOLD"

    def beta_and_nz(row: dict) -> tuple[bool, str]:
        beta, lo, hi = row.get("max_abs_beta_deg"), row.get("nz_min_g"), row.get("nz_max_g")
        if row.get("status") != "completed" or beta is None:
            return False, f"the run {row.get('status')}: {row.get('reason', '')}"
        ok = beta <= BETA_CLAIM_DEG and NZ_BOUNDS_G[0] <= lo and hi <= NZ_BOUNDS_G[1]
        return ok, f"max |β| {beta:.2f}°, n_z {lo:.2f}..{hi:.2f} g"

    free = rows.get("paper-unconstrained")
    if free:
        ok, text = beta_and_nz(free)
        out.append(f"Unconstrained aileron tracks α, β, μ with |β| ≤ 1° and n_z within eq. 5: {held(ok)} ({text}).")
    tied = rows.get("paper-constrained")
    if free and tied:
        def worse(key):
            a, b = free.get(key), tied.get(key)
            return f"{key} {a:.2f} → {b:.2f}" if a is not None and b is not None else f"{key} n/a"
        degraded = (tied.get("status") != "completed"
                    or (tied.get("max_abs_beta_deg") or 0) > (free.get("max_abs_beta_deg") or 0))
        out.append(f"Constraining the aileron (eq. 26) with the daisy chain degrades tracking: {held(degraded)} "
                   f"({worse('max_abs_beta_deg')}, {worse('rms_alpha_error_deg')}, {worse('rms_mu_error_deg')};"
                   f" status {tied.get('status')}).")
    remedy = rows.get("paper-roll-vectoring")
    if remedy:
        ok, text = beta_and_nz(remedy)
        gain = ""
        if tied and tied.get("max_abs_beta_deg") and remedy.get("max_abs_beta_deg") is not None:
            gain = f"; max |β| {tied['max_abs_beta_deg']:.2f}° → {remedy['max_abs_beta_deg']:.2f}°"
        out.append(f"Roll vectoring with WLS removes the degradation (|β| ≤ 1° again): {held(ok)} ({text}{gain}).")
    fast = rows.get("min-time")
    if fast:
        ok, text = beta_and_nz(fast)
        out.append(f"The minimum-time Herbst is flown with |β| ≤ 1° and n_z within eq. 5: {held(ok)} ({text}; "
                   f"Δχ {fast.get('heading_change_deg', float('nan')):.0f}° in {fast.get('manoeuvre_time_s', float('nan')):.1f} s).")
    return out


def _fmt(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.2f}"
    return "" if value is None else str(value)


def write_summary(out_dir: Path, rows: list[dict]) -> tuple[Path, Path]:
    """``summary.csv`` (all columns) and ``summary.md`` (table and claims)."""
    names = [c for c, _ in COLUMNS] + ["reason"]

    def write_csv(fh) -> None:
        w = csv.DictWriter(fh, fieldnames=names, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in names})

    lines = ["# Herbst study", "", "| " + " | ".join(t for _, t in COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(row.get(c)) for c, _ in COLUMNS) + " |" for row in rows]
    lines += ["", "## The paper's claims", ""] + [f"- {c}" for c in claims({r["case"]: r for r in rows})]
    runlog.atomic_write(out_dir / "summary.csv", write_csv)
    runlog.atomic_write(out_dir / "summary.md", lambda fh: fh.write("\n".join(lines) + "\n"))
    return out_dir / "summary.csv", out_dir / "summary.md"


def plot_cases(out_dir: Path, run_dirs: list[Path]) -> Path:
    """Side by side: α and μ against their references, β, and the ground track, every case."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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
    for ax, (xl, yl) in zip(axes.flat, (("t (s)", "α (deg), dashed: reference"), ("t (s)", "μ (deg), dashed: reference"),
                                        ("t (s)", "β (deg)"), ("y (m, east)", "x (m, north)"))):
        ax.set(xlabel=xl, ylabel=yl)
        ax.grid(True, alpha=0.3)
    for bound in (-BETA_CLAIM_DEG, BETA_CLAIM_DEG):
        axes[1, 0].axhline(bound, color="grey", linestyle=":")
    axes[0, 0].legend()
    fig.tight_layout()
    path = out_dir / "cases.png"
    tmp = path.with_name(".cases.png.tmp")
    fig.savefig(tmp, format="png", dpi=100)
    plt.close(fig)
    tmp.replace(path)
    return path


def _reference_files(scenarios: list[Path]) -> list[str]:
    names = []
    for path in scenarios:
        ref = tomllib.loads(path.read_text()).get("reference", {}).get("file")
        if ref is None or Path(ref).parent != Path("../../optimise"):
            raise InputError(f"{path}: [reference] file: the study's scenarios name their reference as "
                             f"'../../optimise/<file>.csv', found {ref!r}")
        names.append(Path(ref).name)
    return sorted(set(names))


def compute_reference(sidecar: Path, out_csv: Path) -> dict:
    """Solve again the problem a reference sidecar records, into ``out_csv`` (+ its sidecar)."""
    from aircraft.model import load_airframe
    from trajectory.herbst_problems import HerbstConfig
    from trajectory.herbst_solve import solve_collocation
    from trajectory.reference import write_reference

    recorded = json.loads(sidecar.read_text())
    config = {k: tuple(v) if isinstance(v, list) else v for k, v in recorded["config"].items()}
    cfg = HerbstConfig.for_problem(config.pop("problem"), **config)
    cfg.validate(str(sidecar))
    table, meta, _ = solve_collocation(cfg, load_airframe(), dt_s=recorded.get("dt_s", 0.05))
    write_reference(out_csv, table, meta)
    return meta


def run_study(out_dir: Path, jobs: int | None = None, executor: str = "local",
              study_dir: Path | None = None) -> list[dict]:
    """Run the whole study into ``out_dir``; returns the summary rows."""
    from harness.batch import expand_spec, run_batch
    from harness.plots import plot_run

    study_dir = Path(study_dir or default_study_dir())
    spec = study_dir / STUDY_SPEC
    out_dir = Path(out_dir)
    if (out_dir / "runs").exists():
        raise InputError(f"{out_dir}: already holds a study; give a new --out")
    scenarios = [Path(r["scenario"]) for r in expand_spec(spec)]
    references = _reference_files(scenarios)
    spec_copy = out_dir / "spec" / "herbst"
    shutil.copytree(study_dir, spec_copy, ignore=shutil.ignore_patterns("out"))
    (out_dir / "spec" / "optimise").mkdir()
    for name in references:
        shipped = (scenarios[0].parent / "../../optimise" / name).resolve()
        meta = compute_reference(shipped.with_suffix(".json"), out_dir / "spec" / "optimise" / name)
        print(f"harv herbst: reference {name}: {meta['solver']['status']}, "
              f"{meta['cost']['final_time_s']:.2f} s manoeuvre, solved in {meta['wall_time_s']['total']:.1f} s")
    run_batch(spec_copy / STUDY_SPEC, out_dir / "runs", jobs=jobs, executor=executor)
    run_dirs = [out_dir / "runs" / r["id"] for r in expand_spec(spec_copy / STUDY_SPEC)]
    for run_dir in run_dirs:
        if (run_dir / runlog.LOG_NAME).is_file():
            plot_run(run_dir)
    rows = [case_metrics(d) for d in run_dirs]
    write_summary(out_dir, rows)
    plot_cases(out_dir, run_dirs)
    return rows


def register(subparsers) -> None:
    p = subparsers.add_parser("herbst", help="the Herbst study: optimal references, closed-loop flights, summary",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="runs/out/herbst", metavar="DIR", help="output folder (default runs/out/herbst)")
    p.add_argument("--jobs", type=int, default=None, metavar="N", help="parallel runs (default: CPU cores)")
    p.add_argument("--executor", choices=("local", "dask"), default="local", help="batch executor")
    p.add_argument("--study", default=None, metavar="DIR", help="study folder (default: runs/herbst of the checkout)")
    p.set_defaults(func=_herbst)


def _herbst(args) -> int:
    out = Path(args.out)
    rows = run_study(out, args.jobs, args.executor, Path(args.study) if args.study else None)
    print((out / "summary.md").read_text())
    print(f"harv herbst: results in {out} (summary.md, summary.csv, cases.png, runs/<case>/)")
    return 0 if all(r["status"] != "failed" for r in rows) else 1
