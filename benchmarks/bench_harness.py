"""Harness speed against bare JSBSim, in one process: f18harv trimmed at 7620 m, Mach 0.4.

    .venv/bin/python benchmarks/bench_harness.py [--seconds 60] [--repeat 3]

Prints steps per second of (1) bare ``FGFDMExec.run()``, (2) the harness loop with the open-loop
controller and logging into the preallocated array, (3) the same plus writing ``log.csv``, and the
ratios harness/bare (goal >= 0.5). Best of ``--repeat`` runs each.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import aircraft
from aircraft.model import load_airframe
from harness import runlog
from harness.adapter import JSBSimAdapter
from harness.loop import DepartureLimits, LoopConfig, fly
from harness.openloop import OpenLoopController, OpenLoopParams

RATE_HZ = 120.0
H_M, MACH = 7620.0, 0.4


def _trimmed() -> JSBSimAdapter:
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", RATE_HZ)
    adapter.trim(MACH * adapter.speed_of_sound_mps(H_M), H_M)
    return adapter


def bare(n_steps: int) -> float:
    adapter = _trimmed()
    run = adapter.fdm.run
    t0 = time.perf_counter()
    for _ in range(n_steps):
        run()
    return n_steps / (time.perf_counter() - t0)


def harness(seconds: float, write: bool) -> float:
    adapter = _trimmed()
    lo, hi = load_airframe().aero.alpha_range_deg
    limits = DepartureLimits(lo / 57.29577951308232, hi / 57.29577951308232, 0.5236, 15.0)
    controller = OpenLoopController(OpenLoopParams({}), adapter.throttle)
    t0 = time.perf_counter()
    log = fly(adapter, controller, None, LoopConfig(seconds, 1, limits))
    if write:
        with tempfile.TemporaryDirectory() as tmp:
            runlog.write_log(Path(tmp), log.columns, log.table())
    elapsed = time.perf_counter() - t0
    assert log.status == "completed", log.reason
    return log.jsbsim_steps / elapsed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n = int(args.seconds * RATE_HZ)
    b = max(bare(n) for _ in range(args.repeat))
    h = max(harness(args.seconds, False) for _ in range(args.repeat))
    hw = max(harness(args.seconds, True) for _ in range(args.repeat))
    print(f"{n} steps of f18harv at {RATE_HZ:g} Hz, best of {args.repeat}")
    print(f"bare JSBSim                 {b:10.0f} steps/s")
    print(f"harness, open loop + log    {h:10.0f} steps/s   ratio {h / b:.2f}")
    print(f"  ... and writing log.csv   {hw:10.0f} steps/s   ratio {hw / b:.2f}   (goal >= 0.5)")


if __name__ == "__main__":
    main()
