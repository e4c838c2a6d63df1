"""Write a JSBSim ``<aerodynamics>`` file from a table of coefficients versus angle of attack.

Input: a CSV shaped like ``shared/data/harv_aero_alpha.csv`` (first column ``alpha_deg``, then the
33 coefficient columns named in ``COEFFICIENTS``; semantics in that data set's README). Output:
one JSBSim aerodynamics file with

* one function ``aero/harv/<name>`` per coefficient, either the table itself (linear in α) or a
  polynomial fit in α (``kind="polynomial"``: the paper's assumption 5, "derivatives fitted with
  polynomials that are functions of angle of attack");
* the six axes: LIFT, DRAG, SIDE in the wind frame, ROLL, PITCH, YAW in body axes about the
  aerodynamic reference point (``AERORP`` in the aircraft file; JSBSim moves them to the CG).

Every term is ``qbar * S [* b or cbar] * C(alpha) [* x]`` with ``x`` the sideslip (deg), the
non-dimensional rate ``p b/2V``, ``q cbar/2V``, ``r b/2V`` (expressed in degrees, through
``aero/bi2vel`` and ``aero/ci2vel``) or a surface deflection (deg): the stabilator halves
separately (eq. 16 of the paper: symmetric use pitches, differential use rolls), aileron, rudder.
"""

from __future__ import annotations

import csv
import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aircraft.errors import InputError
from aircraft.files import atomic_write
from aircraft.units import DEG_PER_RAD

COEFFICIENTS = (
    "CL", "CL_q", "CL_dsl", "CL_dsr",
    "CD0", "CD_q", "CD_dsl", "CD_dsr",
    "Cm", "Cm_q", "Cm_dsl", "Cm_dsr",
    "CY_beta", "CY_p", "CY_r", "CY_dsl", "CY_dsr", "CY_da", "CY_dr",
    "Cl_beta", "Cl_p", "Cl_r", "Cl_dsl", "Cl_dsr", "Cl_da", "Cl_dr",
    "Cn_beta", "Cn_p", "Cn_r", "Cn_dsl", "Cn_dsr", "Cn_da", "Cn_dr",
)

# What multiplies each coefficient's suffix: (property of the multiplier, description).
MULTIPLIERS = {
    "beta": ("aero/beta-deg", "sideslip (deg)"),
    "p": ("aero/harv/p-hat-deg", "p b/2V (deg)"),
    "q": ("aero/harv/q-hat-deg", "q cbar/2V (deg)"),
    "r": ("aero/harv/r-hat-deg", "r b/2V (deg)"),
    "dsl": ("aero/harv/dsl-deg", "left stabilator (deg, trailing edge down)"),
    "dsr": ("aero/harv/dsr-deg", "right stabilator (deg, trailing edge down)"),
    "da": ("aero/harv/da-deg", "aileron (deg)"),
    "dr": ("aero/harv/dr-deg", "rudder (deg)"),
}

# Axis of each coefficient family, the reference length of its moment, and its JSBSim name.
AXES = (
    ("LIFT", "CL", None), ("DRAG", "CD", None), ("SIDE", "CY", None),
    ("ROLL", "Cl", "metrics/bw-ft"), ("PITCH", "Cm", "metrics/cbarw-ft"), ("YAW", "Cn", "metrics/bw-ft"),
)

# A surface's effectiveness (Systems/actuators.xml, 1 unless a fault scales it) multiplies its
# position, so every coefficient of that surface scales with it (they are linear in the deflection).
_EFFECTIVENESS = " (fcs/effectiveness/*: 1 unless a loss-of-effectiveness fault lowers it)"

# Derived inputs, each a product of properties and a constant: name -> (properties, factor, text).
DERIVED_INPUTS = {
    "aero/harv/p-hat-deg": (("velocities/p-aero-rad_sec", "aero/bi2vel"), DEG_PER_RAD, "p b/2V in degrees"),
    "aero/harv/q-hat-deg": (("velocities/q-aero-rad_sec", "aero/ci2vel"), DEG_PER_RAD, "q cbar/2V in degrees"),
    "aero/harv/r-hat-deg": (("velocities/r-aero-rad_sec", "aero/bi2vel"), DEG_PER_RAD, "r b/2V in degrees"),
    "aero/harv/dsl-deg": (("fcs/stab-left-pos-rad", "fcs/effectiveness/stab-left"), DEG_PER_RAD,
                          "left stabilator position in degrees, times its effectiveness" + _EFFECTIVENESS),
    "aero/harv/dsr-deg": (("fcs/stab-right-pos-rad", "fcs/effectiveness/stab-right"), DEG_PER_RAD,
                          "right stabilator position in degrees, times its effectiveness" + _EFFECTIVENESS),
    "aero/harv/da-deg": (("fcs/aileron-pos-rad", "fcs/effectiveness/aileron"), DEG_PER_RAD,
                         "aileron position in degrees, times its effectiveness" + _EFFECTIVENESS),
    "aero/harv/dr-deg": (("fcs/rudder-pos-rad", "fcs/effectiveness/rudder"), DEG_PER_RAD,
                         "rudder position in degrees, times its effectiveness" + _EFFECTIVENESS),
}

ALPHA_FIT_PROPERTY = "aero/harv/alpha-fit-rad"
# JSBSim's trim brackets alpha within <alphalimits>. Above about 70 deg the body-axis wdot it
# drives to zero stops changing sign with alpha (the velocity turns towards body z), and the
# bracket search fails even for easy trims; 70 deg still covers the post-stall range.
TRIM_ALPHA_MAX_DEG = 70.0
COEFFICIENT_PREFIX = "aero/harv/"


@dataclass(frozen=True)
class AeroTable:
    """Coefficients versus angle of attack: ``values[i, j]`` is ``names[j]`` at ``alpha_deg[i]``."""

    alpha_deg: np.ndarray
    names: tuple[str, ...]
    values: np.ndarray
    source: Path
    sha256: str


@dataclass(frozen=True)
class PolynomialFit:
    """Polynomial in α (rad) per coefficient, highest power last, and its error on the table;
    ``max_degree`` the highest degree allowed (below the one asked for when the table has fewer
    rows than that degree needs)."""

    coefficients: dict[str, np.ndarray]
    max_error: dict[str, float]
    rms_error: dict[str, float]
    max_degree: int


def read_aero_csv(path: str | os.PathLike) -> AeroTable:
    """Read and validate a coefficient table; errors name the file and the line or column."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: file not found")
    raw = path.read_bytes()
    try:
        rows = list(csv.reader(raw.decode("utf-8-sig").splitlines()))
    except UnicodeDecodeError as err:
        raise InputError(f"{path}: not UTF-8 text ({err.reason} at byte {err.start})") from None
    if not rows:
        raise InputError(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    if header[0] != "alpha_deg":
        raise InputError(f"{path}: line 1: first column must be 'alpha_deg', found {header[0]!r}")
    missing = [c for c in COEFFICIENTS if c not in header]
    if missing:
        raise InputError(f"{path}: line 1: missing columns {', '.join(missing)}")
    unknown = [c for c in header[1:] if c not in COEFFICIENTS]
    if unknown:
        raise InputError(f"{path}: line 1: unknown columns {', '.join(unknown)}")
    data = []
    for lineno, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise InputError(f"{path}: line {lineno}: {len(row)} fields, expected {len(header)}")
        try:
            values = [float(x) for x in row]
        except ValueError as err:
            raise InputError(f"{path}: line {lineno}: {err}") from None
        bad = [header[i] for i, x in enumerate(values) if not np.isfinite(x)]
        if bad:
            raise InputError(f"{path}: line {lineno}, column {bad[0]}: not a finite number")
        data.append(values)
    table = np.array(data)
    if len(table) < 2 or not np.all(np.diff(table[:, 0]) > 0):
        raise InputError(f"{path}: alpha_deg must have two or more strictly increasing values")
    order = [header.index(c) for c in COEFFICIENTS]
    return AeroTable(table[:, 0], COEFFICIENTS, table[:, order], path, hashlib.sha256(raw).hexdigest())


MAX_DEGREE = 6


def fit_polynomials(table: AeroTable, max_degree: int = MAX_DEGREE, tolerance: float = 0.03) -> PolynomialFit:
    """Least-squares polynomial in α (rad) for each coefficient: the lowest degree whose RMS error
    is within ``tolerance`` of the coefficient's range over the table (``max_degree`` at most, and
    at most one below the number of rows: n rows determine a polynomial of degree n - 1, a higher
    one is not determined by them)."""
    x = np.radians(table.alpha_deg)
    max_degree = min(max_degree, len(x) - 1)
    coefficients, max_error, rms_error = {}, {}, {}
    for j, name in enumerate(table.names):
        y = table.values[:, j]
        span = float(np.ptp(y))
        for degree in range(0, max_degree + 1):
            poly = np.polynomial.polynomial.polyfit(x, y, degree)
            err = np.polynomial.polynomial.polyval(x, poly) - y
            if np.sqrt(np.mean(err**2)) <= tolerance * span or degree == max_degree:
                break
        coefficients[name] = poly
        max_error[name] = float(np.max(np.abs(err)))
        rms_error[name] = float(np.sqrt(np.mean(err**2)))
    return PolynomialFit(coefficients, max_error, rms_error, max_degree)


def _num(x: float) -> str:
    return f"{x:.9g}"


def _describe(name: str) -> str:
    family, _, suffix = name.partition("_")
    if not suffix:
        return f"{name}: static part at zero rates and controls (no unit)"
    return f"{name}: derivative of {family} per degree of {MULTIPLIERS[suffix][1]}"


def _function(name: str, description: str, body: list[str], indent: str = "  ") -> list[str]:
    """A JSBSim ``<function>`` element, its body lines indented one level inside it."""
    return [f'{indent}<function name="{name}">', f"{indent}  <description>{description}</description>",
            *(f"{indent}  {line}" for line in body), f"{indent}</function>"]


def _table_function(name: str, alpha_deg: np.ndarray, values: np.ndarray) -> list[str]:
    rows = [f"      {_num(a):>8} {_num(v)}" for a, v in zip(alpha_deg, values)]
    body = ["<table>", '  <independentVar lookup="row">aero/alpha-deg</independentVar>', "  <tableData>",
            *rows, "  </tableData>", "</table>"]
    return _function(COEFFICIENT_PREFIX + name, f"{_describe(name)}; linear in alpha", body)


def _polynomial_function(name: str, poly: np.ndarray, max_err: float) -> list[str]:
    terms = [f"  <value>{_num(poly[0])}</value>"]
    for k, c in enumerate(poly[1:], start=1):
        if k == 1:
            x = f"<property>{ALPHA_FIT_PROPERTY}</property>"
        else:
            x = f"<pow><property>{ALPHA_FIT_PROPERTY}</property><value>{k}</value></pow>"
        terms.append(f"  <product><value>{_num(c)}</value>{x}</product>")
    description = (f"{_describe(name)}; polynomial of degree {len(poly) - 1} in alpha (rad),"
                   f" max error {max_err:.3g} on the table")
    return _function(COEFFICIENT_PREFIX + name, description, ["<sum>", *terms, "</sum>"])


def _derived_inputs(alpha_min_deg: float, alpha_max_deg: float, polynomial: bool) -> list[str]:
    lines = []
    if polynomial:
        clamp = (f"<max><value>{_num(np.radians(alpha_min_deg))}</value>"
                 f"<min><value>{_num(np.radians(alpha_max_deg))}</value>"
                 "<property>aero/alpha-rad</property></min></max>")
        lines += _function(ALPHA_FIT_PROPERTY, "alpha (rad) held within the fitted range, so the polynomials"
                           " do not run away outside it", [clamp])
    for name, (props, factor, text) in DERIVED_INPUTS.items():
        inner = "".join(f"<property>{p}</property>" for p in props)
        lines += _function(name, text, [f"<product>{inner}<value>{_num(factor)}</value></product>"])
    return lines


def _axes() -> list[str]:
    lines = []
    for axis, family, length in AXES:
        lines.append(f'  <axis name="{axis}">')
        for name in COEFFICIENTS:
            fam, _, suffix = name.partition("_")
            if fam.rstrip("0") != family:
                continue
            factors = ["aero/qbar-psf", "metrics/Sw-sqft"] + ([length] if length else [])
            factors.append(COEFFICIENT_PREFIX + name)
            if suffix:
                factors.append(MULTIPLIERS[suffix][0])
            kind, unit = ("moment", "lbf ft") if length else ("force", "lbf")
            inner = "".join(f"<property>{p}</property>" for p in factors)
            lines += _function(f"aero/{kind}/{name}", f"{axis} {kind} from {name} ({unit})",
                               [f"<product>{inner}</product>"], indent="    ")
        lines.append("  </axis>")
    return lines


def aero_xml(table: AeroTable, kind: str = "table", fit: PolynomialFit | None = None) -> str:
    """The text of the aerodynamics file for ``table`` as tables or as polynomial fits."""
    if kind not in ("table", "polynomial"):
        raise InputError(f"aero build: kind must be 'table' or 'polynomial', not {kind!r}")
    if kind == "polynomial" and fit is None:
        fit = fit_polynomials(table)
    a0, a1 = float(table.alpha_deg[0]), float(table.alpha_deg[-1])
    header = [
        '<?xml version="1.0"?>',
        "<!--",
        "  F-18 HARV aerodynamics for JSBSim, written by `harv aero build`: do not edit by hand,",
        "  rebuild from the table instead.",
        f"  Source table: {table.source.name} (sha256 {table.sha256})",
        "  Data: NASA F-18 HARV aerodynamic database (TM-107601 'f18bas' lineage); see",
        "  shared/data/README.md. Coefficients versus alpha only; beta effects linear.",
        f"  Form: {kind}" + (" (least-squares polynomials in alpha, rad)" if kind == "polynomial" else
                             " (linear interpolation between breakpoints, held at the ends)"),
        "  Forces in the wind frame; moments in body axes about AERORP.",
    ]
    if kind == "polynomial":
        header.append("  Fit error on the table (max abs, rms):")
        header += [f"    {n:8s} {fit.max_error[n]:.3e} {fit.rms_error[n]:.3e}" for n in COEFFICIENTS]
    header.append("-->")
    body = [
        "<aerodynamics>",
        "  <!-- the alpha range JSBSim's trim searches (see aircraft.aerobuild.TRIM_ALPHA_MAX_DEG) -->",
        f'  <alphalimits unit="DEG"><min>{_num(a0)}</min><max>{_num(min(a1, TRIM_ALPHA_MAX_DEG))}</max></alphalimits>',
    ]
    body += _derived_inputs(a0, a1, kind == "polynomial")
    for j, name in enumerate(COEFFICIENTS):
        if kind == "table":
            body += _table_function(name, table.alpha_deg, table.values[:, j])
        else:
            body += _polynomial_function(name, fit.coefficients[name], fit.max_error[name])
    body += _axes()
    body.append("</aerodynamics>")
    return "\n".join(header + body) + "\n"


def build(csv_path: str | os.PathLike, xml_path: str | os.PathLike, kind: str = "table") -> PolynomialFit | None:
    """Read ``csv_path``, write the aerodynamics file ``xml_path``; returns the fit for polynomials."""
    xml_path = Path(xml_path)
    if not xml_path.parent.is_dir():
        raise InputError(f"{xml_path}: folder {xml_path.parent} does not exist")
    table = read_aero_csv(csv_path)
    fit = fit_polynomials(table) if kind == "polynomial" else None
    atomic_write(xml_path, lambda fh: fh.write(aero_xml(table, kind, fit)))
    return fit
