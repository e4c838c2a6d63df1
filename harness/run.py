"""One scenario flown end to end: aircraft, reference, controller and initial condition wired
together, the loop flown, and ``log.csv`` + ``meta.json`` written. The run is written into a
temporary folder beside the output folder (made first, so that an unwritable place fails before the
flight), which becomes the output folder when the run is complete: a bad input, a crash or a Ctrl-C
leaves the output folder as it was."""

from __future__ import annotations

import functools
import hashlib
import math
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import aircraft
from aircraft.errors import InputError
from aircraft.files import staged_dir
from aircraft.model import Plant, load_airframe, load_plant, with_property_overrides
from aircraft.swap import aero_override_root
from controllers import registry
from controllers.guidance import GuidedController
from controllers.onboard import OnboardModel
from controllers.types import Controller
from harness import progress, runlog
from harness.adapter import (ICMismatchError, InitialCondition, JSBSimAdapter, TrimError, UnknownPropertyError,
                             check_properties)
from harness.faults import check_engines, fault_events
from harness.metrics import summarise
from harness.plant import actuator_properties, draw_plant, scattered_root
from harness.scenario import Scenario
from harness.simulation import DepartureLimits, Simulation, SimulationConfig
from harness.uncertainty import BIAS_KEYS, DELAY_KEY, NOISE_KEYS, NoisyMeasurements, draw_model_factors

# Departure bounds on alpha for an aircraft whose aero tables the on-board model cannot read
ALPHA_RANGE_UNKNOWN_DEG = (-90.0, 90.0)


def _root(sc: Scenario) -> Path:
    try:
        root = aircraft.jsbsim_root(sc.aircraft.root)
        aircraft.aircraft_dir(sc.aircraft.name, root)
    except FileNotFoundError as err:
        raise InputError(f"{sc.source}: [aircraft] name: {err}") from None
    return root


def _load_plant(sc: Scenario, root: Path) -> Plant:
    """What the harness flies (effectors, engines, limit sets), with the scenario's limit properties."""
    plant = load_plant(root, sc.aircraft.name, sc.aircraft.effectors, sc.aircraft.aero)
    if not plant.limit_sets and sc.aircraft.limit_set is not None:
        raise InputError(f"{sc.source}: [aircraft] limit_set: aircraft {sc.aircraft.name!r} has no limit sets")
    return with_property_overrides(plant, sc.properties)


def limit_set(sc: Scenario, plant: Plant) -> str | None:
    """The limit set flown: the scenario's, else the aircraft's first; None without limit sets."""
    return sc.aircraft.limit_set or next(iter(plant.limit_sets), None)


def make_controller(sc: Scenario, context: registry.ControllerContext) -> Controller:
    """The ``[controller]`` of the scenario, ready for ``reset``, its alpha and mu commands through
    the guidance loop when ``[guidance]`` enables it (with the controller's own on-board model:
    what it believes, ``model_aero`` and drawn errors included, not the plant), seeing the state
    through the scenario's measurement noise."""
    controller = registry.get(sc.controller.type, f"{sc.source}: [controller] type").build(sc.controller.params,
                                                                                            context)
    if sc.guidance.enabled:
        model = getattr(controller, "model", None)
        if not isinstance(model, OnboardModel):
            raise InputError(f"{sc.source}: [guidance] enabled: the {sc.controller.type} controller has no "
                             f"on-board model for the guidance loop")
        controller = GuidedController(controller, sc.guidance, model)
    if sc.uncertainty.noisy:
        return NoisyMeasurements(controller, sc.uncertainty, sc.simulation.seed)
    return controller


def unknown_property_message(sc: Scenario, err: UnknownPropertyError, where: str, section: str = "[properties]") -> str:
    """One line for a property key the aircraft does not have, with the nearest one."""
    prop, hint = err.args
    return f"{where}: {section} {prop}: aircraft {sc.aircraft.name!r} has no such JSBSim property{hint}"


def check_scenario_properties(sc: Scenario, where: str) -> None:
    """InputError unless the scenario's aircraft has every ``[properties]``, event and fault key (loads it once)."""
    checks = [("[properties]", sc.properties)] + [(f"[[events]] #{n}", e.properties)
                                                   for n, e in enumerate(sc.events, start=1)]
    checks += [(f"[[faults]] #{n}", e.properties)
               for n, e in enumerate(fault_events(sc.faults, sc.aircraft.table), start=1)]
    if any(props for _, props in checks):
        root = _root(sc)
        for section, props in checks:
            try:
                check_properties(root, sc.aircraft.name, props)
            except UnknownPropertyError as err:
                raise InputError(unknown_property_message(sc, err, where, section)) from None


def _initialise(sc: Scenario, adapter: JSBSimAdapter) -> None:
    """Put the aircraft at the scenario's initial condition (or trim it there)."""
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
    paths = sorted({v for section in resolved.values() if isinstance(section, dict) for v in section.values()
                    if isinstance(v, str) and Path(v).is_file()})
    return {p: hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in paths}


def _departure_limits(sc: Scenario, plant: Plant, airframe) -> DepartureLimits:
    """The flight's bounds: alpha within the aero tables (when the on-board model reads them)."""
    a_lo, a_hi = airframe().aero.alpha_range_deg if plant.limit_sets else ALPHA_RANGE_UNKNOWN_DEG
    sim = sc.simulation
    return DepartureLimits(math.radians(a_lo), math.radians(a_hi), math.radians(sim.beta_max_deg), sim.v_min_mps)


def build_simulation(sc: Scenario, root: Path, jsb_root: Path, plant: Plant,
                     plant_properties: dict[str, float] | None = None) -> tuple[Simulation, dict]:
    """The scenario's Simulation (not yet reset) on the aircraft under ``jsb_root``, and the drawn
    on-board model factors. ``plant_properties``: the plant's scattered actuator properties, set
    on JSBSim only (the controller knows the scenario's)."""
    sim = sc.simulation
    try:
        adapter = JSBSimAdapter(jsb_root, sc.aircraft.name, sim.rate_hz, plant.effectors, limit_set(sc, plant),
                                sim.ground_h_m, {**sc.properties, **sc.atmosphere.properties(sim.seed),
                                                 **(plant_properties or {})})
    except UnknownPropertyError as err:
        raise InputError(unknown_property_message(sc, err, str(sc.source))) from None
    check_engines(sc.faults, plant.n_engines, sc.source)
    faults = fault_events(sc.faults, plant.effectors)
    for section, events in (("[[events]]", sc.events), ("[[faults]]", faults)):
        for n, event in enumerate(events, start=1):
            try:
                check_properties(jsb_root, sc.aircraft.name, event.properties, adapter.fdm)
            except UnknownPropertyError as err:
                where = f"{section} #{n} properties"
                raise InputError(unknown_property_message(sc, err, str(sc.source), where)) from None
    _initialise(sc, adapter)             # once here: the commands at the start build the controller
    airframe = functools.cache(lambda: with_property_overrides(
        load_airframe(root=root, name=sc.aircraft.name, aero_file=sc.aircraft.aero), sc.properties))
    model_factors = draw_model_factors(sc.uncertainty, sim.seed)
    context = registry.ControllerContext(sc.aircraft.name, plant.effectors, airframe, adapter.commands(),
                                         sim.controller_every / sim.rate_hz, model_factors)
    controller = make_controller(sc, context)
    known = next((n for n, f in enumerate(sc.faults, start=1) if f.known and f.effector is not None), None)
    if known is not None and not hasattr(controller, "effector_fault"):
        raise InputError(f"{sc.source}: [[faults]] #{known} known: the {sc.controller.type} controller cannot "
                         f"be told of a fault; set known = false")
    config = SimulationConfig(sim.duration_s, sim.controller_every, _departure_limits(sc, plant, airframe))
    simulation = Simulation(adapter, controller, sc.reference.table, config,
                            functools.partial(_initialise, sc), (*sc.events, *sc.atmosphere.events(), *faults),
                            initialised=True)
    return simulation, model_factors


# Round-off below this is written as 0 in meta.json's "initial" (deg, m, m/s): a trimmed or
# reference start at h 0 or heading 0 reads back as 1e-38 m or -1e-14 deg
ROUND_OFF = 1e-9


def alpha_range_warnings(sc: Scenario, simulation: Simulation) -> list[str]:
    """One line for a start, and one for a reference the controller tracks, that leave the alpha
    range of the aero tables: the flight departs when it gets there."""
    limits = simulation.config.limits
    lo, hi = math.degrees(limits.alpha_min_rad), math.degrees(limits.alpha_max_rad)
    aero = sc.aircraft.aero or "the aircraft's own"
    tables = f"the aero tables' [{lo:g}, {hi:g}] deg ({aero})"
    out = []
    alpha = math.degrees(simulation.state.alpha_rad)
    if not lo <= alpha <= hi:
        out.append(f"{sc.source}: the start's alpha {alpha:.1f} deg is outside {tables}")
    table = sc.reference.table
    if table is not None and "alpha_rad" in table.channels:
        ref = table.data["alpha_deg"]
        worst = float(ref.max()) if ref.max() - hi >= lo - ref.min() else float(ref.min())
        if not lo <= worst <= hi:
            out.append(f"{table.path}: the reference's alpha reaches {worst:.1f} deg, outside {tables}; "
                       f"the flight departs if it gets there")
    return out


def run_scenario(sc: Scenario, out_dir: str | Path, plots: bool | None = None, force: bool = False,
                 warn: Callable[[str], None] | None = None, show_progress: bool = False) -> dict:
    """Fly ``sc`` and write ``out_dir/log.csv`` and ``out_dir/meta.json``; returns the meta data.
    ``out_dir`` must not hold files (``aircraft.files.check_out_dir``) unless ``force``, which
    replaces it once the run is complete. ``warn(line)`` gets the ``alpha_range_warnings`` before
    the flight (meta.json records them); ``show_progress``: a bar of simulated time on a terminal."""
    wall0 = time.perf_counter()
    with staged_dir(out_dir, force) as stage:
        return _fly(sc, stage, plots, wall0, warn, show_progress)


def _flown(simulation: Simulation, duration_s: float, show_progress: bool):
    """``simulation.run()``, with a progress bar of simulated seconds when asked and shown."""
    if not (show_progress and progress.shown()):
        return simulation.run()
    with progress.bar(duration_s, "harv run", "s") as bar:
        ticks = 0
        while simulation.step():
            ticks += 1
            if ticks % 1024 == 0:
                bar.update(simulation.state.t_s - bar.n)
    return simulation.log()


def _clean(x: float) -> float:
    return 0.0 if abs(x) < ROUND_OFF else x


def _fly(sc: Scenario, out_dir: Path, plots: bool | None, wall0: float,
         warn: Callable[[str], None] | None = None, show_progress: bool = False) -> dict:
    root = _root(sc)
    plant = _load_plant(sc, root)
    sim = sc.simulation
    with tempfile.TemporaryDirectory(prefix="harv-aero-") as work:
        jsb_root, plant_draw, plant_properties = root, {}, {}
        if sc.plant.active:         # a scattered copy of the aircraft: the shipped files are only read
            plant_draw = draw_plant(sc.plant, sim.seed)
            jsb_root = scattered_root(plant_draw, sc.aircraft.name, root, sc.aircraft.aero, Path(work))
            plant_properties = actuator_properties(plant_draw, jsb_root / "aircraft" / sc.aircraft.name,
                                                   plant.effectors, sc.properties)
        elif sc.aircraft.aero is not None:
            jsb_root = aero_override_root(sc.aircraft.aero, Path(work), name=sc.aircraft.name, root=root)
        simulation, model_factors = build_simulation(sc, root, jsb_root, plant, plant_properties)
        initial = simulation.reset(sim.seed).state
        initial_throttle = simulation.adapter.throttle
        warnings = alpha_range_warnings(sc, simulation)
        for line in warnings if warn is not None else ():
            warn(line)
        fly0 = time.perf_counter()
        log = _flown(simulation, sim.duration_s, show_progress)
        fly_s = time.perf_counter() - fly0
    table = log.table()
    period_s = sim.controller_every / sim.rate_hz
    flown = limit_set(sc, plant)
    limits = plant.limit_sets[flown] if flown is not None else None
    meta = {
        "status": log.status,
        "reason": log.reason,
        "scenario_file": str(sc.source),
        "overrides": sc.overrides,
        "scenario": sc.resolved,
        "input_files_sha256": _input_file_hashes(sc.resolved),
        "aircraft": {"name": sc.aircraft.name, "root": str(root),
                     "aero_file": str(sc.aircraft.aero) if sc.aircraft.aero else None,
                     "effectors_file": str(plant.effectors.source),
                     "engines": plant.n_engines,
                     "limit_set": flown, "files_sha256": plant.files},
        "versions": runlog.versions(),
        "git": runlog.git_commit(),
        "seed": sim.seed,
        "uncertainty": {"model_factors": model_factors,
                        "noise_sd": {k: getattr(sc.uncertainty, k) for k in NOISE_KEYS},
                        "bias_sd": {k: getattr(sc.uncertainty, k) for k in BIAS_KEYS},
                        "bias_rad": list(getattr(simulation.controller, "bias_rad", ())),
                        DELAY_KEY: sc.uncertainty.delay_steps},
        "plant": {"drawn": plant_draw, "actuator_properties": plant_properties},
        "rate_hz": sim.rate_hz,
        "controller_every": sim.controller_every,
        "controller_rate_hz": sim.rate_hz / sim.controller_every,
        "initial": {"v_mps": initial.v_mps, "h_m": _clean(initial.h_m),
                    **{f"{name}_deg": _clean(math.degrees(getattr(initial, f"{name}_rad")))
                       for name in ("alpha", "beta", "mu", "gamma", "chi")},
                    "throttle": initial_throttle},
        "warnings": warnings,
        "events": [e for e in log.events if "fault" not in e],
        "faults": [e for e in log.events if "fault" in e],
        "jsbsim_steps": log.jsbsim_steps,
        "log_rows": log.n_rows,
        "flight_wall_s": fly_s,
        "metrics": summarise(log.columns, table, period_s, limits, plant.effectors,
                             sc.reference.table.data if sc.reference.table is not None else None),
    }
    runlog.write_log(out_dir, log.columns, table)
    meta["wall_time_s"] = time.perf_counter() - wall0
    runlog.write_meta(out_dir, meta)
    if sc.output.plots if plots is None else plots:
        from harness.plots import plot_run      # matplotlib loads only for a run that draws
        plot_run(out_dir)
    return meta
