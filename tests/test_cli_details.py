"""Issue 13, item 7, through the CLI: plain help texts, ``--version``, the exit status and the line of
a departed run, warnings when a start or a reference leaves the aero tables, round-off in
``meta.json``, progress on a terminal only, a polynomial fit on too few rows, and what ``harv
herbst`` says of its folders and its aero files."""

from __future__ import annotations

import csv
import fcntl
import json
import os
import pty
import re
import struct
import subprocess
import sys
import termios
import threading
import warnings
from importlib import metadata

import numpy as np
import pytest

from aircraft import jsbsim_root
from harness import cli, runlog
from harness.cli import main
from harness.commands import DEPARTED
from harness.herbst import VARIANTS, aero_flown
from test_cli_interrupts import AERO_XML, coarse_reference, make_study  # noqa: F401  (a fixture)
from test_harness_batch import write

REPO = jsbsim_root()
AERO_CSV = REPO / "aircraft" / "f18harv" / "aero" / "harv_aero_alpha.csv"
MIN_TIME = REPO / "runs" / "herbst" / "scenarios" / "min-time.toml"
# a start below the tables (the HARV's run from alpha -14 deg): the flight departs at once
BELOW_THE_TABLES = """
[initial]
v_mps = 150.0
h_m = 3000.0
alpha_deg = -20.0
[simulation]
duration_s = 3.0
[controller]
type = "open-loop"
"""
COMMANDS = (["run"], ["batch"], ["plot"], ["compare"], ["herbst"], ["aero", "build"], ["optimise", "herbst"],
            ["optimise", "bryson"], ["optimise", "annotate"], ["export", "acmi"])


def harv(*args: str, terminal: bool = False, timeout_s: float = 300.0) -> tuple[int, str, str]:
    """``harv ARGS`` in a process of its own: (status, stdout, stderr). With ``terminal`` its stderr
    is a pseudo-terminal (and CI unset), as at an interactive shell."""
    if not terminal:
        done = subprocess.run([sys.executable, "-m", "harness.cli", *args], cwd=REPO, capture_output=True,
                              text=True, timeout=timeout_s)
        return done.returncode, done.stdout, done.stderr
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))     # 24 x 100, as a window
    proc = subprocess.Popen([sys.executable, "-m", "harness.cli", *args], cwd=REPO, stdout=subprocess.PIPE,
                            stderr=slave, text=True, env={**os.environ, "CI": ""})
    os.close(slave)
    seen: list[bytes] = []

    def read() -> None:
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:        # the other end closed
                return
            if not chunk:
                return
            seen.append(chunk)

    reader = threading.Thread(target=read)
    reader.start()
    out, _ = proc.communicate(timeout=timeout_s)
    reader.join(timeout=10)
    os.close(master)
    return proc.returncode, out, b"".join(seen).decode(errors="replace")


# --- help and version --------------------------------------------------------------------------------

@pytest.mark.parametrize("command", COMMANDS + ([],), ids=lambda c: " ".join(c) or "harv")
def test_help_texts_are_plain_text(command, capsys):
    with pytest.raises(SystemExit):
        main([*command, "--help"])
    text = capsys.readouterr().out
    assert "``" not in text and "registered by" not in text and "::\n" not in text, text


def test_an_integer_range_is_printed_in_full(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    assert f"seed               an integer in [0, {2**63 - 1}]; default 0" in capsys.readouterr().out


def _usage_error(capsys, args: list[str]) -> str:
    """``harv ARGS``'s stderr, which must be one line, after exit status 2."""
    with pytest.raises(SystemExit) as stop:
        main(args)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1, err
    return err


# every command and sub-command the parser has (its progs: 'harv', 'harv run', 'harv optimise herbst', ...)
PROGS = [p.prog for p in cli._parsers(cli.build_parser())]


@pytest.mark.parametrize("prog", PROGS)
def test_a_usage_error_of_every_command_is_one_line_naming_it(prog, capsys):
    err = _usage_error(capsys, [*prog.split()[1:], "--no-such-option"])
    assert err.startswith(f"{prog}: error: ") and err.endswith(f"(see '{prog} --help')\n"), err
    assert "--no-such-option" in err or "required" in err, err


@pytest.mark.parametrize("args, line", [
    (["run", "s.toml", "--out", "d", "--bogus"], "harv run: error: unrecognized arguments: --bogus"),
    (["batch", "spec.toml", "--out", "d", "--jobs", "x"], "harv batch: error: argument --jobs: invalid int value: 'x'"),
    (["optimise", "herbst", "--out"], "harv optimise herbst: error: argument --out: expected one argument"),
    (["aero", "build", "a.csv", "b.xml", "--kind", "spline"], "harv aero build: error: argument --kind: invalid choice"),
])
def test_a_usage_error_names_the_option_in_one_line(args, line, capsys):
    assert _usage_error(capsys, args).startswith(line)


def test_version_gives_the_package_version_and_the_commit(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"harv {metadata.version('harv')}") and out.count("\n") == 1
    commit = runlog.git_commit()["commit"]
    assert commit is None or commit[:12] in out


# --- a departed run ----------------------------------------------------------------------------------

def test_a_departed_run_says_so_on_stderr_and_exits_3_and_a_batch_counts_it_as_a_result(tmp_path, capsys):
    (tmp_path / "low.toml").write_text(BELOW_THE_TABLES)
    assert main(["run", str(tmp_path / "low.toml"), "--out", str(tmp_path / "run")]) == DEPARTED == 3
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2, err
    assert "warning" in err[0] and "the start's alpha -20.0 deg is outside the aero tables' [-14, 90] deg" in err[0]
    assert "departed" in err[1] and "alpha -20.0 deg outside the aero tables" in err[1] and str(tmp_path / "run") in err[1]
    meta = json.loads((tmp_path / "run" / "meta.json").read_text())
    assert meta["status"] == "departed" and (tmp_path / "run" / "log.csv").is_file()
    assert meta["warnings"] and "start's alpha" in meta["warnings"][0]
    (tmp_path / "spec.toml").write_text('scenarios = ["low.toml"]\n')
    assert main(["batch", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "batch")]) == 0
    assert "1 departed" in capsys.readouterr().out


def test_a_completed_run_writes_nothing_on_stderr_without_a_terminal(tmp_path):
    write(tmp_path, "", duration_s=1.0)        # level.toml
    status, out, err = harv("run", str(tmp_path / "level.toml"), "--out", str(tmp_path / "out"))
    assert status == 0 and err == "" and out.startswith("completed")


def test_tables_that_stop_at_alpha_30_warn_before_a_reference_that_goes_beyond(tmp_path, capsys):
    with open(AERO_CSV) as fh:
        rows = list(csv.reader(fh))
    with open(tmp_path / "low-alpha.csv", "w", newline="") as fh:
        csv.writer(fh).writerows([rows[0]] + [r for r in rows[1:] if float(r[0]) <= 30.0])
    assert main(["aero", "build", str(tmp_path / "low-alpha.csv"), str(tmp_path / "low-alpha.xml")]) == 0
    capsys.readouterr()
    status = main(["run", str(MIN_TIME), "--aero", str(tmp_path / "low-alpha.xml"), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.splitlines()
    assert status == DEPARTED, err
    assert len(err) == 2 and "warning" in err[0], err
    assert "min-time-collocation.csv: the reference's alpha reaches 38.2 deg" in err[0]
    assert "[-14, 30] deg" in err[0] and "low-alpha.xml" in err[0]
    assert re.search(r"alpha 30\.\d+ deg outside the aero tables \[-14, 30\] deg", err[1]), err[1]


# --- meta.json and log round-off ---------------------------------------------------------------------

def test_a_start_at_heading_zero_is_written_as_zero_and_psi_stays_below_360(tmp_path):
    assert main(["run", str(MIN_TIME), "--out", str(tmp_path / "out"), "--set", "simulation.duration_s=0.5"]) == 0
    initial = json.loads((tmp_path / "out" / "meta.json").read_text())["initial"]
    assert initial["h_m"] == 0.0 and initial["chi_deg"] == 0.0 and initial["mu_deg"] == 0.0, initial
    columns, table = runlog.read_log(tmp_path / "out")
    psi = table[:, columns.index("psi_deg")]
    assert np.all((0.0 <= psi) & (psi < 360.0)), psi[:3]
    assert abs(table[0, columns.index("chi_deg")]) < 1e-9 and psi[0] < 1e-6      # north, not 360


# --- progress on a terminal --------------------------------------------------------------------------

def test_a_long_run_shows_its_progress_on_a_terminal(tmp_path):
    write(tmp_path, "", duration_s=60.0)
    status, out, err = harv("run", str(tmp_path / "level.toml"), "--out", str(tmp_path / "out"), terminal=True)
    assert status == 0 and out.startswith("completed")
    assert "harv run" in err and "/60" in err, err


# --- aero build on too few rows ----------------------------------------------------------------------

def test_a_polynomial_fit_of_two_rows_is_one_line_not_rank_warnings(tmp_path, capsys):
    with open(AERO_CSV) as fh:
        lines = fh.readlines()[:3]
    (tmp_path / "two.csv").write_text("".join(lines))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert main(["aero", "build", str(tmp_path / "two.csv"), str(tmp_path / "two.xml"), "--kind", "polynomial"]) == 0
    assert not [w for w in caught if "Rank" in type(w.message).__name__], caught[:1]
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and "2 alpha rows determine polynomials of degree 1" in captured.err
    degrees = [line.split()[1] for line in captured.out.splitlines()[2:]]
    assert degrees and set(degrees) <= {"0", "1"}


# --- harv herbst: its folders, its aero files, its progress ------------------------------------------

def test_herbst_names_its_run_folders_and_aero_files_and_shows_progress_on_a_terminal(tmp_path, coarse_reference):  # noqa: F811
    study = make_study(tmp_path, coarse_reference, duration_s=1.0)
    out = tmp_path / "out"
    status, stdout, err = harv("herbst", "--study", str(study), "--out", str(out), "--jobs", "1", terminal=True)
    assert status == 0, err
    assert "harv herbst: references" in err and all(f"harv herbst: {v}" in err for v, _, _ in VARIANTS), err
    last = stdout.strip().splitlines()[-1]
    assert "runs/<variant>/0001-<case>/" in last
    assert all((out / "runs" / v / "0001-case" / "log.csv").is_file() for v, _, _ in VARIANTS)
    summary_md = (out / "summary.md").read_text()
    assert f"## Aerodynamics flown\n\n- `{AERO_XML}`: every case" in summary_md
    with open(out / "summary.csv") as fh:
        assert {row["aero_file"] for row in csv.DictReader(fh)} == {str(AERO_XML)}


def test_the_readme_names_run_folders_as_they_are():
    text = (REPO / "README.md").read_text()
    assert "runs/<variant>/<case>/" not in text and "runs/<variant>/0001-<case>/" in text


def test_a_case_on_the_aircrafts_own_tables_names_the_file_its_xml_names(tmp_path):
    write(tmp_path, "", duration_s=0.1)
    assert main(["run", str(tmp_path / "level.toml"), "--out", str(tmp_path / "out")]) == 0
    meta = json.loads((tmp_path / "out" / "meta.json").read_text())
    assert meta["aircraft"]["aero_file"] is None            # no [aircraft] aero: the XML's own
    assert aero_flown(meta) == str(REPO / "aircraft" / "f18harv" / "aero" / "harv_tables.xml")
