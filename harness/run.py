"""One scenario flown end to end: aircraft, reference, controller and initial condition wired
together, the loop flown, and ``log.csv`` + ``meta.json`` written. Nothing is written before the
flight is over, so a bad input leaves the output folder untouched."""

from __future__ import annotations

import hashlib
import math
import tempfile
import time
from pathlib import Path

import aircraft
from aircraft.errors import InputError
from harness import runlog
from harness.adapter import (ICMismatchError, InitialCondition, JSBSimAdapter, TrimError, UnknownPropertyError,
                             check_properties)
from harness.loop import DepartureLimits, LoopConfig, fly
from harness.metrics import summarise
from harness.openloop import OpenLoopController
from harness.scenario import Scenario
from harness.uncertainty import NOISE_KEYS, NoisyMeasurements, draw_model_factors


def _load_airframe(sc: Scenario):
    from aircraft.model import load_airframe, with_property_overrides
    try:
        root = aircraft.jsbsim_root(sc.aircraft.root)
        aircraft.aircraft_dir(sc.aircraft.name, root)
    except FileNotFoundError as err:
        raise InputError(f"{sc.source}: [aircraft] name: {err}") from None
    airframe = load_airframe(root=root, name=sc.aircraft.name, aero_file=sc.aircraft.aero)
    return root, with_property_overrides(airframe, sc.properties)  # what the plant flies, the controller knows


def make_controller(sc: Scenario, airframe, reference, initial_throttle: float, model_factors=None):
    """The ``[controller]`` of the scenario, ready for ``reset``: with ``model_factors`` (drawn by
    ``harness.uncertainty``) in its on-board model and the scenario's measurement noise."""
    if sc.controller.type == "open-loop":
        return OpenLoopController(sc.controller.params, initial_throttle)
    from controllers.ndi import NDIController
    controller = NDIController(sc.controller.params, airframe, reference, aero_scale=model_factors)
    if sc.uncertainty.noisy:
        return NoisyMeasurements(controller, sc.uncertainty, sc.simulation.seed)
    return controller


def unknown_property_message(sc: Scenario, err: UnknownPropertyError, where: str) -> str:
    """One line for a ``[properties]`` key the aircraft does not have, with the nearest one."""
    prop, near = err.args
    hint = f" (did you mean {near!r}?)" if near else ""
    return f"{where}: [properties] {prop}: aircraft {sc.aircraft.name!r} has no such JSBSim property{hint}"


def check_scenario_properties(sc: Scenario, where: str) -> None:
    """InputError unless the scenario's aircraft has every ``[properties]`` key (loads it once)."""
    if sc.properties:
        try:
            root = aircraft.jsbsim_root(sc.aircraft.root)
            aircraft.aircraft_dir(sc.aircraft.name, root)
        except FileNotFoundError as err:
            raise InputError(f"{where}: [aircraft]: {err}") from None
        try:
            check_properties(root, sc.aircraft.name, sc.properties)
        except UnknownPropertyError as err:
            raise InputError(unknown_property_message(sc, err, where)) from None


def _initialise(adapter: JSBSimAdapter, sc: Scenario) -> None:
    ini = sc.initial
    v_mps = ini.v_mps if ini.v_mps is not None else ini.mach * adapter.speed_of_sound_mps(ini.h_m)
    if ini.trim:
        try:
            adapter.trim(v_mps, ini.h_m, math.radians(ini.gamma_deg), math.radians(ini.chi_deg))
        except TrimError as err:
            raise InputError(f"{sc.source}: [initial] trim: {err}") from None
        return
    r = math.radians
    try:
        adapter.set_initial(InitialCondition(v_mps, ini.h_m, r(ini.alpha_deg), r(ini.beta_deg), r(ini.mu_deg),
                                             r(ini.gamma_deg), r(ini.chi_deg), r(ini.p_dps), r(ini.q_dps),
                                             r(ini.r_dps), ini.throttle))
    except ICMismatchError as err:
        raise InputError(f"{sc.source}: [initial]: {err}") from None


def _input_file_hashes(resolved: dict) -> dict[str, str]:
    """SHA-256 of every file the resolved scenario names (aero, reference, command table, ...)."""
    paths = sorted({v for section in resolved.values() for v in section.values()
                    if isinstance(v, str) and Path(v).is_file()})
    return {p: hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in paths}


def run_scenario(sc: Scenario, out_dir: str | Path, plots: bool | None = None) -> dict:
    """Fly ``sc`` and write ``out_dir/log.csv`` and ``out_dir/meta.json``; returns the meta data."""
    wall0 = time.perf_counter()
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"{out_dir}: --out names a file, not a folder")
    root, airframe = _load_airframe(sc)
    reference = sc.reference.table            # read and checked with the scenario
    sim = sc.simulation
    with tempfile.TemporaryDirectory(prefix="harv-aero-") as work:
        jsb_root = root
        if sc.aircraft.aero is not None:
            from aircraft.swap import aero_override_root
            jsb_root = aero_override_root(sc.aircraft.aero, Path(work), name=sc.aircraft.name, root=root)
        try:
            adapter = JSBSimAdapter(jsb_root, sc.aircraft.name, sim.rate_hz, sc.aircraft.limit_set, sim.ground_h_m,
                                    sc.properties)
        except UnknownPropertyError as err:
            raise InputError(unknown_property_message(sc, err, str(sc.source))) from None
        _initialise(adapter, sc)
        initial_throttle = adapter.throttle
        model_factors = draw_model_factors(sc.uncertainty, sim.seed)
        controller = make_controller(sc, airframe, reference, initial_throttle, model_factors)
        a_lo, a_hi = airframe.aero.alpha_range_deg
        limits = DepartureLimits(math.radians(a_lo), math.radians(a_hi), math.radians(sim.beta_max_deg),
                                 sim.v_min_mps)
        initial = adapter.read().state
        fly0 = time.perf_counter()
        log = fly(adapter, controller, reference, LoopConfig(sim.duration_s, sim.controller_every, limits))
        fly_s = time.perf_counter() - fly0
    table = log.table()
    period_s = sim.controller_every / sim.rate_hz
    meta = {
        "status": log.status,
        "reason": log.reason,
        "scenario_file": str(sc.source),
        "overrides": sc.overrides,
        "scenario": sc.resolved,
        "input_files_sha256": _input_file_hashes(sc.resolved),
        "aircraft": {"name": sc.aircraft.name, "root": str(root),
                     "aero_file": str(sc.aircraft.aero) if sc.aircraft.aero else None,
                     "files_sha256": dict(airframe.files)},
        "versions": runlog.versions(),
        "git": runlog.git_commit(),
        "seed": sim.seed,
        "uncertainty": {"model_factors": model_factors,
                        "noise_sd": {k: getattr(sc.uncertainty, k) for k in NOISE_KEYS}},
        "rate_hz": sim.rate_hz,
        "controller_every": sim.controller_every,
        "controller_rate_hz": sim.rate_hz / sim.controller_every,
        "initial": {"v_mps": initial.v_mps, "h_m": initial.h_m, "alpha_deg": math.degrees(initial.alpha_rad),
                    "beta_deg": math.degrees(initial.beta_rad), "mu_deg": math.degrees(initial.mu_rad),
                    "gamma_deg": math.degrees(initial.gamma_rad), "chi_deg": math.degrees(initial.chi_rad),
                    "throttle": initial_throttle},
        "jsbsim_steps": log.jsbsim_steps,
        "log_rows": log.n_rows,
        "flight_wall_s": fly_s,
        "metrics": summarise(log.columns, table, period_s, airframe.limit_sets[sc.aircraft.limit_set]),
    }
    runlog.write_log(out_dir, log.columns, table)
    meta["wall_time_s"] = time.perf_counter() - wall0
    runlog.write_meta(out_dir, meta)
    if sc.output.plots if plots is None else plots:
        from harness.plots import plot_run
        plot_run(out_dir)
    return meta
