"""Issue 13, items 1 and 5, through the CLI: a file a command reads that is binary or a folder, and an
output that cannot be written, are one line and exit 2 (before the flight or the solve); an output
that exists already is refused by every command unless ``--force``, which replaces it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import harness.run
import trajectory.cli
from aircraft import jsbsim_root
from harness.cli import main

REPO = jsbsim_root()
RUNS = REPO / "runs"
AERO_CSV = REPO / "aircraft" / "f18harv" / "aero" / "harv_aero_alpha.csv"
GOLDEN_RUN = REPO / "tests" / "golden" / "paper" / "min-time"    # a log.csv and meta.json to plot
BINARY = bytes(range(256)) * 16                                  # not UTF-8 from its first bytes on

LEVEL = """
[initial]
trim = true
mach = 0.5
h_m = 3000.0
[simulation]
duration_s = 0.5
[controller]
type = "open-loop"
"""


def one_line(capsys, *needles: str) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("harv: error: "), err
    for needle in needles:
        assert needle in err, err
    return err


def level(tmp_path: Path, extra: str = "") -> Path:
    path = tmp_path / "level.toml"
    path.write_text(LEVEL + extra)
    return path


def spec(tmp_path: Path) -> Path:
    level(tmp_path)
    path = tmp_path / "spec.toml"
    path.write_text('scenarios = ["level.toml"]\n')
    return path


def unwritable(tmp_path: Path, kind: str) -> Path:
    """A place root cannot write either: below a regular file, or in sysfs (read-only to everyone)."""
    if kind == "under-a-file":
        (tmp_path / "a-file").write_text("in the way\n")
        return tmp_path / "a-file" / "out"
    sys_dir = Path("/sys")
    if not sys_dir.is_dir() or os.access(sys_dir, os.W_OK) and os.geteuid() != 0:
        pytest.skip("no read-only /sys here")
    probe = sys_dir / "harv-test-out"
    try:
        probe.mkdir()
    except OSError:
        return probe
    probe.rmdir()
    pytest.skip("/sys is writable here")


def no_flight(*args, **kwargs):
    raise AssertionError("flew before checking where the run goes")


def no_solve(*args, **kwargs):
    raise AssertionError("solved before checking where the table goes")


# --- item 1: files that are not what they should be --------------------------------------------------

def test_a_binary_batch_spec_is_one_line(tmp_path, capsys):
    (tmp_path / "g.toml").write_bytes(BINARY)
    assert main(["batch", str(tmp_path / "g.toml"), "--out", str(tmp_path / "out")]) == 2
    one_line(capsys, "g.toml: not valid TOML")
    assert not (tmp_path / "out").exists()


def test_a_folder_as_batch_spec_or_scenario_is_one_line(tmp_path, capsys):
    assert main(["batch", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    one_line(capsys, "a folder, not a batch spec")
    assert main(["run", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    one_line(capsys, "a folder, not a scenario file")
    (tmp_path / "g.toml").write_bytes(BINARY)
    assert main(["run", str(tmp_path / "g.toml"), "--out", str(tmp_path / "out")]) == 2
    one_line(capsys, "not valid TOML")


@pytest.mark.parametrize("what", ["binary", "folder"])
def test_a_command_table_that_is_binary_or_a_folder_is_one_line(tmp_path, capsys, what):
    table = tmp_path / "commands.csv"
    if what == "binary":
        table.write_bytes(BINARY)
    else:
        table.mkdir()
    path = level(tmp_path, 'table = "commands.csv"\n')
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    one_line(capsys, "commands.csv: ", "not UTF-8" if what == "binary" else "a folder")


def test_a_binary_reference_effector_table_and_aero_file_are_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.bin"
    bad.write_bytes(BINARY)
    min_time = RUNS / "herbst" / "scenarios" / "min-time.toml"
    for key in ("reference.file", "aircraft.effectors", "aircraft.aero", "controller.model_aero"):
        value = "bad.bin" if key == "controller.model_aero" else str(bad)
        scenario = min_time
        if key == "controller.model_aero":      # relative to the scenario file: a copy beside bad.bin
            scenario = tmp_path / "case.toml"
            scenario.write_text(min_time.read_text().replace("../../optimise/", f"{RUNS}/optimise/"))
        assert main(["run", str(scenario), "--out", str(tmp_path / "out"), "--set", f"{key}={value!r}"
                     .replace("'", '"')]) == 2, key
        one_line(capsys, "bad.bin")
    assert main(["aero", "build", str(bad), str(tmp_path / "x.xml")]) == 2
    one_line(capsys, "not UTF-8")
    assert not (tmp_path / "out").exists()


def test_a_binary_run_log_and_thrust_table_and_a_file_as_study_are_one_line(tmp_path, capsys):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "log.csv").write_bytes(BINARY)
    assert main(["plot", str(tmp_path / "run")]) == 2
    one_line(capsys, "log.csv: not a run log")
    (tmp_path / "thrust.csv").write_bytes(BINARY)
    assert main(["optimise", "bryson", "--table", str(tmp_path / "thrust.csv")]) == 2
    one_line(capsys, "thrust.csv: not a thrust table")
    assert main(["herbst", "--study", str(tmp_path / "thrust.csv"), "--out", str(tmp_path / "h")]) == 2
    one_line(capsys, "--study: not a folder")


def test_batch_out_naming_a_file_is_one_line(tmp_path, capsys):
    (tmp_path / "a-file").write_text("keep me\n")
    assert main(["batch", str(spec(tmp_path)), "--out", str(tmp_path / "a-file")]) == 2
    one_line(capsys, "names a file")
    assert (tmp_path / "a-file").read_text() == "keep me\n"


@pytest.mark.parametrize("kind", ["under-a-file", "sysfs"])
def test_an_unwritable_out_is_one_line_before_any_work(tmp_path, capsys, monkeypatch, kind):
    out = unwritable(tmp_path, kind)
    monkeypatch.setattr(harness.run, "build_simulation", no_flight)
    monkeypatch.setattr(trajectory.cli, "solve_collocation", no_solve)
    assert main(["run", str(level(tmp_path)), "--out", str(out)]) == 2
    one_line(capsys, str(out.parent))
    assert main(["batch", str(spec(tmp_path)), "--out", str(out)]) == 2
    one_line(capsys, str(out.parent))
    assert main(["plot", str(GOLDEN_RUN), "--out", str(out)]) == 2
    one_line(capsys, str(out.parent))
    if kind == "sysfs":     # optimise wants an existing folder; a file there is "folder does not exist"
        assert main(["optimise", "herbst", "--out", str(out) + ".csv"]) == 2
        one_line(capsys, "cannot write in /sys")
    assert main(["aero", "build", str(AERO_CSV), str(out) + ".xml"]) == 2
    one_line(capsys, str(out.parent))
    assert not list(tmp_path.glob("**/.*partial*"))


def test_an_unwritable_batch_out_and_optimise_out_in_a_read_only_folder(tmp_path, capsys, monkeypatch):
    """For a user other than root: the permission bits (root passes them, so this one is skipped there)."""
    if os.geteuid() == 0:
        pytest.skip("root writes through permission bits")
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o555)
    monkeypatch.setattr(trajectory.cli, "solve_collocation", no_solve)
    monkeypatch.setattr(harness.run, "build_simulation", no_flight)
    assert main(["run", str(level(tmp_path)), "--out", str(locked / "out")]) == 2
    one_line(capsys, "cannot write")
    assert main(["optimise", "herbst", "--out", str(locked / "x.csv")]) == 2
    one_line(capsys, "cannot write")


# --- item 5: one rule for an output that exists ------------------------------------------------------

def test_run_refuses_a_folder_that_holds_files_and_force_replaces_it(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    path = level(tmp_path)
    with monkeypatch.context() as patch:
        patch.setattr(harness.run, "build_simulation", no_flight)
        assert main(["run", str(path), "--out", str(out)]) == 2
    one_line(capsys, "already holds files", "--force")
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
    assert main(["run", str(path), "--out", str(out), "--force"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["log.csv", "meta.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["level.toml", "out"]     # nothing left beside it
    (tmp_path / "empty").mkdir()
    assert main(["run", str(path), "--out", str(tmp_path / "empty")]) == 0        # an empty folder is fine
    assert (tmp_path / "empty" / "log.csv").is_file()


def test_batch_refuses_a_folder_that_holds_other_files_and_force_replaces_it(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    path = spec(tmp_path)
    assert main(["batch", str(path), "--out", str(out)]) == 2
    one_line(capsys, "already holds files", "--force")
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
    assert main(["batch", str(path), "--out", str(out), "--force"]) == 0
    assert not (out / "notes.txt").exists() and (out / "0001-level" / "log.csv").is_file()
    assert main(["batch", str(path), "--out", str(out)]) == 2                       # a batch there now
    one_line(capsys, "--resume", "--force")
    assert main(["batch", str(path), "--out", str(out), "--force", "--resume"]) == 2
    one_line(capsys, "choose one")


def test_optimise_and_aero_build_refuse_an_existing_file_unless_force(tmp_path, capsys, monkeypatch):
    table = tmp_path / "ref.csv"
    table.write_text("mine\n")
    with monkeypatch.context() as patch:
        patch.setattr(trajectory.cli, "solve_collocation", no_solve)
        assert main(["optimise", "herbst", "--out", str(table)]) == 2
    one_line(capsys, "ref.csv: already exists; --force")
    assert main(["optimise", "herbst", "--problem", "min-time", "--no-moment-feasibility", "--intervals", "8",
                 "--out", str(table), "--force"]) == 0
    assert table.read_text().startswith("time_s,") and (tmp_path / "ref.json").is_file()
    xml = tmp_path / "aero.xml"
    xml.write_text("mine\n")
    assert main(["aero", "build", str(AERO_CSV), str(xml)]) == 2
    one_line(capsys, "aero.xml: already exists; --force")
    assert xml.read_text() == "mine\n"
    assert main(["aero", "build", str(AERO_CSV), str(xml), "--force"]) == 0
    assert "<aerodynamics" in xml.read_text()


@pytest.mark.parametrize("command", [["run"], ["batch"], ["herbst"], ["optimise", "herbst"], ["aero", "build"]])
def test_every_writing_command_documents_the_rule_in_its_help(command, capsys):
    with pytest.raises(SystemExit):
        main([*command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--force" in text and "must not exist" in text
