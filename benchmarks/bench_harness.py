"""Harness speed against bare JSBSim, in one process: f18harv trimmed at 7620 m, Mach 0.4.

    .venv/bin/python benchmarks/bench_harness.py [--seconds 60] [--repeat 3]
    .venv/bin/python benchmarks/bench_harness.py --batch 40 --memory 100 1000
    .venv/bin/python benchmarks/bench_harness.py --dask-memory 100 1000

Prints steps per second of (1) bare ``FGFDMExec.run()``, (2) the harness loop with the open-loop
controller and logging into the preallocated array (goal: ratio harness/bare >= 0.5), (3) the same
plus writing ``log.csv``, and (4) the harness with the DI controller (``controllers.ndi``) tracking
the paper's reference for 10 s. Best of ``--repeat`` runs each, (1)-(3) interleaved; timed in CPU
time of this process, so that time the shared machine gives to other processes does not count.
``--batch N``: throughput of ``harv batch`` (local executor, N runs of 2 s) on 1 and on 2 processes
(goal >= 1.8x). ``--memory N...``: peak RSS of the batch process and of the largest run process
after batches of N runs of 1 s (memory should not grow with N); ``--dask-memory N...`` peak and
current RSS of one long-lived Dask worker (``harness.batch.local_cluster``) after ``harv batch
--executor dask`` has flown N runs on it in all (the goal: flat from 100 to 1000 runs).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import resource
import tempfile
import time
from pathlib import Path
from typing import Any

import aircraft
from aircraft.model import load_airframe, load_plant
from aircraft.units import DEG_PER_RAD
from controllers.ndi import NDIController, NDIParams
from controllers.openloop import OpenLoopController, OpenLoopParams
from harness import runlog
from harness.adapter import InitialCondition, JSBSimAdapter
from harness.batch import local_cluster, run_batch
from harness.simulation import DepartureLimits, Simulation, SimulationConfig
from trajectory.reference import read_reference

RATE_HZ = 120.0
H_M, MACH = 7620.0, 0.4
EFFECTORS = load_plant().effectors


def _already_there(adapter: JSBSimAdapter) -> None:
    """The Simulation's ``initialise`` for an adapter trimmed or set up before it is built."""


def _trimmed() -> JSBSimAdapter:
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", RATE_HZ, EFFECTORS)
    adapter.trim(MACH * adapter.speed_of_sound_mps(H_M), H_M)
    return adapter


def bare(n_steps: int) -> float:
    adapter = _trimmed()
    run = adapter.fdm.run
    t0 = time.process_time()
    for _ in range(n_steps):
        run()
    return n_steps / (time.process_time() - t0)


def harness(seconds: float, write: bool) -> float:
    adapter = _trimmed()
    lo, hi = load_airframe().aero.alpha_range_deg
    limits = DepartureLimits(lo / DEG_PER_RAD, hi / DEG_PER_RAD, 0.5236, 15.0)
    controller = OpenLoopController(OpenLoopParams({}), EFFECTORS, adapter.commands())
    simulation = Simulation(adapter, controller, None, SimulationConfig(seconds, 1, limits), _already_there,
                            initialised=True)
    t0 = time.process_time()
    log = simulation.run()
    if write:
        with tempfile.TemporaryDirectory() as tmp:
            runlog.write_log(Path(tmp), log.columns, log.table())
    elapsed = time.process_time() - t0
    assert log.status == "completed", log.reason
    return log.jsbsim_steps / elapsed


SCENARIO = """
[initial]
trim = true
mach = 0.4
h_m = 7620.0
[simulation]
duration_s = {duration_s}
[controller]
type = "open-loop"
"""


def batch(n_runs: int, jobs: int, duration_s: float, first_seed: int = 0, **executor: Any) -> float:
    """Runs per second of a batch (``harv batch``, local executor unless ``executor`` says otherwise)
    of ``n_runs`` identical runs, differing only in seed."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "level.toml").write_text(SCENARIO.format(duration_s=duration_s))
        (folder / "spec.toml").write_text(f'scenarios = ["level.toml"]\n[sweep]\n'
                                          f'simulation.seed = {list(range(first_seed, first_seed + n_runs))}\n')
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):
            assert run_batch(folder / "spec.toml", folder / "out", jobs=jobs, **executor) == 0
        return n_runs / (time.perf_counter() - t0)


def harness_ndi(seconds: float) -> float:
    """The DI controller tracking the paper's collocation reference from its start (v 100 m/s)."""
    params = NDIParams.from_mapping({}, "benchmark")
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", RATE_HZ, EFFECTORS, params.resolved_limit_set)
    reference = read_reference(Path(__file__).resolve().parent.parent / "runs" / "optimise" / "paper-collocation.csv")
    alpha0 = reference.at(0.0)[reference.channels.index("alpha_rad")]
    adapter.set_initial(InitialCondition(v_mps=100.0, h_m=1000.0, alpha_rad=alpha0))
    airframe = load_airframe()
    lo, hi = airframe.aero.alpha_range_deg
    limits = DepartureLimits(lo / DEG_PER_RAD, hi / DEG_PER_RAD, 0.5236, 15.0)
    simulation = Simulation(adapter, NDIController(params, airframe, 1.0 / RATE_HZ), reference,
                            SimulationConfig(seconds, 1, limits), _already_there, initialised=True)
    t0 = time.process_time()
    log = simulation.run()
    return log.jsbsim_steps / (time.process_time() - t0)


def _worker_rss_mib() -> tuple[float, float]:
    """(peak, current) RSS of the calling process, MiB."""
    import psutil   # a dependency of distributed
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, psutil.Process().memory_info().rss / 2**20


def dask_memory(counts: list[int]) -> None:
    """RSS of one long-lived Dask worker (``harness.batch.local_cluster``) after ``harv batch`` has
    flown ``counts`` runs of 1 s on it in all (one batch per count, each adding the difference)."""
    from distributed import Client

    with local_cluster(1) as cluster, Client(cluster) as client:
        done = 0
        for n in counts:
            rate = batch(n - done, 1, 1.0, first_seed=done, executor="dask", scheduler=cluster.scheduler_address)
            done = n
            peak, now = list(client.run(_worker_rss_mib).values())[0]
            own, _ = _worker_rss_mib()
            print(f"dask worker after {n:5d} runs ({rate:.1f} runs/s): peak RSS {peak:.1f} MiB, now {now:.1f} MiB; "
                  f"batch process (client and scheduler) peak RSS {own:.1f} MiB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--batch", type=int, metavar="N", help="measure batch throughput with N runs instead")
    ap.add_argument("--memory", type=int, nargs="+", metavar="N", help="peak RSS after batches of N runs")
    ap.add_argument("--dask-memory", type=int, nargs="+", metavar="N",
                    help="peak RSS of one Dask worker after N runs (cumulative)")
    args = ap.parse_args()
    if args.dask_memory:
        dask_memory(args.dask_memory)
        return
    if args.batch or args.memory:
        if args.batch:
            one, two = batch(args.batch, 1, 2.0), batch(args.batch, 2, 2.0)
            print(f"harv batch, {args.batch} runs of 2 s: 1 process {one:.2f} runs/s, 2 processes {two:.2f} runs/s,"
                  f" speed-up {two / one:.2f}x (goal >= 1.8x)")
        for n in args.memory or ():
            rate = batch(n, 2, 1.0)
            parent = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
            print(f"after a batch of {n:5d} runs ({rate:.1f} runs/s): peak RSS batch process {parent:.0f} MiB, "
                  f"largest run process {child:.0f} MiB")
        return
    n = int(args.seconds * RATE_HZ)
    # interleaved, so that a slow spell of the (shared) machine hits all three alike
    runs = [(bare(n), harness(args.seconds, False), harness(args.seconds, True)) for _ in range(args.repeat)]
    b, h, hw = (max(x) for x in zip(*runs))

    def spread(i: int) -> str:
        ratios = [r[i] / r[0] for r in runs]
        return f"(each repeat {min(ratios):.2f}-{max(ratios):.2f})"

    print(f"{n} steps of f18harv at {RATE_HZ:g} Hz, best of {args.repeat}")
    print(f"bare JSBSim                 {b:10.0f} steps/s")
    print(f"harness, open loop + log    {h:10.0f} steps/s   ratio {h / b:.2f}   {spread(1)}   goal >= 0.5")
    print(f"  ... and writing log.csv   {hw:10.0f} steps/s   ratio {hw / b:.2f}   {spread(2)}   "
          "(formats every value, %.9g)")
    d = max(harness_ndi(min(args.seconds, 10.0)) for _ in range(args.repeat))
    print(f"harness, DI controller + log{d:10.0f} steps/s   ratio {d / b:.2f}   (10 s of the Herbst reference)")


if __name__ == "__main__":
    main()
