"""``harv report BATCH_DIR``: a robustness campaign's ``report.md`` and figures.

A run succeeds when it completes with |heading error| <= 10 deg and max |beta| <= 3 deg (issue 8's
end-state test: the heading of the reference's end, ``harness.metrics.heading_error_deg``). Runs are
grouped into conditions by their scenario and the overrides that vary across the batch, the seed
aside (a condition's seeds are its Monte Carlo). The report gives the success rate per condition,
the worst runs, and envelope figures: |heading error| and max |beta| against each numeric key that
varies (onset time, severity, fraction), the bounds drawn in; for a batch that varies only the
seed, their distributions.
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

from aircraft.errors import InputError
from aircraft.files import atomic_write
from harness.batch import BATCH_FILE

HEADING_BOUND_DEG = 10.0
BETA_BOUND_DEG = 3.0
SEED_KEY = "simulation.seed"
REPORT_FILE = "report.md"


def success(meta: dict) -> tuple[bool, str]:
    """Whether a run meets the bounds, and why not."""
    if meta.get("status") != "completed":
        return False, f"{meta.get('status')}: {meta.get('reason', '')}"
    metrics = meta.get("metrics", {})
    heading, beta = metrics.get("heading_error_deg"), metrics.get("max_abs_beta_deg")
    if heading is None or beta is None:
        return False, "no heading error or beta in the metrics"
    if abs(heading) > HEADING_BOUND_DEG:
        return False, f"|heading error| {abs(heading):.1f} deg > {HEADING_BOUND_DEG:g}"
    if beta > BETA_BOUND_DEG:
        return False, f"max |beta| {beta:.2f} deg > {BETA_BOUND_DEG:g}"
    return True, ""


def _cell(text: object) -> str:
    """Text for a markdown table cell (its own pipes escaped)."""
    return str(text).replace("|", "\\|")


def _fault_label(faults: list) -> str:
    parts = []
    for f in faults:
        what = f.get("effector", f"engine {f.get('engine')}")
        fraction = f" {f['fraction']:g}" if "fraction" in f else ""
        known = "known" if f.get("known") else "unknown"
        parts.append(f"{what} {f.get('kind')}{fraction} @{f.get('at_s', 0):g}s {known}")
    return " + ".join(parts) or "healthy"


def _condition(run: dict, varying: list[str]) -> str:
    label = [Path(run["scenario"]).stem]
    overrides = run["overrides"]
    fault_keys = [k for k in varying if k == "faults" or k.startswith("faults.")]
    if fault_keys:
        label.append(_fault_label(run["meta"].get("scenario", {}).get("faults", [])))
    label += [f"{k}={overrides[k]}" for k in varying if k in overrides and k not in fault_keys]
    return ", ".join(label)


def load_runs(batch_dir: Path) -> tuple[list[dict], int]:
    """The batch's finished runs with their meta.json (failed runs too) and how many it plans;
    InputError for a folder that is not a batch."""
    try:
        runs = json.loads((batch_dir / BATCH_FILE).read_text())["runs"]
    except FileNotFoundError:
        raise InputError(f"{batch_dir}: not a batch folder (no {BATCH_FILE})") from None
    except (json.JSONDecodeError, KeyError):
        raise InputError(f"{batch_dir / BATCH_FILE}: not a batch run list") from None
    out = []
    for run in runs:
        path = batch_dir / run["id"] / "meta.json"
        if path.is_file():
            try:
                meta = json.loads(path.read_text())
            except (json.JSONDecodeError, UnicodeDecodeError) as err:
                raise InputError(f"{path}: not a run's meta.json ({err})") from None
            if not isinstance(meta, dict):
                raise InputError(f"{path}: not a run's meta.json (a JSON {type(meta).__name__}, not an object)")
            out.append({**run, "meta": meta})
    if not out:
        raise InputError(f"{batch_dir}: no finished runs to report on")
    return out, len(runs)


def _varying(runs: list[dict]) -> list[str]:
    keys = list(dict.fromkeys(k for r in runs for k in r["overrides"]))
    return [k for k in keys if k != SEED_KEY
            and len({json.dumps(r["overrides"].get(k), sort_keys=True) for r in runs}) > 1]


def _onset(run: dict) -> float | None:
    faults = run["meta"].get("scenario", {}).get("faults", [])
    return min(f["at_s"] for f in faults) if faults else None


def write_report(batch_dir: str | Path) -> Path:
    """Write ``report.md`` and ``report-*.png`` into the batch folder; returns the report's path."""
    batch_dir = Path(batch_dir)
    runs, planned = load_runs(batch_dir)
    missing = planned - len(runs)         # an interrupted batch: runs without a meta.json yet
    varying = _varying(runs)
    for run in runs:
        run["ok"], run["why"] = success(run["meta"])
        run["condition"] = _condition(run, varying)
        m = run["meta"].get("metrics", {})
        run["heading"] = abs(m["heading_error_deg"]) if m.get("heading_error_deg") is not None else math.nan
        run["beta"] = m["max_abs_beta_deg"] if m.get("max_abs_beta_deg") is not None else math.nan
    conditions: dict[str, list[dict]] = {}
    for run in runs:
        conditions.setdefault(run["condition"], []).append(run)
    figures = _figures(batch_dir, runs, varying)

    def write(fh: io.TextIOBase) -> None:
        fh.write(f"# Robustness report: {batch_dir.name}\n\n")
        unfinished = f" ({missing} planned runs not finished: `harv batch --resume` flies them)" if missing else ""
        fh.write(f"{len(runs)} runs{unfinished}. Success: completed, |heading error| <= {HEADING_BOUND_DEG:g} deg and "
                 f"max |beta| <= {BETA_BOUND_DEG:g} deg.\n\n## Success rate per condition\n\n")
        fh.write("| condition | runs | success | worst abs heading error (deg) | worst max abs beta (deg) | "
                 "why not (first) |\n|---|---|---|---|---|---|\n")
        for name, group in conditions.items():
            n_ok = sum(r["ok"] for r in group)
            why = next((r["why"] for r in group if not r["ok"]), "")
            fh.write(f"| {_cell(name)} | {len(group)} | {n_ok}/{len(group)} ({100 * n_ok / len(group):.0f} %) | "
                     f"{max(r['heading'] for r in group):.2f} | {max(r['beta'] for r in group):.2f} | {_cell(why)} |\n")
        fh.write("\n## Worst runs\n\n| run | condition | seed | status | abs heading error (deg) | "
                 "max abs beta (deg) | why |\n|---|---|---|---|---|---|---|\n")

        def badness(r: dict) -> float:
            if r["meta"].get("status") != "completed":
                return math.inf
            return max(r["heading"] / HEADING_BOUND_DEG, r["beta"] / BETA_BOUND_DEG)

        for r in sorted(runs, key=badness, reverse=True)[:10]:
            fh.write(f"| {r['id']} | {_cell(r['condition'])} | {r['overrides'].get(SEED_KEY, '')} | "
                     f"{r['meta'].get('status')} | {r['heading']:.2f} | {r['beta']:.2f} | {_cell(r['why'])} |\n")
        if figures:
            fh.write("\n## Envelopes\n\n")
            fh.write("".join(f"![{f.stem}]({f.name})\n\n" for f in figures))

    path = batch_dir / REPORT_FILE
    atomic_write(path, write)
    return path


def _figures(batch_dir: Path, runs: list[dict], varying: list[str]) -> list[Path]:
    """|heading error| and max |beta| against each numeric varying key (and the faults' onset)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axes: dict[str, list[float | None]] = {}
    for key in varying:
        values = [r["overrides"].get(key) for r in runs]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            axes[key] = values
    onsets = [_onset(r) for r in runs]
    if "faults.at_s" not in axes and len({o for o in onsets if o is not None}) > 1:
        axes["fault onset_s"] = onsets
    written = []
    if not axes:        # a Monte Carlo over seeds: the distributions
        fig, (ax_h, ax_b) = plt.subplots(1, 2, figsize=(10, 4))
        for ax, key in ((ax_h, "heading"), (ax_b, "beta")):
            values = [r[key] for r in runs if math.isfinite(r[key])]
            if values:          # a batch without references (or all failed) has no heading to draw
                ax.hist(values, bins=30)
        ax_h.axvline(HEADING_BOUND_DEG, color="k", ls="--", lw=0.8)
        ax_b.axvline(BETA_BOUND_DEG, color="k", ls="--", lw=0.8)
        ax_h.set(xlabel="|heading error| (deg)", ylabel="runs")
        ax_b.set(xlabel="max |beta| (deg)", ylabel="runs")
        fig.tight_layout()
        written.append(_save(batch_dir / "report-distribution.png", fig, plt))
    for key, xs in axes.items():
        fig, (ax_h, ax_b) = plt.subplots(1, 2, figsize=(10, 4))
        for group in dict.fromkeys(map(_series, runs)):
            for ok, marker in ((True, "o"), (False, "x")):
                pts = [(x, r) for x, r in zip(xs, runs) if x is not None and r["ok"] == ok and _series(r) == group]
                if pts:
                    label = f"{group} ({'success' if ok else 'fails'})"
                    ax_h.plot([x for x, _ in pts], [r["heading"] for _, r in pts], marker, label=label, alpha=0.7)
                    ax_b.plot([x for x, _ in pts], [r["beta"] for _, r in pts], marker, label=label, alpha=0.7)
        ax_h.axhline(HEADING_BOUND_DEG, color="k", ls="--", lw=0.8)
        ax_b.axhline(BETA_BOUND_DEG, color="k", ls="--", lw=0.8)
        for ax, name in ((ax_h, "|heading error| (deg)"), (ax_b, "max |beta| (deg)")):
            ax.set_yscale("symlog", linthresh=1.0)
            ax.set(xlabel=key, ylabel=name, ylim=(0.0, None))
        ax_b.legend(fontsize=7)
        fig.tight_layout()
        written.append(_save(batch_dir / f"report-{key.replace('.', '-').replace(' ', '-')}.png", fig, plt))
    return written


def _series(run: dict) -> str:
    """A figure's series: the scenario, and the controller type when the batch sets it."""
    ctype = run["overrides"].get("controller.type")
    return Path(run["scenario"]).stem + (f" {ctype}" if ctype else "")


def _save(path: Path, fig, plt) -> Path:
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=90), binary=True)
    plt.close(fig)
    return path
