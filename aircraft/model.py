"""The aircraft as the optimiser and the controller's on-board model see it, read from the JSBSim XML.

One source of truth: everything here is parsed from ``aircraft/<name>/`` (the main file, its
aerodynamics file, engine and systems files); no number of the model is written in Python.

Frames and units. Positions are given relative to the CG in body axes (x forward, y right, z
down), metres, converted from JSBSim's structural frame (x aft, y right, z up, inches). Inertia is
in kg m^2 with the flight-mechanics sign: ``ixz_kgm2`` is the product of inertia (integral of
x z dm), the tensor is ``[[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]]`` (eq. 21-22 of the paper).
Aerodynamic coefficients keep the units of the tables (per degree; see ``aircraft.aerobuild``).
"""

from __future__ import annotations

import hashlib
import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from pathlib import Path
from collections.abc import Mapping

import numpy as np

from aircraft import DEFAULT_AIRCRAFT, aircraft_dir
from aircraft.aerobuild import ALPHA_FIT_PROPERTY, COEFFICIENT_PREFIX, COEFFICIENTS
from aircraft.effectors import EffectorTable, effector_table_path, read_effectors
from aircraft.errors import InputError
from aircraft.units import FT_M, INCH_M, LBF_N, LBM_KG, RAD_PER_DEG, SLUGFT2_KGM2

DEG = RAD_PER_DEG

# The limit sets of Systems/limits.xml in fcs/limit-set order (a test checks the XML has these):
# what a scenario may choose before the aircraft is loaded.
LIMIT_SETS = ("paper", "aircraft", "paper-free-aileron")

_UNIT = {  # (element unit attribute) -> factor to SI
    "FT2": FT_M**2, "FT": FT_M, "IN": INCH_M, "LBS": LBM_KG, "SLUG*FT2": SLUGFT2_KGM2, "M": 1.0, "M2": 1.0,
    "KG": 1.0, "KG*M2": 1.0,
}


def _parse(path: Path) -> ET.Element:
    try:
        return ET.parse(path).getroot()
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except ET.ParseError as err:
        raise InputError(f"{path}: not valid XML ({err})") from None


def _value(el: ET.Element | None, path: Path, what: str, default_unit: str) -> float:
    """The number in element ``el`` in SI units, from its ``unit`` attribute."""
    if el is None or el.text is None:
        raise InputError(f"{path}: missing <{what}>")
    unit = el.get("unit", default_unit).upper()
    if unit not in _UNIT:
        raise InputError(f"{path}: <{what}> has unit {unit!r}, expected one of {', '.join(_UNIT)}")
    try:
        return float(el.text) * _UNIT[unit]
    except ValueError:
        raise InputError(f"{path}: <{what}> is not a number: {el.text.strip()!r}") from None


def _location(el: ET.Element | None, path: Path, what: str) -> np.ndarray:
    """A structural-frame ``<location>`` in metres (x aft, y right, z up)."""
    if el is None:
        raise InputError(f"{path}: missing <location> of {what}")
    unit = el.get("unit", "IN")
    return np.array([_value(_with_unit(el.find(k), unit), path, f"{what}/{k}", unit) for k in "xyz"])


def _with_unit(el: ET.Element | None, unit: str) -> ET.Element | None:
    if el is not None and "unit" not in el.attrib:
        el.set("unit", unit)
    return el


def _structural_to_body(point_m: np.ndarray, cg_m: np.ndarray) -> np.ndarray:
    """Structural (x aft, y right, z up) to body axes from the CG (x forward, y right, z down)."""
    d = point_m - cg_m
    return np.array([-d[0], d[1], -d[2]])


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@dataclass(frozen=True)
class AeroModel:
    """All aerodynamic coefficients as functions of angle of attack (deg).

    ``coefficients(alpha_deg)`` evaluates the 33 of them in one vectorised step: linear
    interpolation between breakpoints held at the ends (``kind == "table"``, as JSBSim's tables),
    or polynomials in alpha (rad) with alpha held within the fitted range (``"polynomial"``).
    The control loops look tables up one alpha at a time, compiled, in the on-board model
    (``controllers.onboard.table_coefficients``).
    """

    kind: str
    names: tuple[str, ...]
    alpha_range_deg: tuple[float, float]
    breakpoints_deg: np.ndarray | None = None   # table kind: (n,)
    values: np.ndarray | None = None            # table kind: (n, 33)
    powers: np.ndarray | None = None            # polynomial kind: (degree+1, 33), row k multiplies alpha_rad**k
    index: dict[str, int] = field(default_factory=dict)

    def coefficients(self, alpha_deg: float | np.ndarray) -> np.ndarray:
        """Coefficients at ``alpha_deg``: shape (33,) for a scalar, (n, 33) for an array."""
        a = np.clip(np.asarray(alpha_deg, dtype=float), *self.alpha_range_deg)
        if self.kind == "table":
            bp = self.breakpoints_deg
            i = np.clip(np.searchsorted(bp, a, side="right") - 1, 0, len(bp) - 2)
            w = ((a - bp[i]) / (bp[i + 1] - bp[i]))[..., None]
            return self.values[i] * (1.0 - w) + self.values[i + 1] * w
        x = np.radians(a)[..., None] ** np.arange(self.powers.shape[0])
        return x @ self.powers

    def scaled(self, factors: Mapping[str, float]) -> AeroModel:
        """This model with coefficients multiplied by ``factors`` ({name: factor}) at every alpha
        (an on-board model's errors in an uncertainty study). An unknown name raises KeyError."""
        scale = np.ones(len(self.names))
        for name, factor in factors.items():
            scale[self.index[name]] = factor
        if self.kind == "table":
            return replace(self, values=self.values * scale)
        return replace(self, powers=self.powers * scale)

    def get(self, name: str, alpha_deg: float | np.ndarray) -> float | np.ndarray:
        """One coefficient by name (a convenience; use ``coefficients`` in loops)."""
        return self.coefficients(alpha_deg)[..., self.index[name]]


def _table_1d(el: ET.Element, path: Path, name: str) -> tuple[np.ndarray, np.ndarray]:
    var = (el.findtext("independentVar") or "").strip()
    if var != "aero/alpha-deg":
        raise InputError(f"{path}: {name}: table must be versus aero/alpha-deg, not {var!r}")
    try:
        data = np.array((el.findtext("tableData") or "").split(), dtype=float).reshape(-1, 2)
    except ValueError:
        raise InputError(f"{path}: {name}: tableData must be pairs of alpha_deg and value") from None
    if len(data) < 2 or np.any(np.diff(data[:, 0]) <= 0):
        raise InputError(f"{path}: {name}: alpha breakpoints must be two or more, increasing")
    if not np.all(np.isfinite(data)):
        raise InputError(f"{path}: {name}: tableData holds a value that is not a finite number")
    return data[:, 0], data[:, 1]


def _polynomial(el: ET.Element, path: Path, name: str) -> dict[int, float]:
    """Parse ``<sum>`` of ``<value>``, ``<product><value/><property/></product>`` and
    ``<product><value/><pow><property/><value>k</value></pow></product>`` in ALPHA_FIT_PROPERTY."""
    terms: dict[int, float] = {}

    def bad() -> InputError:
        return InputError(f"{path}: {name}: expected a table or a polynomial in {ALPHA_FIT_PROPERTY}"
                          " as written by `harv aero build --kind polynomial`")

    for term in el:
        if term.tag == "value":
            power, coef = 0, float(term.text)
        elif term.tag == "product" and len(term) == 2 and term[0].tag == "value":
            x = term[1]
            if x.tag == "property" and x.text.strip() == ALPHA_FIT_PROPERTY:
                power = 1
            elif (x.tag == "pow" and len(x) == 2 and x[0].tag == "property"
                  and x[0].text.strip() == ALPHA_FIT_PROPERTY and x[1].tag == "value"):
                power = int(float(x[1].text))
            else:
                raise bad()
            coef = float(term[0].text)
        else:
            raise bad()
        if not math.isfinite(coef):
            raise InputError(f"{path}: {name}: polynomial coefficient of power {power} is not a finite number")
        terms[power] = terms.get(power, 0.0) + coef
    return terms


def _fit_range_deg(fn: ET.Element | None, path: Path) -> tuple[float, float]:
    """The alpha range (deg) of a polynomial aero file: the clamp in its ALPHA_FIT_PROPERTY,
    ``<max><value>lo</value><min><value>hi</value><property>aero/alpha-rad</property></min></max>``."""
    try:
        outer = fn.find("max")
        return (math.degrees(float(outer.findtext("value"))),
                math.degrees(float(outer.find("min").findtext("value"))))
    except (AttributeError, TypeError, ValueError):
        raise InputError(f"{path}: a polynomial aero file needs the function {ALPHA_FIT_PROPERTY}"
                         " that holds alpha within the fitted range") from None


def read_aero(path: str | os.PathLike) -> AeroModel:
    """Parse the coefficient functions ``aero/harv/<name>`` of a JSBSim aerodynamics file."""
    path = Path(path)
    root = _parse(path)
    if root.tag != "aerodynamics":
        raise InputError(f"{path}: root element must be <aerodynamics>, not <{root.tag}>")
    functions = {f.get("name"): f for f in root.iter("function")}
    missing = [n for n in COEFFICIENTS if COEFFICIENT_PREFIX + n not in functions]
    if missing:
        raise InputError(f"{path}: missing coefficient functions {', '.join(COEFFICIENT_PREFIX + n for n in missing)}")
    tables, polys = {}, {}
    for name in COEFFICIENTS:
        fn = functions[COEFFICIENT_PREFIX + name]
        body = [c for c in fn if c.tag != "description"]
        if len(body) != 1:
            raise InputError(f"{path}: {COEFFICIENT_PREFIX}{name}: expected one table or sum")
        if body[0].tag == "table":
            tables[name] = _table_1d(body[0], path, name)
        elif body[0].tag == "sum":
            polys[name] = _polynomial(body[0], path, name)
        else:
            raise InputError(f"{path}: {COEFFICIENT_PREFIX}{name}: expected <table> or <sum>, not <{body[0].tag}>")
    index = {n: j for j, n in enumerate(COEFFICIENTS)}
    if tables and polys:
        raise InputError(f"{path}: mixes tables and polynomials; use one form for all coefficients")
    if tables:
        # Union of all breakpoints: linear interpolation onto it reproduces every table exactly.
        bp = np.unique(np.concatenate([t[0] for t in tables.values()]))
        values = np.column_stack([np.interp(bp, *tables[n]) for n in COEFFICIENTS])
        return AeroModel("table", COEFFICIENTS, (float(bp[0]), float(bp[-1])), bp, values, index=index)
    lo, hi = _fit_range_deg(functions.get(ALPHA_FIT_PROPERTY), path)
    degree = max(max(p) for p in polys.values())
    powers = np.zeros((degree + 1, len(COEFFICIENTS)))
    for j, n in enumerate(COEFFICIENTS):
        for k, c in polys[n].items():
            powers[k, j] = c
    return AeroModel("polynomial", COEFFICIENTS, (lo, hi), powers=powers, index=index)


@dataclass(frozen=True)
class EngineModel:
    """Maximum-afterburner thrust of one engine versus altitude (ft) and Mach, as JSBSim's
    ``maxthrust * AugThrust(mach, density-altitude)`` table: bilinear, held at the edges."""

    n_engines: int
    mach: np.ndarray          # (m,)
    alt_ft: np.ndarray        # (a,)
    table_lbf: np.ndarray     # (a, m), lbf per engine
    milthrust_lbf: float
    maxthrust_lbf: float

    def max_thrust_lbf(self, alt_ft: float | np.ndarray, mach: float | np.ndarray) -> np.ndarray:
        """Per-engine maximum thrust (lbf)."""
        h = np.clip(np.asarray(alt_ft, dtype=float), self.alt_ft[0], self.alt_ft[-1])
        m = np.clip(np.asarray(mach, dtype=float), self.mach[0], self.mach[-1])
        i = np.clip(np.searchsorted(self.alt_ft, h, side="right") - 1, 0, len(self.alt_ft) - 2)
        j = np.clip(np.searchsorted(self.mach, m, side="right") - 1, 0, len(self.mach) - 2)
        u = (h - self.alt_ft[i]) / (self.alt_ft[i + 1] - self.alt_ft[i])
        v = (m - self.mach[j]) / (self.mach[j + 1] - self.mach[j])
        t = self.table_lbf
        return ((1 - u) * (1 - v) * t[i, j] + u * (1 - v) * t[i + 1, j]
                + (1 - u) * v * t[i, j + 1] + u * v * t[i + 1, j + 1])

    def max_thrust_n(self, h_m: float | np.ndarray, mach: float | np.ndarray) -> np.ndarray:
        """Total maximum thrust of all engines (N) at altitude ``h_m`` (m)."""
        return self.n_engines * LBF_N * self.max_thrust_lbf(np.asarray(h_m) / FT_M, mach)


def _read_engine(path: Path, n_engines: int) -> EngineModel:
    root = _parse(path)
    if root.tag != "turbine_engine":
        raise InputError(f"{path}: expected <turbine_engine>, found <{root.tag}>")
    mil = _value(root.find("milthrust"), path, "milthrust", "LBS") / LBM_KG
    mx = _value(root.find("maxthrust"), path, "maxthrust", "LBS") / LBM_KG
    aug = next((f for f in root.iter("function") if f.get("name") == "AugThrust"), None)
    table = aug.find(".//table") if aug is not None else None      # the table, or a factor times it
    if table is None:
        raise InputError(f"{path}: missing <function name=\"AugThrust\"> table")
    variables = [(v.get("lookup"), v.text.strip()) for v in table.findall("independentVar")]
    if variables != [("row", "velocities/mach"), ("column", "atmosphere/density-altitude")]:
        raise InputError(f"{path}: AugThrust must be rows velocities/mach, columns atmosphere/density-altitude")
    lines = [ln.split() for ln in table.findtext("tableData").strip().splitlines() if ln.strip()]
    alt = np.array(lines[0], dtype=float)
    body = np.array(lines[1:], dtype=float)
    return EngineModel(n_engines, body[:, 0], alt, (body[:, 1:] * mx).T, mil, mx)


@dataclass(frozen=True)
class EffectorLimits:
    """Position limits (rad) and rate limit (rad/s) of one effector."""

    min_rad: float
    max_rad: float
    rate_rps: float


@dataclass(frozen=True)
class Limits:
    """One named limit set: the limits of each limit key of the effector table (the HARV's: stab
    (each half), aileron, rudder, tv_pitch (each nozzle), tv_yaw), as ``limits["stab"]`` or
    ``limits.stab``."""

    index: int
    by_key: Mapping[str, EffectorLimits]

    def __getitem__(self, key: str) -> EffectorLimits:
        return self.by_key[key]

    def __getattr__(self, key: str) -> EffectorLimits:
        try:
            return self.__dict__["by_key"][key]
        except KeyError:
            raise AttributeError(key) from None


def _limit_property(key: str) -> str:
    return key.replace("_", "-")


def _read_limits(paths: list[Path], keys: tuple[str, ...]) -> dict[str, Limits]:
    """The limit sets of the systems files for the effector table's limit ``keys``: the sets are
    the cases of the switch ``fcs/limits/<first key>-min-deg`` on ``fcs/limit-set``; no switch,
    no limit sets."""
    declared: dict[str, float] = {}
    switch: ET.Element | None = None
    switch_name = f"fcs/limits/{_limit_property(keys[0])}-min-deg" if keys else None
    for path in paths:
        root = _parse(path)
        for prop in root.iter("property"):
            if prop.get("value") is not None:
                declared[prop.text.strip()] = float(prop.get("value"))
        for sw in root.iter("switch"):
            if sw.get("name") == switch_name:
                switch = sw
    if switch is None:
        return {}
    order = [switch.find("default").get("value")] + [t.get("value") for t in switch.findall("test")]
    sets = {}
    for index, prop in enumerate(order):
        name = prop.split("/")[2]
        effs = {}
        for key in keys:
            e = _limit_property(key)
            try:
                effs[key] = EffectorLimits(declared[f"fcs/limits/{name}/{e}-min-deg"] * DEG,
                                           declared[f"fcs/limits/{name}/{e}-max-deg"] * DEG,
                                           declared[f"fcs/limits/{e}-rate-dps"] * DEG)
            except KeyError as err:
                raise InputError(f"systems files: limit set {name!r} lacks property {err.args[0]}") from None
        sets[name] = Limits(index, effs)
    return sets


@dataclass(frozen=True)
class Plant:
    """What the harness needs of any JSBSim aircraft: its effector table, its engine count and its
    limit sets (empty when its systems declare none)."""

    name: str
    folder: Path
    effectors: EffectorTable
    n_engines: int
    limit_sets: dict[str, Limits]
    files: dict[str, str]           # SHA-256 of each file the aircraft is made of


def _engines(doc: ET.Element) -> list[ET.Element]:
    propulsion = doc.find("propulsion")
    return propulsion.findall("engine") if propulsion is not None else []


def _system_files(folder: Path, doc: ET.Element) -> list[Path]:
    return [_xml_path(folder / "Systems", s.get("file")) for s in doc.findall("system") if s.get("file") is not None]


def _aircraft_files(folder: Path, doc: ET.Element, aero_file: Path | None, table_file: Path) -> dict[str, str]:
    """SHA-256 of the main file, its aerodynamics file (when it has one), engines, thrusters,
    systems and the effector table."""
    main = folder / f"{folder.name}.xml"
    engines = _engines(doc)
    engine_files = {_xml_path(folder / "Engines", e.get("file")) for e in engines}
    thrusters = {_xml_path(folder / "Engines", t.get("file")) for e in engines for t in e.findall("thruster")}
    files = [main, *([aero_file] if aero_file is not None else []), *sorted(engine_files), *sorted(thrusters),
             *_system_files(folder, doc), table_file]
    return {str(p): _sha256(p) for p in files if p.is_file()}


def load_plant(root: str | os.PathLike | None = None, name: str = DEFAULT_AIRCRAFT,
               effectors_file: str | os.PathLike | None = None, aero_file: str | os.PathLike | None = None) -> Plant:
    """Aircraft ``name`` under JSBSim ``root`` as the harness flies it: engines from its XML, the
    effector table beside it (or ``effectors_file``), limit sets from its systems files; its
    files' hashes with ``aero_file`` instead of the aerodynamics file it names, when given."""
    folder = aircraft_dir(name, root)
    main = folder / f"{name}.xml"
    doc = _parse(main)
    table_file = Path(effectors_file) if effectors_file is not None else effector_table_path(folder)
    table = read_effectors(table_file)
    aero = doc.find("aerodynamics")
    if aero_file is not None:
        aero_file = Path(aero_file)
    elif aero is not None and aero.get("file") is not None:
        aero_file = aero_path(main)
    return Plant(name, folder, table, len(_engines(doc)), _read_limits(_system_files(folder, doc), table.limit_keys),
                 _aircraft_files(folder, doc, aero_file, table_file))


@dataclass(frozen=True)
class Airframe:
    """Geometry, mass, inertia, effector geometry and limits, aerodynamics and engines (SI)."""

    name: str
    wing_area_m2: float
    span_m: float
    chord_m: float
    mass_kg: float
    ixx_kgm2: float
    iyy_kgm2: float
    izz_kgm2: float
    ixz_kgm2: float
    aero_ref_from_cg_m: np.ndarray
    nozzle_left_from_cg_m: np.ndarray
    nozzle_right_from_cg_m: np.ndarray
    aero: AeroModel
    engine: EngineModel
    limit_sets: dict[str, Limits]
    files: dict[str, str]
    effectors: EffectorTable

    @property
    def wing_area_ft2(self) -> float:
        return self.wing_area_m2 / FT_M**2

    @property
    def span_ft(self) -> float:
        return self.span_m / FT_M

    @property
    def chord_ft(self) -> float:
        return self.chord_m / FT_M

    @property
    def inertia_kgm2(self) -> np.ndarray:
        """Body-axis inertia tensor (kg m^2)."""
        return np.array([[self.ixx_kgm2, 0.0, -self.ixz_kgm2],
                         [0.0, self.iyy_kgm2, 0.0],
                         [-self.ixz_kgm2, 0.0, self.izz_kgm2]])


def aero_path(main_file: str | os.PathLike) -> Path:
    """The aerodynamics file an aircraft file refers to (``<aerodynamics file=...>``)."""
    main_file = Path(main_file)
    el = _parse(main_file).find("aerodynamics")
    if el is None or el.get("file") is None:
        raise InputError(f"{main_file}: <aerodynamics file=...> expected (the aero tables live in their own file)")
    return _xml_path(main_file.parent, el.get("file"))


def _xml_path(folder: Path, name: str) -> Path:
    path = Path(name) if os.path.isabs(name) else folder / name
    return path if path.suffix == ".xml" else path.with_name(path.name + ".xml")


def load_airframe(root: str | os.PathLike | None = None, name: str = DEFAULT_AIRCRAFT,
                  aero_file: str | os.PathLike | None = None) -> Airframe:
    """Read aircraft ``name`` under JSBSim ``root`` (see ``aircraft.jsbsim_root``); ``aero_file``
    replaces the aerodynamics file the aircraft names (for model-mismatch studies)."""
    folder = aircraft_dir(name, root)
    main = folder / f"{name}.xml"
    doc = _parse(main)
    metrics, mass = doc.find("metrics"), doc.find("mass_balance")
    if metrics is None or mass is None:
        raise InputError(f"{main}: needs <metrics> and <mass_balance>")
    cg = _location(mass.find("location[@name='CG']"), main, "CG")
    rp = _location(metrics.find("location[@name='AERORP']"), main, "AERORP")
    inertia = {k: _value(mass.find(k), main, f"mass_balance/{k}", "SLUG*FT2") for k in ("ixx", "iyy", "izz")}
    ixz_el = mass.find("ixz")
    ixz = _value(ixz_el, main, "mass_balance/ixz", "SLUG*FT2") if ixz_el is not None else 0.0
    if mass.get("negated_crossproduct_inertia", "true") != "false":
        ixz = -ixz  # JSBSim's default: the file holds minus the product of inertia
    total = _value(mass.find("emptywt"), main, "emptywt", "LBS")
    total += sum(_value(pm.find("weight"), main, "pointmass/weight", "LBS") for pm in mass.findall("pointmass"))
    propulsion = doc.find("propulsion")
    engines = _engines(doc)
    if len(engines) != 2:
        raise InputError(f"{main}: expected two <engine> elements, found {len(engines)}")
    total += sum(_value(t.find("contents"), main, "tank/contents", "LBS") for t in propulsion.findall("tank"))
    nozzles = [_structural_to_body(_location(e.find("thruster/location"), main, "thruster"), cg) for e in engines]
    left, right = sorted(nozzles, key=lambda r: r[1])
    engine_files = {_xml_path(folder / "Engines", e.get("file")) for e in engines}
    if len(engine_files) != 1:
        raise InputError(f"{main}: both engines must use the same engine file")
    engine_file = engine_files.pop()
    aero_file = Path(aero_file) if aero_file is not None else aero_path(main)
    table_file = effector_table_path(folder)
    effectors = read_effectors(table_file)
    return Airframe(
        name=name,
        wing_area_m2=_value(metrics.find("wingarea"), main, "wingarea", "FT2"),
        span_m=_value(metrics.find("wingspan"), main, "wingspan", "FT"),
        chord_m=_value(metrics.find("chord"), main, "chord", "FT"),
        mass_kg=total,
        ixx_kgm2=inertia["ixx"], iyy_kgm2=inertia["iyy"], izz_kgm2=inertia["izz"], ixz_kgm2=ixz,
        aero_ref_from_cg_m=_structural_to_body(rp, cg),
        nozzle_left_from_cg_m=left,
        nozzle_right_from_cg_m=right,
        aero=read_aero(aero_file),
        engine=_read_engine(engine_file, len(engines)),
        limit_sets=_read_limits(_system_files(folder, doc), effectors.limit_keys),
        files=_aircraft_files(folder, doc, aero_file, table_file),
        effectors=effectors,
    )


def with_property_overrides(af: Airframe | Plant, properties: dict[str, float]) -> Airframe | Plant:
    """``af`` with the limit properties among ``properties`` (JSBSim names, as a scenario sets them
    on the plant) applied to its limit sets: ``fcs/limits/<effector>-rate-dps`` (every set) and
    ``fcs/limits/<set>/<effector>-min-deg`` / ``-max-deg``. Other properties leave it unchanged."""
    def pick(name: str, current_rad: float) -> float:
        return properties[name] * DEG if name in properties else current_rad

    sets = {}
    for set_name, limits in af.limit_sets.items():
        changed = {}
        for key, lim in limits.by_key.items():
            e = _limit_property(key)
            changed[key] = EffectorLimits(pick(f"fcs/limits/{set_name}/{e}-min-deg", lim.min_rad),
                                          pick(f"fcs/limits/{set_name}/{e}-max-deg", lim.max_rad),
                                          pick(f"fcs/limits/{e}-rate-dps", lim.rate_rps))
        sets[set_name] = Limits(limits.index, changed)
    return replace(af, limit_sets=sets)


def normalised_vector_to_angles(delta_y: float, delta_z: float) -> tuple[float, float]:
    """Paper's normalised thrust-vector commands (eq. 15: T_y = T delta_y, T_z = T delta_z) to the
    nozzle pitch and yaw angles (rad) of eq. 2 that give the same T_y and T_z."""
    if abs(delta_y) > 1 or abs(delta_z) > 1 or delta_y**2 + delta_z**2 > 1:
        raise ValueError(f"normalised vector ({delta_y}, {delta_z}) must satisfy dy^2 + dz^2 <= 1")
    pitch = math.asin(delta_z)
    return pitch, math.asin(delta_y / math.cos(pitch))
