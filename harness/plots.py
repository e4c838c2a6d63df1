"""``harv plot DIR``: a run's time histories as the paper's figures 2-16, PNG, reference overlaid.

fig02 α, fig03 μ, fig04 β, fig05 v, fig06 χ, fig07 γ, fig08 h versus x, fig09 y versus x,
fig10 3-D path, fig11 δa (with the differential stabilator and the total
equivalent aileron when logged), fig12 δr, fig13 δe, fig14 δy (yaw vector), fig15 δz (pitch vector),
fig16 n_z with the eq. 5 bounds, and fig17 every effector's position from the aircraft's effector
table (``aircraft.effectors``). The paper's effector figures (11-15) are the HARV's and are drawn
when the log has their columns; the reference is drawn where the log or its table has it. Each
file is drawn to a temporary name and renamed.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the Agg backend)
import numpy as np  # noqa: E402

from aircraft.effectors import read_effectors  # noqa: E402
from aircraft.errors import InputError  # noqa: E402
from aircraft.files import atomic_write  # noqa: E402
from harness import runlog  # noqa: E402
from trajectory.herbst_problems import NZ_BOUNDS_G  # noqa: E402
from trajectory.reference import read_reference  # noqa: E402

if TYPE_CHECKING:
    from matplotlib.figure import Figure

# (file stem, y column, y label, logged reference column, reference-table column), against time.
TIME_FIGURES = (
    ("fig02_alpha", "alpha_deg", "α (deg)", "alpha_ref_deg", None),
    ("fig03_mu", "mu_deg", "μ (deg)", "mu_ref_deg", None),
    ("fig04_beta", "beta_deg", "β (deg)", "beta_ref_deg", None),
    ("fig05_v", "v_mps", "v (m/s)", None, "v_mps"),
    ("fig06_chi", "chi_deg", "χ (deg)", None, "chi_deg"),
    ("fig07_gamma", "gamma_deg", "γ (deg)", None, "gamma_deg"),
    ("fig11_da", "da_deg", "δa (deg)", None, None),
    ("fig12_dr", "dr_deg", "δr (deg)", None, None),
    ("fig13_de", "de_deg", "δe (deg)", None, None),
    ("fig14_dy", "tv_yaw_deg", "δy, yaw vector (deg)", None, "tv_yaw_deg"),
    ("fig15_dz", "tv_pitch_deg", "δz, pitch vector (deg)", None, "tv_pitch_deg"),
    ("fig16_nz", "nz_g", "n_z (g)", None, "nz_g"),
)
# more lines on a figure, drawn when the log has them: the paper's delta_a is the total equivalent
# aileron (section 4.1), which a constrained aileron limits (eq. 26)
COMPANIONS = {"fig11_da": (("dsd_deg", "differential stabilator"),
                           ("aileron_equiv_cmd_deg", "total equivalent aileron (commanded)"))}
WRAPPED = ("mu_deg", "mu_ref_deg", "chi_deg")   # drawn unwrapped, without ±180° jumps
EFFECTOR_FIGURES = ("fig11_da", "fig12_dr", "fig13_de", "fig14_dy", "fig15_dz")   # the HARV's, if logged
REQUIRED = ("time_s", "x_m", "y_m", "h_m", *(f[1] for f in TIME_FIGURES if f[0] not in EFFECTOR_FIGURES))


def save_png(fig: Figure, path: Path) -> Path:
    """Write ``fig`` to ``path`` as PNG (whole or not at all) and close it."""
    try:
        return atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=100), binary=True)
    finally:
        plt.close(fig)


def plot_run(run_dir: Path, out_dir: Path | None = None) -> list[Path]:
    """Draw the figures of the run in ``run_dir`` into ``out_dir`` (default: ``run_dir``)."""
    run_dir = Path(run_dir)
    if not (run_dir / runlog.LOG_NAME).is_file():
        raise InputError(f"{run_dir / runlog.LOG_NAME}: run log not found")
    columns, table = runlog.read_log(run_dir)
    col = {name: table[:, i] for i, name in enumerate(columns)}
    missing = [c for c in REQUIRED if c not in col]
    if missing:
        raise InputError(f"{run_dir / runlog.LOG_NAME}: line 1: missing column {missing[0]}")
    meta = runlog.read_meta(run_dir) or {}
    ref = _reference_table(meta)
    for name in WRAPPED:
        if name in col:
            col[name] = _unwrap_deg(col[name])
    if ref is not None:
        ref["chi_deg"] = _unwrap_deg(ref["chi_deg"])
    title = f"{run_dir.name}: {meta.get('status', '?')}"
    out_dir = Path(out_dir) if out_dir else run_dir
    out_dir.mkdir(parents=True, exist_ok=True)
    t = col["time_s"]
    written = []
    for stem, name, label, logged_ref, table_ref in TIME_FIGURES:
        if name not in col:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(t, col[name], label="flown" if stem not in COMPANIONS else "aileron surface")
        for extra, extra_label in COMPANIONS.get(stem, ()):
            if extra in col:
                ax.plot(t, col[extra], label=extra_label)
        if logged_ref in col and np.isfinite(col[logged_ref]).any():
            ax.plot(t, col[logged_ref], "--", label="reference")
        elif table_ref is not None and ref is not None:
            ax.plot(ref["time_s"], ref[table_ref], "--", label="reference")
        if name == "nz_g":
            for bound in NZ_BOUNDS_G:
                ax.axhline(bound, color="grey", linestyle=":", linewidth=1)
        ax.set(xlabel="t (s)", ylabel=label, title=title)
        ax.grid(True, alpha=0.3)
        if len(ax.get_lines()) > 1:
            ax.legend()
        written.append(save_png(fig, out_dir / f"{stem}.png"))
    # the reference path is drawn from the flown start point (a scenario may start it elsewhere)
    path_ref = None if ref is None else {k: ref[k] - ref[k][0] + col[k][0] for k in ("x_m", "y_m", "h_m")}
    for stem, y, label in (("fig08_h_vs_x", "h_m", "h (m)"), ("fig09_y_vs_x", "y_m", "y (m)")):
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(col["x_m"], col[y], label="flown")
        if path_ref is not None:
            ax.plot(path_ref["x_m"], path_ref[y], "--", label="reference (from the flown start)")
            ax.legend()
        ax.set(xlabel="x (m)", ylabel=label, title=title)
        ax.grid(True, alpha=0.3)
        written.append(save_png(fig, out_dir / f"{stem}.png"))
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(col["x_m"], col["y_m"], col["h_m"], label="flown")
    if path_ref is not None:
        ax.plot(path_ref["x_m"], path_ref["y_m"], path_ref["h_m"], "--", label="reference (from the flown start)")
        ax.legend()
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="h (m)", title=title)
    written.append(save_png(fig, out_dir / "fig10_path3d.png"))
    effectors = _effectors_logged(meta, col)
    if effectors:
        fig, axes = plt.subplots(len(effectors), 1, figsize=(7, 1.6 * len(effectors) + 1), sharex=True, squeeze=False)
        for ax, effector in zip(axes[:, 0], effectors):
            ax.plot(t, col[effector.column])
            ax.set(ylabel=f"{effector.name}\n(deg)")
            ax.grid(True, alpha=0.3)
        axes[0, 0].set(title=f"{title}: effector positions")
        axes[-1, 0].set(xlabel="t (s)")
        fig.tight_layout()
        written.append(save_png(fig, out_dir / "fig17_effectors.png"))
    return sorted(written)


def _effectors_logged(meta: dict, col: dict) -> list:
    """The effectors of the run's aircraft (its effector table, named in meta.json) that the log has."""
    file = meta.get("aircraft", {}).get("effectors_file")
    if not file or not Path(file).is_file():
        return []
    return [e for e in read_effectors(file).effectors if e.column in col]


def _unwrap_deg(x: np.ndarray) -> np.ndarray:
    ok = np.isfinite(x)
    out = x.copy()
    out[ok] = np.degrees(np.unwrap(np.radians(x[ok])))
    return out


def _reference_table(meta: dict) -> dict | None:
    """The run's reference table columns (``trajectory.reference``), if it had one and it is there."""
    file = meta.get("scenario", {}).get("reference", {}).get("file")
    if not file or not Path(file).is_file():
        return None
    return {k: v.copy() for k, v in read_reference(file).data.items()}
