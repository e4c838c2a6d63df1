"""Issue 13, items 3 and 4, through the CLI: Ctrl-C at several moments of ``harv run``, ``harv
optimise`` and ``harv herbst`` is exit 130, one line, nothing half-written and what finished kept;
``harv herbst --study`` resolves a scenario's paths as ``harv run`` does, and ``--force`` reruns it.

The study here is a tiny one (one case, a coarse minimum-time reference, one-second flights) so that
the whole of ``harv herbst`` takes seconds."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from aircraft import jsbsim_root
from harness.cli import main
from harness.herbst import VARIANTS
from processes import children

REPO = jsbsim_root()
AERO_XML = REPO / "aircraft" / "f18harv" / "aero" / "harv_tables.xml"
LEVEL = """
[initial]
trim = true
mach = 0.5
h_m = 3000.0
[simulation]
duration_s = 3600.0
[controller]
type = "open-loop"
"""
CASE = """
[aircraft]
limit_set = "paper"
aero = "{aero}"        # relative to this file, as harv run reads it
[initial]
from_reference = true
throttle = 1.0
[simulation]
{duration}
ground_h_m = -1000.0
[controller]
type = "ndi"
aileron = "constrained"
allocator = "wls"
roll_vectoring = true
[reference]
file = "../../optimise/min-time.csv"
"""


def _as_from_a_terminal() -> None:
    """Ctrl-C at a terminal reaches a foreground job with SIGINT at its default; CI may start the
    tests with SIGINT ignored (inherited), so the child puts it back."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def start(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "harness.cli", *args], cwd=REPO, start_new_session=True,
                            preexec_fn=_as_from_a_terminal, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def wait_for(proc: subprocess.Popen, condition, timeout_s: float = 60.0, poll_s: float = 0.01) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"ended with status {proc.returncode} before the moment: {err}")
        assert time.monotonic() < deadline, "timed out"
        time.sleep(poll_s)


def maps(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/maps") as fh:
            return fh.read()
    except OSError:
        return ""


def interrupt(proc: subprocess.Popen) -> tuple[int, str]:
    """Ctrl-C at the terminal: SIGINT to the whole process group. Returns (status, stderr)."""
    assert proc.poll() is None, "finished before the interrupt"
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err


def assert_interrupted(status: int, err: str) -> None:
    assert status == 130, err
    assert err.count("\n") == 1 and "interrupted" in err and "Traceback" not in err, err


def leftovers(folder: Path) -> list[Path]:
    """Temporary files and folders of a write that was cut short."""
    return [p for p in folder.rglob(".*") if p.name.endswith(".tmp") or ".partial-" in p.name]


# --- harv run ----------------------------------------------------------------------------------------

def test_ctrl_c_while_run_starts_is_one_line(tmp_path):
    (tmp_path / "level.toml").write_text(LEVEL)
    proc = start("run", str(tmp_path / "level.toml"), "--out", str(tmp_path / "out"))
    time.sleep(0.3)        # importing the modules
    assert_interrupted(*interrupt(proc))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["level.toml"]


def test_ctrl_c_during_a_flight_writes_nothing(tmp_path):
    (tmp_path / "level.toml").write_text(LEVEL)
    proc = start("run", str(tmp_path / "level.toml"), "--out", str(tmp_path / "deep" / "out"))
    wait_for(proc, lambda: "_jsbsim" in maps(proc.pid))
    time.sleep(0.8)        # trimming or flying (an hour of flight: many seconds)
    assert_interrupted(*interrupt(proc))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["level.toml"]     # not even the folder above


def test_ctrl_c_during_a_forced_flight_keeps_the_old_output(tmp_path):
    (tmp_path / "level.toml").write_text(LEVEL)
    out = tmp_path / "out"
    out.mkdir()
    (out / "log.csv").write_text("the earlier run\n")
    proc = start("run", str(tmp_path / "level.toml"), "--out", str(out), "--force")
    wait_for(proc, lambda: "_jsbsim" in maps(proc.pid))
    time.sleep(0.8)
    assert_interrupted(*interrupt(proc))
    assert [p.name for p in out.iterdir()] == ["log.csv"] and (out / "log.csv").read_text() == "the earlier run\n"
    assert not leftovers(tmp_path)


# --- harv optimise -----------------------------------------------------------------------------------

def test_ctrl_c_during_the_solve_is_130_not_a_solver_failure(tmp_path):
    proc = start("optimise", "herbst", "--problem", "min-time", "--intervals", "60", "--out", str(tmp_path / "r.csv"))
    wait_for(proc, lambda: "ipopt" in maps(proc.pid))     # IPOPT is loaded when the solve starts
    time.sleep(0.2)
    assert_interrupted(*interrupt(proc))
    assert list(tmp_path.iterdir()) == []


# --- harv herbst -------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def coarse_reference(tmp_path_factory) -> Path:
    """A minimum-time reference on 8 intervals, and its sidecar (the study solves it again);
    without moment feasibility, whose constraints would refine a mesh this coarse twice."""
    folder = tmp_path_factory.mktemp("refs")
    assert main(["optimise", "herbst", "--problem", "min-time", "--no-moment-feasibility", "--intervals", "8",
                 "--out", str(folder / "min-time.csv")]) == 0
    return folder


def make_study(root: Path, refs: Path, duration_s: float | None = 1.0, intervals: int | None = None) -> Path:
    """``root/study``: the three variants' specs, one case; its aero file named relative to the case,
    ``root/optimise`` the reference (solved again on ``intervals`` if given)."""
    shutil.copytree(refs, root / "optimise")
    if intervals is not None:
        sidecar = root / "optimise" / "min-time.json"
        meta = json.loads(sidecar.read_text())
        meta["config"]["n_intervals"] = intervals
        sidecar.write_text(json.dumps(meta))
    study = root / "study"
    (study / "scenarios").mkdir(parents=True)
    aero = os.path.relpath(AERO_XML, study / "scenarios")
    duration = f"duration_s = {duration_s}" if duration_s else ""
    (study / "scenarios" / "case.toml").write_text(CASE.format(aero=aero, duration=duration))
    for _, spec, _ in VARIANTS:
        (study / spec).write_text('scenarios = ["scenarios/case.toml"]\n')
    return study


@pytest.mark.parametrize("jobs", [1, 2])
def test_ctrl_c_while_herbst_solves_a_reference_keeps_no_half_of_it(tmp_path, coarse_reference, jobs):
    """With ``--jobs 2`` the study's two references are solved in two forked processes at once:
    the Ctrl-C ends both, leaves no process behind and no half of either table."""
    study = make_study(tmp_path, coarse_reference, intervals=60)
    if jobs > 1:                       # a second case on a second reference (the same problem)
        for suffix in (".csv", ".json"):
            shutil.copy(tmp_path / "optimise" / f"min-time{suffix}", tmp_path / "optimise" / f"other{suffix}")
        case = (study / "scenarios" / "case.toml").read_text()
        (study / "scenarios" / "other.toml").write_text(case.replace("min-time.csv", "other.csv"))
        for _, spec, _ in VARIANTS:
            (study / spec).write_text('scenarios = ["scenarios/case.toml", "scenarios/other.toml"]\n')
    out = tmp_path / "out"
    proc = start("herbst", "--study", str(study), "--out", str(out), "--jobs", str(jobs))
    solving = (lambda: "ipopt" in maps(proc.pid)) if jobs == 1 else (
        lambda: sum("ipopt" in maps(c) for c in children(proc.pid)) == 2)
    wait_for(proc, solving)
    time.sleep(0.2)
    status, err = interrupt(proc)
    assert_interrupted(status, err)
    assert "--force" in err
    assert (out / "spec" / "herbst" / "study.toml").is_file()      # the study's record, whole
    assert list((out / "spec" / "optimise").iterdir()) == []       # the references cut short: not there
    assert not (out / "runs").exists() and not leftovers(out)
    with pytest.raises(ProcessLookupError):                          # no worker left in the group
        os.killpg(proc.pid, 0)


WORKER_CTRL_C = """
import multiprocessing, os, signal, sys, time
from harness.herbst import _quiet_on_ctrl_c
def task():
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(10)
pool = multiprocessing.get_context("fork").Pool(1, initializer=None if sys.argv[1] == "plain" else _quiet_on_ctrl_c)
worker = pool._pool[0]
pool.apply_async(task)
worker.join(20)
print(worker.exitcode)
pool.terminate()
"""


@pytest.mark.parametrize("initializer", ["plain", "quiet"])
def test_a_reference_worker_ended_by_ctrl_c_says_nothing(initializer):
    """A Ctrl-C that lands in a worker of the study's reference pool ends it with status 130 and
    nothing on stderr (``harness.herbst._quiet_on_ctrl_c``); a plain pool worker prints its name and
    a traceback under the study's one line, which is what the test of --jobs 2 above once caught."""
    proc = subprocess.run([sys.executable, "-c", WORKER_CTRL_C, initializer], cwd=REPO, capture_output=True,
                          text=True, timeout=60, preexec_fn=_as_from_a_terminal)
    if initializer == "quiet":
        assert (proc.stdout, proc.stderr) == ("130\n", ""), proc.stderr
    else:
        assert proc.stdout == "1\n" and "Process ForkPoolWorker-1:" in proc.stderr, proc.stderr


def test_herbst_flies_the_study_paths_as_run_does_ctrl_c_keeps_what_finished_and_force_reruns(
        tmp_path, coarse_reference, capsys):
    study = make_study(tmp_path, coarse_reference, duration_s=None)     # the reference's 14 s
    out = tmp_path / "out"
    proc = start("herbst", "--study", str(study), "--out", str(out), "--jobs", "1")
    first = out / "runs" / VARIANTS[1][0] / "0001-case"     # the second variant's flight

    def flying() -> bool:      # the second flight's folder staged: from then until it lands, a fraction of a second
        return any(first.parent.glob(f".{first.name}.partial-*"))
    wait_for(proc, flying, poll_s=0.002)
    status, err = interrupt(proc)
    assert_interrupted(status, err)
    kept = out / "runs" / VARIANTS[0][0] / "0001-case"
    meta = json.loads((kept / "meta.json").read_text())
    assert meta["status"] == "completed", meta["reason"]      # the aero path resolved from the case file
    assert meta["aircraft"]["aero_file"] == str(AERO_XML)
    assert meta["scenario"]["reference"]["file"] == str((out / "spec" / "optimise" / "min-time.csv").resolve())
    assert (out / "spec" / "optimise" / "min-time.json").is_file()
    assert not (first / "meta.json").exists() and not leftovers(out)

    assert main(["herbst", "--study", str(study), "--out", str(out)]) == 2     # refuses the earlier output
    assert "--force" in capsys.readouterr().err
    stamp = (kept / "log.csv").stat().st_mtime_ns
    (study / "scenarios" / "case.toml").write_text(
        (study / "scenarios" / "case.toml").read_text().replace("[simulation]", "[simulation]\nduration_s = 1.0"))
    assert main(["herbst", "--study", str(study), "--out", str(out), "--force", "--jobs", "1"]) == 0
    rows = (out / "summary.csv").read_text().splitlines()
    assert len(rows) == 1 + len(VARIANTS) and all(",completed," in row for row in rows[1:])
    assert (kept / "log.csv").stat().st_mtime_ns != stamp and not leftovers(out)
