"""Dynamic-inversion controller speed against bare JSBSim, in one process: f18harv trimmed at
7620 m, Mach 0.4, tracking an alpha step 11 -> 30 deg (so the allocators work saturated and not).

    .venv/bin/python benchmarks/bench_controller.py [--seconds 20] [--repeat 3] [--every 1]
    .venv/bin/python benchmarks/bench_controller.py --cold      # also the start-up, cache cold and warm
    .venv/bin/python benchmarks/bench_controller.py --montecarlo 10   # and a Herbst Monte Carlo

Timed in CPU time of this process (the machine may be shared). Prints, best of ``--repeat`` runs:
steps per second of bare ``FGFDMExec.run()``; of the harness loop with the DI controller and
logging (daisy chain and WLS, with and without roll vectoring, and the recommended controller of
``runs/herbst/study-harv.toml``: WLS with roll vectoring, command_limit "actuators",
feedforward, and its guidance loop; then the same without the guidance loop), the ratio closed
loop / bare JSBSim measured in the same run (goal >= 1/3 with the recommended controller, target
1/2) and the controller's own cost per step (us, from a second flight whose controller calls are
timed: a CPU clock read costs about 0.6 us, two a step, so the loop's own flight is not). Whether
the control laws' cores are compiled (``HARV_NUMBA``, ``controllers.compiled``) is printed first.
``--every K`` calls the controller every K-th JSBSim step (the harness's controller_every).
Then the cost per call of the two look-ups: the reference table (``ReferenceTable.at``: the
simulation looks a whole flight up in one ``at_times`` call and ``at`` only a tick whose time it did
not foresee; it passes the values to the controller and logs them) and the aero table
(``OnboardModel.coefficients`` from Python; the DI's compiled step looks it up itself, at the
state's alpha and, with the guidance loop, at the reference's alpha and 0.5 deg above).

``--parts``: where a step of the recommended closed loop goes (JSBSim, the harness side and its
pieces, the controller's pieces, each called from Python at one state, and the compiled step
called from compiled code: its arithmetic without the cost of a call from Python). ``--cold``: CPU seconds of a fresh
process importing the controllers: compiled with an empty numba cache (``NUMBA_CACHE_DIR`` a new
folder: every core compiled), with the cache warm (loaded), and plain (``HARV_NUMBA=0``).
``--montecarlo N``: ``harv batch --jobs 2`` of the Monte Carlo
``runs/herbst/montecarlo-harv.toml`` cut to seed 1 and to seeds 1..N: wall and CPU seconds, the CPU
time a run adds (their difference) and the batch's start-up, and the 1,000-run time they give on
2 cores.
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
import timeit
import tomllib
from pathlib import Path
from typing import TYPE_CHECKING

import numba
import numpy as np
import pandas as pd

import aircraft
from aircraft.model import load_airframe, load_plant
from controllers import compiled
from controllers.inversion import COMMAND, allocation_step, outer_step
from controllers.guidance import CHANNELS as GUIDANCE_CHANNELS
from controllers.guidance import GuidanceParams, GuidedController, guidance_arguments, guided_commands
from controllers.ndi import NDIController, NDIParams, _ndi_step, ndi_step
from controllers.onboard import OnboardModel, _loads, evaluate, positions, table_coefficients
from controllers.types import Row
from harness.adapter import JSBSimAdapter, _get_double
from harness.simulation import DepartureLimits, Simulation, SimulationConfig, departure_reason, tick_times
from trajectory.reference import COLUMNS, ReferenceTable, read_reference, write_reference

if TYPE_CHECKING:

    from aircraft.model import Airframe
    from controllers.types import Controller, EffectorCommands, FlightState

RATE_HZ = 120.0
H_M, MACH = 7620.0, 0.4
GAINS = dict(k_p=10.0, k_q=10.0, k_r=10.0, k_alpha=3.0, k_beta=3.0, k_mu=3.0,
             alpha_dot_max_dps=15.0, mu_dot_max_dps=15.0)   # as tests/test_controllers_closed_loop.py
REPO = Path(__file__).resolve().parent.parent
STUDY = REPO / "runs" / "herbst"


class TimedController:
    """Wraps a controller and adds up the wall time of its ``step`` calls."""

    def __init__(self, inner: Controller):
        self.inner, self.seconds, self.calls = inner, 0.0, 0

    def reset(self, initial_state: FlightState) -> None:
        self.inner.reset(initial_state)

    def step(self, t_s: float, state: FlightState, reference: Row) -> EffectorCommands:
        t0 = time.process_time()
        cmd = self.inner.step(t_s, state, reference)
        self.seconds += time.process_time() - t0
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
    # with gamma and chi for the guidance loop (level flight north: the loop corrects towards it)
    return read_reference(folder / "reference.csv", ("alpha_rad", "beta_rad", "mu_rad", *GUIDANCE_CHANNELS))


def bare(n_steps: int) -> float:
    run = _trimmed("paper").fdm.run
    t0 = time.process_time()
    for _ in range(n_steps):
        run()
    return n_steps / (time.process_time() - t0)


def closed_loop(params: NDIParams, reference: ReferenceTable, seconds: float, airframe: Airframe,
                every: int, guidance: GuidanceParams | None = None) -> tuple[float, float]:
    """(JSBSim steps per second of the whole loop, controller microseconds per step); with
    ``guidance``, the controller inside the guidance loop. Two flights: the loop as ``harv`` flies
    it, timed as a whole, then the same with its controller's calls timed (``TimedController``:
    its two clock reads cost about 1.3 us a step, which the first flight does not carry)."""
    rate, _ = _fly(params, reference, seconds, airframe, every, guidance, timed=False)
    _, cost = _fly(params, reference, seconds, airframe, every, guidance, timed=True)
    return rate, cost


def _fly(params: NDIParams, reference: ReferenceTable, seconds: float, airframe: Airframe, every: int,
         guidance: GuidanceParams | None, timed: bool) -> tuple[float, float]:
    """(JSBSim steps per second of the loop, with ``timed`` its controller's microseconds per step
    else NaN)."""
    adapter = _trimmed(params.resolved_limit_set)
    lo, hi = airframe.aero.alpha_range_deg
    limits = DepartureLimits(math.radians(lo), math.radians(hi), math.radians(30.0), 15.0)
    inner = NDIController(params, airframe, every / RATE_HZ)
    controller = inner if guidance is None else GuidedController(inner, guidance, inner.model)
    if timed:
        controller = TimedController(controller)
    simulation = Simulation(adapter, controller, reference, SimulationConfig(seconds, every, limits),
                            lambda a: None, initialised=True)      # trimmed already
    t0 = time.process_time()
    log = simulation.run()
    elapsed = time.process_time() - t0
    assert log.status == "completed", log.reason
    return log.jsbsim_steps / elapsed, 1e6 * controller.seconds / controller.calls if timed else math.nan


class Replay:
    """A controller that returns its first step's commands (with their extras) every step: the
    closed loop's harness side without the controller."""

    def __init__(self, inner: Controller):
        self.inner, self.commands = inner, None

    def reset(self, initial_state: FlightState) -> None:
        self.inner.reset(initial_state)

    def step(self, t_s: float, state: FlightState, reference: Row) -> EffectorCommands:
        if self.commands is None:
            self.commands = self.inner.step(t_s, state, reference)
        return self.commands


def parts(reference: ReferenceTable, seconds: float, airframe: Airframe) -> None:
    """Where a step of the recommended closed loop (with its guidance loop, folded into the DI's
    compiled step) goes: JSBSim, the harness side (the loop with ``Replay``), and the controller's
    pieces, each timed on its own at one state (us, CPU)."""
    params = NDIParams(aileron="constrained", **recommended())
    adapter = _trimmed(params.resolved_limit_set)
    lo, hi = airframe.aero.alpha_range_deg
    limits = DepartureLimits(math.radians(lo), math.radians(hi), math.radians(30.0), 15.0)
    replay = Replay(_guided(params, airframe))
    simulation = Simulation(adapter, replay, reference, SimulationConfig(seconds, 1, limits), lambda a: None,
                            initialised=True)
    t0 = time.process_time()
    log = simulation.run()
    loop_us = 1e6 * (time.process_time() - t0) / log.jsbsim_steps
    bare_us = 1e6 / bare(log.jsbsim_steps)
    print(f"a step of the recommended closed loop: JSBSim {bare_us:.1f} us, the harness side "
          f"{loop_us - bare_us:.1f} us (the loop with the commands replayed: {loop_us:.1f} us)")
    sample, commands = adapter.read(), replay.commands
    times = tick_times(0.0, adapter.dt_s, 1, log.n_rows - 1)
    values = reference.at_times(times).tolist()[log.n_rows // 2]
    harness = (("the adapter's read (JSBSimAdapter.read)", adapter.read),
               (f"  of it the {len(adapter._nodes)} property reads", lambda: list(map(_get_double, adapter._nodes))),
               ("the departure check (departure_reason)", lambda: departure_reason(sample, limits)),
               ("the reference: a tick's share of the flight's at_times", None),
               ("  the reference as the controller's Row", lambda: Row(reference.channels, values)),
               ("writing the commands (not in the loop above: replayed)", lambda: adapter.write(commands)))
    for label, call in harness:
        cost = _per_call_us(call) if call else _per_call_us(lambda: reference.at_times(times), 50) / len(times)
        print(f"  harness:    {label:55s} {cost:6.2f} us")
    guided = _guided(params, airframe)
    controller = guided.controller
    state = _trimmed(params.resolved_limit_set).read().state
    ref = Row(reference.channels, reference.at(3.0))
    guided.reset(state)
    guided.step(0.0, state, ref)
    state = state._replace(t_s=1.0 / RATE_HZ)
    memory, active = controller.memory.copy(), controller.active.copy()

    def step():           # from the same memory every call: the rate box and the warm start of the loop
        controller.memory[:], controller.active[:] = memory, active
        return guided.step(state.t_s, state, ref)

    x = controller._input.fill(state, ref).copy()
    reference_values = controller._input.reference(ref)
    model = controller.model
    table = model.coefficients(math.degrees(state.alpha_rad))
    u = positions(state)
    point = evaluate(model, state, u)
    out = np.empty(len(controller.extra_keys))

    def compiled_step():      # as the controller calls it (the step fills its input vector itself)
        controller.memory[:], controller.active[:] = memory, active
        return _ndi_step(state.t_s, state, reference_values, controller.step_params, out)

    outer_args = (x, point.effectiveness, model.inverse_inertia, u, *controller.allocation_limits.arrays(),
                  controller.allocation_limits.rate_array, point.force_wind_n, point.body_from_wind,
                  point.thrust_body_n, point.force_wind_rate, *controller.outer.arrays, controller.outer.by_actuators,
                  controller.outer.margin, controller.outer.feedforward, controller.outer.integrates, memory.copy())
    compiled_step()            # its required moment (extras 3..5) is what the allocation is timed on
    moment = out[3:6].copy()

    def allocation():
        controller.memory[:], controller.active[:] = memory, active
        return allocation_step(state.t_s, point.effectiveness, point.surface_derivatives, point.moment_nm, moment, u,
                               *controller.allocation_arguments())

    guidance = recommended_guidance().array
    costs = (("the whole step (GuidedController.step)", step),
             ("  the reference's part of the input (StepInput.reference)", lambda: controller._input.reference(ref)),
             ("  the compiled step (ndi_step, past the dispatcher)", compiled_step),
             ("    of it the aero table look-up (table_coefficients)",
              lambda: table_coefficients(*model.table, 30.0)),
             ("    the guidance loop (guided_commands)", lambda: guided_commands(
                 x, *guidance_arguments(model, x[COMMAND]), guidance)),
             ("    the on-board model (_loads)", lambda: _loads(
                 table, model.cells, model.span_m, model.chord_m, model.wing_area_m2, model.aero_ref_from_cg_m,
                 model.nozzles_from_cg_m, state.v_mps, state.alpha_rad, state.beta_rad, state.p_rps, state.q_rps,
                 state.r_rps, state.qbar_pa, state.thrust_n[0], state.thrust_n[1], u)),
             ("    the outer loop (outer_step)", lambda: outer_step(*outer_args)),
             ("    the allocation (allocation_step)", allocation),
             ("  restoring the memory (in each of the above)", lambda: controller.memory.__setitem__(slice(None),
                                                                                                  memory)))
    for label, call in costs:
        print(f"  controller: {label:55s} {_per_call_us(call, 3000):6.1f} us")
    if compiled.ENABLED:       # the compiled step's own arithmetic: called from compiled code, 20,000 times
        arguments = (state.t_s, state, reference_values, controller.step_params, out)
        _compiled_calls(1, ndi_step, *arguments)
        t0 = time.process_time()
        _compiled_calls(20000, ndi_step, *arguments)
        print(f"  controller: {'  ndi_step from compiled code (no call from Python)':55s} "
              f"{1e6 * (time.process_time() - t0) / 20000:6.1f} us")


if compiled.ENABLED:
    @numba.njit
    def _compiled_calls(n: int, function, *arguments) -> None:
        """``function(*arguments)`` n times from compiled code (what a step costs without its call
        from Python; the memory is not restored between the calls)."""
        for _ in range(n):
            function(*arguments)


def _guided(params: NDIParams, airframe: Airframe) -> GuidedController:
    """The recommended controller in its guidance loop, as ``harv`` flies it."""
    inner = NDIController(params, airframe, 1.0 / RATE_HZ)
    return GuidedController(inner, recommended_guidance(), inner.model)


def _study_overrides() -> dict:
    return tomllib.loads((STUDY / "study-harv.toml").read_text())["overrides"][0]


def recommended() -> dict[str, object]:
    """The controller keys of the study's headline variant (``study-harv.toml``'s overrides)."""
    return {**_study_overrides()["controller"], "allocator": "wls", "roll_vectoring": True}


def recommended_guidance() -> GuidanceParams:
    """The headline variant's guidance loop (``study-harv.toml``'s ``guidance`` overrides)."""
    return GuidanceParams.from_mapping(_study_overrides()["guidance"], str(STUDY / "study-harv.toml"))


def configurations() -> list[tuple[str, NDIParams, GuidanceParams | None]]:
    """(label, parameters, guidance loop or None) of the controllers measured."""
    out = []
    for allocator in ("daisy-chain", "wls"):
        for roll in (False, True):
            out.append((f"DI + {allocator}{' + roll vectoring' if roll else ''} + log",
                        NDIParams(allocator=allocator, roll_vectoring=roll, aileron="constrained", **GAINS), None))
    params = NDIParams(aileron="constrained", **recommended())
    out.append(("recommended (study-harv) + log", params, recommended_guidance()))
    out.append(("  the same without its guidance loop", params, None))
    return out


def cold_start() -> None:
    """CPU seconds of a new process importing the controllers, with the numba cache empty and warm,
    and plain."""
    code = "import controllers.ndi, controllers.indi"
    with tempfile.TemporaryDirectory() as cache:
        for label, env in (("compiled, cache empty (compiles)", {"NUMBA_CACHE_DIR": cache}),
                           ("compiled, cache warm (loads)", {"NUMBA_CACHE_DIR": cache}),
                           ("compiled, the package's own cache", {}),
                           ("plain Python (HARV_NUMBA=0)", {compiled.SWITCH: "0"})):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO, env={**os.environ, **env})
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
            print(f"start-up, import of the controllers: {label:36s} {cpu:6.2f} s CPU")


def _montecarlo_batch(n_seeds: int, study: Path) -> tuple[int, float, float]:
    """(runs, wall s, CPU s of the batch process and its workers) of ``harv batch --jobs 2`` of
    montecarlo-harv.toml cut to seeds 1..n_seeds."""
    spec = tomllib.loads((study / "montecarlo-harv.toml").read_text())
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        lines = ["scenarios = [" + ", ".join(f'"{study / s}"' for s in spec["scenarios"]) + "]",
                 "[sweep]", f"simulation.seed = {spec['sweep']['simulation']['seed'][:n_seeds]}", "[[overrides]]"]
        for section, keys in spec["overrides"][0].items():
            lines += [f"{section}.{key} = {str(value).lower() if isinstance(value, bool) else repr(value)}"
                      for key, value in keys.items()]
        (folder / "spec.toml").write_text("\n".join(lines).replace("'", '"') + "\n")
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "harness.cli", "batch", str(folder / "spec.toml"), "--out",
                        str(folder / "out"), "--jobs", "2"], check=True, cwd=REPO, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return len(spec["scenarios"]) * n_seeds, wall, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime


def montecarlo(n_seeds: int, study: Path = STUDY) -> None:
    """The Monte Carlo on 1 and on ``n_seeds`` seeds: CPU time per run beyond the batch's start-up
    (the difference of the two), the start-up, and what they give for 1,000 runs on 2 cores."""
    runs_1, wall_1, cpu_1 = _montecarlo_batch(1, study)
    runs_n, wall_n, cpu_n = _montecarlo_batch(n_seeds, study)
    per_run = (cpu_n - cpu_1) / (runs_n - runs_1)
    fixed = cpu_1 - runs_1 * per_run
    print(f"Monte Carlo ({study / 'montecarlo-harv.toml'}, harv batch --jobs 2): {runs_1} runs {wall_1:.1f} s wall "
          f"{cpu_1:.1f} s CPU, {runs_n} runs {wall_n:.1f} s wall {cpu_n:.1f} s CPU: {per_run:.3f} s CPU a run + "
          f"{fixed:.1f} s start-up; 1,000 runs on 2 cores at that CPU time: {fixed + 1000 * per_run / 2:.0f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--every", type=int, default=1, help="controller every K-th JSBSim step")
    ap.add_argument("--cold", action="store_true", help="also time the start-up with the numba cache cold and warm")
    ap.add_argument("--montecarlo", type=int, metavar="N", help="also fly the Herbst Monte Carlo on N seeds")
    ap.add_argument("--study", type=Path, default=STUDY, help="the study folder of the Monte Carlo")
    ap.add_argument("--parts", action="store_true", help="also where a step of the recommended closed loop goes")
    args = ap.parse_args()
    airframe = load_airframe()
    n = int(args.seconds * RATE_HZ)
    print(f"{n} steps of f18harv at {RATE_HZ:g} Hz, controller every {args.every}, best of {args.repeat}, CPU time; "
          f"control-law cores {'compiled (numba)' if compiled.ENABLED else 'plain Python (HARV_NUMBA=0)'}")
    bares = []
    with tempfile.TemporaryDirectory() as tmp:
        reference = _reference(Path(tmp), args.seconds)
        results = []
        for label, params, guidance in configurations():
            best = (0.0, math.inf)
            for _ in range(args.repeat):       # bare JSBSim interleaved, so that both see the same machine
                bares.append(bare(n))
                rate, cost = closed_loop(params, reference, args.seconds, airframe, args.every, guidance)
                best = (max(best[0], rate), min(best[1], cost))
            results.append((label, *best))
        b = max(bares)
        print(f"bare JSBSim                                 {b:8.0f} steps/s")
        for label, rate, cost in results:
            print(f"{label:42s}  {rate:8.0f} steps/s   ratio {rate / b:.3f}   controller {cost:6.1f} us/step")
        if args.parts:
            parts(reference, args.seconds, airframe)
        at = _per_call_us(lambda: reference.at(3.0))
        model = OnboardModel.from_airframe(airframe)
        lookup = _per_call_us(lambda: model.coefficients(30.0))
    print(f"look-ups per call: reference.at {at:.1f} us (at a tick whose time the simulation did not foresee), "
          f"OnboardModel.coefficients {lookup:.1f} us (called from Python; the compiled step looks the "
          f"tables up itself)")
    print("goal: closed loop (recommended controller + logging) >= 1/3 of bare JSBSim, target 1/2")
    if args.cold:
        cold_start()
    if args.montecarlo:
        montecarlo(args.montecarlo, args.study)


def _per_call_us(call, number: int = 20000) -> float:
    """Best-of-5 microseconds (CPU) per call of ``call`` in a tight loop."""
    return 1e6 * min(timeit.repeat(call, number=number, repeat=5, timer=time.process_time)) / number


if __name__ == "__main__":
    main()
