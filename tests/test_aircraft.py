"""The f18harv JSBSim model against its data: loading, mass, aerodynamics, vectoring, actuators,
trim. Everything flies plain JSBSim (no harness); the flight records are replayed in test_replay.py."""

from __future__ import annotations

import csv
import math
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import jsbsim
import numpy as np
import pytest

import aircraft
from aircraft import aerobuild, jsbsim_root
from aircraft.errors import InputError
from aircraft.model import load_airframe, normalised_vector_to_angles
from aircraft.swap import aero_override_root

DATA = Path(__file__).parent / "data"
AERO_DIR = jsbsim_root() / "aircraft" / "f18harv" / "aero"
CSV = AERO_DIR / "harv_aero_alpha.csv"
GEOMETRY = tomllib.loads((DATA / "harv_mass_geometry.toml").read_text())
DT = 1.0 / 120.0
# Angles of attack between the tables' 4-degree breakpoints, across the whole range.
ALPHAS_BETWEEN = (-11.3, -0.7, 3.7, 17.9, 27.5, 41.1, 51.2, 66.6, 77.9, 88.4)


def new_fdm(root: Path | None = None) -> jsbsim.FGFDMExec:
    fdm = jsbsim.FGFDMExec(str(root or jsbsim_root()))
    fdm.set_debug_level(0)
    assert fdm.load_model("f18harv")
    fdm.set_dt(DT)
    return fdm


def start(fdm, alpha_deg: float, vt_fps: float = 400.0, h_ft: float = 20000.0, beta_deg: float = 0.0):
    """Wings-level state at alpha/beta with zero rates, set from body velocities; run_ic."""
    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    fdm["ic/u-fps"] = vt_fps * math.cos(a) * math.cos(b)
    fdm["ic/v-fps"] = vt_fps * math.sin(b)
    fdm["ic/w-fps"] = vt_fps * math.sin(a) * math.cos(b)
    fdm["ic/theta-rad"] = a
    fdm["ic/h-sl-ft"] = h_ft
    assert fdm.run_ic()
    return fdm


def csv_table() -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The aero table read independently of aircraft.aerobuild (plain csv)."""
    with CSV.open() as f:
        rows = list(csv.DictReader(f))
    alpha = np.array([float(r["alpha_deg"]) for r in rows])
    return alpha, {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "alpha_deg"}


def body_forces(fdm) -> np.ndarray:
    return np.array([fdm[f"forces/fb{a}-aero-lbs"] for a in "xyz"])


def aero_moments_cg(fdm) -> np.ndarray:
    return np.array([fdm[f"moments/{a}-aero-lbsft"] for a in "lmn"])


def ref_from_cg_ft() -> np.ndarray:
    return load_airframe().aero_ref_from_cg_m / 0.3048


# --- loading, mass and geometry -------------------------------------------------------------

def test_loads_with_plain_jsbsim_without_warnings_or_errors(capfd):
    fdm = jsbsim.FGFDMExec(str(jsbsim_root()))
    fdm.set_debug_level(1)
    assert fdm.load_model("f18harv")
    start(fdm, 5.0)
    out, err = capfd.readouterr()
    text = (out + err).lower()
    assert "loading component" in text  # the debug output was captured
    for word in ("warning", "error", "not found", "unknown"):
        assert word not in text, f"JSBSim printed {word!r}"


def test_mass_inertia_and_geometry_read_back_equal_the_data():
    fdm = start(new_fdm(), 5.0)
    mass, geo = GEOMETRY["mass"], GEOMETRY["geometry"]
    assert fdm["inertia/weight-lbs"] == pytest.approx(mass["weight_lbf"], abs=1e-6)
    for axis in ("ixx", "iyy", "izz"):
        assert fdm[f"inertia/{axis}-slugs_ft2"] == pytest.approx(mass[f"{axis}_slugft2"], abs=1e-6)
    # JSBSim reports the tensor element J13, which is minus the product of inertia.
    assert fdm["inertia/ixz-slugs_ft2"] == pytest.approx(-mass["ixz_slugft2"], abs=1e-6)
    assert fdm["inertia/cg-x-in"] == pytest.approx(mass["cg_fuselage_station_in"], abs=1e-6)
    assert fdm["inertia/cg-z-in"] == pytest.approx(mass["cg_waterline_in"], abs=1e-6)
    assert fdm["metrics/Sw-sqft"] == pytest.approx(geo["wing_area_ft2"])
    assert fdm["metrics/bw-ft"] == pytest.approx(geo["span_ft"])
    assert fdm["metrics/cbarw-ft"] == pytest.approx(geo["mac_ft"])
    rp = ref_from_cg_ft()  # body axes from the CG: aft and above
    assert rp[0] == pytest.approx(-(geo["aero_reference_mac"] - mass["cg_mac"]) * geo["mac_ft"], abs=1e-3)
    assert rp[2] == pytest.approx(geo["aero_reference_dz_ft"], abs=1e-3)


def test_reader_sees_the_same_airframe_as_jsbsim():
    af, prop = load_airframe(), GEOMETRY["propulsion"]
    assert af.mass_kg == pytest.approx(GEOMETRY["mass"]["weight_lbf"] * 0.45359237)
    assert af.ixz_kgm2 < 0  # the data's sign, kept by negated_crossproduct_inertia="false"
    for nozzle, side in ((af.nozzle_left_from_cg_m, -1), (af.nozzle_right_from_cg_m, 1)):
        ft = nozzle / 0.3048
        assert ft == pytest.approx([-prop["nozzle_aft_of_cg_ft"], side * prop["nozzle_lateral_ft"],
                                    prop["nozzle_dz_ft"]], abs=1e-3)


# --- aerodynamics ---------------------------------------------------------------------------

@pytest.mark.parametrize("alpha_deg", ALPHAS_BETWEEN)
def test_static_coefficients_and_forces_equal_the_table_between_breakpoints(alpha_deg):
    fdm = start(new_fdm(), alpha_deg)
    alpha_tab, tab = csv_table()
    expected = {k: np.interp(alpha_deg, alpha_tab, v) for k, v in tab.items()}
    for name, value in expected.items():
        assert fdm[f"aero/harv/{name}"] == pytest.approx(value, abs=1e-6), name
    qs = fdm["aero/qbar-psf"] * fdm["metrics/Sw-sqft"]
    # JSBSim reports wind-axis aero forces as drag, side force, lift (fwx, fwy, fwz)
    assert fdm["forces/fwz-aero-lbs"] / qs == pytest.approx(expected["CL"], abs=1e-6)
    assert fdm["forces/fwx-aero-lbs"] / qs == pytest.approx(expected["CD0"], abs=1e-6)
    assert fdm["forces/fwy-aero-lbs"] / qs == pytest.approx(0.0, abs=1e-9)
    moment_ref = np.array([0.0, qs * fdm["metrics/cbarw-ft"] * expected["Cm"], 0.0])
    expected_cg = moment_ref + np.cross(ref_from_cg_ft(), body_forces(fdm))
    assert aero_moments_cg(fdm) == pytest.approx(expected_cg, rel=1e-6, abs=1e-3)


# (command property, coefficient suffix) pairs; each deflection must move exactly its columns.
CONTROLS = (("fcs/stab-left-cmd-rad", "dsl"), ("fcs/stab-right-cmd-rad", "dsr"),
            ("fcs/aileron-cmd-rad", "da"), ("fcs/rudder-cmd-rad", "dr"))


@pytest.mark.parametrize("alpha_deg", (-0.7, 27.5, 51.2))
@pytest.mark.parametrize("command,suffix", CONTROLS)
def test_control_derivatives_by_a_small_deflection(alpha_deg, command, suffix):
    deflection_deg = 2.0
    clean = start(new_fdm(), alpha_deg)
    fdm = new_fdm()
    fdm[command] = math.radians(deflection_deg)
    start(fdm, alpha_deg)
    alpha_tab, tab = csv_table()
    d = {k[:2]: np.interp(alpha_deg, alpha_tab, v) * deflection_deg
         for k, v in tab.items() if k.endswith("_" + suffix)}
    d = {"CL": 0.0, "CD": 0.0, "Cm": 0.0} | d  # aileron and rudder have no lift, drag or pitch terms
    qs = clean["aero/qbar-psf"] * clean["metrics/Sw-sqft"]
    b, c = clean["metrics/bw-ft"], clean["metrics/cbarw-ft"]
    dw = np.array([fdm[f"forces/fw{a}-aero-lbs"] - clean[f"forces/fw{a}-aero-lbs"] for a in "xyz"])
    assert dw == pytest.approx([qs * d["CD"], qs * d["CY"], qs * d["CL"]], abs=1e-3)  # drag, side, lift
    dm_ref = np.array([qs * b * d["Cl"], qs * c * d["Cm"], qs * b * d["Cn"]])
    dm_cg = dm_ref + np.cross(ref_from_cg_ft(), body_forces(fdm) - body_forces(clean))
    assert aero_moments_cg(fdm) - aero_moments_cg(clean) == pytest.approx(dm_cg, abs=1e-2)


def test_rate_damping_uses_nondimensional_rates_in_degrees():
    fdm = new_fdm()
    fdm["ic/q-rad_sec"] = 0.1
    start(fdm, 10.0)
    expected = 0.1 * fdm["aero/ci2vel"] * 180 / math.pi
    assert fdm["aero/harv/q-hat-deg"] == pytest.approx(expected, rel=1e-9)
    qs = fdm["aero/qbar-psf"] * fdm["metrics/Sw-sqft"]
    assert fdm["aero/moment/Cm_q"] == pytest.approx(qs * fdm["metrics/cbarw-ft"] * fdm["aero/harv/Cm_q"] * expected, rel=1e-9)


def test_shipped_aero_files_are_the_build_tools_output(tmp_path):
    for kind, name in (("table", "harv_tables.xml"), ("polynomial", "harv_polynomial.xml")):
        out = tmp_path / name
        aerobuild.build(CSV, out, kind)
        assert out.read_text() == (AERO_DIR / name).read_text(), f"{name} differs from `harv aero build`"


def test_polynomial_fit_is_the_least_squares_fit_and_its_error_is_reported():
    fit = aerobuild.fit_polynomials(aerobuild.read_aero_csv(CSV))
    alpha_tab, tab = csv_table()
    x = np.radians(alpha_tab)
    text = (AERO_DIR / "harv_polynomial.xml").read_text()
    for name, poly in fit.coefficients.items():
        err = np.polynomial.polynomial.polyval(x, poly) - tab[name]
        assert np.max(np.abs(err)) == pytest.approx(fit.max_error[name])
        assert f"{name:8s} {fit.max_error[name]:.3e}" in text
        # least squares: the residual is orthogonal to every power of alpha in the fit
        basis = np.vander(x, len(poly), increasing=True)
        assert np.abs(basis.T @ err).max() <= 1e-9 * max(1.0, np.abs(tab[name]).max()) * len(x)


def test_polynomial_fit_of_the_static_coefficients_is_close():
    # Lift, drag and pitching moment decide trim and the trajectory; their fits stay within a few
    # per cent of each coefficient's range (measured: RMS 2.3 %, 2.0 %, 4.6 %). The rate and
    # control derivatives are not held to this: with at most degree 6 their fits are rough (RMS up
    # to 17 % of range) and the header of harv_polynomial.xml says by how much.
    fit = aerobuild.fit_polynomials(aerobuild.read_aero_csv(CSV))
    _, tab = csv_table()
    for name, rms_bound in (("CL", 0.03), ("CD0", 0.03), ("Cm", 0.06)):
        assert fit.rms_error[name] <= rms_bound * np.ptp(tab[name]), name


def test_swapped_aero_file_flies_in_jsbsim_and_matches_the_reader(tmp_path):
    poly = AERO_DIR / "harv_polynomial.xml"
    root = aero_override_root(poly, tmp_path)
    model = load_airframe(aero_file=poly).aero
    assert model.kind == "polynomial"
    for alpha in (3.7, 41.1, 77.9):
        fdm = start(new_fdm(root), alpha)
        coefficients = model.coefficients(fdm["aero/alpha-deg"])
        for name in ("CL", "CD0", "Cm", "Cn_beta", "Cl_da"):
            assert fdm[f"aero/harv/{name}"] == pytest.approx(coefficients[model.index[name]], abs=1e-6)
    shipped = (jsbsim_root() / "aircraft" / "f18harv" / "f18harv.xml").read_text()
    assert 'file="aero/harv_tables"' in shipped  # the shipped file is untouched


def test_reader_table_lookup_is_jsbsims():
    model = load_airframe().aero
    for alpha in ALPHAS_BETWEEN:
        fdm = start(new_fdm(), alpha)
        c = model.coefficients(fdm["aero/alpha-deg"])
        assert [fdm[f"aero/harv/{n}"] for n in model.names] == pytest.approx(c, abs=1e-9)


def test_bad_aero_table_gives_one_line_naming_file_and_column_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text(CSV.read_text().replace(",Cn_dr", ",Cn_drr", 1))
    out = tmp_path / "out.xml"
    result = subprocess.run([sys.executable, "-m", "harness.cli", "aero", "build", str(bad), str(out)],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0
    assert str(bad) in result.stderr and "Cn_dr" in result.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == [bad]
    with pytest.raises(InputError, match="line 3"):
        lines = CSV.read_text().splitlines()
        lines[2] = lines[2].replace(",", ",x", 1)
        bad.write_text("\n".join(lines))
        aerobuild.read_aero_csv(bad)


# --- propulsion and thrust vectoring --------------------------------------------------------

def fly_with_nozzles(**commands_deg) -> jsbsim.FGFDMExec:
    """Two seconds at full afterburner from 20,000 ft, with the given nozzle commands."""
    fdm = new_fdm()
    for i in (0, 1):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = 1.0
    for name, deg in commands_deg.items():
        fdm[f"fcs/{name}-cmd-rad"] = math.radians(deg)
    fdm["propulsion/set-running"] = -1
    start(fdm, 5.0)
    for _ in range(240):
        fdm.run()
    return fdm


def thrusts(fdm) -> np.ndarray:
    return np.array([fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in (0, 1)])


def test_engines_reach_the_afterburner_table_thrust():
    fdm = fly_with_nozzles()
    for _ in range(480):  # 4 s more: the 0.55 s spool lag has settled to < 0.1 %
        fdm.run()
    expected = load_airframe().engine.max_thrust_lbf(fdm["atmosphere/density-altitude"], fdm["velocities/mach"])
    assert thrusts(fdm) == pytest.approx([expected, expected], rel=2e-3)


@pytest.mark.parametrize("delta_deg", (-20.0, 10.0, 16.0))
def test_pitch_vector_changes_pitching_moment_by_thrust_sin_delta_arm(delta_deg):
    fdm = fly_with_nozzles(**{"tv-pitch": delta_deg})
    t, arm = thrusts(fdm).sum(), GEOMETRY["propulsion"]["nozzle_aft_of_cg_ft"]
    delta = 0.5 * (fdm["fcs/tv-pitch-left-pos-rad"] + fdm["fcs/tv-pitch-right-pos-rad"])
    assert math.degrees(delta) == pytest.approx(delta_deg, abs=1e-6)
    undeflected = GEOMETRY["propulsion"]["nozzle_dz_ft"] * t  # r_z F_x of straight thrust
    change = fdm["moments/m-prop-lbsft"] - undeflected
    assert change == pytest.approx(t * math.sin(delta) * arm, rel=0.01)
    assert math.copysign(1, change) == math.copysign(1, delta_deg)  # positive: nose up


@pytest.mark.parametrize("delta_deg", (-15.0, 8.0))
def test_yaw_vector_changes_yawing_moment_by_thrust_sin_delta_arm(delta_deg):
    fdm = fly_with_nozzles(**{"tv-yaw": delta_deg})
    tl, tr = thrusts(fdm)
    arm, lateral = GEOMETRY["propulsion"]["nozzle_aft_of_cg_ft"], GEOMETRY["propulsion"]["nozzle_lateral_ft"]
    delta = fdm["fcs/tv-yaw-pos-rad"]
    undeflected = -lateral * tr + lateral * tl  # -r_y F_x of straight thrust
    change = fdm["moments/n-prop-lbsft"] - undeflected
    assert change == pytest.approx(-(tl + tr) * math.sin(delta) * arm, rel=0.01)  # +y force aft: nose left


def test_roll_vector_rolls_right_for_positive_command():
    fdm = fly_with_nozzles(**{"tv-roll": 5.0})
    tl, tr = thrusts(fdm)
    lateral = GEOMETRY["propulsion"]["nozzle_lateral_ft"]
    right, left = fdm["fcs/tv-pitch-right-pos-rad"], fdm["fcs/tv-pitch-left-pos-rad"]
    assert math.degrees(right) == pytest.approx(5.0) and math.degrees(left) == pytest.approx(-5.0)
    expected = lateral * (tr * math.sin(right) - tl * math.sin(left))
    assert fdm["moments/l-prop-lbsft"] == pytest.approx(expected, rel=0.01)
    assert expected > 0


def test_normalised_vector_commands_map_to_nozzle_angles_of_eq_2():
    for dy, dz in ((0.0, 0.0), (0.1, -0.2), (-0.3, 0.25)):
        pitch, yaw = normalised_vector_to_angles(dy, dz)
        assert math.sin(pitch) == pytest.approx(dz)  # T_z / T
        assert math.cos(pitch) * math.sin(yaw) == pytest.approx(dy)  # T_y / T
    with pytest.raises(ValueError):
        normalised_vector_to_angles(0.8, 0.8)


# --- actuators and limit sets ---------------------------------------------------------------

ACTUATORS = (  # command, position, limit set, expected stop (deg), rate (deg/s)
    ("fcs/stab-left-cmd-rad", "fcs/stab-left-pos-rad", 0, 10.0, 40.0),
    ("fcs/stab-right-cmd-rad", "fcs/stab-right-pos-rad", 1, 10.5, 40.0),
    ("fcs/aileron-cmd-rad", "fcs/aileron-pos-rad", 0, 24.0, 100.0),
    ("fcs/aileron-cmd-rad", "fcs/aileron-pos-rad", 2, 90.0, 100.0),
    ("fcs/rudder-cmd-rad", "fcs/rudder-pos-rad", 0, 30.0, 82.0),
    ("fcs/tv-pitch-cmd-rad", "fcs/tv-pitch-left-pos-rad", 0, 16.0, 80.0),
    ("fcs/tv-yaw-cmd-rad", "fcs/tv-yaw-pos-rad", 0, 11.0, 80.0),
    ("fcs/tv-yaw-cmd-rad", "fcs/tv-yaw-pos-rad", 1, 12.5, 80.0),
)


@pytest.mark.parametrize("command,position,limit_set,stop_deg,rate_dps", ACTUATORS)
def test_actuator_stops_at_its_limit_and_moves_no_faster_than_its_rate(command, position, limit_set, stop_deg, rate_dps):
    fdm = new_fdm()
    fdm["fcs/limit-set"] = limit_set
    start(fdm, 5.0)
    fdm[command] = math.radians(150.0)  # far beyond every limit
    history = []
    for _ in range(int(2.5 * 120)):
        fdm.run()
        history.append(math.degrees(fdm[position]))
    rate = np.diff(history) / DT
    assert rate.max() <= rate_dps * (1 + 1e-9)
    assert rate.max() >= 0.99 * rate_dps  # the rate limit is what binds on a large step
    assert max(history) == pytest.approx(stop_deg, abs=1e-9)
    assert history[-1] == pytest.approx(stop_deg, abs=1e-9)
    fdm[command] = 0.0  # no wind-up: it leaves the stop on the next step
    fdm.run()
    assert math.degrees(fdm[position]) < stop_deg


# --- trim -----------------------------------------------------------------------------------

def trim(mach=None, vt_fps=None, h_ft=25000.0, gamma_deg=0.0, alpha_guess_deg=None):
    """JSBSim's own longitudinal trim; returns the trimmed instance (raises if it fails)."""
    fdm = new_fdm()
    fdm["ic/h-sl-ft"] = h_ft
    if mach is not None:
        fdm["ic/mach"] = mach
    else:
        fdm["ic/vt-fps"] = vt_fps
    if alpha_guess_deg is not None:
        fdm["ic/alpha-deg"] = alpha_guess_deg
    fdm["ic/gamma-deg"] = gamma_deg
    fdm["propulsion/set-running"] = -1
    for i in (0, 1):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = 0.5
    fdm.run_ic()
    fdm["simulation/do_simple_trim"] = 0
    return fdm


def trim_report(fdm) -> dict[str, float]:
    return {"alpha_deg": fdm["aero/alpha-deg"], "stab_deg": math.degrees(fdm["fcs/elevator-pos-rad"]),
            "tv_pitch_deg": math.degrees(fdm["fcs/tv-pitch-pos-rad"]), "throttle": fdm["fcs/throttle-cmd-norm[0]"],
            "thrust_lbf": fdm["propulsion/engine[0]/thrust-lbs"]}


@pytest.mark.parametrize("mach", (0.3, 0.45, 0.6))
def test_level_flight_trims_at_25000_ft(mach):
    fdm = trim(mach=mach)
    report = trim_report(fdm)
    print(f"trim M{mach}: {report}")
    assert abs(fdm["accelerations/udot-ft_sec2"]) < 1e-2 and abs(fdm["accelerations/wdot-ft_sec2"]) < 1e-2
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1e-3
    assert 0.0 < report["alpha_deg"] < 30.0 and 0.0 < report["throttle"] <= 1.0
    # the trimmed state holds: 3 s later alpha has moved less than 0.5 deg
    for _ in range(360):
        fdm.run()
    assert fdm["aero/alpha-deg"] == pytest.approx(report["alpha_deg"], abs=0.5)


def test_high_alpha_trim_with_thrust_vectoring():
    # Level flight at alpha 50+ needs more thrust than the F404s have; a steady 15 deg descent at
    # 180 ft/s near 5,000 ft is trimmable with afterburner and the pitch vector.
    fdm = trim(vt_fps=180.0, h_ft=5000.0, gamma_deg=-15.0, alpha_guess_deg=55.0)
    report = trim_report(fdm)
    print(f"high-alpha trim: {report}")
    assert 45.0 < report["alpha_deg"] < 60.0
    assert report["tv_pitch_deg"] > 1.0  # the nozzles share the nose-up moment
    assert report["throttle"] > 0.5  # afterburner
    assert abs(fdm["accelerations/qdot-rad_sec2"]) < 1e-3


# --- finding the aircraft ---------------------------------------------------------------------

def test_aircraft_is_found_by_explicit_root_env_and_package(monkeypatch, tmp_path):
    assert (aircraft.aircraft_dir() / "f18harv.xml").is_file()
    assert aircraft.jsbsim_root(jsbsim_root()) == jsbsim_root()
    with pytest.raises(FileNotFoundError, match="not a JSBSim root"):
        aircraft.jsbsim_root(tmp_path)
    other = aero_override_root(AERO_DIR / "harv_tables.xml", tmp_path / "copy")
    monkeypatch.setenv(aircraft.ROOT_ENV, str(other))
    assert aircraft.aircraft_dir() == other / "aircraft" / "f18harv"


def test_installed_package_carries_the_aircraft_files(tmp_path):
    repo = Path(__file__).resolve().parents[1]
    source = tmp_path / "src"  # a copy: pip builds in the source tree and would leave build/ in the checkout
    shutil.copytree(repo, source, ignore=shutil.ignore_patterns(".venv", ".git", "build", "runs", "tests", "*.egg-info"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q",
                    "-w", str(tmp_path), str(source)], check=True, capture_output=True)
    wheel = next(tmp_path.glob("harv-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    shipped = {str(p.relative_to(repo)) for p in (repo / "aircraft" / "f18harv").rglob("*.xml")}
    assert shipped and shipped <= names


def test_the_xml_defines_the_named_limit_sets_in_fcs_limit_set_order():
    from aircraft.model import LIMIT_SETS, load_airframe
    sets = load_airframe().limit_sets
    assert tuple(sets) == LIMIT_SETS
    assert [sets[name].index for name in LIMIT_SETS] == list(range(len(LIMIT_SETS)))
