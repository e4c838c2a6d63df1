"""``harv compare``: every run row against the golden log, non-finite values, status and reason,
boundaries of the tolerance, end times, exit codes 0 / 1 / 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aircraft.errors import InputError
from harness.compare import compare, write_golden

TOLERANCES = """
[channels.alpha_deg]
abs = 0.1   # deg
[channels.beta_deg]
abs = 0.25  # deg (a power of two: a difference can sit exactly on it)
[channels.v_mps]
abs = 0.0
rel = 0.01  # 1 % of the golden speed
[channels.chi_deg]
abs = 0.5
wrap = 360.0
"""
RATE_HZ = 120.0


def make_run(folder: Path, t_end: float = 2.0, status: str = "completed", reason: str = "", **offsets) -> Path:
    """A 120 Hz run (log.csv, meta.json); ``name=(t0, delta[, t1])`` adds delta from t0 (to t1)."""
    t = np.arange(0.0, t_end + 1e-9, 1.0 / RATE_HZ)
    log = pd.DataFrame({"time_s": t, "alpha_deg": 10 + np.sin(t), "v_mps": 100 - 5 * t,
                        "chi_deg": 179.9 + 0 * t, "beta_deg": 0 * t})
    for name, (t0, delta, *t1) in offsets.items():
        log.loc[(log.time_s >= t0) & (log.time_s <= (t1[0] if t1 else np.inf)), name] += delta
    folder.mkdir(parents=True, exist_ok=True)
    log.to_csv(folder / "log.csv", index=False)
    (folder / "meta.json").write_text(json.dumps({"status": status, "reason": reason, "rate_hz": RATE_HZ}))
    return folder


def set_rows(run: Path, name: str, rows, value) -> Path:
    """Set ``name`` to ``value`` on the data ``rows`` of ``run/log.csv`` (written back exactly)."""
    log = pd.read_csv(run / "log.csv")
    log.loc[list(rows), name] = value
    log.to_csv(run / "log.csv", index=False)
    return run


def channel(result, name):
    return next(c for c in result.channels if c.channel == name)


def harv(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True)


@pytest.fixture
def golden(tmp_path):
    return write_golden(make_run(tmp_path / "ref"), tmp_path / "golden", TOLERANCES, every_s=0.1)


def test_golden_log_is_decimated_to_the_named_channels_with_its_last_row_status_and_bounds(tmp_path):
    golden = write_golden(make_run(tmp_path / "ref", t_end=2.03, status="departed", reason="t=2.03 s: why"),
                          tmp_path / "golden", TOLERANCES, every_s=0.1)
    log = pd.read_csv(golden / "log.csv")
    assert list(log.columns) == ["time_s", "alpha_deg", "beta_deg", "v_mps", "chi_deg"]
    assert np.diff(log.time_s.to_numpy()[:-1]) == pytest.approx(0.1, abs=1e-9)
    assert log.time_s.iloc[-1] == pytest.approx(2.025, abs=1e-9)  # the reference's last row, kept
    assert json.loads((golden / "meta.json").read_text()) == {"status": "departed", "reason": "t=2.03 s: why",
                                                             "rate_hz": RATE_HZ, "every_s": 0.1}
    bounds = pd.read_csv(golden / "interp_bound.csv")
    assert list(bounds.columns) == ["t_from_s", "t_to_s", "alpha_deg", "beta_deg", "v_mps", "chi_deg"]
    assert (bounds.t_from_s.to_numpy()[1:] == bounds.t_to_s.to_numpy()[:-1]).all() and len(bounds) == len(log) - 1
    # sin(t) bends between the 10 Hz rows by at most 0.1**2 / 8 = 0.00125 deg (0.0013 rounded up);
    # a constant and a line not at all
    assert 0.0012 <= bounds.alpha_deg.max() <= 0.0013
    assert (bounds.beta_deg == 0).all() and bounds.v_mps.max() < 1e-9 and bounds.chi_deg.max() < 1e-9


def test_identical_run_is_within_tolerance_and_exits_0(tmp_path, golden):
    result = harv("compare", str(make_run(tmp_path / "run")), str(golden))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "within tolerance" in result.stdout and "status: completed, as in the golden" in result.stdout


def test_a_step_outside_tolerance_is_found_with_its_time_and_exits_1(tmp_path, golden):
    run = make_run(tmp_path / "run", alpha_deg=(1.25, 0.3, 1.35))
    result = compare(run, golden)
    alpha = channel(result, "alpha_deg")
    assert not alpha.passed and alpha.max_diff == pytest.approx(0.3, abs=0.0013)  # + sin's bend, off golden rows
    assert 1.25 <= alpha.worst_time_s <= 1.35
    assert all(c.passed for c in result.channels if c.channel != "alpha_deg")
    assert harv("compare", str(run), str(golden)).returncode == 1


def test_a_four_row_spike_between_golden_rows_is_outside(tmp_path, golden):
    run = set_rows(make_run(tmp_path / "run"), "alpha_deg", range(121, 125), 20.0)  # 1.008..1.033 s, golden at 1.0, 1.1
    alpha = channel(compare(run, golden), "alpha_deg")
    assert not alpha.passed and alpha.max_diff > 9
    assert alpha.worst_time_s == pytest.approx(121 / RATE_HZ, abs=1e-9)
    assert harv("compare", str(run), str(golden)).returncode == 1


@pytest.mark.parametrize("row,value", [(125, np.nan), (120, np.nan), (125, np.inf), (120, -np.inf)])
def test_a_non_finite_value_on_any_row_is_named_with_its_row_and_time(tmp_path, golden, row, value):
    run = set_rows(make_run(tmp_path / "run"), "beta_deg", [row], value)  # row 120 is the golden's 1.0 s
    result = compare(run, golden)
    beta = channel(result, "beta_deg")
    assert not beta.passed and not result.passed
    assert (beta.non_finite.row, beta.non_finite.count) == (row, 1)
    assert beta.max_diff == 0 and beta.rms_diff == 0  # over the finite rows: they all match
    shown = harv("compare", str(run), str(golden))
    assert shown.returncode == 1
    assert f"NON-FINITE: {value} at row {row} (t={row / RATE_HZ:.3f} s)" in shown.stdout


def test_a_non_finite_value_after_the_golden_end_still_fails(tmp_path, golden):
    run = set_rows(make_run(tmp_path / "run", t_end=2.5), "beta_deg", [290], np.nan)
    result = compare(run, golden)
    assert channel(result, "beta_deg").non_finite.row == 290 and not result.passed


def test_relative_and_wrapped_tolerances(tmp_path, golden):
    inside = compare(make_run(tmp_path / "a", v_mps=(0.0, 0.8), chi_deg=(0.0, -359.6)), golden)
    assert inside.passed  # 0.8 m/s is under 1 % of 90..100 m/s; chi 179.9 -> -179.7 is 0.4 deg
    outside = compare(make_run(tmp_path / "b", v_mps=(1.5, 1.0)), golden)  # 1 m/s > 1 % of 92.5 m/s
    assert [c.channel for c in outside.channels if not c.passed] == ["v_mps"]


def test_a_wrapped_channel_is_interpolated_across_the_wrap(tmp_path):
    ref = make_run(tmp_path / "ref")
    log = pd.read_csv(ref / "log.csv")
    log["chi_deg"] = (179.0 + log.time_s * 1.0 + 180) % 360 - 180   # crosses +180 -> -180 at 1.0 s
    log.to_csv(ref / "log.csv", index=False)
    golden = write_golden(ref, tmp_path / "golden", TOLERANCES, every_s=0.3)  # 0.9 and 1.2 s span the wrap
    assert pd.read_csv(golden / "interp_bound.csv").chi_deg.max() < 1e-6     # not 358 degrees
    assert compare(ref, golden).passed
    off = set_rows(ref, "chi_deg", [125], log.chi_deg[125] + 0.6)    # 1.04 s, beside the wrap: 0.6 deg > 0.5
    assert channel(compare(off, golden), "chi_deg").worst_time_s == pytest.approx(125 / RATE_HZ)
    assert not compare(off, golden).passed


@pytest.mark.parametrize("rows", [[120], [125]], ids=["golden-row", "between-golden-rows"])
def test_a_difference_equal_to_the_tolerance_passes_and_just_above_fails(tmp_path, golden, rows):
    at = set_rows(make_run(tmp_path / "at"), "beta_deg", rows, 0.25)  # beta's golden is 0, its bound 0
    assert compare(at, golden).passed, compare(at, golden).report()
    above = set_rows(make_run(tmp_path / "above"), "beta_deg", rows, np.nextafter(0.25, 1.0))
    beta = channel(compare(above, golden), "beta_deg")
    assert not beta.passed and beta.worst_time_s == pytest.approx(rows[0] / RATE_HZ)


def test_zero_tolerance_passes_only_the_same_values(tmp_path):
    zero = "[channels.beta_deg]\nabs = 0.0\n[channels.v_mps]\nabs = 0.0\nrel = 0.0\n"
    golden = write_golden(make_run(tmp_path / "ref"), tmp_path / "golden", zero, every_s=0.1)
    assert compare(make_run(tmp_path / "same"), golden).passed
    for row in (120, 125):
        run = set_rows(make_run(tmp_path / f"off{row}"), "beta_deg", [row], 5e-324)  # the smallest float
        assert not compare(run, golden).passed, row


def test_the_interpolation_bound_is_allowed_on_its_interval_only(tmp_path):
    spiky = write_golden(set_rows(make_run(tmp_path / "ref"), "beta_deg", range(121, 125), 1.0),
                         tmp_path / "golden", TOLERANCES, every_s=0.1)
    bounds = pd.read_csv(spiky / "interp_bound.csv")
    assert bounds.beta_deg.tolist() == [1.0 if t == 1.0 else 0.0 for t in bounds.t_from_s]
    for value, passed in ((1.0, True), (0.0, True), (1.25, True), (np.nextafter(1.25, 2), False)):
        run = set_rows(make_run(tmp_path / f"run{value}"), "beta_deg", range(121, 125), value)
        assert compare(run, spiky).passed is passed, value
    elsewhere = set_rows(make_run(tmp_path / "elsewhere"), "beta_deg", [135], 0.3)  # 1.125 s: no bound there
    assert not compare(elsewhere, spiky).passed


@pytest.mark.parametrize("t_end,ends", [(1.0, "ends at 1.000 s"), (2.5, "ends at 2.500 s"),
                                        (2.0 + 1 / RATE_HZ, "ends at 2.008 s")])
def test_a_run_that_ends_before_or_after_the_golden_log_is_outside(tmp_path, golden, t_end, ends):
    run = make_run(tmp_path / "run", t_end=t_end)
    result = compare(run, golden)
    assert all(c.passed for c in result.channels) and not result.passed
    assert f"time_s: the run {ends}, the golden log at 2.000 s" in result.report()
    assert harv("compare", str(run), str(golden)).returncode == 1


@pytest.mark.parametrize("status,reason", [("departed", ""), ("completed", "t=1.2 s: something")])
def test_a_status_or_reason_other_than_the_golden_s_is_outside(tmp_path, golden, status, reason):
    run = make_run(tmp_path / "run", status=status, reason=reason)
    result = compare(run, golden)
    assert all(c.passed for c in result.channels) and not result.passed
    assert f"status: the run {status}" in result.report() and "the golden completed" in result.report()
    assert harv("compare", str(run), str(golden)).returncode == 1


def test_help_gives_the_exit_statuses():
    text = harv("compare", "--help").stdout
    assert "exit status:" in text
    assert all(f"\n  {code}  " in text for code in "012")


def _write(path: Path, text: str) -> None:
    path.write_text(text)


@pytest.mark.parametrize("damage,message", [
    (lambda run, gold: pd.read_csv(run / "log.csv").drop(columns="v_mps").to_csv(run / "log.csv", index=False),
     "missing column v_mps"),
    (lambda run, gold: (gold / "tolerances.toml").write_text("[channels.alpha_deg]\nabs = -1\n"),
     "channels.alpha_deg.abs"),
    (lambda run, gold: pd.read_csv(run / "log.csv").assign(time_s=lambda d: d.time_s + 50)
     .to_csv(run / "log.csv", index=False), "cannot be aligned"),
    (lambda run, gold: (run / "log.csv").unlink(), "log not found"),
    (lambda run, gold: (run / "meta.json").unlink(), "status and reason of the run are compared"),
    (lambda run, gold: _write(run / "meta.json", '{"status": "completed", "rate_hz": 60}'), "rate_hz 60"),
    (lambda run, gold: (gold / "interp_bound.csv").unlink(), "interpolation bounds"),
    (lambda run, gold: set_rows(gold, "beta_deg", [3], np.nan), "a golden log must be finite"),
])
def test_bad_input_is_one_line_and_exits_2(tmp_path, golden, damage, message):
    run = make_run(tmp_path / "run")
    damage(run, golden)
    result = harv("compare", str(run), str(golden))
    assert result.returncode == 2, result.stdout + result.stderr
    assert message in result.stderr and result.stderr.count("\n") == 1
    with pytest.raises(InputError, match=message.split()[0]):
        compare(run, golden)


def test_a_golden_is_not_written_from_a_non_finite_run(tmp_path):
    ref = set_rows(make_run(tmp_path / "ref"), "alpha_deg", [7], np.inf)
    with pytest.raises(InputError, match="alpha_deg: inf at row 7"):
        write_golden(ref, tmp_path / "golden", TOLERANCES, every_s=0.1)
