"""The ``[plant]`` of a scenario: scatter of the aircraft JSBSim flies (not of what the controller
believes, ``harness.uncertainty``), drawn once per run from ``[simulation] seed``.

Keys (standard deviations; a factor is ``1 + sd * N(0, 1)``, held at 0.1 or more):

* ``control_sd``, ``damping_sd``, ``stability_sd``, ``<coefficient>_sd``: the aerodynamic
  coefficients, grouped as ``[uncertainty]`` groups them (``harness.uncertainty.GROUPS``);
* ``mass_sd`` (the empty weight), ``inertia_sd`` (Ixx, Iyy, Izz, each drawn), ``cg_x_sd_m`` (the
  CG's fore-aft shift, m, absolute), ``thrust_sd`` (both engines' thrust), ``bandwidth_sd`` (the
  effectors' actuator bandwidths), ``rate_sd`` (their rate limits).

The shipped XML stays as it is: the run flies a copy of the aircraft in its temporary folder (as an
aero override does, ``aircraft.swap``) whose aerodynamic coefficient functions are multiplied by
their factors, whose mass balance and engine thrusts are scaled, and whose actuator bandwidth and
rate-limit properties are set scaled at the start. ``meta.json`` records every factor drawn.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from aircraft.aerobuild import COEFFICIENT_PREFIX, COEFFICIENTS
from aircraft.effectors import EffectorTable
from aircraft.errors import InputError, did_you_mean
from aircraft.swap import aero_override_root
from harness.uncertainty import COEFFICIENT_KEYS, GROUPS, coefficient_sds, plant_stream, standard_deviation

OTHER_KEYS = ("mass_sd", "inertia_sd", "cg_x_sd_m", "thrust_sd", "bandwidth_sd", "rate_sd")
KEYS = (*GROUPS, *COEFFICIENT_KEYS, *OTHER_KEYS)
# the draws after the coefficients', in this order (a seed gives the same factors whatever is set)
DRAWS = ("mass", "ixx", "iyy", "izz", "cg_x_m", "thrust", "bandwidth", "rate")
_SD_OF = {"mass": "mass_sd", "ixx": "inertia_sd", "iyy": "inertia_sd", "izz": "inertia_sd",
          "cg_x_m": "cg_x_sd_m", "thrust": "thrust_sd", "bandwidth": "bandwidth_sd", "rate": "rate_sd"}
MIN_FACTOR = 0.1
IN_PER_M = 1.0 / 0.0254


@dataclass(frozen=True)
class PlantScatter:
    """Standard deviations: relative per aero coefficient (zeros left out) and of the rest."""

    aero_sd: dict[str, float]
    mass_sd: float = 0.0
    inertia_sd: float = 0.0
    cg_x_sd_m: float = 0.0
    thrust_sd: float = 0.0
    bandwidth_sd: float = 0.0
    rate_sd: float = 0.0

    @property
    def active(self) -> bool:
        return bool(self.aero_sd) or any(getattr(self, k) > 0.0 for k in OTHER_KEYS)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, object], source: str,
                     via: Mapping[str, str] | None = None) -> PlantScatter:
        """From a scenario's ``[plant]`` keys; one-line InputError naming the file and the key."""
        values: dict[str, float] = {}
        for key, value in mapping.items():
            where = f"{source}: {(via or {}).get(key, '')}[plant] {key}"
            if key not in KEYS:
                raise InputError(f"{where}: unknown key{did_you_mean(key, KEYS)}; expected a group "
                                 f"({', '.join(GROUPS)}), <coefficient>_sd or one of {', '.join(OTHER_KEYS)}")
            values[key] = standard_deviation(where, value, 5.0 if key == "cg_x_sd_m" else 1.0)
        return cls(coefficient_sds(values), **{k: values.get(k, 0.0) for k in OTHER_KEYS})


def draw_plant(scatter: PlantScatter, seed: int) -> dict:
    """The plant's factors (and CG shift, m) drawn from ``seed``: {"aero": {coefficient: factor},
    "mass": ..., "cg_x_m": ..., ...}, only what has a standard deviation."""
    z = plant_stream(seed).standard_normal(len(COEFFICIENTS) + len(DRAWS)).tolist()
    aero = {name: max(MIN_FACTOR, 1.0 + scatter.aero_sd[name] * x)
            for name, x in zip(COEFFICIENTS, z) if name in scatter.aero_sd}
    out: dict = {"aero": aero} if aero else {}
    for name, x in zip(DRAWS, z[len(COEFFICIENTS):]):
        sd = getattr(scatter, _SD_OF[name])
        if sd > 0.0:
            out[name] = sd * x if name == "cg_x_m" else max(MIN_FACTOR, 1.0 + sd * x)
    return out


def _scale_text(el: ET.Element | None, factor: float) -> None:
    if el is not None and el.text is not None:
        el.text = f" {float(el.text) * factor!r} "


def scattered_root(draw: dict, name: str, root: Path, aero_file: Path | None, work: Path) -> Path:
    """A JSBSim root under ``work`` holding a copy of aircraft ``name`` (with ``aero_file`` when
    given) scattered by ``draw``; the shipped files are only read."""
    source = root / "aircraft" / name
    if aero_file is None:
        aero_file = _aero_file(source / f"{name}.xml")
    jsb_root = aero_override_root(aero_file, work, name=name, root=root)
    folder = jsb_root / "aircraft" / name
    main_path = folder / f"{name}.xml"
    if "aero" in draw:
        path = _aero_file(main_path)
        tree = ET.parse(path)
        for fn in tree.getroot().iter("function"):
            coefficient = (fn.get("name") or "").removeprefix(COEFFICIENT_PREFIX)
            if coefficient in draw["aero"] and (fn.get("name") or "").startswith(COEFFICIENT_PREFIX):
                body = [c for c in fn if c.tag != "description"]
                product = ET.Element("product")
                ET.SubElement(product, "value").text = repr(draw["aero"][coefficient])
                for child in body:
                    fn.remove(child)
                    product.append(child)
                fn.append(product)
        tree.write(path)
    doc = ET.parse(main_path)
    balance = doc.getroot().find("mass_balance")
    if balance is not None:
        for key in ("ixx", "iyy", "izz"):
            _scale_text(balance.find(key), draw.get(key, 1.0))
        _scale_text(balance.find("emptywt"), draw.get("mass", 1.0))
        cg = balance.find("location[@name='CG']")
        if cg is not None and "cg_x_m" in draw:
            x = cg.find("x")
            unit = cg.get("unit", "IN").upper()
            x.text = f" {float(x.text) + draw['cg_x_m'] * (IN_PER_M if unit == 'IN' else 1.0)!r} "
    doc.write(main_path)
    if "thrust" in draw:
        for engine in {e.get("file") for e in doc.getroot().iter("engine")}:
            path = folder / "Engines" / f"{engine}.xml"
            tree = ET.parse(path)
            for key in ("milthrust", "maxthrust"):
                _scale_text(tree.getroot().find(key), draw["thrust"])
            tree.write(path)
    return jsb_root


def _aero_file(main_path: Path) -> Path:
    aero = ET.parse(main_path).getroot().find("aerodynamics")
    if aero is None or aero.get("file") is None:
        raise InputError(f"{main_path}: [plant] needs an aircraft whose aerodynamics are in a file of their own")
    return main_path.parent / f"{aero.get('file')}.xml"


def actuator_properties(draw: dict, folder: Path, table: EffectorTable,
                        properties: Mapping[str, float]) -> dict[str, float]:
    """The scattered bandwidth (the effectors' actuators' ``<lag>`` properties) and rate-limit
    (``fcs/limits/<limit>-rate-dps``) properties, from the scenario's ``properties`` or the
    values the aircraft's systems files declare."""
    if "bandwidth" not in draw and "rate" not in draw:
        return {}
    declared: dict[str, float] = {}
    lags: set[str] = set()
    actuators = {e.actuator for e in table.effectors if e.actuator is not None}
    for system in ET.parse(folder / f"{folder.name}.xml").getroot().findall("system"):
        root = ET.parse(folder / "Systems" / f"{system.get('file')}.xml").getroot()
        for prop in root.iter("property"):
            if prop.get("value") is not None and prop.text:
                declared[prop.text.strip()] = float(prop.get("value"))
        for actuator in root.iter("actuator"):
            lag = actuator.findtext("lag")
            if actuator.get("name") in actuators and lag and not re.fullmatch(r"[-+0-9.eE\s]+", lag):
                lags.add(lag.strip())
    rates = {f"fcs/limits/{key.replace('_', '-')}-rate-dps" for key in table.limit_keys}
    out = {}
    for group, props in (("bandwidth", lags), ("rate", rates)):
        if group in draw:
            for prop in sorted(props):
                base = properties.get(prop, declared.get(prop))
                if base is not None and math.isfinite(base):
                    out[prop] = base * draw[group]
    return out

