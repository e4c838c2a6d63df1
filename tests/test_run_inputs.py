"""Bad input that only shows once a run starts: one line, exit 2, nothing written."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from aircraft import jsbsim_root

RUNS = jsbsim_root() / "runs"
AERO_CSV = jsbsim_root() / "aircraft" / "f18harv" / "aero" / "harv_aero_alpha.csv"


def harv(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "harness.cli", *args], capture_output=True, text=True)


def assert_one_line_exit_2(result, *needles):
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("harv: error: ")
    for needle in needles:
        assert needle in result.stderr


def test_a_start_state_jsbsim_cannot_hold_names_the_initial_section(tmp_path):
    out = tmp_path / "out"
    result = harv("run", str(RUNS / "herbst" / "scenarios" / "min-time.toml"), "--out", str(out),
                  "--set", "initial.from_reference=false", "--set", "initial.v_mps=100.0",
                  "--set", "initial.alpha_deg=6.65545998", "--set", "initial.beta_deg=90")
    assert_one_line_exit_2(result, "min-time.toml: [initial]", "differs from the request")
    assert not out.exists()


def test_out_naming_a_file_is_refused_before_flying(tmp_path):
    target = tmp_path / "a-file"
    target.write_text("keep me")
    assert_one_line_exit_2(harv("run", str(RUNS / "demo-level.toml"), "--out", str(target)), "names a file")
    assert target.read_text() == "keep me"


def test_the_limit_set_is_not_a_property(tmp_path):
    result = harv("run", str(RUNS / "demo-level.toml"), "--out", str(tmp_path / "out"),
                  "--set", "properties.fcs/limit-set=1")
    assert_one_line_exit_2(result, "[properties] fcs/limit-set", "[aircraft] limit_set")
    assert not (tmp_path / "out").exists()


def test_an_open_loop_table_throttle_outside_0_1_is_refused(tmp_path):
    (tmp_path / "cmd.csv").write_text("time_s,throttle\n0,0.5\n1,1.5\n")
    (tmp_path / "s.toml").write_text('[initial]\nv_mps = 150.0\n[controller]\ntype = "open-loop"\ntable = "cmd.csv"\n')
    result = harv("run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out"))
    assert_one_line_exit_2(result, "cmd.csv: line 3, column throttle")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("value", ["nan", "inf"])
def test_a_non_finite_aero_coefficient_is_refused(tmp_path, value):
    lines = AERO_CSV.read_text().splitlines()
    fields = lines[3].split(",")
    fields[5] = value  # CD0 at the third breakpoint
    lines[3] = ",".join(fields)
    (tmp_path / "t.csv").write_text("\n".join(lines) + "\n")
    result = harv("aero", "build", str(tmp_path / "t.csv"), str(tmp_path / "t.xml"))
    assert_one_line_exit_2(result, "t.csv: line 4, column CD0: not a finite number")
    assert not (tmp_path / "t.xml").exists()


def test_an_aero_table_saved_with_a_byte_order_mark_is_read(tmp_path):
    (tmp_path / "bom.csv").write_text(AERO_CSV.read_text(), encoding="utf-8-sig")
    result = harv("aero", "build", str(tmp_path / "bom.csv"), str(tmp_path / "bom.xml"))
    assert result.returncode == 0, result.stderr
    assert Path(tmp_path / "bom.xml").read_text().count("<function") > 33
