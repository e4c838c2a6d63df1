"""``harv compare``: per-channel differences against a golden log, exit codes 0 / 1 / 2."""

from __future__ import annotations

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
[channels.v_mps]
abs = 0.0
rel = 0.01  # 1 % of the golden speed
[channels.chi_deg]
abs = 0.5
wrap = 360.0
"""


def make_run(folder: Path, t_end: float = 2.0, rate_hz: float = 120.0, **offsets) -> Path:
    t = np.arange(0.0, t_end + 1e-9, 1.0 / rate_hz)
    log = pd.DataFrame({"time_s": t, "alpha_deg": 10 + np.sin(t), "v_mps": 100 - 5 * t,
                        "chi_deg": 179.9 + 0 * t, "beta_deg": 0 * t})
    for name, (t0, delta, *t1) in offsets.items():  # delta added from t0 (to t1, if given)
        log.loc[(log.time_s >= t0) & (log.time_s <= (t1[0] if t1 else np.inf)), name] += delta
    folder.mkdir(parents=True, exist_ok=True)
    log.to_csv(folder / "log.csv", index=False)
    return folder


def harv(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True)


@pytest.fixture
def golden(tmp_path):
    return write_golden(make_run(tmp_path / "ref"), tmp_path / "golden", TOLERANCES, every_s=0.1)


def test_golden_log_is_decimated_to_the_named_channels(golden):
    log = pd.read_csv(golden / "log.csv")
    assert list(log.columns) == ["time_s", "alpha_deg", "v_mps", "chi_deg"]
    assert np.diff(log.time_s.to_numpy()) == pytest.approx(0.1, abs=1e-9)


def test_identical_run_is_within_tolerance_and_exits_0(tmp_path, golden):
    result = harv("compare", str(make_run(tmp_path / "run")), str(golden))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "within tolerance" in result.stdout


def test_a_step_outside_tolerance_is_found_with_its_time_and_exits_1(tmp_path, golden):
    run = make_run(tmp_path / "run", alpha_deg=(1.25, 0.3, 1.35))
    result = compare(run, golden)
    alpha = next(c for c in result.channels if c.channel == "alpha_deg")
    assert not alpha.passed and alpha.max_diff == pytest.approx(0.3, abs=1e-6)  # golden kept to 9 digits
    assert alpha.worst_time_s == pytest.approx(1.3, abs=1e-9)  # the one golden sample inside the spike
    assert all(c.passed for c in result.channels if c.channel != "alpha_deg")
    assert harv("compare", str(run), str(golden)).returncode == 1


def test_relative_and_wrapped_tolerances(tmp_path, golden):
    inside = compare(make_run(tmp_path / "a", v_mps=(0.0, 0.8), chi_deg=(0.0, -359.6)), golden)
    assert inside.passed  # 0.8 m/s is under 1 % of 90..100 m/s; chi 179.9 -> -179.7 is 0.4 deg
    outside = compare(make_run(tmp_path / "b", v_mps=(1.5, 1.0)), golden)  # 1 m/s > 1 % of 92.5 m/s
    assert [c.channel for c in outside.channels if not c.passed] == ["v_mps"]


def test_a_run_that_ends_early_is_outside(tmp_path, golden):
    result = compare(make_run(tmp_path / "short", t_end=1.0), golden)
    assert not result.passed and "ends at 1.000 s" in result.report()


@pytest.mark.parametrize("damage,message", [
    (lambda run, gold: pd.read_csv(run / "log.csv").drop(columns="v_mps").to_csv(run / "log.csv", index=False),
     "missing column v_mps"),
    (lambda run, gold: (gold / "tolerances.toml").write_text("[channels.alpha_deg]\nabs = -1\n"),
     "channels.alpha_deg.abs"),
    (lambda run, gold: pd.read_csv(run / "log.csv").assign(time_s=lambda d: d.time_s + 50)
     .to_csv(run / "log.csv", index=False), "cannot be aligned"),
    (lambda run, gold: (run / "log.csv").unlink(), "log not found"),
])
def test_bad_input_is_one_line_and_exits_2(tmp_path, golden, damage, message):
    run = make_run(tmp_path / "run")
    damage(run, golden)
    result = harv("compare", str(run), str(golden))
    assert result.returncode == 2
    assert message in result.stderr and result.stderr.count("\n") == 1
    with pytest.raises(InputError, match=message.split()[0]):
        compare(run, golden)
