"""A scenario file (TOML) read into dataclasses, validated at the edge.

Sections: ``[aircraft]`` (root, name, aero, limit_set), ``[initial]`` (flight condition or
``trim = true``), ``[simulation]`` (duration_s, rate_hz, controller_every, seed, departure limits
and the ground's altitude),
``[controller]`` (``type`` and that controller's parameters), ``[reference]`` (file),
``[properties]`` (JSBSim properties), ``[uncertainty]`` (``harness.uncertainty``), ``[output]``
(plots). Every problem is one ``InputError`` line naming the file, the key and what
was expected. Relative paths are relative to the scenario file (to the working folder for
``--set`` overrides of schema keys; a controller's own path keys, such as the open-loop ``table``,
are always relative to the scenario file).
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from aircraft.errors import InputError
from aircraft.model import LIMIT_SETS
from harness.uncertainty import Uncertainty

CONTROLLER_TYPES = ("open-loop", "ndi")


@dataclass(frozen=True)
class Key:
    """One allowed key: its kind ("float", "int", "bool", "str", "file", "dir", "choice"), default,
    inclusive range and choices. ``default=None`` means optional."""

    kind: str
    default: Any = None
    lo: float = -math.inf
    hi: float = math.inf
    choices: tuple[str, ...] = ()

    def expected(self) -> str:
        if self.kind == "choice":
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.kind in ("file", "dir"):
            return f"an existing {self.kind} path (string)"
        if self.kind in ("float", "int"):
            name = "a number" if self.kind == "float" else "an integer"
            if math.isinf(self.lo) and math.isinf(self.hi):
                return name
            return f"{name} in [{self.lo:g}, {self.hi:g}]"
        return {"bool": "true or false", "str": "a string"}[self.kind]


SCHEMA: dict[str, dict[str, Key]] = {
    "aircraft": {
        "root": Key("dir"),
        "name": Key("str", "f18harv"),
        "aero": Key("file"),
        "limit_set": Key("choice", "paper", choices=LIMIT_SETS),
    },
    "initial": {
        "trim": Key("bool", False),
        "from_reference": Key("bool", False),    # start where the [reference] starts
        "v_mps": Key("float", lo=1.0, hi=1500.0),
        "mach": Key("float", lo=0.01, hi=3.0),
        "h_m": Key("float", 3000.0, lo=-5000.0, hi=25000.0),   # above [simulation] ground_h_m
        "alpha_deg": Key("float", 0.0, lo=-90.0, hi=90.0),
        "beta_deg": Key("float", 0.0, lo=-90.0, hi=90.0),
        "mu_deg": Key("float", 0.0, lo=-180.0, hi=180.0),
        "gamma_deg": Key("float", 0.0, lo=-90.0, hi=90.0),
        "chi_deg": Key("float", 0.0, lo=-360.0, hi=360.0),
        "p_dps": Key("float", 0.0, lo=-720.0, hi=720.0),
        "q_dps": Key("float", 0.0, lo=-720.0, hi=720.0),
        "r_dps": Key("float", 0.0, lo=-720.0, hi=720.0),
        "throttle": Key("float", 1.0, lo=0.0, hi=1.0),
    },
    "simulation": {
        "duration_s": Key("float", lo=0.0, hi=3600.0),    # default: the reference's, else 10 s
        "rate_hz": Key("float", 120.0, lo=10.0, hi=2000.0),
        "controller_every": Key("int", 1, lo=1, hi=1000),
        "seed": Key("int", 0, lo=0, hi=2**63 - 1),
        "v_min_mps": Key("float", 15.0, lo=0.0, hi=1000.0),
        "beta_max_deg": Key("float", 30.0, lo=0.0, hi=90.0),
        "ground_h_m": Key("float", 0.0, lo=-5000.0, hi=20000.0),
    },
    "controller": {
        "type": Key("choice", "open-loop", choices=CONTROLLER_TYPES),
    },
    "reference": {
        "file": Key("file"),
    },
    # JSBSim properties (numbers) set on the aircraft before the start, e.g. actuator rate limits
    # ("fcs/limits/stab-rate-dps") or bandwidths; any key that the loaded aircraft has.
    "properties": {},
    # on-board model errors and measurement noise (standard deviations), see harness.uncertainty
    "uncertainty": {},
    "output": {
        "plots": Key("bool", False),
    },
}

# Keys that the trim decides; giving them with trim = true is an error.
TRIM_SETS = ("alpha_deg", "beta_deg", "mu_deg", "p_dps", "q_dps", "r_dps", "throttle")
# Keys that the reference's first row decides with from_reference = true (body rates stay as given).
REFERENCE_SETS = ("v_mps", "mach", "h_m", "alpha_deg", "beta_deg", "mu_deg", "gamma_deg", "chi_deg")
DEFAULT_DURATION_S = 10.0


@dataclass(frozen=True)
class AircraftConfig:
    root: Path | None
    name: str
    aero: Path | None
    limit_set: str


@dataclass(frozen=True)
class InitialConfig:
    """Initial flight condition (m, m/s, deg, deg/s). With ``trim`` the keys in TRIM_SETS are None:
    the trim decides them. With ``from_reference`` the keys in REFERENCE_SETS are the reference
    table's first row (x and y are the origin)."""

    trim: bool
    from_reference: bool
    v_mps: float | None
    mach: float | None
    h_m: float
    alpha_deg: float | None
    beta_deg: float | None
    mu_deg: float | None
    gamma_deg: float
    chi_deg: float
    p_dps: float | None
    q_dps: float | None
    r_dps: float | None
    throttle: float | None


@dataclass(frozen=True)
class SimulationConfig:
    duration_s: float
    rate_hz: float
    controller_every: int
    seed: int
    v_min_mps: float
    beta_max_deg: float
    ground_h_m: float       # altitude of the ground (JSBSim's terrain); the flight ends below it


@dataclass(frozen=True)
class ControllerConfig:
    type: str
    params: Any   # the controller's own validated parameter dataclass


@dataclass(frozen=True)
class ReferenceConfig:
    file: Path | None
    table: Any = field(default=None, repr=False, compare=False)   # the file read (trajectory.reference)


@dataclass(frozen=True)
class OutputConfig:
    plots: bool


@dataclass(frozen=True)
class Scenario:
    source: Path
    aircraft: AircraftConfig
    initial: InitialConfig
    simulation: SimulationConfig
    controller: ControllerConfig
    reference: ReferenceConfig
    output: OutputConfig
    properties: dict[str, float]
    uncertainty: Uncertainty
    resolved: dict = field(repr=False, compare=False)   # every key with its value, paths absolute
    overrides: dict = field(default_factory=dict, compare=False)


def describe_schema() -> str:
    """Every section and key with its default and what it expects (for ``harv run --help``)."""
    lines = []
    for section, keys in SCHEMA.items():
        lines.append(f"[{section}]")
        for key, spec in keys.items():
            default = "optional" if spec.default is None else f"default {spec.default!r}"
            if (section, key) == ("simulation", "duration_s"):
                default = f"default the [reference]'s duration, else {DEFAULT_DURATION_S!r}"
            lines.append(f"  {key:18s} {spec.expected()}; {default}")
        if section == "controller":
            lines.append("  ...                the controller's own keys (open-loop: table, <effector>_deg, throttle)")
        if section == "uncertainty":
            lines.append("  control_sd, damping_sd, stability_sd, <coefficient>_sd   relative errors of the on-board model")
            lines.append("  alpha_noise_sd_deg, beta_noise_sd_deg, mu_noise_sd_deg, rate_noise_sd_dps   measurement noise")
        if section == "properties":
            lines.append('  "<jsbsim/property>" a number set on the aircraft before the start, e.g. "fcs/limits/stab-rate-dps"')
    return "\n".join(lines)


def parse_override(text: str) -> tuple[str, Any]:
    """``section.key=value`` → ("section.key", value); the value is read as TOML, else a string."""
    dotted, sep, raw = text.partition("=")
    if not sep or "." not in dotted.strip():
        raise InputError(f"--set {text}: expected section.key=value")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return dotted.strip(), value


def nearest_hint(word: str, options) -> str:
    """' (did you mean 'x'?)' for the closest of ``options``, or ''."""
    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.5)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _check_value(where: str, spec: Key, value: Any, base: Path) -> Any:
    def bad() -> InputError:
        return InputError(f"{where}: expected {spec.expected()}, got {value!r}")

    if spec.kind in ("float", "int"):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad()
        if spec.kind == "int" and not isinstance(value, int):
            raise bad()
        if not (math.isfinite(value) and spec.lo <= value <= spec.hi):
            raise bad()
        return float(value) if spec.kind == "float" else int(value)
    if spec.kind == "bool":
        if not isinstance(value, bool):
            raise bad()
        return value
    if not isinstance(value, str):
        raise bad()
    if spec.kind == "choice" and value not in spec.choices:
        raise InputError(f"{where}: expected {spec.expected()}, got {value!r}{nearest_hint(value, spec.choices)}")
    if spec.kind in ("file", "dir"):
        path = (base / value).resolve()
        if not (path.is_file() if spec.kind == "file" else path.is_dir()):
            raise InputError(f"{where}: {spec.kind} not found: {path}")
        return path
    return value


def _read_toml(path: Path) -> dict:
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(f"{path}: scenario file not found") from None
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"{path}: not valid TOML: {err}") from None


def load_scenario(path: str | Path, overrides: Mapping[str, Any] | None = None,
                  override_base: Path | None = None, override_origin: str = "--set") -> Scenario:
    """Read, merge ``overrides`` ({"section.key": value}) into, and validate a scenario file."""
    path = Path(path).resolve()
    raw = _read_toml(path)
    base = path.parent
    override_base = Path.cwd() if override_base is None else override_base
    overrides = dict(overrides or {})
    origin: dict[tuple[str, str], str] = {}
    for dotted, value in overrides.items():
        section, _, key = dotted.partition(".")
        table = raw.setdefault(section, {})
        if not isinstance(table, dict):
            raise InputError(f"{path}: {override_origin} {dotted}: [{section}] is not a section")
        table[key] = value
        origin[(section, key)] = override_origin

    def via(section: str, key: str) -> str:
        """Where a key came from when not the file: '--set ' or the batch run's name."""
        return origin[(section, key)] + " " if (section, key) in origin else ""

    resolved: dict[str, dict[str, Any]] = {}
    for section, table in raw.items():
        if section not in SCHEMA:
            raise InputError(f"{path}: unknown section [{section}]{nearest_hint(section, SCHEMA)}; "
                             f"expected one of {', '.join(SCHEMA)}")
        if not isinstance(table, dict):
            raise InputError(f"{path}: {section}: expected a [{section}] section, got {table!r}")
    for section, keys in SCHEMA.items():
        table = raw.get(section, {})
        out: dict[str, Any] = {}
        for key, value in table.items():
            if key not in keys:
                if section in ("controller", "uncertainty"):
                    out[key] = value        # the controller's own parameter, or checked by Uncertainty
                    continue
                if section == "properties":  # checked against the aircraft when it is loaded
                    if key == "fcs/limit-set":
                        raise InputError(f"{path}: [properties] fcs/limit-set: choose the limit set with "
                                         f"[aircraft] limit_set (the controller and the metrics follow it)")
                    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                        raise InputError(f"{path}: [properties] {key}: expected a number, got {value!r}")
                    out[key] = float(value)
                    continue
                raise InputError(f"{path}: {via(section, key)}unknown key [{section}] {key}{nearest_hint(key, keys)}; "
                                 f"expected one of {', '.join(keys)}")
            where = f"{path}: {via(section, key)}[{section}] {key}"
            key_base = override_base if (section, key) in origin else base
            out[key] = _check_value(where, keys[key], value, key_base)
        for key, spec in keys.items():
            out.setdefault(key, spec.default)
        resolved[section] = out

    ini = resolved["initial"]
    given = set(raw.get("initial", {}))
    if ini["trim"]:
        clash = [k for k in TRIM_SETS if k in given]
        if clash:
            raise InputError(f"{path}: {via('initial', clash[0])}[initial] {clash[0]}: set by the trim; remove it "
                             f"or set trim = false")
        for key in TRIM_SETS:
            ini[key] = None
    ref_file = resolved["reference"]["file"]
    reference = _read_reference(ref_file) if ref_file is not None else None
    if ini["from_reference"]:
        if ini["trim"]:
            raise InputError(f"{path}: [initial] from_reference: not with trim = true; choose one")
        if ref_file is None:
            raise InputError(f"{path}: [initial] from_reference: needs a [reference] file")
        clash = [k for k in REFERENCE_SETS if k in given]
        if clash:
            raise InputError(f"{path}: {via('initial', clash[0])}[initial] {clash[0]}: set by the reference's "
                             f"first row; remove it or set from_reference = false")
        ini.update(_reference_start(reference))
    sim = resolved["simulation"]
    if sim["duration_s"] is None:       # the flight starts at t = 0 and the table's times are absolute
        sim["duration_s"] = float(reference.data["time_s"][-1]) if reference is not None else DEFAULT_DURATION_S
    if (ini["v_mps"] is None) == (ini["mach"] is None):
        raise InputError(f"{path}: [initial] v_mps: expected exactly one of v_mps or mach")
    if ini["h_m"] < sim["ground_h_m"]:
        raise InputError(f"{path}: [initial] h_m: expected not below the ground, [simulation] ground_h_m = "
                         f"{sim['ground_h_m']:g} m, got {ini['h_m']:g}")
    if sim["controller_every"] / sim["rate_hz"] > sim["duration_s"] and sim["duration_s"] > 0:
        raise InputError(f"{path}: [simulation] controller_every: expected a controller period "
                         f"no longer than duration_s")

    ctrl = dict(resolved["controller"])
    ctype = ctrl.pop("type")
    if ctype == "ndi" and resolved["reference"]["file"] is None:
        raise InputError(f"{path}: [reference] file: the ndi controller needs a reference trajectory file")
    params = parse_controller_params(ctype, ctrl, path)
    uncertainty = Uncertainty.from_mapping(resolved["uncertainty"], str(path),
                                           {key: via("uncertainty", key) for key in resolved["uncertainty"]})
    if uncertainty.active and ctype != "ndi":
        key = next(k for k, v in resolved["uncertainty"].items() if v)
        raise InputError(f"{path}: {via('uncertainty', key)}[uncertainty] {key}: the {ctype} controller has no "
                         f"on-board model or measurements to make uncertain")
    if ctype == "ndi":      # the plant flies with the limits the controller allocates within
        wanted = params.resolved_limit_set
        if "limit_set" in raw.get("aircraft", {}) and resolved["aircraft"]["limit_set"] != wanted:
            raise InputError(f"{path}: [aircraft] limit_set: {resolved['aircraft']['limit_set']!r} differs from "
                             f"the ndi controller's {wanted!r}; set [controller] limit_set or aileron to match")
        resolved["aircraft"]["limit_set"] = wanted
    if getattr(params, "table_file", None) is not None:
        resolved["controller"]["table"] = params.table_file

    def paths_as_str(section: dict) -> dict:
        return {k: (str(v) if isinstance(v, Path) else v) for k, v in section.items()}

    return Scenario(
        source=path,
        aircraft=AircraftConfig(**resolved["aircraft"]),
        initial=InitialConfig(**ini),
        simulation=SimulationConfig(**sim),
        controller=ControllerConfig(ctype, params),
        reference=ReferenceConfig(ref_file, reference),
        output=OutputConfig(**resolved["output"]),
        properties=dict(resolved["properties"]),
        uncertainty=uncertainty,
        resolved={s: paths_as_str(v) for s, v in resolved.items()},
        overrides=overrides,
    )


def _read_reference(path: Path):
    """The reference table (``trajectory.reference``); InputError naming the file if unusable."""
    from trajectory.reference import read_reference
    return read_reference(path)


def _reference_start(reference) -> dict[str, float]:
    """The REFERENCE_SETS keys from a reference table's first row."""
    return {k: None if k == "mach" else float(reference.data[k][0]) for k in REFERENCE_SETS}


def parse_controller_params(ctype: str, mapping: dict, source: Path):
    """The controller's parameter dataclass from the ``[controller]`` keys other than ``type``."""
    if ctype == "open-loop":
        from harness.openloop import OpenLoopParams
        return OpenLoopParams.from_mapping(mapping, source)
    try:
        from controllers.ndi import NDIParams
    except ImportError as err:
        raise InputError(f"{source}: [controller] type: 'ndi' is not available ({err})") from None
    return NDIParams.from_mapping(mapping, source)
