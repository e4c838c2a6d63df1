"""Dynamic-inversion controller speed against bare JSBSim, in one process: f18harv trimmed at
7620 m, Mach 0.4, tracking an alpha step 11 -> 30 deg (so the allocators work saturated and not).

    .venv/bin/python benchmarks/bench_controller.py [--seconds 20] [--repeat 3] [--every 1]

Prints, best of ``--repeat`` runs: steps per second of bare ``FGFDMExec.run()``; of the harness
loop with the DI controller and logging (daisy chain and WLS, with and without roll vectoring),
the ratio closed loop / bare (goal >= 1/3 with WLS) and the controller's own cost per step (us).
``--every K`` calls the controller every K-th JSBSim step (the harness's controller_every).
Last, the cost per call of the two look-ups the closed loop makes outside ``controllers/``: the
reference table (``ReferenceTable.at``, once a controller step: the simulation passes its values to
the controller and logs them) and
the aero table (``AeroModel.coefficients``, once a controller step, inside the on-board model).
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
import timeit
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

import aircraft
from aircraft.model import load_airframe, load_plant
from controllers.ndi import NDIController, NDIParams
from harness.adapter import JSBSimAdapter
from harness.simulation import DepartureLimits, Simulation, SimulationConfig
from trajectory.reference import COLUMNS, ReferenceTable, read_reference, write_reference

if TYPE_CHECKING:
    from collections.abc import Mapping

    from aircraft.model import Airframe
    from controllers.types import Controller, EffectorCommands, FlightState

RATE_HZ = 120.0
H_M, MACH = 7620.0, 0.4
GAINS = dict(k_p=10.0, k_q=10.0, k_r=10.0, k_alpha=3.0, k_beta=3.0, k_mu=3.0,
             alpha_dot_max_dps=15.0, mu_dot_max_dps=15.0)   # as tests/test_controllers_closed_loop.py


class TimedController:
    """Wraps a controller and adds up the wall time of its ``step`` calls."""

    def __init__(self, inner: Controller):
        self.inner, self.seconds, self.calls = inner, 0.0, 0

    def reset(self, initial_state: FlightState) -> None:
        self.inner.reset(initial_state)

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        t0 = time.perf_counter()
        cmd = self.inner.step(t_s, state, reference)
        self.seconds += time.perf_counter() - t0
        self.calls += 1
        return cmd


def _trimmed(limit_set: str) -> JSBSimAdapter:
    adapter = JSBSimAdapter(aircraft.jsbsim_root(), "f18harv", RATE_HZ, load_plant().effectors, limit_set)
    adapter.trim(MACH * adapter.speed_of_sound_mps(H_M), H_M)
    return adapter


def _reference(folder: Path, seconds: float):
    t = np.round(np.arange(0.0, seconds + 1e-9, 0.01), 9)
    table = pd.DataFrame({name: np.zeros_like(t) for name in COLUMNS})
    table["time_s"] = t
    table["alpha_deg"] = np.where(t < 2.0, 11.0, 30.0)
    write_reference(folder / "reference.csv", table, {"made_by": "benchmarks/bench_controller.py"})
    return read_reference(folder / "reference.csv")


def bare(n_steps: int) -> float:
    run = _trimmed("paper").fdm.run
    t0 = time.perf_counter()
    for _ in range(n_steps):
        run()
    return n_steps / (time.perf_counter() - t0)


def closed_loop(params: NDIParams, reference: ReferenceTable, seconds: float, airframe: Airframe,
                every: int) -> tuple[float, float]:
    """(JSBSim steps per second of the whole loop, controller microseconds per step)."""
    adapter = _trimmed(params.resolved_limit_set)
    lo, hi = airframe.aero.alpha_range_deg
    limits = DepartureLimits(math.radians(lo), math.radians(hi), math.radians(30.0), 15.0)
    controller = TimedController(NDIController(params, airframe))
    simulation = Simulation(adapter, controller, reference, SimulationConfig(seconds, every, limits),
                            lambda a: None, initialised=True)      # trimmed already
    t0 = time.perf_counter()
    log = simulation.run()
    elapsed = time.perf_counter() - t0
    assert log.status == "completed", log.reason
    return log.jsbsim_steps / elapsed, 1e6 * controller.seconds / controller.calls


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--every", type=int, default=1, help="controller every K-th JSBSim step")
    args = ap.parse_args()
    airframe = load_airframe()
    n = int(args.seconds * RATE_HZ)
    b = max(bare(n) for _ in range(args.repeat))
    print(f"{n} steps of f18harv at {RATE_HZ:g} Hz, controller every {args.every}, best of {args.repeat}")
    print(f"bare JSBSim                                 {b:8.0f} steps/s")
    with tempfile.TemporaryDirectory() as tmp:
        reference = _reference(Path(tmp), args.seconds)
        for allocator in ("daisy-chain", "wls"):
            for roll in (False, True):
                params = NDIParams(allocator=allocator, roll_vectoring=roll, aileron="constrained", **GAINS)
                rate, cost = max(closed_loop(params, reference, args.seconds, airframe, args.every)
                                 for _ in range(args.repeat))
                label = f"DI + {allocator}{' + roll vectoring' if roll else ''} + log"
                print(f"{label:42s}  {rate:8.0f} steps/s   ratio {rate / b:.3f}   controller {cost:6.0f} us/step")
        at = _per_call_us(lambda: reference.at(3.0))
        lookup = _per_call_us(lambda: airframe.aero.coefficients(30.0))
    print(f"look-ups per call: reference.at {at:.1f} us (once a controller step), "
          f"AeroModel.coefficients {lookup:.1f} us (once)")
    print("goal: closed loop (DI + WLS + logging) >= 1/3 of bare JSBSim")


def _per_call_us(call, number: int = 20000) -> float:
    """Best-of-5 microseconds per call of ``call`` in a tight loop."""
    return 1e6 * min(timeit.repeat(call, number=number, repeat=5)) / number


if __name__ == "__main__":
    main()
