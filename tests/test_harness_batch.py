"""``harv batch``: sweeps, summary, local and Dask executors giving the same logs, failures that do
not stop the others, a killed worker, Ctrl-C and --resume."""

import csv
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from harness.batch import _run_local, expand_spec
from harness.cli import main
from processes import children, workers

REPO = Path(__file__).resolve().parent.parent

SCENARIO = """
[initial]
trim = true
mach = 0.5
h_m = 3000.0
[simulation]
duration_s = 1.0
[controller]
type = "open-loop"
"""


def write(tmp_path: Path, spec: str, duration_s: float = 1.0) -> Path:
    (tmp_path / "level.toml").write_text(SCENARIO.replace("duration_s = 1.0", f"duration_s = {duration_s}"))
    path = tmp_path / "spec.toml"
    path.write_text(spec)
    return path


def summary(out: Path) -> list[dict]:
    with open(out / "summary.csv") as fh:
        return list(csv.DictReader(fh))


def test_sweep_crossed_with_override_sets_gives_one_run_each(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = [3000.0, 6000.0]\n'
                           '[[overrides]]\ncontroller.rudder_deg = 1.0\n[[overrides]]\ncontroller.rudder_deg = -1.0\n')
    assert main(["batch", str(spec), "--out", str(tmp_path / "out"), "--jobs", "2"]) == 0
    rows = summary(tmp_path / "out")
    assert [r["run"] for r in rows] == ["0001-level", "0002-level", "0003-level", "0004-level"]
    assert [(r["initial.h_m"], r["controller.rudder_deg"]) for r in rows] == \
        [("3000.0", "1.0"), ("3000.0", "-1.0"), ("6000.0", "1.0"), ("6000.0", "-1.0")]
    assert all(r["status"] == "completed" for r in rows)
    assert float(rows[0]["max_abs_beta_deg"]) > 0.0 and float(rows[0]["nz_max_g"]) > 0.5
    meta = json.loads((tmp_path / "out" / "0003-level" / "meta.json").read_text())
    assert meta["overrides"] == {"initial.h_m": 6000.0, "controller.rudder_deg": 1.0}
    assert meta["initial"]["h_m"] == pytest.approx(6000.0)


def test_a_sweep_over_faults_lists_flies_each_list(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\n'
                           'faults = [[{ at_s = 0.5, effector = "rudder", kind = "stuck" }], []]\n')
    assert main(["batch", str(spec), "--out", str(tmp_path / "out"), "--jobs", "1"]) == 0
    faults = [json.loads((tmp_path / "out" / f"000{n}-level" / "meta.json").read_text())["faults"] for n in (1, 2)]
    assert [f["fault"] for f in faults[0]] == [{"at_s": 0.5, "kind": "stuck", "known": False, "effector": "rudder"}]
    assert faults[1] == []


def test_a_run_that_fails_is_recorded_and_the_others_complete(tmp_path):
    # 20 km at Mach 0.1 cannot be trimmed: that run fails at run time, after validation
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[[overrides]]\ninitial.h_m = 3000.0\n'
                           '[[overrides]]\ninitial.mach = 0.1\ninitial.h_m = 20000.0\n'
                           '[[overrides]]\ninitial.h_m = 4000.0\n')
    assert main(["batch", str(spec), "--out", str(tmp_path / "out"), "--jobs", "2"]) == 1
    rows = summary(tmp_path / "out")
    assert [r["status"] for r in rows] == ["completed", "failed", "completed"]
    assert "could not trim" in rows[1]["reason"]
    meta = json.loads((tmp_path / "out" / "0002-level" / "meta.json").read_text())
    assert meta["status"] == "failed" and "InputError" in meta["traceback"]


def test_local_and_dask_executors_give_identical_logs(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ncontroller.aileron_deg = [2.0, -3.0]\n')
    assert main(["batch", str(spec), "--out", str(tmp_path / "local"), "--jobs", "2"]) == 0
    assert main(["batch", str(spec), "--out", str(tmp_path / "dask"), "--jobs", "2", "--executor", "dask"]) == 0
    for run in ("0001-level", "0002-level"):
        local = (tmp_path / "local" / run / "log.csv").read_bytes()
        assert local == (tmp_path / "dask" / run / "log.csv").read_bytes()
        assert len(local) > 10_000
    assert [r["status"] for r in summary(tmp_path / "dask")] == ["completed", "completed"]


def test_an_existing_dask_scheduler_gives_the_same_logs(tmp_path):
    from distributed import LocalCluster
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ncontroller.rudder_deg = [2.0]\n')
    assert main(["batch", str(spec), "--out", str(tmp_path / "local"), "--jobs", "1"]) == 0
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        assert main(["batch", str(spec), "--out", str(tmp_path / "remote"), "--executor", "dask",
                     "--scheduler", cluster.scheduler_address]) == 0
    assert (tmp_path / "local" / "0001-level" / "log.csv").read_bytes() == \
        (tmp_path / "remote" / "0001-level" / "log.csv").read_bytes()


def test_the_local_cluster_workers_run_with_the_bounded_dask_settings():
    """Flat worker memory over a long batch needs DASK_CONFIG in each worker process, not only here."""
    from distributed import Client

    from harness.batch import DASK_CONFIG, local_cluster

    def settings() -> dict:
        import dask
        return {key: dask.config.get(key) for key in DASK_CONFIG}

    with local_cluster(1) as cluster, Client(cluster) as client:
        assert list(client.run(settings).values()) == [DASK_CONFIG]
    assert settings() != DASK_CONFIG     # this process keeps Dask's defaults


# Simulated seconds of the runs a test kills or interrupts: a few seconds of wall time (open loop at
# about 65,000 steps/s), so that the kill or the interrupt lands while a run flies, on a slow or
# busy machine too.
LONG_S = 1500.0


def _as_from_a_terminal() -> None:
    """Ctrl-C at a terminal reaches a foreground job with SIGINT at its default; a CI runner may start
    the tests as a background job of a non-interactive shell, which leaves SIGINT ignored (inherited)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start_batch(spec: Path, out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "harness.cli", "batch", str(spec), "--out", str(out), *extra],
                            cwd=REPO, start_new_session=True, preexec_fn=_as_from_a_terminal,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(condition, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.02)


def test_a_killed_worker_marks_its_run_failed(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = [3000.0, 4000.0]\n', LONG_S)
    proc = _start_batch(spec, tmp_path / "out", "--jobs", "2")
    _wait_for(lambda: len(workers(proc.pid)) == 2)
    time.sleep(0.5)           # both flying (a worker killed before it is sent a run has none to fail)
    os.kill(workers(proc.pid)[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1, err
    rows = summary(tmp_path / "out")
    assert sorted(r["status"] for r in rows) == ["completed", "failed"]
    failed = next(r for r in rows if r["status"] == "failed")
    assert failed["reason"] == "worker killed by SIGKILL"
    assert not (tmp_path / "out" / failed["run"] / "meta.json").exists()


def test_one_worker_flies_run_after_run_and_a_dead_one_is_replaced(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = [3000.0, 4000.0, 5000.0]\n', LONG_S)
    proc = _start_batch(spec, tmp_path / "out", "--jobs", "1")
    _wait_for(lambda: workers(proc.pid))
    first = workers(proc.pid)
    _wait_for(lambda: (tmp_path / "out" / "0001-level" / "meta.json").is_file(), 120.0)
    time.sleep(0.5)           # into the second run (a few seconds long)
    assert workers(proc.pid) == first      # the second run is flown by the worker of the first
    os.kill(first[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1, err
    rows = {r["run"]: r for r in summary(tmp_path / "out")}
    assert rows["0001-level"]["status"] == "completed" and rows["0003-level"]["status"] == "completed"
    assert rows["0002-level"]["status"] == "failed"
    assert rows["0002-level"]["reason"] == "worker killed by SIGKILL"


def _local_batch_ending_a_worker_after_the_first_run(tmp_path, signum) -> list[dict]:
    """``_run_local`` on three short runs with one worker, ``signum`` sent to the worker as the
    first run's row arrives (the worker idle, waiting for its next run); the rows it gave."""
    runs = expand_spec(write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = [3000.0, 4000.0, 5000.0]\n'))
    rows: list[dict] = []

    def finished(row):
        rows.append(row)
        if len(rows) == 1:
            for child in _batch_workers():
                os.kill(child.pid, signum)
                child.join()

    # the workers fork from this process and keep its SIGINT: at its default, as from a terminal
    # (a CI runner may start the tests with SIGINT ignored, and an ignored one would not end them)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        flight = threading.Thread(target=lambda: rows.append(_catching(_run_local, runs, tmp_path / "out", 1,
                                                                       finished)), daemon=True)
        flight.start()
        flight.join(120.0)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert not flight.is_alive(), "the batch hangs"
    return rows


def _batch_workers() -> list:
    """This process's children that are the local executor's workers (not a process an earlier
    test's Dask cluster may still be closing)."""
    return [child for child in multiprocessing.active_children() if child.name == "harv-worker"]


def _catching(function, *args):
    try:
        function(*args)
    except KeyboardInterrupt:
        return "KeyboardInterrupt"
    return "returned"


def test_a_worker_that_dies_between_runs_is_replaced(tmp_path):
    rows = _local_batch_ending_a_worker_after_the_first_run(tmp_path, signal.SIGKILL)
    assert rows[-1] == "returned"
    assert [(r["run"], r["status"]) for r in rows[:-1]] == [
        ("0001-level", "completed"), ("0002-level", "completed"), ("0003-level", "completed")]


def test_sigint_that_ends_an_idle_worker_ends_the_batch(tmp_path):
    rows = _local_batch_ending_a_worker_after_the_first_run(tmp_path, signal.SIGINT)
    assert rows[-1] == "KeyboardInterrupt" and [r["run"] for r in rows[:-1]] == ["0001-level"]


def test_a_killed_worker_fails_its_run_whatever_an_earlier_attempt_left(tmp_path):
    # a resumed run that failed before still has its old meta.json while it is flown again
    runs = expand_spec(write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\n'
                                       f'simulation.duration_s = [1.0, {LONG_S}]\n'))
    old = tmp_path / "out" / runs[1]["id"] / "meta.json"
    old.parent.mkdir(parents=True)
    old.write_text(json.dumps({"status": "failed", "reason": "RuntimeError: the earlier attempt", "metrics": {}}))
    os.utime(old, (time.time() - 3600.0,) * 2)
    rows: list[dict] = []

    def finished(row):
        rows.append(row)
        if len(rows) == 1:          # into the long run: its worker killed
            threading.Timer(0.5, lambda: [os.kill(c.pid, signal.SIGKILL) for c in _batch_workers()]).start()

    _run_local(runs, tmp_path / "out", 1, finished)
    assert [(r["status"], r["reason"]) for r in rows] == [("completed", ""), ("failed", "worker killed by SIGKILL")]


def test_ctrl_c_keeps_finished_runs_and_resume_completes_the_rest(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = [3000.0, 4000.0, 5000.0]\n', LONG_S / 2)
    out = tmp_path / "out"
    proc = _start_batch(spec, out, "--jobs", "1")
    _wait_for(lambda: (out / "0001-level" / "meta.json").exists())
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "--resume" in err
    first = (out / "0001-level" / "log.csv").read_bytes()
    assert json.loads((out / "0001-level" / "meta.json").read_text())["status"] == "completed"
    assert not (out / "0003-level" / "meta.json").exists()
    assert [r["run"] for r in summary(out)][0] == "0001-level"
    stamp = (out / "0001-level" / "log.csv").stat().st_mtime_ns

    assert main(["batch", str(spec), "--out", str(out)]) == 2             # refuses to start over
    assert main(["batch", str(spec), "--out", str(out), "--resume"]) == 0
    rows = summary(out)
    assert [r["status"] for r in rows] == ["completed"] * 3
    assert (out / "0001-level" / "log.csv").stat().st_mtime_ns == stamp   # not flown again
    assert (out / "0001-level" / "log.csv").read_bytes() == first
    assert not list(out.glob("*/.*.tmp"))


@pytest.mark.parametrize("spec,expected", [
    ('scenario = ["level.toml"]', "spec.toml: unknown key scenario (did you mean 'scenarios'?)"),
    ("scenarios = []", "spec.toml: scenarios: expected a non-empty list of scenario file paths"),
    ('scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = 3000.0',
     "spec.toml: [sweep] initial.h_m: expected a non-empty list of values, got 3000.0"),
    ('scenarios = ["level.toml"]\n[sweep]\ninitial.h_n = [1.0]',
     "level.toml: spec.toml run 0001-level unknown key [initial] h_n (did you mean 'h_m'?)"),
    ('scenarios = ["level.toml"]\n[sweep]\ninitial.mach = [0.5, 5.0]',
     "level.toml: spec.toml run 0002-level [initial] mach: expected a number in [0.01, 3], got 5.0"),
    ('scenarios = ["nope.toml"]', "nope.toml: scenario file not found"),
    ('scenarios = ["level.toml"]\n[sweep]\nfaults = [{ at_s = 0.5, effector = "rudder", kind = "stuck" }]',
     "spec.toml: [sweep] faults: each value is one run's whole [[faults]] list, got {'at_s': 0.5"),
])
def test_bad_spec_is_refused_and_nothing_is_written(tmp_path, capsys, spec, expected):
    path = write(tmp_path, spec)
    assert main(["batch", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert expected in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def _dask_workers(pid: int) -> list[int]:
    def cmdline(k: int) -> str:
        try:
            with open(f"/proc/{k}/cmdline", "rb") as fh:
                return fh.read().decode(errors="replace")
        except OSError:           # the process ended after it was listed
            return ""
    return [k for k in children(pid) if "spawn_main" in cmdline(k)]


def _flying(pids: list[int]) -> list[int]:
    """Workers that have loaded JSBSim: a run is under way there (imported only inside a run)."""
    def has_jsbsim(k: int) -> bool:
        try:
            with open(f"/proc/{k}/maps") as fh:
                return "_jsbsim" in fh.read()
        except OSError:
            return False
    return [k for k in pids if has_jsbsim(k)]


def test_a_killed_dask_worker_marks_its_run_failed(tmp_path):
    spec = write(tmp_path, 'scenarios = ["level.toml"]\n[sweep]\ninitial.h_m = [3000.0, 4000.0]\n', LONG_S)
    proc = _start_batch(spec, tmp_path / "out", "--jobs", "2", "--executor", "dask")
    _wait_for(lambda: _flying(_dask_workers(proc.pid)))
    os.kill(_flying(_dask_workers(proc.pid))[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=180)
    assert proc.returncode == 1, err
    rows = summary(tmp_path / "out")
    assert sorted(r["status"] for r in rows) == ["completed", "failed"]
    assert next(r for r in rows if r["status"] == "failed")["reason"].startswith("worker died")
