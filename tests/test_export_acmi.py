"""``harv export acmi``: a short flown run written as a Tacview recording, read back with a parser
of this test's own, against the run's log and reference table."""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness.cli import main

REPO = Path(__file__).resolve().parents[1]
MIN_TIME = REPO / "runs" / "herbst" / "scenarios" / "min-time.toml"

# WGS84 at latitude 0, written out here rather than taken from the module under test
A_M = 6378137.0
M0_M = A_M * (1.0 - 6.69437999014e-3)
POS_TOL_M = 1e-3      # lon/lat are written with 1e-10 deg (~1e-5 m), altitude with 1e-3 m
ANGLE_TOL_DEG = 1e-4  # angles are written with 4 decimals (rounding: 5e-5)


def parse_acmi(text: str) -> dict:
    """{'header': [first two lines], 'globals': {key: value}, 'frames': [(time, {id: {key: value}})]}."""
    lines = text.split("\n")
    assert lines[-1] == "", "the file ends with a newline"
    lines = lines[:-1]
    out = {"header": lines[:2], "globals": {}, "frames": [], "frame_text": []}
    for line in lines[2:]:
        if line.startswith("#"):
            out["frame_text"].append(line[1:])
            out["frames"].append((float(line[1:]), {}))
            continue
        object_id, *fields = re.split(r"(?<!\\),", line)
        props = dict(f.split("=", 1) for f in fields)
        if object_id == "0":
            assert not out["frames"], "global properties come before the first frame"
            out["globals"].update(props)
        else:
            assert re.fullmatch(r"[0-9a-f]+", object_id), object_id
            assert out["frames"], "an object line before any frame"
            frame = out["frames"][-1][1]
            assert object_id not in frame, "one line per object per frame"
            frame[object_id] = props
    return out


def xy_from_t(t_field: str) -> tuple[float, ...]:
    lon, lat, alt, roll, pitch, yaw = (float(v) for v in t_field.split("|"))
    lat_r = math.radians(lat)
    return lat_r * M0_M, math.radians(lon) * A_M * math.cos(lat_r), alt, roll, pitch, yaw


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("acmi") / "run"
    assert main(["run", str(MIN_TIME), "--set", "simulation.duration_s=2.0", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def log(run_dir) -> pd.DataFrame:
    return pd.read_csv(run_dir / "log.csv")


@pytest.fixture(scope="module")
def exported(run_dir, tmp_path_factory) -> tuple[Path, dict]:
    path = tmp_path_factory.mktemp("acmi-out") / "run.acmi"
    assert main(["export", "acmi", str(run_dir), "--out", str(path)]) == 0
    return path, parse_acmi(path.read_text(encoding="utf-8"))


def test_header(exported):
    _, acmi = exported
    assert acmi["header"] == ["FileType=text/acmi/tacview", "FileVersion=2.2"]
    g = acmi["globals"]
    assert g["ReferenceTime"] == "2000-01-01T00:00:00Z"
    assert g["ReferenceLongitude"] == "0" and g["ReferenceLatitude"] == "0"


def test_frames_are_the_log_decimated_to_30_hz(exported, log):
    _, acmi = exported
    times = np.array([t for t, _ in acmi["frames"]])
    assert np.all(np.diff(times) > 0)
    # the log is at 120 Hz (241 rows over 2 s): 30 Hz keeps every 4th row, and the last (row 240)
    assert len(log) == 241
    expected = log["time_s"].to_numpy()[::4]
    assert len(times) == len(expected) == 61
    np.testing.assert_allclose(times, expected, rtol=0, atol=1e-9)
    assert acmi["frame_text"][1] == "0.0333333333"   # as the log writes it


def test_aircraft_lines_give_the_logged_position_attitude_and_angles(exported, log):
    _, acmi = exported
    first = acmi["frames"][0][1]["101"]
    assert first["Name"] == "F-18 HARV" and first["Type"] == "Air+FixedWing"
    rows = log.iloc[::4].reset_index(drop=True)
    assert abs(rows["x_m"].iloc[-1]) > 100 and abs(rows["y_m"].iloc[-1]) > 5     # north and east both matter
    for k, (_, objects) in enumerate(acmi["frames"]):
        props, row = objects["101"], rows.iloc[k]
        x, y, h, roll, pitch, yaw = xy_from_t(props["T"])
        assert abs(x - row["x_m"]) < POS_TOL_M and abs(y - row["y_m"]) < POS_TOL_M, (k, x, y)
        assert abs(h - row["h_m"]) < POS_TOL_M
        for got, col in ((roll, "phi_deg"), (pitch, "theta_deg"), (yaw, "psi_deg")):
            assert abs(got - row[col]) < ANGLE_TOL_DEG, (k, col)
        assert abs(float(props["AOA"]) - row["alpha_deg"]) < ANGLE_TOL_DEG
        assert abs(float(props["AOS"]) - row["beta_deg"]) < ANGLE_TOL_DEG
        for col in ("mu_deg", "stab_left_deg", "stab_right_deg", "da_deg", "dr_deg", "tv_pitch_left_deg",
                    "tv_pitch_right_deg", "tv_yaw_deg", "de_deg", "dsd_deg", "tv_pitch_deg", "tv_roll_deg"):
            assert abs(float(props[col]) - row[col]) < ANGLE_TOL_DEG, (k, col)


def test_the_reference_path_is_the_second_object(exported, run_dir):
    _, acmi = exported
    meta = json.loads((run_dir / "meta.json").read_text())
    ref = pd.read_csv(meta["scenario"]["reference"]["file"])
    assert acmi["frames"][0][1]["102"]["Name"] == "Reference path"
    for t, objects in acmi["frames"]:
        assert "102" in objects, t
        x, y, h, *_ = xy_from_t(objects["102"]["T"])
        for got, col in ((x, "x_m"), (y, "y_m"), (h, "h_m")):
            want = np.interp(t, ref["time_s"], ref[col])
            assert abs(got - want) < POS_TOL_M, (t, col, got, want)


def test_a_second_export_gives_the_same_bytes(exported, run_dir, tmp_path):
    path, _ = exported
    again = tmp_path / "again.acmi"
    assert main(["export", "acmi", str(run_dir), "--out", str(again)]) == 0
    assert again.read_bytes() == path.read_bytes()
    assert main(["export", "acmi", str(run_dir), "--out", str(again), "--force"]) == 0
    assert again.read_bytes() == path.read_bytes()


def test_a_batch_folder_is_one_file_with_every_run(run_dir, tmp_path, capsys):
    batch = tmp_path / "batch"
    shutil.copytree(run_dir, batch / "0001-a")
    shutil.copytree(run_dir, batch / "0002-b")
    (batch / "0003-unfinished").mkdir()
    out = tmp_path / "batch.acmi"
    assert main(["export", "acmi", str(batch), "--out", str(out)]) == 0
    assert "2 run(s) (1 folder(s) without log.csv left out)" in capsys.readouterr().out
    acmi = parse_acmi(out.read_text(encoding="utf-8"))
    first = acmi["frames"][0][1]
    assert set(first) == {"101", "102", "201", "202"}
    assert first["101"]["Pilot"] == "0001-a" and first["201"]["Pilot"] == "0002-b"
    assert first["101"]["T"] == first["201"]["T"]


def _bad(argv, capsys, out: Path) -> str:
    before = sorted(out.parent.iterdir())
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("harv: error: "), err
    assert sorted(out.parent.iterdir()) == before, "nothing written"
    return err


def test_bad_input_is_one_line_and_writes_nothing(run_dir, tmp_path, capsys):
    out = tmp_path / "o.acmi"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "no log.csv" in _bad(["export", "acmi", str(empty), "--out", str(out)], capsys, out)
    _bad(["export", "acmi", str(tmp_path / "nowhere"), "--out", str(out)], capsys, out)

    broken = tmp_path / "broken"
    shutil.copytree(run_dir, broken)
    (broken / "log.csv").write_text("time_s,x_m\n0,abc\n")
    assert "not a run log" in _bad(["export", "acmi", str(broken), "--out", str(out)], capsys, out)
    (broken / "log.csv").write_bytes(b"\x00\xff\xfe" * 50)
    _bad(["export", "acmi", str(broken), "--out", str(out)], capsys, out)
    (broken / "log.csv").write_text("time_s,x_m\n0,1\n")
    assert "no column" in _bad(["export", "acmi", str(broken), "--out", str(out)], capsys, out)

    no_meta = tmp_path / "no-meta"
    shutil.copytree(run_dir, no_meta)
    (no_meta / "meta.json").unlink()
    _bad(["export", "acmi", str(no_meta), "--out", str(out)], capsys, out)

    _bad(["export", "acmi", str(run_dir), "--out", str(out), "--rate-hz", "0"], capsys, out)
    _bad(["export", "acmi", str(run_dir), "--out", str(tmp_path)], capsys, out)     # a folder


def test_an_existing_out_is_kept_without_force(run_dir, tmp_path, capsys):
    out = tmp_path / "o.acmi"
    out.write_text("keep me\n")
    assert "already exists" in _bad(["export", "acmi", str(run_dir), "--out", str(out)], capsys, out)
    assert out.read_text() == "keep me\n"
