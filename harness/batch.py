"""``harv batch``: many runs from one spec, in parallel, each in its own folder.

A spec (TOML) lists base scenarios and how to vary them; paths are relative to the spec::

    scenarios = ["demo-level.toml"]        # required
    [sweep]                                # optional: Cartesian product of these lists
    initial.h_m = [3000.0, 7620.0]
    [[overrides]]                          # optional: override sets, each crossed with the sweep
    simulation.duration_s = 5.0
    faults = [{ at_s = 2.0, effector = "rudder", kind = "stuck" }]   # a run's [[faults]], all of them

(In ``[sweep]``, ``faults`` lists such lists, one per point: ``faults = [[{ ... }], []]``.)

Runs are numbered in that order (scenario, sweep point, override set): ``DIR/0001-<scenario>/``
holds ``log.csv`` and ``meta.json``; ``DIR/batch.json`` the run list; ``DIR/summary.csv`` one row
per finished run: appended as runs finish, and written in run order when the batch ends or is
interrupted. Executors: ``local`` (at most ``jobs`` forked worker processes, each flying run after run) or
``dask`` (a LocalCluster, or an existing scheduler, ``--scheduler``). A Dask worker flies its run
in a temporary folder of its own and sends the files back; this process writes them, so workers
on other machines need no access to ``--out``, but they need harv installed at the same version
(checked before the first run) and the spec's input files (scenarios, references, aero files) at
the same paths. A run that crashes is "failed" with its error; a worker that dies marks its run
"failed"; Ctrl-C (SIGINT to the batch, or to a worker of the local executor) stops, keeping
finished runs (exit 130). Started with SIGINT ignored (a background job of a script), the batch
and its workers ignore it, as every harv command does. ``--resume`` runs what is not finished (runs without a meta.json,
or "failed"). ``--out`` must not exist or be empty; ``--resume`` completes the batch begun there,
``--force`` removes the folder first and starts afresh. The LocalCluster's workers run with
``DASK_CONFIG``; an existing cluster's workers keep their own configuration (set the same keys
there for flat memory).
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import multiprocessing
import multiprocessing.connection
import os
import shutil
import signal
import sys
import tempfile
import time
import tomllib
import traceback
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from aircraft.errors import InputError, did_you_mean
from aircraft.files import atomic_write, check_out_dir, remove_partial_dirs, staged_dir
from aircraft.interrupts import sigint_held
from harness import progress, runlog
from harness.metrics import METRIC_NAMES
from harness.run import check_scenario_properties, run_scenario
from harness.scenario import load_scenario

if TYPE_CHECKING:
    from distributed import LocalCluster

SPEC_KEYS = ("scenarios", "sweep", "overrides")
BATCH_FILE = "batch.json"
SUMMARY_FILE = "summary.csv"
FINISHED = ("completed", "departed")

# Dask settings of the LocalCluster harv batch starts (keys of distributed.yaml). A dead worker fails
# its run instead of the run being retried elsewhere. Dask's own bookkeeping is bounded so that a
# worker's memory stays flat over a long batch (benchmarks/bench_harness.py --dask-memory): the
# statistical profiler keeps a tree of sampled stacks per second for 1000 s, and the developers'
# logs (worker transitions, stimuli, messages sent; scheduler transitions, events) 1000 entries each,
# which a batch fills over its first few hundred runs.
DASK_CONFIG = {
    "distributed.scheduler.allowed-failures": 0,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.low-level-log-length": 100,
}


def _flatten(table: dict, where: str, prefix: str = "") -> dict:
    out = {}
    for key, value in table.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flatten(value, where, dotted + "."))
        elif dotted == "faults" and isinstance(value, list):     # a run's whole [[faults]] list
            out[dotted] = value
        elif "." not in dotted:
            raise InputError(f"{where} {dotted}: expected section.key (e.g. initial.h_m), or faults = [...]")
        else:
            out[dotted] = value
    return out


def expand_spec(spec_path: Path, extra_overrides: Callable[[Path], dict] | None = None) -> list[dict]:
    """The runs of a spec, each {"id", "scenario" (absolute path), "overrides"}, every one validated.
    ``extra_overrides(scenario path)``: overrides added to every run of that scenario (after the
    spec's own; their paths absolute)."""
    spec_path = Path(spec_path).resolve()
    try:
        spec = tomllib.loads(spec_path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"{spec_path}: batch spec not found") from None
    except IsADirectoryError:
        raise InputError(f"{spec_path}: a folder, not a batch spec") from None
    except NotADirectoryError:
        raise InputError(f"{spec_path}: batch spec not found (a file in its path is not a folder)") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"{spec_path}: not valid TOML: {err}") from None
    for key in spec:
        if key not in SPEC_KEYS:
            raise InputError(f"{spec_path}: unknown key {key}{did_you_mean(key, SPEC_KEYS)}; "
                             f"expected one of {', '.join(SPEC_KEYS)}")
    scenarios = spec.get("scenarios")
    if not isinstance(scenarios, list) or not scenarios or not all(isinstance(s, str) for s in scenarios):
        raise InputError(f"{spec_path}: scenarios: expected a non-empty list of scenario file paths")
    sweep = spec.get("sweep", {})
    if not isinstance(sweep, dict):
        raise InputError(f"{spec_path}: sweep: expected a [sweep] table of lists")
    sweep = _flatten(sweep, f"{spec_path}: [sweep]")
    for key, values in sweep.items():
        if not isinstance(values, list) or not values:
            raise InputError(f"{spec_path}: [sweep] {key}: expected a non-empty list of values, got {values!r}")
        if key == "faults":      # each point is a run's whole list, as in [[overrides]]
            bad = [v for v in values if not (isinstance(v, list) and all(isinstance(e, dict) for e in v))]
            if bad:
                raise InputError(f"{spec_path}: [sweep] faults: each value is one run's whole [[faults]] list, "
                                 f"got {bad[0]!r}; e.g. faults = [[{{ at_s = 1.0, effector = \"rudder\", "
                                 f"kind = \"stuck\" }}], []]")
    override_sets = spec.get("overrides", [{}])
    if not isinstance(override_sets, list) or not all(isinstance(o, dict) for o in override_sets):
        raise InputError(f"{spec_path}: overrides: expected [[overrides]] tables")
    override_sets = [_flatten(o, f"{spec_path}: [[overrides]]") for o in override_sets] or [{}]
    runs = []
    points = list(itertools.product(*sweep.values()))
    for scenario in scenarios:
        path = (spec_path.parent / scenario).resolve()
        for point in points:
            for extra in override_sets:
                both = set(sweep) & set(extra)
                if both:
                    raise InputError(f"{spec_path}: {sorted(both)[0]}: given in [sweep] and in [[overrides]]")
                overrides = {**dict(zip(sweep, point)), **extra}
                if extra_overrides is not None:
                    overrides.update(extra_overrides(path))
                run_id = f"{len(runs) + 1:04d}-{path.stem}"
                sc = load_scenario(path, overrides, override_base=spec_path.parent,
                                   override_origin=f"{spec_path.name} run {run_id}")
                check_scenario_properties(sc, f"{spec_path}: run {run_id}")
                runs.append({"id": run_id, "scenario": str(path), "overrides": overrides,
                             "override_base": str(spec_path.parent)})
    return runs


def execute(run: dict, out_dir: str) -> dict:
    """Fly one run into ``out_dir/<id>``; a crash becomes a "failed" meta.json. Returns its summary row."""
    run_dir = Path(out_dir) / run["id"]
    t0 = time.perf_counter()
    try:
        sc = load_scenario(run["scenario"], run["overrides"], override_base=Path(run["override_base"]),
                           override_origin=f"run {run['id']}")
        meta = run_scenario(sc, run_dir, force=True)     # an unfinished or failed run's folder is the batch's
    except Exception as err:    # a crashed run is recorded, and the batch goes on
        meta = {"status": "failed", "reason": f"{type(err).__name__}: {err}".splitlines()[0],
                "traceback": traceback.format_exc(), "scenario_file": run["scenario"],
                "overrides": run["overrides"], "wall_time_s": time.perf_counter() - t0, "metrics": {}}
        runlog.write_meta(run_dir, meta)
    return summary_row(run, meta)


def execute_remote(run: dict) -> tuple[dict, dict[str, bytes]]:
    """``execute`` on a Dask worker, which may be another machine: the run is flown in a temporary
    folder of the worker's own, and its summary row comes back with its files' bytes (``log.csv``,
    ``meta.json``, figures) for the client to write under ``--out``: no shared file system."""
    with tempfile.TemporaryDirectory(prefix="harv-run-") as work:
        row = execute(run, work)
        run_dir = Path(work) / run["id"]
        files = {p.name: p.read_bytes() for p in sorted(run_dir.iterdir()) if p.is_file()}
    return row, files


def write_run_files(run_dir: Path, files: dict[str, bytes]) -> None:
    """A run's files as a worker returned them, written whole into ``run_dir`` (replacing it)."""
    with staged_dir(run_dir, force=True) as stage:
        for name, data in files.items():
            (stage / name).write_bytes(data)


def summary_row(run: dict, meta: dict) -> dict:
    row = {"run": run["id"], "scenario": Path(run["scenario"]).name, **run["overrides"],
           "status": meta["status"], "reason": meta.get("reason", ""), "wall_time_s": meta.get("wall_time_s")}
    metrics = meta.get("metrics", {})
    row.update({k: metrics.get(k) for k in METRIC_NAMES})
    row.update({k: v for k, v in metrics.items() if k not in row})   # the aircraft's: saturation per limit key
    return row


def _failed_row(run: dict, reason: str) -> dict:
    return summary_row(run, {"status": "failed", "reason": reason})


class Summary:
    """``summary.csv``: one row per finished run, overrides as columns. ``write`` writes it whole,
    every row in run order (``run_batch`` does at the start, at the end and on Ctrl-C); ``add``
    appends a finished run's row (one write, SIGINT held), so that a batch costs time linear in its
    size. A row with a column the file lacks (another aircraft's saturation keys) writes it anew."""

    def __init__(self, out_dir: Path, runs: list[dict], rows: dict[str, dict]):
        self.path, self.runs, self.rows = out_dir / SUMMARY_FILE, runs, rows
        self.columns: list[str] = []

    def _ordered(self) -> list[dict]:
        return [self.rows[run["id"]] for run in self.runs if run["id"] in self.rows]

    def _lines(self, rows: list[dict], header: bool = False) -> str:
        fh = io.StringIO()
        w = csv.DictWriter(fh, fieldnames=self.columns, extrasaction="ignore", lineterminator="\n")
        if header:
            w.writeheader()
        w.writerows({k: ("" if v is None else v) for k, v in row.items()} for row in rows)
        return fh.getvalue()

    def write(self) -> None:
        keys = list(dict.fromkeys(k for run in self.runs for k in run["overrides"]))
        columns = ["run", "scenario", *keys, "status", "reason", "wall_time_s", *METRIC_NAMES]
        rows = self._ordered()
        self.columns = columns + list(dict.fromkeys(k for row in rows for k in row if k not in columns))
        text = self._lines(rows, header=True)
        atomic_write(self.path, lambda fh: fh.write(text))

    def add(self, row: dict) -> None:
        self.rows[row["run"]] = row
        if any(k not in self.columns for k in row):
            self.write()
            return
        line = self._lines([row])
        with sigint_held(), open(self.path, "a", encoding="utf-8", newline="") as fh:
            fh.write(line)


def _worker(conn, out_dir: str) -> None:
    """A forked worker of the local executor: flies the runs it is sent, one at a time, and
    answers each with its id once its files are written; None ends it."""
    # Ctrl-C ends an unfinished run without a meta.json; started with SIGINT ignored, the batch's
    # workers ignore it too, as the batch does
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})     # held by sigint_held in the parent
    while (run := conn.recv()) is not None:
        execute(run, out_dir)
        conn.send(run["id"])


def _exit_reason(code: int) -> str:
    if code < 0:
        return f"worker killed by {signal.Signals(-code).name}"
    return f"worker exited with status {code}"


def _run_local(todo: list[dict], out_dir: Path, jobs: int, finished) -> None:
    """At most ``jobs`` forked workers (no more than there are runs left), each flying run after
    run: a fork per run cost a quarter of a Monte Carlo run's CPU time (the copied pages of the
    parent's memory, touched again in every new process). A worker that dies marks the run it was
    flying failed (unless that run's ``meta.json`` was written since it was sent), and a new one
    takes its place; one that a Ctrl-C ended, busy or idle, ends the batch."""
    ctx = multiprocessing.get_context("fork")   # a forked worker starts in milliseconds, imports done
    runlog.code_versions()       # looked up once, here: each forked worker inherits them (else two git calls a run)
    pending = list(reversed(todo))
    workers: dict = {}           # connection -> [process, the run it flies (None: idle), when it was sent]

    def start():
        ours, theirs = ctx.Pipe()
        proc = ctx.Process(target=_worker, args=(theirs, str(out_dir)), name="harv-worker")
        # SIGINT held: a Ctrl-C that lands during a fork would otherwise raise KeyboardInterrupt
        # inside an at-fork hook (logging's), where Python prints and drops it, and the batch
        # would go on. Held, it is raised on leaving, once the worker is in the books.
        with sigint_held():
            proc.start()
            workers[ours] = [proc, None, 0.0]
        theirs.close()

    def ended(conn) -> None:
        """A worker that died: out of the books, its run failed (a Ctrl-C that reached it: the batch's)."""
        proc, run, sent_at = workers.pop(conn)
        proc.join()
        if proc.exitcode == -signal.SIGINT:
            raise KeyboardInterrupt
        if run is not None:
            meta = runlog.read_meta(out_dir / run["id"]) if _written_since(out_dir / run["id"], sent_at) else None
            finished(summary_row(run, meta) if meta else _failed_row(run, _exit_reason(proc.exitcode)))

    try:
        while pending or any(entry[1] is not None for entry in workers.values()):
            busy = sum(entry[1] is not None for entry in workers.values())
            while len(workers) < min(jobs, busy + len(pending)):
                start()
            for conn, entry in list(workers.items()):
                if entry[1] is None and pending:
                    with sigint_held():        # a Ctrl-C between the send and the books: on leaving
                        try:
                            conn.send(pending[-1])
                        except OSError:        # it died idle
                            ended(conn)
                            continue
                        entry[1:] = [pending.pop(), time.time()]
            if not any(entry[1] is not None for entry in workers.values()):
                continue                       # every worker it sent to had died: start others
            sentinels = {entry[0].sentinel: conn for conn, entry in workers.items()}
            ready = multiprocessing.connection.wait([*workers, *sentinels])
            for conn in {c if c in workers else sentinels[c] for c in ready}:
                with sigint_held():
                    try:
                        done = conn.recv() if conn.poll() else None
                    except (EOFError, OSError):    # it died: its end of the pipe is closed
                        done = None
                    proc, run, _ = workers[conn]
                    if run is not None and done == run["id"]:
                        meta = runlog.read_meta(out_dir / run["id"])
                        finished(summary_row(run, meta) if meta else _failed_row(run, "its run wrote no meta.json"))
                        workers[conn][1] = None
                    if done is None or not proc.is_alive():     # dead, after its answer or without one
                        ended(conn)
    finally:
        for conn, (proc, run, _) in workers.items():
            if run is None:
                try:
                    conn.send(None)
                except OSError:
                    pass
            else:
                proc.terminate()
        for proc, _, _ in workers.values():
            proc.join()


def _written_since(run_dir: Path, t: float) -> bool:
    """Whether ``run_dir/meta.json`` was written since ``t`` (time.time()): by the run sent then,
    not left by an earlier attempt of a resumed batch. A file's time comes from a coarser clock
    (a few ms) than time.time(): 50 ms of slack, far less than a run takes."""
    try:
        return (run_dir / runlog.META_NAME).stat().st_mtime >= t - 0.05
    except OSError:
        return False


def local_cluster(n_workers: int) -> LocalCluster:
    """A Dask LocalCluster of ``n_workers`` single-threaded worker processes, with ``DASK_CONFIG``."""
    import logging      # with dask and distributed: only for this executor

    import dask
    from distributed import LocalCluster

    with dask.config.set(DASK_CONFIG):    # the scheduler and the workers' nannies take it at start
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                            dashboard_address=None, silence_logs=logging.ERROR)


def check_worker_versions(client) -> None:
    """InputError unless every worker of ``client`` runs the client's versions (a commit that is
    unknown on either side, outside a git checkout, is not compared; a worker that dies meanwhile is
    left to fail its runs)."""
    here = runlog.code_versions()
    for address, theirs in sorted(client.run(runlog.code_versions, on_error="ignore").items()):
        for key, mine in here.items():
            if theirs.get(key) != mine and not (key == "git commit" and None in (mine, theirs.get(key))):
                raise InputError(f"--scheduler: worker {address} runs {key} {theirs.get(key)}, this harv "
                                 f"{mine}; install the same versions on every worker")


def _run_dask(todo: list[dict], out_dir: Path, jobs: int, scheduler: str | None, finished) -> None:
    from distributed import Client, as_completed
    from distributed.scheduler import KilledWorker

    cluster = None if scheduler else local_cluster(jobs)
    client = Client(scheduler or cluster)
    try:
        check_worker_versions(client)
        batch_key = uuid.uuid4().hex[:12]
        futures: dict = {}

        def submit(run: dict):
            future = client.submit(execute_remote, run, key=f"harv-{run['id']}-{batch_key}",
                                   pure=False, retries=0)
            futures[future] = run
            return future

        # Runs are handed to Dask a few per worker at a time, enough to keep every worker busy, so
        # that the scheduler holds a handful of tasks however long the batch.
        queue = iter(todo)
        in_flight = 2 * max(jobs, sum(client.nthreads().values()))
        done = as_completed([submit(run) for run in itertools.islice(queue, in_flight)])
        for future in done:
            run = futures.pop(future)       # dropped once read: Dask then frees the run's result
            following = next(queue, None)
            if following is not None:
                done.add(submit(following))
            try:
                row, files = future.result()
            except KilledWorker as err:
                finished(_failed_row(run, f"worker died: {err}".splitlines()[0]))
            except Exception as err:
                finished(_failed_row(run, f"{type(err).__name__}: {err}".splitlines()[0]))
            else:
                write_run_files(out_dir / run["id"], files)
                finished(row)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_batch(spec: str | Path, out_dir: Path, jobs: int | None = None, executor: str = "local",
              scheduler: str | None = None, resume: bool = False, force: bool = False,
              extra_overrides: Callable[[Path], dict] | None = None, reraise: bool = False,
              desc: str = "harv batch") -> int:
    """Run a spec into ``out_dir``. Returns 0 if no run failed, 1 if some did, 130 on Ctrl-C (with
    ``reraise``: KeyboardInterrupt once the summary of the finished runs is written). ``out_dir``
    must not hold files (``aircraft.files.check_out_dir``), unless ``resume`` (the same batch
    begun there) or ``force`` (removed first). ``extra_overrides(scenario path)`` adds overrides to
    every run of a scenario (``expand_spec``); ``desc`` labels the progress bar."""
    if jobs is not None and jobs < 1:
        raise InputError(f"--jobs {jobs}: expected a positive number of parallel runs")
    if scheduler and executor != "dask":
        raise InputError("--scheduler: only with --executor dask")
    if resume and force:
        raise InputError("--resume and --force: choose one (complete the batch in --out, or replace it)")
    runs = expand_spec(Path(spec), extra_overrides)
    out_dir = Path(out_dir)
    batch_file = out_dir / BATCH_FILE
    if resume and batch_file.is_file():
        try:
            begun = json.loads(batch_file.read_text())["runs"]
        except (OSError, ValueError, KeyError, TypeError):
            raise InputError(f"{batch_file}: not a batch file harv wrote; --force to replace the folder") from None
        if begun != runs:
            raise InputError(f"{batch_file}: the spec's runs differ from the batch begun in this folder")
        remove_partial_dirs(out_dir)        # runs cut short by a Ctrl-C or a killed worker
    else:
        try:
            check_out_dir(out_dir, force)
        except InputError as err:
            if batch_file.is_file():
                raise InputError(f"{out_dir}: already holds a batch; --resume to complete it, --force to start "
                                 f"it afresh, or another --out") from None
            raise err from None
        if force and out_dir.is_dir():
            shutil.rmtree(out_dir)
    jobs = jobs or os.cpu_count() or 1
    rows: dict[str, dict] = {}
    todo = []
    for run in runs:
        meta = runlog.read_meta(out_dir / run["id"]) if resume else None
        if meta is not None and meta.get("status") in FINISHED:
            rows[run["id"]] = summary_row(run, meta)
        else:
            todo.append(run)
    atomic_write(batch_file, lambda fh: json.dump({"spec": str(Path(spec).resolve()), "runs": runs},
                                                         fh, indent=2))
    summary = Summary(out_dir, runs, rows)
    summary.write()

    failures = 0
    with progress.bar(len(todo), desc, "run") as bar:
        def finished(row: dict) -> None:
            nonlocal failures
            failures += row["status"] == "failed"
            summary.add(row)
            bar.set_postfix(failed=failures)
            bar.update()

        try:
            if executor == "dask":
                _run_dask(todo, out_dir, jobs, scheduler, finished)
            else:
                _run_local(todo, out_dir, jobs, finished)
        except KeyboardInterrupt:
            for run in todo:        # runs that finished while the interrupt arrived
                meta = runlog.read_meta(out_dir / run["id"])
                if run["id"] not in rows and meta is not None and meta.get("status") in FINISHED:
                    rows[run["id"]] = summary_row(run, meta)
            summary.write()
            remove_partial_dirs(out_dir)
            if reraise:
                raise
            done = sum(1 for r in rows.values() if r["status"] in FINISHED)
            print(f"harv batch: interrupted; {done} of {len(runs)} runs finished in {out_dir}; "
                  f"complete them with --resume", file=sys.stderr)
            return 130
    summary.write()                    # in run order
    remove_partial_dirs(out_dir)       # a killed worker's unfinished run
    counts = {s: sum(1 for r in rows.values() if r["status"] == s) for s in ("completed", "departed", "failed")}
    print(f"harv batch: {len(runs)} runs: " + ", ".join(f"{n} {s}" for s, n in counts.items())
          + f"; {out_dir / SUMMARY_FILE}")
    return 1 if counts["failed"] else 0
